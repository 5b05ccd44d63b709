// bench_flex: the flexible example (data/examples/multi-engine-rlb-flex) with N synthetic
// bending modes (N = 50, 100, 200, 400; 1-100 Hz, zeta 0.5-2 %, beam-like shapes at the
// example's 19 nodes), for the costs of the flexible vehicle:
//   - reading the .Mod file and building the vehicle model (2 N modal states),
//   - the Frequency Control Analysis of the nominal configuration (3 loops + 2 sigma sets,
//     25,000 points each), and at N = 200 also the engine-out one (the 6 loops of `analyze`),
//   - the 40 s nominal simulation at 5 ms (exact stepper),
// and, at N = 200, Octave in the same run on the exported m-files: lsim of closedloop.m on the
// same 40 s / 5 ms grid, and freqresp of openloop.m's 3 x 3 loop channels (timed on 200
// points, scaled to 25,000).
//
// Usage: bench_flex [--no-octave] [--modes N] [--shape-scale S] [--out DIR] (S scales every
// synthetic shape; default 0.3). Octave: `octave-cli` or $MAXQ_OCTAVE.
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unistd.h>

#include "analysis/frequency_response.hpp"
#include "analysis/loops.hpp"
#include "bench_util.hpp"
#include "io/inp_file.hpp"
#include "io/qdr_file.hpp"
#include "project/loop_analysis.hpp"
#include "project/sim_processor.hpp"
#include "project/vehicle_processors.hpp"
#include "sim/linear_sim.hpp"
#include "vehicle/vehicle_model.hpp"

namespace fs = std::filesystem;
using namespace maxq;

