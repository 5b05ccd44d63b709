// Frequency response engine: analytic responses, poles on the axis, options, and Octave
// freqresp on seeded random systems (one Octave run for the whole file).

#include <cmath>
#include <cstdio>
#include <random>

#include "analysis/bode.hpp"
#include "analysis/frequency_grid.hpp"
#include "analysis/frequency_response.hpp"
#include "analysis/pole_table.hpp"
#include "tf_helpers.hpp"
#include "test_systems.hpp"
#include "common/diagnostics.hpp"
#include "common/option_check.hpp"
#include "test_support.hpp"

using namespace maxq;
using cd = std::complex<double>;

namespace {

const FreqMethod kMethods[] = {FreqMethod::Schur, FreqMethod::Hessenberg};

FreqOptions opts(FreqMethod m, int threads = 1) {
  FreqOptions o;
  o.method = m;
  o.threads = threads;
  return o;
}

// max over frequencies of max|G - Gref| / max|Gref| at that frequency
double normwiseError(const FrequencyResponse& r, const Eigen::MatrixXd& re,
                     const Eigen::MatrixXd& im) {
  double err = 0.0;
  for (size_t k = 0; k < r.size(); ++k) {
    Eigen::MatrixXcd ref(r.noutputs, r.ninputs);
    for (int c = 0; c < r.ninputs; ++c)
      for (int o = 0; o < r.noutputs; ++o)
        ref(o, c) = cd(re(k, o + r.noutputs * c), im(k, o + r.noutputs * c));
    err = std::max(err, (r.at(k) - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff());
  }
  return err;
}

// Same error measure against a dense complex LU in long double (80-bit) arithmetic.
double normwiseErrorLongDouble(const StateSpace& g, const FrequencyResponse& r) {
  using cl = std::complex<long double>;
  using ML = Eigen::Matrix<cl, Eigen::Dynamic, Eigen::Dynamic>;
  const int n = g.nstates();
  ML A = g.A.cast<long double>().cast<cl>(), B = g.B.cast<long double>().cast<cl>();
  ML C = g.C.cast<long double>().cast<cl>();
  double err = 0.0;
  for (size_t k = 0; k < r.size(); ++k) {
    ML M = -A;
    for (int i = 0; i < n; ++i) M(i, i) += cl(0.0L, r.w[k]);
    ML G = C * M.partialPivLu().solve(B);
    Eigen::MatrixXcd ref(g.noutputs(), g.ninputs());
    for (int o = 0; o < g.noutputs(); ++o)
      for (int c = 0; c < g.ninputs(); ++c)
        ref(o, c) = cd(static_cast<double>(G(o, c).real()) + g.D(o, c),
                       static_cast<double>(G(o, c).imag()));
    err = std::max(err, (r.at(k) - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff());
  }
  return err;
}

// A seeded dense system with a rigid-body double integrator (defective double pole at 0), a
// lightly damped flex mode and real poles, mixed by a dense similarity.
StateSpace rigidFlexSystem(unsigned seed, int m, int p) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 8;
  Eigen::MatrixXd Ab = Eigen::MatrixXd::Zero(n, n);
  Ab(0, 1) = 1.0;  // 1/s^2
  Ab(2, 2) = -0.02;
  Ab(2, 3) = 12.0;
  Ab(3, 2) = -12.0;
  Ab(3, 3) = -0.02;  // zeta ~ 0.0017
  Ab(4, 4) = -3.0;
  Ab(5, 5) = -40.0;
  Ab(6, 6) = -0.5;
  Ab(6, 7) = 2.0;
  Ab(7, 6) = -2.0;
  Ab(7, 7) = -0.5;
  Eigen::MatrixXd T(n, n), B(n, m), C(p, n), D(p, m);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) T(i, j) = (i == j) + 0.3 * u(gen);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) B(i, j) = u(gen);
  for (int i = 0; i < p; ++i)
    for (int j = 0; j < n; ++j) C(i, j) = u(gen);
  for (int i = 0; i < p; ++i)
    for (int j = 0; j < m; ++j) D(i, j) = 0.1 * u(gen);
  Eigen::MatrixXd A = T * Ab * T.inverse();
  return makeStateSpace(A, B, C, D, "rigid+flex");
}

}  // namespace

class TestFrequencyResponse : public QObject {
  Q_OBJECT
 private slots:
  void firstAndSecondOrderAnalytic();
  void integratorsAndPolesOnTheAxis();
  void threadsGiveTheSameAnswer();
  void staticGainAndValidation();
  void matchesOctaveFreqrespOnSeededSystems();
  void normwiseCancellationForSingularValues();
  void poleTableFrequencyAndDamping();
  void frequencyGridIsLogspaceWithOneRuleSet();
};

