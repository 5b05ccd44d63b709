#include <chrono>
#include <iostream>
#include <random>

#include "common/diagnostics.hpp"
#include "linear/interconnect.hpp"
#include "linear/transfer_function.hpp"
#include "random_systems.hpp"
#include "test_support.hpp"

using namespace maxq;
using Eigen::MatrixXd;
using cd = std::complex<double>;

namespace {
MatrixXd m1(double v) { return MatrixXd::Constant(1, 1, v); }
std::string errorText(const std::function<void()>& f) {
  try {
    f();
  } catch (const MaxqError& e) {
    return e.what();
  }
  return "(no error)";
}
const SourceLocation kAt{"Multi-Eng-RLB.Inp", 212};
}  // namespace

class TestInterconnect : public QObject {
  Q_OBJECT
 private slots:
  void unityFeedbackAroundIntegrator();
  void solvableAlgebraicLoopWithDirectPath();
  void singularLoopListsTheBlocks();
  void connectErrorsNameBothEndsAndSizes();
  void connectByNameAndIndex();
  void stateNamesPrefixedOnlyOnCollisionAndNotes();
  void matrixLinksEqualSeriesWithStaticGain();
  void exampleSizedClosedLoopIsFast();
};

void TestInterconnect::unityFeedbackAroundIntegrator() {
  Interconnection ic;
  const int p = ic.addBlock(realize({{1.0}, {1.0, 0.0}}, "P"), "P");
  const int r = ic.addInput({"r", "rad"});
  ic.feedInput(r, p, 0);
  ic.connect(p, 0, p, 0, -1.0);
  ic.addOutput({"y", "rad"}, p, 0);
  StateSpace t = ic.build("loop");
  MAXQ_VERIFY_DOUBLE_EQ(t.A(0, 0), -1.0);
  MAXQ_VERIFY_DOUBLE_EQ(t.B(0, 0), 1.0);
  MAXQ_VERIFY_DOUBLE_EQ(t.C(0, 0), 1.0);
  MAXQ_VERIFY_DOUBLE_EQ(t.D(0, 0), 0.0);
  MAXQ_VERIFY_EQ(t.title, "loop");
  MAXQ_VERIFY_EQ(t.inputs[0], (Signal{"r", "rad"}));
  MAXQ_VERIFY_EQ(t.outputs[0], (Signal{"y", "rad"}));
  MAXQ_VERIFY_EQ(t.states[0].name, "P.x1");
}

void TestInterconnect::solvableAlgebraicLoopWithDirectPath() {
  // u -> [2 + 1/(s+1)] -> y, y fed back through 0.25 (negative), plus a direct input->output path 3.
  Interconnection ic;
  const int g = ic.addBlock(makeStateSpace(m1(-1), m1(1), m1(1), m1(2), "g"), "g");
  const int h = ic.addBlock(staticGain(m1(0.25), "h"), "h");
  const int r = ic.addInput({});
  ic.feedInput(r, g, 0);
  ic.connect(g, 0, h, 0);
  ic.connect(h, 0, g, 0, -1.0);
  const int y = ic.addOutput({"y", ""}, g, 0);
  ic.feedOutputFromInput(y, r, 3.0);
  StateSpace t = ic.build("alg");
  MAXQ_VERIFY_EQ(t.inputs[0].name, "u1");
  for (cd s : {cd(0, 0), cd(0, 1.3), cd(-0.3, 4)}) {
    const cd gz = 2.0 + 1.0 / (s + 1.0);
    MAXQ_VERIFY_NEAR(std::abs(evaluate(t, s)(0, 0) - (gz / (1.0 + 0.25 * gz) + 3.0)), 0, 1e-14);
  }
  // Same result as the two-system feedback() operation.
  StateSpace f = feedback(ic.block(g), ic.block(h));
  MAXQ_VERIFY_MATRIX_NEAR(t.A, f.A, 1e-15);
}

