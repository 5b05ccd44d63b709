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
//               --dataset TITLE: the Time Simulation flow on the current input file's SIMULATION
//               dataset, [--compare-inp NAME --compare-dataset TITLE] overlaid (dashed; that
//               input file's dataset against its own systems file NAME.Qdr), [--figure NAME]
//               the figure tab shown (the dataset's Figure lines; default the first)
#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QDockWidget>
#include <QFileInfo>
#include <QIcon>
#include <QTabWidget>
#include <QTimer>

#include "analysis_panes.hpp"
#include "common/version.hpp"
#include "dialogs.hpp"
#include "io/inp_file.hpp"
#include "main_window.hpp"
#include "prompter.hpp"
#include "session.hpp"

namespace {

// The simulation scene from SIMULATION datasets: the Time Simulation menu flow driven by the
// scripted prompter. The current input file's dataset `title` is run, optionally with dataset
// `compareTitle` of input file `compareInp` overlaid (dashed; against its own systems file); the
// legends are the input files' names and the figures are the dataset's Figure / Plot Panel lines
// (or the default figures). The tab of figure `figure` (a name or its start; empty: the first
// figure) is shown.
void simulationDatasetScene(maxq::gui::MainWindow& w, maxq::gui::ScriptedPrompter& scripted,
                            const QString& title, const QString& compareInp,
                            const QString& compareTitle, const QString& figure) {
  using namespace maxq::gui;
  w.setDialogHook([title](QDialog* d) {
    if (auto* ds = qobject_cast<DatasetSelectDialog*>(d))
      return ds->selectTitle(title) ? int(DatasetSelectDialog::Run)
                                    : int(DatasetSelectDialog::Exit);
    return int(QDialog::Accepted);  // the file selection as it is (--inp)
  });
  scripted.expectYesNo(!compareInp.isEmpty());
  if (!compareInp.isEmpty()) {
    scripted.expectFile(QDir(w.session()->projectDir()).filePath(compareInp));
    scripted.expectChoice(compareTitle);
    scripted.expectText(QFileInfo(compareInp).completeBaseName());
  }
  const int before = w.tabs()->count();
  QObject::connect(
      w.session(), &Session::runFinished, &w,
      [&w, before, figure] {
        QTabWidget* tabs = w.tabs();
        for (int i = before; i < tabs->count(); ++i)
          if (figure.isEmpty() ||
              tabs->tabText(i).startsWith("Simulation " + figure.toLower(), Qt::CaseInsensitive)) {
            tabs->setCurrentIndex(i);
            return;
          }
      },
      Qt::QueuedConnection);
  w.timeSimulationFlow();
  w.setDialogHook({});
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
  cli.addPositionalArgument(
      "file", "An input file (.Inp), systems file (.Qdr) or project folder to open.", "[file]");
  QCommandLineOption project("project", "Project folder to open.", "dir");
  QCommandLineOption scene("scene", "Screenshot scene: main, dialog, nichols, simulation.", "name");
  QCommandLineOption quitAfter("quit-after", "Quit after this many milliseconds.", "ms");
  QCommandLineOption system("system", "Scene system title (nichols, simulation).", "title");
  QCommandLineOption runBatch("run-batch",
                              "Run the input file's batch set first (replacing existing systems).");
  QCommandLineOption inp("inp", "Input file of the project folder to make current (with its .Qdr).",
                         "name");
  QCommandLineOption overlay("overlay", "Nichols scene: systems file of the overlay.", "qdr");
  QCommandLineOption overlaySystem("overlay-system", "Nichols scene: overlay system title.",
                                   "title");
  QCommandLineOption overlayName(
      "overlay-name", "Nichols scene: ignored (legends are the system titles).", "legend");
  QCommandLineOption axis("axis", "Nichols scene: axis tab shown (0 roll, 1 pitch, 2 yaw).", "n");
  QCommandLineOption dataset("dataset", "Simulation scene: SIMULATION dataset of the input file.",
                             "title");
  QCommandLineOption compareInp("compare-inp", "Simulation scene: input file of the compared run.",
                                "name");
  QCommandLineOption compareDataset("compare-dataset",
                                    "Simulation scene: SIMULATION dataset compared.", "title");
  QCommandLineOption figure(
      "figure", "Simulation scene: the figure shown (name or its start; default the first).",
      "name");
  cli.addOptions({project, scene, quitAfter, system, runBatch, inp, overlay, overlaySystem,
                  overlayName, axis, dataset, compareInp, compareDataset, figure});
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
      const QString pairedInp =
          QFileInfo::exists(fi.dir().filePath(stem + ".Inp")) ? stem + ".Inp" : QString();
      w.session()->selectFiles(isQdr ? pairedInp : fi.fileName(),
                               isQdr ? fi.fileName() : w.session()->pairedQdrName(fi.fileName()));
    }
  }
  if (cli.isSet(inp))
    w.session()->selectFiles(cli.value(inp), w.session()->pairedQdrName(cli.value(inp)));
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
        d->setFiles(w.session()->inpFiles(), w.session()->qdrFiles(),
                    QFileInfo(w.session()->inpPath()).fileName(),
                    QFileInfo(w.session()->qdrPath()).fileName());
        d->move(200, 150);
        d->show();
      } else if (name == "nichols") {
        // The menu flow: with FREQUENCY CONTROL ANALYSIS datasets in the project it first offers
        // them; the scene picks "an open-loop system" by title instead. Legends are the titles.
        bool datasets = false;
        for (const QString& f : w.session()->inpFiles()) {
          maxq::Diagnostics d;
          datasets = datasets || !maxq::readInpFile(
                                      QDir(w.session()->projectDir()).filePath(f).toStdString(), d)
                                      .ofKeyword("FREQUENCY CONTROL ANALYSIS")
                                      .empty();
        }
        if (datasets)
          scripted.expectChoice(QString("An open-loop system of %1")
                                    .arg(QFileInfo(w.session()->qdrPath()).fileName()));
        scripted.expectChoice(title);
        scripted.expectYesNo(cli.isSet(overlay));
        if (cli.isSet(overlay)) {
          scripted.expectChoice("An open-loop system of another systems file");
          scripted.expectFile(QDir(w.session()->projectDir()).filePath(cli.value(overlay)));
          scripted.expectChoice(cli.value(overlaySystem));
        }
        const int tab = cli.isSet(axis) ? cli.value(axis).toInt() : 0;
        QObject::connect(
            w.session(), &maxq::gui::Session::runFinished, &w,
            [&w, tab] {
              if (auto* pane = w.lastAnalysis()) pane->tabs()->setCurrentIndex(tab);
            },
            Qt::QueuedConnection);
        w.frequencyAnalysisFlow();
      } else if (name == "simulation" && cli.isSet(dataset)) {
        simulationDatasetScene(w, scripted, cli.value(dataset), cli.value(compareInp),
                               cli.value(compareDataset), cli.value(figure));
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
  if (cli.isSet(quitAfter))
    QTimer::singleShot(cli.value(quitAfter).toInt(), &app, &QApplication::quit);
  return QApplication::exec();
}
