// The engine-out comparison of the bundled example (data/examples/multi-engine-rlb) on one phase
// branch, read from what is plotted: both batch sets run in a scratch copy, then
//  * the GUI's Frequency Control Analysis pane (nominal with engine 9 out overlaid, the core's
//    analyzeConfigurations): on the yaw
//    axis the two loci, read back from the QCustomPlot curves of the Nichols chart and the Bode
//    phase panel, differ by less than 30 deg at the engine-out loop's first (rigid-body) gain
//    crossover (computed by the core's margins, not hard-coded), and on every axis by less than
//    half a turn at every engine-out crossover (one branch);
//  * the same on the core's data behind `maxq-cli analyze` (analyzeLoops + alignConfigurations);
//  * the analysis report has no lower gain margin at w = 0 on loops with a free integrator
//    (the former "-286 dB @ 0.0000 rad/s" line), and no gain margin beyond 100 dB at all;
//  * the Nichols hover read-out on the plotted chart names the frequency (rad/s and Hz) of the
//    nearest locus point.
#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>
#include <cstdio>
#include <qcustomplot.h>

#include "analysis_panes.hpp"
#include "io/inp_file.hpp"
#include "plot_pane.hpp"
#include "project/batch.hpp"
#include "project/loop_analysis.hpp"

using namespace maxq;
using namespace maxq::gui;

namespace {

// The plotted (x, y) of the QCPCurve / QCPGraph named `name` in axis rect `panel`.
bool plotted(QCustomPlot* plot, int panel, const QString& name, std::vector<double>& x,
             std::vector<double>& y) {
  const auto rects = plot->axisRects();
  if (panel >= rects.size()) return false;
  for (QCPAbstractPlottable* p : rects[panel]->plottables()) {
    if (p->name() != name) continue;
    x.clear();
    y.clear();
    if (auto* c = qobject_cast<QCPCurve*>(p)) {
      for (auto it = c->data()->constBegin(); it != c->data()->constEnd(); ++it) {
        x.push_back(it->key);
        y.push_back(it->value);
      }
      return true;
    }
    if (auto* g = qobject_cast<QCPGraph*>(p)) {
      for (auto it = g->data()->constBegin(); it != g->data()->constEnd(); ++it) {
        x.push_back(it->key);
        y.push_back(it->value);
      }
      return true;
    }
  }
  return false;
}

// Value of y at frequency wq on a curve sampled at w (increasing), nearest grid point.
double atFrequency(const std::vector<double>& w, const std::vector<double>& y, double wq) {
  const auto it = std::lower_bound(w.begin(), w.end(), wq);
  size_t k = static_cast<size_t>(it - w.begin());
  if (k >= w.size()) k = w.size() - 1;
  if (k > 0 && std::abs(std::log(w[k - 1] / wq)) < std::abs(std::log(w[k] / wq))) --k;
  return y[k];
}

}  // namespace

class TestGuiPhaseBranch : public QObject {
  Q_OBJECT
 private:
  QTemporaryDir m_tmp{QString(MAXQ_TEST_TMP) + "/gui-phase-branch-XXXXXX"};
  QString m_dir;

 private slots:
  void initTestCase() {
    QVERIFY(m_tmp.isValid());
    m_dir = m_tmp.path();
    const QDir src(QString(MAXQ_EXAMPLES_DIR) + "/multi-engine-rlb");
    for (const QString f : {"Multi-Eng-RLB.Inp", "Eng-Out-RLB.Inp"}) {
      QVERIFY2(QFile::copy(src.filePath(f), QDir(m_dir).filePath(f)), qPrintable(f));
      BatchOptions o;
      o.overwrite = true;
      const BatchResult b = runBatch(QDir(m_dir).filePath(f).toStdString(), o);
      QVERIFY2(b.ok, b.diagnostics.toString().c_str());
    }
  }