void TestInterconnect::singularLoopListsTheBlocks() {
  Interconnection ic;
  const int a = ic.addBlock(staticGain(m1(2.0), "A"), "Amp");
  const int b = ic.addBlock(staticGain(m1(0.5), "B"), "Att");
  const int c = ic.addBlock(realize({{1.0}, {1.0, 1.0}}, "lag"), "Lag");
  const int r = ic.addInput({"r", ""});
  ic.feedInput(r, c, 0);
  ic.connect(c, 0, a, 0);
  ic.connect(a, 0, b, 0);
  ic.connect(b, 0, a, 0);  // loop gain 2*0.5 = 1: I - D G singular
  ic.addOutput({"y", ""}, a, 0);
  MAXQ_VERIFY_EQ(
      errorText([&] {
        ic.build("bad loop", nullptr, {"f.Inp", 9});
      }),
      "f.Inp:9: error: interconnection 'bad loop': algebraic loop is singular (I - D*G is not "
      "invertible, rcond=0); the loop passes through block 'Amp' (outputs 1), block 'Att' "
      "(outputs 1)");
}

void TestInterconnect::connectErrorsNameBothEndsAndSizes() {
  std::mt19937 rng(3);
  Interconnection ic;
  const int fcs =
      ic.addBlock(test::randomSystem(rng, 2, 3, 3, "fcs"), "FCS", {"Multi-Eng-RLB.Inp", 200});
  const int mix = ic.addBlock(staticGain(MatrixXd::Ones(24, 3), "ThVC"), "Mix");
  MAXQ_VERIFY_EQ(
      errorText([&] { ic.connect(fcs, 3, mix, 0, 1.0, kAt); }),
      "Multi-Eng-RLB.Inp:212: error: connect: 'FCS' output 4 does not exist: 'FCS' has 3 "
      "outputs (connecting 'FCS' output 4 of 3 to 'Mix' input 1 of 3)");
  MAXQ_VERIFY_EQ(errorText([&] { ic.connect(mix, 0, fcs, 5, 1.0, kAt); }),
                 "Multi-Eng-RLB.Inp:212: error: connect: 'FCS' input 6 does not exist: 'FCS' has 3 "
                 "inputs (connecting 'Mix' output 1 of 24 to 'FCS' input 6 of 3)");
  MAXQ_VERIFY_EQ(
      errorText([&] {
        ic.connectMatrix(fcs, {0, 1}, mix, {0, 1, 2}, MatrixXd::Ones(3, 3), kAt);
      }),
      "Multi-Eng-RLB.Inp:212: error: connectMatrix: the matrix is 3x3 but the link goes from "
      "2 signals of 'FCS' to 3 signals of 'Mix' (it needs 3x2)");
  MAXQ_VERIFY_EQ(
      errorText([&] { ic.feedInput(0, fcs, 0, 1.0, kAt); }),
      "Multi-Eng-RLB.Inp:212: error: feedInput: system input 1 does not exist: the system has "
      "0 inputs (feeding system input 1 of 0 to 'FCS' input 1 of 3)");
  MAXQ_VERIFY_EQ(
      errorText([&] { ic.addBlock(staticGain(m1(1), "k"), "Mix", kAt); }),
      "Multi-Eng-RLB.Inp:212: error: addBlock: block name 'Mix' is already used by block 2 "
      "(system 'ThVC')");
  MAXQ_VERIFY_EQ(
      errorText([&] { ic.addBlock(staticGain(m1(1), "k"), "a.b", kAt); }),
      "Multi-Eng-RLB.Inp:212: error: addBlock: block name 'a.b' must not contain '.' (it "
      "separates block and signal in 'block.signal')");
}

