// The poles of a system as a table (what a "damp" command prints): each eigenvalue p of A with
//
//   wn   = |p|              natural frequency (rad/s)
//   zeta = -Re(p) / |p|     damping ratio (1 for a stable real pole, < 0 when unstable;
//                           NaN for p = 0, where neither is defined)
//
// sorted by wn ascending; poles of equal |p| (a complex pair) by imaginary part descending, so
// a pair reads +j then -j. For s^2 + 2 zeta wn s + wn^2 both rows give (wn, zeta).
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <vector>

namespace maxq {

struct PoleRow {
  std::complex<double> pole;
  double wn = 0.0;    // rad/s
  double zeta = 0.0;  // NaN when wn == 0
};

// One row per entry of `poles` (size n), sorted as above.
std::vector<PoleRow> poleTable(const Eigen::VectorXcd& poles);

}  // namespace maxq
