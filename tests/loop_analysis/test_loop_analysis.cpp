// Loop-at-a-time analysis of an open-loop system closed by u = +y, on cases with known answers.

#include <cmath>

#include "test_support.hpp"
#include "io/inp_file.hpp"
#include "io/qdr_file.hpp"
#include "linear/transfer_function.hpp"
#include "project/loop_analysis.hpp"

using namespace maxq;

namespace {
// Three decoupled axes; axis k's physical open loop is G_k = -L_k (closed by u = +y), so the
// negative-feedback loop transfer is L_k, and loop-at-a-time reduces to SISO margins.
// L_1 = 25/(s^3+10s^2+10s+10): the MathWorks allmargin example, GM 3.6 (11.126 dB) at
// 3.1623 rad/s, PM 29.1104 deg at 1.7844 rad/s (documented values).
QdrFile decoupledProject() {
  StateSpace l1 = realize({{25.0}, {1, 10, 10, 10}});
  StateSpace l2 = realize({{50.0}, {1, 10, 10, 10}});
  StateSpace l3 = realize({{10.0}, {1, 10, 10, 10}});
  StateSpace L = append({l1, l2, l3});
  StateSpace G = L;
  G.C = -G.C;
  G.D = -G.D;
  G.title = "Open-Loop System";
  QdrFile q;
  q.putSystem(G, false);
  // A closed loop with known singular values: diag(1/(s+1), 2/(s+2)).
  StateSpace t1 = realize({{1.0}, {1, 1}});
  StateSpace t2 = realize({{2.0}, {1, 2}});
  StateSpace T = append(t1, t2);
  T.title = "Closed-Loop System";
  T.inputs = {{"cmd1", "rad"}, {"cmd2", "rad"}};
  T.outputs = {{"y1", "rad"}, {"y2", "rad"}};
  q.putSystem(T, false);
  return q;
}

const char* kDataset =
    "FREQUENCY CONTROL ANALYSIS ......\n"
    "Stability Analysis, Test\n"
    "! three decoupled loops\n"
    "Configuration Name                        : Test (decoupled)\n"
    "Open-Loop System                          : Open-Loop System\n"
    "Loop Closure (Positive: u=+y, Negative)   : Positive\n"
    "Loop Names                                : Roll Pitch Yaw\n"
    "Closed-Loop System                        : Closed-Loop System\n"
    "Singular Values, Command Following        : inputs cmd1 cmd2 outputs y1 y2\n"
    "Frequency Range Wmin Wmax (rad/s), Points : 1.0e-3 100 5000\n"
    "----------------------------------------------------------\n";
}  // namespace

class TestLoopAnalysis : public QObject {
  Q_OBJECT
 private slots:
  void decoupledAxesGiveTheDocumentedSisoMargins();
  void coupledLoopsUseTheOtherLoopsClosed();
  void unknownTitleAndBadLinesPointAtTheirLines();
  void configurationsOverlayASecondSystemsFile();
  void progressPerLoopAndCancelBetweenLoops();
  void openLoopPairing();
};

