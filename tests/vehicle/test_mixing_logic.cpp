// Mixing logic (check U10, docs/model.md#verification-testsvehicle): identity check, normalized throttle columns, engine-out rows, rank loss.

#include <cmath>

#include "example_vehicles.hpp"
#include "test_support.hpp"
#include "vehicle/mixing_logic.hpp"
#include "vehicle/vehicle_model.hpp"

using namespace maxq;
using maxq::test::exampleVehicle;

namespace {
VehicleData rigidOnly(bool engineOut) {
  VehicleData v = exampleVehicle(engineOut, 0);  // no slosh
  v.options.tailWagsDog = false;
  v.options.nozzleMassMoment = false;
  return v;
}
}  // namespace

class TestMixingLogic : public QObject {
  Q_OBJECT
 private slots:
  void u10_IdentityNominal();
  void checkNearIdentityWithSlosh();
  void u10_EngineOutRowsVanish();
  void unreachableDirectionIsNamed();
  void sixDirections();
};

// U10: C_pqr B(:, 1:24) K = I with slosh, TWD and nozzle-mass terms off (aero on: without
// alphadot derivatives it does not enter the instantaneous angular acceleration).
void TestMixingLogic::u10_IdentityNominal() {
  VehicleData v = rigidOnly(false);
  MixingOptions opt;
  opt.matrixName = "ThVC";
  MixingLogic mix = computeMixingLogic(v, opt);
  MAXQ_VERIFY_EQ(mix.K.rows(), 24);
  MAXQ_VERIFY_EQ(mix.K.cols(), 3);
  StateSpace g = buildVehicleModel(v);
  const Eigen::MatrixXd check = g.B.topRows(3).leftCols(24) * mix.K;  // rows p q r of B = wdot
  MAXQ_VERIFY_MATRIX_NEAR(check, Eigen::Matrix3d::Identity(), 1e-12);
  MAXQ_VERIFY_MATRIX_NEAR(mix.check, Eigen::Matrix3d::Identity(), 1e-12);
  MAXQ_VERIFY_EQ(mix.rows[0].name, "dpc_1");
  MAXQ_VERIFY_EQ(mix.rows[9].name, "dyc_1");
  MAXQ_VERIFY_EQ(mix.rows[18].name, "thrc_4");
  MAXQ_VERIFY_EQ(mix.effectorInputs[18], "thr_4");
  MAXQ_VERIFY_EQ(mix.cols[1].name, "qdot_cmd");

  // Throttle rows separately: the throttle part of K fed to the normalized model must
  // produce the same moments as T_nom * (per-pound effectiveness) * K_thr.
  Eigen::Matrix3d I = v.mass.inertiaTensor();
  Eigen::MatrixXd perPound(3, 6);
  for (int k = 0; k < 6; ++k) {
    const Engine& e = v.engines[3 + k];
    const double E = e.elevationDeg * M_PI / 180, Az = e.azimuthDeg * M_PI / 180;
    Eigen::Vector3d d(std::cos(E) * std::cos(Az), std::cos(E) * std::sin(Az), -std::sin(E));
    perPound.col(k) = I.inverse() * (e.gimbal - v.mass.cg).cross(d);
    MAXQ_VERIFY_NEAR((g.B.col(18 + k).head(3) - e.thrustNominal * perPound.col(k)).norm(), 0.0,
                     1e-12 * g.B.col(18 + k).head(3).norm());
  }
  const Eigen::MatrixXd thrPart = g.B.topRows(3).middleCols(18, 6) * mix.K.middleRows(18, 6);
  Eigen::MatrixXd viaPound = perPound * (0.96097e6 * mix.K.middleRows(18, 6));
  MAXQ_VERIFY_MATRIX_NEAR(thrPart, viaPound, 1e-12);
  // Throttle demand per unit yaw acceleration stays within the +-0.45 range for ~0.5 rad/s^2.
  MAXQ_VERIFY_LT(mix.K.middleRows(18, 6).col(2).cwiseAbs().maxCoeff() * 0.05, 0.45);
  // Weighted minimum norm: every effector column j is used in proportion to u_max,j^2.
  Eigen::MatrixXd Kw =
      mix.uMax.cwiseInverse().asDiagonal() * mix.K;  // = (B_c S)^+ : rows in range of (B_c S)^T
  Eigen::MatrixXd BS = mix.effectiveness * mix.uMax.asDiagonal();
  Eigen::MatrixXd proj = BS.transpose() * (BS * BS.transpose()).inverse() * BS;
  MAXQ_VERIFY_MATRIX_NEAR(proj * Kw, Kw, 1e-10);
}

