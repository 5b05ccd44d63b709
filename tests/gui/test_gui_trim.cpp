// GUI test (offscreen): Program Functions > Flight Vehicle/Spacecraft Modeling Tools > Trim/
// Static Performance Analysis on a scratch copy of the bundled example's nominal input file.
// Asserts on the data the results pane and the trim-history plot hold (never on pixels), against
// the core's result for the same dataset.
#include <QDir>
#include <QFile>
#include <QLabel>
#include <QProgressBar>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>

#include "dialogs.hpp"
#include "io/inp_file.hpp"
#include "main_window.hpp"
#include "plot_pane.hpp"
#include "project/trim_processor.hpp"
#include "prompter.hpp"
#include "session.hpp"
#include "trim_pane.hpp"

using namespace maxq;
using namespace maxq::gui;

class TestGuiTrim : public QObject {
  Q_OBJECT
 private:
  QTemporaryDir m_tmp{QString(MAXQ_TEST_TMP) + "/gui-trim-XXXXXX"};

 private slots:
  void trimFromTheMenu() {
    QVERIFY(m_tmp.isValid());
    const QString project = m_tmp.filePath("rlb");
    QVERIFY(QDir().mkpath(project));
    const QString src =
        QString(MAXQ_SOURCE_DIR) + "/data/examples/multi-engine-rlb/Multi-Eng-RLB.Inp";
    QVERIFY(QFile::copy(src, project + "/Multi-Eng-RLB.Inp"));
    ScriptedPrompter p;
    MainWindow w(nullptr, &p, false);
    QVERIFY(w.openProject(project));
    QStringList seen;
    w.setDialogHook([&](QDialog* d) {
      seen << d->objectName();
      if (d->objectName() == "fileSelectDialog") {
        auto* f = static_cast<FileSelectDialog*>(d);
        return f->selectInp("Multi-Eng-RLB.Inp") && f->selectQdr("Multi-Eng-RLB.Qdr")
                   ? int(QDialog::Accepted)
                   : int(QDialog::Rejected);
      }
      if (d->objectName() == "datasetSelectDialog") {
        auto* f = static_cast<DatasetSelectDialog*>(d);
        return f->selectTitle("Trim at Max-Q, 9 Engines") ? int(DatasetSelectDialog::Run)
                                                          : int(DatasetSelectDialog::Exit);
      }
      return int(QDialog::Rejected);
    });
    QVERIFY(w.action("actTrim"));
    const int before = w.tabs()->count();
    w.action("actTrim")->trigger();
    QVERIFY(w.session()->waitForIdle(60000));
    QCOMPARE(seen, (QStringList{"fileSelectDialog", "datasetSelectDialog"}));
    QVERIFY2(w.tabs()->count() == before + 2, w.session()->diagnostics().toString().c_str());
    auto* pane = qobject_cast<TrimPane*>(w.tabs()->widget(before));
    QVERIFY(pane);
    // The core's result for the same dataset, computed here independently of the GUI.
    Diagnostics d;
    const InpFile inp = readInpFile((project + "/Multi-Eng-RLB.Inp").toStdString(), d);
    TrimRun ref;
    QVERIFY(runTrimDataset(*inp.find(kTrimKeyword, "Trim at Max-Q, 9 Engines"), inp, ref, d));
    QTableWidget* t = pane->effectorTable();
    QCOMPARE(t->rowCount(), 24);
    QCOMPARE(t->item(0, 0)->text(), QString("dp_1"));
    QCOMPARE(t->item(0, 2)->text(), QString("pitch gimbal"));
    QCOMPARE(t->item(23, 0)->text(), QString("thr_9"));
    for (int i = 0; i < 24; ++i) {
      const TrimEffector& e = ref.point.effectors[static_cast<size_t>(i)];
      QVERIFY(std::abs(t->item(i, 3)->text().split(' ').front().toDouble() - e.displayValue()) <
              1e-4);
      QVERIFY(std::abs(t->item(i, 5)->text().toDouble() - e.fraction) < 1e-4);
    }
    QVERIFY(pane->summary()->text().contains("feasible"));
    for (int k = 0; k < 3; ++k)
      for (int s : {1, -1}) {
        const AxisAuthority& a = ref.point.authority[static_cast<size_t>(k)];
        const double want = 1000.0 * (s > 0 ? a.pos / a.attainablePos : a.neg / a.attainableNeg);
        QVERIFY(std::abs(pane->authorityBar(k, s)->value() - want) <= 0.5);
        QVERIFY(pane->authorityBar(k, s)->value() > 0);
      }
    // The trajectory table (7 rows) as trim histories: pitch gimbals, yaw/throttle, ratios.
    auto* hist = qobject_cast<PlotPane*>(w.tabs()->widget(before + 1));
    QVERIFY(hist);
    const plot::PlotSpec& spec = hist->spec();
    QCOMPARE(spec.panels.size(), size_t(3));
    QCOMPARE(spec.panels[0].curves.size(), size_t(9));
    QCOMPARE(spec.panels[2].curves.size(), size_t(3));
    QCOMPARE(spec.panels[0].curves[0].x.size(), size_t(7));
    QVERIFY(std::abs(spec.panels[0].curves[0].y[3] -
                     ref.trajectory[3].result.effectors[0].displayValue()) < 1e-12);
    QVERIFY(spec.panels[2].curves[1].y[3] > 1.0);
  }
};

QTEST_MAIN(TestGuiTrim)
#include "test_gui_trim.moc"