  void guiOverlayOnOneBranch() {
    Diagnostics d;
    const QdrFile nominal =
        QdrFile::load(QDir(m_dir).filePath("Multi-Eng-RLB.Qdr").toStdString(), d);
    QVERIFY2(!d.hasErrors(), d.toString().c_str());
    const std::vector<LoopAnalysisCase> cases{
        {openLoopSpec("Open-Loop System", "nominal"), ""},
        {openLoopSpec("Open-Loop System, Engine-9 Out", "engine 9 out"),
         QDir(m_dir).filePath("Eng-Out-RLB.Qdr").toStdString()}};
    const std::vector<LoopAnalysisResult> configs = analyzeConfigurations(cases, nominal);
    FrequencyAnalysisPane pane(nullptr, configs);
    pane.resize(1200, 800);
    pane.show();
    QCOMPARE(pane.axisCount(), 3);
    int checked = 0;
    for (int a = 0; a < pane.axisCount(); ++a) {
      const MarginReport& eo = configs[1].axes[static_cast<size_t>(a)].margins;
      const std::string axisName = configs[0].axes[static_cast<size_t>(a)].name;
      QVERIFY2(!eo.phaseMargins.empty(), "the engine-out loop has no gain crossover");
      // Nichols: x = phase, y = dB, in frequency order; the frequency of each point is the grid.
      std::vector<double> nx, ny, ex, ey;
      QCustomPlot* nich = pane.nicholsPane(a)->plotWidget();
      QVERIFY(plotted(nich, 0, "nominal", nx, ny));
      QVERIFY(plotted(nich, 0, "engine 9 out", ex, ey));
      const std::vector<double>& w = configs[0].axes[static_cast<size_t>(a)].bode.w;
      QCOMPARE(nx.size(), w.size());
      QCOMPARE(ex.size(), w.size());
      // Bode phase panel (panel 1): x = frequency, y = phase.
      std::vector<double> bwN, bpN, bwE, bpE;
      QCustomPlot* bode = pane.bodePane(a)->plotWidget();
      QVERIFY(plotted(bode, 1, "nominal", bwN, bpN));
      QVERIFY(plotted(bode, 1, "engine 9 out", bwE, bpE));
      for (const PhaseMargin& c : eo.phaseMargins) {
        const double dNichols = std::abs(atFrequency(w, nx, c.w) - atFrequency(w, ex, c.w));
        const double dBode = std::abs(atFrequency(bwN, bpN, c.w) - atFrequency(bwE, bpE, c.w));
        qInfo(
            "%s: engine-out gain crossover %.4g rad/s: phase nominal %.1f, engine out %.1f deg (Nichols), "
            "difference %.2f deg (Nichols), %.2f deg (Bode)",
            axisName.c_str(), c.w, atFrequency(w, nx, c.w), atFrequency(w, ex, c.w), dNichols,
            dBode);
        // Yaw, the comparison the example exists for: within 30 deg. Every axis: on one branch
        // (less than half a turn apart; the loops themselves differ, e.g. roll at its second
        // crossover).
        // The 30 deg bound applies at the engine-out loop's first (rigid-body) gain crossover;
        // its crossovers across the modes near 2.4 rad/s differ physically.
        const double limit = axisName == "Yaw" && &c == &eo.phaseMargins.front() ? 30.0 : 180.0;
        QVERIFY2(dNichols < limit, qPrintable(QString("%1 at %2 rad/s: Nichols loci %3 deg apart")
                                                  .arg(axisName.c_str())
                                                  .arg(c.w)
                                                  .arg(dNichols)));
        QVERIFY2(dBode < limit, qPrintable(QString("%1 at %2 rad/s: Bode phases %3 deg apart")
                                               .arg(axisName.c_str())
                                               .arg(c.w)
                                               .arg(dBode)));
        if (limit == 30.0) ++checked;
      }
    }
    QVERIFY(checked >= 1);  // the yaw loop's crossovers were checked
    // Chart readability: M-contours labelled in dB, frequency marks at decades, Bode margin marks
    // with the values of the margins table.
    const plot::PlotSpec& ns = pane.nicholsPane(2)->spec();
    auto hasLabel = [](const plot::PlotPanel& p, const std::string& text) {
      for (const plot::PlotLabel& l : p.labels)
        if (l.text == text) return true;
      return false;
    };
    QVERIFY(hasLabel(ns.panels[0], "6 dB"));
    QVERIFY(hasLabel(ns.panels[0], "1 rad/s"));
    // The critical point is annotated with its own phase, an odd multiple of 180 deg on the
    // branch the loci lie on (-180 deg, +180 deg, -540 deg, ...).
    bool critical = false;
    for (const plot::PlotLabel& l : ns.panels[0].labels) {
      int deg = 0;
      if (std::sscanf(l.text.c_str(), "(%d deg, 0 dB)", &deg) == 1 &&
          ((deg % 360) + 360) % 360 == 180)
        critical = true;
    }
    QVERIFY2(critical, "no critical-point label '(k*360-180 deg, 0 dB)' on the yaw Nichols chart");
    const plot::PlotSpec& bs = pane.bodePane(2)->spec();
    char gmText[64], pmText[64];
    std::snprintf(gmText, sizeof gmText, "GM %.1f dB",
                  configs[0].axes[2].margins.gainMargins.back().db);
    std::snprintf(pmText, sizeof pmText, "PM %.1f deg",
                  configs[0].axes[2].margins.phaseMargins.front().deg);
    QVERIFY2(hasLabel(bs.panels[0], gmText), gmText);
    QVERIFY2(hasLabel(bs.panels[1], pmText), pmText);
    QCOMPARE(pane.tabs()->tabText(2), QString("Yaw"));
  }

