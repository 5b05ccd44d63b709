// Margins against answers derived independently of the frequency-response engine: for a loop
// L = N(s)/D(s) the gain crossings are the positive roots x = w^2 of |N(jw)|^2 - |D(jw)|^2 and the
// phase crossings those of Im(N(jw) conj D(jw)) / w (with Re(N conj D) < 0), both polynomials in
// x, solved by a companion eigenvalue step and polished by Newton in long double. The margins
// are then evaluated on the polynomials: GM = -20 log10 |N/D|, PM = 180 + arg(N/D). Headline
// cases are also checked against their closed forms (phase crossing of 1000/(s^3+25s^2+100s) at
// w = 10 with L = -0.4, ...). Every margin must agree to 1e-6 and no entry may be missing or extra.
// Bad input: imaginary-axis poles, all-zero and NaN loops.
#include <QtTest/QtTest>

#include <cmath>
#include <complex>

#include "analysis/margins.hpp"
#include "common/diagnostics.hpp"
#include "test_support.hpp"
#include "tf_helpers.hpp"

using namespace maxq;
using namespace maxq::test;

namespace {

using ld = long double;
using cld = std::complex<long double>;
constexpr ld kPiL = 3.141592653589793238462643383279502884L;

// p(s) at s = jw, long double.
cld polyAtJw(const Poly& p, ld w) {
  cld v = 0.0L;
  const cld s(0.0L, w);
  for (double c : p) v = v * s + static_cast<ld>(c);
  return v;
}

// Ascending-coefficient polynomials in x = w^2.
using PolyX = std::vector<ld>;
PolyX addX(const PolyX& a, const PolyX& b, ld sb = 1.0L) {
  PolyX c(std::max(a.size(), b.size()), 0.0L);
  for (size_t i = 0; i < a.size(); ++i) c[i] += a[i];
  for (size_t i = 0; i < b.size(); ++i) c[i] += sb * b[i];
  return c;
}
PolyX mulX(const PolyX& a, const PolyX& b) {
  if (a.empty() || b.empty()) return {};
  PolyX c(a.size() + b.size() - 1, 0.0L);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}
PolyX shiftX(const PolyX& a) {  // x * a(x)
  PolyX c(a.size() + 1, 0.0L);
  for (size_t i = 0; i < a.size(); ++i) c[i + 1] = a[i];
  return c;
}
// p(jw) = R(x) + j w I(x), x = w^2 (p in descending powers of s).
void splitJw(const Poly& p, PolyX& R, PolyX& I) {
  const int deg = static_cast<int>(p.size()) - 1;
  R.assign(deg / 2 + 1, 0.0L);
  I.assign(deg / 2 + 1, 0.0L);
  for (int k = 0; k <= deg; ++k) {
    const ld c = p[static_cast<size_t>(deg - k)];
    const int q = k / 2;
    const ld sign =
        (q % 2 == 0) ? 1.0L : -1.0L;  // j^k = (-1)^(k/2) (k even), j (-1)^((k-1)/2) (odd)
    if (k % 2 == 0)
      R[static_cast<size_t>(q)] += sign * c;
    else
      I[static_cast<size_t>(q)] += sign * c;
  }
}
ld evalX(const PolyX& p, ld x) {
  ld v = 0.0L;
  for (size_t i = p.size(); i-- > 0;) v = v * x + p[i];
  return v;
}
// Positive real roots of p (ascending), polished by Newton in long double.
std::vector<ld> positiveRoots(PolyX p) {
  while (!p.empty() && p.back() == 0.0L) p.pop_back();
  std::vector<ld> roots;
  size_t low = 0;
  while (low < p.size() && p[low] == 0.0L) ++low;  // roots at x = 0 are not crossings
  p.erase(p.begin(), p.begin() + static_cast<long>(low));
  const int deg = static_cast<int>(p.size()) - 1;
  if (deg < 1) return roots;
  Eigen::MatrixXd comp = Eigen::MatrixXd::Zero(deg, deg);
  for (int j = 0; j < deg; ++j)
    comp(0, j) = -static_cast<double>(p[static_cast<size_t>(deg - 1 - j)] / p.back());
  for (int i = 1; i < deg; ++i) comp(i, i - 1) = 1.0;
  const Eigen::VectorXcd ev = comp.eigenvalues();
  PolyX dp(p.size() - 1);
  for (size_t i = 1; i < p.size(); ++i) dp[i - 1] = static_cast<ld>(i) * p[i];
  for (Eigen::Index k = 0; k < ev.size(); ++k) {
    if (std::abs(ev(k).imag()) > 1e-6 * std::max(1.0, std::abs(ev(k))) || !(ev(k).real() > 0.0))
      continue;
    ld x = ev(k).real();
    for (int it = 0; it < 50; ++it) {
      const ld f = evalX(p, x), d = evalX(dp, x);
      if (d == 0.0L) break;
      const ld nx = x - f / d;
      if (std::abs(nx - x) <= 1e-19L * std::abs(x)) {
        x = nx;
        break;
      }
      x = nx;
    }
    bool dup = false;
    for (ld r : roots) dup = dup || std::abs(r - x) <= 1e-12L * x;
    if (!dup && x > 0.0L) roots.push_back(x);
  }
  std::sort(roots.begin(), roots.end());
  return roots;
}

struct Expected {
  std::vector<std::pair<double, double>> gm;  // (w, dB), increasing w (w = 0 first when present)
  std::vector<std::pair<double, double>> pm;  // (w, deg)
};

Expected derivedMargins(const Poly& num, const Poly& den) {
  PolyX Nr, Ni, Dr, Di;
  splitJw(num, Nr, Ni);
  splitJw(den, Dr, Di);
  // |N|^2 - |D|^2 = Nr^2 + x Ni^2 - Dr^2 - x Di^2
  const PolyX gainPoly = addX(addX(mulX(Nr, Nr), shiftX(mulX(Ni, Ni))),
                              addX(mulX(Dr, Dr), shiftX(mulX(Di, Di))), -1.0L);
  // Im(N conj D) / w = Ni Dr - Nr Di
  const PolyX phasePoly = addX(mulX(Ni, Dr), mulX(Nr, Di), -1.0L);
  Expected e;
  auto L = [&](ld w) { return polyAtJw(num, w) / polyAtJw(den, w); };
  // w = 0: L(0) = n0/d0 when d0 != 0, real negative => DC phase crossing
  const ld n0 = num.back(), d0 = den.back();
  if (d0 != 0.0L && n0 / d0 < 0.0L)
    e.gm.push_back({0.0, static_cast<double>(-20.0L * std::log10(std::abs(n0 / d0)))});
  for (ld x : positiveRoots(phasePoly)) {
    const ld w = std::sqrt(x);
    if (std::abs(polyAtJw(den, w)) <= 1e-12L * (1.0L + std::abs(polyAtJw(num, w))))
      continue;  // a pole on the axis
    const cld l = L(w);
    if (l.real() < 0.0L)
      e.gm.push_back(
          {static_cast<double>(w), static_cast<double>(-20.0L * std::log10(std::abs(l)))});
  }
  for (ld x : positiveRoots(gainPoly)) {
    const ld w = std::sqrt(x);
    ld pm = 180.0L + std::arg(L(w)) * 180.0L / kPiL;
    while (pm > 180.0L) pm -= 360.0L;
    while (pm <= -180.0L) pm += 360.0L;
    e.pm.push_back({static_cast<double>(w), static_cast<double>(pm)});
  }
  return e;
}

double db(double x) { return 20.0 * std::log10(x); }

// Compares a report with the expected crossings: same counts, each entry to 1e-6.
QString compare(const MarginReport& r, const Expected& e) {
  QString out;
  if (r.gainMargins.size() != e.gm.size())
    out += QString("gain margins: %1 reported, %2 expected; ")
               .arg(r.gainMargins.size())
               .arg(e.gm.size());
  if (r.phaseMargins.size() != e.pm.size())
    out += QString("phase margins: %1 reported, %2 expected; ")
               .arg(r.phaseMargins.size())
               .arg(e.pm.size());
  for (size_t k = 0; k < std::min(r.gainMargins.size(), e.gm.size()); ++k) {
    const auto& g = r.gainMargins[k];
    if (std::abs(g.w - e.gm[k].first) > 1e-6 * std::max(1.0, e.gm[k].first) ||
        std::abs(g.db - e.gm[k].second) > 1e-6)
      out += QString("GM %1: %2 dB @ %3, expected %4 dB @ %5; ")
                 .arg(k)
                 .arg(g.db, 0, 'g', 12)
                 .arg(g.w, 0, 'g', 12)
                 .arg(e.gm[k].second, 0, 'g', 12)
                 .arg(e.gm[k].first, 0, 'g', 12);
  }
  for (size_t k = 0; k < std::min(r.phaseMargins.size(), e.pm.size()); ++k) {
    const auto& p = r.phaseMargins[k];
    if (std::abs(p.w - e.pm[k].first) > 1e-6 * std::max(1.0, e.pm[k].first) ||
        std::abs(p.deg - e.pm[k].second) > 1e-6)
      out += QString("PM %1: %2 deg @ %3, expected %4 deg @ %5; ")
                 .arg(k)
                 .arg(p.deg, 0, 'g', 12)
                 .arg(p.w, 0, 'g', 12)
                 .arg(e.pm[k].second, 0, 'g', 12)
                 .arg(e.pm[k].first, 0, 'g', 12);
  }
  return out;
}

// Orthogonal mixing x -> Q x (a dense realization of the same loop; A no longer has zero columns).
StateSpace mixed(const StateSpace& s, unsigned seed) {
  const int n = s.nstates();
  Eigen::MatrixXd M(n, n);
  unsigned st = seed;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      st = st * 1103515245u + 12345u;
      M(i, j) = static_cast<double>((st >> 8) % 2001) / 1000.0 - 1.0;
    }
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(M);
  const Eigen::MatrixXd Q = qr.householderQ();
  return makeStateSpace(Q * s.A * Q.transpose(), Q * s.B, s.C * Q.transpose(), s.D);
}

}  // namespace

