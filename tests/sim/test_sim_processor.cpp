// The SIMULATION dataset: the complete example of docs/file-formats/simulation.md, run through
// the processor table and through `maxq-cli simulate`, checked against the closed-form solution;
// malformed lines report their line.

#include <cmath>
#include <sstream>

#include "commands.hpp"
#include "io/inp_file.hpp"
#include "io/qdr_file.hpp"
#include "project/run_context.hpp"
#include "project/sim_processor.hpp"
#include "sim/input_table.hpp"
#include "test_support.hpp"

using namespace maxq;
using Eigen::MatrixXd;

namespace {

StateSpace lagLoop(double tau, double k, const std::string& title) {
  StateSpace s;
  s.title = title;
  s.A = MatrixXd::Constant(1, 1, -1.0 / tau);
  s.B = MatrixXd(1, 2);
  s.B << 0.0, 1.0 / tau;
  s.C = MatrixXd(2, 1);
  s.C << 1.0, -k;
  s.D = MatrixXd(2, 2);
  s.D << 0.0, 0.0, k, 0.0;
  s.states = {{"x", "ft"}};
  s.inputs = {{"r", "ft"}, {"v", "ft"}};
  s.outputs = {{"y", "ft"}, {"z", "ft"}};
  s.validate();
  return s;
}

// The SIMULATION example of docs/file-formats/simulation.md into `text`; fails the calling test
// when the docs have none.
void docExample(std::string& text) {
  const std::string doc = test::readFile(test::sourceDir() + "/docs/file-formats/simulation.md");
  const auto a = doc.find("```text\nSIMULATION");
  MAXQ_VERIFY_NE(a, std::string::npos);
  const auto b = doc.find("```", a + 7);
  text = doc.substr(a + 8, b - a - 8);
}

double analytic(double t) {
  const double tau1 = 0.5, tau2 = 1.0, k = 4, R = 1, L = 1;
  const double xs = R - L / k, tExit = -tau1 * std::log(1 - xs / L), xinf = k * R / (1 + k);
  auto phase1 = [&](double s) {
    return s <= tExit ? L * (1 - std::exp(-s / tau1)) : xinf + (xs - xinf) * std::exp(-(1 + k) * (s - tExit) / tau1);
  };
  if (t <= 2.0) return phase1(t);
  return xinf + (phase1(2.0) - xinf) * std::exp(-(1 + k) * (t - 2.0) / tau2);
}

}  // namespace

class TestSimProcessor : public QObject {
  Q_OBJECT
 private slots:
  void docExampleThroughProcessorAndCli();
  void malformedLinesNameTheirLine();
};

