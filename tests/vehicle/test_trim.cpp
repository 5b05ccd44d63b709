// Trim and static performance (core/vehicle/trim.hpp) against independent truth: a symmetric
// two-engine vehicle solved by hand, an infeasible one whose residual and binding limits follow
// exactly, an axis without authority, the mixing-logic identity (no limit binding: u = -K a_0),
// and GNU Octave's qp on the same problem (a direct equality-constrained solve where no limit
// binds, a bounded least-squares solve where one does).
#include <QtTest/QtTest>

#include <cmath>
#include <fstream>

#include "test_support.hpp"
#include "vehicle/mixing_logic.hpp"
#include "vehicle/trim.hpp"
#include "vehicle/vehicle_model.hpp"

using namespace maxq;

namespace {

constexpr double kD2r = M_PI / 180.0;

// Two identical engines (T, gimbal limits +-lim deg in pitch and yaw, no throttle) at
// l = (-L, +-w, h) from the CG, thrust along x, aero pitch moment Cm_alpha alpha0 about the CG.
VehicleData twoEngineVehicle(double T, double L, double w, double h, double limDeg,
                             double cmAlpha = 0.0, double alphaDeg = 0.0) {
  VehicleData v;
  v.title = "Two-engine test vehicle";
  v.mass.mass = 50000.0;
  v.mass.gravity = 32.174;
  v.mass.Ixx = 2.0e7;
  v.mass.Iyy = 1.5e8;
  v.mass.Izz = 1.6e8;
  v.mass.cg = {-50.0, 0.0, 0.0};
  v.flight.velocity = 1200.0;
  v.flight.dynamicPressure = 600.0;
  v.flight.thetaDeg = 60.0;
  v.flight.alphaDeg = alphaDeg;
  v.aero.S = 500.0;
  v.aero.c = v.aero.b = 25.0;
  v.aero.mrc = v.mass.cg;
  v.aero.cmAlpha = cmAlpha;
  for (int k = 0; k < 2; ++k) {
    Engine e;
    e.name = k == 0 ? "Left" : "Right";
    e.thrustNominal = e.thrustMax = T;
    e.gimbal = v.mass.cg + Eigen::Vector3d(-L, k == 0 ? -w : w, h);
    e.maxPitchDeg = e.maxYawDeg = limDeg;
    v.engines.push_back(e);
  }
  v.flight.Ax = 0.9 * 2.0 * T / v.mass.mass;  // drag 10 % of the thrust
  return v;
}

}  // namespace

