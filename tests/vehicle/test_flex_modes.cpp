// The flexible vehicle (docs/model.md#flexible-vehicle): the analytic checks of the bending-mode
// model (uncoupled poles, sensor kinematics, follower stiffness, gimbal input projection, rigid
// limit), an Octave assembly of the same pitch-plane equations, the mode ranking on a set built
// so that its order is known, and bad modal input reported at its file and line.
#include <QtTest/QtTest>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <sstream>

#include "example_vehicles.hpp"
#include "project/batch.hpp"
#include "project/flex_selection.hpp"
#include "project/vehicle_processors.hpp"
#include "sim/linear_sim.hpp"
#include "test_support.hpp"
#include "vehicle/flex_modes.hpp"
#include "vehicle/modal_data.hpp"
#include "vehicle/vehicle_model.hpp"

using namespace maxq;
using V3 = Eigen::Vector3d;

namespace {

FlexMode zeroMode(const VehicleData& v, int number, double hz, double zeta, double mass) {
  FlexMode m;
  m.number = number;
  m.omega = 2.0 * M_PI * hz;
  m.damping = zeta;
  m.genMass = mass;
  m.phiGimbal.assign(v.engines.size(), V3::Zero());
  m.sigmaGimbal.assign(v.engines.size(), V3::Zero());
  m.phiTank.assign(v.tanks.size(), V3::Zero());
  return m;
}

// Deterministic "random" shapes in [-a, a].
double pseudo(int k) { return std::sin(12.9898 * k + 78.233 * std::sin(0.7 * k)); }
// The three draws in a fixed order (z first, as GCC evaluated the arguments of the earlier
// one-line form that left the order unspecified).
V3 shape(int& k, double a) {
  const double z = pseudo(k++), y = pseudo(k++), x = pseudo(k++);
  return a * V3(x, y, z);
}

FlexMode coupledMode(const VehicleData& v, int number, double hz, double zeta, double mass,
                     int seed, double scale = 1.0) {
  FlexMode m = zeroMode(v, number, hz, zeta, mass);
  int k = seed;
  for (auto& p : m.phiGimbal) p = shape(k, 0.8 * scale);
  for (auto& s : m.sigmaGimbal) s = shape(k, 0.02 * scale);
  for (auto& p : m.phiTank) p = shape(k, 0.5 * scale);
  m.sigmaGyro = shape(k, 0.02 * scale);
  m.sigmaAttitude = shape(k, 0.02 * scale);
  m.phiAccel = shape(k, 0.6 * scale);
  m.sigmaAccel = shape(k, 0.02 * scale);
  return m;
}

int stateIndex(const StateSpace& s, const std::string& name) { return findSignal(s.states, name); }

std::complex<double> closestEig(const Eigen::VectorXcd& ev, std::complex<double> target) {
  std::complex<double> best = ev(0);
  for (int i = 1; i < ev.size(); ++i)
    if (std::abs(ev(i) - target) < std::abs(best - target)) best = ev(i);
  return best;
}

Eigen::MatrixXcd freq(const StateSpace& s, double w) {
  const int n = s.nstates();
  Eigen::MatrixXcd M = std::complex<double>(0, w) * Eigen::MatrixXcd::Identity(n, n) -
                       s.A.cast<std::complex<double>>();
  return s.C.cast<std::complex<double>>() *
             M.partialPivLu().solve(s.B.cast<std::complex<double>>()) +
         s.D.cast<std::complex<double>>();
}

std::string g17(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

}  // namespace

class TestFlexModes : public QObject {
  Q_OBJECT
 private slots:
  void uncoupledModePoles();
  void sensorKinematics();
  void eulerAttitudeMapping();
  void followerStiffness_data();
  void followerStiffness();
  void gimbalInputProjection();
  void reciprocityOfLoadTorques();
  void rigidLimit();
  void octavePitchAssembly();
  void rankingExactOnConstructedSet();
  void selectionKinds();
  void modalFileRoundTripAndCsv();
  void badInput_data();
  void badInput();
  void selectionSavedBack();
};

// Check 1: a mode whose shapes are zero everywhere is an uncoupled pair -zeta w +- j w sqrt(1 - zeta^2)
// and no output sees it.
void TestFlexModes::uncoupledModePoles() {
  VehicleData v = test::exampleVehicle();
  v.flex.modes.push_back(coupledMode(v, 1, 2.4, 0.008, 4000.0, 11));
  v.flex.modes.push_back(zeroMode(v, 2, 6.3, 0.01, 2500.0));
  v.flex.modes.push_back(coupledMode(v, 3, 9.0, 0.005, 1500.0, 97));
  const StateSpace s = buildVehicleModel(v);
  QCOMPARE(s.nstates(), 32 + 6);
  const int e = stateIndex(s, "eta_2"), ed = stateIndex(s, "etadot_2");
  QVERIFY(e >= 0 && ed == e + 1);
  const double w = 2.0 * M_PI * 6.3, z = 0.01;
  const std::complex<double> pole(-z * w, w * std::sqrt(1 - z * z));
  const Eigen::VectorXcd ev = s.A.eigenvalues();
  MAXQ_VERIFY_NEAR(std::abs(closestEig(ev, pole) - pole) / w, 0.0, 1e-12);
  MAXQ_VERIFY_NEAR(std::abs(closestEig(ev, std::conj(pole)) - std::conj(pole)) / w, 0.0, 1e-12);
  // No output sees it, no input drives it, and nothing else feeds it.
  QCOMPARE(s.C.col(e).cwiseAbs().maxCoeff(), 0.0);
  QCOMPARE(s.C.col(ed).cwiseAbs().maxCoeff(), 0.0);
  QCOMPARE(s.B.row(e).cwiseAbs().maxCoeff(), 0.0);
  QCOMPARE(s.B.row(ed).cwiseAbs().maxCoeff(), 0.0);
  for (int r = 0; r < s.nstates(); ++r)
    if (r != e && r != ed) {
      QCOMPARE(s.A(r, e), 0.0);
      QCOMPARE(s.A(r, ed), 0.0);
    }
  // Names and order: rigid, slosh, then (eta, etadot) per mode; outputs unchanged.
  QCOMPARE(s.states[32].name, std::string("eta_1"));
  QCOMPARE(s.states[37].name, std::string("etadot_3"));
  const StateSpace rigid = buildVehicleModel(test::exampleVehicle());
  QCOMPARE(s.outputs.size(), rigid.outputs.size());
  for (size_t k = 0; k < s.outputs.size(); ++k) QCOMPARE(s.outputs[k].name, rigid.outputs[k].name);
  QVERIFY(s.inputs == rigid.inputs);
}

// Check 2: no coupling at the gimbal and the tank, no aero; eta(0) = 1: the gyro output is
// sigma(R) etadot(t) (a damped sine), the body attitude sigma(I) eta(t) (a damped cosine).
void TestFlexModes::sensorKinematics() {
  VehicleData v = test::pitchCase(false, true);
  test::aeroOff(v);
  v.options.attitude = AttitudeKind::Body;
  FlexMode m = zeroMode(v, 4, 3.1, 0.012, 2200.0);
  m.sigmaGyro = {0.004, -0.017, 0.009};
  m.sigmaAttitude = {-0.006, 0.013, 0.011};
  v.flex.modes.push_back(m);
  const StateSpace s = buildVehicleModel(v);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(s.nstates());
  x0(stateIndex(s, "eta_4")) = 1.0;
  const int N = 401;
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(N, 0.0, 2.0);
  const LinearSimResult r = simulateLinear(s, t, Eigen::MatrixXd::Zero(N, s.ninputs()), {}, x0);
  const double w = m.omega, z = m.damping, wd = w * std::sqrt(1 - z * z);
  double worst = 0.0;
  for (int k = 0; k < N; ++k) {
    const double tk = t(k), ex = std::exp(-z * w * tk);
    const double eta = ex * (std::cos(wd * tk) + z * w / wd * std::sin(wd * tk));
    const double etadot = -ex * (w * w / wd) * std::sin(wd * tk);
    for (int a = 0; a < 3; ++a) {
      worst = std::max(worst, std::abs(r.y(k, a) - m.sigmaGyro(a) * etadot));       // p q r
      worst = std::max(worst, std::abs(r.y(k, 3 + a) - m.sigmaAttitude(a) * eta));  // phi theta psi
    }
  }
  MAXQ_VERIFY_NEAR(worst, 0.0, 1e-10);
  // The gyro is a damped sine (zero at t = 0), the attitude a damped cosine (sigma at t = 0).
  MAXQ_VERIFY_NEAR(r.y(0, 1), 0.0, 1e-15);
  MAXQ_VERIFY_NEAR(r.y(0, 4), m.sigmaAttitude.y(), 1e-15);
}

// Euler attitude: the local rotation maps through the linearized Euler-rate matrix T_e.
void TestFlexModes::eulerAttitudeMapping() {
  VehicleData v = test::pitchCase(false, false);
  v.flight.thetaDeg = 35.0;
  v.flight.phiDeg = 10.0;
  FlexMode m = zeroMode(v, 1, 2.0, 0.01, 1000.0);
  m.sigmaAttitude = {0.01, 0.02, 0.03};
  v.flex.modes.push_back(m);
  const StateSpace s = buildVehicleModel(v);
  const double th = 35.0 * M_PI / 180, ph = 10.0 * M_PI / 180;
  Eigen::Matrix3d Te;
  Te << 1, std::sin(ph) * std::tan(th), std::cos(ph) * std::tan(th), 0, std::cos(ph), -std::sin(ph),
      0, std::sin(ph) / std::cos(th), std::cos(ph) / std::cos(th);
  const V3 expected = Te * m.sigmaAttitude;
  const int e = stateIndex(s, "eta_1");
  for (int a = 0; a < 3; ++a) MAXQ_VERIFY_NEAR(s.C(3 + a, e), expected(a), 1e-16);
  // The body-frame value differs: psi sees sigma_z / cos(theta0) + sin(phi0) sigma_y / cos(theta0).
  QVERIFY(std::abs(s.C(5, e) - m.sigmaAttitude.z()) > 0.1 * m.sigmaAttitude.z());
}

// Check 3: follower stiffness, one engine at the tail, no slosh, no aero, heavy rigid body.
void TestFlexModes::followerStiffness_data() {
  QTest::addColumn<bool>("pitch");
  QTest::addColumn<double>("phiG");
  QTest::addColumn<double>("sigmaG");
  QTest::newRow("pitch, stiffening") << true << 0.8 << 0.015;
  QTest::newRow("pitch, softening") << true << 0.8 << -0.015;
  QTest::newRow("yaw, softening") << false << 0.8 << 0.015;
  QTest::newRow("yaw, stiffening") << false << -0.6 << 0.02;
}

void TestFlexModes::followerStiffness() {
  QFETCH(bool, pitch);
  QFETCH(double, phiG);
  QFETCH(double, sigmaG);
  VehicleData v = test::pitchCase(false, false);
  test::aeroOff(v);
  v.mass.mass *= 1e6;
  v.mass.Ixx *= 1e6;
  v.mass.Iyy *= 1e6;
  v.mass.Izz *= 1e6;
  FlexMode m = zeroMode(v, 1, 2.5, 0.01, 3000.0);
  if (pitch) {
    m.phiGimbal[0] = {0.0, 0.0, phiG};
    m.sigmaGimbal[0] = {0.0, sigmaG, 0.0};
  } else {
    m.phiGimbal[0] = {0.0, phiG, 0.0};
    m.sigmaGimbal[0] = {0.0, 0.0, sigmaG};
  }
  v.flex.modes.push_back(m);
  const StateSpace s = buildVehicleModel(v);
  const double T = v.engines[0].thrustNominal;
  const double w2 = m.omega * m.omega + (pitch ? 1.0 : -1.0) * T * phiG * sigmaG / m.genMass;
  // The modal pair: lambda lambda* = w'^2 and lambda + lambda* = -2 zeta w (damping unchanged).
  const int e = stateIndex(s, "eta_1");
  const Eigen::Matrix2d blk = s.A.block(e, e, 2, 2);
  MAXQ_VERIFY_REL_NEAR(-blk(1, 0), w2, 1e-12);
  const Eigen::VectorXcd ev = s.A.eigenvalues();
  const std::complex<double> target(-m.damping * m.omega,
                                    std::sqrt(w2 - std::pow(m.damping * m.omega, 2)));
  const std::complex<double> got = closestEig(ev, target);
  MAXQ_VERIFY_REL_NEAR(std::norm(got), w2, 1e-12);
  MAXQ_VERIFY_REL_NEAR(-2.0 * got.real(), 2.0 * m.damping * m.omega, 1e-12);
}

// Check 4 (in C++): the modal columns of B for dp, ddp, dy, ddy are the rigid model's force and
// moment at the gimbal projected on phi(G), sigma(G), divided by M (tanks unshaped so that E
// does not mix the modal rows).
void TestFlexModes::gimbalInputProjection() {
  VehicleData v = test::exampleVehicle();
  v.options.nozzleMassMoment = true;
  FlexMode m = coupledMode(v, 7, 4.2, 0.01, 1800.0, 5);
  for (auto& p : m.phiTank) p.setZero();
  v.flex.modes.push_back(m);
  const StateSpace s = buildVehicleModel(v);
  const int ed = stateIndex(s, "etadot_7");
  double worst = 0.0;
  for (size_t k = 0; k < v.engines.size(); ++k) {
    const Engine& e = v.engines[k];
    const EngineAxes a = engineAxes(e);
    const double T = e.thrustNominal, mel = e.nozzleMass * e.cgToGimbal, Ax = v.flight.Ax;
    const std::string n = std::to_string(k + 1);
    const V3 fp = a.ep.cross(a.d), fy = a.ey.cross(a.d);
    const V3& phi = m.phiGimbal[k];
    const V3& sig = m.sigmaGimbal[k];
    const double bdp = (phi.dot(T * fp) + sig.dot(mel * Ax * fp.cross(V3::UnitX()))) / m.genMass;
    const double bdy = (phi.dot(T * fy) + sig.dot(mel * Ax * fy.cross(V3::UnitX()))) / m.genMass;
    const double bddp = (phi.dot(mel * fp) - sig.dot(e.nozzleInertia * a.ep)) / m.genMass;
    const double bddy = (phi.dot(mel * fy) - sig.dot(e.nozzleInertia * a.ey)) / m.genMass;
    auto col = [&](const std::string& name) { return findSignal(s.inputs, name); };
    worst = std::max({worst, std::abs(s.B(ed, col("dp_" + n)) - bdp) / std::abs(bdp),
                      std::abs(s.B(ed, col("dy_" + n)) - bdy) / std::abs(bdy),
                      std::abs(s.B(ed, col("ddp_" + n)) - bddp) / std::abs(bddp),
                      std::abs(s.B(ed, col("ddy_" + n)) - bddy) / std::abs(bddy)});
    if (e.throttling) {
      const double bthr = phi.dot(T * a.d) / m.genMass;
      worst = std::max(worst, std::abs(s.B(ed, col("thr_" + n)) - bthr) / std::abs(bthr));
    }
  }
  MAXQ_VERIFY_NEAR(worst, 0.0, 1e-13);
  QCOMPARE(s.B(ed, findSignal(s.inputs, "gust")), 0.0);  // no modal aero
}

// The map from gimbal accelerations to load torques stays symmetric with the modes (both the
// translation and the rotation of the gimbal enter TL).
void TestFlexModes::reciprocityOfLoadTorques() {
  VehicleData v = test::exampleVehicle();
  VehicleData rigidV = v;
  for (int i = 0; i < 3; ++i)
    v.flex.modes.push_back(coupledMode(v, i + 1, 2.0 + 2.5 * i, 0.01, 2000.0, 31 * i + 3));
  const StateSpace s = buildVehicleModel(v), r = buildVehicleModel(rigidV);
  const int tl0 = findSignal(s.outputs, "TLp_1"), dd0 = findSignal(s.inputs, "ddp_1");
  const Eigen::MatrixXd Df = s.D.block(tl0, dd0, 18, 18), Dr = r.D.block(tl0, dd0, 18, 18);
  const Eigen::MatrixXd modal = Df - Dr;
  QVERIFY(modal.cwiseAbs().maxCoeff() > 1e-3 * Dr.cwiseAbs().maxCoeff());  // the modes do add to it
  MAXQ_VERIFY_MATRIX_NEAR(Df, Df.transpose(), 1e-9);
}

// Check 5: shapes scaled by eps = 1e-6 -> rigid model plus uncoupled modes.
void TestFlexModes::rigidLimit() {
  VehicleData v = test::exampleVehicle();
  const StateSpace r = buildVehicleModel(v);
  const double eps = 1e-6;
  for (int i = 0; i < 3; ++i)
    v.flex.modes.push_back(coupledMode(v, i + 1, 2.2 + 3.1 * i, 0.008, 2500.0, 7 * i + 1, eps));
  const StateSpace s = buildVehicleModel(v);
  const int n = r.nstates();
  MAXQ_VERIFY_MATRIX_NEAR(s.A.topLeftCorner(n, n), r.A, 1e-9);
  MAXQ_VERIFY_MATRIX_NEAR(s.B.topRows(n), r.B, 1e-9);
  MAXQ_VERIFY_MATRIX_NEAR(s.C.leftCols(n), r.C, 1e-9);
  MAXQ_VERIFY_MATRIX_NEAR(s.D, r.D, 1e-9);
  for (int i = 0; i < 3; ++i) {
    const FlexMode& m = v.flex.modes[i];
    Eigen::Matrix2d blk;
    blk << 0, 1, -m.omega * m.omega, -2 * m.damping * m.omega;
    MAXQ_VERIFY_MATRIX_NEAR(s.A.block(n + 2 * i, n + 2 * i, 2, 2), blk, 1e-9);
  }
  // Eigenvalues: every rigid one, and the modal ones, each found to 1e-9 relative.
  const Eigen::VectorXcd ef = s.A.eigenvalues(), er = r.A.eigenvalues();
  for (int k = 0; k < er.size(); ++k)
    MAXQ_VERIFY_NEAR(std::abs(closestEig(ef, er(k)) - er(k)) / std::max(1.0, std::abs(er(k))), 0.0,
                     1e-9);
  for (const FlexMode& m : v.flex.modes) {
    const std::complex<double> p(-m.damping * m.omega,
                                 m.omega * std::sqrt(1 - m.damping * m.damping));
    MAXQ_VERIFY_NEAR(std::abs(closestEig(ef, p) - p) / m.omega, 0.0, 1e-9);
  }
  // Rigid input/output responses.
  for (double w : {0.05, 0.7, 5.0, 30.0}) {
    const Eigen::MatrixXcd hf = freq(s, w), hr = freq(r, w);
    const double err = (hf - hr).cwiseAbs().maxCoeff() / hr.cwiseAbs().maxCoeff();
    MAXQ_VERIFY_NEAR(err, 0.0, 1e-9);
  }
}

// Checks 4 and 6 against Octave: the pitch plane of the reference pitch case (one engine with
// TWD, one tank, two coupled modes and an uncoupled one) assembled independently in Octave from
// the same data; A, B, C, D of the pitch subsystem, its poles, DC gains and H(jw) from dp and ddp
// to q, theta, Nz, TLp compared.
void TestFlexModes::octavePitchAssembly() {
  VehicleData v = test::pitchCase(true, true);
  v.aero.cmQ = -0.8;
  v.sensors.accelerometer = {25.0, 0.0, 0.0};
  struct P {
    double hz, zeta, M, phiG, sigG, phiS, sigR, sigI, phiA, sigA;
  };
  const std::vector<P> modes = {{2.5, 0.008, 3000, 0.9, -0.012, -0.4, 0.015, 0.011, 0.6, 0.013},
                                {6.0, 0.006, 2000, -0.7, 0.02, 0.5, -0.02, 0.018, -0.3, 0.01},
                                {9.0, 0.01, 1000, 0, 0, 0, 0, 0, 0, 0}};
  for (size_t i = 0; i < modes.size(); ++i) {
    const P& p = modes[i];
    FlexMode m = zeroMode(v, static_cast<int>(i) + 1, p.hz, p.zeta, p.M);
    m.phiGimbal[0] = {0, 0, p.phiG};
    m.sigmaGimbal[0] = {0, p.sigG, 0};
    m.phiTank[0] = {0, 0, p.phiS};
    m.sigmaGyro = {0, p.sigR, 0};
    m.sigmaAttitude = {0, p.sigI, 0};
    m.phiAccel = {0, 0, p.phiA};
    m.sigmaAccel = {0, p.sigA, 0};
    v.flex.modes.push_back(m);
  }
  const StateSpace s = buildVehicleModel(v);
  // Pitch subsystem: q theta alpha slosh1_z slosh1_zdot (eta, etadot) x 3; inputs dp_1 ddp_1;
  // outputs q theta Nz TLp_1.
  std::vector<int> xs = {stateIndex(s, "q"), stateIndex(s, "theta"), stateIndex(s, "alpha"),
                         stateIndex(s, "slosh1_z"), stateIndex(s, "slosh1_zdot")};
  for (int i = 1; i <= 3; ++i) {
    xs.push_back(stateIndex(s, "eta_" + std::to_string(i)));
    xs.push_back(stateIndex(s, "etadot_" + std::to_string(i)));
  }
  const std::vector<int> us = {findSignal(s.inputs, "dp_1"), findSignal(s.inputs, "ddp_1")};
  const std::vector<int> ys = {findSignal(s.outputs, "q"), findSignal(s.outputs, "theta"),
                               findSignal(s.outputs, "Nz"), findSignal(s.outputs, "TLp_1")};
  const int n = static_cast<int>(xs.size());
  Eigen::MatrixXd A(n, n), B(n, 2), C(4, n), D(4, 2);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) A(i, j) = s.A(xs[i], xs[j]);
    for (int j = 0; j < 2; ++j) B(i, j) = s.B(xs[i], us[j]);
  }
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < n; ++j) C(i, j) = s.C(ys[i], xs[j]);
    for (int j = 0; j < 2; ++j) D(i, j) = s.D(ys[i], us[j]);
  }
  // The pitch states are exactly decoupled from the others, so the subsystem is exact.
  double leak = 0.0;
  for (int i = 0; i < s.nstates(); ++i)
    for (int j : xs)
      if (std::find(xs.begin(), xs.end(), i) == xs.end())
        leak = std::max({leak, std::abs(s.A(i, j)), std::abs(s.A(j, i))});
  QCOMPARE(leak, 0.0);

  const std::string dir = test::freshTempDir("flex_octave");
  test::writeAsciiMatrix(dir + "/A.txt", A);
  test::writeAsciiMatrix(dir + "/B.txt", B);
  test::writeAsciiMatrix(dir + "/C.txt", C);
  test::writeAsciiMatrix(dir + "/D.txt", D);
  const Engine& e = v.engines[0];
  const SloshTank& t = v.tanks[0];
  std::ostringstream os;
  os << "m = " << g17(v.mass.mass) << "; Iyy = " << g17(v.mass.Iyy)
     << "; V = " << g17(v.flight.velocity) << "; qbar = " << g17(v.flight.dynamicPressure)
     << "; S = " << g17(v.aero.S) << "; c = " << g17(v.aero.c) << ";\n"
     << "Cza = " << g17(v.aero.czAlpha * 180 / M_PI)
     << "; Cma = " << g17(v.aero.cmAlpha * 180 / M_PI) << "; Cmq = " << g17(v.aero.cmQ)
     << "; g = " << g17(v.mass.gravity) << "; th0 = " << g17(v.flight.thetaDeg * M_PI / 180)
     << "; Ax = " << g17(v.flight.Ax) << ";\n"
     << "T = " << g17(e.thrustNominal) << "; lgx = " << g17(e.gimbal.x())
     << "; mel = " << g17(e.nozzleMass * e.cgToGimbal) << "; Ie = " << g17(e.nozzleInertia) << ";\n"
     << "ms = " << g17(t.mass) << "; lsx = " << g17(t.location.x())
     << "; ws = " << g17(t.freqZ1g * std::sqrt(v.flight.Ax / kG0)) << "; zs = " << g17(t.dampingZ)
     << "; lax = " << g17(v.sensors.accelerometer.x()) << ";\n";
  os << "md = [";
  for (const P& p : modes)
    os << g17(2 * M_PI * p.hz) << " " << p.zeta << " " << p.M << " " << p.phiG << " " << p.sigG
       << " " << p.phiS << " " << p.sigR << " " << p.sigI << " " << p.phiA << " " << p.sigA
       << ";\n";
  os << "];\n";
  const std::string script = os.str() + R"(
