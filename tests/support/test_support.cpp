#include "test_support.hpp"

#include "project/batch.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace maxq::test {

std::string sourceDir() { return MAXQ_SOURCE_DIR; }

std::string freshTempDir(const std::string& name) {
  fs::path p = fs::path(MAXQ_TEST_TMP) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

double relativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& ref) {
  if (a.rows() != ref.rows() || a.cols() != ref.cols()) return INFINITY;
  if (a.size() == 0) return 0.0;
  double scale = std::max(1.0, ref.cwiseAbs().maxCoeff());
  return (a - ref).cwiseAbs().maxCoeff() / scale;
}

static std::string num(double v) {
  std::ostringstream os;
  os << std::setprecision(17) << v;
  return os.str();
}

std::optional<std::string> matrixMismatch(const Eigen::MatrixXd& a, const Eigen::MatrixXd& ref,
                                          double relTol) {
  if (a.rows() != ref.rows() || a.cols() != ref.cols())
    return "size " + std::to_string(a.rows()) + "x" + std::to_string(a.cols()) + ", expected " +
           std::to_string(ref.rows()) + "x" + std::to_string(ref.cols());
  if (a.size() == 0) return std::nullopt;
  const double scale = std::max(1.0, ref.cwiseAbs().maxCoeff());
  Eigen::Index wi = 0, wj = 0;
  double worst = -1.0;
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      double d = std::abs(a(i, j) - ref(i, j));
      if (std::isnan(d)) d = INFINITY;
      if (d > worst) {
        worst = d;
        wi = i;
        wj = j;
      }
    }
  if (worst / scale <= relTol) return std::nullopt;
  return "worst (" + std::to_string(wi) + "," + std::to_string(wj) + "): " + num(a(wi, wj)) +
         " vs " + num(ref(wi, wj)) + ", |d|/scale = " + num(worst / scale) + " > " + num(relTol) +
         " (scale " + num(scale) + ")";
}

std::optional<std::string> scalarMismatch(double a, double expected, double tol) {
  const double d = std::abs(a - expected);
  if (d <= tol) return std::nullopt;  // NaN fails here
  return "actual " + num(a) + ", expected " + num(expected) + ", |d| = " + num(d) + " > " +
         num(tol);
}

bool octaveAvailable() {
  const std::string o = MAXQ_OCTAVE;
  return !o.empty() && o.find("NOTFOUND") == std::string::npos;
}

OctaveRun runOctave(const std::string& script, const std::string& workDir) {
  OctaveRun r;
  if (!octaveAvailable()) {
    r.message = "Octave is not installed (run tools/setup.sh)";
    return r;
  }
  const std::string scriptPath = workDir + "/oracle_script.m";
  writeFile(scriptPath, "pkg load control;\n" + script + "\n");
  const std::string cmd = "cd '" + workDir + "' && OPENBLAS_NUM_THREADS=1 " +
                          std::string(MAXQ_OCTAVE) +
                          " --no-gui --no-history --no-window-system --quiet oracle_script.m"
                          " 2>octave_stderr.txt";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) {
    r.message = "could not start Octave";
    return r;
  }
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.out.append(buf, n);
  const int status = pclose(pipe);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.ok = r.exitCode == 0;
  if (!r.ok)
    r.message = "Octave exited with " + std::to_string(r.exitCode) + ":\n" +
                readFile(workDir + "/octave_stderr.txt");
  return r;
}

}  // namespace maxq::test

namespace maxq::test {

namespace {
thread_local std::vector<std::string> traceStack;
}

ScopedTrace::ScopedTrace(const std::string& what, const char* file, int line) {
  traceStack.push_back(what + " (" + file + ":" + std::to_string(line) + ")");
}
ScopedTrace::~ScopedTrace() { traceStack.pop_back(); }

std::string traceContext() {
  if (traceStack.empty()) return {};
  std::string s = " [where: ";
  for (size_t i = 0; i < traceStack.size(); ++i) s += (i ? "; " : "") + traceStack[i];
  return s + "]";
}

std::string comparisonFailure(const char* lhsExpr, const char* op, const char* rhsExpr,
                              const std::string& lhs, const std::string& rhs) {
  return std::string("'") + lhsExpr + " " + op + " " + rhsExpr + "' failed:\n   left:  " + lhs +
         "\n   right: " + rhs;
}

std::optional<std::string> ulpMismatch(double a, double b) {
  // Map the doubles to a monotone integer line (sign-and-magnitude to biased) and allow 4 steps.
  auto biased = [](double x) {
    std::uint64_t u;
    std::memcpy(&u, &x, sizeof u);
    const std::uint64_t sign = std::uint64_t{1} << 63;
    return (u & sign) ? ~u + 1 : u | sign;
  };
  if (!std::isnan(a) && !std::isnan(b)) {
    const std::uint64_t x = biased(a), y = biased(b);
    const std::uint64_t d = x > y ? x - y : y - x;
    if (d <= 4) return std::nullopt;
    return "actual " + num(a) + ", expected " + num(b) + ", " + std::to_string(d) +
           " ulps apart (> 4)";
  }
  return "actual " + num(a) + ", expected " + num(b) + " (NaN)";
}

int Csv::col(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i].rfind(name + " (", 0) == 0 || header[i] == name) return static_cast<int>(i);
  return -1;
}

Csv readCsv(const std::string& path) {
  Csv c;
  if (!fs::exists(path)) {
    c.error = path + ": no such file";
    return c;
  }
  std::istringstream in(readFile(path));
  std::string line;
  std::getline(in, line);
  c.headerLine = line;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) c.header.push_back(h);
  int lineNo = 1;
  while (std::getline(in, line)) {
    ++lineNo;
    std::vector<double> r;
    std::stringstream ls(line);
    for (std::string v; std::getline(ls, v, ',');) {
      try {
        r.push_back(std::stod(v));
      } catch (const std::exception&) {
        if (c.error.empty())
          c.error = path + ":" + std::to_string(lineNo) + ": not a number: '" + v + "'";
        r.push_back(NAN);
      }
    }
    c.rows.push_back(r);
  }
  return c;
}

}  // namespace maxq::test

namespace maxq::test {

ExampleBatch runExampleBatch(const std::string& scratchName) {
  ExampleBatch r;
  r.dir = freshTempDir(scratchName);
  const fs::path src = fs::path(sourceDir()) / "data/examples/multi-engine-rlb";
  for (const char* f : {"Multi-Eng-RLB.Inp", "Eng-Out-RLB.Inp"}) {
    std::error_code ec;
    fs::copy_file(src / f, fs::path(r.dir) / f, ec);
    if (ec) r.errors += (src / f).string() + ": cannot copy: " + ec.message() + "\n";
  }
  for (const char* f : {"Multi-Eng-RLB.Inp", "Eng-Out-RLB.Inp"}) {
    BatchOptions o;
    o.overwrite = true;
    BatchResult b = runBatch((fs::path(r.dir) / f).string(), o);
    if (!b.ok) r.errors += std::string(f) + ":\n" + b.diagnostics.toString();
  }
  return r;
}

}  // namespace maxq::test
