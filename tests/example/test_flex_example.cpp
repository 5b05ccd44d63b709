// The flexible example data/examples/multi-engine-rlb-flex (docs/example-multi-engine-flex.md):
// both batches run, every loop of both configurations is stable, every bending peak is
// gain-stabilized (below -6 dB, and below -12 dB here), the mode ranking names the first bending pair first, and in the
// 40 s engine-9 failure simulation the bending seen by the accelerometer stays bounded and dies out.
#include <QtTest/QtTest>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "project/batch.hpp"
#include "project/flex_selection.hpp"
#include "analysis/frequency_response.hpp"
#include "project/loop_analysis.hpp"
#include "test_support.hpp"

using namespace maxq;
namespace fs = std::filesystem;

namespace {
struct Csv {
  std::vector<std::string> head;
  std::vector<std::vector<double>> rows;
  int col(const std::string& name) const {
    for (size_t k = 0; k < head.size(); ++k)
      if (head[k].rfind(name + " (", 0) == 0 || head[k] == name) return static_cast<int>(k);
    return -1;
  }
};
Csv readCsv(const std::string& path) {
  Csv c;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  std::string cell;
  while (std::getline(hs, cell, ',')) c.head.push_back(cell);
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::stringstream ls(line);
    while (std::getline(ls, cell, ',')) r.push_back(std::stod(cell));
    c.rows.push_back(r);
  }
  return c;
}
}  // namespace

class TestFlexExample : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void loopsStableAndModesGainStabilized();
  void rankingOrder();
  void engineOutSimulationBounded();
  void sharedReductionsMatchPerLoopPath();

 private:
  std::string m_dir;
};

void TestFlexExample::initTestCase() {
  m_dir = test::freshTempDir("flex_example");
  const fs::path src = fs::path(test::sourceDir()) / "data/examples/multi-engine-rlb-flex";
  for (const char* f : {"Multi-Eng-RLB-Flex.Inp", "Eng-Out-RLB-Flex.Inp", "Multi-Eng-RLB-Flex.Mod"})
    fs::copy_file(src / f, fs::path(m_dir) / f);
  for (const char* f : {"Multi-Eng-RLB-Flex.Inp", "Eng-Out-RLB-Flex.Inp"}) {
    BatchOptions o;
    o.overwrite = true;
    const BatchResult r = runBatch(m_dir + "/" + f, o);
    QVERIFY2(r.ok, r.diagnostics.toString().c_str());
  }
}

void TestFlexExample::loopsStableAndModesGainStabilized() {
  const std::vector<std::pair<std::string, std::string>> runs = {
      {"Multi-Eng-RLB-Flex", "Stability Analysis"},
      {"Eng-Out-RLB-Flex", "Stability Analysis, Engine-9 Out"}};
  for (const auto& [base, title] : runs) {
    Diagnostics d;
    const InpFile inp = readInpFile(m_dir + "/" + base + ".Inp", d);
    const QdrFile qdr = QdrFile::load(m_dir + "/" + base + ".Qdr", d);
    const Dataset* ds = inp.find(kFrequencyAnalysisKeyword, title);
    QVERIFY(ds);
    LoopAnalysisSpec spec;
    QVERIFY(parseLoopAnalysisSpec(*ds, spec, d));
    const LoopAnalysisResult r = analyzeLoops(qdr, spec);
    QVERIFY(r.closedLoopStable);
    QVERIFY(r.closedLoopMaxRealPole < -0.01);
    QCOMPARE(r.openLoopStates, 102);  // 32 rigid + 16 flex vehicle states, 42 actuators, 12 FCS
    for (const auto& a : r.axes) {
      QVERIFY2(a.margins.stable, a.name.c_str());
      QCOMPARE(a.flexPeaks.size(), size_t(8));
      for (const auto& p : a.flexPeaks) {
        const std::string what =
            base + " " + a.name + " " + p.mode + ": " + std::to_string(p.magDb) + " dB";
        // every peak gain-stabilized, and 6 dB beyond the -6 dB requirement (the highest, pitch 1st
        // bending, is -15.7 dB nominal and -13.8 dB engine-out: docs/example-multi-engine-flex.md)
        QVERIFY2(p.gainStabilized && p.magDb < -12.0, what.c_str());
      }
    }
  }
}