class TestTrim : public QObject {
  Q_OBJECT
 private slots:
  // Moments (d = x): M_y = sum T l_z = 2 T h; a pitch deflection dp_i adds T l_x = -T L and
  // roll -T l_y; yaw deflections add roll -T h and yaw -T L each. With equal weights the
  // minimum-norm trim is dp_1 = dp_2 = (2 T h + M_aero) / (2 T L), dy = 0.
  void symmetricTwoEngineClosedForm() {
    const double T = 400000.0, L = 60.0, w = 6.0, h = 1.5, cm = 0.004, al = 2.0;
    VehicleData v = twoEngineVehicle(T, L, w, h, 6.0, cm, al);
    // The axial aero force acts at the MRC = CG: no moment. Aero pitch moment qbar S c Cm.
    const double Ma = v.flight.dynamicPressure * v.aero.S * v.aero.c * cm * al;  // per deg * deg
    const TrimResult r = computeTrim(v);
    QVERIFY(r.feasible);
    QVERIFY(r.binding.empty());
    MAXQ_VERIFY_REL_NEAR(r.thrustMoment.y(), 2.0 * T * h, 1e-14);
    MAXQ_VERIFY_REL_NEAR(r.aeroMoment.y(), Ma, 1e-12);
    const double dp = (2.0 * T * h + Ma) / (2.0 * T * L);
    QCOMPARE(r.effectors.size(), size_t(4));
    QCOMPARE(QString::fromStdString(r.effectors[0].name), QString("dp_1"));
    MAXQ_VERIFY_REL_NEAR(r.effectors[0].value, dp, 1e-12);
    MAXQ_VERIFY_REL_NEAR(r.effectors[1].value, dp, 1e-12);
    MAXQ_VERIFY_NEAR(r.effectors[2].value, 0.0, 1e-15);
    MAXQ_VERIFY_NEAR(r.effectors[3].value, 0.0, 1e-15);
    MAXQ_VERIFY_REL_NEAR(r.effectors[0].fraction, dp / (6.0 * kD2r), 1e-12);
    MAXQ_VERIFY_REL_NEAR(r.effectors[0].displayValue(), dp / kD2r, 1e-12);
    MAXQ_VERIFY_NEAR(r.residualMoment.norm(), 0.0, 1e-6);  // ft-lb, of 1.2e6
    // Authority through the mixing logic, closed form: pitch about the trim, both engines
    // deflecting together: qdot = -2 T L ddp / Iyy until dp reaches +-lim.
    const double lim = 6.0 * kD2r, Iyy = v.mass.Iyy;
    MAXQ_VERIFY_REL_NEAR(r.authority[1].pos, 2.0 * T * L * (lim + dp) / Iyy, 1e-10);
    MAXQ_VERIFY_REL_NEAR(r.authority[1].neg, 2.0 * T * L * (lim - dp) / Iyy, 1e-10);
    // Yaw: both yaw gimbals together (roll from them cancelled by differential pitch gimbal
    // within the weights), attainable bound without mixing: 2 T L lim / Izz each way.
    MAXQ_VERIFY_REL_NEAR(r.authority[2].attainablePos, 2.0 * T * L * lim / v.mass.Izz, 1e-12);
    MAXQ_VERIFY_REL_NEAR(r.authority[2].attainableNeg, 2.0 * T * L * lim / v.mass.Izz, 1e-12);
  }

  // Pitch limit half of what trim needs: both pitch gimbals bind at +lim, the residual is
  // 2 T h - 2 T L lim exactly, roll and yaw stay balanced; infeasible is a result.
  void infeasibleExactResidual() {
    const double T = 400000.0, L = 60.0, w = 6.0, h = 1.5;
    const double limDeg = 0.5 * (h / L) / kD2r;
    VehicleData v = twoEngineVehicle(T, L, w, h, limDeg);
    const TrimResult r = computeTrim(v);
    QVERIFY(!r.feasible);
    QCOMPARE(r.binding.size(), size_t(2));
    QCOMPARE(QString::fromStdString(r.binding[0]), QString("dp_1"));
    QCOMPARE(QString::fromStdString(r.binding[1]), QString("dp_2"));
    const double lim = limDeg * kD2r;
    MAXQ_VERIFY_REL_NEAR(r.residualMoment.y(), 2.0 * T * h - 2.0 * T * L * lim, 1e-12);
    MAXQ_VERIFY_NEAR(r.residualMoment.x(), 0.0, 1e-6);
    MAXQ_VERIFY_NEAR(r.residualMoment.z(), 0.0, 1e-6);
    QCOMPARE(r.effectors[0].fraction, 1.0);
    QVERIFY(r.effectors[0].binding);
    // dp at +lim: a positive pitch demand (dp decreasing) has the full travel, a negative none.
    MAXQ_VERIFY_NEAR(r.authority[1].neg, 0.0, 1e-15);
    MAXQ_VERIFY_REL_NEAR(r.authority[1].pos, 2.0 * T * L * 2.0 * lim / v.mass.Iyy, 1e-10);
    bool noted = false;
    for (const auto& n : r.notes) noted |= n.find("trim infeasible") != std::string::npos;
    QVERIFY(noted);
  }