void TestLoopAnalysis::decoupledAxesGiveTheDocumentedSisoMargins() {
  Diagnostics diag;
  InpFile inp = parseInpText(kDataset, "t.Inp", diag);
  QVERIFY2(!diag.hasErrors(), MAXQ_MSG(diag.toString()));
  LoopAnalysisSpec spec;
  QVERIFY2(parseLoopAnalysisSpec(inp.datasets.at(0), spec, diag), MAXQ_MSG(diag.toString()));
  MAXQ_VERIFY_EQ(spec.grid.points, 5000);
  MAXQ_VERIFY_EQ(spec.sigmas.size(), 1u);
  MAXQ_VERIFY_EQ(spec.sigmas[0].name, "Command Following");

  QdrFile q = decoupledProject();
  LoopAnalysisResult r = analyzeLoops(q, spec);
  MAXQ_VERIFY_EQ(r.axes.size(), 3u);
  const MarginReport& roll = r.axes[0].margins;
  QVERIFY(roll.upperGm());
  MAXQ_VERIFY_NEAR(roll.upperGm()->db, 20 * std::log10(3.6), 1e-6);
  MAXQ_VERIFY_NEAR(roll.upperGm()->w, std::sqrt(10.0), 1e-6);
  QVERIFY(roll.pm);
  MAXQ_VERIFY_NEAR(roll.pm->deg, 29.1104, 1e-3);
  MAXQ_VERIFY_NEAR(roll.pm->w, 1.7844, 1e-3);
  QVERIFY(roll.stable);
  // 50/(...) : the gain doubles, GM drops by 6.02 dB and the closed loop stays stable (GM 1.8).
  MAXQ_VERIFY_NEAR(r.axes[1].margins.upperGm()->db, 20 * std::log10(1.8), 1e-6);
  // 10/(...) : GM 9 = 19.08 dB.
  MAXQ_VERIFY_NEAR(r.axes[2].margins.upperGm()->db, 20 * std::log10(9.0), 1e-6);
  MAXQ_VERIFY_NE(r.axes[0].description.find("Pitch and Yaw closed"), std::string::npos,
                 r.axes[0].description);

  MAXQ_VERIFY_EQ(r.sigmas.size(), 1u);
  MAXQ_VERIFY_NEAR(r.sigmas[0].sigma.peak, 1.0, 1e-5);  // both channels have DC gain 1
  QVERIFY(r.closedLoopStable);
  MAXQ_VERIFY_NEAR(r.closedLoopMaxRealPole, -1.0, 1e-12);

  std::string json = loopAnalysisJson({r});
  MAXQ_VERIFY_NE(json.find("\"name\": \"Roll\""), std::string::npos);
  MAXQ_VERIFY_NE(json.find("\"closed_loop_stable\": true"), std::string::npos);
  std::string md = loopAnalysisMarkdown({r, r});
  MAXQ_VERIFY_NE(md.find("| Roll |"), std::string::npos);
}

void TestLoopAnalysis::coupledLoopsUseTheOtherLoopsClosed() {
  // L = [a b; 0 a] with a = 2/(s+1), b = 1/(s+1): loop 1 with loop 2 closed sees
  // L_1 = a - b*0*(...) = a (upper-triangular coupling does not feed back), while loop 2 with
  // loop 1 closed also sees a. Lower-triangular coupling c in position (2,1) plus b in (1,2)
  // gives L_1 = a - b c / (1 + a): check it at one frequency against the formula.
  // L = [a b; c a] built by hand, one state per entry.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4), B = Eigen::MatrixXd::Zero(4, 2),
                  C = Eigen::MatrixXd::Zero(2, 4);
  // states: a(u1->y1), c(u1->y2), b(u2->y1), a(u2->y2)
  A.diagonal() << -1, -3, -1, -1;
  B(0, 0) = 1;
  B(1, 0) = 1;
  B(2, 1) = 1;
  B(3, 1) = 1;
  C(0, 0) = 2;
  C(1, 1) = 3;
  C(0, 2) = 1;
  C(1, 3) = 2;
  StateSpace L = makeStateSpace(A, B, C, Eigen::MatrixXd::Zero(2, 2), "Open-Loop System");
  QdrFile q;
  q.putSystem(L, false);
  LoopAnalysisSpec spec;
  spec.openLoopTitle = "Open-Loop System";
  spec.positiveClosure = false;
  spec.loopNames = {"One", "Two"};
  spec.grid.wmin = 0.1;
  spec.grid.wmax = 10;
  spec.grid.points = 3;  // 0.1, 1, 10
  LoopAnalysisResult r = analyzeLoops(q, spec);
  const std::complex<double> s(0.0, 1.0);
  const auto av = 2.0 / (s + 1.0), bv = 1.0 / (s + 1.0), cv = 3.0 / (s + 3.0);
  const auto expected = av - bv * cv / (1.0 + av);
  MAXQ_VERIFY_NEAR(std::abs(r.axes[0].bode.response[1] - expected), 0.0, 1e-12);
}

