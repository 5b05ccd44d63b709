// Sigma, Bode phase branches, Nichols data and the Nichols chart grid.

#include <cmath>

#include "analysis/bode.hpp"
#include "test_systems.hpp"
#include "common/diagnostics.hpp"
#include "test_support.hpp"
#include "tf_helpers.hpp"

using namespace maxq;
using namespace maxq::test;
using cd = std::complex<double>;

namespace {
constexpr double kPi = 3.14159265358979323846;
double wrap360(double d) { return d - 360.0 * std::round(d / 360.0); }
}  // namespace

class TestBode : public QObject {
  Q_OBJECT
 private slots:
  void bodeIntegratorBranchesIndependentOfGrid();
  void bodeNegativeGainAndLightlyDampedModesOnCoarseGrids();
  void bodeSigmaAndBodeMatchOctave();
  void nicholsGridLinesLieOnTheirClosedLoopContours();
};

void TestBode::bodeIntegratorBranchesIndependentOfGrid() {
  for (int k = 1; k <= 4; ++k) {
    Poly den(k + 1, 0.0);
    den[0] = 1.0;
    StateSpace g = tfToSs({2.0}, den);  // 2/s^k
    for (int npts : {3, 7, 2000}) {
      auto w = logspace(-3, 3, npts);
      BodeData b = bode(g, 0, 0, w);
      MAXQ_VERIFY_EQ(b.lowFrequencyOrder, k);
      for (size_t i = 0; i < w.size(); ++i) {
        MAXQ_VERIFY_NEAR(b.phaseDeg[i], -90.0 * k, 1e-7, "k " << k << " points " << npts);
        MAXQ_VERIFY_NEAR(b.magDb[i], 20 * std::log10(2.0 / std::pow(w[i], k)), 1e-7);
      }
    }
  }
  // rigid body with a lag: 1/(s^2 (s+1)) starts at -180 and tends to -270
  StateSpace g = tfToSs({1.0}, {1.0, 1.0, 0.0, 0.0});
  BodeData b = bode(g, 0, 0, {1e-3, 1.0, 1e3});
  MAXQ_VERIFY_NEAR(b.phaseDeg[0], -180.0 - std::atan(1e-3) * 180 / kPi, 1e-6);
  MAXQ_VERIFY_NEAR(b.phaseDeg[1], -225.0, 1e-9);
  MAXQ_VERIFY_NEAR(b.phaseDeg[2], -270.0 + std::atan(1e-3) * 180 / kPi, 1e-6);
}

void TestBode::bodeNegativeGainAndLightlyDampedModesOnCoarseGrids() {
  // -1/(s+1): arg K = 180 -> +180 at DC, +135 at w = 1 (Octave: +174 at its first sample)
  BodeData n = bode(tfToSs({-1.0}, {1.0, 1.0}), 0, 0, {1e-2, 1.0});
  MAXQ_VERIFY_NEAR(n.phaseDeg[1], 135.0, 1e-9);
  // two lightly damped modes: 1/((s^2 + 0.02 s + 1)(s^2 + 0.04 s + 4)); phase ends near -360
  const Poly den = conv({1, 0.02, 1}, {1, 0.04, 4});
  StateSpace g = tfToSs({4.0}, den);
  BodeData coarse = bode(g, 0, 0, logspace(-1, 2, 7));
  BodeData dense = bode(g, 0, 0, logspace(-1, 2, 2000));
  MAXQ_VERIFY_NEAR(coarse.phaseDeg.back(), dense.phaseDeg.back(), 1e-9);
  MAXQ_VERIFY_LT(coarse.phaseDeg.back(), -359.0);
  MAXQ_VERIFY_GT(coarse.phaseDeg.back(), -360.0);
  // every coarse point equals the exact continuous phase: -(atan2 terms) of each factor
  for (size_t i = 0; i < coarse.w.size(); ++i) {
    const double w = coarse.w[i];
    const double exact =
        -(std::atan2(0.02 * w, 1 - w * w) + std::atan2(0.04 * w, 4 - w * w)) * 180 / kPi;
    MAXQ_VERIFY_NEAR(coarse.phaseDeg[i], exact, 1e-8, w);
  }
}