Q_DECLARE_METATYPE(maxq::test::Poly)

class TestMarginsExact : public QObject {
  Q_OBJECT
 private slots:
  void exactMargins_data() {
    QTest::addColumn<Poly>("num");
    QTest::addColumn<Poly>("den");
    QTest::addColumn<bool>("dcInfinite");
    // type 0
    QTest::newRow("type0 25/(s^3+10s^2+10s+10)") << Poly{25} << Poly{1, 10, 10, 10} << false;
    QTest::newRow("type0 100/(s+1)(s+2)(s+3) unstable cl")
        << Poly{100} << Poly{1, 6, 11, 6} << false;
    // type 1 (python-control / Octave cases)
    QTest::newRow("type1 1000/(s^3+25s^2+100s)") << Poly{1000} << Poly{1, 25, 100, 0} << true;
    QTest::newRow("type1 200/(s^3+21s^2+20s)") << Poly{200} << Poly{1, 21, 20, 0} << true;
    QTest::newRow("type1 10/(s^3+2s^2+10s) (Octave notes)")
        << Poly{10} << Poly{1, 2, 10, 0} << true;
    // type 2: 10(s+1)/(s^2 (s+10)): phase above -180, one gain crossing
    QTest::newRow("type2 10(s+1)/(s^2(s+10))") << Poly{10, 10} << conv({1, 0, 0}, {1, 10}) << true;
    QTest::newRow("type2 lead 100(s+1)(s+0.5)/(s^2(s+10)(s+20))")
        << conv({100, 100}, {1, 0.5}) << conv(conv({1, 0, 0}, {1, 10}), {1, 20}) << true;
    // type 3: (s+0.1)^2/(s^3 (s+1))
    QTest::newRow("type3 (s+0.1)^2/(s^3(s+1))")
        << conv({1, 0.1}, {1, 0.1}) << conv({1, 0, 0, 0}, {1, 1}) << true;
    // |L(0)| = 1
    QTest::newRow("|L0|=1 1/(s+1)") << Poly{1} << Poly{1, 1} << false;
    QTest::newRow("|L0|=1 1/(s+1)^3") << Poly{1} << conv(conv({1, 1}, {1, 1}), {1, 1}) << false;
    // open-loop unstable
    QTest::newRow("unstable 2/(s-1)") << Poly{2} << Poly{1, -1} << false;
    QTest::newRow("unstable aero rigid body")
        << Poly{2000, 4000} << conv(conv({1, 0, -4}, {1, 28, 400}), {0.01, 1}) << false;
    // several crossings, lightly damped: 0.2 / (s (s^2 + 0.02 s + 1)): 3 gain crossings
    QTest::newRow("lightly damped 0.2/(s(s^2+0.02s+1))")
        << Poly{0.2} << Poly{1, 0.02, 1, 0} << true;
    // lightly damped, type 0: 2 (s^2+0.1s+4)/((s+1)(s^2+0.04s+1)(s+3))
    QTest::newRow("lightly damped type0")
        << Poly{6, 0.6, 24} << conv(conv({1, 1}, {1, 0.04, 1}), {1, 3}) << false;
  }

