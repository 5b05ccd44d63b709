// Margins and loop-at-a-time: documented values (MathWorks allmargin example), loops checked on
// their exact polynomial response, Octave margin/feedback, and a dense-grid cross-check.

#include <cmath>

#include "analysis/loops.hpp"
#include "analysis/margins.hpp"
#include "test_systems.hpp"
#include "common/diagnostics.hpp"
#include "test_support.hpp"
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
  std::string error;  // why the Octave run failed (empty when it succeeded)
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
  r.loopW = Eigen::VectorXd::LinSpaced(40, -2.0, 2.0).unaryExpr([](double x) {
    return std::pow(10.0, x);
  });
  writeAsciiMatrix(dir + "/w.txt", r.loopW);
  const OctaveRun run = runOctave(
      "[gm, pm, wcg, wcp] = margin(tf(25, [1 10 10 10])); m1 = [gm pm wcg wcp];\n"
      "save('-ascii', '-double', 'm1.txt', 'm1');\n"
      "L = tf([2000 4000], conv(conv([1 0 -4], [1 28 400]), [0.01 1]));\n"
      "[gm, pm, wcg, wcp] = margin(L); m2 = [gm pm wcg wcp]; save('-ascii', '-double', 'm2.txt', 'm2');\n"
      "S = ss(load('A.txt'), load('B.txt'), load('C.txt'), load('D.txt')); w = load('w.txt');\n"
      "L1 = feedback(S, diag([0 1 1])); H = [];\n"
      "for k = 1:3, E = eye(3); E(k, k) = 0; Lk = feedback(S, E); h = freqresp(Lk(k, k), w); H = [H, real(h(:)), imag(h(:))]; end\n"
      "save('-ascii', '-double', 'loops.txt', 'H');\n",
      dir);
  if (!run.ok) r.error = run.message;
  r.marginAllmargin = readAsciiMatrix(dir + "/m1.txt");
  r.marginAero = readAsciiMatrix(dir + "/m2.txt");
  r.loopRef = readAsciiMatrix(dir + "/loops.txt");
  return r;
}
}  // namespace

class TestMargins : public QObject {
  Q_OBJECT
 private slots:
  void marginsMathWorksAllmarginExample();
  void marginsAeroUnstableLoopHasLowerGainMarginAtDc();
  void marginsNegativePhaseMarginAndUnstableLoop();
  void marginsRefinementAgreesWithDenseGridOnHighOrderLoop();
  void marginsFromGivenGridValuesAreTheSame();
  void loopsLoopAtATimeMatchesOctaveFeedback();
  void loopsOpenLoopSystemSignAndErrors();
};

void TestMargins::marginsMathWorksAllmarginExample() {
  // allmargin(tf(25,[1 10 10 10])): GM 3.6 (11.126 dB) at 3.1623, PM 29.1104 at 1.7844, DM 0.2847
  const Poly num = {25}, den = {1, 10, 10, 10};
  MarginReport r = margins(tfToSs(num, den));
  MAXQ_VERIFY_EQ(r.gainMargins.size(), 1u);
  MAXQ_VERIFY_EQ(r.phaseMargins.size(), 1u);
  MAXQ_VERIFY_EQ(r.delayMargins.size(), 1u);
  // exact: the phase crossing is at w = sqrt(10) where L = 25/(10 - 100) = -1/3.6
  MAXQ_VERIFY_NEAR(r.gainMargins[0].w, std::sqrt(10.0), 1e-9 * std::sqrt(10.0));
  MAXQ_VERIFY_NEAR(r.gainMargins[0].db, db(3.6), 1e-9);
  MAXQ_VERIFY_NEAR(r.phaseMargins[0].w, 1.7844, 5e-5);
  MAXQ_VERIFY_NEAR(r.phaseMargins[0].deg, 29.1104, 5e-5);
  MAXQ_VERIFY_NEAR(r.delayMargins[0].s, 0.2847, 5e-5);
  // the refined gain crossing is exact on the polynomial response
  MAXQ_VERIFY_NEAR(
      std::abs(polyval(num, {0, r.phaseMargins[0].w}) / polyval(den, {0, r.phaseMargins[0].w})),
      1.0, 1e-12);
  QVERIFY(r.gm && r.pm);
  MAXQ_VERIFY_NEAR(r.gm->db, db(3.6), 1e-9);
  QVERIFY(r.stable);
  // Octave margin agrees on this loop
  QVERIFY2(octave().error.empty(), octave().error.c_str());
  const auto& o = octave().marginAllmargin;
  MAXQ_VERIFY_EQ(o.cols(), 4);
  MAXQ_VERIFY_NEAR(std::pow(10.0, r.gm->db / 20.0), o(0, 0), 1e-8);
  MAXQ_VERIFY_NEAR(r.pm->deg, o(0, 1), 1e-6);
  MAXQ_VERIFY_NEAR(r.gm->w, o(0, 2), 1e-8);
  MAXQ_VERIFY_NEAR(r.pm->w, o(0, 3), 1e-8);
}

