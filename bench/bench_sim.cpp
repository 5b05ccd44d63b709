// bench_sim: 40 s simulation with output every 5 ms of the 100-state, 3-input, 3-output stable
// test system of docs/octave-oracle §1.5 (minstd seed 42), against Octave's lsim in the same run.
//
// The system is used as an already-closed loop P whose three inputs pass through saturation
// channels (v = sat(w)):
//   run "wide":  limits never reached -> the simulation is linear and is compared with lsim;
//   run "tight": limits on inputs 1 and 3 are hit (entries/exits located by the exact stepper and
//                by CVODE root finding); timed only (lsim has no saturation).
// Inputs: u1 = step 1 at 0, u2 = 0.5 sin(2 t), u3 = 1 - exp(-(t - 5)/0.5) from 5 s (smoothed step).
// Octave gets the inputs sampled on the grid (its lsim is FOH, so between samples it sees the
// linear interpolation of the analytic inputs; the difference is O(dt^2 u'') ~ 1e-6 relative).
// Also timed: maxq's exact-FOH linear simulation of the same sampled input (the lsim algorithm).
//
// Usage: bench_sim [--no-octave]. Octave: `octave-cli` on PATH or $MAXQ_OCTAVE.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

#include "bench_util.hpp"
#include "sim/linear_sim.hpp"
#include "sim/simulator.hpp"

using namespace maxq;
using bench::bestOf;
using bench::readAscii;
using bench::writeAscii;
using Eigen::MatrixXd;
using Eigen::VectorXd;
namespace fs = std::filesystem;

namespace {

struct Minstd {
  double x;
  double next() {
    x = std::fmod(16807.0 * x, 2147483647.0);
    return x / 2147483647.0;
  }
};

StateSpace oracleSystem() {
  const int n = 100, m = 3, p = 3, npair = n / 2;
  Minstd g{42.0};
  MatrixXd Ab = MatrixXd::Zero(n, n);
  std::vector<double> zeta(npair);
  for (int k = 0; k < npair; ++k) zeta[k] = 0.01 + 0.2 * g.next();
  for (int k = 0; k < npair; ++k) {
    const double wn = std::pow(10.0, -2.0 + 4.0 * k / (npair - 1));
    const double s = -zeta[k] * wn, wd = wn * std::sqrt(1 - zeta[k] * zeta[k]);
    Ab(2 * k, 2 * k) = s;
    Ab(2 * k, 2 * k + 1) = wd;
    Ab(2 * k + 1, 2 * k) = -wd;
    Ab(2 * k + 1, 2 * k + 1) = s;
  }
  MatrixXd T = MatrixXd::Identity(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) T(i, j) += (2 * g.next() - 1) / std::sqrt(double(n));
  const MatrixXd A = T * Ab * T.inverse();
  MatrixXd B(n, m), C(p, n);
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) B(i, j) = 2 * g.next() - 1;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < p; ++i) C(i, j) = 2 * g.next() - 1;
  return makeStateSpace(A, B, C, MatrixXd::Zero(p, m), "oracle 1.5 (n=100, 3x3)");
}

// P with inputs [w1..w3; v1..v3] and outputs [y1..y3; z1..z3], z = w, the plant driven by v.
StateSpace limitedPlant(const StateSpace& s) {
  StateSpace P;
  P.title = "P";
  P.A = s.A;
  P.B = MatrixXd::Zero(s.nstates(), 6);
  P.B.rightCols(3) = s.B;
  P.C = MatrixXd::Zero(6, s.nstates());
  P.C.topRows(3) = s.C;
  P.D = MatrixXd::Zero(6, 6);
  P.D.bottomLeftCorner(3, 3) = MatrixXd::Identity(3, 3);
  for (int i = 0; i < s.nstates(); ++i) P.states.push_back({"x" + std::to_string(i + 1), ""});
  for (int i = 1; i <= 3; ++i) P.inputs.push_back({"w" + std::to_string(i), ""});
  for (int i = 1; i <= 3; ++i) P.inputs.push_back({"v" + std::to_string(i), ""});
  for (int i = 1; i <= 3; ++i) P.outputs.push_back({"y" + std::to_string(i), ""});
  for (int i = 1; i <= 3; ++i) P.outputs.push_back({"z" + std::to_string(i), ""});
  P.validate();
  return P;
}

double relErr(const MatrixXd& a, const MatrixXd& ref) {
  if (a.rows() != ref.rows() || a.cols() != ref.cols()) return INFINITY;
  return (a - ref).cwiseAbs().maxCoeff() / std::max(1.0, ref.cwiseAbs().maxCoeff());
}

}  // namespace

