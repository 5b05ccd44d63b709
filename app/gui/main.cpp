// maxq: the Qt workbench.
//
//   maxq                       the main window (last project folder, or the bundled example)
//   maxq --project DIR         open DIR as the project folder
//   maxq --scene NAME --project DIR [--quit-after MS]
//                              a prepared view for documentation screenshots
//                              (tools/screenshots.sh): main | dialog | nichols | simulation.
//                              Scenes answer the flow's questions with a ScriptedPrompter.
//   maxq --project DIR --run-batch   run the batch set of the project's input file first
//   maxq --project DIR --inp NAME    make NAME (and NAME.Qdr) the current input/systems files
//   maxq FILE.Inp | FILE.Qdr | DIR   open the file's folder as the project with the file current
//                                    (what the desktop entry passes for an opened file)
//   maxq --version                   the version of project(MaxQ VERSION ...) in CMakeLists.txt
//
// Scene options:
//   nichols:    --system TITLE [--overlay FILE.Qdr --overlay-system TITLE] (legends: the titles)
//               [--axis N] (0 roll, 1 pitch, 2 yaw: the tab shown)
//   simulation: --system TITLE (a step into its first input), or
//               --dataset TITLE: the current input file's SIMULATION dataset run by the core
//               simulator, [--compare-inp NAME --compare-dataset TITLE] overlaid (dashed; that
//               input file's dataset against its own systems file NAME.Qdr)
#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QDockWidget>
#include <QFileInfo>
#include <QIcon>
#include <QTabWidget>
#include <QTimer>
#include <cmath>
#include <filesystem>
#include <memory>

#include "analysis_panes.hpp"
#include "common/version.hpp"
#include "dialogs.hpp"
#include "main_window.hpp"
#include "plot_builders.hpp"
#include "project/batch.hpp"
#include "project/sim_processor.hpp"
#include "prompter.hpp"
#include "session.hpp"

namespace {

// The simulation scene from SIMULATION datasets: runs (on the Session's worker) the current input
// file's dataset `title` and optionally `compareTitle` of input file `compareInp` (against its own
// systems file), then opens stacked panels of the Flixan example's quantities with the runs overlaid.
void simulationDatasetScene(maxq::gui::MainWindow& w, const QString& title, const QString& compareInp,
                            const QString& compareTitle) {
  using namespace maxq;
  auto runs = std::make_shared<std::vector<std::pair<std::string, SimResult>>>();
  const std::string dir = w.session()->projectDir().toStdString();
  const std::string t1 = title.toStdString();
  const std::string inp2 = compareInp.isEmpty() ? "" : QDir(w.session()->projectDir()).filePath(compareInp).toStdString();
  const std::string t2 = compareTitle.toStdString();
  w.session()->runJob("Simulation scene", [runs, dir, t1, inp2, t2](RunContext& ctx) {
        auto run = [&](const InpFile& inp, const QdrFile& qdr, const std::string& t, const std::string& legend) {
          for (const Dataset* ds : inp.ofKeyword(kSimulationKeyword))
            if (ds->title == t) {
              SimResult r;
              const std::string csv = (std::filesystem::temp_directory_path() / "maxq_scene_sim.csv").string();
              if (!runSimulation(*ds, qdr, dir, csv, *ctx.diag, nullptr, &r)) return false;
              runs->push_back({legend, std::move(r)});
              return true;
            }
          ctx.diag->error({}, "no SIMULATION dataset '" + t + "'");
          return false;
        };
        if (!run(*ctx.inp, *ctx.qdr, t1, "engine 9 out")) return false;
        if (inp2.empty()) return true;
        InpFile other = readInpFile(inp2, *ctx.diag);
        const std::string qdr2 = maxq::defaultQdrPath(inp2);
        const QdrFile q2 = QdrFile::load(qdr2, *ctx.diag);
        if (ctx.diag->hasErrors()) return false;
        return run(other, q2, t2, "nominal");
      },
      [&w, runs, title](bool ok) {
        if (!ok || runs->empty()) return;
        const double deg = 180.0 / std::acos(-1.0);
        const std::vector<plot::PanelGroup> groups = {
            {"Attitude", "(deg)", {"phi", "theta", "psi"}, deg},
            {"Angle of attack and sideslip", "(deg)", {"alpha", "beta"}, deg},
            {"Engine 9 gimbal deflections", "(deg)", {"dp_9", "dy_9"}, deg},
            {"Engine 9 throttle", "(dT/T)", {"thr_9"}, 1.0}};
        std::vector<plot::NamedRun> named;
        for (const auto& [legend, r] : *runs) named.push_back({legend, &r});
        w.openPlot(plot::timeHistorySpec(title.toStdString(), named, groups), QString("Simulation: %1").arg(title));
      });
}

}  // namespace

