// bench_example_batch: the example's two batch files (the Flixan Multi-Engine First-Stage Liquid
// Booster example, docs/example-multi-engine.md) run end to end with runBatch into a scratch
// folder: reading the .Inp, every dataset (vehicle, mixing logic, actuators, transfer functions,
// interconnections, conversions, simulations), and the atomic save of the .Qdr. Prints the best
// and the median of the repeats. It measures what the input checks and limits of docs/limits.md
// cost on a real project (docs/performance.md, "Input checks").
//
// Usage: bench_example_batch [--repeats N] [--out DIR]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_util.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  int repeats = 15;
  fs::path dir = fs::temp_directory_path() / "maxq_bench_example_batch";
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--repeats") == 0)
      repeats = std::max(1, std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "--out") == 0)
      dir = argv[++i];
  }
  const fs::path source = MAXQ_SOURCE_DIR_FOR_BENCH;
  if (!maxq::bench::runExampleBatches(source, dir)) return 1;  // warm-up, not timed
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!maxq::bench::runExampleBatches(source, dir)) return 1;
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  std::printf(
      "example batch (Multi-Eng-RLB.Inp then Eng-Out-RLB.Inp), %d repeats: best %.4f s, median %.4f s\n",
      repeats, t.front(), t[t.size() / 2]);
  return 0;
}
