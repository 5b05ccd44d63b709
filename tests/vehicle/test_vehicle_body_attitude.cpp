// Attitude=Body against Attitude=Euler on the same vehicle. With body-frame small rotations
// eps = [phi theta psi] the gravity perturbation is dg = g_B0 x eps (docs/model.md, "Gravity
// perturbation"); the Euler-angle perturbations are dEuler = T eps with T the linearized
// Euler-rate map, so x_euler = P x_body (P = I except T on the attitude block) and
//   A_body = P^-1 A_euler P,  B_body = P^-1 B_euler   (same eigenvalues).
// The independent truth: that similarity, and entries derived by hand.
#include <QtTest/QtTest>

#include <algorithm>
#include <cmath>
#include <complex>

#include "example_vehicles.hpp"
#include "io/inp_file.hpp"
#include "project/vehicle_processors.hpp"
#include "test_support.hpp"
#include "vehicle/vehicle_model.hpp"

using namespace maxq;

namespace {

constexpr double kD2r = M_PI / 180.0;

VehicleData exampleFromFile() {
  Diagnostics d;
  InpFile f =
      readInpFile(test::sourceDir() + "/data/examples/multi-engine-rlb/Multi-Eng-RLB.Inp", d);
  VehicleData v;
  const Dataset* ds =
      f.find(kFlightVehicleKeyword, "Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec");
  if (!ds || !parseVehicleDataset(*ds, v, d))
    qFatal("example vehicle does not parse: %s", d.toString().c_str());
  return v;
}

Eigen::Matrix3d eulerRateMap(double phi0, double theta0) {
  const double sf = std::sin(phi0), cf = std::cos(phi0), tt = std::tan(theta0),
               ct = std::cos(theta0);
  Eigen::Matrix3d T;
  T << 1, tt * sf, tt * cf,  //
      0, cf, -sf,            //
      0, sf / ct, cf / ct;
  return T;
}

std::vector<std::complex<double>> sortedEig(const Eigen::MatrixXd& A) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  std::vector<std::complex<double>> ev(es.eigenvalues().data(), es.eigenvalues().data() + A.rows());
  std::sort(ev.begin(), ev.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return ev;
}

}  // namespace

class TestVehicleBodyAttitude : public QObject {
  Q_OBJECT
 private slots:
  void similarToEuler_data() {
    QTest::addColumn<int>("which");
    QTest::addColumn<double>("phiDeg");
    QTest::addColumn<double>("thetaDeg");
    QTest::newRow("example (theta0 = 58)") << 0 << 0.0 << 58.0;
    QTest::newRow("example near vertical (theta0 = 88)") << 0 << 0.0 << 88.0;
    QTest::newRow("example rolled (phi0 = 20, theta0 = 58)") << 0 << 20.0 << 58.0;
    QTest::newRow("pitch case rolled (phi0 = -35, theta0 = 80)") << 1 << -35.0 << 80.0;
  }
  void similarToEuler() {
    QFETCH(int, which);
    QFETCH(double, phiDeg);
    QFETCH(double, thetaDeg);
    VehicleData v = which == 0 ? exampleFromFile() : test::pitchCase(true, true);
    if (which == 1) {
      // Lateral aero too, so that no eigenvalue is defective (the bare pitch case has repeated
      // zero roots whose computed values scatter by sqrt(eps)).
      v.aero.cyBeta = -0.03;
      v.aero.cnBeta = -0.01;
      v.aero.clP = -0.3;
      v.aero.cnR = -0.5;
      v.aero.cmQ = -0.5;
    }
    v.flight.phiDeg = phiDeg;
    v.flight.thetaDeg = thetaDeg;
    v.options.attitude = AttitudeKind::Euler;
    const StateSpace e = buildVehicleModel(v);
    v.options.attitude = AttitudeKind::Body;
    const StateSpace b = buildVehicleModel(v);
    Eigen::MatrixXd P = Eigen::MatrixXd::Identity(e.nstates(), e.nstates());
    P.block<3, 3>(3, 3) = eulerRateMap(phiDeg * kD2r, thetaDeg * kD2r);
    const Eigen::MatrixXd Pinv = P.inverse();
    MAXQ_VERIFY_MATRIX_NEAR(b.A, Pinv * e.A * P, 1e-11);
    MAXQ_VERIFY_MATRIX_NEAR(b.B, Pinv * e.B, 1e-11);
    const auto le = sortedEig(e.A), lb = sortedEig(b.A);
    QCOMPARE(le.size(), lb.size());
    double worst = 0.0, scale = 1.0;
    for (size_t k = 0; k < le.size(); ++k) {
      worst = std::max(worst, std::abs(le[k] - lb[k]));
      scale = std::max(scale, std::abs(le[k]));
    }
    MAXQ_VERIFY_NEAR(worst / scale, 0.0, 1e-9);
  }

  // Hand-derived: beta row of the body model, dbeta/dt = ... + dg_y / V with
  // dg_y = g (cos ph0 cos th0 phi + sin th0 psi); gravity moves every mass alike, so slosh adds
  // nothing and the entry is exactly g sin th0 / V = 32.07 sin 58 / 1312 = 0.020729...
  void exampleBetaPsiEntry() {
    VehicleData v = exampleFromFile();
    v.options.attitude = AttitudeKind::Body;
    const StateSpace b = buildVehicleModel(v);
    const double g = v.mass.gravity, V = v.flight.velocity, th = v.flight.thetaDeg * kD2r;
    MAXQ_VERIFY_REL_NEAR(b.A(7, 5), g * std::sin(th) / V, 1e-12);
    MAXQ_VERIFY_NEAR(b.A(7, 5), 0.0207, 5e-5);
    MAXQ_VERIFY_REL_NEAR(b.A(7, 3), g * std::cos(th) / V, 1e-12);   // phi: as for Euler at phi0 = 0
    MAXQ_VERIFY_REL_NEAR(b.A(6, 4), -g * std::sin(th) / V, 1e-12);  // alpha <- theta
    // The Euler model has no psi column at all (heading does not change gravity's body components).
    v.options.attitude = AttitudeKind::Euler;
    const StateSpace e = buildVehicleModel(v);
    MAXQ_VERIFY_NEAR(e.A(7, 5), 0.0, 1e-15);
  }

  // theta0 = 90 deg (vertical; Euler kinematics singular): the yaw-plane term is g / V.
  void verticalYawPlaneTerm() {
    VehicleData v = test::pitchCase(false, false);
    v.flight.thetaDeg = 90.0;
    v.options.attitude = AttitudeKind::Body;
    const StateSpace b = buildVehicleModel(v);
    const double gV = v.mass.gravity / v.flight.velocity;
    MAXQ_VERIFY_REL_NEAR(b.A(7, 5), gV, 1e-12);   // beta <- psi
    MAXQ_VERIFY_REL_NEAR(b.A(6, 4), -gV, 1e-12);  // alpha <- theta
    MAXQ_VERIFY_NEAR(b.A(7, 3), 0.0, 1e-15);      // beta <- phi vanishes (cos th0 = 0)
  }
};

QTEST_GUILESS_MAIN(TestVehicleBodyAttitude)
#include "test_vehicle_body_attitude.moc"
