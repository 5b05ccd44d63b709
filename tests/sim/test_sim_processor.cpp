// The SIMULATION dataset: the complete example of docs/file-formats/simulation.md, run through
// the processor table and through `maxq-cli simulate`, checked against the closed-form solution;
// malformed lines report their line.

#include <cmath>
#include <filesystem>
#include <sstream>

#include "commands.hpp"
#include "io/inp_file.hpp"
#include "io/qdr_file.hpp"
#include "project/run_context.hpp"
#include "project/sim_figures.hpp"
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
    return s <= tExit ? L * (1 - std::exp(-s / tau1))
                      : xinf + (xs - xinf) * std::exp(-(1 + k) * (s - tExit) / tau1);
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
  void figureLinesParseAndReportTheirLine();
  void figureColumnsAreCheckedAtRunTime();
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
  MAXQ_VERIFY_NE(log.str().find("'command' at upper limit 1 for 0.693147 s"), std::string::npos,
                 log.str());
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
  const int rc = cli::runCli({"simulate", dir + "/lag.Inp", "--dataset",
                              "Lag loop with a limited command", "--csv", dir + "/cli.csv"},
                             o, x);
  MAXQ_VERIFY_EQ(rc, 0, x.str());
  MAXQ_VERIFY_EQ(test::readFile(dir + "/cli.csv"), test::readFile(dir + "/lag_loop.csv"));
  MAXQ_VERIFY_NE(o.str().find("Simulation: Lag loop with a limited command"), std::string::npos);
  std::ostringstream o2, x2;
  MAXQ_VERIFY_EQ(
      cli::runCli({"simulate", dir + "/lag.Inp", "--dataset", "Nope", "--csv", dir + "/c.csv"}, o2,
                  x2),
      1);
  MAXQ_VERIFY_NE(x2.str().find("no SIMULATION dataset titled 'Nope'; the file has:\n  Lag loop"),
                 std::string::npos, x2.str());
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

