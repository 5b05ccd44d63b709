// The workbench for daily use (offscreen, asserting on data and widget state, never pixels):
//  * Frequency Control Analysis: the margins the GUI shows are those of `maxq-cli analyze` on the
//    bundled example, nominal and engine out, every axis (both call the core's loop analysis);
//  * Diagnostics: a run's diagnostics replace the previous run's under a header naming the run;
//    the dock reopens on failure, the status bar and run log say why, and the dock is hidden when
//    there is nothing to show;
//  * the margins table: every column visible at the default size, one layout for every axis tab,
//    the governing gain and phase margins marked;
//  * legend labels and system choice: the configurations of the project's FREQUENCY CONTROL
//    ANALYSIS datasets are offered and preselected in order, curves are labelled from them, the
//    system picker preselects an open loop, and a system whose inputs and outputs do not pair up
//    is analysed only after a warning;
//  * the input-file editor: modified marker, Save / Discard / Cancel on close and Exit, Process
//    Dataset at Cursor asks before saving, a font that shows underscores;
//  * file traps: the .Qdr follows the .Inp, one .Qdr list order, unique Matlab export names and
//    a question before overwriting;
//  * shortcuts unique; geometry and the last input and systems files restored from QSettings;
//  * the analysis reports progress per loop and Cancel stops it between loops;
//  * plot export without an extension writes a PNG; the CSV is one block per curve;
//  * small things: one "already exists" question, "1 output", result tabs with their file name,
//    the About box, the Start page's project folder;
//  * time histories: legends beside the panels, events marked on every panel, one time axis.
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QFontInfo>
#include <QFontMetrics>
#include <QHeaderView>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSettings>
#include <QStandardPaths>
#include <QSplitter>
#include <QStackedWidget>
#include <QStatusBar>
#include <QTabWidget>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>
#include <algorithm>
#include <array>
#include <cmath>

#include "common/option_check.hpp"
#include "analysis_panes.hpp"
#include "common/text.hpp"
#include "common/version.hpp"
#include "cli_run.hpp"
#include "dialogs.hpp"
#include "editors.hpp"
#include "linear/state_space.hpp"
#include "main_window.hpp"
#include "plot/plot_builders.hpp"
#include "plot_pane.hpp"
#include "sim/simulator.hpp"
#include <qcustomplot.h>
#include "gui_test_systems.hpp"
#include "prompter.hpp"
#include "session.hpp"

using namespace maxq;
using namespace maxq::gui;

namespace {

// L(s) = k / (s (s+1) (s+2)) per axis (gui_test_systems.hpp).
using fixtures::thirdOrderLoop;
StateSpace openLoop(double kRoll, double kPitch, double kYaw, const std::string& title) {
  return fixtures::threeAxisOpenLoop(kRoll, kPitch, kYaw, title);
}
// A flight-control system: attitude errors in rad to acceleration demands in rad/s^2.
StateSpace flightControl() {
  StateSpace g = openLoop(1, 1, 1, "Flight Control System");
  g.inputs = {{"phi_err", "rad"}, {"theta_err", "rad"}, {"psi_err", "rad"}};
  return g;
}

void writeText(const QString& path, const QString& text) {
  QFile f(path);
  QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
  f.write(text.toUtf8());
}

QString fcaDataset(const QString& title, const QString& configuration, const QString& system) {
  return "FREQUENCY CONTROL ANALYSIS ......\n" + title +
         "\nConfiguration Name                        : " + configuration +
         "\nOpen-Loop System                          : " + system +
         "\nLoop Closure (Positive: u=+y, Negative)   : Positive\n"
         "Loop Names                                : Roll Pitch Yaw\n"
         "Frequency Range Wmin Wmax (rad/s), Points : 1.0E-3  100  2000\n"
         "-----------------------------------------\n";
}

// The row of table `t` for case `c` and margin kind `kind` (prefix), value text; -1 when absent.
QStringList rowsOf(QTableWidget* t, const QString& c, const QString& kindPrefix) {
  QStringList out;
  for (int r = 0; r < t->rowCount(); ++r)
    if (t->item(r, FrequencyAnalysisPane::CaseColumn)->text() == c &&
        t->item(r, FrequencyAnalysisPane::MarginColumn)->text().startsWith(kindPrefix))
      out << t->item(r, FrequencyAnalysisPane::ValueColumn)->text() + " @ " +
                 t->item(r, FrequencyAnalysisPane::FrequencyColumn)->text();
  return out;
}

}  // namespace

class TestGuiWorkbench : public QObject {
  Q_OBJECT
 private:
  QTemporaryDir m_tmp{QString(MAXQ_TEST_TMP) + "/gui-workbench-XXXXXX"};
  QString m_project;

 private slots:
  void initTestCase() {
    QVERIFY(m_tmp.isValid());
    m_project = m_tmp.filePath("project");
    QVERIFY(QDir().mkpath(m_project));
    Diagnostics d;
    QdrFile q;
    q.putSystem(flightControl(), false);
    q.putSystem(openLoop(2.0, 1.0, 3.0, "Open-Loop System"), false);
    QVERIFY(q.save(QDir(m_project).filePath("Test.Qdr").toStdString(), d));
    QdrFile eo;
    eo.putSystem(openLoop(2.5, 1.5, 3.5, "Open-Loop System, Engine Out"), false);
    QVERIFY(eo.save(QDir(m_project).filePath("Other.Qdr").toStdString(), d));
    writeText(QDir(m_project).filePath("Test.Inp"),
              fcaDataset("Stability Analysis", "Test nominal", "Open-Loop System") +
                  "CONVERT TO MATLAB FORMAT ......\n"
                  "Broken export\n"
                  "System Title : No Such System\n"
                  "File Name    : nothing.m\n"
                  "-----------------------------------------\n"
                  "CONVERT TO MATLAB FORMAT ......\n"
                  "Good export\n"
                  "System Title : Open-Loop System\n"
                  "File Name    : openloop.m\n"
                  "-----------------------------------------\n"
                  "SYSTEM OF TRANSFER FUNCTIONS ......\n"
                  "Lag\n"
                  "Continuous\n"
                  "TF 1 : Lag\n"
                  "  Numerator   : 1.0\n"
                  "  Denominator : 1.0  1.0\n"
                  "Input 1 -> TF 1 {Lag}, Gain : 1.0\n"
                  "TF 1 {Lag} -> Output 1, Gain : 1.0\n"
                  "Input 1 Name : u (rad)\n"
                  "Output 1 Name : y (rad)\n"
                  "-----------------------------------------\n");
    writeText(QDir(m_project).filePath("Other.Inp"),
              fcaDataset("Stability Analysis, Engine Out", "Test engine out",
                         "Open-Loop System, Engine Out"));
  }

