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
    QVERIFY2(std::abs(rowWorstMeasure(s.meta, s.rows[static_cast<size_t>(first)]) - minMeasure) < 1e-6,
             "the first table row is not the worst row");
    // The table's pitch GM column (Worst, Row, Failed engine, Roll GM, Roll PM, Pitch GM, ...) shows the row's number.
    QCOMPARE(t->horizontalHeaderItem(5)->text(), QString("Pitch GM (dB)"));
    QVERIFY(std::abs(t->item(0, 5)->data(Qt::DisplayRole).toDouble() - s.rows[static_cast<size_t>(first)].axes[1].gmDb) < 0.006);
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
  }
};

QTEST_MAIN(TestGuiSweep)
#include "test_gui_sweep.moc"
