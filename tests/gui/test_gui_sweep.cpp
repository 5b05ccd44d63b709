// GUI sweep pane (QtTest, offscreen): Program Functions > Frequency Control Analysis > Sweeps on
// the bundled example's Sweeps-RLB.Inp: the rows in a table worst first, sortable; the margin
// plot; a double-click opens a row's Nichols loci over the nominal; Export Case writes the row as
// an input file. Asserts on the data of the widgets, never on pixels.
#include <QDir>
#include <QFile>
#include <QPushButton>
#include <QSettings>
#include <QStandardPaths>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>

#include "analysis_panes.hpp"
#include "main_window.hpp"
#include "plot_pane.hpp"
#include "prompter.hpp"
#include "session.hpp"
#include "sweep_pane.hpp"

using namespace maxq;
using namespace maxq::gui;

class TestGuiSweep : public QObject {
  Q_OBJECT
 private:
  QTemporaryDir m_tmp{QString(MAXQ_TEST_TMP) + "/gui-sweep-XXXXXX"};
  QString m_project;

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName("MaxQTestSweep");
    QCoreApplication::setApplicationName("MaxQTestSweep");
    QSettings().clear();
    QVERIFY(m_tmp.isValid());
    m_project = m_tmp.filePath("multi-engine-rlb");
    QVERIFY(QDir().mkpath(m_project));
    const QDir src(QString(MAXQ_EXAMPLES_DIR) + "/multi-engine-rlb");
    for (const QString f : {"Multi-Eng-RLB.Inp", "Eng-Out-RLB.Inp", "Sweeps-RLB.Inp"})
      QVERIFY2(QFile::copy(src.filePath(f), QDir(m_project).filePath(f)), qPrintable(f));
  }

  void everyEngineOutPane() {
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(m_project));
    // The current input file (Eng-Out-RLB.Inp) has no sweep: the flow asks for one.
    p.expectFile(QDir(m_project).filePath("Sweeps-RLB.Inp"), "Sweep");
    p.expectChoice("Every Engine Out, Max-Q", "Sweep dataset");
    const int before = w.tabs()->count();
    w.action("actSweep")->trigger();
    QVERIFY(w.session()->waitForIdle(120000));
    QVERIFY2(w.tabs()->count() == before + 1, w.session()->diagnostics().toString().c_str());
    auto* pane = qobject_cast<SweepPane*>(w.tabs()->widget(before));
    QVERIFY(pane);
    QCOMPARE(p.failures(), QStringList{});
    QTableWidget* t = pane->table();
    QCOMPARE(t->rowCount(), 9);
    QCOMPARE(static_cast<int>(pane->sweep().rows.size()), 9);
    // Worst first: the first table row has the smallest worst-measure of all rows.
    const SweepTable& s = pane->sweep();
    double minMeasure = INFINITY;
    for (const auto& r : s.rows) minMeasure = std::min(minMeasure, rowWorstMeasure(s.meta, r));
    const long first = pane->rowAt(0);
    QVERIFY(first >= 0);
    // (Mirror-image engines tie to about 1e-11; the table orders by the shown values.)
    QVERIFY2(
        std::abs(rowWorstMeasure(s.meta, s.rows[static_cast<size_t>(first)]) - minMeasure) < 1e-6,
        "the first table row is not the worst row");
    // The table's pitch GM column (Worst, Row, Failed engine, Roll GM, Roll PM, Pitch GM, ...) shows the row's number.
    QCOMPARE(t->horizontalHeaderItem(5)->text(), QString("Pitch GM (dB)"));
    QVERIFY(std::abs(t->item(0, 5)->data(Qt::DisplayRole).toDouble() -
                     s.rows[static_cast<size_t>(first)].axes[1].gmDb) < 0.006);
    // Sortable: by failed engine, descending.
    t->sortItems(2, Qt::DescendingOrder);
    QCOMPARE(t->item(0, 2)->data(Qt::DisplayRole).toInt(), 9);
    QCOMPARE(pane->rowAt(0), 8L);
    // The margins plot: 3 axes + the requirement line in each panel, 9 points per axis.
    const plot::PlotSpec& ms = pane->marginsPlot()->spec();
    QCOMPARE(ms.panels.size(), size_t(2));
    QCOMPARE(ms.panels[0].curves.size(), size_t(4));
    QCOMPARE(ms.panels[0].curves[1].y.size(), size_t(9));
    QCOMPARE(ms.panels[0].curves[1].y[8], s.rows[8].axes[1].gmDb);
    QVERIFY(pane->histogramPlot() == nullptr);
    // Double-click on engine 9's row: its Nichols loci over the nominal.
    const int tabsBefore = pane->tabs()->count();
    emit t->cellDoubleClicked(0, 0);
    QCOMPARE(pane->tabs()->count(), tabsBefore + 1);
    auto* fa = qobject_cast<FrequencyAnalysisPane*>(pane->tabs()->widget(tabsBefore));
    QVERIFY(fa);
    QCOMPARE(fa->axisCount(), 3);
    QCOMPARE(fa->nicholsPane(1)->spec().panels[0].dataCurveCount(), 2);  // nominal + row 8
    // Export Case: the selected row as an input file.
    t->selectRow(0);
    const QString out = QDir(m_project).filePath("engine9.Inp");
    p.expectFile(out, "Export Case");
    auto* button = pane->findChild<QPushButton*>("exportCase");
    QVERIFY(button);
    button->click();
    QFile f(out);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QString text = QString::fromUtf8(f.readAll());
    QVERIFY(text.startsWith("! Row 8 of the sweep 'Every Engine Out, Max-Q'"));
    QVERIFY(text.contains("Failed Engines (none = 0)                       : 9\n"));
    QCOMPARE(p.errors(), QStringList{});
    // The new columns: trim and simulation per row.
    QStringList headers;
    for (int c = 0; c < t->columnCount(); ++c) headers << t->horizontalHeaderItem(c)->text();
    QVERIFY2(headers.contains("Trim") && headers.contains("Min authority") &&
                 headers.contains("Limit episodes"),
             qPrintable(headers.join(" | ")));
    QVERIFY(s.meta.trim && s.meta.simulation);
    for (const auto& r : s.rows) QVERIFY(r.trim.computed && r.sim.computed);
  }

  // Cancel a run, cut its last line as a kill would, run the sweep again and resume: the pane
  // shows every row once, and the rows equal a run from scratch (the core, one thread).
  void resumeACancelledRun() {
    const QString title = "Every Engine Out, Max-Q";
    const QString outDir = QString::fromStdString(defaultSweepOutputDir(
        QDir(m_project).filePath("Sweeps-RLB.Inp").toStdString(), title.toStdString()));
    QDir(outDir).removeRecursively();
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(m_project));
    p.expectFile(QDir(m_project).filePath("Sweeps-RLB.Inp"), "Sweep");
    p.expectChoice(title, "Sweep dataset");
    bool cancelled = false;
    auto conn =
        connect(w.session(), &Session::progress, this, [&](double fraction, const QString&) {
          if (!cancelled && fraction > 0) {
            cancelled = true;
            w.session()->cancel();
          }
        });
    const int before = w.tabs()->count();
    w.action("actSweep")->trigger();
    QVERIFY(w.session()->waitForIdle(120000));
    disconnect(conn);
    QVERIFY(cancelled);
    QCOMPARE(w.tabs()->count(), before);  // a cancelled run opens no pane ...
    long total = 0;
    const long kept = sweepRowsInDir(outDir.toStdString(), &total);  // ... and keeps its rows
    QCOMPARE(total, 9L);
    QVERIFY2(kept >= 1 && kept < 9, qPrintable(QString("rows kept: %1").arg(kept)));
    {  // a kill -9 cuts the line being written
      QFile f(QDir(outDir).filePath("cases.tsv"));
      QVERIFY(f.open(QIODevice::Append));
      f.write("R\t8\t0\t9\t1\t0\t-0.02");
    }
    // Run again: the flow offers to resume.
    p.expectFile(QDir(m_project).filePath("Sweeps-RLB.Inp"), "Sweep");
    p.expectChoice(title, "Sweep dataset");
    p.expectChoice("Resume", "earlier run");
    w.action("actSweep")->trigger();
    QVERIFY(w.session()->waitForIdle(120000));
    QCOMPARE(p.failures(), QStringList{});
    QVERIFY2(w.tabs()->count() == before + 1, w.session()->diagnostics().toString().c_str());
    auto* pane = qobject_cast<SweepPane*>(w.tabs()->widget(before));
    QVERIFY(pane);
    QCOMPARE(pane->table()->rowCount(), 9);
    QCOMPARE(static_cast<long>(pane->sweep().rows.size()), 9L);
    QVERIFY(pane->sweep().meta.trim);
    for (long r = 0; r < 9; ++r) QCOMPARE(pane->sweep().rows[static_cast<size_t>(r)].index, r);
    QCOMPARE(sweepRowsInDir(outDir.toStdString()), 9L);
    // The same rows as one uninterrupted run.
    Diagnostics d;
    InpFile inp = readInpFile(QDir(m_project).filePath("Sweeps-RLB.Inp").toStdString(), d);
    SweepModel sm;
    const Dataset* ds = inp.find(kEngineFailureSweepKeyword, title.toStdString());
    QVERIFY(ds);
    QVERIFY2(prepareSweep(*ds, inp, sm, d), d.toString().c_str());
    SweepTable fresh;
    fresh.meta = sm.meta;
    fresh.rows = runSweep(sm, SweepRunOptions{});
    QCOMPARE(QString::fromStdString(caseFileText(pane->sweep())),
             QString::fromStdString(caseFileText(fresh)));
    // A third run offers the choice again; "Start over" clears the folder and recomputes.
    p.expectFile(QDir(m_project).filePath("Sweeps-RLB.Inp"), "Sweep");
    p.expectChoice(title, "Sweep dataset");
    p.expectChoice("Start over", "earlier run");
    w.action("actSweep")->trigger();
    QVERIFY(w.session()->waitForIdle(120000));
    QCOMPARE(p.failures(), QStringList{});
    QCOMPARE(w.tabs()->count(), before + 2);
    QVERIFY(w.session()->logTextSoFar().contains("0 resumed, 9 computed now"));
  }
};

QTEST_MAIN(TestGuiSweep)
#include "test_gui_sweep.moc"