% Pitch-plane flexible vehicle, assembled from docs/model.md#flexible-vehicle independently of
% the C++ code: unknowns w = [x; xdot; u], x = [q th al z zd (eta etad)...], u = [dp ddp].
nm = rows(md); n = 5 + 2*nm; mu = 2; N = 2*n + mu;
X = @(i) full(sparse(1, i, 1, 1, N)); XD = @(i) X(n + i); U = @(k) X(2*n + k);
Q = 1; TH = 2; AL = 3; Z = 4; ZD = 5; E = @(i) 5 + 2*i - 1; ED = @(i) 5 + 2*i;
qS = qbar*S; hc = c/(2*V);
Fza = qS*Cza*X(AL); Ma = qS*c*(Cma*X(AL) + Cmq*hc*X(Q));
Fze = -T*U(1) - mel*U(2);
for i = 1:nm, Fze = Fze - T*md(i,5)*X(E(i)); end
My = -lgx*Fze - Ie*U(2);
aOz = V*(XD(AL) - X(Q)); dgz = -g*sin(th0)*X(TH);
rows_ = zeros(n, N);
rows_(Q,:) = Iyy*XD(Q) - ms*lsx*XD(ZD) + ms*Ax*X(Z) - (Ma + My);
rows_(TH,:) = XD(TH) - X(Q);
rows_(AL,:) = m*aOz + ms*XD(ZD) - (Fza + Fze + m*dgz);
rows_(Z,:) = XD(Z) - X(ZD);
flexS = zeros(1, N); for i = 1:nm, flexS = flexS + md(i,6)*XD(ED(i)); end
rows_(ZD,:) = XD(ZD) + 2*zs*ws*X(ZD) + ws^2*X(Z) + aOz - dgz - XD(Q)*lsx + flexS;
for i = 1:nm
  w = md(i,1); z = md(i,2); M = md(i,3);
  Qi = md(i,4)*Fze + md(i,5)*(-Ie*U(2)) + md(i,6)*(-ms*XD(ZD));
  rows_(E(i),:) = XD(E(i)) - X(ED(i));
  rows_(ED(i),:) = M*(XD(ED(i)) + 2*z*w*X(ED(i)) + w^2*X(E(i))) - Qi;
