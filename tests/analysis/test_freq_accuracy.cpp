// Frequency responses entry by entry at low magnitude: the default engine (Schur modal sum with
// the cancelling points re-solved by the Hessenberg engine) against a long-double dense solve
// (partial-pivoting LU of (jw I - A) in std::complex<long double>) of the same matrices, on
// 25,000 log points. Every point must agree to 1e-9 relative to |G| at that point (not to the
// largest gain).
//
// Systems: s/(s^2+2s+2)^4 down to about -420 dB, the triple integrator 1/s^3 and
// 1e4 (s + 1)/(s^2 (s + 100)^2) (a type-2 loop with a large dynamic range).
#include <QtTest/QtTest>

#include <cmath>
#include <complex>

#include "analysis/frequency_response.hpp"
#include "test_support.hpp"
#include "long_double_response.hpp"
#include "tf_helpers.hpp"

using namespace maxq;
using namespace maxq::test;

namespace {

using cld = std::complex<long double>;

Poly power(const Poly& p, int k) {
  Poly r{1.0};
  for (int i = 0; i < k; ++i) r = conv(r, p);
  return r;
}

}  // namespace

Q_DECLARE_METATYPE(maxq::StateSpace)

class TestFreqAccuracy : public QObject {
  Q_OBJECT
 private slots:
  void lowMagnitude_data() {
    QTest::addColumn<StateSpace>("sys");
    QTest::addColumn<double>("decadeLo");
    QTest::addColumn<double>("decadeHi");
    QTest::newRow("s/(s^2+2s+2)^4") << tfToSs({1, 0}, power({1, 2, 2}, 4)) << -6.0 << 3.5;
    QTest::newRow("1/s^3") << tfToSs({1}, {1, 0, 0, 0}) << -4.0 << 3.0;
    QTest::newRow("1e4(s+1)/(s^2(s+100)^2)")
        << tfToSs({1e4, 1e4}, conv({1, 0, 0}, power({1, 100}, 2))) << -4.0 << 4.0;
  }

  void lowMagnitude() {
    QFETCH(StateSpace, sys);
    QFETCH(double, decadeLo);
    QFETCH(double, decadeHi);
    const std::vector<double> w = logspace(decadeLo, decadeHi, 25000);
    const FrequencyResponse r = freqResponse(sys, w);
    FreqOptions raw;
    raw.refineCancellation = false;
    const FrequencyResponse r0 = freqResponse(sys, w, raw);
    double worst = 0.0, worstRaw = 0.0, wWorst = 0.0, minDb = 1e300;
    for (size_t k = 0; k < w.size(); ++k) {
      const cld ref = longDoubleResponse(sys, w[k]);
      const long double a = std::abs(ref);
      const std::complex<double> g = r.value(k, 0, 0), g0 = r0.value(k, 0, 0);
      const double e = static_cast<double>(std::abs(cld(g.real(), g.imag()) - ref) / a);
      const double e0 = static_cast<double>(std::abs(cld(g0.real(), g0.imag()) - ref) / a);
      if (e > worst) {
        worst = e;
        wWorst = w[k];
      }
      worstRaw = std::max(worstRaw, e0);
      minDb = std::min(minDb, 20.0 * std::log10(static_cast<double>(a)));
    }
    qInfo(
        "%s: min %.1f dB; worst relative error %.3g at w = %.4g (raw modal sum %.3g); %zu of %zu points refined",
        QTest::currentDataTag(), minDb, worst, wWorst, worstRaw, r.refinedPoints, w.size());
    QVERIFY2(worst <= 1e-9,
             qPrintable(QString("relative error %1 at w = %2").arg(worst).arg(wWorst)));
  }
};

QTEST_GUILESS_MAIN(TestFreqAccuracy)
#include "test_freq_accuracy.moc"