// With slosh and TWD on the check matrix is only near the identity (slosh mass coupling).
void TestMixingLogic::checkNearIdentityWithSlosh() {
  VehicleData v = exampleVehicle(false, 6);
  v.options.nozzleMassMoment = true;
  MixingLogic mix = computeMixingLogic(v);
  const double dev = (mix.check - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  MAXQ_VERIFY_GT(dev, 1e-6);
  MAXQ_VERIFY_LT(dev, 0.2);
  // The rigid effectiveness with the displaced-nozzle-mass term on is exact: B_c K = I.
  MAXQ_VERIFY_MATRIX_NEAR(mix.effectiveness * mix.K, Eigen::Matrix3d::Identity(), 1e-12);
}

// U10 engine-out: engine 9 at ~0 thrust -> its rows of K vanish; with the literal weight
// ((T_max - T_nom)/T_nom)^2 and no zeroing they explode while B K = I still holds.
void TestMixingLogic::u10_EngineOutRowsVanish() {
  VehicleData v = rigidOnly(true);
  QVERIFY(v.engines[8].failed());
  MixingLogic mix = computeMixingLogic(v);
  const double kmax = mix.K.cwiseAbs().maxCoeff();
  for (int row : {8, 17, 23})  // dpc_9, dyc_9, thrc_9
    MAXQ_VERIFY_LT(mix.K.row(row).cwiseAbs().maxCoeff(), 1e-4 * kmax, mix.rows[row].name);
  StateSpace g = buildVehicleModel(v);
  MAXQ_VERIFY_MATRIX_NEAR(g.B.topRows(3).leftCols(24) * mix.K, Eigen::Matrix3d::Identity(), 1e-12);
  // Healthy engines keep working and take over.
  MAXQ_VERIFY_GT(mix.K.row(22).cwiseAbs().maxCoeff(), 1e-3 * kmax);  // thrc_8

  MixingOptions literal;
  literal.throttleRange = ThrottleRange::UpOnlyLiteral;
  literal.zeroFailedEngines = false;
  MixingLogic bad = computeMixingLogic(v, literal);
  MAXQ_VERIFY_MATRIX_NEAR(g.B.topRows(3).leftCols(24) * bad.K, Eigen::Matrix3d::Identity(), 1e-8);
  MAXQ_VERIFY_GT(bad.K.row(23).cwiseAbs().maxCoeff(),
                 0.5 * bad.K.cwiseAbs().maxCoeff());  // dead throttle dominates
  // ~7e6 (dT/T_nom per rad/s^2): far outside any throttle's range [-1, +0.45]; useless.
  MAXQ_VERIFY_GT(bad.K.row(23).cwiseAbs().maxCoeff(), 1e4);
}

// A single engine on the axis cannot roll: the roll direction is named.
void TestMixingLogic::unreachableDirectionIsNamed() {
  VehicleData v = maxq::test::pitchCase(false, false);
  try {
    computeMixingLogic(v);
    QFAIL("expected MaxqError");
  } catch (const MaxqError& e) {
    MAXQ_VERIFY_NE(std::string(e.what()).find("direction Roll"), std::string::npos, e.what());
  }
  MixingOptions py;
  py.directions = {MixingDirection::Pitch, MixingDirection::Yaw};
  MixingLogic mix = computeMixingLogic(v, py);
  MAXQ_VERIFY_MATRIX_NEAR(mix.check, Eigen::Matrix2d::Identity(), 1e-12);
  // Pitch and Az from one engine deflection are dependent: rank loss names both.
  py.directions = {MixingDirection::Pitch, MixingDirection::Az};
  try {
    computeMixingLogic(v, py);
    QFAIL("expected MaxqError");
  } catch (const MaxqError& e) {
    MAXQ_VERIFY_NE(std::string(e.what()).find("Pitch"), std::string::npos, e.what());
    MAXQ_VERIFY_NE(std::string(e.what()).find("Az"), std::string::npos, e.what());
  }
  py.directions = {MixingDirection::Pitch, MixingDirection::Pitch};
  QVERIFY_THROWS_EXCEPTION(MaxqError, computeMixingLogic(v, py));
}

// Translational directions: roll, pitch, yaw plus Ay, Az with the 9-engine vehicle.
void TestMixingLogic::sixDirections() {
  VehicleData v = rigidOnly(false);
  MixingOptions opt;
  opt.directions = {MixingDirection::Roll, MixingDirection::Pitch, MixingDirection::Yaw,
                    MixingDirection::Ax,   MixingDirection::Ay,    MixingDirection::Az};
  MixingLogic mix = computeMixingLogic(v, opt);
  MAXQ_VERIFY_EQ(mix.K.cols(), 6);
  MAXQ_VERIFY_MATRIX_NEAR(mix.check, Eigen::MatrixXd::Identity(6, 6), 1e-9);
  StateSpace s = mix.toStateSpace();
  MAXQ_VERIFY_EQ(s.nstates(), 0);
  MAXQ_VERIFY_EQ(s.inputs[3].name, "Ax_cmd");
  NamedMatrix nm = mix.toNamedMatrix();
  MAXQ_VERIFY_EQ(nm.rowNames.size(), 24u);
}

QTEST_GUILESS_MAIN(TestMixingLogic)
#include "test_mixing_logic.moc"