  void exactMargins() {
    QFETCH(Poly, num);
    QFETCH(Poly, den);
    QFETCH(bool, dcInfinite);
    // closed-loop stability from the roots of den + num (unity negative feedback)
    Poly cl = den;
    for (size_t i = 0; i < num.size(); ++i) cl[cl.size() - num.size() + i] += num[i];
    const int nc = static_cast<int>(cl.size()) - 1;
    Eigen::MatrixXd comp = Eigen::MatrixXd::Zero(nc, nc);
    for (int j = 0; j < nc; ++j) comp(0, j) = -cl[static_cast<size_t>(j + 1)] / cl[0];
    for (int i = 1; i < nc; ++i) comp(i, i - 1) = 1.0;
    const bool stable = comp.eigenvalues().real().maxCoeff() < 0.0;
    const Expected e = derivedMargins(num, den);
    for (int variant = 0; variant < 2; ++variant) {
      const StateSpace L = variant == 0 ? tfToSs(num, den) : mixed(tfToSs(num, den), 7u);
      const MarginReport r = margins(L);
      const QString what =
          variant == 0 ? "companion realization: " : "orthogonally mixed realization: ";
      QVERIFY2(r.dc.infinite == dcInfinite,
               qPrintable(what + "dc rule: " + QString::fromStdString(r.dc.rule)));
      const QString diff = compare(r, e);
      QVERIFY2(diff.isEmpty(), qPrintable(what + diff));
      QCOMPARE(r.stable, stable);
      for (const GainMargin& g : r.gainMargins)
        QVERIFY2(!(dcInfinite && g.w == 0.0), "a w = 0 entry on a free integrator");
    }
  }