namespace {

struct Node {
  int id;
  double x, y, z;
};
const Node kNodes[] = {
    {101, -172, 0, -32},  {102, -174, -4.5, -27}, {103, -174, 4.5, -27}, {104, -176, -24, 30},
    {105, -176, -16, 30}, {106, -176, -8, 30},    {107, -176, 8, 30},    {108, -176, 24, 30},
    {109, -176, 16, 30},  {201, -35, 0, 0},       {202, -115, 0, 0},     {203, -70, -8, 28},
    {204, -70, 8, 28},    {205, -130, -8, 28},    {206, -130, 8, 28},    {301, -60, 0, 0},
    {302, -80, 0, 0},     {401, 0, 0, 0},         {402, -190, 0, 0}};

// N modes: alternately pitch and yaw, beam-like cos shapes with k + 1/2 half-waves over the stack.
// 0.3: with the example's pitch FCS (14 rad/s roll-off, gain 1.8) the 200-mode set at full
// amplitude destabilizes the closed loop (docs/performance.md); at 0.3 it is stable for N = 50..200.
double gShapeScale = 0.3;
std::string syntheticModes(int n) {
  std::ostringstream os;
  os.precision(10);
  os << "MODAL DATA ......\nSynthetic " << n
     << "-mode set for bench_flex\nFrequency Unit : Hz\nNumber of Modes : " << n
     << "\nNumber of Nodes : " << std::size(kNodes) << "\n";
  for (int i = 0; i < n; ++i) {
    const double f = 2.3 * std::pow(100.0 / 2.3, n > 1 ? double(i) / (n - 1) : 0.0);
    os << "Mode : " << i + 1 << " " << f << " " << 0.005 + 0.015 * i / std::max(1, n - 1) << " "
       << 33412.5 << "\n";
  }
  for (const Node& d : kNodes)
    os << "Node : " << d.id << " N" << d.id << " " << d.x << " " << d.y << " " << d.z << "\n";
  for (int i = 0; i < n; ++i) {
    const double k = 1.0 + i / 2, L = 190.0;
    for (const Node& d : kNodes) {
      const double a = M_PI * (k + 0.5) * (-d.x) / L + 0.3 * i;
      // Amplitude falling as 1/k^2 (modal gain of the higher modes falls off, as in a real stack).
      const double amp = gShapeScale / (k * k);
      const double phi = amp * std::cos(a), slope = amp * M_PI * (k + 0.5) / L * std::sin(a);
      if (i % 2 == 0)
        os << "Shape : " << i + 1 << " " << d.id << " 0 0 " << phi << " 0 " << -slope << " 0\n";
      else
        os << "Shape : " << i + 1 << " " << d.id << " 0 " << phi << " 0 0 0 " << slope << "\n";
    }
  }
  os << "--------------------------------------------------------------------------------\n";
  return os.str();
}

// Best wall time and the process CPU time of that same repetition (all threads): on a loaded
// machine the CPU time is what the work costs.
struct Timing {
  double wall = INFINITY, cpu = INFINITY;
};
template <class F>
Timing timed(int reps, F&& f) {
  Timing t;
  for (int r = 0; r < reps; ++r) {
    const std::clock_t c0 = std::clock();
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double c = double(std::clock() - c0) / CLOCKS_PER_SEC;
    if (w < t.wall) t = {w, c};
  }
  return t;
}

bool runDatasets(const fs::path& inp, const std::vector<std::string>& skipKeywords) {
  Diagnostics d;
  const InpFile f = readInpFile(inp.string(), d);
  BatchOptions o;
  o.overwrite = true;
  for (const Dataset& ds : f.datasets) {
    bool skip = ds.keyword == "BATCH MODE INSTRUCTIONS";
    for (const auto& k : skipKeywords) skip = skip || ds.keyword == k;
    if (!skip) o.datasets.push_back(ds.title);
  }
  const BatchResult r = runBatch(inp.string(), o);
  if (!r.ok)
    std::fprintf(stderr, "batch of %s failed:\n%s", inp.string().c_str(),
                 r.diagnostics.toString().c_str());
  return r.ok;
}

LoopAnalysisSpec loopSpec(const fs::path& inp, const std::string& title) {
  Diagnostics d;
  const InpFile f = readInpFile(inp.string(), d);
  LoopAnalysisSpec s;
  parseLoopAnalysisSpec(*f.find(kFrequencyAnalysisKeyword, title), s, d);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  bool noOctave = false;
  std::vector<int> sizes = {50, 100, 200, 400};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--no-octave") noOctave = true;
    if (a == "--shape-scale" && i + 1 < argc) gShapeScale = std::atof(argv[++i]);
    if (a == "--out") ++i;
    if (a == "--modes" && i + 1 < argc) sizes = {std::atoi(argv[++i])};
  }
  const fs::path src = fs::path(MAXQ_SOURCE_DIR_FOR_BENCH) / "data/examples/multi-engine-rlb-flex";
  std::printf("bench_flex: flexible example with N synthetic modes (best of 3 unless noted)\n");
  std::printf("  %5s %6s %6s %10s %10s %12s %14s %12s\n", "N", "veh.n", "CL n", "read .Mod",
              "build", "analyze(3+2)", "analyze eng-out", "sim 40 s");
  for (int n : sizes) {
    const fs::path tmp =
        fs::temp_directory_path() /
        ("maxq_bench_flex_" + std::to_string(::getpid()) + "_" + std::to_string(n));
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    for (const char* f : {"Multi-Eng-RLB-Flex.Inp", "Eng-Out-RLB-Flex.Inp"})
      fs::copy_file(src / f, tmp / f);
    std::ofstream(tmp / "Multi-Eng-RLB-Flex.Mod") << syntheticModes(n);
    const std::vector<std::string> skip = {kFrequencyAnalysisKeyword, "SIMULATION"};
    if (!runDatasets(tmp / "Multi-Eng-RLB-Flex.Inp", skip)) return 1;
    const bool both = n == 200 || sizes.size() == 1;
    if (both && !runDatasets(tmp / "Eng-Out-RLB-Flex.Inp", skip)) return 1;

    // Read + build.
    Diagnostics d;
    const InpFile inp = readInpFile((tmp / "Multi-Eng-RLB-Flex.Inp").string(), d);
    const Dataset* vds =
        inp.find(kFlightVehicleKeyword, "Flexible Multi-Engine Launch Vehicle at Max-Q, T=72 sec");
    VehicleData v;
    const Timing tRead = timed(3, [&] {
      Diagnostics dd;
      parseVehicleDataset(*vds, v, dd);
    });
    StateSpace g;
    const Timing tBuild = timed(3, [&] { g = buildVehicleModel(v); });

    // Analyze.
    const QdrFile qdr = QdrFile::load((tmp / "Multi-Eng-RLB-Flex.Qdr").string(), d);
    const LoopAnalysisSpec spec = loopSpec(tmp / "Multi-Eng-RLB-Flex.Inp", "Stability Analysis");
    LoopAnalysisResult lr;
    const Timing tAn = timed(n >= 400 ? 1 : 2, [&] { lr = analyzeLoops(qdr, spec); });
    Timing tAnEo{NAN, NAN}, tOld{NAN, NAN}, tOldEo{NAN, NAN};
    LoopAnalysisOptions perPiece;
    perPiece.shareReductions = false;  // the path before the reductions were shared (same numbers)
    tOld = timed(1, [&] { analyzeLoops(qdr, spec, perPiece); });
    if (both) {
      const QdrFile qeo = QdrFile::load((tmp / "Eng-Out-RLB-Flex.Qdr").string(), d);
      const LoopAnalysisSpec seo =
          loopSpec(tmp / "Eng-Out-RLB-Flex.Inp", "Stability Analysis, Engine-9 Out");
      tAnEo = timed(1, [&] { analyzeLoops(qeo, seo); });
      tOldEo = timed(1, [&] { analyzeLoops(qeo, seo, perPiece); });
      // `analyze` itself: both configurations side by side (analyzeLoopsAll).
      const Timing tAll = timed(1, [&] { analyzeLoopsAll({{&qdr, spec}, {&qeo, seo}}); });
      std::printf(
          "  N = %d, both configurations together as `analyze` runs them (analyzeLoopsAll): %.3f s wall, %.3f s CPU\n",
          n, tAll.wall, tAll.cpu);
    }
    // Where the time goes: the O(n^3) pieces on the open loop's loop-1 transfer.
    Timing tRed{NAN, NAN}, tEig{NAN, NAN}, tEigV{NAN, NAN};
    {
      const StateSpace* G = qdr.findSystem(spec.openLoopTitle);
      const StateSpace Lg =
          loopFromOpenLoopSystem(selectOutputs(selectInputs(*G, {0, 1, 2}), {0, 1, 2})).L;
      const StateSpace L1 = loopAtATime(Lg, 1).L;
      tRed = timed(1, [&] { FrequencyEvaluator ev(L1); });
      tEig = timed(1, [&] { Eigen::EigenSolver<Eigen::MatrixXd> es(L1.A, false); });
      tEigV = timed(1, [&] { Eigen::EigenSolver<Eigen::MatrixXd> es(G->A, true); });
    }
    // Simulation.
    const Dataset* sds = inp.find(
        kSimulationKeyword, "Nominal 40 sec, 30 ft/s Wind Shear, Attitude Command (-2, 2, 2) deg");
    SimulationSpec ss;
    if (!sds || !parseSimulationDataset(*sds, qdr, tmp.string(), d, ss)) {
      std::fprintf(stderr, "%s", d.toString().c_str());
      return 1;
    }
    SimOptions so = ss.options;
    so.integrator.method = IntegratorOptions::Method::Exact;
    SimResult sr;
    const Timing tSim = timed(n >= 400 ? 1 : 3, [&] { sr = simulate(ss.scenario, so); });
    std::printf("  %5d %6d %6d %9.4fs %9.4fs %11.3fs %13.3fs %11.3fs   wall; closed loop %s\n", n,
                g.nstates(), lr.closedLoopStates, tRead.wall, tBuild.wall, tAn.wall, tAnEo.wall,
                tSim.wall, lr.closedLoopStable ? "stable" : "UNSTABLE");
    std::printf("  %5s %6s %6s %9.4fs %9.4fs %11.3fs %13.3fs %11.3fs   CPU (all threads)\n", "", "",
                "", tRead.cpu, tBuild.cpu, tAn.cpu, tAnEo.cpu, tSim.cpu);
    std::printf(
        "  %5s %6s %6s %10s %10s %11.3fs %13.3fs %12s   wall, per-piece path (before sharing)\n",
        "", "", "", "", "", tOld.wall, tOldEo.wall, "");
    std::printf("  %5s %6s %6s %10s %10s %11.3fs %13.3fs %12s   CPU, per-piece path\n", "", "", "",
                "", "", tOld.cpu, tOldEo.cpu, "");
    std::printf(
        "        one loop's pieces (CPU): reduction (balance + real Schur + block split) %.3f s, eigenvalues %.3f s, "
        "eigenvectors of the open loop %.3f s\n",
        tRed.cpu, tEig.cpu, tEigV.cpu);
    if (n == 200 && !noOctave) {
      const StateSpace* cl = qdr.findSystem("Closed-Loop Simulation");
      Eigen::MatrixXd u(sr.t.size(), cl->ninputs());
      for (int j = 0; j < cl->ninputs(); ++j) {
        auto it = ss.scenario.inputs.find(cl->inputs[j].name);
        for (Eigen::Index k = 0; k < sr.t.size(); ++k)
          u(k, j) = it == ss.scenario.inputs.end() ? 0.0 : it->second.value(sr.t(k));
      }
      bench::writeAscii(tmp / "T.txt", sr.t);
      bench::writeAscii(tmp / "U.txt", u);
      LinearSimResult foh;
      const double tFoh = timed(2, [&] { foh = simulateLinear(*cl, sr.t, u); }).cpu;
      const fs::path scripts =
          fs::path(MAXQ_SOURCE_DIR_FOR_BENCH) / "bench/octave";  // absolute: Octave runs in tmp
      std::printf("    running Octave (lsim, then freqresp on 200 points) ...\n");
      const std::string o1 = bench::runOctave(scripts, "flex_lsim('" + tmp.string() + "')", tmp);
      std::printf("    %s", o1.c_str());
      const std::string o2 =
          bench::runOctave(scripts, "flex_freq('" + tmp.string() + "', 200)", tmp);
      const double tl = bench::valueAfter(o1, "octave_lsim_cpu");
      const double tf = bench::valueAfter(o2, "octave_freqresp_per_point");
      const Eigen::MatrixXd yo = bench::readAscii(tmp / "Y_octave.txt");
      double err = NAN;
      if (yo.rows() == foh.y.rows() && yo.cols() == foh.y.cols())
        err = (yo - foh.y).cwiseAbs().maxCoeff() / std::max(1e-300, yo.cwiseAbs().maxCoeff());
      // MaxQ's own 3 x 3 loop response on the same kind of grid, for the per-point ratio.
      std::printf("    N = 200, Octave in the same run (closed loop %d states):\n", cl->nstates());
      std::printf(
          "      CPU times. lsim 40 s / 5 ms: Octave %.3f s, MaxQ FOH %.3f s (%.1fx), exact stepper with limits %.3f s (%.1fx);"
          " max |y_maxq - y_octave| / max |y| = %.2e\n",
          tl, tFoh, tl / tFoh, tSim.cpu, tl / tSim.cpu, err);
      std::printf(
          "      freqresp of the 3 x 3 loop channels: Octave %.3e s per point -> %.1f s for 25,000 points "
          "(MaxQ: 3 loops + 2 sigma sets, 25,000 points each, %.3f s)\n",
          tf, tf * 25000, tAn.cpu);
      if (std::isnan(tl) || std::isnan(tf))
        std::fprintf(stderr, "Octave output:\n%s\n%s\n", o1.c_str(), o2.c_str());
    }
    fs::remove_all(tmp);
  }
  return 0;
}
