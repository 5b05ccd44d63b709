// GUI tests (offscreen): the Flixan example's flow through the main window with scripted answers, plots
// checked through their data. Inputs are small files written into a temporary project folder.
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFontDatabase>
#include <QFontInfo>
#include <QListWidget>
#include <QPushButton>
#include <QSettings>
#include <QStandardPaths>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QWheelEvent>
#include <QtTest>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "common/option_check.hpp"
#include "analysis_panes.hpp"
#include "io/inp_file.hpp"
#include "project/vehicle_processors.hpp"
#include "dialogs.hpp"
#include "editors.hpp"
#include "linear/state_space.hpp"
#include "main_window.hpp"
#include "plot/plot_builders.hpp"
#include "plot_pane.hpp"
#include "prompter.hpp"
#include "plot/render_plot.hpp"
#include "response_dialogs.hpp"
#include "session.hpp"
#include "gui_test_systems.hpp"
#include "tf_dialog.hpp"

using namespace maxq;
using namespace maxq::gui;

namespace {

using fixtures::thirdOrderLoop;

void writeText(const QString& path, const QString& text) {
  QFile f(path);
  QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
  f.write(text.toUtf8());
}

QString readText(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QString::fromUtf8(f.readAll());
}

// A dialog hook that answers the flow's dialogs in order; each entry acts on the dialog and
// returns its result. Fails the test on an unexpected dialog.
struct DialogScript {
  std::vector<std::pair<QString, std::function<int(QDialog*)>>> steps;
  QStringList seen;
  int operator()(QDialog* d) {
    seen << d->objectName();
    if (steps.empty()) {
      qWarning("unexpected dialog %s", qPrintable(d->objectName()));
      return QDialog::Rejected;
    }
    auto [name, act] = steps.front();
    steps.erase(steps.begin());
    if (name != d->objectName()) {
      qWarning("expected dialog %s, got %s", qPrintable(name), qPrintable(d->objectName()));
      return QDialog::Rejected;
    }
    return act(d);
  }
};

std::function<int(QDialog*)> pickFiles(const QString& inp, const QString& qdr) {
  return [inp, qdr](QDialog* d) {
    auto* f = static_cast<FileSelectDialog*>(d);
    if (!f->selectInp(inp) || !f->selectQdr(qdr)) return int(QDialog::Rejected);
    return int(QDialog::Accepted);
  };
}
std::function<int(QDialog*)> pickDataset(const QString& title) {
  return [title](QDialog* d) {
    auto* f = static_cast<DatasetSelectDialog*>(d);
    return f->selectTitle(title) ? int(DatasetSelectDialog::Run) : int(DatasetSelectDialog::Exit);
  };
}

}  // namespace

class TestGui : public QObject {
  Q_OBJECT
 private:
  QTemporaryDir m_tmp{QString(MAXQ_TEST_TMP) + "/gui-XXXXXX"};
  QString m_project;