  // Zero yaw limits on every engine: a result "no authority in yaw", not a crash. A yaw moment
  // (engines offset in y by different amounts) stays as residual.
  void noAuthorityInYaw() {
    VehicleData v = twoEngineVehicle(400000.0, 60.0, 6.0, 0.0, 5.0);
    for (auto& e : v.engines) e.maxYawDeg = 0.0;
    v.engines[1].gimbal.y() += 1.0;  // yaw moment -T * 1 ft
    const TrimResult r = computeTrim(v);
    QVERIFY(!r.feasible);
    QVERIFY(!r.authority[2].hasAuthority);
    QCOMPARE(r.authority[2].pos, 0.0);
    QCOMPARE(r.authority[2].neg, 0.0);
    bool noted = false;
    for (const auto& n : r.notes) noted |= n.rfind("no authority in yaw", 0) == 0;
    QVERIFY(noted);
    MAXQ_VERIFY_REL_NEAR(r.residualMoment.z(), -400000.0 * 1.0, 1e-12);
    QVERIFY(r.authority[1].hasAuthority);
  }

  // Where no limit binds, the trim is the mixing logic applied to the untrimmed acceleration:
  // u = -K a_0 (the weights are the mixing logic's own).
  void agreesWithMixingLogic() {
    VehicleData v = twoEngineVehicle(400000.0, 60.0, 6.0, 0.8, 6.0, 0.003, 1.0);
    v.engines[1].gimbal += Eigen::Vector3d(-1.0, 0.3, -0.2);  // break the symmetry
    v.engines[0].maxYawDeg = 3.0;
    const TrimResult r = computeTrim(v);
    QVERIFY(r.feasible);
    QVERIFY(r.binding.empty());
    const MixingLogic mix = computeMixingLogic(v);
    const Eigen::Vector3d a0 = v.mass.inertiaTensor().ldlt().solve(r.thrustMoment + r.aeroMoment);
    const Eigen::VectorXd uk = -mix.K * a0;
    Eigen::VectorXd u(uk.size());
    for (int j = 0; j < uk.size(); ++j) u(j) = r.effectors[j].value;
    MAXQ_VERIFY_MATRIX_NEAR(u, uk, 1e-12);
  }

  // Force trim: the two pitch gimbals that zero the pitch moment (sum dp = 2 h / L) also give
  // F_z = -T sum dp; with the sensed Az equal to that specific force the force rows are met too
  // (feasible, residual force 0); with Az = 0 they cannot be (4 effectors, 5 rows) and the trim
  // reports a nonzero residual force instead.
  void forceTrim() {
    const double T = 400000.0, L = 60.0, w = 6.0, h = 1.5;
    VehicleData v = twoEngineVehicle(T, L, w, h, 6.0);
    v.flight.Az = -T * (2.0 * h / L) / v.mass.mass;
    TrimOptions opt;
    opt.trimForces = true;
    const TrimResult r = computeTrim(v, opt);
    QVERIFY(r.feasible);
    QVERIFY(r.forcesTrimmed);
    MAXQ_VERIFY_REL_NEAR(r.effectors[0].value, h / L, 1e-12);
    MAXQ_VERIFY_NEAR(r.residualForce.norm(), 0.0, 1e-6);
    MAXQ_VERIFY_NEAR(r.residualMoment.norm(), 0.0, 1e-5);
    v.flight.Az = 0.0;
    const TrimResult r0 = computeTrim(v, opt);
    QVERIFY(!r0.feasible);
    QVERIFY(std::abs(r0.residualForce.y()) > 1.0);
  }

  // A small bounded least-squares problem with a known answer.
  void boundedLeastSquaresKnown() {
    Eigen::MatrixXd A(1, 2);
    A << 1.0, 1.0;
    Eigen::VectorXd b(1);
    b << 3.0;
    const Eigen::VectorXd lo = -Eigen::VectorXd::Ones(2), hi = Eigen::VectorXd::Ones(2);
    const Eigen::VectorXd z = boundedLeastSquares(A, b, lo, hi);
    MAXQ_VERIFY_NEAR(z(0), 1.0, 0.0);
    MAXQ_VERIFY_NEAR(z(1), 1.0, 0.0);
    Eigen::VectorXd b2(1);
    b2 << 1.5;
    Eigen::VectorXd lo2 = lo, hi2 = hi;
    hi2(0) = 0.25;  // z0 binds at 0.25, z1 takes the rest
    const Eigen::VectorXd z2 = boundedLeastSquares(A, b2, lo2, hi2);
    MAXQ_VERIFY_NEAR(z2(0), 0.25, 1e-15);
    MAXQ_VERIFY_NEAR(z2(1), 1.0, 1e-15);  // 1.25 wanted, limited at 1: residual 0.25
  }

