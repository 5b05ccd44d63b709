// Simulation figures come from the SIMULATION dataset (project/sim_figures.hpp), not from the
// Flixan example: a second vehicle with other engine numbers (engines 2 and 7) gets its own
// panels in `maxq-cli plot --kind time` and in the Time Simulation flow of the workbench, and a
// dataset without Figure lines gets the default figures (gimbals and throttles by name prefix).
// Assertions are on the plotted data (the plot CSV, the panes' PlotSpecs), never on pixels.
#include <QtTest>
#include <cmath>
#include <map>
#include <sstream>

#include "commands.hpp"
#include "dialogs.hpp"
#include "io/qdr_file.hpp"
#include "main_window.hpp"
#include "plot_pane.hpp"
#include "prompter.hpp"
#include "session.hpp"
#include "test_support.hpp"

using namespace maxq;
using namespace maxq::gui;

namespace {

const double kDeg = 180.0 / M_PI;
const char* kWithFigures = "Two-engine step with figures";
const char* kWithout = "Two-engine step without figures";

// One state x' = -2 x + 2 theta_cmd; outputs theta = x, q = -2 x, and gimbals/throttle of
// engines 2 and 7 as multiples of x.
StateSpace twoEngineLoop() {
  StateSpace s;
  s.title = "Two-Engine Closed Loop";
  s.A = Eigen::MatrixXd::Constant(1, 1, -2.0);
  s.B = Eigen::MatrixXd::Constant(1, 1, 2.0);
  s.C = Eigen::MatrixXd(7, 1);
  s.C << 1.0, -2.0, 0.5, 0.1, 0.3, 0.2, 0.05;
  s.D = Eigen::MatrixXd::Zero(7, 1);
  s.states = {{"x", "rad"}};
  s.inputs = {{"theta_cmd", "rad"}};
  s.outputs = {{"theta", "rad"}, {"q", "rad/s"},  {"dp_2", "rad"},  {"dy_2", "rad"},
               {"dp_7", "rad"},  {"dy_7", "rad"}, {"thr_7", "dT/T"}};
  s.validate();
  return s;
}

// A project folder with two.Inp (two SIMULATION datasets) and two.Qdr.
std::string makeProject() {
  const std::string dir = test::freshTempDir("sim_figures_second_vehicle");
  const std::string common =
      "Phase (start time, system title) : 0.0 , Two-Engine Closed Loop\n"
      "Input Step (input, amplitude, time) : theta_cmd , 0.1 , 0\n"
      "Duration (sec) : 2\n"
      "Output Interval (sec) : 0.01\n";
  test::writeFile(dir + "/two.Inp",
                  std::string("SIMULATION ......\n") + kWithFigures + "\n" + common +
                      "Output File : two_engine.csv\n"
                      "Figure : Vehicle response\n"
                      "Plot Panel : Pitch | | theta, q | deg\n"
                      "Figure : Controls\n"
                      "Plot Panel : Engine 2 gimbals (pitch, yaw) | | dp_2, dy_2 | deg\n"
                      "Plot Panel : Engine 7 throttle | | thr_7\n"
                      "-----\n"
                      "SIMULATION ......\n" +
                      kWithout + "\n" + common + "Output File : two_default.csv\n-----\n");
  QdrFile qdr;
  qdr.putSystem(twoEngineLoop(), false);
  Diagnostics d;
  if (!qdr.save(dir + "/two.Qdr", d)) qWarning("%s", d.toString().c_str());
  return dir;
}

// The plot CSV: "# ..." then "panel,curve,x label,y label", then rows "x,y".
struct Plotted {
  std::string panel;
  std::vector<double> y;
};
std::map<std::string, Plotted> readPlotCsv(const std::string& path) {
  std::map<std::string, Plotted> out;
  std::istringstream in(test::readFile(path));
  std::string line;
  Plotted* cur = nullptr;
  while (std::getline(in, line)) {
    if (line.empty()) {
      cur = nullptr;
    } else if (line.rfind("# ", 0) == 0) {
      std::getline(in, line);
      std::vector<std::string> f;
      std::string field;
      bool quoted = false;
      for (char c : line) {
        if (c == '"')
          quoted = !quoted;
        else if (c == ',' && !quoted)
          f.push_back(std::exchange(field, {}));
        else
          field += c;
      }
      f.push_back(field);
      if (f.size() < 2) continue;
      cur = &out[f[1]];
      cur->panel = f[0];
    } else if (cur) {
      cur->y.push_back(std::stod(line.substr(line.find(',') + 1)));
    }
  }
  return out;
}

std::vector<std::string> columnOf(const std::string& csv, const std::string& name,
                                  std::vector<double>& values) {
  std::istringstream in(test::readFile(csv));
  std::string header, line;
  std::getline(in, header);
  std::vector<std::string> names;
  std::stringstream hs(header);
  for (std::string h; std::getline(hs, h, ',');) names.push_back(h.substr(0, h.find(" (")));
  const auto j = static_cast<size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  values.clear();
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string v;
    for (size_t k = 0; std::getline(ls, v, ','); ++k)
      if (k == j) values.push_back(std::stod(v));
  }
  return names;
}

}  // namespace