void TestFrequencyResponse::firstAndSecondOrderAnalytic() {
  // G1 = 3/(s + 2)
  StateSpace g1 = makeStateSpace(Eigen::MatrixXd::Constant(1, 1, -2.0), Eigen::MatrixXd::Ones(1, 1),
                                 Eigen::MatrixXd::Constant(1, 1, 3.0), Eigen::MatrixXd::Zero(1, 1));
  // G2 = wn^2 / (s^2 + 2 zeta wn s + wn^2), companion form
  const double wn = 5.0, zeta = 0.05;
  Eigen::MatrixXd A2(2, 2);
  A2 << 0, 1, -wn * wn, -2 * zeta * wn;
  Eigen::MatrixXd B2(2, 1), C2(1, 2);
  B2 << 0, 1;
  C2 << wn * wn, 0;
  StateSpace g2 = makeStateSpace(A2, B2, C2, Eigen::MatrixXd::Zero(1, 1));
  std::vector<double> w = logspace(-3, 3, 301);
  w.push_back(wn);  // the resonance itself
  for (FreqMethod m : kMethods) {
    auto r1 = sisoResponse(g1, 0, 0, w, opts(m));
    auto r2 = sisoResponse(g2, 0, 0, w, opts(m));
    for (size_t k = 0; k < w.size(); ++k) {
      const cd s(0.0, w[k]);
      const cd e1 = 3.0 / (s + 2.0);
      const cd e2 = wn * wn / (s * s + 2.0 * zeta * wn * s + wn * wn);
      MAXQ_VERIFY_LE(std::abs(r1[k] - e1), 1e-13 * std::abs(e1), w[k]);
      MAXQ_VERIFY_LE(std::abs(r2[k] - e2), 1e-12 * std::abs(e2), w[k]);
    }
    // peak at wn is 1/(2 zeta) = 10, phase -90 deg
    MAXQ_VERIFY_NEAR(std::abs(r2.back()), 10.0, 1e-11);
    MAXQ_VERIFY_NEAR(std::arg(r2.back()) * 180 / M_PI, -90.0, 1e-10);
  }
}

void TestFrequencyResponse::integratorsAndPolesOnTheAxis() {
  // double integrator 1/s^2 (defective double pole at 0) and an undamped mode 1/(s^2 + 4)
  Eigen::MatrixXd A(4, 4);
  A << 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, -4, 0;
  Eigen::MatrixXd B(4, 2), C(2, 4);
  B << 0, 0, 1, 0, 0, 0, 0, 1;
  C << 1, 0, 0, 0, 0, 0, 1, 0;
  StateSpace g = makeStateSpace(A, B, C, Eigen::MatrixXd::Zero(2, 2));
  for (FreqMethod m : kMethods) {
    FrequencyEvaluator ev(g, opts(m));
    for (double w : {1e-4, 0.3, 1.0, 7.0}) {
      Eigen::MatrixXcd G = ev.atFrequency(w);
      MAXQ_VERIFY_LE(std::abs(G(0, 0) - cd(-1.0 / (w * w), 0.0)), 1e-12 / (w * w), w);
      MAXQ_VERIFY_LE(std::abs(G(1, 1) - cd(1.0 / (4.0 - w * w), 0.0)),
                     1e-12 * std::abs(1.0 / (4.0 - w * w)), w);
      MAXQ_VERIFY_LE(std::abs(G(0, 1)) + std::abs(G(1, 0)), 1e-14 * (1 + 1 / (w * w)));
    }
    // exactly on a pole: no crash, non-finite entries
    Eigen::MatrixXcd G0 = ev.atFrequency(0.0);
    QVERIFY(!(std::isfinite(std::abs(G0(0, 0)))));
    // at w = 2 the computed eigenvalue is 2j up to rounding: non-finite or enormous, never a crash
    auto r = freqResponse(ev, {0.0, 2.0, 3.0}, opts(m));
    const double g2 = std::abs(r.value(1, 1, 1));
    QVERIFY2(!std::isfinite(g2) || g2 > 1e12, MAXQ_MSG(g2));
    MAXQ_VERIFY_NEAR(r.value(2, 1, 1).real(), 1.0 / (4.0 - 9.0), 1e-14);
  }
  // the defective double pole stays in one Schur block
  FrequencyEvaluator ev(g, opts(FreqMethod::Schur));
  int maxBlock = 0;
  for (int b : ev.blockSizes()) maxBlock = std::max(maxBlock, b);
  MAXQ_VERIFY_GE(maxBlock, 2);
}