void TestBode::bodeSigmaAndBodeMatchOctave() {
  const std::string dir = freshTempDir("analysis_bode");
  StateSpace g = oracleModalSystem(30, 2, 3, 5);
  writeAsciiMatrix(dir + "/A.txt", g.A);
  writeAsciiMatrix(dir + "/B.txt", g.B);
  writeAsciiMatrix(dir + "/C.txt", g.C);
  writeAsciiMatrix(dir + "/D.txt", g.D);
  std::vector<double> w = logspace(-3, 2.5, 400);
  writeAsciiMatrix(dir + "/w.txt", Eigen::Map<Eigen::VectorXd>(w.data(), w.size()));
  MAXQ_RUN_OCTAVE(
      octaveRun,
      "S = ss(load('A.txt'), load('B.txt'), load('C.txt'), load('D.txt')); w = load('w.txt');\n"
      "[sv, ww] = sigma(S, w); save('-ascii', '-double', 'sv.txt', 'sv');\n"
      "[mag, pha, ww] = bode(S(2, 1), w); bo = [mag(:), pha(:)]; save('-ascii', '-double', 'bode.txt', 'bo');\n",
      dir);
  Eigen::MatrixXd sv = readAsciiMatrix(dir + "/sv.txt");
  Eigen::MatrixXd bo = readAsciiMatrix(dir + "/bode.txt");
  SigmaData s = sigma(g, w);
  MAXQ_VERIFY_EQ(sv.rows(), 2);
  MAXQ_VERIFY_EQ(sv.cols(), static_cast<Eigen::Index>(w.size()));
  for (Eigen::Index k = 0; k < sv.cols(); ++k)
    for (int i = 0; i < 2; ++i) MAXQ_VERIFY_LE(std::abs(s.sv(i, k) - sv(i, k)), 1e-9 * sv(0, k), k);
  Eigen::Index kmax;
  sv.row(0).maxCoeff(&kmax);
  MAXQ_VERIFY_EQ(s.wPeak, w[kmax]);
  MAXQ_VERIFY_NEAR(s.peak, sv(0, kmax), 1e-9 * sv(0, kmax));
  BodeData b = bode(g, 1, 0, w);
  MAXQ_VERIFY_EQ(bo.rows(), static_cast<Eigen::Index>(w.size()));
  for (size_t k = 0; k < w.size(); ++k) {
    MAXQ_VERIFY_NEAR(b.magDb[k], 20 * std::log10(bo(k, 0)), 1e-8, k);
    MAXQ_VERIFY_NEAR(wrap360(b.phaseDeg[k] - bo(k, 1)), 0.0, 1e-7, k);
  }
  // the branch is that of a 50x denser grid at every common point (lightly damped modes here
  // turn the phase by up to 170 deg between neighbouring points of the coarse grid)
  std::vector<double> wd = logspace(-3, 2.5, 399 * 50 + 1);
  BodeData bd = bode(g, 1, 0, wd);
  for (size_t k = 0; k < w.size(); ++k)
    MAXQ_VERIFY_NEAR(b.phaseDeg[k], bd.phaseDeg[50 * k], 1e-6, k);
  NicholsData n = nichols(b);
  MAXQ_VERIFY_EQ(n.phaseDeg, b.phaseDeg);
  MAXQ_VERIFY_EQ(n.magDb, b.magDb);
}

void TestBode::nicholsGridLinesLieOnTheirClosedLoopContours() {
  NicholsGridOptions o;
  auto lines = nicholsGrid(o);
  int nMag = 0, nPhase = 0;
  bool zeroDbNear180 = false;
  for (const auto& l : lines) {
    MAXQ_VERIFY_EQ(l.phaseDeg.size(), l.magDb.size());
    MAXQ_VERIFY_GE(l.phaseDeg.size(), 2u);
    for (size_t k = 0; k < l.phaseDeg.size(); ++k) {
      MAXQ_VERIFY_GE(l.phaseDeg[k], o.phaseMin);
      MAXQ_VERIFY_LE(l.phaseDeg[k], o.phaseMax);
      MAXQ_VERIFY_GE(l.magDb[k], o.dbMin);
      MAXQ_VERIFY_LE(l.magDb[k], o.dbMax);
      const cd L = std::polar(std::pow(10.0, l.magDb[k] / 20), l.phaseDeg[k] * kPi / 180);
      const cd T = L / (1.0 + L);
      if (l.kind == NicholsGridLine::Kind::ClosedLoopMagnitude) {
        MAXQ_VERIFY_NEAR(20 * std::log10(std::abs(T)), l.value, 1e-8);
        if (l.value == 0.0 && std::abs(l.phaseDeg[k] + 180) < 1) zeroDbNear180 = true;
      } else {
        MAXQ_VERIFY_NEAR(wrap360(std::arg(T) * 180 / kPi - l.value), 0.0, 1e-7);
      }
    }
    (l.kind == NicholsGridLine::Kind::ClosedLoopMagnitude ? nMag : nPhase)++;
  }
  MAXQ_VERIFY_GE(nMag, static_cast<int>(o.magnitudesDb.size()));
  MAXQ_VERIFY_GE(nPhase, static_cast<int>(o.phasesDeg.size()));
  QVERIFY(zeroDbNear180);  // the 0 dB contour reaches +40 dB near -180 deg
  o.phaseMax = -400;
  QVERIFY_THROWS_EXCEPTION(MaxqError, nicholsGrid(o));
}

QTEST_GUILESS_MAIN(TestBode)
#include "test_bode.moc"
