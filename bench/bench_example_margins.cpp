// Benchmark: margins of the example's three loops (each loop opened, the other two closed) on
// 25,000 points, nominal and engine out. Runs the example's batch datasets into a scratch folder
// first (not timed). Usage: bench_example_margins [SOURCE_DIR] [--out DIR] (--out is ignored).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/frequency_response.hpp"
#include "analysis/loops.hpp"
#include "analysis/margins.hpp"
#include "io/qdr_file.hpp"
#include "bench_util.hpp"

namespace fs = std::filesystem;
using namespace maxq;

int main(int argc, char** argv) {
  std::string src = MAXQ_SOURCE_DIR_FOR_BENCH;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--out") {
      ++i;
      continue;
    }
    src = a;
  }
  const fs::path tmp = fs::temp_directory_path() / "maxq_bench_example";
  if (!bench::runExampleBatches(src, tmp)) return 1;
  struct Case {
    const char* file;
    const char* title;
  };
  const Case cases[] = {{"Multi-Eng-RLB.Qdr", "Open-Loop System"},
                        {"Eng-Out-RLB.Qdr", "Open-Loop System, Engine-9 Out"}};
  const char* axes[] = {"roll", "pitch", "yaw"};
  std::printf(
      "| configuration | axis | states | gain / phase crossings | margins time (median of 7) |\n|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    Diagnostics d;
    QdrFile q = QdrFile::load((tmp / c.file).string(), d);
    const StateSpace* G = q.findSystem(c.title);
    if (!G) return 1;
    StateSpace G3 = selectOutputs(selectInputs(*G, {0, 1, 2}), {0, 1, 2});
    StateSpace L = loopFromOpenLoopSystem(G3).L;
    MarginOptions mo;
    mo.grid = logspace(-4, 2.5, 25000);
    for (int i = 0; i < 3; ++i) {
      std::vector<double> times;
      MarginReport m;
      for (int rep = 0; rep < 7; ++rep) {
        auto t0 = std::chrono::steady_clock::now();
        StateSpace Li = loopAtATime(L, i).L;
        m = margins(Li, mo);
        times.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      std::sort(times.begin(), times.end());
      std::printf("| %s | %s | %d | %zu / %zu | %.1f ms |\n", c.title, axes[i], L.nstates(),
                  m.phaseMargins.size(), m.gainMargins.size(), 1e3 * times[3]);
    }
  }
  fs::remove_all(tmp);
  return 0;
}