  // The closed forms of the headline cases.
  void closedForms() {
    {  // 1000/(s(s+5)(s+20)): Im den(j w) = 100 w - w^3 = 0 at w = 10, L(j10) = 1000 / (-2500)
      const MarginReport r = margins(tfToSs({1000}, {1, 25, 100, 0}));
      QCOMPARE(r.gainMargins.size(), size_t(1));
      MAXQ_VERIFY_NEAR(r.gainMargins[0].w, 10.0, 1e-9);
      MAXQ_VERIFY_NEAR(r.gainMargins[0].db, db(2.5), 1e-9);  // 7.9588 dB
      QVERIFY(r.dc.infinite);
      QVERIFY(!r.lowerGm().has_value());
    }
    {  // 200/(s(s+1)(s+20)): w = sqrt(20), L = 200 / (-420)
      const MarginReport r = margins(tfToSs({200}, {1, 21, 20, 0}));
      QCOMPARE(r.gainMargins.size(), size_t(1));
      MAXQ_VERIFY_NEAR(r.gainMargins[0].w, std::sqrt(20.0), 1e-9);
      MAXQ_VERIFY_NEAR(r.gainMargins[0].db, db(2.1), 1e-9);
    }
    {  // 1/(s+1)^3: phase -180 at w = tan 60 = sqrt 3, |L| = 1/8; no gain crossing (|L(0)| = 1)
      const MarginReport r = margins(tfToSs({1}, {1, 3, 3, 1}));
      QCOMPARE(r.phaseMargins.size(), size_t(0));
      QCOMPARE(r.delayMargins.size(), size_t(0));
      QCOMPARE(r.gainMargins.size(), size_t(1));
      MAXQ_VERIFY_NEAR(r.gainMargins[0].w, std::sqrt(3.0), 1e-9);
      MAXQ_VERIFY_NEAR(r.gainMargins[0].db, db(8.0), 1e-9);
    }
    {  // 1/(s+1): no crossing at all
      const MarginReport r = margins(tfToSs({1}, {1, 1}));
      QVERIFY(r.gainMargins.empty() && r.phaseMargins.empty() && r.delayMargins.empty());
      QVERIFY(!r.gm && !r.pm);
    }
    {  // 2/(s-1): L(0) = -2 (lower GM -6.02 dB at 0); |L| = 1 at w = sqrt 3 with arg -120: PM 60
      const MarginReport r = margins(tfToSs({2}, {1, -1}));
      QCOMPARE(r.gainMargins.size(), size_t(1));
      MAXQ_VERIFY_NEAR(r.gainMargins[0].w, 0.0, 0.0);
      MAXQ_VERIFY_NEAR(r.gainMargins[0].db, -db(2.0), 1e-12);
      QCOMPARE(r.phaseMargins.size(), size_t(1));
      MAXQ_VERIFY_NEAR(r.phaseMargins[0].w, std::sqrt(3.0), 1e-9);
      MAXQ_VERIFY_NEAR(r.phaseMargins[0].deg, 60.0, 1e-8);
      QVERIFY(r.stable);
    }
    {  // 0.2/(s(s^2+0.02s+1)): phase crossing at w = 1 exactly, L(j1) = 0.2/(-0.02) = -10
      const MarginReport r = margins(tfToSs({0.2}, {1, 0.02, 1, 0}));
      QCOMPARE(r.gainMargins.size(), size_t(1));
      MAXQ_VERIFY_NEAR(r.gainMargins[0].w, 1.0, 1e-9);
      MAXQ_VERIFY_NEAR(r.gainMargins[0].db, -db(10.0), 1e-7);
      QCOMPARE(r.phaseMargins.size(), size_t(3));
    }
  }

