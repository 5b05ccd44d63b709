// QtTest support shared by every test program: paths, scratch folders, file helpers, fuzzy
// numeric comparison that prints the worst entry, and running Octave as the independent oracle.
//
// Core tests are QtTest classes run with QTEST_GUILESS_MAIN and link Qt6::Test only (through
// maxq_test_support); the core libraries themselves stay free of Qt.
//
//   MAXQ_VERIFY_NEAR(actual, expected, tol [, msg])       |actual - expected| <= tol
//   MAXQ_VERIFY_REL_NEAR(actual, expected, rtol [, msg])  |actual - expected| <= rtol * max(1, |expected|)
//   MAXQ_VERIFY_DOUBLE_EQ(actual, expected [, msg])       within 4 units in the last place
//   MAXQ_VERIFY_MATRIX_NEAR(A, Ref, relTol [, msg])       max|A - Ref| / max(1, max|Ref|) <= relTol
//   MAXQ_VERIFY_EQ / _NE / _LT / _LE / _GT / _GE(a, b [, msg])   a == b, a != b, a < b, ...
//
// Each fails the current test function (QTest::qFail, then return) with both expressions, their
// values, the tolerance and, for matrices, the worst entry's index: "worst (2,3): 1.5 vs 1.25,
// |d| = 0.25 > 1e-9". Integers of mixed signedness compare by value (std::cmp_less, ...). The
// optional msg is a stream expression, `"case " << i`, evaluated only on failure. Like QVERIFY
// they may only be used in functions returning void; a helper that checks something and returns
// a value reports through an std::optional<std::string> or QTest::qFail instead.
//
//   QVERIFY2(cond, MAXQ_MSG("case " << i))     a QVERIFY2 message from a stream expression
//   MAXQ_SCOPED_TRACE(value)                   names the case in every MAXQ_ failure (and
//                                              MAXQ_MSG) of the enclosing scope
#pragma once

#include <Eigen/Dense>
#include <QtTest/QtTest>

#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "test_systems.hpp"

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

// A CSV file with a header line of column names and numeric rows (as `maxq-cli` and the
// simulation datasets write them). col() finds "name" or "name (unit)"; -1 when absent.
struct Csv {
  std::string headerLine;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::string error;  // empty, or why the file could not be read (missing file, bad number)
  int col(const std::string& name) const;
};
Csv readCsv(const std::string& path);

// The bundled example project (data/examples/multi-engine-rlb, the Flixan Multi-Engine
// First-Stage Liquid Booster example) copied into a fresh scratch folder `scratchName`, and
// both its batch files run there with overwrite on, as `maxq-cli batch --overwrite` does.
// errors is empty when both runs succeeded; otherwise it names each failed file with its
// diagnostics.
struct ExampleBatch {
  std::string dir;
  std::string errors;
};
ExampleBatch runExampleBatch(const std::string& scratchName);

// ---- failure messages ---------------------------------------------------------------------

// The MAXQ_SCOPED_TRACE stack, as " [where: a; b]" ("" when empty).
std::string traceContext();

class ScopedTrace {
 public:
  ScopedTrace(const std::string& what, const char* file, int line);
  ~ScopedTrace();
  ScopedTrace(const ScopedTrace&) = delete;
  ScopedTrace& operator=(const ScopedTrace&) = delete;
};

// Collects a streamed message; c_str() appends the trace context.
class Message {
 public:
  Message() { m_os.precision(17); }
  template <class T>
  Message& operator<<(const T& v) {
    m_os << v;
    return *this;
  }
  std::string str() const { return m_os.str(); }
  const char* c_str() {
    m_text = m_os.str() + traceContext();
    return m_text.c_str();
  }

 private:
  std::ostringstream m_os;
  std::string m_text;
};

template <class T, class = void>
struct IsStreamable : std::false_type {};
template <class T>
struct IsStreamable<
    T, std::void_t<decltype(std::declval<std::ostream&>() << std::declval<const T&>())>>
    : std::true_type {};
template <class T, class = void>
struct IsRange : std::false_type {};
template <class T>
struct IsRange<T, std::void_t<decltype(std::declval<const T&>().begin()),
                              decltype(std::declval<const T&>().end())>> : std::true_type {};

