// maxq: the Qt workbench.
//
//   maxq                       the main window (last project folder, or the bundled example)
//   maxq --project DIR         open DIR as the project folder
//   maxq --scene NAME --project DIR [--quit-after MS]
//                              a prepared view for documentation screenshots
//                              (tools/screenshots.sh): main | dialog | nichols | simulation.
//                              Scenes answer the flow's questions with a ScriptedPrompter.
//   maxq --project DIR --run-batch   run the batch set of the project's input file first
#include <QApplication>
#include <QCommandLineParser>
#include <QFileInfo>
#include <QTimer>

#include "dialogs.hpp"
#include "main_window.hpp"
#include "prompter.hpp"
#include "session.hpp"

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setApplicationName("MaxQ");
  QApplication::setOrganizationName("MaxQ");
  QCommandLineParser cli;
  cli.addHelpOption();
  QCommandLineOption project("project", "Project folder to open.", "dir");
  QCommandLineOption scene("scene", "Screenshot scene: main, dialog, nichols, simulation.", "name");
  QCommandLineOption quitAfter("quit-after", "Quit after this many milliseconds.", "ms");
  QCommandLineOption system("system", "Scene system title (nichols, simulation).", "title");
  QCommandLineOption runBatch("run-batch", "Run the input file's batch set first (replacing existing systems).");
  cli.addOptions({project, scene, quitAfter, system, runBatch});
  cli.process(app);

  maxq::gui::ScriptedPrompter scripted;
  const bool isScene = cli.isSet(scene);
  maxq::gui::MainWindow w(nullptr, isScene ? &scripted : nullptr, !isScene);
  if (cli.isSet(project)) w.openProject(cli.value(project));
  if (cli.isSet(runBatch)) {
    const QStringList b = w.session()->datasetTitles("BATCH MODE INSTRUCTIONS");
    if (!b.isEmpty() && w.session()->runDataset("BATCH MODE INSTRUCTIONS", b.front(), true))
      w.session()->waitForIdle(120000);
  }
  w.resize(1280, 800);
  w.move(0, 0);
  w.show();
  if (isScene) {
    const QString name = cli.value(scene);
    const QString title = cli.value(system);
    QTimer::singleShot(200, &w, [&w, &scripted, name, title] {
      if (name == "dialog") {
        auto* d = new maxq::gui::FileSelectDialog(w.session()->projectDir(), &scripted, &w);
        d->setFiles(w.session()->inpFiles(), w.session()->qdrFiles(), QFileInfo(w.session()->inpPath()).fileName(),
                    QFileInfo(w.session()->qdrPath()).fileName());
        d->move(200, 150);
        d->show();
      } else if (name == "nichols") {
        scripted.expectChoice(title);
        scripted.expectYesNo(false);
        w.frequencyAnalysisFlow();
      } else if (name == "simulation") {
        const maxq::StateSpace* s = w.session()->qdr().findSystem(title.toStdString());
        if (!s) return;
        scripted.expectChoice(title);
        scripted.expectChoice(QString::fromStdString(s->inputs.front().label()));
        scripted.expectText("1");
        scripted.expectText("0.6");
        w.simulationFlow();
      } else if (name == "main") {
        w.openInputEditor();
      }
    });
  }
  if (cli.isSet(quitAfter)) QTimer::singleShot(cli.value(quitAfter).toInt(), &app, &QApplication::quit);
  return QApplication::exec();
}