end
Em = rows_(:, n+1:2*n); Fm = -rows_(:, 1:n); Gm = -rows_(:, 2*n+1:end);
Ao = Em\Fm; Bo = Em\Gm;
AOz = (Fza + Fze - ms*XD(ZD))/m;
y = zeros(4, N);
y(1,:) = X(Q); y(2,:) = X(TH); y(3,:) = AOz - XD(Q)*lax; y(4,:) = -mel*(AOz - XD(Q)*lgx + Ax*U(1)) - Ie*XD(Q);
for i = 1:nm
  y(1,:) += md(i,7)*X(ED(i)); y(2,:) += md(i,8)*X(E(i));
  y(3,:) += md(i,9)*XD(ED(i)) + Ax*md(i,10)*X(E(i));
  y(4,:) += -Ie*md(i,5)*XD(ED(i)) - mel*md(i,4)*XD(ED(i));
end
Co = y(:,1:n) + y(:,n+1:2*n)*Ao; Do = y(:,2*n+1:end) + y(:,n+1:2*n)*Bo;
A = load('A.txt'); B = load('B.txt'); C = load('C.txt'); D = load('D.txt');
rel = @(a, b) max(abs(a(:) - b(:))) / max(1, max(abs(b(:))));
printf('errA %.3e\nerrB %.3e\nerrC %.3e\nerrD %.3e\n', rel(A, Ao), rel(B, Bo), rel(C, Co), rel(D, Do));
so = ss(Ao, Bo, Co, Do); sc = ss(A, B, C, D);
ec = eig(A); eo = eig(Ao); pe = 0;
for k = 1:numel(eo), pe = max(pe, min(abs(ec - eo(k))) / max(1, abs(eo(k)))); end
printf('errPoles %.3e\n', pe);
up = 0; w3 = md(3,1); z3 = md(3,2);
p3 = [-z3*w3 + 1i*w3*sqrt(1-z3^2); -z3*w3 - 1i*w3*sqrt(1-z3^2)];
for k = 1:2, up = max(up, min(abs(ec - p3(k))) / w3); end
printf('errUncoupled %.3e\n', up);
printf('errDC %.3e\n', rel(dcgain(sc), dcgain(so)));
wl = [0.5 3 2*pi*2.5 2*pi*6 40];
Hc = freqresp(sc, wl); Ho = freqresp(so, wl);
printf('errH %.3e\n', max(abs(Hc(:) - Ho(:))) / max(abs(Ho(:))));
Hg = squeeze(freqresp(so(1,1), 2*pi*2.5));
printf('gyroPeak %.17e\n', abs(Hg));
)";
  MAXQ_RUN_OCTAVE(run, script, dir);
  auto value = [&](const std::string& key) {
    const auto p = run.out.find(key + " ");
    if (p == std::string::npos) return 1e300;
    return std::stod(run.out.substr(p + key.size() + 1));
  };
  for (const char* k : {"errA", "errB", "errC", "errD", "errPoles", "errDC", "errH"}) {
    const double err = value(k);
    if (!(err < 1e-10))
      QFAIL(
          qPrintable(QString("%1 = %2 (Octave output: %3)").arg(k).arg(err).arg(run.out.c_str())));
  }
  MAXQ_VERIFY_NEAR(value("errUncoupled"), 0.0, 1e-12);
  // The gimbal-to-gyro response near the first mode is dominated by it (a resonance peak).
  const double peak = std::abs(freq(s, 2 * M_PI * 2.5)(ys[0], us[0]));
  MAXQ_VERIFY_REL_NEAR(peak, value("gyroPeak"), 1e-9);
}

