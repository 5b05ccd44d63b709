// The comparison helpers every QtTest program relies on: a mismatch names the worst entry, its
// index, both values and the tolerance; agreement within tolerance gives no message; NaN fails.
#include "test_support.hpp"

class TestSupportSelftest : public QObject {
  Q_OBJECT
 private slots:
  void matrixMismatchNamesTheWorstEntry();
  void matrixMismatchNamesSizes();
  void scalarMismatchFailsOnNaN();
  void nearMacrosPassWithinTolerance();
  void showFormatsValuesForMessages();
  void comparisonsAreExactAndMixIntegerSignedness();
  void ulpMismatchAllowsFourUlps();
  void traceAndMessageNameTheCase();
  void comparisonMacroFailsOnMismatch();
  void nearMacroFailsOutsideTolerance();
  void readCsvReportsBadNumbers();
};

void TestSupportSelftest::matrixMismatchNamesTheWorstEntry() {
  Eigen::MatrixXd ref = Eigen::MatrixXd::Zero(3, 4);
  Eigen::MatrixXd a = ref;
  a(0, 1) = 1e-12;
  a(2, 3) = 0.25;
  auto msg = maxq::test::matrixMismatch(a, ref, 1e-9);
  QVERIFY(msg.has_value());
  QVERIFY2(msg->find("worst (2,3)") != std::string::npos, msg->c_str());
  QVERIFY2(msg->find("0.25") != std::string::npos, msg->c_str());
  QVERIFY2(msg->find("1.0000000000000001e-09") != std::string::npos ||
               msg->find("1e-09") != std::string::npos,
           msg->c_str());
  QVERIFY(!maxq::test::matrixMismatch(a, ref, 0.3).has_value());
}

void TestSupportSelftest::matrixMismatchNamesSizes() {
  auto msg =
      maxq::test::matrixMismatch(Eigen::MatrixXd::Zero(2, 3), Eigen::MatrixXd::Zero(3, 2), 1.0);
  QVERIFY(msg.has_value());
  QCOMPARE(QString::fromStdString(*msg), QString("size 2x3, expected 3x2"));
}

void TestSupportSelftest::scalarMismatchFailsOnNaN() {
  QVERIFY(maxq::test::scalarMismatch(std::nan(""), 0.0, 1e300).has_value());
  QVERIFY(!maxq::test::scalarMismatch(1.0 + 1e-10, 1.0, 1e-9).has_value());
  QVERIFY(maxq::test::scalarMismatch(1.0 + 1e-8, 1.0, 1e-9).has_value());
}

void TestSupportSelftest::nearMacrosPassWithinTolerance() {
  MAXQ_VERIFY_NEAR(0.1 + 0.2, 0.3, 1e-15);
  MAXQ_VERIFY_REL_NEAR(1e6 + 1e-4, 1e6, 1e-9);
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(3, 3);
  MAXQ_VERIFY_MATRIX_NEAR(m * 1.0000000001, m, 1e-9);
  QVERIFY(maxq::test::relativeError(m, m) == 0.0);
}

void TestSupportSelftest::showFormatsValuesForMessages() {
  using maxq::test::show;
  QCOMPARE(QString::fromStdString(show(std::string("ab"))), QString("\"ab\""));
  QCOMPARE(QString::fromStdString(show("ab")), QString("\"ab\""));
  QCOMPARE(QString::fromStdString(show(std::vector<int>{1, 2})), QString("[1, 2]"));
  QCOMPARE(QString::fromStdString(show(std::vector<std::string>{"a"})), QString("[\"a\"]"));
  QCOMPARE(QString::fromStdString(show(0.1)), QString("0.10000000000000001"));
  QCOMPARE(QString::fromStdString(show(nullptr)), QString("nullptr"));
  QCOMPARE(QString::fromStdString(show(true)), QString("true"));
  const std::string msg = maxq::test::comparisonFailure("a", "==", "b", "1", "2");
  QVERIFY2(msg.find("'a == b' failed") != std::string::npos, msg.c_str());
  QVERIFY2(msg.find("left:  1") != std::string::npos && msg.find("right: 2") != std::string::npos,
           msg.c_str());
}

void TestSupportSelftest::comparisonsAreExactAndMixIntegerSignedness() {
  using maxq::test::holds;
  using maxq::test::Op;
  QVERIFY(!(holds<Op::Eq>(0.1 + 0.2, 0.3)));  // exact, unlike QCOMPARE's fuzzy doubles
  QVERIFY((holds<Op::Lt>(-1, 1u)));           // by value, not by unsigned conversion
  QVERIFY((holds<Op::Eq>(std::size_t{3}, 3)));
  QVERIFY((holds<Op::Ne>(std::string("a"), "b")));
  MAXQ_VERIFY_EQ(std::size_t{2}, 2);
  MAXQ_VERIFY_GE(5, 5u);
}

void TestSupportSelftest::ulpMismatchAllowsFourUlps() {
  const double x = 1.0;
  QVERIFY(!maxq::test::ulpMismatch(x, std::nextafter(std::nextafter(x, 2.0), 2.0)).has_value());
  QVERIFY(maxq::test::ulpMismatch(x, x + 1e-12).has_value());
  QVERIFY(!maxq::test::ulpMismatch(0.0, -0.0).has_value());
  QVERIFY(maxq::test::ulpMismatch(std::nan(""), std::nan("")).has_value());
}

void TestSupportSelftest::traceAndMessageNameTheCase() {
  QCOMPARE(QString::fromStdString(maxq::test::traceContext()), QString());
  {
    MAXQ_SCOPED_TRACE("row " << 3);
    const std::string t = maxq::test::traceContext();
    QVERIFY2(t.find("[where: row 3 (") != std::string::npos, t.c_str());
    const std::string m = MAXQ_MSG("case " << 7);
    QVERIFY2(m.rfind("case 7 [where: row 3", 0) == 0, m.c_str());
  }
  QCOMPARE(QString::fromStdString(maxq::test::traceContext()), QString());
}

// The macros must fail on a mismatch: each is expected to fail here (XFAIL); were it to pass,
// QtTest reports XPASS, a failure. The log shows the message format.
void TestSupportSelftest::comparisonMacroFailsOnMismatch() {
  QEXPECT_FAIL("", "deliberate mismatch: 'abc' vs 'abd'", Abort);
  MAXQ_VERIFY_EQ(std::string("abc"), "abd", "context " << 42);
}

void TestSupportSelftest::nearMacroFailsOutsideTolerance() {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2, 2), b = a;
  b(1, 0) = 1e-6;
  QEXPECT_FAIL("", "deliberate mismatch: worst entry (1,0)", Abort);
  MAXQ_VERIFY_MATRIX_NEAR(a, b, 1e-9, "case " << 1);
}

void TestSupportSelftest::readCsvReportsBadNumbers() {
  const std::string dir = maxq::test::freshTempDir("support_selftest_csv");
  maxq::test::writeFile(dir + "/a.csv", "time (s),theta (rad)\n0,1\n0.5,x\n");
  const maxq::test::Csv c = maxq::test::readCsv(dir + "/a.csv");
  QCOMPARE(c.col("theta"), 1);
  QCOMPARE(c.col("phi"), -1);
  QCOMPARE(c.rows.size(), std::size_t{2});
  QVERIFY2(c.error.find("a.csv:3: not a number: 'x'") != std::string::npos, c.error.c_str());
  QVERIFY(!maxq::test::readCsv(dir + "/none.csv").error.empty());
}

QTEST_GUILESS_MAIN(TestSupportSelftest)
#include "test_support_selftest.moc"
