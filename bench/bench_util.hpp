// Helpers shared by the benchmarks (header only; the benchmarks link maxq_core and the Qt-free
// maxq_test_systems, never the QtTest support library).
#pragma once

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "project/batch.hpp"
#include "test_systems.hpp"

namespace maxq::bench {

// Best wall time of `reps` calls of f, in seconds.
template <class F>
double bestOf(int reps, F&& f) {
  double best = INFINITY;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

// ASCII matrices as Octave's load/save -ascii read and write them (tests/support/test_systems.hpp).
inline void writeAscii(const std::filesystem::path& p, const Eigen::MatrixXd& m) {
  test::writeAsciiMatrix(p.string(), m);
}
inline Eigen::MatrixXd readAscii(const std::filesystem::path& p) {
  return test::readAsciiMatrix(p.string());
}

// Copies the example's two input files into `dir` (created afresh) and runs their batch sets
// there, nominal first. Returns false after printing the diagnostics of a failed batch.
inline bool runExampleBatches(const std::filesystem::path& sourceDir,
                              const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const fs::path ex = sourceDir / "data/examples/multi-engine-rlb";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* f : {"Multi-Eng-RLB.Inp", "Eng-Out-RLB.Inp"}) fs::copy_file(ex / f, dir / f);
  for (const char* f : {"Multi-Eng-RLB.Inp", "Eng-Out-RLB.Inp"}) {
    BatchOptions o;
    o.overwrite = true;
    BatchResult r = runBatch((dir / f).string(), o);
    if (!r.ok) {
      std::fprintf(stderr, "batch of %s failed:\n%s", f, r.diagnostics.toString().c_str());
      return false;
    }
  }
  return true;
}

// Runs a shell command and returns what it printed (stdout and, when redirected, stderr).
inline std::string capture(const std::string& cmd) {
  std::string out;
  if (FILE* pipe = popen(cmd.c_str(), "r")) {
    char buf[4096];
    size_t k;
    while ((k = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, k);
    pclose(pipe);
  }
  return out;
}

// Runs `octave-cli` (or $MAXQ_OCTAVE) single-threaded with the malloc settings of the oracle
// notes on `evalExpr`, with bench/octave on the path, in `workDir`; returns its output.
inline std::string runOctave(const std::filesystem::path& scriptsDir, const std::string& evalExpr,
                             const std::filesystem::path& workDir) {
  const char* env = std::getenv("MAXQ_OCTAVE");
  const std::string octave = env && *env ? env : "octave-cli";
  return capture("cd '" + workDir.string() +
                 "' && OPENBLAS_NUM_THREADS=1 MALLOC_MMAP_THRESHOLD_=100000000 "
                 "MALLOC_TRIM_THRESHOLD_=1000000000 " +
                 octave + " --no-gui --no-history --quiet --path '" + scriptsDir.string() +
                 "' --eval \"" + evalExpr + "\" 2>&1");
}

// The number printed after `key` in Octave's output, or NaN.
inline double valueAfter(const std::string& out, const std::string& key) {
  const auto pos = out.find(key + " ");
  return pos == std::string::npos ? NAN : std::stod(out.substr(pos + key.size() + 1));
}

}  // namespace maxq::bench