// Ranking: each mode isolated; on a set where only the gyro rotation and one gimbal's shape are
// nonzero, the gains are |sigma(R)| |b| / (2 zeta w M) by construction; their order is known.
void TestFlexModes::rankingExactOnConstructedSet() {
  VehicleData v = test::exampleVehicle();
  v.flex.candidates.clear();
  // Mode k: phi_z(G_1) = a_k at SSME-1 only (d, e_p known), sigma_y(R) = s_k.
  const std::vector<double> a = {0.1, 0.5, 0.3, 0.0, 0.9, 0.2};
  const std::vector<double> sr = {0.02, 0.01, 0.03, 0.05, 0.005, 0.02};
  const std::vector<double> hz = {2.0, 3.0, 5.0, 6.0, 8.0, 12.0};
  for (size_t k = 0; k < a.size(); ++k) {
    FlexMode m = zeroMode(v, static_cast<int>(k) + 1, hz[k], 0.01, 1000.0 + 100.0 * k);
    m.phiGimbal[0] = {0.0, 0.0, a[k]};
    m.sigmaGyro = {0.0, sr[k], 0.0};
    v.flex.candidates.push_back(m);
  }
  const std::vector<ModeRank> r = rankFlexModes(v, v.flex.candidates);
  const EngineAxes ax = engineAxes(v.engines[0]);
  const double T = v.engines[0].thrustNominal;
  std::vector<std::pair<double, int>> expected;
  for (size_t k = 0; k < a.size(); ++k) {
    const V3 phi(0, 0, a[k]);
    const double bp = phi.dot(T * ax.ep.cross(ax.d)), by = phi.dot(T * ax.ey.cross(ax.d));
    const double b = std::hypot(bp, by);
    const double M = 1000.0 + 100.0 * k, w = 2 * M_PI * hz[k];
    const double gyro = sr[k] * b / (2 * 0.01 * w * M);
    MAXQ_VERIFY_REL_NEAR(r[k].gyroGain, gyro, 1e-14);
    QCOMPARE(r[k].accelGain, 0.0);
    expected.push_back({-gyro, static_cast<int>(k) + 1});
  }
  std::sort(expected.begin(), expected.end());
  for (size_t pos = 0; pos < expected.size(); ++pos) {
    const int mode = expected[pos].second;
    QCOMPARE(r[mode - 1].rank, static_cast<int>(pos) + 1);
  }
  // By hand: gains ~ a_k s_k / (M_k f_k) = 1.0e-6 (mode 1), 1.52e-6 (2), 1.50e-6 (3), 0 (4),
  // 4.0e-7 (5), 2.2e-7 (6): the order is 2, 3, 1, 5, 6, 4.
  QCOMPARE(r[1].rank, 1);
  QCOMPARE(r[2].rank, 2);
  QCOMPARE(r[0].rank, 3);
  QCOMPARE(r[4].rank, 4);
  QCOMPARE(r[5].rank, 5);
  QCOMPARE(r[3].rank, 6);
  // Largest 3 keeps modes 1, 2, 3 (in the file's order); an unexcited mode is never "largest".
  v.flex.selection.kind = ModeSelection::Kind::Largest;
  v.flex.selection.count = 3;
  Diagnostics d;
  QVERIFY(selectFlexModes(v, d));
  QCOMPARE(v.flex.modes.size(), size_t(3));
  QCOMPARE(v.flex.modes[0].number, 1);
  QCOMPARE(v.flex.modes[2].number, 3);
  v.flex.selection.count = 6;
  QVERIFY(selectFlexModes(v, d));
  QCOMPARE(v.flex.modes.size(), size_t(5));
}

