// The flexible example data/examples/multi-engine-rlb-flex (docs/example-multi-engine-flex.md):
// both batches run, every loop of both configurations is stable, every bending peak is
// gain-stabilized (below -6 dB), the mode ranking names the first bending pair first, and in the
// 40 s engine-9 failure simulation the bending seen by the accelerometer stays bounded and dies out.
#include <QtTest/QtTest>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "project/batch.hpp"
#include "project/flex_selection.hpp"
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
  const std::vector<std::pair<std::string, std::string>> runs = {{"Multi-Eng-RLB-Flex", "Stability Analysis"},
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
        const std::string what = base + " " + a.name + " " + p.mode + ": " + std::to_string(p.magDb) + " dB";
        QVERIFY2(p.gainStabilized && p.magDb < -25.0, what.c_str());
      }
    }
  }
}

void TestFlexExample::rankingOrder() {
  Diagnostics d;
  const InpFile inp = readInpFile(m_dir + "/Multi-Eng-RLB-Flex.Inp", d);
  FlexRanking r;
  QVERIFY(rankModes(inp, "Flexible Multi-Engine Launch Vehicle at Max-Q, T=72 sec", "Largest 4", r, d));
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
  QVERIFY2(early > 0.0 && late < 0.05 * early, (std::to_string(early) + " vs " + std::to_string(late)).c_str());
  double maxNz = 0.0, maxThr = 0.0;
  for (const auto& r : c.rows) {
    QVERIFY(std::isfinite(r[nz]) && std::isfinite(r[q]));
    maxNz = std::max(maxNz, std::abs(r[nz]));
    maxThr = std::max(maxThr, std::abs(r[th]));
  }
  QVERIFY(maxNz < 5.0);    // ft/s^2
  QVERIFY(maxThr < 0.45);  // within the throttle range
}

QTEST_GUILESS_MAIN(TestFlexExample)
#include "test_flex_example.moc"
