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
  auto msg = maxq::test::matrixMismatch(Eigen::MatrixXd::Zero(2, 3), Eigen::MatrixXd::Zero(3, 2),
                                        1.0);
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

QTEST_GUILESS_MAIN(TestSupportSelftest)
#include "test_support_selftest.moc"
