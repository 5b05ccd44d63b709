#include <random>

#include "common/diagnostics.hpp"
#include "linear/state_space.hpp"
#include "linear/transfer_function.hpp"
#include "random_systems.hpp"
#include "test_support.hpp"

using namespace maxq;
using Eigen::MatrixXd;

namespace {
MatrixXd m1(double v) { return MatrixXd::Constant(1, 1, v); }
StateSpace firstOrder(double pole, double gain, const std::string& title) {
  // gain / (s + pole)
  return makeStateSpace(m1(-pole), m1(1.0), m1(gain), m1(0.0), title);
}
std::string errorText(const std::function<void()>& f) {
  try {
    f();
  } catch (const MaxqError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

class TestStateSpace : public QObject {
  Q_OBJECT
 private slots:
  void stateSpaceValidateFillsDefaultNames();
  void stateSpaceBadSizeNamesMatrixAndSizes();
  void stateSpaceOpsSeriesHandCase();
  void stateSpaceOpsSeriesWithFeedthrough();
  void stateSpaceOpsSeriesSizeMismatchNamesBoth();
  void stateSpaceOpsParallelHandCase();
  void stateSpaceOpsFeedbackHandCases();
  void stateSpaceOpsFeedbackAlgebraicLoop();
  void stateSpaceOpsFeedbackSingularLoopMessage();
  void stateSpaceOpsFeedbackSizeMismatch();
  void stateSpaceOpsAppendSelectScale();
};

void TestStateSpace::stateSpaceValidateFillsDefaultNames() {
  StateSpace s = makeStateSpace(Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Ones(2, 1),
                                Eigen::MatrixXd::Ones(3, 2), Eigen::MatrixXd::Zero(3, 1), "g");
  MAXQ_VERIFY_EQ(s.states.size(), 2u);
  MAXQ_VERIFY_EQ(s.states[1].name, "x2");
  MAXQ_VERIFY_EQ(s.inputs[0].name, "u1");
  MAXQ_VERIFY_EQ(s.outputs[2].name, "y3");
}

void TestStateSpace::stateSpaceBadSizeNamesMatrixAndSizes() {
  try {
    makeStateSpace(Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Ones(3, 1),
                   Eigen::MatrixXd::Ones(1, 2), Eigen::MatrixXd::Zero(1, 1), "plant");
    QFAIL("expected MaxqError");
  } catch (const MaxqError& e) {
    MAXQ_VERIFY_NE(std::string(e.what()).find("matrix B is 3x1, expected 2x1"), std::string::npos,
                   e.what());
    MAXQ_VERIFY_NE(std::string(e.what()).find("'plant'"), std::string::npos);
  }
}

void TestStateSpace::stateSpaceOpsSeriesHandCase() {
  StateSpace g1 = firstOrder(1.0, 1.0, "G1"), g2 = firstOrder(3.0, 2.0, "G2");
  g1.inputs[0] = {"cmd", "rad"};
  g1.states[0].name = "a";
  g2.outputs[0] = {"out", "deg"};
  g2.states[0].name = "b";
  StateSpace s = series(g1, g2);  // 2 / ((s+1)(s+3))
  MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << -1, 0, 1, -3;
  B << 1, 0;
  C << 0, 2;
  MAXQ_VERIFY_MATRIX_NEAR(s.A, A, 0);
  MAXQ_VERIFY_MATRIX_NEAR(s.B, B, 0);
  MAXQ_VERIFY_MATRIX_NEAR(s.C, C, 0);
  MAXQ_VERIFY_MATRIX_NEAR(s.D, m1(0), 0);
  MAXQ_VERIFY_EQ(s.inputs[0], (Signal{"cmd", "rad"}));
  MAXQ_VERIFY_EQ(s.outputs[0], (Signal{"out", "deg"}));
  MAXQ_VERIFY_EQ(s.states[0].name, "a");
  MAXQ_VERIFY_EQ(s.states[1].name, "b");
  MAXQ_VERIFY_NEAR(std::abs(evaluate(s, {0.0, 0.0})(0, 0) - 2.0 / 3.0), 0.0, 1e-15);
}

void TestStateSpace::stateSpaceOpsSeriesWithFeedthrough() {
  // g1 = 2 (static), g2 = (s+2)/(s+1) = 1 + 1/(s+1)
  StateSpace g1 = staticGain(m1(2.0), "K");
  StateSpace g2 = makeStateSpace(m1(-1), m1(1), m1(1), m1(1), "lead");
  StateSpace s = series(g1, g2);
  for (std::complex<double> z : {std::complex<double>(0, 0.5), std::complex<double>(1, 2)})
    MAXQ_VERIFY_NEAR(std::abs(evaluate(s, z)(0, 0) - 2.0 * (z + 2.0) / (z + 1.0)), 0.0, 1e-14);
}

void TestStateSpace::stateSpaceOpsSeriesSizeMismatchNamesBoth() {
  std::mt19937 rng(7);
  StateSpace act = test::randomSystem(rng, 2, 3, 42, "Actuators");
  StateSpace veh = test::randomSystem(rng, 2, 43, 5, "Vehicle");
  MAXQ_VERIFY_EQ(errorText([&] { series(act, veh); }),
                 "error: series: 'Actuators' has 42 outputs but 'Vehicle' has 43 inputs");
}

void TestStateSpace::stateSpaceOpsParallelHandCase() {
  StateSpace p = parallel(firstOrder(1, 1, "a"), firstOrder(3, 2, "b"));
  MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << -1, 0, 0, -3;
  B << 1, 1;
  C << 1, 2;
  MAXQ_VERIFY_MATRIX_NEAR(p.A, A, 0);
  MAXQ_VERIFY_MATRIX_NEAR(p.B, B, 0);
  MAXQ_VERIFY_MATRIX_NEAR(p.C, C, 0);
  MAXQ_VERIFY_EQ(
      errorText([&] { parallel(firstOrder(1, 1, "a"), staticGain(MatrixXd::Ones(2, 1), "k")); }),
      "error: parallel: 'a' has 1 input and 1 output but 'k' has 1 input and 2 outputs");
}

void TestStateSpace::stateSpaceOpsFeedbackHandCases() {
  StateSpace integ = makeStateSpace(m1(0), m1(1), m1(1), m1(0), "1/s");
  StateSpace neg = feedback(integ, staticGain(m1(2.0), "k"));  // 1/(s+2)
  MAXQ_VERIFY_DOUBLE_EQ(neg.A(0, 0), -2.0);
  MAXQ_VERIFY_DOUBLE_EQ(neg.B(0, 0), 1.0);
  MAXQ_VERIFY_DOUBLE_EQ(neg.C(0, 0), 1.0);
  StateSpace pos = feedback(integ, m1(2.0), +1.0);  // 1/(s-2)
  MAXQ_VERIFY_DOUBLE_EQ(pos.A(0, 0), 2.0);
  // Dynamic feedback path: G = 1/(s+1), H = 1/(s+3), T = G/(1+GH) = (s+3)/((s+1)(s+3)+1)
  StateSpace t = feedback(firstOrder(1, 1, "G"), firstOrder(3, 1, "H"));
  for (std::complex<double> z : {std::complex<double>(0, 0), std::complex<double>(0.2, 1.5)})
    MAXQ_VERIFY_NEAR(std::abs(evaluate(t, z)(0, 0) - (z + 3.0) / ((z + 1.0) * (z + 3.0) + 1.0)), 0,
                     1e-14);
  MAXQ_VERIFY_EQ(t.nstates(), 2);
}

void TestStateSpace::stateSpaceOpsFeedbackAlgebraicLoop() {
  // y = 2 (r - 0.25 y) => y = 4/3 r; with a dynamic part too: g = 2 + 1/(s+1)
  StateSpace g = makeStateSpace(m1(-1), m1(1), m1(1), m1(2), "g");
  StateSpace t = feedback(g, staticGain(m1(0.25), "h"));
  for (std::complex<double> z : {std::complex<double>(0, 0), std::complex<double>(0, 3)}) {
    std::complex<double> gz = 2.0 + 1.0 / (z + 1.0);
    MAXQ_VERIFY_NEAR(std::abs(evaluate(t, z)(0, 0) - gz / (1.0 + 0.25 * gz)), 0, 1e-14);
  }
}

void TestStateSpace::stateSpaceOpsFeedbackSingularLoopMessage() {
  StateSpace g = staticGain(m1(1.0), "g"), h = staticGain(m1(1.0), "h");
  MAXQ_VERIFY_EQ(errorText([&] { feedback(g, h, +1.0); }),
                 "error: feedback: algebraic loop is singular (I - sign*D_g*D_h is not invertible, "
                 "rcond=0) for 'g' with 'h', sign 1");
}

void TestStateSpace::stateSpaceOpsFeedbackSizeMismatch() {
  StateSpace g = staticGain(MatrixXd::Ones(2, 3), "plant"),
             h = staticGain(MatrixXd::Ones(2, 2), "ctrl");
  MAXQ_VERIFY_EQ(
      errorText([&] { feedback(g, h); }),
      "error: feedback: 'plant' has 3 inputs and 2 outputs but the feedback path 'ctrl' has "
      "2 inputs and 2 outputs (it needs 2 inputs and 3 outputs)");
}

void TestStateSpace::stateSpaceOpsAppendSelectScale() {
  std::mt19937 rng(11);
  StateSpace a = test::randomSystem(rng, 2, 1, 2, "a"), b = test::randomSystem(rng, 3, 2, 1, "b");
  StateSpace ab = append(a, b);
  MAXQ_VERIFY_EQ(ab.nstates(), 5);
  MAXQ_VERIFY_EQ(ab.ninputs(), 3);
  MAXQ_VERIFY_EQ(ab.noutputs(), 3);
  MAXQ_VERIFY_MATRIX_NEAR(ab.A.bottomRightCorner(3, 3), b.A, 0);
  QVERIFY(ab.A.topRightCorner(2, 3).isZero(0));
  QVERIFY(ab.D.topRightCorner(2, 2).isZero(0));
  MAXQ_VERIFY_EQ(ab.inputs[1].name, "b.u1");
  MAXQ_VERIFY_EQ(ab.outputs[2].name, "b.y1");

  StateSpace sel = selectOutputs(selectInputs(ab, {2, 0}), {2});
  MAXQ_VERIFY_EQ(sel.inputs[0].name, "b.u2");
  MAXQ_VERIFY_EQ(sel.inputs[1].name, "a.u1");
  MAXQ_VERIFY_EQ(sel.outputs[0].name, "b.y1");
  MAXQ_VERIFY_MATRIX_NEAR(sel.B.col(0), ab.B.col(2), 0);
  MAXQ_VERIFY_MATRIX_NEAR(sel.D, (MatrixXd{{ab.D(2, 2), ab.D(2, 0)}}), 0);
  MAXQ_VERIFY_EQ(
      errorText([&] { selectInputs(ab, {3}); }),
      "error: selectInputs: 'a, b' has 3 inputs, input 4 does not exist (0-based index 3)");

  Eigen::Vector3d s(2, 3, 4);
  StateSpace si = scaleInputs(ab, s), so = scaleOutputs(ab, s);
  MAXQ_VERIFY_MATRIX_NEAR(si.B, ab.B * s.asDiagonal(), 0);
  MAXQ_VERIFY_MATRIX_NEAR(si.D, ab.D * s.asDiagonal(), 0);
  MAXQ_VERIFY_MATRIX_NEAR(so.C, s.asDiagonal() * ab.C, 0);
  MAXQ_VERIFY_MATRIX_NEAR(so.D, s.asDiagonal() * ab.D, 0);
  MAXQ_VERIFY_EQ(errorText([&] { scaleOutputs(ab, Eigen::Vector2d(1, 1)); }),
                 "error: scaleOutputs: 'a, b' has 3 outputs but 2 scale factors were given");
}

QTEST_GUILESS_MAIN(TestStateSpace)
#include "test_state_space.moc"