void TestFrequencyResponse::threadsGiveTheSameAnswer() {
  StateSpace g = oracleModalSystem(40, 2, 3, 7);
  auto w = logspace(-3, 2, 5000);
  FreqOptions one = opts(FreqMethod::Schur, 1), four = opts(FreqMethod::Schur, 4);
  four.minPointsPerThread = 100;
  auto a = freqResponse(g, w, one), b = freqResponse(g, w, four);
  MAXQ_VERIFY_EQ(a.values.size(), b.values.size());
  MAXQ_VERIFY_EQ(a.values, b.values);
  MAXQ_VERIFY_EQ(a.noutputs, 3);
  MAXQ_VERIFY_EQ(a.ninputs, 2);
}

void TestFrequencyResponse::staticGainAndValidation() {
  Eigen::MatrixXd K(2, 3);
  K << 1, 2, 3, 4, 5, 6;
  auto r = freqResponse(staticGain(K), {0.1, 10.0});
  MAXQ_VERIFY_EQ(r.at(1).real(), K);
  FreqOptions o;
  o.threads = -2;
  try {
    o.validate();
    QFAIL("expected MaxqError");
  } catch (const MaxqError& e) {
    MAXQ_VERIFY_NE(std::string(e.what()).find("FreqOptions.threads = -2"), std::string::npos,
                   e.what());
  }
  o = {};
  o.blockCouplingBound = 0.5;
  QVERIFY_THROWS_EXCEPTION(MaxqError, o.validate());
  for (double ratio : {0.0, -1e-5, 1.5, static_cast<double>(NAN)}) {
    o = {};
    o.cancellationRatio = ratio;
    try {
      o.validate();
      QFAIL("expected MaxqError");
    } catch (const MaxqError& e) {
      MAXQ_VERIFY_NE(std::string(e.what()).find("FreqOptions.cancellationRatio"), std::string::npos,
                     e.what());
      MAXQ_VERIFY_NE(std::string(e.what()).find("must be in (0, 1]"), std::string::npos, e.what());
    }
  }
  QVERIFY_THROWS_EXCEPTION(MaxqError, freqResponse(staticGain(K), 1.0, 0.5, 10));
  QVERIFY_THROWS_EXCEPTION(MaxqError, freqResponse(staticGain(K), {1.0, NAN}));
  QVERIFY_THROWS_EXCEPTION(MaxqError, r.channel(2, 0));
  QVERIFY_THROWS_EXCEPTION(MaxqError, sisoChannel(staticGain(K), 0, 3));
}