void TestFlexExample::rankingOrder() {
  Diagnostics d;
  const InpFile inp = readInpFile(m_dir + "/Multi-Eng-RLB-Flex.Inp", d);
  FlexRanking r;
  QVERIFY(
      rankModes(inp, "Flexible Multi-Engine Launch Vehicle at Max-Q, T=72 sec", "Largest 4", r, d));
  QCOMPARE(r.ranks.size(), size_t(8));
  QCOMPARE(r.ranks[0].rank, 1);  // 1st pitch bending
  QCOMPARE(r.ranks[1].rank, 2);  // 1st yaw bending
  QCOMPARE(r.vehicle.flex.modes.size(), size_t(4));
}

void TestFlexExample::engineOutSimulationBounded() {
  const Csv c = readCsv(m_dir + "/sim_engine_out.csv");
  QVERIFY(c.rows.size() == 8001);
  const int nz = c.col("Nz"), q = c.col("q"), th = c.col("thr_4");
  QVERIFY(nz > 0 && q > 0 && th > 0);
  // The accelerometer sees the bending the failure excites: the high-pass part of Nz (second
  // difference over 5 ms samples) right after 8 s, and its decay by the end of the run.
  auto hf = [&](double t0, double t1) {
    double m = 0.0;
    for (size_t k = 2; k < c.rows.size(); ++k)
      if (c.rows[k][0] >= t0 && c.rows[k][0] <= t1)
        m = std::max(m, std::abs(c.rows[k][nz] - 2 * c.rows[k - 1][nz] + c.rows[k - 2][nz]));
    return m;
  };
  const double early = hf(8.0, 10.0), late = hf(35.0, 40.0);
  QVERIFY2(early > 0.0 && late < 0.05 * early,
           (std::to_string(early) + " vs " + std::to_string(late)).c_str());
  double maxNz = 0.0, maxThr = 0.0;
  for (const auto& r : c.rows) {
    QVERIFY(std::isfinite(r[nz]) && std::isfinite(r[q]));
    maxNz = std::max(maxNz, std::abs(r[nz]));
    maxThr = std::max(maxThr, std::abs(r[th]));
  }
  QVERIFY(maxNz < 5.0);    // ft/s^2
  QVERIFY(maxThr < 0.45);  // within the throttle range
}