void TestFlexModes::selectionKinds() {
  VehicleData v = test::exampleVehicle();
  for (int k = 0; k < 5; ++k)
    v.flex.candidates.push_back(coupledMode(v, 10 + k, 2.0 + 2.0 * k, 0.01, 1000.0, k));
  Diagnostics d;
  v.flex.selection.kind = ModeSelection::Kind::Band;
  v.flex.selection.omegaMin = 2 * M_PI * 3.5;
  v.flex.selection.omegaMax = 2 * M_PI * 8.0;
  QVERIFY(selectFlexModes(v, d));
  QCOMPARE(v.flex.modes.size(), size_t(3));  // 4, 6, 8 Hz
  QCOMPARE(v.flex.modes[0].number, 11);
  v.flex.selection.kind = ModeSelection::Kind::List;
  v.flex.selection.list = {14, 10};
  QVERIFY(selectFlexModes(v, d));
  QCOMPARE(v.flex.modes.size(), size_t(2));
  QCOMPARE(v.flex.modes[0].number, 10);  // file order
  v.flex.selection.kind = ModeSelection::Kind::All;
  QVERIFY(selectFlexModes(v, d));
  QCOMPARE(v.flex.modes.size(), size_t(5));
}

namespace {
std::string modFile(int declaredModes = 2) {
  return "MODAL DATA ......\n"
         "Two-mode test structure\n"
         "! frequencies in Hz\n"
         "Frequency Unit (Hz or rad/s)       : Hz\n"
         "Number of Modes                    : " +
         std::to_string(declaredModes) +
         "\n"
         "Number of Nodes                    : 3\n"
         "Mode  Number, Freq, Zeta, Gen.Mass : 1  2.5  0.008  3000.\n"
         "Mode  Number, Freq, Zeta, Gen.Mass : 2  6.0  0.006  2000.\n"
         "Node  Id, Name, X Y Z (ft)         : 10  Gimbal  -80 0 0\n"
         "Node  Id, Name, X Y Z (ft)         : 20  Tank     40 0 0\n"
         "Node  Id, Name, X Y Z (ft)         : 30  Sensors   0 0 0\n"
         "Shape Mode Node phi sigma          : 1 10  0 0 0.9   0 -0.012 0\n"
         "Shape Mode Node phi sigma          : 1 20  0 0 -0.4  0 0 0\n"
         "Shape Mode Node phi sigma          : 1 30  0 0 0.6   0 0.015 0\n"
         "Shape Mode Node phi sigma          : 2 10  0 0 -0.7  0 0.02 0\n"
         "Shape Mode Node phi sigma          : 2 20  0 0 0.5   0 0 0\n"
         "Shape Mode Node phi sigma          : 2 30  0 0 -0.3  0 -0.02 0\n"
         "--------------------------------------------------------------\n";
}

// The reference pitch case as a vehicle dataset with the flex lines.
std::string flexVehicleInp(const std::string& modal, const std::string& nodes = "10",
                           const std::string& select = "All") {
  return "FLIGHT VEHICLE INPUT DATA ......\n"
         "Flexible pitch case\n"
         "Options : Attitude=Euler TWD=On\n"
         "Mass g : 102567. 32.174\n"
         "Inertia : 3.0E7 2.6E8 2.7E8 0 0 0\n"
         "CG : 0 0 0\n"
         "Mach V qbar h : 1.3 1400 700 35000\n"
         "Ax Ay Az : 42.2 0 0\n"
         "alpha beta : 0 0\n"
         "Euler rates : 0 60 0 0 0 0\n"
         "Gust : 0 0\n"
         "S c b : 2690 39.6 39.6\n"
         "MRC : 0 0 0\n"
         "Cy : 0 0 0 0 0\n"
         "Cz : -0.040 0 0 0\n"
         "Cl : 0 0 0 0 0\n"
         "Cm : 0.012 0 0 0\n"
         "Cn : 0 0 0 0 0\n"
         "Number of Engines : 1\n"
         "Engine 1 : E1 Gimbaling\n"
         "T : 350000 350000\n"
         "Mount : 0 0\n"
         "Gimbal : -80 0 0\n"
         "Nozzle : 217 7600 5\n"
         "Limits : 8 8\n"
         "Number of Slosh Tanks : 1\n"
         "Tank 1 : T1\n"
         "Slosh : 5000 2.07 2.07 0.01 0.01\n"
         "Location : 40 0 0\n"
         "Accelerometer : 0 0 0\n"
         "Gyro : 0 0 0\n"
         "Modal Data File : " +
         modal +
         "\n"
         "Flex Nodes of the Engine Gimbals : " +
         nodes +
         "\n"
         "Flex Nodes of the Slosh Tanks : 20\n"
         "Flex Nodes of Gyro, Attitude Sensor, Accelerometer : 30 30 30\n"
         "Mode Selection : " +
         select +
         "\n"
         "--------------------------------------------------------------\n";
}
}  // namespace

