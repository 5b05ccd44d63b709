// Trim benchmark: a 200-row trajectory trim of the bundled example (the nominal vehicle of
// Multi-Eng-RLB.Inp, 24 effectors, rows interpolated over 60-84 s of the TRIM dataset's table),
// best of repeats, beside GNU Octave's qp on the same 200 normalized problems in the same run.
// Not a test; prints a table. Target (issue): under 50 ms for the 200 rows.
//   bench_trim [--out DIR]
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "bench_util.hpp"
#include "io/inp_file.hpp"
#include "project/trim_processor.hpp"
#include "project/vehicle_processors.hpp"
#include "vehicle/mixing_logic.hpp"
#include "vehicle/trim.hpp"
#include "vehicle/vehicle_model.hpp"

using namespace maxq;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  fs::path out = fs::temp_directory_path() / "bench_trim";
  for (int k = 1; k + 1 < argc; ++k)
    if (std::strcmp(argv[k], "--out") == 0) out = argv[k + 1];
  fs::create_directories(out);
  const fs::path src = MAXQ_SOURCE_DIR_FOR_BENCH;
  Diagnostics d;
  InpFile inp = readInpFile((src / "data/examples/multi-engine-rlb/Multi-Eng-RLB.Inp").string(), d);
  const Dataset* ds = inp.find(kTrimKeyword, "Trim at Max-Q, 9 Engines");
  TrimRun base;
  if (!ds || !runTrimDataset(*ds, inp, base, d)) {
    std::fprintf(stderr, "example trim failed:\n%s", d.toString().c_str());
    return 1;
  }
  // 200 rows between the table's first and last rows (linear interpolation of every column).
  const auto& T = base.request.rows;
  std::vector<std::vector<double>> rows;
  const int n = 200;
  for (int k = 0; k < n; ++k) {
    const double t = T.front()[0] + (T.back()[0] - T.front()[0]) * k / (n - 1);
    size_t i = 0;
    while (i + 2 < T.size() && T[i + 1][0] < t) ++i;
    const double f = (t - T[i][0]) / (T[i + 1][0] - T[i][0]);
    std::vector<double> r(T[i].size());
    for (size_t j = 0; j < r.size(); ++j) r[j] = T[i][j] + f * (T[i + 1][j] - T[i][j]);
    rows.push_back(r);
  }
  int feasible = 0;
  double sink = 0.0;
  const double sec = bench::bestOf(11, [&] {
    feasible = 0;
    for (const auto& r : rows) {
      const VehicleData v = trajectoryVehicle(base.vehicle, base.request.columns, r);
      const TrimResult tr = computeTrim(v, base.request.options);
      feasible += tr.feasible ? 1 : 0;
      sink += tr.effectors[0].value;
    }
  });
  // The same problems for Octave: N (3 x 24) and b per row, stacked.
  Eigen::MatrixXd Nall(3 * n, 24), ball(3 * n, 1);
  for (int k = 0; k < n; ++k) {
    const VehicleData v = trajectoryVehicle(base.vehicle, base.request.columns, rows[k]);
    const TrimResult tr = computeTrim(v, base.request.options);
    const Eigen::VectorXd S = effectorAuthority(v);
    const Eigen::MatrixXd BS = rigidEffectiveness(v).topRows(3) * S.asDiagonal();
    const Eigen::VectorXd rn = BS.rowwise().norm();
    const Eigen::Vector3d a0 = v.mass.inertiaTensor().ldlt().solve(tr.thrustMoment + tr.aeroMoment);
    Nall.middleRows(3 * k, 3) = rn.cwiseInverse().asDiagonal() * BS;
    ball.middleRows(3 * k, 3) = -(a0.array() / rn.array()).matrix();
  }
  bench::writeAscii(out / "N.txt", Nall);
  bench::writeAscii(out / "b.txt", ball);
  const std::string o = bench::runOctave(
      src / "bench/octave",
      "N = load('N.txt'); b = load('b.txt'); n = 24; lb = -ones(n,1); ub = ones(n,1); best = inf; "
      "for rep = 1:3, t0 = tic; for k = 1:200, r = 3*k-2:3*k; "
      "[z, obj, info] = qp(zeros(n,1), eye(n), zeros(n,1), N(r,:), b(r), lb, ub); end; "
      "best = min(best, toc(t0)); end; printf('octave_qp_s %.6f\\n', best);",
      out);
  const double oct = bench::valueAfter(o, "octave_qp_s");
  std::printf("Trim benchmark (example, 24 effectors; best of 11)\n");
  std::printf("%-52s %10s\n", "case", "ms");
  std::printf("%-52s %10.3f\n", "200-row trajectory trim (MaxQ, incl. authority)", 1e3 * sec);
  std::printf("%-52s %10.3f\n", "per row", 1e3 * sec / n);
  if (std::isfinite(oct)) {
    std::printf("%-52s %10.3f\n", "Octave qp, same 200 problems (trim only)", 1e3 * oct);
    std::printf("ratio Octave / MaxQ: %.1fx\n", oct / sec);
  } else {
    std::printf("Octave did not run: %s\n", o.c_str());
  }
  std::printf("%d of %d rows feasible (checksum %g)\n", feasible, n, sink);
  return 0;
}