void TestLoopAnalysis::unknownTitleAndBadLinesPointAtTheirLines() {
  Diagnostics diag;
  InpFile inp = parseInpText(
      "FREQUENCY CONTROL ANALYSIS ......\n"
      "Broken\n"
      "Open-Loop System : Nowhere\n"
      "Frequency Range Wmin Wmax (rad/s), Points : 10 1 100\n"
      "Something Else : 3\n"
      "-----------\n",
      "b.Inp", diag);
  LoopAnalysisSpec spec;
  QVERIFY(!(parseLoopAnalysisSpec(inp.datasets.at(0), spec, diag)));
  const std::string text = diag.toString();
  MAXQ_VERIFY_NE(text.find("b.Inp:4: error: the frequency range needs 0 < Wmin < Wmax"),
                 std::string::npos, text);
  MAXQ_VERIFY_NE(text.find("b.Inp:5: error: unknown line 'Something Else'"), std::string::npos,
                 text);

  spec = LoopAnalysisSpec{};
  spec.openLoopTitle = "Nowhere";
  spec.whereOpenLoop = {"b.Inp", 3};
  QdrFile q;
  try {
    analyzeLoops(q, spec);
    QFAIL("expected MaxqError");
  } catch (const MaxqError& e) {
    MAXQ_VERIFY_EQ(
        std::string(e.what()),
        std::string("b.Inp:3: error: open-loop system 'Nowhere' is not in the systems file"));
  }
}

// analyzeConfigurations: each case on its own systems file (the overlay's loaded from disk), the
// same numbers as analyzeLoops on each, put on the first case's phase branch.
void TestLoopAnalysis::configurationsOverlayASecondSystemsFile() {
  QdrFile nominal = decoupledProject();
  // The overlay: the same loops with the roll gain doubled, in another systems file.
  QdrFile other;
  {
    StateSpace L = append({realize({{50.0}, {1, 10, 10, 10}}), realize({{50.0}, {1, 10, 10, 10}}),
                           realize({{10.0}, {1, 10, 10, 10}})});
    L.C = -L.C;
    L.D = -L.D;
    L.title = "Open-Loop System, Doubled";
    other.putSystem(L, false);
  }
  const std::string dir = maxq::test::freshTempDir("loop-configurations");
  const std::string otherPath = dir + "/Other.Qdr";
  Diagnostics d;
  QVERIFY(other.save(otherPath, d));
  LoopAnalysisSpec a = openLoopSpec("Open-Loop System", "nominal");
  a.grid.points = 3000;
  LoopAnalysisSpec b = openLoopSpec("Open-Loop System, Doubled", "doubled");
  b.grid.points = 3000;
  const std::vector<LoopAnalysisResult> r =
      analyzeConfigurations({{a, ""}, {b, otherPath}}, nominal);
  MAXQ_VERIFY_EQ(r.size(), 2u);
  MAXQ_VERIFY_EQ(r[1].spec.configuration, "doubled");
  // 25/(...) GM 3.6; 50/(...) GM 1.8 (allmargin's example scaled).
  MAXQ_VERIFY_NEAR(r[0].axes[0].margins.upperGm()->db, 20 * std::log10(3.6), 1e-6);
  MAXQ_VERIFY_NEAR(r[1].axes[0].margins.upperGm()->db, 20 * std::log10(1.8), 1e-6);
  // Each case equals analyzeLoops on its own systems file.
  const LoopAnalysisResult alone = analyzeLoops(QdrFile::load(otherPath, d), b);
  for (size_t i = 0; i < 3; ++i) {
    MAXQ_VERIFY_EQ(alone.axes[i].margins.gainMargins.size(),
                   r[1].axes[i].margins.gainMargins.size());
    for (size_t k = 0; k < alone.axes[i].margins.gainMargins.size(); ++k)
      MAXQ_VERIFY_EQ(alone.axes[i].margins.gainMargins[k].db,
                     r[1].axes[i].margins.gainMargins[k].db);
    // On one branch: at each frequency the two phases differ by less than half a turn.
    for (size_t k = 0; k < r[0].w.size(); k += 100)
      QVERIFY(std::abs(r[0].axes[i].bode.phaseDeg[k] - r[1].axes[i].bode.phaseDeg[k]) < 180.0);
  }
  // An unreadable or missing overlay systems file is an error naming it.
  try {
    analyzeConfigurations({{a, ""}, {b, dir + "/Missing.Qdr"}}, nominal);
    QFAIL("expected MaxqError");
  } catch (const MaxqError& e) {
    MAXQ_VERIFY_NE(std::string(e.what()).find("Doubled"), std::string::npos, e.what());
  }
}

