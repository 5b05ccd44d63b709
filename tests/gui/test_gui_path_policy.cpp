// The GUI side of the path policy (docs/limits.md): the Utilities menu's checkable "Allow Files
// Outside the Project Folder" (actAllowOutsideProject) is the CLI's --allow-outside-project. Off
// (the default), a dataset's output '../x.csv' is refused with the file:line message in the
// diagnostics pane and nothing is written outside the project folder; on, the file is written.
// The setting is kept in QSettings (scratch settings: QStandardPaths test mode).
#include <QAction>
#include <QCoreApplication>
#include <QListWidget>
#include <QSettings>
#include <QStandardPaths>
#include <QtTest>
#include <filesystem>
#include <string>

#include "io/qdr_file.hpp"
#include "main_window.hpp"
#include "prompter.hpp"
#include "session.hpp"
#include "test_support.hpp"

using namespace maxq;
using namespace maxq::gui;
namespace fs = std::filesystem;

namespace {

const char* kExpected =
    "Proj.Inp:4: error: the output file '../x.csv' leaves the project folder through '..'";

// <scratch>/proj/ with Proj.Qdr (matrix K = 2) and Proj.Inp exporting K as ASCII to ../x.csv.
struct Project {
  std::string outer, dir;
  explicit Project(const std::string& name) {
    outer = maxq::test::freshTempDir(name);
    dir = outer + "/proj";
    fs::create_directories(dir);
    QdrFile q;
    q.putMatrix({"K", "a gain", Eigen::MatrixXd::Constant(1, 1, 2.0), {}, {}}, false);
    Diagnostics d;
    q.save(dir + "/Proj.Qdr", d);
    maxq::test::writeFile(
        dir + "/Proj.Inp",
        "CONVERT TO MATLAB FORMAT ......\nExport\nMatrix Name : K\nFile Name : ../x.csv\nFormat : ascii\n"
        "----------------------------------------------------------------------\n");
  }
  std::string outside() const { return outer + "/x.csv"; }
};

// Runs the export through the window's session; returns the diagnostics pane's lines of this run
// (the session keeps diagnostics across runs until they are cleared).
QStringList runExport(MainWindow& w) {
  Session* s = w.session();
  s->clearDiagnostics();
  if (!s->runDataset("CONVERT TO MATLAB FORMAT", "Export")) return {"runDataset did not start"};
  if (!s->waitForIdle()) return {"the run did not finish"};
  QStringList lines;
  for (int i = 0; i < w.diagnosticsList()->count(); ++i)
    lines << w.diagnosticsList()->item(i)->text();
  return lines;
}

}  // namespace

class TestGuiPathPolicy : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName("MaxQ-test-path-policy");
    QCoreApplication::setApplicationName("MaxQ-test-path-policy");
    QSettings().clear();
  }

  void offRefusesOnWrites() {
    Project p("gui_path_policy");
    ScriptedPrompter pr;
    MainWindow w(nullptr, &pr, false);
    QVERIFY(w.openProject(QString::fromStdString(p.dir)));
    QVERIFY(w.session()->selectFiles("Proj.Inp", "Proj.Qdr"));
    QAction* a = w.action("actAllowOutsideProject");
    QVERIFY(a);
    QVERIFY(a->isCheckable());
    QVERIFY(!a->isChecked());
    QVERIFY(!w.session()->allowOutsideProject());

    const QStringList off = runExport(w);
    QVERIFY2(off.join("\n").contains(kExpected), qPrintable(off.join("\n")));
    QVERIFY2(!fs::exists(p.outside()), "written outside the project folder with the setting off");

    a->setChecked(true);
    QVERIFY(w.session()->allowOutsideProject());
    const QStringList on = runExport(w);
    QVERIFY2(!on.join("\n").contains("error:"), qPrintable(on.join("\n")));
    QVERIFY2(fs::exists(p.outside()), qPrintable(on.join("\n")));
    QCOMPARE(QString::fromStdString(maxq::test::readFile(p.outside())).trimmed().toDouble(), 2.0);

    a->setChecked(false);  // and off again: refused again
    fs::remove(p.outside());
    const QStringList again = runExport(w);
    QVERIFY2(again.join("\n").contains(kExpected), qPrintable(again.join("\n")));
    QVERIFY(!fs::exists(p.outside()));
  }

  // The setting persists in QSettings ("paths/allowOutsideProject") between windows.
  void settingPersists() {
    Project p("gui_path_policy_settings");
    QSettings().setValue("project/last", QString::fromStdString(p.dir));  // no first-start copy
    QSettings().setValue("paths/allowOutsideProject", false);
    {
      ScriptedPrompter pr;
      MainWindow w(nullptr, &pr, true);
      QVERIFY(!w.action("actAllowOutsideProject")->isChecked());
      w.action("actAllowOutsideProject")->setChecked(true);
    }
    QCOMPARE(QSettings().value("paths/allowOutsideProject").toBool(), true);
    ScriptedPrompter pr;
    MainWindow w(nullptr, &pr, true);
    QVERIFY(w.action("actAllowOutsideProject")->isChecked());
    QVERIFY(w.session()->allowOutsideProject());
    QVERIFY(w.session()->selectFiles("Proj.Inp", "Proj.Qdr"));
    const QStringList on = runExport(w);
    QVERIFY2(fs::exists(p.outside()), qPrintable(on.join("\n")));
  }

  void cleanupTestCase() { QSettings().clear(); }
};

QTEST_MAIN(TestGuiPathPolicy)
#include "test_gui_path_policy.moc"
