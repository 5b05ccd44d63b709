// bench_example_sim: the example's 40 s closed-loop simulations (output every 5 ms, 8001 rows,
// 86 states, 24 limit channels) against Octave's lsim of the same closed loop, exported as the
// function m-file closedloop.m, in the same run.
//
// Runs the example's two batch files into a scratch folder first (not timed), then times
// simulate() on the parsed SIMULATION datasets (the dataset parse and the CSV writing are timed
// separately): the exact stepper (default) and CVODE BDF with the default tolerances. Octave
// gets the same four inputs (attitude-command steps and the 30 ft/s lagged gust) sampled on the
// 5 ms grid and runs lsim on ss(closedloop()) (best of 3, inside Octave: start-up excluded). No
// limit is reached in the example, so the limited closed loop is the linear one and the outputs
// must agree with lsim up to lsim's first-order hold of the lag input (O(dt^2), ~1e-6).
//
// Usage: bench_example_sim [--no-octave] [--out DIR]. Octave: `octave-cli` or $MAXQ_OCTAVE.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "io/inp_file.hpp"
#include "io/qdr_file.hpp"
#include "bench_util.hpp"
#include "project/sim_processor.hpp"
#include "sim/linear_sim.hpp"

namespace fs = std::filesystem;
using namespace maxq;
using bench::bestOf;
using bench::readAscii;
using bench::writeAscii;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// Max |a - b| over each column, relative to that column's max |b|; the worst column.
double relColumnErr(const MatrixXd& a, const MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return INFINITY;
  double worst = 0;
  for (Eigen::Index j = 0; j < a.cols(); ++j) {
    const double s = b.col(j).cwiseAbs().maxCoeff();
    if (s > 0) worst = std::max(worst, (a.col(j) - b.col(j)).cwiseAbs().maxCoeff() / s);
  }
  return worst;
}

struct Loaded {
  SimulationSpec spec;
  double parseSec = 0;
};

Loaded load(const fs::path& inp, const fs::path& qdr, const std::string& title) {
  Loaded l;
  Diagnostics d;
  const auto t0 = std::chrono::steady_clock::now();
  InpFile f = readInpFile(inp.string(), d);
  QdrFile q = QdrFile::load(qdr.string(), d);
  const Dataset* ds = f.find(kSimulationKeyword, title);
  if (!ds || !parseSimulationDataset(*ds, q, inp.parent_path().string(), d, l.spec)) {
    std::fprintf(stderr, "cannot load '%s':\n%s", title.c_str(), d.toString().c_str());
    std::exit(1);
  }
  l.parseSec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return l;
}

}  // namespace