void TestInterconnect::connectByNameAndIndex() {
  std::mt19937 rng(5);
  Interconnection ic;
  StateSpace veh = test::randomSystem(rng, 3, 2, 3, "veh");
  veh.outputs[0].name = "p";
  veh.outputs[1].name = "q";
  veh.outputs[2].name = "Pitch Rate q";
  const int v = ic.addBlock(veh, "Vehicle");
  const int f = ic.addBlock(test::randomSystem(rng, 2, 2, 2, "fcs"), "FCS");
  ic.connect("Vehicle.q", "FCS.2", 0.5, kAt);
  ic.connect("Vehicle.Pitch Rate q", "FCS.fcs.u1", 1.0, kAt);
  const auto port = ic.findOutput("Vehicle.3");
  MAXQ_VERIFY_EQ(port.block, v);
  MAXQ_VERIFY_EQ(port.index, 2);
  MAXQ_VERIFY_EQ(ic.findInput(" FCS . fcs.u2 ").index, 1);
  MAXQ_VERIFY_EQ(f, 1);
  MAXQ_VERIFY_EQ(
      errorText([&] { ic.connect("Vehicle.Q", "FCS.1", 1.0, kAt); }),
      "Multi-Eng-RLB.Inp:212: error: 'Vehicle' has no output named 'Q'; did you mean 'q', "
      "'Pitch Rate q'?");
  MAXQ_VERIFY_EQ(
      errorText([&] { ic.connect("Vehicle.zeta", "FCS.1", 1.0, kAt); }),
      "Multi-Eng-RLB.Inp:212: error: 'Vehicle' has no output named 'zeta'; the names are: "
      "'p', 'q', 'Pitch Rate q'");
  MAXQ_VERIFY_EQ(
      errorText([&] { ic.connect("Vehicel.q", "FCS.1", 1.0, kAt); }),
      "Multi-Eng-RLB.Inp:212: error: unknown block 'Vehicel' in 'Vehicel.q'; the blocks are: "
      "'Vehicle', 'FCS'");
  MAXQ_VERIFY_EQ(errorText([&] { ic.connect("Vehicle.4", "FCS.1", 1.0, kAt); }),
                 "Multi-Eng-RLB.Inp:212: error: 'Vehicle' output 4 does not exist: 'Vehicle' has 3 "
                 "outputs (in 'Vehicle.4')");
  MAXQ_VERIFY_EQ(errorText([&] { ic.connect("Vehicle", "FCS.1", 1.0, kAt); }),
                 "Multi-Eng-RLB.Inp:212: error: signal reference 'Vehicle' must be 'block.name' or "
                 "'block.number' (e.g. 'Vehicle.q' or 'Vehicle.3')");
}

void TestInterconnect::stateNamesPrefixedOnlyOnCollisionAndNotes() {
  StateSpace a = realize({{1.0}, {1.0, 1.0}}, "");   // state "x1"
  StateSpace b = realize({{1.0}, {1.0, 2.0}}, "");   // state "x1" too
  StateSpace c = realize({{1.0}, {1.0, 3.0}}, "C");  // state "C.x1"
  StateSpace two = makeStateSpace(MatrixXd::Identity(1, 1) * -1, MatrixXd::Ones(1, 2),
                                  MatrixXd::Ones(1, 1), MatrixXd::Zero(1, 2), "two");
  two.states[0].name = "q";
  Interconnection ic;
  ic.addBlock(a, "A", {"x.Inp", 3});
  ic.addBlock(b, "B", {"x.Inp", 4});
  ic.addBlock(c, "Cb", {"x.Inp", 5});
  ic.addBlock(two, "Two", {"x.Inp", 6});
  const int r = ic.addInput({"r", ""});
  ic.addInput({"unused", ""});
  ic.feedInput(r, 0, 0);
  ic.connect(0, 0, 1, 0);
  ic.addOutput({"y", ""}, 1, 0);
  Diagnostics notes;
  StateSpace t = ic.build("names", &notes, {"x.Inp", 2});
  MAXQ_VERIFY_EQ(t.nstates(), 4);
  MAXQ_VERIFY_EQ(t.states[0].name, "A.x1");
  MAXQ_VERIFY_EQ(t.states[1].name, "B.x1");
  MAXQ_VERIFY_EQ(t.states[2].name, "C.x1");
  MAXQ_VERIFY_EQ(t.states[3].name, "q");
  QVERIFY(!notes.hasErrors());
  MAXQ_VERIFY_EQ(notes.toString(),
                 "x.Inp:5: note: block 'Cb': input 1 of 1 is not connected and stays zero\n"
                 "x.Inp:6: note: block 'Two': inputs 1-2 of 2 are not connected and stay zero\n"
                 "x.Inp:2: note: interconnection 'names': system input 2 drives nothing\n");
}