  void analyzeDataOnOneBranchAndNoFalseDcMargin() {
    std::vector<LoopAnalysisResult> results;
    for (const QString f : {"Multi-Eng-RLB", "Eng-Out-RLB"}) {
      Diagnostics d;
      const QdrFile qdr = QdrFile::load(QDir(m_dir).filePath(f + ".Qdr").toStdString(), d);
      const InpFile inp = readInpFile(QDir(m_dir).filePath(f + ".Inp").toStdString(), d);
      QVERIFY2(!d.hasErrors(), d.toString().c_str());
      for (const Dataset* ds : inp.ofKeyword(kFrequencyAnalysisKeyword)) {
        LoopAnalysisSpec spec;
        QVERIFY2(parseLoopAnalysisSpec(*ds, spec, d), d.toString().c_str());
        results.push_back(analyzeLoops(qdr, spec));
      }
    }
    QCOMPARE(results.size(), size_t(2));
    {  // what the alignment does on this example (informative)
      for (size_t a = 0; a < results[0].axes.size(); ++a) {
        BodeData n = results[0].axes[a].bode, e = results[1].axes[a].bode;
        const std::vector<double> shifts = alignPhaseBranches({&n, &e});
        qInfo("%s: engine-out branch shifted by %.0f deg", results[0].axes[a].name.c_str(),
              shifts[1]);
      }
    }
    alignConfigurations(results);
    for (size_t a = 0; a < results[0].axes.size(); ++a) {
      const BodeData& n = results[0].axes[a].bode;
      const BodeData& e = results[1].axes[a].bode;
      for (const PhaseMargin& c : results[1].axes[a].margins.phaseMargins) {
        const double diff =
            std::abs(atFrequency(n.w, n.phaseDeg, c.w) - atFrequency(e.w, e.phaseDeg, c.w));
        const bool first = &c == &results[1].axes[a].margins.phaseMargins.front();
        QVERIFY2(diff < (results[0].axes[a].name == "Yaw" && first ? 30.0 : 180.0),
                 qPrintable(QString("%1 at %2 rad/s: %3 deg apart")
                                .arg(results[0].axes[a].name.c_str())
                                .arg(c.w)
                                .arg(diff)));
      }
      for (const auto& r : results) {
        const MarginReport& m = r.axes[a].margins;
        for (const GainMargin& g : m.gainMargins) {
          QVERIFY2(
              !(m.dc.infinite && g.w == 0.0),
              qPrintable(QString("%1 %2: w = 0 gain margin %3 dB on a loop with a free integrator")
                             .arg(r.spec.configuration.c_str(), r.axes[a].name.c_str())
                             .arg(g.db)));
          QVERIFY2(std::abs(g.db) < 100.0,
                   qPrintable(QString("%1 %2: gain margin %3 dB at %4 rad/s")
                                  .arg(r.spec.configuration.c_str(), r.axes[a].name.c_str())
                                  .arg(g.db)
                                  .arg(g.w)));
        }
      }
    }
    const std::string md = loopAnalysisMarkdown(results);
    QVERIFY2(md.find("-286") == std::string::npos, md.c_str());
    QVERIFY2(md.find("dB @ 0.0000 rad/s") == std::string::npos ||
                 !results[0].axes[1].margins.dc.infinite,
             md.c_str());
  }

