// Margins and loop-at-a-time: documented values (MathWorks allmargin example), loops checked on
// their exact polynomial response, Octave margin/feedback, and a dense-grid cross-check.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/loops.hpp"
#include "analysis/margins.hpp"
#include "analysis/test_systems.hpp"
#include "common/diagnostics.hpp"
#include "test_util.hpp"
#include "tf_helpers.hpp"

using namespace maxq;
using namespace maxq::test;
using cd = std::complex<double>;

namespace {
constexpr double kPi = 3.14159265358979323846;
double db(double x) { return 20.0 * std::log10(x); }

// aero-unstable rigid body: 10(0.5s+1)/(s^2-4) * 400/(s^2+28s+400) * 1/(0.01s+1)
Poly aeroNum() { return {5.0 * 400.0, 10.0 * 400.0}; }
Poly aeroDen() { return conv(conv({1, 0, -4}, {1, 28, 400}), {0.01, 1}); }

// Octave results shared by several tests (one Octave run for this file).
struct OctaveResults {
  Eigen::MatrixXd marginAllmargin, marginAero, loopRef, loopW;
  StateSpace L3;
  bool ran = false;
};
OctaveResults& octave() {
  static OctaveResults r;
  if (r.ran) return r;
  r.ran = true;
  const std::string dir = freshTempDir("analysis_margins");
  r.L3 = oracleModalSystem(12, 3, 3, 3);  // a random 3x3 loop transfer
  r.L3.D = 0.2 * Eigen::MatrixXd::Identity(3, 3);
  writeAsciiMatrix(dir + "/A.txt", r.L3.A);
  writeAsciiMatrix(dir + "/B.txt", r.L3.B);
  writeAsciiMatrix(dir + "/C.txt", r.L3.C);
  writeAsciiMatrix(dir + "/D.txt", r.L3.D);
  r.loopW = Eigen::VectorXd::LinSpaced(40, -2.0, 2.0).unaryExpr([](double x) { return std::pow(10.0, x); });
  writeAsciiMatrix(dir + "/w.txt", r.loopW);
  runOctave(
      "[gm, pm, wcg, wcp] = margin(tf(25, [1 10 10 10])); m1 = [gm pm wcg wcp];\n"
      "save('-ascii', '-double', 'm1.txt', 'm1');\n"
      "L = tf([2000 4000], conv(conv([1 0 -4], [1 28 400]), [0.01 1]));\n"
      "[gm, pm, wcg, wcp] = margin(L); m2 = [gm pm wcg wcp]; save('-ascii', '-double', 'm2.txt', 'm2');\n"
      "S = ss(load('A.txt'), load('B.txt'), load('C.txt'), load('D.txt')); w = load('w.txt');\n"
      "L1 = feedback(S, diag([0 1 1])); H = [];\n"
      "for k = 1:3, E = eye(3); E(k, k) = 0; Lk = feedback(S, E); h = freqresp(Lk(k, k), w); H = [H, real(h(:)), imag(h(:))]; end\n"
      "save('-ascii', '-double', 'loops.txt', 'H');\n",
      dir);
  r.marginAllmargin = readAsciiMatrix(dir + "/m1.txt");
  r.marginAero = readAsciiMatrix(dir + "/m2.txt");
  r.loopRef = readAsciiMatrix(dir + "/loops.txt");
  return r;
}
}  // namespace

TEST(Margins, MathWorksAllmarginExample) {
  // allmargin(tf(25,[1 10 10 10])): GM 3.6 (11.126 dB) at 3.1623, PM 29.1104 at 1.7844, DM 0.2847
  const Poly num = {25}, den = {1, 10, 10, 10};
  MarginReport r = margins(tfToSs(num, den));
  ASSERT_EQ(r.gainMargins.size(), 1u);
  ASSERT_EQ(r.phaseMargins.size(), 1u);
  ASSERT_EQ(r.delayMargins.size(), 1u);
  // exact: the phase crossing is at w = sqrt(10) where L = 25/(10 - 100) = -1/3.6
  EXPECT_NEAR(r.gainMargins[0].w, std::sqrt(10.0), 1e-9 * std::sqrt(10.0));
  EXPECT_NEAR(r.gainMargins[0].db, db(3.6), 1e-9);
  EXPECT_NEAR(r.phaseMargins[0].w, 1.7844, 5e-5);
  EXPECT_NEAR(r.phaseMargins[0].deg, 29.1104, 5e-5);
  EXPECT_NEAR(r.delayMargins[0].s, 0.2847, 5e-5);
  // the refined gain crossing is exact on the polynomial response
  EXPECT_NEAR(std::abs(polyval(num, {0, r.phaseMargins[0].w}) / polyval(den, {0, r.phaseMargins[0].w})), 1.0, 1e-12);
  ASSERT_TRUE(r.gm && r.pm);
  EXPECT_NEAR(r.gm->db, db(3.6), 1e-9);
  EXPECT_TRUE(r.stable);
  // Octave margin agrees on this loop
  const auto& o = octave().marginAllmargin;
  ASSERT_EQ(o.cols(), 4);
  EXPECT_NEAR(std::pow(10.0, r.gm->db / 20.0), o(0, 0), 1e-8);
  EXPECT_NEAR(r.pm->deg, o(0, 1), 1e-6);
  EXPECT_NEAR(r.gm->w, o(0, 2), 1e-8);
  EXPECT_NEAR(r.pm->w, o(0, 3), 1e-8);
}