  // #16: the GUI's Frequency Control Analysis and `maxq-cli analyze` show the same margins on the
  // bundled example (both batch sets run by the CLI), nominal and engine out, every axis.
  void marginsEqualThoseOfCliAnalyze() {
    const QString dir = m_tmp.filePath("example");
    QVERIFY(QDir().mkpath(dir));
    const QDir src(QString(MAXQ_EXAMPLES_DIR) + "/multi-engine-rlb");
    for (const QString f : {"Multi-Eng-RLB.Inp", "Eng-Out-RLB.Inp"})
      QVERIFY2(QFile::copy(src.filePath(f), QDir(dir).filePath(f)), qPrintable(f));
    const QString out = m_tmp.filePath("example-report");
    const test::CliRun cli =
        test::runCli({"analyze", dir.toStdString(), "--out", out.toStdString(), "--no-plots"});
    QVERIFY2(cli.code == 0, (cli.out + cli.err).c_str());
    QFile json(QDir(out).filePath("report.json"));
    QVERIFY(json.open(QIODevice::ReadOnly));
    const QJsonArray configs =
        QJsonDocument::fromJson(json.readAll()).object().value("configurations").toArray();
    QCOMPARE(configs.size(), 2);

    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(dir));
    QCOMPARE(QFileInfo(w.session()->inpPath()).fileName(), QString("Eng-Out-RLB.Inp"));
    const QString engineOut =
        "Engine 9 out (8 engines): dataset 'Stability Analysis, Engine-9 Out' of Eng-Out-RLB.Inp";
    const QString nominal =
        "Nominal (9 engines): dataset 'Stability Analysis' of Multi-Eng-RLB.Inp";
    p.expectChoice(nominal, "Configuration to analyse");
    p.expectYesNo(true, "Overlay");
    p.expectChoice(engineOut, "Configuration to overlay");
    QVERIFY(w.frequencyAnalysisFlow());
    QVERIFY(w.session()->waitForIdle(300000));
    QVERIFY2(p.failures().isEmpty(), qPrintable(p.failures().join("\n")));
    FrequencyAnalysisPane* pane = w.lastAnalysis();
    QVERIFY2(pane, w.session()->diagnostics().toString().c_str());
    QCOMPARE(pane->axisCount(), 3);
    int compared = 0;
    for (const QJsonValue& cv : configs) {
      const QJsonObject c = cv.toObject();
      const QString name = c.value("name").toString();
      const LoopAnalysisResult* gui = nullptr;
      for (const LoopAnalysisResult& r : pane->configurations())
        if (QString::fromStdString(r.spec.configuration) == name) gui = &r;
      QVERIFY2(gui, qPrintable(name));
      const QJsonArray axes = c.value("axes").toArray();
      QCOMPARE(axes.size(), 3);
      for (int a = 0; a < 3; ++a) {
        const QJsonObject ax = axes[a].toObject();
        QCOMPARE(pane->tabs()->tabText(a), ax.value("name").toString());
        const MarginReport& m = gui->axes[static_cast<size_t>(a)].margins;
        const QJsonArray gms = ax.value("gain_margins").toArray(),
                         pms = ax.value("phase_margins").toArray();
        QCOMPARE(static_cast<int>(m.gainMargins.size()), gms.size());
        QCOMPARE(static_cast<int>(m.phaseMargins.size()), pms.size());
        QStringList cliGm, cliPm;
        for (int k = 0; k < gms.size(); ++k) {
          const double db = gms[k].toObject().value("db").toDouble(),
                       wk = gms[k].toObject().value("w").toDouble();
          QVERIFY(std::abs(m.gainMargins[static_cast<size_t>(k)].db - db) <=
                  1e-9 * (1 + std::abs(db)));
          QVERIFY(std::abs(m.gainMargins[static_cast<size_t>(k)].w - wk) <= 1e-9 * (1 + wk));
          cliGm << QString("%1 dB @ %2").arg(db, 0, 'f', 2).arg(QString::number(wk, 'g', 5));
        }
        for (int k = 0; k < pms.size(); ++k) {
          const double deg = pms[k].toObject().value("deg").toDouble(),
                       wk = pms[k].toObject().value("w").toDouble();
          QVERIFY(std::abs(m.phaseMargins[static_cast<size_t>(k)].deg - deg) <=
                  1e-9 * (1 + std::abs(deg)));
          cliPm << QString("%1 deg @ %2").arg(deg, 0, 'f', 2).arg(QString::number(wk, 'g', 5));
        }
        // What the table shows is what the report holds.
        QTableWidget* t = pane->marginTable(a);
        QCOMPARE(rowsOf(t, name, "gain margin"), cliGm);
        QCOMPARE(rowsOf(t, name, "phase margin"), cliPm);
        QCOMPARE(rowsOf(t, name, "closed loop").size(), 1);
        qInfo("%s %s: GM %s; PM %s", qPrintable(name), qPrintable(ax.value("name").toString()),
              qPrintable(cliGm.join(", ")), qPrintable(cliPm.join(", ")));
        compared += static_cast<int>(cliGm.size() + cliPm.size());
      }
    }
    QVERIFY(compared >= 12);  // at least a GM and a PM per axis and configuration
  }

  // #12.1: diagnostics per run, with a header; dock reopened on failure; the reason in the status
  // bar and the run log; nothing shown (and no room taken) after a good run.
  void diagnosticsPerRunWithReason() {
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(m_project));
    QVERIFY(w.session()->selectFiles("Test.Inp", "Test.Qdr"));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QDockWidget* dock = w.diagnosticsDock();
    QVERIFY(dock);
    QVERIFY2(!dock->isVisible(), "the dock takes room although nothing is wrong");
    dock->close();  // the user closed it
    // A failing run: the dock reopens, the header names the run, the reason is everywhere.
    QVERIFY(w.session()->runDataset("CONVERT TO MATLAB FORMAT", "Broken export"));
    QVERIFY(w.session()->waitForIdle());
    QVERIFY(dock->isVisible());
    QListWidget* list = w.diagnosticsList();
    QVERIFY(list->count() >= 2);
    QVERIFY2(list->item(0)->text().startsWith("Broken export, ") &&
                 list->item(0)->text().contains("1 error(s)"),
             qPrintable(list->item(0)->text()));
    QVERIFY(list->item(0)->font().bold());
    QVERIFY(list->item(1)->text().contains("No Such System"));
    const QString reason = w.session()->lastFailure();
    QVERIFY2(reason.contains("No Such System"), qPrintable(reason));
    QVERIFY2(w.statusBar()->currentMessage().contains("failed: ") &&
                 w.statusBar()->currentMessage().contains("No Such System"),
             qPrintable(w.statusBar()->currentMessage()));
    QVERIFY(w.session()->logTextSoFar().contains("Broken export: failed: " + reason));
    QVERIFY(!w.statusBar()->currentMessage().contains("see Diagnostics"));
    // A good run next: the previous run's error is gone, and the dock with it.
    QVERIFY(w.session()->runDataset("CONVERT TO MATLAB FORMAT", "Good export"));
    QVERIFY(w.session()->waitForIdle());
    QVERIFY2(w.session()->diagnostics().all().empty(),
             w.session()->diagnostics().toString().c_str());
    QCOMPARE(list->count(), 0);
    QVERIFY(!dock->isVisible());
    QVERIFY(w.session()->lastFailure().isEmpty());
    QCOMPARE(w.statusBar()->currentMessage(), QString("Good export: done"));
    QVERIFY(QFileInfo(QDir(m_project).filePath("openloop.m")).size() > 0);
  }

  // #12.2 and #12.3 on the small project: datasets offered and preselected, labels from them,
  // the margins table laid out once for every axis with every column visible and the governing
  // margins marked.
  void legendLabelsFromDatasetsAndMarginsTable() {
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(m_project));
    QVERIFY(w.session()->selectFiles("Test.Inp", "Test.Qdr"));
    const QString nominal = "Test nominal: dataset 'Stability Analysis' of Test.Inp";
    const QString other = "Test engine out: dataset 'Stability Analysis, Engine Out' of Other.Inp";
    // Enter on each question: the preselected options.
    p.expectChoice(nominal, "Configuration to analyse");
    p.expectYesNo(true, "Overlay");
    p.expectChoice(other, "Configuration to overlay");
    QVERIFY(w.frequencyAnalysisFlow());
    QVERIFY(w.session()->waitForIdle());
    QVERIFY2(p.failures().isEmpty(), qPrintable(p.failures().join("\n")));
    QCOMPARE(p.choiceDefaults(), (QStringList{nominal, other}));
    FrequencyAnalysisPane* pane = w.lastAnalysis();
    QVERIFY2(pane, w.session()->diagnostics().toString().c_str());
    // Labels from the datasets' configuration names, in the legend of every chart.
    for (int a = 0; a < pane->axisCount(); ++a) {
      const plot::PlotPanel& panel = pane->nicholsPane(a)->spec().panels[0];
      QStringList names;
      for (const plot::PlotCurve& c : panel.curves)
        if (c.role == plot::CurveRole::Data) names << QString::fromStdString(c.name);
      QCOMPARE(names, (QStringList{"Test nominal", "Test engine out"}));
    }
    // The dataset's grid is used (2000 points, not the default 25,000).
    QCOMPARE(pane->configurations()[0].w.size(), size_t(2000));
    QCOMPARE(pane->configurations()[1].w.size(), size_t(2000));

    // Margins table at the default size: every column inside the viewport, one splitter.
    w.resize(1200, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QCOMPARE(pane->findChildren<QSplitter*>().size(), 1);
    int width = -1;
    for (int a = 0; a < pane->axisCount(); ++a) {
      pane->tabs()->setCurrentIndex(a);
      QApplication::processEvents();
      QCOMPARE(pane->tableStack()->currentWidget(), static_cast<QWidget*>(pane->marginTable(a)));
      QTableWidget* t = pane->marginTable(a);
      QVERIFY(t->isVisible());
      for (int c = 0; c <= FrequencyAnalysisPane::FrequencyColumn; ++c) {
        const int right = t->horizontalHeader()->sectionViewportPosition(c) + t->columnWidth(c);
        QVERIFY2(right <= t->viewport()->width(),
                 qPrintable(QString("axis %1 column %2 ends at %3 px, viewport %4 px")
                                .arg(a)
                                .arg(c)
                                .arg(right)
                                .arg(t->viewport()->width())));
        // every cell's text fits its column
        for (int r = 0; r < t->rowCount(); ++r)
          QVERIFY(t->fontMetrics().horizontalAdvance(t->item(r, c)->text()) <= t->columnWidth(c));
      }
      if (width < 0) width = t->width();
      QCOMPARE(t->width(), width);  // the same layout on every axis tab
    }
    // A widened table applies to every axis: one splitter holds the tabs and the table stack.
    QSplitter* split = pane->splitter();
    QCOMPARE(split->widget(0), static_cast<QWidget*>(pane->tabs()));
    QCOMPARE(split->widget(1), static_cast<QWidget*>(pane->tableStack()));
    const QList<int> sizes = split->sizes();
    split->setSizes({sizes[0] - 100, sizes[1] + 100});
    QApplication::processEvents();
    for (int a = 0; a < pane->axisCount(); ++a) {
      pane->tabs()->setCurrentIndex(a);
      QApplication::processEvents();
      QCOMPARE(pane->marginTable(a)->width(), width + 100);
    }
    // Governing margins: exactly one gain margin and one phase margin per case, the core's picks.
    for (int a = 0; a < pane->axisCount(); ++a) {
      QTableWidget* t = pane->marginTable(a);
      for (size_t c = 0; c < pane->configurations().size(); ++c) {
        const LoopAnalysisResult& r = pane->configurations()[c];
        const MarginReport& m = r.axes[static_cast<size_t>(a)].margins;
        QVERIFY(m.gm && m.pm);
        QStringList governing;
        for (int row = 0; row < t->rowCount(); ++row)
          if (t->item(row, FrequencyAnalysisPane::CaseColumn)->text() ==
                  QString::fromStdString(r.spec.configuration) &&
              t->item(row, FrequencyAnalysisPane::GoverningColumn)->text() == "governing") {
            QVERIFY(t->item(row, FrequencyAnalysisPane::ValueColumn)->font().bold());
            governing << t->item(row, FrequencyAnalysisPane::ValueColumn)->text();
          }
        QCOMPARE(governing, (QStringList{QString("%1 dB").arg(m.gm->db, 0, 'f', 2),
                                         QString("%1 deg").arg(m.pm->deg, 0, 'f', 2)}));
        // the analytic value: GM = 20 log10(6/k) of k/(s(s+1)(s+2))
        const double k = (c == 0 ? std::array{2.0, 1.0, 3.0}
                                 : std::array{2.5, 1.5, 3.5})[static_cast<size_t>(a)];
        QVERIFY(std::abs(m.gm->db - 20 * std::log10(6.0 / k)) < 0.01);
      }
    }
  }

  // #12.3: without a dataset, the system picker preselects the first system that pairs up as an
  // open loop (not the flight-control system listed first), labels the curve with its title, and
  // warns before analysing a system whose inputs and outputs do not pair up.
  void systemChoicePreselectsAnOpenLoopAndWarns() {
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(m_project));
    QVERIFY(w.session()->selectFiles("Test.Inp", "Test.Qdr"));
    p.expectChoice("An open-loop system of Test.Qdr", "Configuration to analyse");
    p.expectChoice("Flight Control System", "Open-loop system");
    p.expectYesNo(false, "do not pair up");
    QVERIFY(!w.frequencyAnalysisFlow());
    QVERIFY2(p.failures().isEmpty(), qPrintable(p.failures().join("\n")));
    QCOMPARE(p.choiceDefaults().value(1), QString("Open-Loop System"));
    QVERIFY2(p.questions().last().contains("'theta_err (rad)'") ||
                 p.questions().last().contains("'phi_err (rad)'"),
             qPrintable(p.questions().last()));
    QCOMPARE(p.pending(), 0);
    // The preselected system: analysed, labelled with its title, no warning.
    p.expectChoice("An open-loop system of Test.Qdr", "Configuration to analyse");
    p.expectChoice("Open-Loop System", "Open-loop system");
    p.expectYesNo(false, "Overlay");
    QVERIFY(w.frequencyAnalysisFlow());
    QVERIFY(w.session()->waitForIdle());
    QVERIFY2(p.failures().isEmpty(), qPrintable(p.failures().join("\n")));
    QCOMPARE(p.pending(), 0);
    FrequencyAnalysisPane* pane = w.lastAnalysis();
    QVERIFY(pane);
    QCOMPARE(pane->configurations().size(), size_t(1));
    QStringList names;
    for (const plot::PlotCurve& c : pane->nicholsPane(0)->spec().panels[0].curves)
      if (c.role == plot::CurveRole::Data) names << QString::fromStdString(c.name);
    QCOMPARE(names, QStringList{"Open-Loop System"});
    // The core's pairing check itself.
    QVERIFY(openLoopPairingProblem(openLoop(1, 1, 1, "G"), 3).empty());
    QVERIFY(!openLoopPairingProblem(flightControl(), 3).empty());
    QVERIFY(!openLoopPairingProblem(thirdOrderLoop(1, "roll"), 3).empty());  // 1 input, 3 loops
  }

  // #12.4: the input-file editor shows a modified marker; closing its tab or the window with
  // unsaved edits asks Save / Discard / Cancel; Process Dataset at Cursor asks before saving; the
  // font shows underscores.
  void editorAsksBeforeLosingOrSavingEdits() {
    const QString path = QDir(m_project).filePath("Test.Inp");
    const QString original = [&] {
      QFile f(path);
      return f.open(QIODevice::ReadOnly) ? QString::fromUtf8(f.readAll()) : QString();
    }();
    auto onDisk = [&] {
      QFile f(path);
      return f.open(QIODevice::ReadOnly) ? QString::fromUtf8(f.readAll()) : QString();
    };
    ScriptedPrompter p;
    auto* w = new MainWindow(nullptr, &p, false);
    QVERIFY(w->openProject(m_project));
    QVERIFY(w->session()->selectFiles("Test.Inp", "Test.Qdr"));
    w->show();
    InpEditor* e = w->openInputEditor();
    QVERIFY(e);
    const int tab = w->tabs()->indexOf(e);
    QCOMPARE(w->tabs()->tabText(tab), QString("Test.Inp"));
    QVERIFY(!e->isModified());
    // The font: fixed pitch, the underscore drawn inside the line box.
    const QFont font = e->editor()->font();
    QVERIFY(QFontInfo(font).fixedPitch());
    const QFontMetrics fm(font);
    QVERIFY2(fm.boundingRect(QLatin1Char('_')).bottom() < fm.descent(),
             qPrintable(QString("%1: underscore bottom %2, descent %3")
                            .arg(QFontInfo(font).family())
                            .arg(fm.boundingRect(QLatin1Char('_')).bottom())
                            .arg(fm.descent())));

    e->editor()->appendPlainText("! theta_err edited");
    QVERIFY(e->isModified());
    QCOMPARE(w->tabs()->tabText(tab), QString("Test.Inp *"));
    // Close the tab: Cancel keeps it and the edits.
    p.expectChoice("Cancel", "unsaved changes");
    emit w->tabs()->tabCloseRequested(tab);
    QCOMPARE(w->tabs()->indexOf(e), tab);
    QVERIFY(e->isModified());
    // Process Dataset at Cursor with unsaved edits: asks; "no" runs nothing and saves nothing.
    e->editor()->gotoLine(16);  // "System Title : Open-Loop System" of "Good export"
    QCOMPARE(e->datasetAtCursor(), QString("Good export"));
    p.expectYesNo(false, "Save the changes to Test.Inp and run");
    QVERIFY(!e->processDatasetAtCursor());
    QVERIFY(!w->session()->isBusy());
    QCOMPARE(onDisk(), original);
    // Exit: Cancel keeps the window open.
    p.expectChoice("Cancel", "unsaved changes");
    QVERIFY(!w->close());
    QVERIFY(w->isVisible());
    // Exit from the menu: Discard leaves the file as it was and closes.
    p.expectChoice("Discard", "unsaved changes");
    w->action("actExit")->trigger();
    QVERIFY(!w->isVisible());
    QCOMPARE(onDisk(), original);
    QVERIFY2(p.failures().isEmpty(), qPrintable(p.failures().join("\n")));
    QCOMPARE(p.pending(), 0);
    delete w;

    // Save on Exit writes the edits; Process Dataset at Cursor says it saves, then runs.
    MainWindow w2(nullptr, &p, false);
    QVERIFY(w2.openProject(m_project));
    QVERIFY(w2.session()->selectFiles("Test.Inp", "Test.Qdr"));
    w2.show();
    InpEditor* e2 = w2.openInputEditor();
    e2->editor()->appendPlainText("! saved before the run");
    e2->editor()->gotoLine(16);
    p.expectYesNo(true, "Save the changes to Test.Inp and run");
    QVERIFY(e2->processDatasetAtCursor());
    QVERIFY(w2.session()->waitForIdle());
    QVERIFY(onDisk().endsWith("! saved before the run\n") ||
            onDisk().endsWith("! saved before the run"));
    QCOMPARE(w2.tabs()->tabText(w2.tabs()->indexOf(e2)), QString("Test.Inp"));
    e2->editor()->appendPlainText("! saved on exit");
    p.expectChoice("Save", "unsaved changes");
    QVERIFY(w2.close());
    QVERIFY(onDisk().contains("! saved on exit"));
    QVERIFY2(p.failures().isEmpty(), qPrintable(p.failures().join("\n")));
    QCOMPARE(p.pending(), 0);
    // restore the project's input file for the other tests
    writeText(path, original);
  }

  // #12.5: choosing an .Inp chooses its .Qdr; the .Qdr list keeps one order whichever file is
  // current; Matlab export default names are unique, and an existing file is replaced only after
  // asking.
  void fileTraps() {
    FileSelectDialog d(m_project, nullptr);
    const QStringList inps{"Other.Inp", "Test.Inp", "Vehicle.Inp"};
    const QStringList qdrs{"Other.Qdr", "Test.Qdr"};
    d.setFiles(inps, qdrs, "Test.Inp", "Test.Qdr");
    QCOMPARE(d.qdrName(), QString("Test.Qdr"));
    QVERIFY(d.selectInp("Other.Inp"));
    QCOMPARE(d.qdrName(), QString("Other.Qdr"));
    QVERIFY(d.selectInp("Vehicle.Inp"));  // not built yet: its systems file is offered and chosen
    QCOMPARE(d.qdrName(), QString("Vehicle.Qdr"));
    auto items = [](QListWidget* l) {
      QStringList out;
      for (int i = 0; i < l->count(); ++i) out << l->item(i)->text();
      return out;
    };
    const QStringList order = items(d.qdrList());
    QCOMPARE(order, (QStringList{"Other.Qdr", "Test.Qdr", "Vehicle.Qdr"}));
    for (const QString& current :
         {QString("Vehicle.Qdr"), QString("New.Qdr"), QString("Other.Qdr")}) {
      FileSelectDialog again(m_project, nullptr);
      again.setFiles(inps, qdrs, "Vehicle.Inp", current);
      QStringList expected = order;
      if (!expected.contains(current)) {
        expected << current;
        std::sort(expected.begin(), expected.end(), [](const QString& a, const QString& b) {
          return a.compare(b, Qt::CaseInsensitive) < 0;
        });
      }
      QCOMPARE(items(again.qdrList()), expected);
      QCOMPARE(again.qdrName(), current);
    }

    // Default export names: the nominal and engine-out vehicle titles share their first 40
    // characters, their default names do not.
    const QString nominal = "Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec";
    const QString engineOut =
        "Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec, Engine-9 Out";
    const QString a = ExportMatlabDialog::defaultFileName(nominal),
                  b = ExportMatlabDialog::defaultFileName(engineOut);
    QCOMPARE(a, QString("Throttable_Multi_Engine_Launch_Vehicle_at_Max_Q_T_72_sec"));
    QVERIFY2(a != b && b.size() <= 63 && b.endsWith("Engine_9_Out"), qPrintable(b));
    ExportMatlabOptions ok;
    ok.name = "x";
    ok.fileName = b.toStdString();
    QVERIFY(validationProblem(ok).empty());
    QCOMPARE(ExportMatlabDialog::defaultFileName("A-B", {"A_B"}), QString("A_B_2"));
    {
      ExportMatlabDialog dlg("Test.Qdr", {"A-B", "A B"}, {});
      QVERIFY(dlg.itemList()->count() == 2);
      dlg.itemList()->setCurrentRow(0);
      const std::string first = dlg.options().fileName;
      dlg.itemList()->setCurrentRow(1);
      QVERIFY(dlg.options().fileName != first);
    }
    // Ask before overwriting: "no" leaves the file alone, "yes" replaces it.
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(m_project));
    QVERIFY(w.session()->selectFiles("Test.Inp", "Test.Qdr"));
    const QString target = QDir(m_project).filePath("existing.m");
    writeText(target, "% keep me\n");
    auto exportTo = [](QDialog* dlg) {
      auto* e = static_cast<ExportMatlabDialog*>(dlg);
      ExportMatlabOptions o;
      o.name = "Open-Loop System";
      o.fileName = "existing";
      e->setOptions(o);
      return int(QDialog::Accepted);
    };
    w.setDialogHook(exportTo);
    p.expectChoice("Cancel", "File 'existing.m' is already in project folder project");
    QVERIFY(!w.exportMatlabFlow());
    QVERIFY(w.session()->waitForIdle());
    QFile f(target);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QCOMPARE(QString::fromUtf8(f.readAll()), QString("% keep me\n"));
    f.close();
    p.expectChoice("Replace", "File 'existing.m' is already in project folder project");
    QVERIFY(w.exportMatlabFlow());
    QVERIFY(w.session()->waitForIdle());
    QVERIFY(f.open(QIODevice::ReadOnly));
    QVERIFY(QString::fromUtf8(f.readAll()).contains("function [A,B,C,D] = existing"));
    QVERIFY2(p.failures().isEmpty(), qPrintable(p.failures().join("\n")));
    QCOMPARE(p.pending(), 0);
  }

  // #12.7: no two actions share a shortcut (Ctrl+Q is Exit only); the window geometry and the
  // last input and systems files round-trip through QSettings.
  void shortcutsUniqueAndSettingsRoundTrip() {
    {
      ScriptedPrompter p;
      MainWindow w(nullptr, &p, false);
      QMap<QString, QString> owner;
      int bound = 0;
      for (QAction* a : w.findChildren<QAction*>())
        for (const QKeySequence& k : a->shortcuts()) {
          const QString key = k.toString(QKeySequence::PortableText);
          QVERIFY2(!owner.contains(key),
                   qPrintable(QString("%1 is bound to both %2 and %3")
                                  .arg(key, owner.value(key), a->objectName())));
          owner[key] = a->objectName();
          ++bound;
        }
      QVERIFY(bound >= 15);
      QCOMPARE(owner.value("Ctrl+Q"), QString("actExit"));
      QCOMPARE(owner.value("Ctrl+Shift+V"), QString("actViewQuad"));
    }
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName("MaxQWorkbenchTest");
    QCoreApplication::setApplicationName("MaxQWorkbenchTest");
    QSettings().clear();
    QSettings().setValue("project/last", QFileInfo(m_project).absoluteFilePath());
    ScriptedPrompter p;
    {
      MainWindow w(nullptr, &p, true);
      QCOMPARE(w.session()->projectDir(), QFileInfo(m_project).absoluteFilePath());
      QVERIFY(w.session()->selectFiles("Other.Inp", "Other.Qdr"));
      w.resize(910, 630);
      w.show();
      QVERIFY(QTest::qWaitForWindowExposed(&w));
      QVERIFY(w.close());
    }
    MainWindow again(nullptr, &p, true);
    QCOMPARE(again.size(), QSize(910, 630));
    QCOMPARE(QFileInfo(again.session()->inpPath()).fileName(), QString("Other.Inp"));
    QCOMPARE(QFileInfo(again.session()->qdrPath()).fileName(), QString("Other.Qdr"));
    QVERIFY2(p.failures().isEmpty(), qPrintable(p.failures().join("\n")));
    QSettings().clear();
  }

  // #12.12: Frequency Control Analysis reports progress per loop and configuration; Cancel takes
  // effect between loops (before the last one) and opens no pane.
  void analysisProgressPerLoopAndCancel() {
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(m_project));
    QVERIFY(w.session()->selectFiles("Test.Inp", "Test.Qdr"));
    QStringList labels;
    QList<double> fractions;
    connect(w.session(), &Session::progress, this, [&](double f, const QString& what) {
      labels << what;
      fractions << f;
    });
    auto script = [&p] {
      p.expectChoice("Test nominal: dataset 'Stability Analysis' of Test.Inp",
                     "Configuration to analyse");
      p.expectYesNo(true, "Overlay");
      p.expectChoice("Test engine out: dataset 'Stability Analysis, Engine Out' of Other.Inp",
                     "Configuration to overlay");
    };
    script();
    QVERIFY(w.frequencyAnalysisFlow());
    QVERIFY(w.session()->waitForIdle());
    QApplication::processEvents();
    QCOMPARE(labels, (QStringList{"Roll loop of Test nominal", "Pitch loop of Test nominal",
                                  "Yaw loop of Test nominal", "Roll loop of Test engine out",
                                  "Pitch loop of Test engine out", "Yaw loop of Test engine out"}));
    for (int k = 0; k < fractions.size(); ++k) QVERIFY(std::abs(fractions[k] - k / 6.0) < 1e-12);
    FrequencyAnalysisPane* done = w.lastAnalysis();
    QVERIFY(done);
    const int tabs = w.tabs()->count();
    // Cancel as soon as the run starts: it stops between loops, before the last one.
    labels.clear();
    script();
    QVERIFY(w.frequencyAnalysisFlow());
    w.session()->cancel();
    QVERIFY(w.session()->waitForIdle());
    QApplication::processEvents();
    QVERIFY2(p.failures().isEmpty(), qPrintable(p.failures().join("\n")));
    QVERIFY2(labels.size() < 6, qPrintable(labels.join(" | ")));
    QVERIFY2(w.session()->lastFailure().contains("cancelled before the"),
             qPrintable(w.session()->lastFailure()));
    QCOMPARE(w.lastAnalysis(), done);
    QCOMPARE(w.tabs()->count(), tabs);
  }

  // #12.9: a plot exported without an extension is a PNG; the CSV is one block per data curve
  // ("# panel,curve,x,y", a header "panel,curve,x label,y label", x,y rows, a blank line).
  void plotExportDefaultsToPngAndCsvBlocks() {
    plot::PlotSpec spec;
    plot::PlotPanel& panel = spec.addPanel("Attitude");
    panel.x.label = "t (s)";
    panel.y.label = "(deg)";
    panel.curves.push_back(plot::PlotCurve::of("theta", {0, 1, 2, 3}, {0, 1, 4, 9}));
    panel.curves.push_back(plot::PlotCurve::of("psi", {0, 2}, {1, -1}));
    ScriptedPrompter p;
    PlotPane pane(&p);
    pane.setSpec(spec);
    pane.resize(640, 480);
    const QString stem = m_tmp.filePath("exported");
    p.expectFile(stem, "Export Plot");
    auto* button = pane.findChild<QPushButton*>("exportPlot");
    QVERIFY(button);
    button->click();
    QVERIFY2(p.errors().isEmpty(), qPrintable(p.errors().join("\n")));
    QCOMPARE(p.pending(), 0);
    QVERIFY(!QFileInfo::exists(stem));
    QFile png(stem + ".png");
    QVERIFY(png.open(QIODevice::ReadOnly));
    QCOMPARE(png.read(8), QByteArray("\x89PNG\r\n\x1a\n", 8));
    QCOMPARE(PlotPane::exportPathFor("a."), QString("a.png"));
    QCOMPARE(PlotPane::exportPathFor("a.svg"), QString("a.svg"));
    // CSV blocks
    QString err;
    QVERIFY2(pane.exportTo(m_tmp.filePath("exported.csv"), 640, 480, &err), qPrintable(err));
    QFile csv(m_tmp.filePath("exported.csv"));
    QVERIFY(csv.open(QIODevice::ReadOnly));
    const QStringList blocks = QString::fromUtf8(csv.readAll()).split("\n\n", Qt::SkipEmptyParts);
    QCOMPARE(blocks.size(), 2);
    const QList<int> sizes{4, 2};
    const QStringList names{"theta", "psi"};
    for (int b = 0; b < 2; ++b) {
      const QStringList lines = blocks[b].split('\n', Qt::SkipEmptyParts);
      QCOMPARE(lines.value(0), QString("# panel,curve,x,y"));
      QCOMPARE(lines.value(1), QString("Attitude,%1,t (s),(deg)").arg(names[b]));
      QCOMPARE(lines.size(), 2 + sizes[b]);
      for (int r = 2; r < lines.size(); ++r) {
        const QStringList f = lines[r].split(',');
        QCOMPARE(f.size(), 2);
        bool okX = false, okY = false;
        f[0].toDouble(&okX);
        f[1].toDouble(&okY);
        QVERIFY(okX && okY);
      }
    }
  }

  // #12.13: one "already exists" question everywhere; "1 output"; result tabs name their file
  // and never repeat a title; the About box gives the version, libraries and licence; the Start
  // page names the project folder and files.
  void smallThings() {
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(m_project));
    QVERIFY(w.session()->selectFiles("Test.Inp", "Test.Qdr"));
    // The Start page.
    auto* start = w.findChild<QLabel*>("startPage");
    QVERIFY(start);
    QVERIFY2(
        start->text().contains(QDir::toNativeSeparators(QFileInfo(m_project).absoluteFilePath())),
        qPrintable(start->text()));
    QVERIFY(start->text().contains("Test.Inp") && start->text().contains("Test.Qdr"));
    // A processor run that would replace a system, and saving a system under an existing title:
    // the same question, the same options (without renaming for the run).
    QVERIFY(w.session()->runDataset("SYSTEM OF TRANSFER FUNCTIONS", "Lag"));
    QVERIFY(w.session()->waitForIdle());
    QVERIFY2(w.session()->qdr().findSystem("Lag"), w.session()->diagnostics().toString().c_str());
    p.expectChoice("Cancel", "System 'Lag' is already in systems file Test.Qdr");
    QVERIFY(w.session()->runDataset("SYSTEM OF TRANSFER FUNCTIONS", "Lag"));
    QVERIFY(w.session()->waitForIdle());
    p.expectChoice("Cancel", "System 'Lag' is already in systems file Test.Qdr");
    QVERIFY(!w.session()->saveSystem(*w.session()->qdr().findSystem("Lag")));
    QVERIFY2(p.failures().isEmpty(), qPrintable(p.failures().join("\n")));
    QCOMPARE(p.pending(), 0);
    QStringList asked;
    for (const QString& q : p.questions())
      if (q.contains("already")) asked << q.section(": ", 1).section('\n', 0, 0);
    QCOMPARE(asked, (QStringList{"System 'Lag' is already in systems file Test.Qdr.",
                                 "System 'Lag' is already in systems file Test.Qdr."}));
    // "1 input, 1 output, 1 state" in the systems viewer.
    QdrViewer* viewer = w.openQdrViewer();
    QVERIFY(viewer->showEntry("Lag"));
    auto* summary = viewer->findChild<QLabel*>();
    bool found = false;
    for (QLabel* l : viewer->findChildren<QLabel*>())
      if (l->text().contains("1 input, 1 output, 1 state")) found = true;
    QVERIFY2(found, summary ? qPrintable(summary->text()) : "no label");
    // Result tabs: the file name, and a number for a repeated title.
    plot::PlotSpec spec;
    spec.addPanel("p").curves.push_back(plot::PlotCurve::of("a", {0, 1}, {0, 1}));
    PlotPane* first = w.openPlot(spec, "Sigma: Lag");
    PlotPane* second = w.openPlot(spec, "Sigma: Lag");
    QCOMPARE(w.tabs()->tabText(w.tabs()->indexOf(first)), QString("Sigma: Lag [Test.Qdr]"));
    QCOMPARE(w.tabs()->tabText(w.tabs()->indexOf(second)), QString("Sigma: Lag [Test.Qdr] (2)"));
    // About.
    w.action("actAbout")->trigger();
    QVERIFY(!p.messages().empty());
    const QString about = p.messages().back().text;
    for (const QString& part :
         {QString("Version ") + kVersion, QString("Qt ") + QT_VERSION_STR, QString("Eigen 3."),
          QString("QCustomPlot 2."), QString("SUNDIALS "),
          QString("GNU General Public License, version 3")})
      QVERIFY2(about.contains(part), qPrintable(part + " not in: " + about));
    QCOMPARE(QString::fromStdString(countOf(1, "output")), QString("1 output"));
    QCOMPARE(QString::fromStdString(countOf(3, "output")), QString("3 outputs"));
  }

  // #12.8: time-history panes: each legend lies outside its panel's plot rectangle; the model
  // switch and the limit episodes are marked on every panel; zoom and pan of the time axis move
  // every panel together.
  void timeHistoryLegendsEventsAndLinkedTime() {
    SimResult run;
    run.columns = {{"theta", "rad"}, {"q", "rad/s"}, {"dp_9", "rad"}};
    const int n = 401;
    run.t.resize(n);
    run.y.resize(n, 3);
    for (int i = 0; i < n; ++i) {
      run.t(i) = 0.05 * i;
      for (int j = 0; j < 3; ++j) run.y(i, j) = std::sin(0.3 * (j + 1) * run.t(i));
    }
    PhaseSwitch sw;
    sw.time = 8.0;
    sw.from = "nominal";
    sw.to = "engine 9 out";
    run.switches = {sw};
    LimitEvent lim;
    lim.channel = "dp_9";
    lim.start = 8.2;
    lim.end = 9.5;
    run.limitEvents = {lim};
    const std::vector<plot::PanelGroup> groups{{"Attitude", "", {"theta"}, 1.0, false},
                                               {"Rate", "", {"q"}, 1.0, false},
                                               {"Gimbal", "", {"dp_9"}, 1.0, false}};
    const plot::PlotSpec spec =
        plot::timeHistorySpec("run", {{"engine out", &run}, {"nominal", &run}}, groups);
    QCOMPARE(spec.marks.size(), size_t(2));
    QCOMPARE(spec.marks[0].x0, 8.0);
    QCOMPARE(QString::fromStdString(spec.marks[0].text), QString("switch to engine 9 out"));
    QCOMPARE(spec.marks[1].x1, 9.5);
    PlotPane pane(nullptr);
    pane.setSpec(spec);
    pane.resize(900, 700);
    pane.show();
    QVERIFY(QTest::qWaitForWindowExposed(&pane));
    QCustomPlot* plot = pane.plotWidget();
    plot->replot();
    const QList<QCPAxisRect*> rects = plot->axisRects();
    QCOMPARE(rects.size(), 3);
    int legends = 0;
    for (int i = 0; i < plot->plotLayout()->elementCount(); ++i)
      if (auto* legend = qobject_cast<QCPLegend*>(plot->plotLayout()->elementAt(i))) {
        ++legends;
        QCOMPARE(legend->itemCount(), 2);  // the run and its overlay
        for (QCPAxisRect* r : rects)
          QVERIFY2(!legend->outerRect().intersects(r->rect()),
                   qPrintable(QString("legend at x %1..%2 overlaps a plot area at x %3..%4")
                                  .arg(legend->outerRect().left())
                                  .arg(legend->outerRect().right())
                                  .arg(r->rect().left())
                                  .arg(r->rect().right())));
        QVERIFY(legend->outerRect().height() <= plot->height());
      }
    QCOMPARE(legends, 3);
    for (QCPAxisRect* r : rects)
      QVERIFY2(r->rect().width() > 450, "the legends took the plot's width");
    // Marks on every panel: a line at 8 s and a band 8.2..9.5 s.
    for (QCPAxisRect* r : rects) {
      int lines = 0, bands = 0;
      for (int i = 0; i < plot->itemCount(); ++i) {
        QCPAbstractItem* item = plot->item(i);
        if (item->clipAxisRect() != r) continue;
        if (auto* l = qobject_cast<QCPItemStraightLine*>(item)) {
          lines += l->point1->coords().x() == 8.0 && l->objectName() == "switch to engine 9 out";
        } else if (auto* b = qobject_cast<QCPItemRect*>(item)) {
          bands += b->topLeft->coords().x() == 8.2 && b->bottomRight->coords().x() == 9.5;
        }
      }
      QCOMPARE(lines, 1);
      QCOMPARE(bands, 1);
    }
    // Linked time axis: zooming the gimbal panel moves the others.
    rects[2]->axis(QCPAxis::atBottom)->setRange(5.0, 12.0);
    for (QCPAxisRect* r : rects) {
      QCOMPARE(r->axis(QCPAxis::atBottom)->range().lower, 5.0);
      QCOMPARE(r->axis(QCPAxis::atBottom)->range().upper, 12.0);
    }
    rects[0]->axis(QCPAxis::atBottom)->moveRange(1.0);  // pan
    QCOMPARE(rects[1]->axis(QCPAxis::atBottom)->range().lower, 6.0);
  }
};

QTEST_MAIN(TestGuiWorkbench)
#include "test_gui_workbench.moc"
