// Qt-free helpers shared by the tests and the benchmarks: deterministic test systems (reproducible
// in Octave, see bench/octave/mksys.m) and matrices in the ASCII layout of Octave's save/load -ascii.
//
// oracleModalSystem(n, m, p, seed): the benchmark system of the Octave-oracle notes (section 1.5).
// n/2 lightly damped modal pairs, wn = logspace(-2, 2, n/2), zeta = 0.01 + 0.2 u, hidden behind a
// dense similarity T = I + (2U - 1)/sqrt(n):
//   Ab = blkdiag([s_k wd_k; -wd_k s_k]),  s_k = -zeta_k wn_k,  wd_k = wn_k sqrt(1 - zeta_k^2)
//   A = T Ab T^-1 (n x n), B = 2U - 1 (n x m), C = 2U - 1 (p x n), D = 0 (p x m).
// Uniform numbers u come from minstd (x <- 16807 x mod (2^31 - 1), u = x / (2^31 - 1)), seeded with
// `seed`, drawn in the order zeta, T (column-major), B (column-major), C (column-major).
// n must be even.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "linear/state_space.hpp"

namespace maxq {

StateSpace oracleModalSystem(int n, int m, int p, unsigned seed);

namespace test {
// One row per line, blank-separated, 17 significant digits (Octave's save -ascii -double).
void writeAsciiMatrix(const std::string& path, const Eigen::MatrixXd& m);
// Reads what writeAsciiMatrix or Octave's save -ascii wrote; blank lines are skipped, short rows
// are padded with 0, an empty file gives 0 x 0.
Eigen::MatrixXd readAsciiMatrix(const std::string& path);
}  // namespace test

}  // namespace maxq