void TestInterconnect::matrixLinksEqualSeriesWithStaticGain() {
  std::mt19937 rng(17);
  StateSpace fcs = test::randomSystem(rng, 4, 2, 3, "fcs");
  StateSpace act = test::randomSystem(rng, 5, 6, 6, "act");
  MatrixXd K = test::randomMatrix(rng, 6, 3);
  Interconnection ic;
  const int f = ic.addBlock(fcs, "FCS");
  const int a = ic.addBlock(act, "Act");
  for (int k = 0; k < 2; ++k) ic.feedInput(ic.addInput({}), f, k);
  ic.connectMatrix(f, {0, 1, 2}, a, {0, 1, 2, 3, 4, 5}, K);
  for (int k = 0; k < 6; ++k) ic.addOutput({}, a, k);
  StateSpace t = ic.build("chain");
  StateSpace ref = series(series(fcs, staticGain(K, "K")), act);
  for (cd s : {cd(0, 0.1), cd(0, 1), cd(0, 10)})
    MAXQ_VERIFY_MATRIX_NEAR((evaluate(t, s) - evaluate(ref, s)).cwiseAbs(), MatrixXd::Zero(6, 2),
                            1e-12);
}

// The example's size: vehicle ~60 states / 90 inputs / 70 outputs, 24 actuators, FCS.
void TestInterconnect::exampleSizedClosedLoopIsFast() {
  std::mt19937 rng(99);
  StateSpace veh = test::randomSystem(rng, 40, 43, 31, "veh", false);
  StateSpace act = test::randomSystem(rng, 48, 24, 42, "act", false);
  StateSpace fcs = test::randomSystem(rng, 10, 9, 3, "fcs");
  MatrixXd K = test::randomMatrix(rng, 24, 3);
  const auto t0 = std::chrono::steady_clock::now();
  StateSpace cl;
  for (int rep = 0; rep < 10; ++rep) {
    Interconnection ic;
    const int v = ic.addBlock(veh, "Vehicle"), a = ic.addBlock(act, "Act"),
              f = ic.addBlock(fcs, "FCS");
    for (int k = 0; k < 42; ++k) ic.connect(a, k, v, k);
    for (int k = 0; k < 18; ++k) ic.connect(v, 13 + k, a, k, 0.1);  // load torques
    ic.connectMatrix(
        f, {0, 1, 2}, a,
        [] {
          std::vector<int> v(24);
          for (int i = 0; i < 24; ++i) v[i] = i;
          return v;
        }(),
        K);
    for (int k = 0; k < 9; ++k) ic.connect(v, k, f, k, -1.0);
    ic.feedInput(ic.addInput({"gust", "ft/s"}), v, 42);
    for (int k = 0; k < 31; ++k) ic.addOutput({}, v, k);
    cl = ic.build("closed loop");
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / 10;
  std::cout << "closed-loop build (98 states, 76 block inputs, 76 block outputs): " << ms
            << " ms\n";
  MAXQ_VERIFY_EQ(cl.nstates(), 98);
  MAXQ_VERIFY_EQ(cl.ninputs(), 1);
  MAXQ_VERIFY_EQ(cl.noutputs(), 31);
  MAXQ_VERIFY_LT(ms, 200.0);
}

QTEST_GUILESS_MAIN(TestInterconnect)
#include "test_interconnect.moc"