int main(int argc, char** argv) {
  Q_INIT_RESOURCE(maxq);  // resources/maxq.qrc lives in the static maxq_widgets library
  QApplication app(argc, argv);
  QApplication::setApplicationName("MaxQ");
  QApplication::setOrganizationName("MaxQ");
  QApplication::setApplicationVersion(maxq::kVersion);
  QApplication::setWindowIcon(QIcon(":/maxq/maxq.svg"));
  QCommandLineParser cli;
  cli.addHelpOption();
  cli.addVersionOption();
  cli.addPositionalArgument("file", "An input file (.Inp), systems file (.Qdr) or project folder to open.", "[file]");
  QCommandLineOption project("project", "Project folder to open.", "dir");
  QCommandLineOption scene("scene", "Screenshot scene: main, dialog, nichols, simulation.", "name");
  QCommandLineOption quitAfter("quit-after", "Quit after this many milliseconds.", "ms");
  QCommandLineOption system("system", "Scene system title (nichols, simulation).", "title");
  QCommandLineOption runBatch("run-batch", "Run the input file's batch set first (replacing existing systems).");
  QCommandLineOption inp("inp", "Input file of the project folder to make current (with its .Qdr).", "name");
  QCommandLineOption overlay("overlay", "Nichols scene: systems file of the overlay.", "qdr");
  QCommandLineOption overlaySystem("overlay-system", "Nichols scene: overlay system title.", "title");
  QCommandLineOption overlayName("overlay-name", "Nichols scene: ignored (legends are the system titles).", "legend");
  QCommandLineOption axis("axis", "Nichols scene: axis tab shown (0 roll, 1 pitch, 2 yaw).", "n");
  QCommandLineOption dataset("dataset", "Simulation scene: SIMULATION dataset of the input file.", "title");
  QCommandLineOption compareInp("compare-inp", "Simulation scene: input file of the compared run.", "name");
  QCommandLineOption compareDataset("compare-dataset", "Simulation scene: SIMULATION dataset compared.", "title");
  cli.addOptions({project, scene, quitAfter, system, runBatch, inp, overlay, overlaySystem, overlayName, axis, dataset,
                  compareInp, compareDataset});
  cli.process(app);

  maxq::gui::ScriptedPrompter scripted;
  const bool isScene = cli.isSet(scene);
  maxq::gui::MainWindow w(nullptr, isScene ? &scripted : nullptr, !isScene);
  if (cli.isSet(project)) w.openProject(cli.value(project));
  if (!cli.positionalArguments().isEmpty()) {
    const QFileInfo fi(cli.positionalArguments().front());
    if (fi.isDir()) {
      w.openProject(fi.absoluteFilePath());
    } else if (w.openProject(fi.absolutePath())) {
      const bool isQdr = fi.suffix().compare("qdr", Qt::CaseInsensitive) == 0;
      const QString stem = fi.completeBaseName();
      const QString pairedInp = QFileInfo::exists(fi.dir().filePath(stem + ".Inp")) ? stem + ".Inp" : QString();
      w.session()->selectFiles(isQdr ? pairedInp : fi.fileName(), isQdr ? fi.fileName() : w.session()->pairedQdrName(fi.fileName()));
    }
  }
  if (cli.isSet(inp)) w.session()->selectFiles(cli.value(inp), w.session()->pairedQdrName(cli.value(inp)));
  if (cli.isSet(runBatch)) {
    const QStringList b = w.session()->datasetTitles("BATCH MODE INSTRUCTIONS");
    if (!b.isEmpty() && w.session()->runDataset("BATCH MODE INSTRUCTIONS", b.front(), true))
      w.session()->waitForIdle(120000);
  }
  if (isScene) {  // screenshots: a fixed size; a user's window keeps its restored geometry
    w.resize(1280, 800);
    w.move(0, 0);
  }
  w.show();
  if (isScene) {
    const QString name = cli.value(scene);
    const QString title = cli.value(system);
    // The plot scenes give the plot the whole window (the diagnostics dock stays in "main").
    if (name == "nichols" || name == "simulation")
      if (auto* dock = w.findChild<QDockWidget*>("diagnosticsDock")) dock->hide();
    QTimer::singleShot(200, &w, [&, name, title] {
      if (name == "dialog") {
        auto* d = new maxq::gui::FileSelectDialog(w.session()->projectDir(), &scripted, &w);
        d->setFiles(w.session()->inpFiles(), w.session()->qdrFiles(), QFileInfo(w.session()->inpPath()).fileName(),
                    QFileInfo(w.session()->qdrPath()).fileName());
        d->move(200, 150);
        d->show();
      } else if (name == "nichols") {
        // The menu flow: with FREQUENCY CONTROL ANALYSIS datasets in the project it first offers
        // them; the scene picks "an open-loop system" by title instead. Legends are the titles.
        bool datasets = false;
        for (const QString& f : w.session()->inpFiles()) {
          maxq::Diagnostics d;
          datasets = datasets || !maxq::readInpFile(QDir(w.session()->projectDir()).filePath(f).toStdString(), d)
                                      .ofKeyword("FREQUENCY CONTROL ANALYSIS").empty();
        }
        if (datasets)
          scripted.expectChoice(QString("An open-loop system of %1").arg(QFileInfo(w.session()->qdrPath()).fileName()));
        scripted.expectChoice(title);
        scripted.expectYesNo(cli.isSet(overlay));
        if (cli.isSet(overlay)) {
          scripted.expectChoice("An open-loop system of another systems file");
          scripted.expectFile(QDir(w.session()->projectDir()).filePath(cli.value(overlay)));
          scripted.expectChoice(cli.value(overlaySystem));
        }
        const int tab = cli.isSet(axis) ? cli.value(axis).toInt() : 0;
        QObject::connect(w.session(), &maxq::gui::Session::runFinished, &w, [&w, tab] {
          if (auto* pane = w.lastAnalysis()) pane->tabs()->setCurrentIndex(tab);
        }, Qt::QueuedConnection);
        w.frequencyAnalysisFlow();
      } else if (name == "simulation" && cli.isSet(dataset)) {
        simulationDatasetScene(w, cli.value(dataset), cli.value(compareInp), cli.value(compareDataset));
      } else if (name == "simulation") {
        const maxq::StateSpace* s = w.session()->qdr().findSystem(title.toStdString());
        if (!s) return;
        maxq::gui::StepResponseOptions o;
        o.system = title.toStdString();
        o.inputs = {s->inputs.front().name};
        o.amplitude = 1;
        o.tEnd = 0.6;
        o.dt = 0.6 / 2000;
        w.setDialogHook([o](QDialog* d) {
          auto* step = qobject_cast<maxq::gui::StepResponseDialog*>(d);
          if (!step) return int(QDialog::Rejected);
          step->setOptions(o);
          return int(QDialog::Accepted);
        });
        w.simulationFlow();
        w.setDialogHook({});
      } else if (name == "main") {
        w.openInputEditor();
      }
    });
  }
  if (cli.isSet(quitAfter)) QTimer::singleShot(cli.value(quitAfter).toInt(), &app, &QApplication::quit);
  return QApplication::exec();
}