  // The structural L(0) rule on its own.
  void zeroFrequencyRule() {
    const ZeroFrequencyValue a = zeroFrequencyValue(tfToSs({25}, {1, 10, 10, 10}));
    QVERIFY(!a.infinite);
    MAXQ_VERIFY_NEAR(a.value.real(), 2.5, 1e-14);
    const ZeroFrequencyValue b =
        zeroFrequencyValue(tfToSs(conv({1, 0.1}, {1, 0.1}), conv({1, 0, 0, 0}, {1, 1})));
    QVERIFY2(b.infinite, b.rule.c_str());
    QCOMPARE(b.nullity, 1);
    // An integrator L does not see (uncontrollable) next to a finite loop: L(0) stays finite.
    StateSpace c =
        makeStateSpace((Eigen::MatrixXd(2, 2) << -2, 0, 0, 0).finished(),
                       (Eigen::MatrixXd(2, 1) << 1, 0).finished(),
                       (Eigen::MatrixXd(1, 2) << 3, 1).finished(), Eigen::MatrixXd::Zero(1, 1));
    const ZeroFrequencyValue z = zeroFrequencyValue(c);
    QVERIFY2(!z.infinite, z.rule.c_str());
    MAXQ_VERIFY_NEAR(z.value.real(), 1.5, 1e-6);
    const MarginReport r = margins(c);  // 3/(s+2): L(0) = 1.5, one gain crossing at sqrt(5)
    QCOMPARE(r.gainMargins.size(), size_t(0));
    QCOMPARE(r.phaseMargins.size(), size_t(1));
    MAXQ_VERIFY_NEAR(r.phaseMargins[0].w, std::sqrt(5.0), 1e-9);
  }

  // Poles on the imaginary axis away from the origin: (s+1)/(s^2+4). No phase crossing through
  // the pole at w = 2; the two gain crossings (x^2 - 9x + 15 = 0) are reported; a note names it.
  void imaginaryAxisPoles() {
    const Poly num{1, 1}, den{1, 0, 4};
    const MarginReport r = margins(tfToSs(num, den));
    const Expected e = derivedMargins(num, den);
    QCOMPARE(e.gm.size(), size_t(0));
    QCOMPARE(e.pm.size(), size_t(2));
    MAXQ_VERIFY_NEAR(e.pm[0].first, std::sqrt((9.0 - std::sqrt(21.0)) / 2.0), 1e-12);
    const QString diff = compare(r, e);
    QVERIFY2(diff.isEmpty(), qPrintable(diff));
    bool noted = false;
    for (const auto& n : r.notes)
      noted = noted || n.find("imaginary axis at w = 2") != std::string::npos;
    QVERIFY(noted);
  }

  void allZeroLoop() {
    const StateSpace z = makeStateSpace(Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(2, 1),
                                        Eigen::MatrixXd::Zero(1, 2), Eigen::MatrixXd::Zero(1, 1));
    const MarginReport r = margins(z);
    QVERIFY(r.gainMargins.empty() && r.phaseMargins.empty() && r.delayMargins.empty());
    QVERIFY(!r.gm && !r.pm);
    QVERIFY(!r.dc.infinite);
    QCOMPARE(r.notes.size(), size_t(1));
    QVERIFY2(r.notes[0].find("L = 0 at every frequency") != std::string::npos, r.notes[0].c_str());
    const MarginReport s = margins(staticGain(Eigen::MatrixXd::Zero(1, 1)));
    QVERIFY(s.gainMargins.empty() && s.phaseMargins.empty());
  }

  void nanLoop() {
    StateSpace L = tfToSs({1}, {1, 2, 1});
    L.A(0, 1) = std::nan("");
    QString message;
    try {
      margins(L);
    } catch (const MaxqError& e) {
      message = e.what();
    }
    QVERIFY2(message.contains("non-finite entry"), qPrintable(message));
    L = tfToSs({1}, {1, 2, 1});
    L.D(0, 0) = INFINITY;
    message.clear();
    try {
      margins(L);
    } catch (const MaxqError& e) {
      message = e.what();
    }
    QVERIFY2(message.contains("non-finite entry"), qPrintable(message));
  }
};

QTEST_GUILESS_MAIN(TestMarginsExact)
#include "test_margins_exact.moc"