void TestFrequencyResponse::matchesOctaveFreqrespOnSeededSystems() {
  const std::string dir = test::freshTempDir("analysis_freqresp");
  // Cases 2 and 3 have a defective double pole at 0: below ~1e-2 rad/s their response is so
  // ill-conditioned (relative error ~ eps ||A|| / w^2 for any method working on A) that Octave
  // itself is off by 2.7e-8 from a long-double solve at 1e-4 rad/s. They are compared with Octave
  // at 1e-9 from 1e-2 rad/s up, and with a long-double dense solve over the whole grid.
  std::vector<StateSpace> systems = {oracleModalSystem(100, 3, 3, 42),
                                     oracleModalSystem(30, 2, 4, 11), rigidFlexSystem(5, 3, 2),
                                     rigidFlexSystem(9, 1, 1)};
  const double wLowDefective = 1e-2;
  std::vector<double> w = logspace(-4, 2.5, 25000);
  std::vector<double> ws;  // every 50th point plus points next to the flex mode at 12 rad/s
  for (size_t k = 0; k < w.size(); k += 50) ws.push_back(w[k]);
  for (double x : {11.99, 11.9999, 12.0, 12.0002}) ws.push_back(x);
  Eigen::MatrixXd wm = Eigen::Map<Eigen::VectorXd>(ws.data(), ws.size());
  test::writeAsciiMatrix(dir + "/w.txt", wm);
  std::string script;
  for (size_t i = 0; i < systems.size(); ++i) {
    const std::string s = std::to_string(i);
    test::writeAsciiMatrix(dir + "/A" + s + ".txt", systems[i].A);
    test::writeAsciiMatrix(dir + "/B" + s + ".txt", systems[i].B);
    test::writeAsciiMatrix(dir + "/C" + s + ".txt", systems[i].C);
    test::writeAsciiMatrix(dir + "/D" + s + ".txt", systems[i].D);
    script += "sys = ss(load('A" + s + ".txt'), load('B" + s + ".txt'), load('C" + s +
              ".txt'), load('D" + s +
              ".txt')); H = freqresp(sys, w); [p, m, N] = size(H);\n"
              "Hr = reshape(real(H), p*m, N).'; Hi = reshape(imag(H), p*m, N).';\n"
              "save('-ascii', '-double', 'Hr" +
              s + ".txt', 'Hr'); save('-ascii', '-double', 'Hi" + s + ".txt', 'Hi');\n";
  }
  MAXQ_RUN_OCTAVE(octaveRun, "w = load('w.txt');\n" + script, dir);
  for (size_t i = 0; i < systems.size(); ++i) {
    const std::string s = std::to_string(i);
    Eigen::MatrixXd re = test::readAsciiMatrix(dir + "/Hr" + s + ".txt");
    Eigen::MatrixXd im = test::readAsciiMatrix(dir + "/Hi" + s + ".txt");
    MAXQ_VERIFY_EQ(re.rows(), static_cast<Eigen::Index>(ws.size()), "case " << i);
    for (FreqMethod m : kMethods) {
      for (bool bal : {true, false}) {
        FreqOptions o = opts(m, 0);
        o.balance = bal;
        auto r = freqResponse(systems[i], ws, o);
        if (i >= 2) {
          MAXQ_VERIFY_LE(normwiseErrorLongDouble(systems[i], r), 1e-6,
                         "case " << i << " method " << int(m));
          size_t k0 = 0;
          while (ws[k0] < wLowDefective) ++k0;
          r.w.erase(r.w.begin(), r.w.begin() + k0);
          r.values.erase(r.values.begin(), r.values.begin() + k0 * r.noutputs * r.ninputs);
          re = re.bottomRows(re.rows() - k0).eval();
          im = im.bottomRows(im.rows() - k0).eval();
        }
        double e = normwiseError(r, re, im);
        MAXQ_VERIFY_LE(e, 1e-9, "case " << i << " method " << int(m) << " balance " << bal);
        if (i >= 2) {
          re = test::readAsciiMatrix(dir + "/Hr" + s + ".txt");
          im = test::readAsciiMatrix(dir + "/Hi" + s + ".txt");
        }
        std::printf("case%s_method%d_bal%d error %.3e\n", s.c_str(), int(m), int(bal), e);
      }
    }
  }
}

// G = [s/(s^2+2s+2)^4, 10/(s+1)] (1 x 2): the first entry cancels in the modal sum over most of
// the grid, the second dominates ||G||. The entrywise test re-solves those points, the normwise
// one (used for singular values) does not need to, and the singular value still agrees with the
// Hessenberg engine's to 1e-12 relative (sigma = ||G||_2 here).
void TestFrequencyResponse::normwiseCancellationForSingularValues() {
  using namespace maxq::test;
  Poly den{1};
  for (int i = 0; i < 4; ++i) den = conv(den, {1, 2, 2});
  const StateSpace a = tfToSs({1, 0}, den), b = tfToSs({10}, {1, 1});
  StateSpace g;
  const int na = a.nstates(), nb = b.nstates();
  g.A = Eigen::MatrixXd::Zero(na + nb, na + nb);
  g.A.topLeftCorner(na, na) = a.A;
  g.A.bottomRightCorner(nb, nb) = b.A;
  g.B = Eigen::MatrixXd::Zero(na + nb, 2);
  g.B.block(0, 0, na, 1) = a.B;
  g.B.block(na, 1, nb, 1) = b.B;
  g.C.resize(1, na + nb);
  g.C << a.C, b.C;
  g.D = Eigen::MatrixXd::Zero(1, 2);
  const std::vector<double> w = logspace(-3, 3, 4000);
  FreqOptions entrywise, normwise, hess;
  normwise.normwiseCancellation = true;
  hess.method = FreqMethod::Hessenberg;
  const FrequencyResponse re = freqResponse(g, w, entrywise), rn = freqResponse(g, w, normwise);
  qInfo("points re-solved: entrywise %zu, normwise %zu of %zu", re.refinedPoints, rn.refinedPoints,
        w.size());
  MAXQ_VERIFY_GT(re.refinedPoints, w.size() / 4);
  MAXQ_VERIFY_EQ(rn.refinedPoints, 0u);
  const SigmaData sv = sigma(g, w), sh = sigma(freqResponse(g, w, hess));
  for (size_t k = 0; k < w.size(); ++k)
    MAXQ_VERIFY_LE(
        std::abs(sv.sv(0, static_cast<Eigen::Index>(k)) - sh.sv(0, static_cast<Eigen::Index>(k))),
        1e-12 * sh.sv(0, static_cast<Eigen::Index>(k)), "w = " << w[k]);
}