void TestMargins::marginsAeroUnstableLoopHasLowerGainMarginAtDc() {
  const Poly num = aeroNum(), den = aeroDen();
  MarginReport r = margins(tfToSs(num, den));
  QVERIFY(r.stable);
  // DC: L(0) = 4000 / (-4 * 400) = -2.5 -> lower GM -20 log10 2.5 = -7.96 dB at w = 0
  auto lo = r.lowerGm();
  QVERIFY(lo);
  MAXQ_VERIFY_EQ(lo->w, 0.0);
  MAXQ_VERIFY_NEAR(lo->db, -db(2.5), 1e-12);
  MAXQ_VERIFY_NEAR(lo->db, -8.0, 0.05);
  auto up = r.upperGm();
  QVERIFY(up);
  MAXQ_VERIFY_EQ(r.gainMargins.size(), 2u, "w = 0 and one upper phase crossing, each once");
  MAXQ_VERIFY_EQ(r.phaseMargins.size(), 1u);
  const double wp = up->w, wc = r.phaseMargins[0].w;
  // exact response at the refined points: Im L(jwp) = 0 with Re < 0, |L(jwc)| = 1
  const cd lp = polyval(num, {0, wp}) / polyval(den, {0, wp});
  const cd lc = polyval(num, {0, wc}) / polyval(den, {0, wc});
  MAXQ_VERIFY_LT(lp.real(), 0.0);
  MAXQ_VERIFY_LE(std::abs(lp.imag()), 1e-10 * std::abs(lp));
  MAXQ_VERIFY_NEAR(up->db, -db(std::abs(lp)), 1e-9);
  MAXQ_VERIFY_NEAR(std::abs(lc), 1.0, 1e-12);
  MAXQ_VERIFY_NEAR(r.phaseMargins[0].deg, 180.0 + std::arg(lc) * 180.0 / kPi, 1e-9);
  // the oracle notes' values (Octave margin, which finds these two but not the DC one)
  MAXQ_VERIFY_NEAR(up->db, 11.98, 0.01);
  MAXQ_VERIFY_NEAR(wp, 16.33, 0.01);
  MAXQ_VERIFY_NEAR(r.phaseMargins[0].deg, 45.1, 0.05);
  MAXQ_VERIFY_NEAR(wc, 4.575, 0.001);
  QVERIFY2(octave().error.empty(), octave().error.c_str());
  const auto& o = octave().marginAero;
  MAXQ_VERIFY_EQ(o.cols(), 4);
  MAXQ_VERIFY_NEAR(up->db, db(o(0, 0)), 1e-6);
  MAXQ_VERIFY_NEAR(r.phaseMargins[0].deg, o(0, 1), 1e-6);
  MAXQ_VERIFY_NEAR(wp, o(0, 2), 1e-7);
  MAXQ_VERIFY_NEAR(wc, o(0, 3), 1e-7);
  // Matlab-style pick: the GM closest to 0 dB is the lower one (-7.96 vs 11.98)
  QVERIFY(r.gm);
  MAXQ_VERIFY_EQ(r.gm->w, 0.0);
}