int main(int argc, char** argv) {
  bool noOctave = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--no-octave") noOctave = true;
    if (a == "--out") ++i;
  }
  const fs::path tmp =
      fs::temp_directory_path() / ("maxq_bench_example_sim_" + std::to_string(::getpid()));
  if (!bench::runExampleBatches(MAXQ_SOURCE_DIR_FOR_BENCH, tmp)) return 1;
  struct Case {
    const char* inp;
    const char* qdr;
    const char* title;
  };
  const Case cases[] = {
      {"Multi-Eng-RLB.Inp", "Multi-Eng-RLB.Qdr",
       "Nominal 40 sec, 30 ft/s Wind Shear, Attitude Command (-2, 2, 2) deg"},
      {"Eng-Out-RLB.Inp", "Eng-Out-RLB.Qdr",
       "Engine 9 Failure at 8 sec, 30 ft/s Wind Shear, Attitude Command (-2, 2, 2) deg"}};
  std::printf("bench_example_sim: the example's SIMULATION datasets, 40 s, output every 5 ms\n");
  SimResult nominalExact;
  std::map<std::string, InputSignal> nominalInputs;
  double nominalExactSec = 0;
  for (const Case& c : cases) {
    Loaded l = load(tmp / c.inp, tmp / c.qdr, c.title);
    SimOptions exact = l.spec.options, bdf = l.spec.options;
    exact.integrator.method = IntegratorOptions::Method::Exact;
    bdf.integrator.method = IntegratorOptions::Method::Bdf;
    SimResult re, rb;
    const double te = bestOf(7, [&] { re = simulate(l.spec.scenario, exact); });
    const double tb = bestOf(3, [&] { rb = simulate(l.spec.scenario, bdf); });
    std::string csv;
    const double tc = bestOf(3, [&] { csv = simResultCsv(re); });
    std::printf("  %s\n", c.title);
    std::printf(
        "    %d states, %zu limit channels, %zu phases, %ld rows x %ld signals, %zu limit episodes\n",
        l.spec.scenario.phases[0].plant.nstates(), l.spec.scenario.phases[0].limits.size(),
        l.spec.scenario.phases.size(), long(re.t.size()), long(re.y.cols()), re.limitEvents.size());
    std::printf("    parse .Inp + load .Qdr + dataset: %.4f s;  CSV text (%.1f MB): %.4f s\n",
                l.parseSec, csv.size() / 1e6, tc);
    std::printf("    simulate, exact stepper:     %.4f s  (%ld steps)\n", te, re.stats.steps);
    std::printf("    simulate, CVODE BDF default: %.4f s  (%ld steps, %ld rhs)\n", tb,
                rb.stats.steps, rb.stats.rhsEvals);
    std::printf("    exact vs BDF: max column-relative difference %.2e\n",
                relColumnErr(rb.y, re.y));
    if (&c == &cases[0]) {
      nominalExact = re;
      nominalInputs = l.spec.scenario.inputs;
      nominalExactSec = te;
    }
  }
  if (noOctave) {
    fs::remove_all(tmp);
    return 0;
  }
  // Octave: lsim of closedloop.m on the sampled inputs.
  Diagnostics d;
  QdrFile q = QdrFile::load((tmp / "Multi-Eng-RLB.Qdr").string(), d);
  const StateSpace* cl = q.findSystem("Closed-Loop Simulation");
  if (!cl) return 1;
  const auto N = nominalExact.t.size();
  MatrixXd u(N, cl->ninputs());
  for (int j = 0; j < cl->ninputs(); ++j) {
    auto it = nominalInputs.find(cl->inputs[j].name);
    for (Eigen::Index k = 0; k < N; ++k)
      u(k, j) = it == nominalInputs.end() ? 0.0 : it->second.value(nominalExact.t(k));
  }
  writeAscii(tmp / "T.txt", nominalExact.t);
  writeAscii(tmp / "U.txt", u);
  // The same FOH algorithm in MaxQ (linear, no limits), for the accuracy comparison.
  LinearSimResult foh;
  const double fohSec = bestOf(3, [&] { foh = simulateLinear(*cl, nominalExact.t, u); });
  const std::string out = bench::runOctave(fs::path(MAXQ_SOURCE_DIR_FOR_BENCH) / "bench" / "octave",
                                           "example_lsim('" + tmp.string() + "')", tmp);
  const double oct = bench::valueAfter(out, "octave_lsim_seconds");
  if (std::isnan(oct)) {
    std::fprintf(stderr, "bench_example_sim: Octave run failed:\n%s\n", out.c_str());
    return 1;
  }
  const MatrixXd yo = readAscii(tmp / "Y_octave.txt");
  // Columns of the simulation are the closed loop's outputs by name.
  MatrixXd ysim(N, cl->noutputs());
  for (int j = 0; j < cl->noutputs(); ++j) {
    const int c = nominalExact.column(cl->outputs[j].name);
    ysim.col(j) = c >= 0 ? VectorXd(nominalExact.y.col(c)) : VectorXd::Zero(N);
  }
  std::printf(
      "  Octave lsim of closedloop.m (86 states, 4 inputs, 34 outputs, %ld points, best of 3): %.4f s\n",
      long(N), oct);
  std::printf(
      "  MaxQ exact FOH linear simulation of the same system and samples: %.4f s; vs Octave %.2e\n",
      fohSec, relColumnErr(foh.y, yo));
  std::printf(
      "  MaxQ limited exact simulation vs Octave lsim: max column-relative difference %.2e\n",
      relColumnErr(ysim, yo));
  std::printf("  speed-up of the limited exact simulation over Octave lsim: %.1fx\n",
              oct / nominalExactSec);
  fs::remove_all(tmp);
  return 0;
}