class TestGuiSimFigures : public QObject {
  Q_OBJECT
 private slots:
  void cliPlotDrawsTheDatasetsFigures();
  void timeSimulationFlowOpensTheDatasetsFigures();
};

void TestGuiSimFigures::cliPlotDrawsTheDatasetsFigures() {
  const std::string dir = makeProject();
  for (auto [title, csv] :
       {std::pair{kWithFigures, "/two_engine.csv"}, std::pair{kWithout, "/two_default.csv"}}) {
    std::ostringstream o, e;
    MAXQ_VERIFY_EQ(
        cli::runCli({"simulate", dir + "/two.Inp", "--dataset", title, "--csv", dir + csv}, o, e),
        0, e.str());
  }
  auto plot = [&](cli::Args extra, const std::string& out, std::string* err = nullptr) {
    cli::Args a{"plot", "--kind", "time", "--out", out};
    a.insert(a.end(), extra.begin(), extra.end());
    std::ostringstream o, e;
    const int rc = cli::runCli(a, o, e);
    if (err) *err = e.str();
    return rc;
  };
  // The dataset is found by its Output File (the CSV): its "Controls" figure, engines 2 and 7.
  std::string err;
  MAXQ_VERIFY_EQ(
      plot({"--csv", dir + "/two_engine.csv", "--preset", "controls"}, dir + "/controls.csv", &err),
      0, err);
  auto curves = readPlotCsv(dir + "/controls.csv");
  MAXQ_VERIFY_EQ(curves.size(), 3u);
  MAXQ_VERIFY_EQ(curves["dp_2"].panel, "Engine 2 gimbals (pitch, yaw)");
  MAXQ_VERIFY_EQ(curves["dy_2"].panel, "Engine 2 gimbals (pitch, yaw)");
  MAXQ_VERIFY_EQ(curves["thr_7"].panel, "Engine 7 throttle");
  std::vector<double> dp2;
  columnOf(dir + "/two_engine.csv", "dp_2", dp2);
  MAXQ_VERIFY_EQ(curves["dp_2"].y.size(), dp2.size());
  QVERIFY(dp2.size() > 100);
  MAXQ_VERIFY_NEAR(curves["dp_2"].y.back(), kDeg * dp2.back(), 1e-12 * kDeg);  // shown in degrees
  QVERIFY(std::abs(dp2.back()) > 1e-3);
  // --inp/--dataset name the dataset; "vehicle" is the start of "Vehicle response".
  MAXQ_VERIFY_EQ(plot({"--csv", dir + "/two_engine.csv", "--inp", dir + "/two.Inp", "--dataset",
                       kWithFigures, "--preset", "vehicle"},
                      dir + "/vehicle.csv", &err),
                 0, err);
  curves = readPlotCsv(dir + "/vehicle.csv");
  MAXQ_VERIFY_EQ(curves.size(), 2u);
  MAXQ_VERIFY_EQ(curves["theta"].panel, "Pitch");
  MAXQ_VERIFY_EQ(curves["q"].panel, "Pitch");
  // A name the dataset does not have: a usage error listing the figures.
  MAXQ_VERIFY_EQ(
      plot({"--csv", dir + "/two_engine.csv", "--preset", "gimbals"}, dir + "/x.csv", &err), 2);
  MAXQ_VERIFY_NE(err.find("no figure 'gimbals'; the figures are: 'Vehicle response', 'Controls'"),
                 std::string::npos, err);
  // No Figure lines: the default figures, every gimbal and throttle column of the run.
  MAXQ_VERIFY_EQ(
      plot({"--csv", dir + "/two_default.csv", "--preset", "controls"}, dir + "/default.csv", &err),
      0, err);
  curves = readPlotCsv(dir + "/default.csv");
  MAXQ_VERIFY_EQ(curves.size(), 5u);
  for (const char* c : {"dp_2", "dp_7", "dy_2", "dy_7"})
    MAXQ_VERIFY_EQ(curves[c].panel, "Gimbal deflections (pitch dp_*, yaw dy_*)", c);
  MAXQ_VERIFY_EQ(curves["thr_7"].panel, "Throttles");
  // All default figures (no --preset, no --panel).
  MAXQ_VERIFY_EQ(plot({"--csv", dir + "/two_default.csv"}, dir + "/all.csv", &err), 0, err);
  MAXQ_VERIFY_EQ(readPlotCsv(dir + "/all.csv").size(), 7u);
}

