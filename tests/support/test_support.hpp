// QtTest support shared by every test program: paths, scratch folders, file helpers, fuzzy
// numeric comparison that prints the worst entry, and running Octave as the independent oracle.
//
// Core tests are QtTest classes run with QTEST_GUILESS_MAIN and link Qt6::Test only (through
// maxq_test_support); the core libraries themselves stay free of Qt.
//
//   MAXQ_VERIFY_NEAR(actual, expected, tol)        |actual - expected| <= tol
//   MAXQ_VERIFY_REL_NEAR(actual, expected, rtol)   |actual - expected| <= rtol * max(1, |expected|)
//   MAXQ_VERIFY_MATRIX_NEAR(A, Ref, relTol)        max|A - Ref| / max(1, max|Ref|) <= relTol
//
// Each fails the current test function (QTest::qFail, then return) with the values, the
// tolerance and, for matrices, the worst entry's index: "worst (2,3): 1.5 vs 1.25, |d| = 0.25 >
// 1e-9". Like QVERIFY they may only be used in functions returning void.
#pragma once

#include <Eigen/Dense>
#include <QtTest/QtTest>

#include <optional>
#include <string>

namespace maxq::test {

// Source tree root and a per-test scratch folder (created empty) under the build tree.
std::string sourceDir();
std::string freshTempDir(const std::string& name);
std::string readFile(const std::string& path);
void writeFile(const std::string& path, const std::string& text);

// max |a - b| / max(1, max|ref|): relative to the reference's scale (infinite on size mismatch).
double relativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& ref);

// Empty when a and ref agree to relTol (as relativeError); otherwise a message naming the sizes,
// or the worst entry (row, col), both values, the difference and the tolerance.
std::optional<std::string> matrixMismatch(const Eigen::MatrixXd& a, const Eigen::MatrixXd& ref,
                                          double relTol);
// Empty when |a - b| <= tol; otherwise "a = ..., expected ..., |d| = ... > tol".
std::optional<std::string> scalarMismatch(double a, double expected, double tol);

// Octave (with the control package loaded), run headless in workDir on `script`.
// OctaveRun::ok is false when Octave is missing or exits non-zero; message then says why
// (with Octave's stderr).
struct OctaveRun {
  bool ok = false;
  int exitCode = -1;
  std::string out;
  std::string message;
};
bool octaveAvailable();
OctaveRun runOctave(const std::string& script, const std::string& workDir);

// Writes / reads a matrix as plain text with 17 significant digits (Octave's
// `save -ascii -double` layout; an empty matrix is an empty file).
void writeAsciiMatrix(const std::string& path, const Eigen::MatrixXd& m);
Eigen::MatrixXd readAsciiMatrix(const std::string& path);

}  // namespace maxq::test

#define MAXQ_TEST_FAIL_IF_(msgOpt)                                                    \
  do {                                                                                \
    if (auto maxqMsg_ = (msgOpt)) {                                                   \
      QTest::qFail(maxqMsg_->c_str(), __FILE__, __LINE__);                            \
      return;                                                                         \
    }                                                                                 \
  } while (false)

#define MAXQ_VERIFY_NEAR(actual, expected, tol)                                       \
  MAXQ_TEST_FAIL_IF_(::maxq::test::scalarMismatch((actual), (expected), (tol)))

#define MAXQ_VERIFY_REL_NEAR(actual, expected, rtol)                                  \
  do {                                                                                \
    const double maxqE_ = (expected);                                                 \
    MAXQ_TEST_FAIL_IF_(::maxq::test::scalarMismatch(                                  \
        (actual), maxqE_, (rtol) * std::max(1.0, std::abs(maxqE_))));                 \
  } while (false)

#define MAXQ_VERIFY_MATRIX_NEAR(a, ref, relTol)                                       \
  MAXQ_TEST_FAIL_IF_(::maxq::test::matrixMismatch((a), (ref), (relTol)))

// Runs Octave and fails the test (with Octave's message) unless it exits 0; `run` receives the
// OctaveRun.
#define MAXQ_RUN_OCTAVE(run, script, workDir)                                         \
  ::maxq::test::OctaveRun run = ::maxq::test::runOctave((script), (workDir));         \
  do {                                                                                \
    if (!run.ok) {                                                                    \
      QTest::qFail(run.message.c_str(), __FILE__, __LINE__);                          \
      return;                                                                         \
    }                                                                                 \
  } while (false)