  void makeProject() {
    m_project = m_tmp.filePath("project");
    QDir().mkpath(m_project);
    QdrFile q;
    StateSpace plant =
        makeStateSpace(Eigen::MatrixXd::Constant(1, 1, -1.0), Eigen::MatrixXd::Ones(1, 1),
                       Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1), "First Order Lag");
    plant.inputs = {{"command", "rad"}};
    plant.outputs = {{"attitude", "rad"}};
    q.putSystem(plant, false);
    q.putSystem(fixtures::threeAxisOpenLoop(2.0, 1.0, 3.0, "Open-Loop System"), false);
    NamedMatrix k{"Kmix", "test gains", Eigen::MatrixXd::Identity(3, 2), {}, {}};
    q.putMatrix(k, false);
    Diagnostics d;
    QVERIFY(q.save(QDir(m_project).filePath("Test.Qdr").toStdString(), d));
    QdrFile eo;
    eo.putSystem(fixtures::threeAxisOpenLoop(2.5, 1.5, 3.5, "Open-Loop System, Engine-9 Out"),
                 false);
    QVERIFY(eo.save(QDir(m_project).filePath("Eng-Out.Qdr").toStdString(), d));
    writeText(QDir(m_project).filePath("Test.Inp"),
              "BATCH MODE INSTRUCTIONS ......\n"
              "Test batch\n"
              "Convert to Matlab  : Matlab files\n"
              "-----------------------------------------\n"
              "CONVERT TO MATLAB FORMAT ......\n"
              "Matlab files\n"
              "! the first-order lag as an m-file and the mixing matrix as ASCII\n"
              "System Title : First Order Lag\n"
              "File Name    : lag.m\n"
              "Matrix Name  : Kmix\n"
              "File Name    : Kmix.mat\n"
              "-----------------------------------------\n"
              "CONVERT TO MATLAB FORMAT ......\n"
              "Broken export\n"
              "System Title : No Such System\n"
              "File Name    : nothing.m\n"
              "-----------------------------------------\n"
              "SYSTEM OF TRANSFER FUNCTIONS ......\n"
              "Actuator 2nd Order\n"
              "! 3.5 Hz second-order gimbal actuator: deflection and gimbal acceleration outputs\n"
              "Continuous\n"
              "TF 1 : Position\n"
              "  Numerator   : 483.6\n"
              "  Denominator : 1.0  30.8  483.6\n"
              "TF 2 : Accel\n"
              "  Numerator   : 483.6  0.0  0.0\n"
              "  Denominator : 1.0  30.8  483.6\n"
              "Input 1 -> TF 1 {Position}, Gain : 1.0\n"
              "Input 1 -> TF 2 {Accel}, Gain : 1.0\n"
              "TF 1 {Position} -> Output 1, Gain : 1.0\n"
              "TF 2 {Accel} -> Output 2, Gain : 1.0\n"
              "Input 1 -> Output 3, Gain : 1.0\n"
              "Input 1 Name : Deflection Command (rad)\n"
              "Output 1 Name : Gimbal Deflection (rad)\n"
              "Output 2 Name : Gimbal Acceleration (rad/sec^2)\n"
              "Output 3 Name : Command Echo (rad)\n"
              "-----------------------------------------\n");
  }

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName("MaxQTest");
    QCoreApplication::setApplicationName("MaxQTest");
    QSettings().clear();
    QVERIFY(m_tmp.isValid());
    makeProject();
  }

  // Without fonts every glyph is a box and nothing fails: guard it.
  void fontsGuard() {
    QVERIFY2(QFontDatabase::families().contains("DejaVu Sans"), "fonts-dejavu-core is missing");
    QVERIFY(!QFontInfo(QGuiApplication::font()).family().isEmpty());
  }

  void scriptedPrompterAnswersInOrderAndRecordsMismatches() {
    ScriptedPrompter p;
    p.expectYesNo(true, "replace");
    p.expectChoice("B");
    p.expectText("vehicle");
    QVERIFY(p.askYesNo("Replace?", "Replace system X?"));
    QCOMPARE(p.choose("t", "q", {"A", "B"}), 1);
    QCOMPARE(*p.getText("t", "name"), QString("vehicle"));
    QCOMPARE(p.pending(), 0);
    QVERIFY(p.failures().isEmpty());
    QVERIFY(!p.askYesNo("t", "unexpected"));  // script empty -> failure recorded, answered no
    QCOMPARE(p.failures().size(), 1);
    p.showMessage(MessageKind::Error, "E", "bad");
    QCOMPARE(p.errors(), QStringList{"E: bad"});
  }

  void plotSpecValidateAndCsv() {
    plot::PlotSpec s;
    auto& p = s.addPanel("panel");
    p.x.label = "t (s)";
    p.curves.push_back(plot::PlotCurve::of("a", {0, 1, 2}, {1, 2}));
    QVERIFY(s.inconsistency().find("x has 3 points, y has 2") != std::string::npos);
    p.curves[0].y.push_back(3);
    QVERIFY(s.inconsistency().empty());
    p.curves.push_back(plot::PlotCurve::of("unsorted", {2, 1}, {0, 0}));
    QVERIFY(s.inconsistency().find("not sorted") != std::string::npos);
    p.curves.back().parametric = true;
    QVERIFY(s.inconsistency().empty());
    const std::string csv = plot::toCsv(s);
    QVERIFY(csv.find("panel,a,t (s),") != std::string::npos);
    QVERIFY(csv.find("2,3\n") != std::string::npos);
  }

  // renderPlot: PNG, PDF, SVG and CSV without a display; a bad extension is a clear error.
  void renderOffscreenAllFormats() {
    NicholsGridOptions g;
    const StateSpace L = thirdOrderLoop(-2.0, "pitch");  // C = +2: L = 2/(s(s+1)(s+2))
    plot::PlotSpec spec =
        plot::nicholsSpec("Pitch", {{"nominal", nichols(L, 0, 0, logspace(-2, 2, 400))}}, g);
    for (const char* ext : {"png", "pdf", "svg", "csv"}) {
      const QString path = m_tmp.filePath(QString("nichols.%1").arg(ext));
      std::string err;
      QVERIFY2(plot::renderPlot(spec, path.toStdString(), 800, 600, &err), err.c_str());
      QVERIFY2(QFileInfo(path).size() > 500, qPrintable(path));
    }
    QVERIFY(readText(m_tmp.filePath("nichols.svg")).contains("<svg"));
    QVERIFY(readText(m_tmp.filePath("nichols.csv")).contains("nominal"));
    std::string err;
    QVERIFY(!plot::renderPlot(spec, m_tmp.filePath("x.bmp").toStdString(), 800, 600, &err));
    QVERIFY2(err.find("unknown extension '.bmp'") != std::string::npos, err.c_str());
    QVERIFY(
        !plot::renderPlot(plot::PlotSpec{}, m_tmp.filePath("y.png").toStdString(), 800, 600, &err));
    QVERIFY(err.find("no panels") != std::string::npos);
  }

  // A 25,000-point Bode pair draws with adaptive sampling; drawing and a replot stay fast.
  void largeCurvesStayResponsive() {
    ScriptedPrompter p;
    PlotPane pane(&p);
    pane.resize(1000, 700);
    const std::vector<double> w = logspace(-4, 2.5, 25000);
    const BodeData b = bode(thirdOrderLoop(-2.0, "pitch"), 0, 0, w);
    QElapsedTimer t;
    t.start();
    pane.setSpec(plot::bodeSpec("Bode", {{"nominal", b}, {"engine out", b}}));
    const auto drawn = pane.drawn();
    QCOMPARE(drawn.size(), size_t(2));
    QCOMPARE(drawn[0].pointCounts, (std::vector<int>{25000, 25000}));
    QVERIFY(drawn[0].xLog);
    QCOMPARE(drawn[0].legendItems, 2);
    QVERIFY(drawn[0].xLo <= 1e-4 * 1.0001 && drawn[0].xHi >= 316.0);
    QString err;
    QVERIFY2(pane.exportTo(m_tmp.filePath("bode.png"), 1000, 700, &err), qPrintable(err));
    const qint64 ms = t.elapsed();
    qInfo("25k-point Bode (2 panels x 2 curves): draw + PNG export %lld ms", ms);
    QVERIFY2(ms < 5000, "drawing 100k points took longer than 5 s");
    // Cursor read-out names the axis quantity.
    const QString r = pane.readoutAt(500, 150);
    QVERIFY2(r.contains("Frequency (rad/s)"), qPrintable(r));
  }

  // Session: project folder, files, a dataset run on the worker, the result in the systems file.
  void sessionRunsConvertDatasetOnWorker() {
    ScriptedPrompter p;
    Session s(&p);
    QVERIFY(s.openProject(m_project));
    QCOMPARE(QFileInfo(s.inpPath()).fileName(), QString("Test.Inp"));
    QCOMPARE(QFileInfo(s.qdrPath()).fileName(), QString("Test.Qdr"));
    QCOMPARE(s.qdrFiles(), (QStringList{"Eng-Out.Qdr", "Test.Qdr"}));
    QCOMPARE(s.datasetTitles("CONVERT TO MATLAB FORMAT"),
             (QStringList{"Matlab files", "Broken export"}));
    QSignalSpy finished(&s, &Session::runFinished);
    QVERIFY(s.runDataset("CONVERT TO MATLAB FORMAT", "Matlab files"));
    QVERIFY(s.isBusy());
    QVERIFY(s.waitForIdle());
    QCOMPARE(finished.count(), 1);
    QVERIFY2(finished.at(0).at(0).toBool(), s.diagnostics().toString().c_str());
    QVERIFY(readText(QDir(m_project).filePath("lag.m")).contains("function [A,B,C,D] = lag"));
    QVERIFY(QFileInfo(QDir(m_project).filePath("Kmix.mat")).size() > 0);
  }

  // The main window flow: Program Functions-style selection dialogs, a run with an error that
  // lands in the diagnostics pane, and double-click opening the editor at the line.
  void mainWindowDiagnosticsOpenEditorAtLine() {
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(m_project));
    DialogScript script;
    script.steps = {{"fileSelectDialog", pickFiles("Test.Inp", "Test.Qdr")},
                    {"datasetSelectDialog", pickDataset("Broken export")}};
    w.setDialogHook(std::ref(script));
    QVERIFY(w.runProgramFlow("CONVERT TO MATLAB FORMAT", "CONVERT TO MATLAB"));
    QVERIFY(w.session()->waitForIdle());
    QCOMPARE(script.seen, (QStringList{"fileSelectDialog", "datasetSelectDialog"}));
    QListWidget* diag = w.diagnosticsList();
    int row = -1;
    for (int i = 0; i < diag->count(); ++i)
      if (diag->item(i)->text().contains("Test.Inp:15:")) row = i;
    QVERIFY2(row >= 0,
             qPrintable(QString("no Test.Inp:15 diagnostic; got:\n%1")
                            .arg(QString::fromStdString(w.session()->diagnostics().toString()))));
    QVERIFY(diag->item(row)->text().contains("No Such System"));
    w.openDiagnostic(row);
    auto* editor = qobject_cast<InpEditor*>(w.tabs()->currentWidget());
    QVERIFY(editor);
    QCOMPARE(editor->editor()->currentLine(), 15);
    QCOMPARE(editor->datasetAtCursor(), QString("Broken export"));
    QVERIFY(p.failures().isEmpty());
  }

  // Export Systems to Matlab: system as function m-file, and a matrix as an ASCII matrix file.
  void exportToMatlabDialogFlow() {
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(m_project));
    DialogScript script;
    script.steps = {
        {"exportMatlabDialog",
         [](QDialog* d) {
           auto* e = static_cast<ExportMatlabDialog*>(d);
           ExportMatlabOptions o;
           o.item = ExportMatlabOptions::Item::System;
           o.format = ExportMatlabOptions::Format::FunctionMFile;
           o.name = "Open-Loop System";
           o.fileName = "openloop";
           e->setOptions(o);
           return int(validationProblem(e->options()).empty() ? QDialog::Accepted
                                                              : QDialog::Rejected);
         }},
        {"exportMatlabDialog", [](QDialog* d) {
           auto* e = static_cast<ExportMatlabDialog*>(d);
           ExportMatlabOptions o;
           o.item = ExportMatlabOptions::Item::Matrix;
           o.format = ExportMatlabOptions::Format::MatrixFiles;
           o.name = "Kmix";
           o.fileName = "ThVC";
           e->setOptions(o);
           return int(e->itemList()->count() == 1 ? QDialog::Accepted : QDialog::Rejected);
         }}};
    w.setDialogHook(std::ref(script));
    QVERIFY(w.exportMatlabFlow());
    QVERIFY(w.session()->waitForIdle());
    QVERIFY(w.exportMatlabFlow());
    QVERIFY(w.session()->waitForIdle());
    const QString m = readText(QDir(m_project).filePath("openloop.m"));
    QVERIFY2(m.contains("function [A,B,C,D] = openloop"), qPrintable(m.left(200)));
    const QString k = readText(QDir(m_project).filePath("ThVC.mat"));
    QCOMPARE(k.trimmed().split('\n').size(), 3);  // 3 x 2 identity, one row per line
    ExportMatlabOptions bad;
    bad.name = "x";
    bad.fileName = "1abc";
    QVERIFY(validationProblem(bad).starts_with("fileName = '1abc': must be a Matlab name"));
    QVERIFY_THROWS_EXCEPTION(MaxqError, bad.validate());
    QVERIFY(p.failures().isEmpty());
  }

  // Frequency Control Analysis: a pane per axis, loop at a time, margins in the table, nominal and
  // engine-out overlays. GM of k/(s(s+1)(s+2)) is 20 log10(6/k) at sqrt(2) rad/s.
  void frequencyAnalysisPanesAndMargins() {
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(m_project));
    // No FREQUENCY CONTROL ANALYSIS dataset in Test.Inp: a system of Test.Qdr, then the overlay
    // from another systems file. The preselected system is the first that pairs up as an open
    // loop (not the first-order lag); legends are the system titles.
    p.expectChoice("Open-Loop System", "Open-loop system");
    p.expectYesNo(true, "Overlay");
    p.expectChoice("An open-loop system of another systems file", "overlay");
    p.expectFile(QDir(m_project).filePath("Eng-Out.Qdr"));
    p.expectChoice("Open-Loop System, Engine-9 Out", "Open-loop system");
    QVERIFY(w.frequencyAnalysisFlow());
    QVERIFY(w.session()->waitForIdle());
    QVERIFY2(p.failures().isEmpty(), qPrintable(p.failures().join("\n")));
    QCOMPARE(p.pending(), 0);
    QCOMPARE(p.choiceDefaults().value(0), QString("Open-Loop System"));
    FrequencyAnalysisPane* pane = w.lastAnalysis();
    QVERIFY2(pane, w.session()->diagnostics().toString().c_str());
    QCOMPARE(pane->axisCount(), 3);
    const double k[3] = {2.0, 1.0, 3.0};
    for (int a = 0; a < 3; ++a) {
      const auto drawn = pane->nicholsPane(a)->drawn();
      QCOMPARE(drawn.size(), size_t(1));
      QCOMPARE(pane->nicholsPane(a)->spec().panels[0].dataCurveCount(), 2);  // nominal + engine out
      int big = 0;
      for (int n : drawn[0].pointCounts) big += n == 25000;
      QCOMPARE(big, 2);
      QTableWidget* t = pane->marginTable(a);
      bool found = false;
      for (int r = 0; r < t->rowCount(); ++r)
        if (t->item(r, 0)->text() == "Open-Loop System" &&
            t->item(r, 1)->text().startsWith("gain margin")) {
          const double gm = t->item(r, 2)->text().split(' ').front().toDouble();
          const double wpc = t->item(r, 3)->text().toDouble();
          QVERIFY2(std::abs(gm - 20 * std::log10(6.0 / k[a])) < 0.01,
                   qPrintable(t->item(r, 2)->text()));
          QVERIFY(std::abs(wpc - std::sqrt(2.0)) < 1e-3);
          found = true;
        }
      QVERIFY(found);
    }
    QCOMPARE(pane->tabs()->tabText(1), QString("Pitch"));
    QString err;
    QVERIFY(pane->nicholsPane(1)->exportTo(m_tmp.filePath("pitch_nichols.csv"), 800, 600, &err));
    QVERIFY(
        readText(m_tmp.filePath("pitch_nichols.csv")).contains("Open-Loop System, Engine-9 Out"));
  }

  // Saving a result whose title exists: replace, or save under another name.
  void saveSystemReplaceOrRename() {
    ScriptedPrompter p;
    Session s(&p);
    QVERIFY(s.openProject(m_project));
    StateSpace g = *s.qdr().findSystem("First Order Lag");
    p.expectChoice("Save under another name", "already");
    p.expectText("First Order Lag, copy");
    QVERIFY(s.saveSystem(g));
    QVERIFY(s.qdr().findSystem("First Order Lag, copy"));
    p.expectChoice("Replace", "already");
    g.D(0, 0) = 0.5;
    QVERIFY(s.saveSystem(g));
    QCOMPARE(s.qdr().findSystem("First Order Lag")->D(0, 0), 0.5);
    Diagnostics d;
    const QdrFile onDisk = QdrFile::load(s.qdrPath().toStdString(), d);
    QCOMPARE(onDisk.findSystem("First Order Lag")->D(0, 0), 0.5);
    QVERIFY(p.failures().isEmpty());
    QCOMPARE(p.pending(), 0);
  }

  // The TF interconnection dialog: the dataset split into tabs; add, modify, delete connections;
  // Run through the core processor; Save in File with the "already exists" question.
  void transferFunctionDialogTabsRunAndSave() {
    ScriptedPrompter p;
    Session s(&p);
    QVERIFY(s.openProject(m_project));
    const Dataset* ds = s.dataset("SYSTEM OF TRANSFER FUNCTIONS", "Actuator 2nd Order");
    QVERIFY(ds);
    TfInterconnectionDialog dlg(&s, *ds);
    QCOMPARE(dlg.blocks(), (QStringList{"TF 1 : Position", "TF 2 : Accel"}));
    QCOMPARE(dlg.table(TfInterconnectionDialog::InputsToTf)->rowCount(), 2);
    QCOMPARE(dlg.table(TfInterconnectionDialog::TfToTf)->rowCount(), 0);
    QCOMPARE(dlg.table(TfInterconnectionDialog::TfToOutput)->rowCount(), 2);
    QCOMPARE(dlg.table(TfInterconnectionDialog::Direct)->rowCount(), 1);
    QCOMPARE(dlg.table(TfInterconnectionDialog::InputDefs)->rowCount(), 1);
    QCOMPARE(dlg.table(TfInterconnectionDialog::OutputDefs)->rowCount(), 3);
    QCOMPARE(dlg.table(TfInterconnectionDialog::Comments)->rowCount(), 1);
    // Unchanged, the dataset runs as written: 1 input, 3 outputs, 4 states; D(3,1) = 1 (echo).
    QVERIFY2(dlg.run(), s.diagnostics().toString().c_str());
    QCOMPARE(dlg.result()->ninputs(), 1);
    QCOMPARE(dlg.result()->noutputs(), 3);
    QCOMPARE(dlg.result()->nstates(), 4);
    QCOMPARE(dlg.result()->D(2, 0), 1.0);
    // Edits: delete the echo, scale the acceleration path, add a second input path to TF 1.
    QVERIFY(dlg.deleteConnection(TfInterconnectionDialog::Direct, 0));
    QVERIFY(dlg.modifyConnection(TfInterconnectionDialog::TfToOutput, 1, "TF 2", "Output 2", 0.5));
    dlg.addConnection(TfInterconnectionDialog::TfToTf, "TF 1", "TF 2", 0.0);
    const std::string text = dlg.datasetText();
    // Added and modified rows carry the names (TF titles, Output j Name definitions).
    QVERIFY(text.find("TF 2 {Accel} -> Output 2 {Gimbal Acceleration}, Gain : 0.5") !=
            std::string::npos);
    QVERIFY(text.find("TF 1 {Position} -> TF 2 {Accel}, Gain : 0") != std::string::npos);
    QVERIFY(text.find("Input 1 -> Output 3") == std::string::npos);
    QVERIFY(text.find("Input 1 -> TF 1 {Position}, Gain : 1.0") !=
            std::string::npos);  // kept verbatim
    QVERIFY2(dlg.run(), s.diagnostics().toString().c_str());
    QCOMPARE(dlg.result()->D(2, 0), 0.0);  // the echo is gone
    // The acceleration output at high frequency -> 483.6 * 0.5 (D of TF 2 scaled by 0.5).
    QVERIFY(std::abs(dlg.result()->D(1, 0) - 0.5 * 483.6) < 1e-9);
    // Save: the title is new -> saved without a question; again -> "already exists" -> rename.
    QVERIFY(dlg.saveInSystemsFile());
    QVERIFY(s.qdr().findSystem("Actuator 2nd Order"));
    p.expectChoice("Save under another name", "already");
    p.expectText("Actuator 2nd Order, edited");
    QVERIFY(dlg.saveInSystemsFile());
    QVERIFY(s.qdr().findSystem("Actuator 2nd Order, edited"));
    QVERIFY(p.failures().isEmpty());
  }

  // The Flixan example's first steps on the vehicle of docs/file-formats/vehicle.md: Flight Vehicle
  // State-Space (select files, select the dataset, run), then Create Mixing Logic/TVC with the
  // Acceleration Control dialog and "save in systems file?", then the systems-file viewer.
  void vehicleModelingAndMixingLogicFlow() {
    const QString doc =
        readText(QString(MAXQ_EXAMPLES_DIR) + "/../../docs/file-formats/vehicle.md");
    QVERIFY2(!doc.isEmpty(), "docs/file-formats/vehicle.md not found");
    const int a = doc.indexOf("```inp\n") + 7;
    const QString vehicleBlock = doc.mid(a, doc.indexOf("```", a) - a);
    QVERIFY(vehicleBlock.startsWith("FLIGHT VEHICLE INPUT DATA"));
    writeText(QDir(m_project).filePath("Vehicle.Inp"), vehicleBlock);
    const QString title = "Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec";

    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(m_project));
    DialogScript script;
    script.steps = {{"fileSelectDialog", pickFiles("Vehicle.Inp", "Vehicle.Qdr")},
                    {"datasetSelectDialog", pickDataset(title)},
                    {"fileSelectDialog", pickFiles("Vehicle.Inp", "Vehicle.Qdr")},
                    {"datasetSelectDialog", pickDataset(title)},
                    {"mixingLogicDialog", [](QDialog* d) {
                       auto* m = static_cast<MixingLogicDialog*>(d);
                       const MixingDialogOptions o =
                           m->options();  // defaults: ThVC, roll pitch yaw
                       return int(o.matrixName == "ThVC" && o.pdot && o.qdot && o.rdot && !o.ax
                                      ? QDialog::Accepted
                                      : QDialog::Rejected);
                     }}};
    w.setDialogHook(std::ref(script));
    QVERIFY(w.runProgramFlow("FLIGHT VEHICLE INPUT DATA", "FLIGHT VEHICLE"));
    QVERIFY(w.session()->waitForIdle());
    const StateSpace* v = w.session()->qdr().findSystem(title.toStdString());
    QVERIFY2(v, w.session()->diagnostics().toString().c_str());
    QVERIFY(v->ninputs() >= 24);
    QVERIFY(v->nstates() >= 8);
    // (the pointer is into the Session's systems file, which later saves replace: keep the sizes)
    const int ns = v->nstates(), ni = v->ninputs(), no = v->noutputs();
    QVERIFY(QFileInfo(QDir(m_project).filePath("Vehicle.Qdr")).size() > 0);

    p.expectYesNo(true, "Save it in systems file");
    QVERIFY(w.mixingLogicFlow());
    QVERIFY(w.session()->waitForIdle());
    QVERIFY2(p.failures().isEmpty(), qPrintable(p.failures().join("\n")));
    QVERIFY2(p.errors().isEmpty(), qPrintable(p.errors().join("\n")));
    const NamedMatrix* k = w.session()->qdr().findMatrix("ThVC");
    QVERIFY2(k, w.session()->diagnostics().toString().c_str());
    QCOMPARE(k->value.rows(), 24);
    QCOMPARE(k->value.cols(), 3);
    QVERIFY(script.steps.empty());
    // The save question showed what was built: K and its check, from the core's summary of the
    // same computation (the core's mixing logic of that vehicle, computed here independently of
    // the GUI flow, gives the saved matrix bit for bit).
    QVERIFY(!p.questions().isEmpty());
    const QString asked = p.questions().back();
    QVERIFY2(asked.contains("K (rows: actuator commands; columns: demands)") &&
                 asked.contains("Check = effectiveness x K") && asked.contains("max |check - I|") &&
                 asked.contains("dpc_1"),
             qPrintable(asked));
    {
      Diagnostics d;
      const InpFile inp = readInpFile(QDir(m_project).filePath("Vehicle.Inp").toStdString(), d);
      MixingRequest req;
      req.vehicleTitle = title.toStdString();
      req.options.matrixName = "ThVC";
      req.options.directions = {MixingDirection::Roll, MixingDirection::Pitch,
                                MixingDirection::Yaw};
      MixingLogic mix;
      QVERIFY2(buildMixingLogic(req, inp, mix, d), d.toString().c_str());
      QVERIFY(mix.K == k->value);
      QVERIFY2(asked.contains(QString::fromStdString(mixingLogicSummary(mix))), qPrintable(asked));
    }

    QdrViewer* viewer = w.openQdrViewer();
    QVERIFY(viewer->showEntry(title));
    QCOMPARE(viewer->table("A")->rowCount(), ns);
    QCOMPARE(viewer->table("Eigenvalues")->rowCount(), ns);
    QCOMPARE(viewer->table("Definitions")->rowCount(), ns + ni + no);
    QVERIFY(viewer->showEntry("ThVC"));
    QCOMPARE(viewer->table("Matrix")->rowCount(), 24);
  }

  // Closed-loop time response: a step into dx/dt = -x + u, y = x; the plotted y(t) = 1 - e^-t.
  void simulationPane() {
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(m_project));
    QVERIFY(w.session()->reloadQdr());
    StateSpace lag = *w.session()->qdr().findSystem("First Order Lag");
    lag.title = "Lag For Simulation";
    lag.D(0, 0) = 0.0;
    QVERIFY(w.session()->saveSystem(lag));
    w.setDialogHook([](QDialog* d) {
      auto* s = qobject_cast<StepResponseDialog*>(d);
      if (!s) return int(QDialog::Rejected);
      StepResponseOptions o;
      o.system = "Lag For Simulation";
      o.inputs = {"command"};
      o.amplitude = 2;
      o.tEnd = 5;
      o.dt = 5.0 / 2000;
      s->setOptions(o);
      return int(s->okButton()->isEnabled() ? QDialog::Accepted : QDialog::Rejected);
    });
    QVERIFY(w.simulationFlow());
    QVERIFY(w.session()->waitForIdle());
    QVERIFY2(p.failures().isEmpty(), qPrintable(p.failures().join("\n")));
    auto* pane = qobject_cast<PlotPane*>(w.tabs()->currentWidget());
    QVERIFY2(pane, w.session()->diagnostics().toString().c_str());
    const plot::PlotSpec& spec = pane->spec();
    QCOMPARE(spec.kind, plot::PlotKind::TimeHistory);
    QCOMPARE(spec.panels.size(), size_t(1));
    const plot::PlotCurve& c = spec.panels[0].curves.at(0);
    QCOMPARE(c.name, std::string("attitude"));
    QVERIFY(std::abs(c.x.back() - 5.0) < 1e-9);
    QVERIFY2(std::abs(c.y.back() - 2.0 * (1.0 - std::exp(-5.0))) < 1e-4,
             qPrintable(QString::number(c.y.back())));
  }

  // Closed-loop singular values: diag(1/(s+1), 2/(s+2)) has sigma_max -> 1 at w -> 0 (both
  // channels have DC gain 1) and 2/w at high frequency; the pane plots both singular values.
  void sigmaPane() {
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(m_project));
    QVERIFY(w.session()->reloadQdr());
    Eigen::MatrixXd A(2, 2), B = Eigen::MatrixXd::Identity(2, 2), C(2, 2),
                             D = Eigen::MatrixXd::Zero(2, 2);
    A << -1, 0, 0, -2;
    C << 1, 0, 0, 2;
    StateSpace t = makeStateSpace(A, B, C, D, "Two Lags");
    t.inputs = {{"c1", "rad"}, {"c2", "rad"}};
    t.outputs = {{"y1", "rad"}, {"y2", "rad"}};
    QVERIFY(w.session()->saveSystem(t));
    auto pick = [](std::vector<std::string> in, std::vector<std::string> out) {
      return [in, out](QDialog* d) {
        auto* s = qobject_cast<SigmaDialog*>(d);
        if (!s) return int(QDialog::Rejected);
        SigmaOptions o;
        o.system = "Two Lags";
        o.inputs = in;
        o.outputs = out;
        s->setOptions(o);
        return int(s->okButton()->isEnabled() ? QDialog::Accepted : QDialog::Rejected);
      };
    };
    w.setDialogHook(pick({"c1", "c2"}, {"y1", "y2"}));
    QVERIFY(w.sigmaFlow());
    QVERIFY(w.session()->waitForIdle());
    QVERIFY2(p.failures().isEmpty(), qPrintable(p.failures().join("\n")));
    auto* pane = qobject_cast<PlotPane*>(w.tabs()->currentWidget());
    QVERIFY2(pane, w.session()->diagnostics().toString().c_str());
    const plot::PlotSpec& spec = pane->spec();
    QCOMPARE(spec.panels.size(), size_t(1));
    QCOMPARE(spec.panels[0].dataCurveCount(), 2);
    const plot::PlotCurve& top = spec.panels[0].curves.at(0);
    QCOMPARE(top.x.size(), size_t(25000));
    // dB on the plot: 0 dB at w = 1e-4, 20 log10(2/316.2) at the top of the grid.
    QVERIFY2(std::abs(top.y.front()) < 1e-6, qPrintable(QString::number(top.y.front())));
    QVERIFY2(std::abs(top.y.back() - 20 * std::log10(2.0 / std::abs(std::complex<double>(
                                                               2.0, std::pow(10.0, 2.5))))) < 1e-6,
             qPrintable(QString::number(top.y.back())));
    // Signals are picked from lists, so a typo cannot name a missing one; a channel choice the
    // dialog does not offer leaves nothing selected there: OK stays disabled and nothing runs.
    w.setDialogHook(pick({"nope"}, {"y1"}));
    QVERIFY(!w.sigmaFlow());
    QVERIFY(p.errors().isEmpty());
  }

  // Zoom, pan and reset: a wheel step over the plot narrows the axis ranges (QCustomPlot range
  // zoom), a drag pans them, Reset View brings back the full data range.
  void wheelZoomsAndResetRestores() {
    PlotPane pane(nullptr);
    plot::PlotSpec spec;
    spec.title = "zoom";
    plot::PlotPanel& panel = spec.addPanel();
    plot::PlotCurve c;
    c.name = "line";
    for (int i = 0; i <= 100; ++i) {
      c.x.push_back(i);
      c.y.push_back(2.0 * i);
    }
    panel.curves.push_back(c);
    pane.setSpec(spec);
    pane.resize(800, 500);
    pane.show();
    (void)QTest::qWaitForWindowExposed(&pane);  // offscreen: returns at once
    const plot::DrawnPanel full = pane.drawn().at(0);
    QWidget* plotWidget = nullptr;  // the QCustomPlot (its header stays out of this test)
    for (QWidget* child : pane.findChildren<QWidget*>())
      if (QString(child->metaObject()->className()) == "QCustomPlot") plotWidget = child;
    QVERIFY(plotWidget);
    const QPointF centre(plotWidget->width() / 2.0, plotWidget->height() / 2.0);
    QWheelEvent wheel(centre, plotWidget->mapToGlobal(centre), QPoint(), QPoint(0, 120),
                      Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(plotWidget, &wheel);
    const plot::DrawnPanel zoomed = pane.drawn().at(0);
    QVERIFY2(zoomed.xHi - zoomed.xLo < full.xHi - full.xLo, qPrintable(QString("%1..%2 vs %3..%4")
                                                                           .arg(zoomed.xLo)
                                                                           .arg(zoomed.xHi)
                                                                           .arg(full.xLo)
                                                                           .arg(full.xHi)));
    // A drag to the right by a quarter of the width moves the visible x range left (towards
    // smaller x) by about a quarter of its span, keeping the span.
    {
      const QPointF from = centre, to = centre + QPointF(plotWidget->width() / 4.0, 0.0);
      QMouseEvent press(QEvent::MouseButtonPress, from, plotWidget->mapToGlobal(from),
                        Qt::LeftButton, Qt::LeftButton, Qt::NoModifier);
      QApplication::sendEvent(plotWidget, &press);
      QMouseEvent move(QEvent::MouseMove, to, plotWidget->mapToGlobal(to), Qt::NoButton,
                       Qt::LeftButton, Qt::NoModifier);
      QApplication::sendEvent(plotWidget, &move);
      QMouseEvent release(QEvent::MouseButtonRelease, to, plotWidget->mapToGlobal(to),
                          Qt::LeftButton, Qt::NoButton, Qt::NoModifier);
      QApplication::sendEvent(plotWidget, &release);
      const plot::DrawnPanel dragged = pane.drawn().at(0);
      const double span = zoomed.xHi - zoomed.xLo;
      QVERIFY2(std::abs((dragged.xHi - dragged.xLo) - span) < 1e-9 * span,
               qPrintable(QString("span %1 vs %2").arg(dragged.xHi - dragged.xLo).arg(span)));
      QVERIFY2(dragged.xLo < zoomed.xLo - 0.1 * span,
               qPrintable(QString("%1..%2 after dragging %3..%4")
                              .arg(dragged.xLo)
                              .arg(dragged.xHi)
                              .arg(zoomed.xLo)
                              .arg(zoomed.xHi)));
    }
    pane.resetView();
    const plot::DrawnPanel reset = pane.drawn().at(0);
    QCOMPARE(reset.xLo, full.xLo);
    QCOMPARE(reset.xHi, full.xHi);
    QCOMPARE(reset.yLo, full.yLo);
    QCOMPARE(reset.yHi, full.yHi);
  }

  // Cancel: a running job sees its next progress callback return false, stops, and reports
  // failure; the systems file is left as it was and the window stays usable.
  void cancelStopsARunningJob() {
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(m_project));
    QVERIFY(w.session()->reloadQdr());
    const auto before = w.session()->qdr().systemTitles();
    auto steps = std::make_shared<std::atomic<int>>(0);
    bool finished = false, finishedOk = true;
    QVERIFY(w.session()->runJob(
        "spin",
        [steps](RunContext& ctx) {
          for (int i = 0; i < 20000; ++i) {
            ++*steps;
            if (ctx.progress && !ctx.progress(i / 20000.0, "spinning")) return false;
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
          }
          return true;
        },
        [&](bool ok) {
          finished = true;
          finishedOk = ok;
        }));
    QTest::qWait(100);
    QVERIFY(w.session()->isBusy());
    w.session()->cancel();
    QVERIFY(w.session()->waitForIdle(10000));
    QVERIFY(finished);
    QVERIFY(!finishedOk);
    QVERIFY2(*steps < 20000, qPrintable(QString::number(steps->load())));
    QCOMPARE(w.session()->qdr().systemTitles(), before);
    QVERIFY(!w.session()->isBusy());
  }

  // Settings: the last project folder and recent files persist; first start opens the example.
  void settingsPersistProjectFolder() {
    QSettings().clear();
    // First start copies the example into Documents/MaxQ (test_first_start): HOME is a scratch
    // folder here, so the test never writes into the real documents folder.
    const QByteArray realHome = qgetenv("HOME");
    qputenv("HOME", m_tmp.filePath("home").toUtf8());
    {
      ScriptedPrompter p;
      MainWindow w(nullptr, &p, true);
      qputenv("HOME", realHome);
      QCOMPARE(w.session()->projectDir(), m_tmp.filePath("home/Documents/MaxQ/multi-engine-rlb"));
      QVERIFY(w.openProject(m_project));
      w.openInputEditor(QDir(m_project).filePath("Test.Inp"));
      w.close();
    }
    QCOMPARE(QSettings().value("project/last").toString(), QFileInfo(m_project).absoluteFilePath());
    ScriptedPrompter p;
    MainWindow w2(nullptr, &p, true);
    QCOMPARE(w2.session()->projectDir(), QFileInfo(m_project).absoluteFilePath());
    QVERIFY(w2.recentFiles().contains(
        QFileInfo(QDir(m_project).filePath("Test.Inp")).absoluteFilePath()));
    QVERIFY(w2.action("actVehicle"));
    QCOMPARE(w2.action("actVehicle")->text(), QString("Flight Vehicle State-Space"));
    QVERIFY(!w2.action("actMixing")->shortcut().isEmpty());
  }
};

QTEST_MAIN(TestGui)
#include "test_gui.moc"