// analyzeLoops shares its O(n^3) reductions (one per loop for Bode and margins, one
// all-loops-closed eigenvalue problem, one closed-loop reduction for every singular-value set)
// and runs them in parallel. The per-piece path it replaced (loopAtATime, bode and margins each
// with their own reduction, sigma per set, eig of the closed loop) must give the same numbers to
// 1e-10 relative: every Bode point, every margin, every flex peak, every singular value.
void TestFlexExample::sharedReductionsMatchPerLoopPath() {
  auto rel = [](std::complex<double> a, std::complex<double> b) {
    return std::abs(a - b) / std::max(std::abs(b), 1e-300);
  };
  auto relD = [](double a, double b) {
    return a == b ? 0.0 : std::abs(a - b) / std::max(std::abs(b), 1e-300);
  };
  for (const auto& [base, title] : std::vector<std::pair<std::string, std::string>>{
           {"Multi-Eng-RLB-Flex", "Stability Analysis"},
           {"Eng-Out-RLB-Flex", "Stability Analysis, Engine-9 Out"}}) {
    Diagnostics d;
    const InpFile inp = readInpFile(m_dir + "/" + base + ".Inp", d);
    const QdrFile qdr = QdrFile::load(m_dir + "/" + base + ".Qdr", d);
    const Dataset* ds = inp.find(kFrequencyAnalysisKeyword, title);
    QVERIFY(ds);
    LoopAnalysisSpec spec;
    QVERIFY(parseLoopAnalysisSpec(*ds, spec, d));
    const LoopAnalysisResult r = analyzeLoops(qdr, spec);
    LoopAnalysisOptions serial;
    serial.freq.threads = 1;  // one worker: the same numbers whatever the thread count
    const LoopAnalysisResult r1 = analyzeLoops(qdr, spec, serial);

    const StateSpace* G = qdr.findSystem(spec.openLoopTitle);
    QVERIFY(G);
    const StateSpace L =
        loopFromOpenLoopSystem(selectOutputs(selectInputs(*G, {0, 1, 2}), {0, 1, 2})).L;
    MarginOptions mo;
    mo.grid = r.w;
    const std::vector<FlexModePole> modes = flexModePoles(*G);
    QCOMPARE(r.axes.size(), size_t(3));
    for (int i = 0; i < 3; ++i) {
      const LoopTransfer li = loopAtATime(L, i);
      const BodeData b = bode(li.L, 0, 0, r.w);
      const MarginReport m = margins(li.L, mo);
      const AxisAnalysis& a = r.axes[i];
      double worst = 0.0;
      for (size_t k = 0; k < b.w.size(); ++k) {
        worst = std::max(worst, rel(a.bode.response[k], b.response[k]));
        worst = std::max(worst, relD(a.bode.phaseDeg[k], b.phaseDeg[k]));
        QVERIFY(a.bode.response[k] == r1.axes[i].bode.response[k]);
      }
      char msg[200];
      std::snprintf(msg, sizeof msg, "%s %s Bode: %.3e", base.c_str(), a.name.c_str(), worst);
      QVERIFY2(worst <= 1e-10, msg);
      QCOMPARE(a.margins.stable, m.stable);
      QCOMPARE(a.margins.gainMargins.size(), m.gainMargins.size());
      QCOMPARE(a.margins.phaseMargins.size(), m.phaseMargins.size());
      for (size_t k = 0; k < m.gainMargins.size(); ++k) {
        QVERIFY(relD(a.margins.gainMargins[k].w, m.gainMargins[k].w) <= 1e-10);
        QVERIFY(relD(a.margins.gainMargins[k].db, m.gainMargins[k].db) <= 1e-10);
      }
      for (size_t k = 0; k < m.phaseMargins.size(); ++k) {
        QVERIFY(relD(a.margins.phaseMargins[k].w, m.phaseMargins[k].w) <= 1e-10);
        QVERIFY(relD(a.margins.phaseMargins[k].deg, m.phaseMargins[k].deg) <= 1e-10);
      }
      // the closed-loop poles (shared: the all-loops-closed matrix) against the loop's own, to rounding
      QCOMPARE(a.margins.closedLoopPoles.size(), m.closedLoopPoles.size());
      const double maxReal = m.closedLoopPoles.real().maxCoeff();
      QVERIFY(std::abs(a.margins.closedLoopPoles.real().maxCoeff() - maxReal) <=
              1e-9 * std::max(1.0, std::abs(maxReal)));
      const std::vector<FlexPeak> peaks = findFlexPeaks(modes, b);
      QCOMPARE(a.flexPeaks.size(), peaks.size());
      for (size_t k = 0; k < peaks.size(); ++k) {
        QCOMPARE(a.flexPeaks[k].mode, peaks[k].mode);
        QVERIFY(relD(a.flexPeaks[k].w, peaks[k].w) <= 1e-10 &&
                relD(a.flexPeaks[k].magDb, peaks[k].magDb) <= 1e-10);
      }
    }
    const StateSpace* T = qdr.findSystem(spec.closedLoopTitle);
    QVERIFY(T);
    QVERIFY(std::abs(r.closedLoopMaxRealPole - T->A.eigenvalues().real().maxCoeff()) <= 1e-9);
    QCOMPARE(r.sigmas.size(), spec.sigmas.size());
    for (size_t k = 0; k < spec.sigmas.size(); ++k) {
      std::vector<int> in, out;
      for (const auto& n : spec.sigmas[k].inputs) in.push_back(findSignal(T->inputs, n));
      for (const auto& n : spec.sigmas[k].outputs) out.push_back(findSignal(T->outputs, n));
      const SigmaData ref = sigma(selectOutputs(selectInputs(*T, in), out), r.w);
      QCOMPARE(r.sigmas[k].sigma.sv.rows(), ref.sv.rows());
      // Singular values are exact to rounding relative to the largest one at each frequency (the
      // SVD is backward stable in ||G||), so that is the scale of the comparison.
      double worst = 0.0;
      for (Eigen::Index c = 0; c < ref.sv.cols(); ++c)
        for (Eigen::Index j = 0; j < ref.sv.rows(); ++j)
          worst =
              std::max(worst, std::abs(r.sigmas[k].sigma.sv(j, c) - ref.sv(j, c)) / ref.sv(0, c));
      char msg[200];
      std::snprintf(msg, sizeof msg, "%s sigma %s: %.3e", base.c_str(), spec.sigmas[k].name.c_str(),
                    worst);
      QVERIFY2(worst <= 1e-10, msg);
      QCOMPARE(r1.sigmas[k].sigma.sv, r.sigmas[k].sigma.sv);
    }
  }
}

QTEST_GUILESS_MAIN(TestFlexExample)
#include "test_flex_example.moc"
