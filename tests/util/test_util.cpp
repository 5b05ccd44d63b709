#include "test_util.hpp"

#include <cstdio>
#include <cstdlib>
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

::testing::AssertionResult matricesNear(const Eigen::MatrixXd& a, const Eigen::MatrixXd& ref,
                                        double relTol) {
  if (a.rows() != ref.rows() || a.cols() != ref.cols())
    return ::testing::AssertionFailure() << "size " << a.rows() << "x" << a.cols()
                                         << " vs expected " << ref.rows() << "x" << ref.cols();
  double e = relativeError(a, ref);
  if (e <= relTol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "relative error " << e << " > " << relTol;
}

bool octaveAvailable() { return std::string(MAXQ_OCTAVE).find("NOTFOUND") == std::string::npos &&
                                !std::string(MAXQ_OCTAVE).empty(); }

std::string runOctave(const std::string& script, const std::string& workDir, int* exitCode) {
  if (!octaveAvailable()) {
    ADD_FAILURE() << "Octave is not installed (run tools/setup.sh)";
    if (exitCode) *exitCode = -1;
    return {};
  }
  std::string scriptPath = workDir + "/oracle_script.m";
  writeFile(scriptPath, "pkg load control;\n" + script + "\n");
  std::string cmd = "cd '" + workDir + "' && OPENBLAS_NUM_THREADS=1 " + std::string(MAXQ_OCTAVE) +
                    " --no-gui --no-history --no-window-system --quiet oracle_script.m 2>octave_stderr.txt";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  if (pipe) {
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
    int status = pclose(pipe);
    int rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (exitCode) *exitCode = rc;
    if (rc != 0 && !exitCode)
      ADD_FAILURE() << "Octave exited with " << rc << ":\n" << readFile(workDir + "/octave_stderr.txt");
  }
  return out;
}

void writeAsciiMatrix(const std::string& path, const Eigen::MatrixXd& m) {
  std::ofstream out(path);
  out << std::setprecision(17) << std::scientific;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) out << ' ' << m(i, j);
    out << '\n';
  }
}

Eigen::MatrixXd readAsciiMatrix(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::vector<double> r;
    double v;
    while (ls >> v) r.push_back(v);
    if (!r.empty()) rows.push_back(r);
  }
  if (rows.empty()) return Eigen::MatrixXd(0, 0);
  Eigen::MatrixXd m(rows.size(), rows[0].size());
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < rows[i].size() && j < rows[0].size(); ++j) m(i, j) = rows[i][j];
  return m;
}

}  // namespace maxq::test