int main(int argc, char** argv) {
  const bool noOctave = argc > 1 && std::string(argv[1]) == "--no-octave";
  const StateSpace sys = oracleSystem();
  const StateSpace P = limitedPlant(sys);
  const double tEnd = 40.0, dt = 0.005;
  const int N = 8001;

  std::map<std::string, InputSignal> inputs{{"w1", InputSignal::step(1.0, 0.0)},
                                            {"w2", InputSignal::sine(0.5, 2.0)},
                                            {"w3", InputSignal::lag(1.0, 5.0, 0.5)}};
  VectorXd t(N);
  MatrixXd u(N, 3);
  for (int k = 0; k < N; ++k) {
    t(k) = k * dt;
    u(k, 0) = inputs["w1"].value(t(k));
    u(k, 1) = inputs["w2"].value(t(k));
    u(k, 2) = inputs["w3"].value(t(k));
  }

  auto scenario = [&](double lim1, double lim3) {
    SimScenario sc;
    SimPhase ph;
    ph.plant = P;
    ph.limits = {{"u1", "z1", "v1", -lim1, lim1},
                 {"u2", "z2", "v2", -10, 10},
                 {"u3", "z3", "v3", -lim3, lim3}};
    sc.phases.push_back(ph);
    sc.inputs = inputs;
    sc.tEnd = tEnd;
    sc.record = {"y1", "y2", "y3"};
    return sc;
  };
  std::printf("bench_sim: %s, 40 s, output every 5 ms (%d rows), 3 saturation channels\n",
              sys.title.c_str(), N);

  struct Setting {
    const char* name;
    IntegratorOptions o;
  };
  IntegratorOptions exact, bdf8, bdf6, adams6, dense8;
  exact.method = IntegratorOptions::Method::Exact;
  bdf8.method = IntegratorOptions::Method::Bdf;
  bdf6.method = IntegratorOptions::Method::Bdf;
  dense8.method = IntegratorOptions::Method::Bdf;
  bdf6.relTol = 1e-6;
  bdf6.absTol = 1e-8;
  adams6 = bdf6;
  adams6.method = IntegratorOptions::Method::Adams;
  dense8.linearSolver = IntegratorOptions::LinearSolver::Dense;
  std::vector<Setting> settings{{"exact stepper (default)", exact},
                                {"BDF 1e-8/1e-10 Schur", bdf8},
                                {"BDF 1e-6/1e-8 Schur", bdf6},
                                {"Adams 1e-6/1e-8 Schur", adams6},
                                {"BDF 1e-8/1e-10 SUNDIALS dense LU", dense8}};
  std::vector<SimResult> wide;
  std::vector<double> wideTime;
  for (const auto& s : settings) {
    SimOptions o;
    o.integrator = s.o;
    o.outputInterval = dt;
    o.eventRows = false;
    const auto sc = scenario(100, 100);
    SimResult r;
    const double sec = bestOf(3, [&] { r = simulate(sc, o); });
    std::printf("  wide limits, %-38s %8.4f s  steps %6ld  rhs %6ld  jac %4ld  rows %ld\n", s.name,
                sec, r.stats.steps, r.stats.rhsEvals, r.stats.jacEvals, long(r.t.size()));
    wide.push_back(r);
    wideTime.push_back(sec);
  }
  for (const auto* s : {&settings[0], &settings[2]}) {
    SimOptions o;
    o.integrator = s->o;
    o.outputInterval = dt;
    const auto sc = scenario(0.8, 0.6);
    SimResult r;
    const double sec = bestOf(3, [&] { r = simulate(sc, o); });
    std::printf(
        "  tight limits (|u1|<=0.8, |u3|<=0.6), %s: %.4f s, %zu limit episodes, steps %ld\n",
        s->name, sec, r.limitEvents.size(), r.stats.steps);
    std::istringstream rep(r.limitReport());
    std::string line;
    for (int i = 0; i < 4 && std::getline(rep, line); ++i) std::printf("    %s\n", line.c_str());
  }
  LinearSimResult foh;
  const double fohSec = bestOf(3, [&] { foh = simulateLinear(sys, t, u); });
  std::printf("  exact FOH linear simulation (sampled input): %.4f s\n", fohSec);
  for (size_t i = 0; i < wide.size(); ++i)
    std::printf("  %-38s vs exact FOH: max rel diff %.2e\n", settings[i].name,
                relErr(wide[i].y, foh.y));

  if (noOctave) return 0;
  const fs::path dir = fs::temp_directory_path() / ("maxq_bench_sim_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  writeAscii(dir / "A.txt", sys.A);
  writeAscii(dir / "B.txt", sys.B);
  writeAscii(dir / "C.txt", sys.C);
  writeAscii(dir / "D.txt", sys.D);
  writeAscii(dir / "T.txt", t);
  writeAscii(dir / "U.txt", u);
  const std::string out = bench::runOctave(fs::path(MAXQ_SOURCE_DIR_FOR_BENCH) / "bench" / "octave",
                                           "sim_lsim('" + dir.string() + "')", dir);
  const double oct = bench::valueAfter(out, "octave_lsim_seconds");
  if (std::isnan(oct)) {
    std::fprintf(stderr, "bench_sim: Octave run failed:\n%s\n", out.c_str());
    return 1;
  }
  const MatrixXd yo = readAscii(dir / "Y_octave.txt");
  std::printf("  Octave lsim (best of 3): %.4f s\n", oct);
  std::printf("  exact FOH vs Octave lsim: max rel diff %.2e; speed-up %.1fx\n", relErr(foh.y, yo),
              oct / fohSec);
  for (size_t i = 0; i < wide.size(); ++i)
    std::printf("  %-38s vs Octave lsim: max rel diff %.2e; speed-up %.1fx\n", settings[i].name,
                relErr(wide[i].y, yo), oct / wideTime[i]);
  fs::remove_all(dir);
  return 0;
}