TEST(Margins, AeroUnstableLoopHasLowerGainMarginAtDc) {
  const Poly num = aeroNum(), den = aeroDen();
  MarginReport r = margins(tfToSs(num, den));
  EXPECT_TRUE(r.stable);
  // DC: L(0) = 4000 / (-4 * 400) = -2.5 -> lower GM -20 log10 2.5 = -7.96 dB at w = 0
  auto lo = r.lowerGm();
  ASSERT_TRUE(lo);
  EXPECT_EQ(lo->w, 0.0);
  EXPECT_NEAR(lo->db, -db(2.5), 1e-12);
  EXPECT_NEAR(lo->db, -8.0, 0.05);
  auto up = r.upperGm();
  ASSERT_TRUE(up);
  ASSERT_EQ(r.gainMargins.size(), 2u) << "w = 0 and one upper phase crossing, each once";
  ASSERT_EQ(r.phaseMargins.size(), 1u);
  const double wp = up->w, wc = r.phaseMargins[0].w;
  // exact response at the refined points: Im L(jwp) = 0 with Re < 0, |L(jwc)| = 1
  const cd lp = polyval(num, {0, wp}) / polyval(den, {0, wp});
  const cd lc = polyval(num, {0, wc}) / polyval(den, {0, wc});
  EXPECT_LT(lp.real(), 0.0);
  EXPECT_LE(std::abs(lp.imag()), 1e-10 * std::abs(lp));
  EXPECT_NEAR(up->db, -db(std::abs(lp)), 1e-9);
  EXPECT_NEAR(std::abs(lc), 1.0, 1e-12);
  EXPECT_NEAR(r.phaseMargins[0].deg, 180.0 + std::arg(lc) * 180.0 / kPi, 1e-9);
  // the oracle notes' values (Octave margin, which finds these two but not the DC one)
  EXPECT_NEAR(up->db, 11.98, 0.01);
  EXPECT_NEAR(wp, 16.33, 0.01);
  EXPECT_NEAR(r.phaseMargins[0].deg, 45.1, 0.05);
  EXPECT_NEAR(wc, 4.575, 0.001);
  const auto& o = octave().marginAero;
  ASSERT_EQ(o.cols(), 4);
  EXPECT_NEAR(up->db, db(o(0, 0)), 1e-6);
  EXPECT_NEAR(r.phaseMargins[0].deg, o(0, 1), 1e-6);
  EXPECT_NEAR(wp, o(0, 2), 1e-7);
  EXPECT_NEAR(wc, o(0, 3), 1e-7);
  // Matlab-style pick: the GM closest to 0 dB is the lower one (-7.96 vs 11.98)
  ASSERT_TRUE(r.gm);
  EXPECT_EQ(r.gm->w, 0.0);
}

TEST(Margins, NegativePhaseMarginAndUnstableLoop) {
  // tf(100,[1 6 11 6]): true PM -14.7 deg (Octave 3.4 margin reports 345.3)
  const Poly num = {100}, den = {1, 6, 11, 6};
  MarginReport r = margins(tfToSs(num, den));
  ASSERT_EQ(r.phaseMargins.size(), 1u);
  EXPECT_NEAR(r.phaseMargins[0].deg, -14.7, 0.05);
  const double wc = r.phaseMargins[0].w;
  const cd lc = polyval(num, {0, wc}) / polyval(den, {0, wc});
  EXPECT_NEAR(std::abs(lc), 1.0, 1e-12);
  EXPECT_LT(r.phaseMargins[0].delay, 0.0);
  EXPECT_TRUE(r.delayMargins.empty());
  EXPECT_FALSE(r.stable);
  // phase crossing at sqrt(11): L = 100/(6 - 66) -> GM = -20 log10(100/60) < 0
  ASSERT_EQ(r.gainMargins.size(), 1u);
  EXPECT_NEAR(r.gainMargins[0].w, std::sqrt(11.0), 1e-9 * std::sqrt(11.0));
  EXPECT_NEAR(r.gainMargins[0].db, -db(100.0 / 60.0), 1e-9);
}

