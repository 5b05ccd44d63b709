// GUI: Program Functions > Flight Vehicle/Spacecraft Modeling Tools > Flex Mode Selection on the
// flexible example: the flow shows the core's ranking table and saves a typed selection into the
// vehicle dataset (the input file is reloaded).
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QLineEdit>
#include <QTemporaryDir>
#include <QtTest/QtTest>

#include <functional>

#include "dialogs.hpp"
#include "main_window.hpp"
#include "prompter.hpp"
#include "session.hpp"
#include "test_support.hpp"

using namespace maxq;
using namespace maxq::gui;

class TestGuiFlex : public QObject {
  Q_OBJECT
 private slots:
  void flexModeSelectionSavesTheSelection();
  void modalFileSelectedRememberedAndUsed();
};

void TestGuiFlex::flexModeSelectionSavesTheSelection() {
  const QString dir = QString::fromStdString(test::freshTempDir("gui_flex"));
  const QString src =
      QString::fromStdString(test::sourceDir()) + "/data/examples/multi-engine-rlb-flex/";
  for (const char* f : {"Multi-Eng-RLB-Flex.Inp", "Multi-Eng-RLB-Flex.Mod"})
    QVERIFY(QFile::copy(src + f, QDir(dir).filePath(f)));
  const QString vehicle = "Flexible Multi-Engine Launch Vehicle at Max-Q, T=72 sec";

  ScriptedPrompter p;
  MainWindow w(nullptr, &p, false);
  QVERIFY(w.openProject(dir));
  QVERIFY(w.action("actFlexModes"));
  std::vector<std::function<int(QDialog*)>> steps = {
      [](QDialog* d) {
        auto* f = static_cast<FileSelectDialog*>(d);
        return f->selectInp("Multi-Eng-RLB-Flex.Inp") && f->selectQdr("Multi-Eng-RLB-Flex.Qdr")
                   ? int(QDialog::Accepted)
                   : int(QDialog::Rejected);
      },
      [vehicle](QDialog* d) {
        auto* f = static_cast<DatasetSelectDialog*>(d);
        return f->selectTitle(vehicle) ? int(DatasetSelectDialog::Run)
                                       : int(DatasetSelectDialog::Exit);
      }};
  w.setDialogHook([&steps](QDialog* d) {
    if (steps.empty()) return int(QDialog::Rejected);
    auto s = steps.front();
    steps.erase(steps.begin());
    return s(d);
  });
  p.expectText("Largest 2", "Mode selection to save");
  QVERIFY(w.flexModeSelectionFlow());
  QVERIFY2(p.failures().isEmpty(), qPrintable(p.failures().join("\n")));
  QVERIFY2(p.errors().isEmpty(), qPrintable(p.errors().join("\n")));
  QVERIFY(steps.empty());
  // The ranking table was shown (the core's text: 8 modes, mode 1 ranked first).
  bool shown = false;
  for (const auto& m : p.messages())
    if (m.details.contains("Flex mode ranking") && m.text.contains("8 modes")) shown = true;
  QVERIFY(shown);
  QFile f(QDir(dir).filePath("Multi-Eng-RLB-Flex.Inp"));
  QVERIFY(f.open(QIODevice::ReadOnly));
  const QString text = QString::fromUtf8(f.readAll());
  QVERIFY(text.contains(": Largest 2\n"));
  QVERIFY(!text.contains("Largest N) : All"));
  QVERIFY(w.session()->inp().find("FLIGHT VEHICLE INPUT DATA", vehicle.toStdString()));

  // The modal-data viewer shows the mode table and the shapes at the named nodes.
  steps = {[](QDialog* d) {
             auto* f = static_cast<FileSelectDialog*>(d);
             return f->selectInp("Multi-Eng-RLB-Flex.Inp") && f->selectQdr("Multi-Eng-RLB-Flex.Qdr")
                        ? int(QDialog::Accepted)
                        : int(QDialog::Rejected);
           },
           [vehicle](QDialog* d) {
             auto* f = static_cast<DatasetSelectDialog*>(d);
             return f->selectTitle(vehicle) ? int(DatasetSelectDialog::Run)
                                            : int(DatasetSelectDialog::Exit);
           }};
  QVERIFY(w.action("actModalViewer"));
  QVERIFY(w.modalDataViewerFlow());
  QVERIFY(steps.empty());
  const auto& last = p.messages().back();
  QVERIFY(last.text.contains("Multi-Eng-RLB-Flex.Mod: 8 modes"));
  QVERIFY(last.details.contains("2 selected (Largest 2)"));
  QVERIFY(last.details.contains("gimbal  9     109"));
  QVERIFY(last.details.contains("accel          302"));
}