void TestFlexModes::modalFileRoundTripAndCsv() {
  Diagnostics d;
  ModalData a, b, c;
  QVERIFY(parseModalText(modFile(), "test.Mod", a, d));
  QCOMPARE(a.modes.size(), size_t(2));
  MAXQ_VERIFY_NEAR(a.modes[1].omega, 2 * M_PI * 6.0, 1e-12);
  QVERIFY(parseModalText(modalText(a), "copy.Mod", b, d));
  MAXQ_VERIFY_REL_NEAR(b.modes[0].omega, a.modes[0].omega, 1e-9);
  MAXQ_VERIFY_NEAR(b.sigma[1][2].y(), -0.02, 1e-15);
  const std::string csv =
      "# mode table and shapes from a finite-element post-processor\n"
      "MODE,1,2.5,0.008,3000\nMODE,2,6.0,0.006,2000\n"
      "NODE,10,Gimbal,-80,0,0\nNODE,20,Tank,40,0,0\nNODE,30,Sensors,0,0,0\n"
      "SHAPE,1,10,0,0,0.9,0,-0.012,0\nSHAPE,1,20,0,0,-0.4,0,0,0\nSHAPE,1,30,0,0,0.6,0,0.015,0\n"
      "SHAPE,2,10,0,0,-0.7,0,0.02,0\nSHAPE,2,20,0,0,0.5,0,0,0\nSHAPE,2,30,0,0,-0.3,0,-0.02,0\n";
  QVERIFY(parseModalCsv(csv, "modes.csv", c, d));
  QVERIFY(!d.hasErrors());
  for (size_t i = 0; i < 2; ++i) {
    MAXQ_VERIFY_NEAR(c.modes[i].omega, a.modes[i].omega, 1e-12);
    for (size_t k = 0; k < 3; ++k) {
      MAXQ_VERIFY_NEAR((c.phi[i][k] - a.phi[i][k]).norm(), 0.0, 0.0);
      MAXQ_VERIFY_NEAR((c.sigma[i][k] - a.sigma[i][k]).norm(), 0.0, 0.0);
    }
  }
  // The dataset route: both files give the same vehicle model with 2 modes.
  const std::string dir = test::freshTempDir("flex_roundtrip");
  test::writeFile(dir + "/test.Mod", modFile());
  test::writeFile(dir + "/modes.csv", csv);
  for (const std::string f : {"test.Mod", "modes.csv"}) {
    test::writeFile(dir + "/v.Inp", flexVehicleInp(f));
    BatchOptions o;
    o.datasets = {"Flexible pitch case"};
    const BatchResult r = runBatch(dir + "/v.Inp", o);
    QVERIFY2(r.ok, r.diagnostics.toString().c_str());
    Diagnostics dd;
    QdrFile q = QdrFile::load(dir + "/v.Qdr", dd);
    const StateSpace* s = q.findSystem("Flexible pitch case");
    QVERIFY(s);
    QCOMPARE(s->nstates(), 12 + 4);
    QCOMPARE(s->states[12].name, std::string("eta_1"));
    std::filesystem::remove(dir + "/v.Qdr");
  }
}

