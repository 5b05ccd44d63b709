// Benchmark of the sweep analyses (core/project/sweep) on the bundled example, margins only:
//   1. the 9-engine failure sweep of Sweeps-RLB.Inp (27 loops at 25,000 points) on 2 threads;
//      1b. the same with the example's per-row trim and 40 s simulation;
//   2. the dispersion of Sweeps-RLB.Inp (default 1000 cases x 2 configurations = 6 loops per
//      case at 25,000 points) on 2 threads;
//   3. where a row's time goes (model rebuild vs loop analysis), on 1 thread;
//   4. Octave (bench/octave/sweep_case.m) doing the per-case loop work (6 loop-at-a-time
//      transfers, freqresp on the same grid, margin) on the systems of one case, same run.
// Usage: bench_sweep [SOURCE_DIR] [--cases N] [--no-octave] [--out DIR] (--out is ignored).
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "bench_util.hpp"
#include "io/inp_file.hpp"
#include "project/loop_analysis.hpp"
#include "project/run_context.hpp"
#include "project/sweep.hpp"

namespace fs = std::filesystem;
using namespace maxq;

namespace {
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double cpu() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

bool prepareFrom(const fs::path& inp, const std::string& title, SweepModel& sm) {
  Diagnostics d;
  InpFile f = readInpFile(inp.string(), d);
  for (const auto& ds : f.datasets)
    if (ds.title == title && prepareSweep(ds, f, sm, d)) return true;
  std::fprintf(stderr, "%s", d.toString().c_str());
  return false;
}
}  // namespace

