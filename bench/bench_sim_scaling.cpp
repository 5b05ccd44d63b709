// bench_sim_scaling: how the simulators scale with the number of states when limits are hit.
// A random stable loop of n states (seeded std::mt19937, eigenvalues shifted to Re <= -0.2) with
// two saturating channels z = w - C x (limits +-0.5), driven by a sine and a step; 40 s, output
// every 5 ms; 18 limit episodes visit several saturation modes. Times the exact stepper and CVODE
// BDF (defaults) once each per n. No Octave counterpart (lsim has no saturation).
//
// Usage: bench_sim_scaling [--out DIR] (--out is ignored).
#include <cstdio>
#include <random>
#include <set>

#include "bench_util.hpp"
#include "sim/simulator.hpp"

using namespace maxq;

namespace {

SimScenario loop(int n) {
  std::mt19937 rng(1);
  std::normal_distribution<double> nd(0, 1);
  Eigen::MatrixXd A(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) A(i, j) = nd(rng) / std::sqrt(double(n));
  A -= (A.eigenvalues().real().maxCoeff() + 0.2) * Eigen::MatrixXd::Identity(n, n);
  StateSpace P;
  P.title = "random loop";
  P.A = A;
  P.B = Eigen::MatrixXd::Zero(n, 4);
  P.C = Eigen::MatrixXd::Zero(4, n);
  P.D = Eigen::MatrixXd::Zero(4, 4);
  for (int i = 0; i < n; ++i) {
    P.B(i, 2) = nd(rng);
    P.B(i, 3) = nd(rng);
    P.C(0, i) = nd(rng) / n;
    P.C(1, i) = nd(rng) / n;
  }
  P.C.row(2) = -P.C.row(0);
  P.C.row(3) = -P.C.row(1);
  P.D(2, 0) = P.D(3, 1) = 1.0;
  for (int i = 0; i < n; ++i) P.states.push_back({"x" + std::to_string(i), ""});
  P.inputs = {{"w1", ""}, {"w2", ""}, {"v1", ""}, {"v2", ""}};
  P.outputs = {{"y1", ""}, {"y2", ""}, {"z1", ""}, {"z2", ""}};
  SimScenario sc;
  SimPhase ph;
  ph.plant = P;
  ph.limits = {{"a", "z1", "v1", -0.5, 0.5}, {"b", "z2", "v2", -0.5, 0.5}};
  sc.phases.push_back(ph);
  sc.inputs["w1"] = InputSignal::sine(1.0, 1.3);
  sc.inputs["w2"] = InputSignal::step(0.8, 1.0);
  sc.tEnd = 40.0;
  sc.record = {"y1", "y2", "v1", "v2"};
  return sc;
}

}  // namespace

int main() {
  std::printf("bench_sim_scaling: random loop, 2 saturating channels, 40 s, output every 5 ms\n");
  std::printf(
      "| n | limit episodes | modes visited | exact stepper | CVODE BDF | exact vs BDF |\n|---|---|---|---|---|---|\n");
  for (int n : {50, 100, 200, 400}) {
    const SimScenario sc = loop(n);
    SimOptions ex, bdf;
    ex.outputInterval = bdf.outputInterval = 0.005;
    ex.integrator.method = IntegratorOptions::Method::Exact;
    bdf.integrator.method = IntegratorOptions::Method::Bdf;
    SimResult a, b;
    const double te = bench::bestOf(1, [&] { a = simulate(sc, ex); });
    const double tb = bench::bestOf(1, [&] { b = simulate(sc, bdf); });
    // Modes visited: the distinct sets of saturated channels over the run.
    std::set<std::pair<int, int>> modes{{0, 0}};
    for (Eigen::Index k = 0; k < a.t.size(); ++k)
      modes.insert({a.y(k, 2) >= 0.5    ? 1
                    : a.y(k, 2) <= -0.5 ? -1
                                        : 0,
                    a.y(k, 3) >= 0.5    ? 1
                    : a.y(k, 3) <= -0.5 ? -1
                                        : 0});
    const double diff = a.t.size() == b.t.size()
                            ? (a.y - b.y).cwiseAbs().maxCoeff() / b.y.cwiseAbs().maxCoeff()
                            : NAN;
    std::printf("| %d | %zu | %zu | %.3f s | %.3f s | %.1e |\n", n, a.limitEvents.size(),
                modes.size(), te, tb, diff);
  }
  return 0;
}