// poleTable on s^2 + 2 zeta wn s + wn^2 (wn = 3, zeta = 0.2) in companion form, beside a stable
// real pole at -0.5, an unstable one at +7 and an integrator: sorted by wn, the pair +j first.
void TestFrequencyResponse::poleTableFrequencyAndDamping() {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(5, 5);
  A(0, 1) = 1;
  A(1, 0) = -9;
  A(1, 1) = -2 * 0.2 * 3;
  A(2, 2) = 7;
  A(3, 3) = -0.5;
  A(4, 4) = 0;
  StateSpace s = makeStateSpace(A, Eigen::MatrixXd::Ones(5, 1), Eigen::MatrixXd::Ones(1, 5),
                                Eigen::MatrixXd::Zero(1, 1), "poles");
  const std::vector<PoleRow> t = poleTable(FrequencyEvaluator(s).poles());
  QCOMPARE(t.size(), size_t(5));
  QCOMPARE(t[0].wn, 0.0);
  QVERIFY(std::isnan(t[0].zeta));
  MAXQ_VERIFY_NEAR(t[1].wn, 0.5, 1e-14);
  MAXQ_VERIFY_NEAR(t[1].zeta, 1.0, 1e-14);
  for (int k : {2, 3}) {
    MAXQ_VERIFY_NEAR(t[static_cast<size_t>(k)].wn, 3.0, 1e-13);
    MAXQ_VERIFY_NEAR(t[static_cast<size_t>(k)].zeta, 0.2, 1e-13);
    MAXQ_VERIFY_NEAR(t[static_cast<size_t>(k)].pole.real(), -0.6, 1e-13);
  }
  MAXQ_VERIFY_NEAR(t[2].pole.imag(), 3.0 * std::sqrt(1 - 0.04), 1e-13);
  MAXQ_VERIFY_NEAR(t[3].pole.imag(), -3.0 * std::sqrt(1 - 0.04), 1e-13);
  MAXQ_VERIFY_NEAR(t[4].wn, 7.0, 1e-13);
  MAXQ_VERIFY_NEAR(t[4].zeta, -1.0, 1e-14);
}

QTEST_GUILESS_MAIN(TestFrequencyResponse)
// The one frequency grid: the Flixan example's logspace(-4, 2.5, 25000) by default, its
// frequencies exactly logspace's, and each rule quoted with its field and value.
void TestFrequencyResponse::frequencyGridIsLogspaceWithOneRuleSet() {
  const FrequencyGrid defaults;
  QVERIFY(defaults.frequencies() == logspace(-4.0, 2.5, 25000));
  QCOMPARE(defaults.wmax, std::pow(10.0, 2.5));
  defaults.validate();
  const FrequencyGrid g{0.1, 10.0, 3};
  const auto w = g.frequencies();
  MAXQ_VERIFY_EQ(w.size(), 3u);
  MAXQ_VERIFY_LT(std::abs(w[1] - 1.0), 1e-15);
  QCOMPARE(w.front(), 0.1);
  const auto problem = [](double wmin, double wmax, int points) {
    return validationProblem(FrequencyGrid{wmin, wmax, points});
  };
  QCOMPARE(problem(0, 1, 10), std::string("wmin = 0: must be > 0 rad/s and finite"));
  QCOMPARE(problem(std::nan(""), 1, 10), std::string("wmin = nan: must be > 0 rad/s and finite"));
  QCOMPARE(problem(1, 1, 10), std::string("wmax = 1: must be > wmin = 1 rad/s and finite"));
  QCOMPARE(problem(1, INFINITY, 10),
           std::string("wmax = inf: must be > wmin = 1 rad/s and finite"));
  QCOMPARE(problem(1, 2, 1),
           std::string("points = 1: must be between 2 and 10000000 (docs/limits.md)"));
  QCOMPARE(problem(1, 2, 10000001),
           std::string("points = 10000001: must be between 2 and 10000000 (docs/limits.md)"));
  try {
    FrequencyGrid{1, 2, 1}.validate();
    QFAIL("an invalid grid was accepted");
  } catch (const MaxqError& e) {
    QCOMPARE(
        e.message(),
        std::string("FrequencyGrid.points = 1: must be between 2 and 10000000 (docs/limits.md)"));
  }
}

#include "test_frequency_response.moc"