int main(int argc, char** argv) {
  std::string src = MAXQ_SOURCE_DIR_FOR_BENCH;
  int cases = 1000;
  bool octave = true;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--out") {
      ++i;
      continue;
    }
    if (a == "--cases" && i + 1 < argc) {
      cases = std::stoi(argv[++i]);
      continue;
    }
    if (a == "--no-octave") {
      octave = false;
      continue;
    }
    src = a;
  }
  const fs::path tmp = fs::temp_directory_path() / "maxq_bench_sweep";
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  const fs::path ex = fs::path(src) / "data/examples/multi-engine-rlb";
  fs::copy_file(ex / "Multi-Eng-RLB.Inp", tmp / "Multi-Eng-RLB.Inp");
  std::string sweeps = [&] {
    std::ifstream in(ex / "Sweeps-RLB.Inp");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  const std::string key = "Number of Cases      : 1000";
  if (auto p = sweeps.find(key); p != std::string::npos)
    sweeps.replace(p, key.size(), "Number of Cases      : " + std::to_string(cases));
  // Margins only: without the per-row trim and simulation lines (they are timed apart, 1b).
  {
    std::ofstream(tmp / "Sweeps-Full.Inp") << sweeps;
    std::istringstream in(sweeps);
    std::string marginsOnly;
    for (std::string l; std::getline(in, l);) {
      const bool perRowExtra =
          l.rfind("Trim Analysis", 0) == 0 || l.rfind("Simulation ", 0) == 0 ||
          l.rfind("Failure Time", 0) == 0 || l.rfind("Requirement          : Authority", 0) == 0 ||
          l.rfind("Interconnection      : Closed-Loop Simulation Model", 0) == 0;
      if (!perRowExtra) marginsOnly += l + "\n";
    }
    std::ofstream(tmp / "Sweeps-RLB.Inp") << marginsOnly;
  }

  // 1. failure sweep
  SweepModel fsm;
  double t0 = now();
  if (!prepareFrom(tmp / "Sweeps-RLB.Inp", "Every Engine Out, Max-Q", fsm)) return 1;
  const double tPrepare = now() - t0;
  SweepRunOptions o2;
  o2.threads = 2;
  double c0 = cpu();
  t0 = now();
  auto rows = runSweep(fsm, o2);
  const double tFail = now() - t0, cFail = cpu() - c0;
  std::printf(
      "failure sweep: %zu rows, model build %.3f s (once), rows %.3f s wall on 2 threads, %.3f s CPU\n",
      rows.size(), tPrepare, tFail, cFail);

  // 1b. the failure sweep as the example writes it: margins, trim and authority, and the 40 s
  // simulation with engine k failing at 8 s, per row.
  {
    SweepModel full;
    if (!prepareFrom(tmp / "Sweeps-Full.Inp", "Every Engine Out, Max-Q", full)) return 1;
    c0 = cpu();
    t0 = now();
    auto frows = runSweep(full, o2);
    std::printf(
        "failure sweep with trim + simulation per row: %zu rows, %.3f s wall on 2 threads, %.3f s CPU\n",
        frows.size(), now() - t0, cpu() - c0);
  }

  // 2. dispersion
  SweepModel dsm;
  if (!prepareFrom(tmp / "Sweeps-RLB.Inp", "Max-Q Dispersions, Nominal and Engine 9 Out", dsm))
    return 1;
  c0 = cpu();
  t0 = now();
  auto drows = runSweep(dsm, o2);
  const double tDisp = now() - t0, cDisp = cpu() - c0;
  long errors = 0;
  for (const auto& r : drows) errors += r.error;
  std::printf(
      "dispersion: %d cases, %zu rows (%ld errors), %.2f s wall on 2 threads, %.2f s CPU, %.1f ms CPU per case\n",
      cases, drows.size(), errors, tDisp, cDisp, 1e3 * cDisp / cases);

  // 3. where a row's time goes (1 thread)
  const int n = 20;
  c0 = cpu();
  for (int r = 0; r < n; ++r) runSweepRow(dsm, r);
  const double tRow = (cpu() - c0) / n;
  LoopAnalysisOptions lo;
  lo.freq.threads = 1;
  lo.bode = false;
  lo.sigmas = false;
  c0 = cpu();
  for (int r = 0; r < n; ++r) analyzeLoops(dsm.base, dsm.analysis, lo);
  const double tLoops = (cpu() - c0) / n;
  // The rebuild alone: copy the model file and the base systems, re-run the rebuild steps.
  c0 = cpu();
  for (int r = 0; r < n; ++r) {
    InpFile m = dsm.model;
    QdrFile q = dsm.base;
    Diagnostics d;
    RunContext ctx;
    ctx.inp = &m;
    ctx.qdr = &q;
    ctx.projectDir = dsm.projectDir;
    ctx.overwrite = true;
    ctx.diag = &d;
    for (const auto& st : dsm.rebuild)
      runDataset(m.datasets[static_cast<size_t>(st.datasetIndex)], ctx);
  }
  const double tBuild = (cpu() - c0) / n;
  std::printf(
      "one row (3 loops), 1 thread, CPU: %.1f ms; of which rebuilding the model (vehicle, mixing, actuators, "
      "TFs, 3 interconnections) %.1f ms and the loop analysis (3 loop-at-a-time margins on 25000 points + "
      "closed-loop eigenvalues) %.1f ms\n",
      1e3 * tRow, 1e3 * tBuild, 1e3 * tLoops);

  // 4. Octave, same run: the open-loop systems of one case (nominal row 0 and engine-9 row 1).
  if (octave) {
    const std::string olTitle = dsm.analysis.openLoopTitle;
    for (long r : {0L, 1L}) {
      SweepRowHook hook = [&](const InpFile&, const QdrFile& q, SweepRow&) {
        const StateSpace* G = q.findSystem(olTitle);
        const std::string name = r == 0 ? "nominal" : "engine9";
        bench::writeAscii(tmp / ("A_" + name + ".txt"), G->A);
        bench::writeAscii(tmp / ("B_" + name + ".txt"), G->B);
        bench::writeAscii(tmp / ("C_" + name + ".txt"), G->C);
        bench::writeAscii(tmp / ("D_" + name + ".txt"), G->D);
      };
      runSweepRow(dsm, r, false, nullptr, nullptr, &hook);
    }
    const std::string out = bench::runOctave(fs::path(src) / "bench/octave",
                                             "sweep_case('" + tmp.string() + "', 2)", tmp);
    const double tOct = bench::valueAfter(out, "octave_case_seconds");
    const double cOct = bench::valueAfter(out, "octave_case_cpu_seconds");
    if (std::isnan(tOct)) {
      std::printf("Octave did not run:\n%s\n", out.c_str());
    } else {
      const double ours = tDisp / cases, oursCpu = cDisp / cases;
      std::printf(
          "Octave per case (6 loops: feedback + freqresp 25000 points + margin; no model rebuild): "
          "%.3f s wall, %.3f s CPU\n",
          tOct, cOct);
      std::printf(
          "  %d cases: Octave %.0f s wall (extrapolated from one case), ours %.2f s wall on 2 threads -> "
          "ratio %.0fx wall; CPU per case %.1f ms vs %.0f ms -> ratio %.0fx CPU\n",
          cases, tOct * cases, tDisp, tOct / ours, 1e3 * oursCpu, 1e3 * cOct, cOct / oursCpu);
    }
  }
  fs::remove_all(tmp);
  return 0;
}