// Progress before every loop of every case, fractions increasing in [0, 1); returning false stops
// before the next loop with an error that says how far it got.
void TestLoopAnalysis::progressPerLoopAndCancelBetweenLoops() {
  QdrFile q = decoupledProject();
  LoopAnalysisSpec a = openLoopSpec("Open-Loop System", "first");
  a.grid.points = 500;
  LoopAnalysisSpec b = openLoopSpec("Open-Loop System", "second");
  b.grid.points = 500;
  std::vector<double> fractions;
  std::vector<std::string> labels;
  LoopAnalysisOptions o;
  o.progress = [&](double f, const std::string& what) {
    fractions.push_back(f);
    labels.push_back(what);
    return true;
  };
  analyzeConfigurations({{a, ""}, {b, ""}}, q, o);
  MAXQ_VERIFY_EQ(fractions.size(), 6u);
  for (size_t k = 0; k < fractions.size(); ++k) MAXQ_VERIFY_NEAR(fractions[k], k / 6.0, 1e-12);
  MAXQ_VERIFY_EQ(labels[4], "Pitch loop of second");
  int calls = 0;
  o.progress = [&](double, const std::string&) { return ++calls < 5; };  // cancel at the 5th loop
  try {
    analyzeConfigurations({{a, ""}, {b, ""}}, q, o);
    QFAIL("expected the cancelled run to throw");
  } catch (const MaxqError& e) {
    MAXQ_VERIFY_NE(
        std::string(e.what()).find("cancelled before the Pitch loop (1 of 3 loops done)"),
        std::string::npos, e.what());
  }
  MAXQ_VERIFY_EQ(calls, 5);
}

// An open loop cut at one interface: input k and output k pair up (same units); a flight-control
// system (rad in, rad/s^2 out) does not, nor does a system with fewer signals than loops.
void TestLoopAnalysis::openLoopPairing() {
  StateSpace g = append({realize({{1.0}, {1, 1}}), realize({{1.0}, {1, 1}})});
  g.title = "G";
  g.inputs = {{"roll_demand", "rad/s^2"}, {"pitch_demand", "rad/s^2"}};
  g.outputs = {{"roll_fcs", "rad/s^2"}, {"pitch_fcs", "rad/s^2"}};
  MAXQ_VERIFY_EQ(openLoopPairingProblem(g, 2), "");
  g.inputs[1] = {"theta_err", "rad"};
  const std::string p = openLoopPairingProblem(g, 2);
  MAXQ_VERIFY_NE(p.find("input 2 'theta_err (rad)' and output 2 'pitch_fcs (rad/s^2)'"),
                 std::string::npos, p);
  MAXQ_VERIFY_EQ(openLoopPairingProblem(g, 1), "");  // only the first pair takes part
  MAXQ_VERIFY_NE(openLoopPairingProblem(g, 3).find("needs at least 3"), std::string::npos);
  g.inputs[1].unit.clear();  // no units: nothing to contradict
  MAXQ_VERIFY_EQ(openLoopPairingProblem(g, 2), "");
}

QTEST_GUILESS_MAIN(TestLoopAnalysis)
#include "test_loop_analysis.moc"