// Figure / Plot Panel lines (project/sim_figures.hpp): the good lines become figures with their
// lines; each bad line is an error at its line; parseSimulationDataset takes them as known lines.
void TestSimProcessor::figureLinesParseAndReportTheirLine() {
  const std::string good =
      "SIMULATION ......\n"                                                 // 1
      "Good\n"                                                              // 2
      "Phase (start time, system title) : 0.0 , Lag Loop Nominal\n"         // 3
      "Duration (sec) : 1\n"                                                // 4
      "Output Interval (sec) : 0.1\n"                                       // 5
      "Figure : Engine 2: response\n"                                       // 6
      "Plot Panel : Gimbals, engine 2 (pitch, yaw) | | dp_2, dy_2 | deg\n"  // 7
      "! a comment between panels\n"                                        // 8
      "Plot Panel : Throttle | (dT/T) | thr_2 | 2.5\n"                      // 9
      "plot panel : Output | | y | -\n"                                     // 10
      "Figure : Controls\n"                                                 // 11
      "Plot Panel : Command | | z\n"                                        // 12
      "-----\n";
  QdrFile qdr;
  qdr.putSystem(lagLoop(0.5, 4, "Lag Loop Nominal"), false);
  Diagnostics d;
  const InpFile inp = parseInpText(good, "good.Inp", d);
  MAXQ_VERIFY_EQ(inp.datasets.size(), 1u, d.toString());
  std::vector<SimFigure> figs;
  QVERIFY2(parseSimulationFigures(inp.datasets[0], d, figs), MAXQ_MSG(d.toString()));
  MAXQ_VERIFY_EQ(figs.size(), 2u);
  MAXQ_VERIFY_EQ(figs[0].name, "Engine 2: response");  // the text after the first ':'
  MAXQ_VERIFY_EQ(figs[0].where.line, 6);
  MAXQ_VERIFY_EQ(figs[0].where.file, "good.Inp");
  MAXQ_VERIFY_EQ(figs[0].panels.size(), 3u);
  MAXQ_VERIFY_EQ(figs[0].panelWhere.size(), 3u);
  const PanelGroup& g = figs[0].panels[0];
  MAXQ_VERIFY_EQ(g.title, "Gimbals, engine 2 (pitch, yaw)");
  MAXQ_VERIFY_EQ(g.yLabel, "");
  MAXQ_VERIFY_EQ(g.columns, (std::vector<std::string>{"dp_2", "dy_2"}));
  QVERIFY(g.degrees);
  MAXQ_VERIFY_DOUBLE_EQ(g.scale, 180.0 / M_PI);
  MAXQ_VERIFY_EQ(figs[0].panelWhere[0].line, 7);
  MAXQ_VERIFY_EQ(figs[0].panels[1].yLabel, "(dT/T)");
  MAXQ_VERIFY_DOUBLE_EQ(figs[0].panels[1].scale, 2.5);
  QVERIFY(!figs[0].panels[1].degrees);
  MAXQ_VERIFY_EQ(figs[0].panelWhere[1].line, 9);
  MAXQ_VERIFY_DOUBLE_EQ(figs[0].panels[2].scale, 1.0);  // '-'
  MAXQ_VERIFY_EQ(figs[1].name, "Controls");
  MAXQ_VERIFY_EQ(figs[1].panels.at(0).columns, (std::vector<std::string>{"z"}));
  MAXQ_VERIFY_EQ(figs[1].panelWhere.at(0).line, 12);
  // Names: exact (any case), else a unique start.
  MAXQ_VERIFY_EQ(findFigure(figs, "controls"), &figs[1]);
  MAXQ_VERIFY_EQ(findFigure(figs, "engine"), &figs[0]);
  std::string why;
  QVERIFY(!findFigure(figs, "vehicle", &why));
  MAXQ_VERIFY_EQ(why, "no figure 'vehicle'; the figures are: 'Engine 2: response', 'Controls'");
  // The whole dataset parses: figure lines are known lines, and the spec carries the figures.
  SimulationSpec spec;
  QVERIFY2(parseSimulationDataset(inp.datasets[0], qdr, "", d, spec), MAXQ_MSG(d.toString()));
  MAXQ_VERIFY_EQ(spec.figures.size(), 2u);
  MAXQ_VERIFY_EQ(spec.figures[0].panels[0].columns, g.columns);

  std::string many = "Plot Panel : Many | | c0";
  for (int k = 1; k <= 64; ++k) many += ", c" + std::to_string(k);
  std::string bad =
      "SIMULATION ......\n"                     // 1
      "Bad\n"                                   // 2
      "Plot Panel : Early | | y\n"              // 3
      "Plot Panel : Early too | | y\n"          // 4 (one error for the run of panels)
      "Figure :\n"                              // 5
      "Figure : A\n"                            // 6
      "Plot Panel : Two fields | y\n"           // 7
      "Plot Panel : Scale | | y | fast\n"       // 8
      "Plot Panel : Zero | | y | 0\n"           // 9
      "Plot Panel : Empty column | | y, , z\n"  // 10
      "Plot Panel :  | | y\n"                   // 11
      + many +
      "\n"                                                                                // 12
      "Figure : a\n"                                                                      // 13
      "Plot Panel : Skipped with its figure | | y\n"                                      // 14
      "Figure : Empty\n"                                                                  // 15
      "Figure : Full\n";                                                                  // 16
  for (int k = 0; k < 17; ++k) bad += "Plot Panel : P" + std::to_string(k) + " | | y\n";  // 17..33
  bad += "-----\n";
  Diagnostics e;
  const InpFile badInp = parseInpText(bad, "bad.Inp", e);
  MAXQ_VERIFY_EQ(badInp.datasets.size(), 1u, e.toString());
  QVERIFY(!parseSimulationFigures(badInp.datasets[0], e, figs));
  const std::string s = e.toString();
  for (const char* m :
       {"bad.Inp:3: error: a Plot Panel line before any 'Figure : NAME' line",
        "bad.Inp:5: error: a Figure line needs a name after ':'",
        "bad.Inp:7: error: Plot Panel: expected 3 or 4 '|'-separated fields",
        "bad.Inp:8: error: Plot Panel: scale 'fast' is not a non-zero number, 'deg' or '-'",
        "bad.Inp:9: error: Plot Panel: scale '0' is not a non-zero number",
        "bad.Inp:10: error: Plot Panel: empty column name in 'y, , z'",
        "bad.Inp:11: error: Plot Panel: the panel title (field 1) is empty",
        "bad.Inp:12: error: Plot Panel: 65 columns; the limit is 64 per panel (docs/limits.md)",
        "bad.Inp:13: error: figure 'a' is already named at line 6",
        "bad.Inp:33: error: figure 'Full' has more than 16 panels (docs/limits.md)"})
    MAXQ_VERIFY_NE(s.find(m), std::string::npos, m << "\n" << s);
  for (const char* m : {"bad.Inp:4:", "bad.Inp:14:", "bad.Inp:32:"})
    MAXQ_VERIFY_EQ(s.find(m), std::string::npos, m << "\n" << s);
  MAXQ_VERIFY_EQ(e.errorCount(), 10,
                 s);  // "Empty" has no panel: reported only when the rest is clean
  Diagnostics f;
  const InpFile noPanel =
      parseInpText("SIMULATION ......\nX\nFigure : Empty\n-----\n", "np.Inp", f);
  QVERIFY(!parseSimulationFigures(noPanel.datasets.at(0), f, figs));
  MAXQ_VERIFY_NE(f.toString().find("np.Inp:3: error: figure 'Empty' has no 'Plot Panel' line"),
                 std::string::npos, f.toString());
}