void TestMargins::marginsNegativePhaseMarginAndUnstableLoop() {
  // tf(100,[1 6 11 6]): true PM -14.7 deg (Octave 3.4 margin reports 345.3)
  const Poly num = {100}, den = {1, 6, 11, 6};
  MarginReport r = margins(tfToSs(num, den));
  MAXQ_VERIFY_EQ(r.phaseMargins.size(), 1u);
  MAXQ_VERIFY_NEAR(r.phaseMargins[0].deg, -14.7, 0.05);
  const double wc = r.phaseMargins[0].w;
  const cd lc = polyval(num, {0, wc}) / polyval(den, {0, wc});
  MAXQ_VERIFY_NEAR(std::abs(lc), 1.0, 1e-12);
  MAXQ_VERIFY_LT(r.phaseMargins[0].delay, 0.0);
  QVERIFY(r.delayMargins.empty());
  QVERIFY(!r.stable);
  // phase crossing at sqrt(11): L = 100/(6 - 66) -> GM = -20 log10(100/60) < 0
  MAXQ_VERIFY_EQ(r.gainMargins.size(), 1u);
  MAXQ_VERIFY_NEAR(r.gainMargins[0].w, std::sqrt(11.0), 1e-9 * std::sqrt(11.0));
  MAXQ_VERIFY_NEAR(r.gainMargins[0].db, -db(100.0 / 60.0), 1e-9);
}

void TestMargins::marginsRefinementAgreesWithDenseGridOnHighOrderLoop() {
  // n = 100 oracle system, channel (1,1) as L: the notes list 5 gain crossings with
  // PM 103.6, -117.5, -24.5, 145.5, 58.0 and an unstable closed loop (max Re p = +0.17).
  StateSpace L = sisoChannel(oracleModalSystem(100, 3, 3, 42), 0, 0);
  MarginOptions mo;
  mo.grid = logspace(-4, 2.5, 25000);
  MarginReport r = margins(L, mo);
  MAXQ_VERIFY_EQ(r.phaseMargins.size(), 5u);
  const double expected[] = {103.6, -117.5, -24.5, 145.5, 58.0};
  // the notes round to 0.1 deg from an interpolated grid; 145.45 is quoted there as 145.5
  for (int k = 0; k < 5; ++k) MAXQ_VERIFY_NEAR(r.phaseMargins[k].deg, expected[k], 0.06, k);
  QVERIFY(!r.stable);
  MAXQ_VERIFY_NEAR(r.closedLoopPoles.real().maxCoeff(), 0.17, 0.005);
  QVERIFY(r.pm);
  MAXQ_VERIFY_NEAR(r.pm->deg, -24.5, 0.05);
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
  MAXQ_VERIFY_EQ(wg.size(), r.phaseMargins.size());
  for (size_t k = 0; k < wg.size(); ++k)
    MAXQ_VERIFY_NEAR(r.phaseMargins[k].w / wg[k], 1.0, 1e-7, k);
  MAXQ_VERIFY_EQ(wp.size(), r.gainMargins.size());
  for (size_t k = 0; k < wp.size(); ++k) {
    MAXQ_VERIFY_NEAR(r.gainMargins[k].w / wp[k], 1.0, 1e-7, k);
    // refined point: L real negative to rounding
    const cd l = ev.atFrequency(r.gainMargins[k].w)(0, 0);
    MAXQ_VERIFY_LE(std::abs(l.imag()), 1e-9 * std::abs(l), k);
  }
  MAXQ_VERIFY_EQ(r.gainMargins.size(), 14u, "the oracle notes report 14 phase crossings");
}