// The modal-data file of "Select Input and System Filenames": picked with Browse (through the
// Prompter), kept in the Session, remembered with the project (maxq-project.ini, read back when
// the project is opened again), and read by a vehicle dataset whose Modal Data File is '*'.
void TestGuiFlex::modalFileSelectedRememberedAndUsed() {
  const QString dir = QString::fromStdString(test::freshTempDir("gui_flex_modal"));
  const QString src =
      QString::fromStdString(test::sourceDir()) + "/data/examples/multi-engine-rlb-flex/";
  QVERIFY(QFile::copy(src + "Multi-Eng-RLB-Flex.Mod", QDir(dir).filePath("Beam-Modes.Mod")));
  QString text =
      QString::fromStdString(test::readFile((src + "Multi-Eng-RLB-Flex.Inp").toStdString()));
  QVERIFY(text.contains(": Multi-Eng-RLB-Flex.Mod\n"));
  text.replace(": Multi-Eng-RLB-Flex.Mod\n", ": *\n");
  test::writeFile(QDir(dir).filePath("Multi-Eng-RLB-Flex.Inp").toStdString(), text.toStdString());
  const std::string vehicle = "Flexible Multi-Engine Launch Vehicle at Max-Q, T=72 sec";
  const QString modalAbs = QDir(dir).filePath("Beam-Modes.Mod");

  ScriptedPrompter p;
  {
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(dir));
    QVERIFY(w.session()->modalFile().isEmpty());
    QString shown = "?", picked;
    w.setDialogHook([&](QDialog* d) {
      auto* f = qobject_cast<FileSelectDialog*>(d);
      if (!f) return int(QDialog::Rejected);
      shown = f->modalName();
      if (!f->selectInp("Multi-Eng-RLB-Flex.Inp") || !f->selectQdr("Multi-Eng-RLB-Flex.Qdr") ||
          !f->browseModalFile())
        return int(QDialog::Rejected);
      picked = f->modalEdit()->text();
      return int(QDialog::Accepted);
    });
    p.expectFile(modalAbs, "Modal Data File");
    QVERIFY(w.selectFilesFlow());
    QCOMPARE(shown, QString());
    QCOMPARE(picked, QString("Beam-Modes.Mod"));  // inside the project: kept relative
    QCOMPARE(w.session()->modalFile(), QString("Beam-Modes.Mod"));
    QCOMPARE(QFileInfo(w.session()->modalPath()).canonicalFilePath(),
             QFileInfo(modalAbs).canonicalFilePath());
    QCOMPARE(QString::fromStdString(w.session()->inp().selectedModalFile),
             w.session()->modalPath());
    QVERIFY(QFile::exists(Session::projectStateFile(dir)));

    // The vehicle dataset reads the selected file: 32 rigid + slosh states and 8 modes x 2.
    QVERIFY(w.session()->runDataset("FLIGHT VEHICLE INPUT DATA", QString::fromStdString(vehicle),
                                    true));
    QVERIFY(w.session()->waitForIdle(120000));
    QVERIFY2(!w.session()->diagnostics().hasErrors(),
             w.session()->diagnostics().toString().c_str());
    const StateSpace* g = w.session()->qdr().findSystem(vehicle);
    QVERIFY(g);
    QCOMPARE(g->nstates(), 48);
    QVERIFY(findSignal(g->states, "eta_1") >= 0);
    QVERIFY2(p.failures().isEmpty(), qPrintable(p.failures().join("\n")));
  }
  {
    // Opened again: the choice comes back from the project, and the dialog shows it.
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(dir));
    QCOMPARE(w.session()->modalFile(), QString("Beam-Modes.Mod"));
    QCOMPARE(QString::fromStdString(w.session()->inp().selectedModalFile),
             w.session()->modalPath());
    QString shown;
    w.setDialogHook([&](QDialog* d) {
      auto* f = qobject_cast<FileSelectDialog*>(d);
      if (!f) return int(QDialog::Rejected);
      shown = f->modalName();
      f->setModalName("");  // cleared: '*' has no file any more
      return f->selectInp("Multi-Eng-RLB-Flex.Inp") ? int(QDialog::Accepted)
                                                    : int(QDialog::Rejected);
    });
    QVERIFY(w.selectFilesFlow());
    QCOMPARE(shown, QString("Beam-Modes.Mod"));
    QVERIFY(w.session()->modalFile().isEmpty());
    QVERIFY(w.session()->inp().selectedModalFile.empty());
    w.session()->runDataset("FLIGHT VEHICLE INPUT DATA", QString::fromStdString(vehicle), true);
    QVERIFY(w.session()->waitForIdle(120000));
    const std::string diag = w.session()->diagnostics().toString();
    QVERIFY2(diag.find("Multi-Eng-RLB-Flex.Inp:") != std::string::npos &&
                 diag.find("none is selected") != std::string::npos,
             diag.c_str());
  }
}

QTEST_MAIN(TestGuiFlex)
#include "test_gui_flex.moc"