void TestGuiSimFigures::timeSimulationFlowOpensTheDatasetsFigures() {
  const std::string dir = makeProject();
  struct Case {
    const char* dataset;
    std::vector<std::pair<QString, std::vector<std::string>>>
        tabs;  // tab title start, panel titles
  };
  const std::vector<Case> cases{
      {kWithFigures,
       {{"Simulation vehicle response: ", {"Pitch"}},
        {"Simulation controls: ", {"Engine 2 gimbals (pitch, yaw)", "Engine 7 throttle"}}}},
      {kWithout,
       {{"Simulation vehicle response: ", {"Euler attitudes", "Body rates"}},
        {"Simulation controls: ", {"Gimbal deflections (pitch dp_*, yaw dy_*)", "Throttles"}}}}};
  for (const Case& c : cases) {
    MAXQ_SCOPED_TRACE(c.dataset);
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(QString::fromStdString(dir)));
    const QString title = c.dataset;
    QStringList seen;
    w.setDialogHook([&seen, title](QDialog* d) {
      seen << d->objectName();
      if (auto* f = qobject_cast<FileSelectDialog*>(d))
        return f->selectInp("two.Inp") && f->selectQdr("two.Qdr") ? int(QDialog::Accepted)
                                                                  : int(QDialog::Rejected);
      if (auto* ds = qobject_cast<DatasetSelectDialog*>(d))
        return ds->selectTitle(title) ? int(DatasetSelectDialog::Run)
                                      : int(DatasetSelectDialog::Exit);
      return int(QDialog::Rejected);
    });
    p.expectYesNo(false, "Overlay a run");
    const int before = w.tabs()->count();
    QVERIFY(w.timeSimulationFlow());
    QVERIFY(w.session()->waitForIdle(60000));
    QCOMPARE(seen, (QStringList{"fileSelectDialog", "datasetSelectDialog"}));
    QVERIFY2(w.tabs()->count() == before + static_cast<int>(c.tabs.size()),
             w.session()->diagnostics().toString().c_str());
    for (size_t t = 0; t < c.tabs.size(); ++t) {
      const int i = before + static_cast<int>(t);
      QVERIFY2(w.tabs()->tabText(i).startsWith(c.tabs[t].first), qPrintable(w.tabs()->tabText(i)));
      auto* pane = qobject_cast<PlotPane*>(w.tabs()->widget(i));
      QVERIFY(pane);
      const plot::PlotSpec& spec = pane->spec();
      std::vector<std::string> titles;
      for (const auto& panel : spec.panels) titles.push_back(panel.title);
      MAXQ_VERIFY_EQ(titles, c.tabs[t].second);
      for (const auto& panel : spec.panels)
        for (const auto& curve : panel.curves) {
          MAXQ_VERIFY_EQ(curve.name.find("_9"), std::string::npos,
                         curve.name);  // nothing of the Flixan example
          MAXQ_VERIFY_EQ(curve.x.size(), 201u, curve.name);
        }
    }
    // Engine 2's pitch gimbal in degrees: 0.5 theta, theta -> 0.1 rad.
    const plot::PlotSpec& controls = qobject_cast<PlotPane*>(w.tabs()->widget(before + 1))->spec();
    const plot::PlotCurve& dp2 = controls.panels.at(0).curves.at(0);
    MAXQ_VERIFY_EQ(dp2.name, "dp_2");
    const double expect = kDeg * 0.5 * 0.1 * (1.0 - std::exp(-2.0 * 2.0));
    MAXQ_VERIFY_NEAR(dp2.y.back(), expect, 1e-6 * kDeg);
    QVERIFY2(p.errors().isEmpty(), qPrintable(p.errors().join("\n")));
  }
}

QTEST_MAIN(TestGuiSimFigures)
#include "test_gui_sim_figures.moc"