// MarginOptions::gridValues (the Bode pass's response handed over) gives the same report as
// evaluating the grid inside margins(), bit for bit; a wrong count is an options error.
void TestMargins::marginsFromGivenGridValuesAreTheSame() {
  const StateSpace L = sisoChannel(oracleModalSystem(100, 3, 3, 42), 0, 0);
  MarginOptions mo;
  mo.grid = logspace(-4, 2.5, 25000);
  const FrequencyEvaluator ev(L);
  const MarginReport a = margins(L, ev, mo);
  const std::vector<cd> values = freqResponse(ev, mo.grid).channel(0, 0);
  MarginOptions given = mo;
  given.gridValues = &values;
  const MarginReport b = margins(L, ev, given);
  MAXQ_VERIFY_EQ(a.gainMargins.size(), b.gainMargins.size());
  MAXQ_VERIFY_EQ(a.phaseMargins.size(), b.phaseMargins.size());
  for (size_t k = 0; k < a.gainMargins.size(); ++k) {
    MAXQ_VERIFY_EQ(a.gainMargins[k].w, b.gainMargins[k].w, k);
    MAXQ_VERIFY_EQ(a.gainMargins[k].db, b.gainMargins[k].db, k);
  }
  for (size_t k = 0; k < a.phaseMargins.size(); ++k) {
    MAXQ_VERIFY_EQ(a.phaseMargins[k].w, b.phaseMargins[k].w, k);
    MAXQ_VERIFY_EQ(a.phaseMargins[k].deg, b.phaseMargins[k].deg, k);
  }
  const std::vector<cd> shortValues(values.begin(), values.end() - 1);
  given.gridValues = &shortValues;
  try {
    (void)margins(L, ev, given);
    QFAIL("expected MaxqError");
  } catch (const MaxqError& e) {
    MAXQ_VERIFY_NE(std::string(e.what()).find("MarginOptions.gridValues = 24999 values"),
                   std::string::npos, e.what());
  }
}

void TestMargins::loopsLoopAtATimeMatchesOctaveFeedback() {
  const auto& o = octave();
  QVERIFY2(o.error.empty(), o.error.c_str());
  MAXQ_VERIFY_EQ(o.loopRef.cols(), 6);
  std::vector<double> w(o.loopW.data(), o.loopW.data() + o.loopW.size());
  for (int i = 0; i < 3; ++i) {
    LoopTransfer lt = loopAtATime(o.L3, i);
    MAXQ_VERIFY_EQ(lt.L.nstates(), o.L3.nstates());
    MAXQ_VERIFY_EQ(lt.closed.size(), 2u);
    auto h = sisoResponse(lt.L, 0, 0, w);
    for (size_t k = 0; k < w.size(); ++k) {
      const cd ref(o.loopRef(k, 2 * i), o.loopRef(k, 2 * i + 1));
      MAXQ_VERIFY_LE(std::abs(h[k] - ref), 1e-9 * std::abs(ref), "loop " << i << " w " << w[k]);
    }
  }
  MAXQ_VERIFY_EQ(loopAtATime(o.L3, 0).description,
                 "loop 1 (u1 -> y1) opened; loops 2, 3 closed (negative feedback)");
}

void TestMargins::loopsOpenLoopSystemSignAndErrors() {
  // physical loop u = +y with G = -K/(s+1): L = -G = K/(s+1), stable for any K > 0
  StateSpace G = tfToSs({-3.0}, {1.0, 1.0});
  G.title = "G";
  LoopTransfer lt = loopFromOpenLoopSystem(G);
  MAXQ_VERIFY_NE(lt.description.find("u = +y"), std::string::npos);
  const cd l = FrequencyEvaluator(lt.L).atFrequency(0.0)(0, 0);
  MAXQ_VERIFY_NEAR(l.real(), 3.0, 1e-14);
  QVERIFY(margins(lt.L).stable);
  QVERIFY(!(margins(G).stable));  // -3/(s+1) under negative feedback: pole at +2
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(2, 3);
  QVERIFY_THROWS_EXCEPTION(MaxqError, loopAtATime(staticGain(D), 0));
  QVERIFY_THROWS_EXCEPTION(MaxqError, loopAtATime(staticGain(Eigen::MatrixXd::Identity(2, 2)), 2));
  QVERIFY_THROWS_EXCEPTION(MaxqError, margins(staticGain(Eigen::MatrixXd::Identity(2, 2))));
  MarginOptions mo;
  mo.points = 3;
  QVERIFY_THROWS_EXCEPTION(MaxqError, mo.validate());
}

QTEST_GUILESS_MAIN(TestMargins)
#include "test_margins.moc"