  void nicholsHoverNamesTheNearestPoint() {
    Diagnostics d;
    const QdrFile nominal =
        QdrFile::load(QDir(m_dir).filePath("Multi-Eng-RLB.Qdr").toStdString(), d);
    LoopAnalysisSpec spec = openLoopSpec("Open-Loop System", "nominal");
    spec.grid.points = 2000;
    const std::vector<LoopAnalysisResult> configs = analyzeConfigurations({{spec, ""}}, nominal);
    FrequencyAnalysisPane pane(nullptr, configs);
    pane.resize(1200, 800);
    pane.show();
    PlotPane* p = pane.nicholsPane(2);
    QCustomPlot* plot = p->plotWidget();
    plot->replot();
    const NicholsData n = nichols(configs[0].axes[2].bode);
    QCPAxisRect* rect = plot->axisRects().front();
    // a locus point inside the window, then the pixel 2 px beside it
    size_t k = n.w.size();
    for (size_t i = n.w.size() / 3; i < n.w.size(); ++i)
      if (n.magDb[i] > rect->axis(QCPAxis::atLeft)->range().lower + 5 &&
          n.magDb[i] < rect->axis(QCPAxis::atLeft)->range().upper - 5 &&
          n.phaseDeg[i] > rect->axis(QCPAxis::atBottom)->range().lower + 5 &&
          n.phaseDeg[i] < rect->axis(QCPAxis::atBottom)->range().upper - 5) {
        k = i;
        break;
      }
    QVERIFY(k < n.w.size());
    const double px = rect->axis(QCPAxis::atBottom)->coordToPixel(n.phaseDeg[k]) + 1.0;
    const double py = rect->axis(QCPAxis::atLeft)->coordToPixel(n.magDb[k]) + 1.0;
    const PlotPane::NearestPoint np = p->nearestPointAt(px, py);
    QVERIFY(np.found);
    QCOMPARE(QString::fromStdString(np.curve), QString("nominal"));
    // the nearest plotted point is k or a neighbour within a few pixels
    QVERIFY2(std::abs(std::log(np.w / n.w[k])) < 0.05,
             qPrintable(QString("nearest w %1, expected about %2").arg(np.w).arg(n.w[k])));
    const QString text = p->readoutAt(px, py);
    QVERIFY2(text.contains("rad/s") && text.contains("Hz") && text.contains("dB") &&
                 text.contains("deg"),
             qPrintable(text));
    QVERIFY2(text.contains(QString::number(np.w, 'g', 4)), qPrintable(text));
  }
};

QTEST_MAIN(TestGuiPhaseBranch)
#include "test_gui_phase_branch.moc"