// A value as text for a failure message: strings quoted, numbers with 17 digits, enums as their
// number, containers as [a, b, ...], optionals, pointers.
template <class T>
std::string show(const T& v) {
  std::ostringstream os;
  os.precision(17);
  using U = std::decay_t<T>;
  if constexpr (std::is_same_v<U, std::nullptr_t>) {
    os << "nullptr";
  } else if constexpr (std::is_same_v<U, std::string> || std::is_same_v<U, const char*> ||
                       std::is_same_v<U, char*>) {
    if constexpr (std::is_pointer_v<std::remove_cvref_t<T>>) {
      if (!v) return "nullptr";
    }
    os << '"' << v << '"';
  } else if constexpr (std::is_same_v<U, bool>) {
    os << (v ? "true" : "false");
  } else if constexpr (std::is_enum_v<U>) {
    os << "enum value " << static_cast<long long>(v);
  } else if constexpr (std::is_pointer_v<U>) {
    if (v == nullptr) return "nullptr";
    if constexpr (std::is_function_v<std::remove_pointer_t<U>>)
      os << "function at " << reinterpret_cast<const void*>(v);
    else
      os << static_cast<const void*>(v);
  } else if constexpr (IsStreamable<U>::value) {
    os << v;
  } else if constexpr (IsRange<U>::value) {
    os << '[';
    bool first = true;
    for (const auto& e : v) {
      os << (first ? "" : ", ") << show(e);
      first = false;
    }
    os << ']';
  } else if constexpr (requires {
                         v.has_value();
                         *v;
                       }) {
    if (!v.has_value()) return "nullopt";
    return show(*v);
  } else if constexpr (requires {
                         v.first;
                         v.second;
                       }) {
    os << '(' << show(v.first) << ", " << show(v.second) << ')';
  } else {
    os << "<" << sizeof(U) << "-byte value>";
  }
  return os.str();
}

enum class Op { Eq, Ne, Lt, Le, Gt, Ge };

template <class T>
constexpr bool isPlainInteger() {
  using U = std::remove_cv_t<std::remove_reference_t<T>>;
  return std::is_integral_v<U> && !std::is_same_v<U, bool> && !std::is_same_v<U, char>;
}

template <Op op, class L, class R>
bool holds(const L& l, const R& r) {
  if constexpr (isPlainInteger<L>() && isPlainInteger<R>()) {
    if constexpr (op == Op::Eq) return std::cmp_equal(l, r);
    if constexpr (op == Op::Ne) return std::cmp_not_equal(l, r);
    if constexpr (op == Op::Lt) return std::cmp_less(l, r);
    if constexpr (op == Op::Le) return std::cmp_less_equal(l, r);
    if constexpr (op == Op::Gt) return std::cmp_greater(l, r);
    if constexpr (op == Op::Ge) return std::cmp_greater_equal(l, r);
  } else {
    if constexpr (op == Op::Eq) return l == r;
    if constexpr (op == Op::Ne) return l != r;
    if constexpr (op == Op::Lt) return l < r;
    if constexpr (op == Op::Le) return l <= r;
    if constexpr (op == Op::Gt) return l > r;
    if constexpr (op == Op::Ge) return l >= r;
  }
}

// Empty when a and b are within 4 units in the last place (NaN never is); otherwise a message
// with both values and their distance in ulps.
std::optional<std::string> ulpMismatch(double a, double b);

// "'a' == 'b' failed: <a> vs <b>" with both expressions and values.
std::string comparisonFailure(const char* lhsExpr, const char* op, const char* rhsExpr,
                              const std::string& lhs, const std::string& rhs);

}  // namespace maxq::test

// Fails the current test (and returns) when msgOpt holds a message; the message is prefixed by
// `what` (the checked expressions), and followed by the optional streamed message and the trace.
#define MAXQ_TEST_FAIL_IF_(what, msgOpt, ...)                                         \
  do {                                                                                \
    if (auto maxqMsg_ = (msgOpt)) {                                                   \
      std::string maxqText_ = std::string(what) + ": " + *maxqMsg_;                   \
      __VA_OPT__(maxqText_ += "; " + (::maxq::test::Message() << __VA_ARGS__).str();) \
      maxqText_ += ::maxq::test::traceContext();                                      \
      QTest::qFail(maxqText_.c_str(), __FILE__, __LINE__);                            \
      return;                                                                         \
    }                                                                                 \
  } while (false)