void TestFlexModes::badInput_data() {
  QTest::addColumn<QString>("modal");  // modal file text ("" = do not write it)
  QTest::addColumn<QString>("nodes");  // gimbal node list in the vehicle dataset
  QTest::addColumn<QString>("select");
  QTest::addColumn<QString>("where");    // expected "file:line" prefix of the error
  QTest::addColumn<QString>("message");  // expected part of the message
  const QString good = QString::fromStdString(modFile());
  QTest::newRow("unknown node id") << good << "11"
                                   << "All"
                                   << "v.Inp:33:"
                                   << "node 11 does not exist";
  QTest::newRow("mode count mismatch") << QString::fromStdString(modFile(3)) << "10"
                                       << "All"
                                       << "test.Mod:5:"
                                       << "the number of modes is 3, but the file has 2";
  QString zeroMass = good;
  zeroMass.replace("2  6.0  0.006  2000.", "2  6.0  0.006  0.0");
  QTest::newRow("zero generalized mass") << zeroMass << "10"
                                         << "All"
                                         << "test.Mod:8:"
                                         << "generalized mass must be > 0";
  QString negFreq = good;
  negFreq.replace("1  2.5  0.008", "1  -2.5  0.008");
  QTest::newRow("negative frequency") << negFreq << "10"
                                      << "All"
                                      << "test.Mod:7:"
                                      << "frequency must be > 0";
  QString nanShape = good;
  nanShape.replace("2 20  0 0 0.5", "2 20  0 0 NaN");
  QTest::newRow("NaN shape") << nanShape << "10"
                             << "All"
                             << "test.Mod:16:"
                             << "not a finite number";
  QTest::newRow("missing modal file") << QString() << "10"
                                      << "All"
                                      << "v.Inp:32:"
                                      << "does not exist";
  QTest::newRow("selection picks no mode") << good << "10"
                                           << "Band 20 30 Hz"
                                           << "v.Inp:36:"
                                           << "picks no mode";
  QTest::newRow("selection lists a missing mode") << good << "10"
                                                  << "List 1 5"
                                                  << "v.Inp:36:"
                                                  << "no mode 5";
  QString unknownShapeNode = good;
  unknownShapeNode.replace("2 30  0 0 -0.3", "2 31  0 0 -0.3");
  QTest::newRow("shape at an unknown node") << unknownShapeNode << "10"
                                            << "All"
                                            << "test.Mod:17:"
                                            << "node 31";
}