TEST(Margins, RefinementAgreesWithDenseGridOnHighOrderLoop) {
  // n = 100 oracle system, channel (1,1) as L: the notes list 5 gain crossings with
  // PM 103.6, -117.5, -24.5, 145.5, 58.0 and an unstable closed loop (max Re p = +0.17).
  StateSpace L = sisoChannel(oracleModalSystem(100, 3, 3, 42), 0, 0);
  MarginOptions mo;
  mo.grid = logspace(-4, 2.5, 25000);
  MarginReport r = margins(L, mo);
  ASSERT_EQ(r.phaseMargins.size(), 5u);
  const double expected[] = {103.6, -117.5, -24.5, 145.5, 58.0};
  // the notes round to 0.1 deg from an interpolated grid; 145.45 is quoted there as 145.5
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(r.phaseMargins[k].deg, expected[k], 0.06) << k;
  EXPECT_FALSE(r.stable);
  EXPECT_NEAR(r.closedLoopPoles.real().maxCoeff(), 0.17, 0.005);
  ASSERT_TRUE(r.pm);
  EXPECT_NEAR(r.pm->deg, -24.5, 0.05);
  // dense grid (400k points) with linear interpolation of the crossings
  std::vector<double> dense = logspace(-4, 2.5, 400000);
  FrequencyEvaluator ev(L);
  auto Ld = freqResponse(ev, dense).channel(0, 0);
  std::vector<double> wg, wp;
  for (size_t k = 0; k + 1 < dense.size(); ++k) {
    const double a = std::abs(Ld[k]) - 1, b = std::abs(Ld[k + 1]) - 1;
    if ((a >= 0) != (b >= 0)) wg.push_back(dense[k] + (dense[k + 1] - dense[k]) * a / (a - b));
    const double ia = Ld[k].imag(), ib = Ld[k + 1].imag();
    if ((ia >= 0) != (ib >= 0) && Ld[k].real() < 0 && Ld[k + 1].real() < 0)
      wp.push_back(dense[k] + (dense[k + 1] - dense[k]) * ia / (ia - ib));
  }
  ASSERT_EQ(wg.size(), r.phaseMargins.size());
  for (size_t k = 0; k < wg.size(); ++k) EXPECT_NEAR(r.phaseMargins[k].w / wg[k], 1.0, 1e-7) << k;
  ASSERT_EQ(wp.size(), r.gainMargins.size());
  for (size_t k = 0; k < wp.size(); ++k) {
    EXPECT_NEAR(r.gainMargins[k].w / wp[k], 1.0, 1e-7) << k;
    // refined point: L real negative to rounding
    const cd l = ev.atFrequency(r.gainMargins[k].w)(0, 0);
    EXPECT_LE(std::abs(l.imag()), 1e-9 * std::abs(l)) << k;
  }
  EXPECT_EQ(r.gainMargins.size(), 14u) << "the oracle notes report 14 phase crossings";
}

TEST(Loops, LoopAtATimeMatchesOctaveFeedback) {
  const auto& o = octave();
  ASSERT_EQ(o.loopRef.cols(), 6);
  std::vector<double> w(o.loopW.data(), o.loopW.data() + o.loopW.size());
  for (int i = 0; i < 3; ++i) {
    LoopTransfer lt = loopAtATime(o.L3, i);
    EXPECT_EQ(lt.L.nstates(), o.L3.nstates());
    EXPECT_EQ(lt.closed.size(), 2u);
    auto h = sisoResponse(lt.L, 0, 0, w);
    for (size_t k = 0; k < w.size(); ++k) {
      const cd ref(o.loopRef(k, 2 * i), o.loopRef(k, 2 * i + 1));
      EXPECT_LE(std::abs(h[k] - ref), 1e-9 * std::abs(ref)) << "loop " << i << " w " << w[k];
    }
  }
  EXPECT_EQ(loopAtATime(o.L3, 0).description, "loop 1 (u1 -> y1) opened; loops 2, 3 closed (negative feedback)");
}

TEST(Loops, OpenLoopSystemSignAndErrors) {
  // physical loop u = +y with G = -K/(s+1): L = -G = K/(s+1), stable for any K > 0
  StateSpace G = tfToSs({-3.0}, {1.0, 1.0});
  G.title = "G";
  LoopTransfer lt = loopFromOpenLoopSystem(G);
  EXPECT_NE(lt.description.find("u = +y"), std::string::npos);
  const cd l = FrequencyEvaluator(lt.L).atFrequency(0.0)(0, 0);
  EXPECT_NEAR(l.real(), 3.0, 1e-14);
  EXPECT_TRUE(margins(lt.L).stable);
  EXPECT_FALSE(margins(G).stable);  // -3/(s+1) under negative feedback: pole at +2
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(2, 3);
  EXPECT_THROW(loopAtATime(staticGain(D), 0), MaxqError);
  EXPECT_THROW(loopAtATime(staticGain(Eigen::MatrixXd::Identity(2, 2)), 2), MaxqError);
  EXPECT_THROW(margins(staticGain(Eigen::MatrixXd::Identity(2, 2))), MaxqError);
  MarginOptions mo;
  mo.points = 3;
  EXPECT_THROW(mo.validate(), MaxqError);
}