// Fails (and returns) when `check`, a std::optional<std::string> mismatch message such as a
// test's own comparison helper returns, holds one.
#define MAXQ_VERIFY_NO_MISMATCH(check, ...) \
  MAXQ_TEST_FAIL_IF_(#check, (check)__VA_OPT__(, __VA_ARGS__))

#define MAXQ_VERIFY_NEAR(actual, expected, tol, ...)                           \
  MAXQ_TEST_FAIL_IF_(#actual " near " #expected " within " #tol,               \
                     ::maxq::test::scalarMismatch((actual), (expected), (tol)) \
                         __VA_OPT__(, __VA_ARGS__))

#define MAXQ_VERIFY_REL_NEAR(actual, expected, rtol, ...)                                      \
  do {                                                                                         \
    const double maxqE_ = (expected);                                                          \
    MAXQ_TEST_FAIL_IF_(                                                                        \
        #actual " near " #expected " within relative " #rtol,                                  \
        ::maxq::test::scalarMismatch((actual), maxqE_, (rtol)*std::max(1.0, std::abs(maxqE_))) \
            __VA_OPT__(, __VA_ARGS__));                                                        \
  } while (false)

#define MAXQ_VERIFY_DOUBLE_EQ(actual, expected, ...)       \
  MAXQ_TEST_FAIL_IF_(#actual " == " #expected " (4 ulps)", \
                     ::maxq::test::ulpMismatch((actual), (expected)) __VA_OPT__(, __VA_ARGS__))

#define MAXQ_VERIFY_MATRIX_NEAR(a, ref, relTol, ...) \
  MAXQ_TEST_FAIL_IF_(#a " near " #ref,               \
                     ::maxq::test::matrixMismatch((a), (ref), (relTol)) __VA_OPT__(, __VA_ARGS__))

#define MAXQ_VERIFY_CMP_(a, op, opText, b, ...)                                       \
  do {                                                                                \
    const auto& maxqL_ = (a);                                                         \
    const auto& maxqR_ = (b);                                                         \
    if (!::maxq::test::holds<::maxq::test::Op::op>(maxqL_, maxqR_)) {                 \
      std::string maxqText_ = ::maxq::test::comparisonFailure(                        \
          #a, opText, #b, ::maxq::test::show(maxqL_), ::maxq::test::show(maxqR_));    \
      __VA_OPT__(maxqText_ += "; " + (::maxq::test::Message() << __VA_ARGS__).str();) \
      maxqText_ += ::maxq::test::traceContext();                                      \
      QTest::qFail(maxqText_.c_str(), __FILE__, __LINE__);                            \
      return;                                                                         \
    }                                                                                 \
  } while (false)

#define MAXQ_VERIFY_EQ(a, b, ...) MAXQ_VERIFY_CMP_(a, Eq, "==", b __VA_OPT__(, __VA_ARGS__))
#define MAXQ_VERIFY_NE(a, b, ...) MAXQ_VERIFY_CMP_(a, Ne, "!=", b __VA_OPT__(, __VA_ARGS__))
#define MAXQ_VERIFY_LT(a, b, ...) MAXQ_VERIFY_CMP_(a, Lt, "<", b __VA_OPT__(, __VA_ARGS__))
#define MAXQ_VERIFY_LE(a, b, ...) MAXQ_VERIFY_CMP_(a, Le, "<=", b __VA_OPT__(, __VA_ARGS__))
#define MAXQ_VERIFY_GT(a, b, ...) MAXQ_VERIFY_CMP_(a, Gt, ">", b __VA_OPT__(, __VA_ARGS__))
#define MAXQ_VERIFY_GE(a, b, ...) MAXQ_VERIFY_CMP_(a, Ge, ">=", b __VA_OPT__(, __VA_ARGS__))

// A QVERIFY2 / QFAIL message from a stream expression (plus the trace context).
#define MAXQ_MSG(...) ((::maxq::test::Message() __VA_OPT__(<< __VA_ARGS__)).c_str())

#define MAXQ_TRACE_CAT2_(a, b) a##b
#define MAXQ_TRACE_CAT_(a, b) MAXQ_TRACE_CAT2_(a, b)
#define MAXQ_SCOPED_TRACE(...)                                     \
  ::maxq::test::ScopedTrace MAXQ_TRACE_CAT_(maxqTrace_, __LINE__)( \
      (::maxq::test::Message() << __VA_ARGS__).str(), __FILE__, __LINE__)

// Runs Octave and fails the test (with Octave's message) unless it exits 0; `run` receives the
// OctaveRun.
#define MAXQ_RUN_OCTAVE(run, script, workDir)                                 \
  ::maxq::test::OctaveRun run = ::maxq::test::runOctave((script), (workDir)); \
  do {                                                                        \
    if (!run.ok) {                                                            \
      QTest::qFail(run.message.c_str(), __FILE__, __LINE__);                  \
      return;                                                                 \
    }                                                                         \
  } while (false)