// Each bad input: an error at its file and line, and no systems file written.
void TestFlexModes::badInput() {
  QFETCH(QString, modal);
  QFETCH(QString, nodes);
  QFETCH(QString, select);
  QFETCH(QString, where);
  QFETCH(QString, message);
  const std::string dir = test::freshTempDir("flex_bad");
  if (!modal.isEmpty()) test::writeFile(dir + "/test.Mod", modal.toStdString());
  test::writeFile(dir + "/v.Inp",
                  flexVehicleInp("test.Mod", nodes.toStdString(), select.toStdString()));
  BatchOptions o;
  o.datasets = {"Flexible pitch case"};
  const BatchResult r = runBatch(dir + "/v.Inp", o);
  QVERIFY(!r.ok);
  const std::string text = r.diagnostics.toString();
  bool found = false;
  for (const auto& d : r.diagnostics.all()) {
    const std::string f = d.format();
    if (d.severity == Severity::Error && f.find(where.toStdString()) != std::string::npos &&
        f.find(message.toStdString()) != std::string::npos)
      found = true;
  }
  QVERIFY2(found, text.c_str());
  QVERIFY(!r.saved);
  QVERIFY(!std::filesystem::exists(dir + "/v.Qdr"));
}

// The mode-selection tool: rank through a FLEX MODE SELECTION dataset, save a selection into the
// vehicle's Mode Selection line, and refuse (file unchanged) a selection that picks no mode.
void TestFlexModes::selectionSavedBack() {
  const std::string dir = test::freshTempDir("flex_save");
  test::writeFile(dir + "/test.Mod", modFile());
  const std::string sel =
      "FLEX MODE SELECTION ......\nRank the pitch case\nVehicle Title : Flexible pitch case\n"
      "Selection : Largest 1\n--------------------------------------------------------------\n";
  test::writeFile(dir + "/v.Inp", flexVehicleInp("test.Mod") + sel);
  Diagnostics d;
  InpFile inp = readInpFile(dir + "/v.Inp", d);
  FlexRanking r;
  QVERIFY2(rankModes(inp, "Rank the pitch case", "", r, d), d.toString().c_str());
  QCOMPARE(r.ranks.size(), size_t(2));
  QCOMPARE(r.vehicle.flex.modes.size(), size_t(1));
  const int top = r.ranks[0].rank == 1 ? 0 : 1;
  QVERIFY(r.ranks[top].selected && !r.ranks[1 - top].selected);
  // The dataset kind runs in a batch and writes nothing.
  BatchOptions o;
  o.datasets = {"Rank the pitch case"};
  const BatchResult br = runBatch(dir + "/v.Inp", o);
  QVERIFY2(br.ok, br.diagnostics.toString().c_str());
  QVERIFY(!br.saved);
  // Save "List 2" back; the vehicle then keeps mode 2 only.
  QVERIFY2(saveModeSelection(inp, dir + "/v.Inp", r, "List 2", d), d.toString().c_str());
  const std::string saved = test::readFile(dir + "/v.Inp");
  QVERIFY(saved.find("Mode Selection : List 2\n") != std::string::npos);
  InpFile again = readInpFile(dir + "/v.Inp", d);
  VehicleData v;
  QVERIFY(parseVehicleDataset(*again.find(kFlightVehicleKeyword, "Flexible pitch case"), v, d));
  QCOMPARE(v.flex.modes.size(), size_t(1));
  QCOMPARE(v.flex.modes[0].number, 2);
  // A selection that picks no mode: an error, the file unchanged.
  Diagnostics bad;
  QVERIFY(!saveModeSelection(again, dir + "/v.Inp", r, "Band 50 60 Hz", bad));
  QVERIFY(bad.toString().find("picks no mode") != std::string::npos);
  QCOMPARE(test::readFile(dir + "/v.Inp"), saved);
}

QTEST_GUILESS_MAIN(TestFlexModes)
#include "test_flex_modes.moc"