  // Octave's qp on the normalized problem. Feasible: min |z|^2 s.t. N z = b, -1 <= z <= 1.
  // Infeasible (one limit binds): min |N z - b|^2 + mu |z|^2 in the box (same mu as ours).
  void octaveCrossCheck_data() {
    QTest::addColumn<double>("limitDeg");
    QTest::addColumn<bool>("feasible");
    QTest::newRow("no limit binds (direct solve)") << 6.0 << true;
    QTest::newRow("pitch limits bind (bounded least squares)") << 0.4 << false;
  }
  void octaveCrossCheck() {
    QFETCH(double, limitDeg);
    QFETCH(bool, feasible);
    VehicleData v = twoEngineVehicle(400000.0, 60.0, 6.0, 0.8, 6.0, 0.003, 1.0);
    v.engines[1].gimbal += Eigen::Vector3d(-1.0, 0.3, -0.2);
    v.engines[0].maxYawDeg = 3.0;
    v.engines[0].maxPitchDeg = v.engines[1].maxPitchDeg = limitDeg;
    TrimOptions opt;
    const TrimResult r = computeTrim(v, opt);
    QCOMPARE(r.feasible, feasible);
    // The normalized problem, built independently from the effectiveness.
    const Eigen::VectorXd S = effectorAuthority(v);
    const Eigen::MatrixXd Bc = rigidEffectiveness(v).topRows(3);
    const Eigen::MatrixXd BS = Bc * S.asDiagonal();
    const Eigen::VectorXd rn = BS.rowwise().norm();
    const Eigen::MatrixXd N = rn.cwiseInverse().asDiagonal() * BS;
    const Eigen::Vector3d a0 = v.mass.inertiaTensor().ldlt().solve(r.thrustMoment + r.aeroMoment);
    const Eigen::VectorXd b = -(a0.array() / rn.array()).matrix();
    const std::string dir =
        test::freshTempDir(std::string("trim_octave_") + (feasible ? "a" : "b"));
    test::writeAsciiMatrix(dir + "/N.txt", N);
    test::writeAsciiMatrix(dir + "/b.txt", b);
    std::ostringstream script;
    script << "N = load('N.txt'); b = load('b.txt'); n = columns(N);\n"
           << "lb = -ones(n,1); ub = ones(n,1);\n";
    if (feasible)
      script << "[z, obj, info] = qp(zeros(n,1), eye(n), zeros(n,1), N, b, lb, ub);\n";
    else
      script << "mu = " << opt.regularization << ";\n"
             << "[z, obj, info] = qp(zeros(n,1), N'*N + mu*eye(n), -N'*b, [], [], lb, ub);\n";
    script << "if info.info != 0, error('qp failed %d', info.info); end\n"
           << "save('-ascii', '-double', 'z.txt', 'z');\n";
    MAXQ_RUN_OCTAVE(run, script.str(), dir);
    const Eigen::MatrixXd zo = test::readAsciiMatrix(dir + "/z.txt");
    Eigen::VectorXd zm(S.size());
    for (int j = 0; j < S.size(); ++j) zm(j) = r.effectors[j].fraction;
    MAXQ_VERIFY_MATRIX_NEAR(zm, Eigen::VectorXd(zo.col(0)), feasible ? 1e-8 : 1e-6);
  }
};

QTEST_GUILESS_MAIN(TestTrim)
#include "test_trim.moc"