// A figure column that the run does not output is an error of runSimulation at its Plot Panel
// line that lists the outputs; nothing is written. The default figures need no engine numbers.
void TestSimProcessor::figureColumnsAreCheckedAtRunTime() {
  const std::string dir = test::freshTempDir("sim_figures");
  QdrFile qdr;
  qdr.putSystem(lagLoop(0.5, 4, "Lag Loop Nominal"), false);
  const std::string text =
      "SIMULATION ......\n"
      "Run\n"
      "Phase (start time, system title) : 0.0 , Lag Loop Nominal\n"
      "Duration (sec) : 1\n"
      "Output Interval (sec) : 0.1\n"
      "Output File : run.csv\n"
      "Figure : Response\n"
      "Plot Panel : Output | | y\n"
      "Plot Panel : Gimbal | | y, dp_3 | deg\n"
      "-----\n";
  Diagnostics d;
  const InpFile inp = parseInpText(text, dir + "/run.Inp", d);
  QVERIFY(!runSimulation(inp.datasets.at(0), qdr, dir, "", d, nullptr));
  MAXQ_VERIFY_NE(
      d.toString().find(dir +
                        "/run.Inp:9: error: column 'dp_3' of panel 'Gimbal' (figure 'Response') is "
                        "not an output of this simulation; the outputs are: y, z"),
      std::string::npos, d.toString());
  MAXQ_VERIFY_EQ(d.errorCount(), 1, d.toString());
  QVERIFY(!std::filesystem::exists(dir + "/run.csv"));

  const std::vector<Signal> cols{{"phi", "rad"},  {"theta", "rad"}, {"q", "rad/s"},
                                 {"Nz", "g"},     {"dp_2", "rad"},  {"dp_11", "rad"},
                                 {"dy_2", "rad"}, {"thr_11", ""},   {"dp_", "rad"}};
  const auto def = defaultSimulationFigures(cols);
  MAXQ_VERIFY_EQ(def.size(), 2u);
  MAXQ_VERIFY_EQ(def[0].name, "Vehicle response");
  MAXQ_VERIFY_EQ(def[0].panels.size(), 3u);  // no alpha/beta column: that panel is left out
  MAXQ_VERIFY_EQ(def[0].panels[0].columns, (std::vector<std::string>{"phi", "theta"}));
  MAXQ_VERIFY_EQ(def[0].panels[1].columns, (std::vector<std::string>{"q"}));
  QVERIFY(def[0].panels[1].degrees);
  MAXQ_VERIFY_EQ(def[0].panels[2].columns, (std::vector<std::string>{"Nz"}));
  QVERIFY(!def[0].panels[2].degrees);
  MAXQ_VERIFY_EQ(def[1].name, "Controls");
  MAXQ_VERIFY_EQ(def[1].panels.size(), 2u);
  MAXQ_VERIFY_EQ(def[1].panels[0].columns, (std::vector<std::string>{"dp_2", "dp_11", "dy_2"}));
  QVERIFY(def[1].panels[0].degrees);
  MAXQ_VERIFY_EQ(def[1].panels[1].columns, (std::vector<std::string>{"thr_11"}));
  QVERIFY(defaultSimulationFigures({{"y", "ft"}}).empty());
}

QTEST_GUILESS_MAIN(TestSimProcessor)
#include "test_sim_processor.moc"