void TestSimProcessor::docExampleThroughProcessorAndCli() {
  const std::string dir = test::freshTempDir("sim_dataset");
  std::string example;
  docExample(example);
  if (QTest::currentTestFailed()) return;
  test::writeFile(dir + "/lag.Inp", example);
  QdrFile qdr;
  qdr.putSystem(lagLoop(0.5, 4, "Lag Loop Nominal"), false);
  qdr.putSystem(lagLoop(1.0, 4, "Lag Loop Slow"), false);
  Diagnostics d;
  QVERIFY2(qdr.save(dir + "/lag.Qdr", d), MAXQ_MSG(d.toString()));
  const InpFile inp = readInpFile(dir + "/lag.Inp", d);
  QVERIFY2(!d.hasErrors(), MAXQ_MSG(d.toString()));
  MAXQ_VERIFY_EQ(inp.datasets.size(), 1u);
  MAXQ_VERIFY_EQ(inp.datasets[0].keyword, "SIMULATION");

  // Through the processor table (as a batch run would).
  std::ostringstream log;
  RunContext ctx;
  ctx.inp = &inp;
  ctx.qdr = &qdr;
  ctx.projectDir = dir;
  ctx.diag = &d;
  ctx.log = &log;
  QVERIFY2(runDataset(inp.datasets[0], ctx), MAXQ_MSG(d.toString()));
  MAXQ_VERIFY_NE(log.str().find("'command' at upper limit 1 for 0.693147 s"), std::string::npos, log.str());
  MAXQ_VERIFY_NE(log.str().find("1 states carried"), std::string::npos, log.str());
  Diagnostics e;
  const InputTable out = readInputTableCsv(dir + "/lag_loop.csv", e);  // same CSV layout
  QVERIFY2(!e.hasErrors(), MAXQ_MSG(e.toString()));
  MAXQ_VERIFY_EQ(out.names, (std::vector<std::string>{"y (ft)", "v (ft)"}));
  MAXQ_VERIFY_EQ(test::readFile(dir + "/lag_loop.csv").substr(0, 20), "t (s),y (ft),v (ft)\n");
  double err = 0;
  for (int i = 0; i < out.npoints(); ++i) {
    err = std::max(err, std::abs(out.u(i, 0) - analytic(out.t(i))));
    const double v = std::min(1.0, 4 * (1 - analytic(out.t(i))));
    MAXQ_VERIFY_NEAR(out.u(i, 1), v, 1e-6, out.t(i));
  }
  MAXQ_VERIFY_LT(err, 1e-8);
  MAXQ_VERIFY_DOUBLE_EQ(out.t(out.npoints() - 1), 3.0);

  // Through the CLI, with --csv.
  std::ostringstream o, x;
  const int rc = cli::runCli({"simulate", dir + "/lag.Inp", "--dataset", "Lag loop with a limited command", "--csv",
                              dir + "/cli.csv"},
                             o, x);
  MAXQ_VERIFY_EQ(rc, 0, x.str());
  MAXQ_VERIFY_EQ(test::readFile(dir + "/cli.csv"), test::readFile(dir + "/lag_loop.csv"));
  MAXQ_VERIFY_NE(o.str().find("Simulation: Lag loop with a limited command"), std::string::npos);
  std::ostringstream o2, x2;
  MAXQ_VERIFY_EQ(cli::runCli({"simulate", dir + "/lag.Inp", "--dataset", "Nope", "--csv", dir + "/c.csv"}, o2, x2), 1);
  MAXQ_VERIFY_NE(x2.str().find("no SIMULATION dataset titled 'Nope'; the file has:\n  Lag loop"), std::string::npos, x2.str());
}

void TestSimProcessor::malformedLinesNameTheirLine() {
  QdrFile qdr;
  qdr.putSystem(lagLoop(0.5, 4, "Lag Loop Nominal"), false);
  const std::string text =
      "SIMULATION ......\n"
      "Bad\n"
      "Phase (start time, system title) : 0.0 , No Such System\n"
      "Limit (z output, v input, lower, upper) : z , v , 1\n"
      "Input Pulse (input, amplitude) : r , 1\n"
      "Input Lag (input, amplitude, time, tau) : r , 1 , 0 , 0\n"
      "Duration (sec) : abc\n"
      "Colour : red\n"
      "-----\n";
  Diagnostics d;
  const InpFile inp = parseInpText(text, "bad.Inp", d);
  MAXQ_VERIFY_EQ(inp.datasets.size(), 1u, d.toString());
  SimulationSpec spec;
  QVERIFY(!parseSimulationDataset(inp.datasets[0], qdr, "", d, spec));
  const std::string s = d.toString();
  for (const char* m : {"bad.Inp:3: error: system 'No Such System' is not in the systems file",
                        "bad.Inp:4: error: expected 4 to 5 comma-separated values",
                        "bad.Inp:5: error: unknown input kind 'Pulse (input, amplitude)'",
                        "bad.Inp:6: error: input signal: lag time constant tau = 0 must be > 0",
                        "bad.Inp:7: error: value 1 (duration): 'abc' is not a number",
                        "bad.Inp:8: error: unknown line 'Colour'",
                        "bad.Inp:2: error: simulation 'Bad' has no 'Output Interval (sec)' line"})
    MAXQ_VERIFY_NE(s.find(m), std::string::npos, m << "\n" << s);
}

QTEST_GUILESS_MAIN(TestSimProcessor)
#include "test_sim_processor.moc"
