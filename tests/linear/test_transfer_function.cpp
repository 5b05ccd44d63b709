#include "test_support.hpp"
#include "common/diagnostics.hpp"
#include "linear/transfer_function.hpp"

using namespace maxq;
using cd = std::complex<double>;

namespace {
const cd kPoints[] = {{0.0, 0.0}, {0.0, 0.3}, {0.0, 2.0}, {0.5, -1.5}, {-0.2, 7.0}};

void expectRealisationMatches(const TransferFunction& tf, int states, double tol = 1e-13) {
  StateSpace g = realize(tf, "G");
  MAXQ_VERIFY_EQ(g.nstates(), states);
  MAXQ_VERIFY_EQ(g.ninputs(), 1);
  MAXQ_VERIFY_EQ(g.noutputs(), 1);
  for (cd s : kPoints) {
    const cd want = tf.evaluate(s);
    const cd got = evaluate(g, s)(0, 0);
    MAXQ_VERIFY_LE(std::abs(got - want), tol * std::max(1.0, std::abs(want)), "at s = " << s);
  }
}
std::string errorText(const TransferFunction& tf, const std::string& name) {
  try {
    realize(tf, name);
  } catch (const MaxqError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

class TestTransferFunction : public QObject {
  Q_OBJECT
 private slots:
  void strictlyProperSecondOrder();
  void biproperAndNormalised();
  void leadingZerosAndPureGain();
  void integratorAndDegrees();
  void errorsNameTheFunctionAndDegrees();
};

void TestTransferFunction::strictlyProperSecondOrder() {
  expectRealisationMatches({{1.0, 2.0}, {1.0, 3.0, 5.0}}, 2);
  StateSpace g = realize({{1.0, 2.0}, {1.0, 3.0, 5.0}}, "MQHP");
  // Controllable canonical form.
  MAXQ_VERIFY_DOUBLE_EQ(g.A(0, 0), -3.0);
  MAXQ_VERIFY_DOUBLE_EQ(g.A(0, 1), -5.0);
  MAXQ_VERIFY_DOUBLE_EQ(g.A(1, 0), 1.0);
  MAXQ_VERIFY_DOUBLE_EQ(g.A(1, 1), 0.0);
  MAXQ_VERIFY_DOUBLE_EQ(g.B(0, 0), 1.0);
  MAXQ_VERIFY_DOUBLE_EQ(g.C(0, 0), 1.0);
  MAXQ_VERIFY_DOUBLE_EQ(g.C(0, 1), 2.0);
  MAXQ_VERIFY_DOUBLE_EQ(g.D(0, 0), 0.0);
  MAXQ_VERIFY_EQ(g.states[1].name, "MQHP.x2");
  MAXQ_VERIFY_EQ(g.inputs[0].name, "MQHP.u");
  MAXQ_VERIFY_EQ(g.outputs[0].name, "MQHP.y");
  MAXQ_VERIFY_EQ(g.title, "MQHP");
}

void TestTransferFunction::biproperAndNormalised() {
  // (3 s^2 + 1) / (2 s^2 + 4 s + 8): D = 1.5
  TransferFunction tf{{3.0, 0.0, 1.0}, {2.0, 4.0, 8.0}};
  expectRealisationMatches(tf, 2);
  MAXQ_VERIFY_DOUBLE_EQ(realize(tf).D(0, 0), 1.5);
  // Fifth order with widely spread coefficients.
  expectRealisationMatches({{0.5, -1.0, 2.0, 0.0, 4.0, 1.0}, {1.0, 6.0, 15.0, 20.0, 15.0, 6.0}}, 5,
                           1e-12);
}

void TestTransferFunction::leadingZerosAndPureGain() {
  expectRealisationMatches({{0.0, 0.0, 1.0, 2.0}, {0.0, 1.0, 3.0, 5.0}}, 2);
  StateSpace k = realize({{2.0}, {4.0}}, "K");
  MAXQ_VERIFY_EQ(k.nstates(), 0);
  MAXQ_VERIFY_DOUBLE_EQ(k.D(0, 0), 0.5);
  StateSpace z = realize({{0.0}, {0.0, 1.0, 1.0}}, "zero");  // numerator identically zero, 1/(s+1)
  MAXQ_VERIFY_EQ(z.nstates(), 1);
  QVERIFY(z.C.isZero(0));
  QVERIFY(realize({{}, {1.0}}).D.isZero(0));
}

void TestTransferFunction::integratorAndDegrees() {
  TransferFunction integ{{1.0}, {1.0, 0.0}};
  MAXQ_VERIFY_EQ(integ.numDegree(), 0);
  MAXQ_VERIFY_EQ(integ.denDegree(), 1);
  QVERIFY(integ.proper());
  StateSpace g = realize(integ, "Integrator");
  MAXQ_VERIFY_DOUBLE_EQ(g.A(0, 0), 0.0);
  MAXQ_VERIFY_LE(std::abs(evaluate(g, cd(0, 2))(0, 0) - 1.0 / cd(0, 2)), 1e-15);
}

void TestTransferFunction::errorsNameTheFunctionAndDegrees() {
  MAXQ_VERIFY_EQ(
      errorText({{1.0, 0.0, 0.0}, {1.0, 1.0}}, "MRO"),
      "error: transfer function 'MRO' is improper: numerator degree 2 > denominator degree 1 "
      "(numerator [1 0 0], denominator [1 1])");
  MAXQ_VERIFY_EQ(errorText({{1.0}, {0.0, 0.0}}, "bad"),
                 "error: transfer function 'bad': the denominator [0 0] is zero");
  QVERIFY(!((TransferFunction{{1.0, 0.0}, {0.0, 2.0}}).proper()));
  // realizationProblem: the same messages without throwing, "" when realisable.
  MAXQ_VERIFY_EQ(realizationProblem({{1.0, 0.0, 0.0}, {1.0, 1.0}}, "MRO"),
                 "transfer function 'MRO' is improper: numerator degree 2 > denominator degree 1 "
                 "(numerator [1 0 0], denominator [1 1])");
  MAXQ_VERIFY_EQ(realizationProblem({{1.0}, {0.0, 0.0}}, "bad"),
                 "transfer function 'bad': the denominator [0 0] is zero");
  MAXQ_VERIFY_EQ(realizationProblem({{1.0, 0.0}, {0.0, 1.0, 2.0}}, "ok"),
                 "");  // leading zeros ignored
  MAXQ_VERIFY_EQ(realizationProblem({{}, {1.0}}), "");
}

QTEST_GUILESS_MAIN(TestTransferFunction)
#include "test_transfer_function.moc"
