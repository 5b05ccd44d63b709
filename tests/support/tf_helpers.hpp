// Test helpers: polynomials and a controllable-canonical realization of num/den, so loops from
// the literature can be written as transfer functions without depending on core/linear tf code.
#pragma once

#include <complex>
#include <vector>

#include "linear/state_space.hpp"

namespace maxq::test {

using Poly = std::vector<double>;  // descending powers, Matlab style

inline Poly conv(const Poly& a, const Poly& b) {
  Poly c(a.size() + b.size() - 1, 0.0);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}

inline std::complex<double> polyval(const Poly& p, std::complex<double> s) {
  std::complex<double> v = 0.0;
  for (double c : p) v = v * s + c;
  return v;
}

// num/den (deg num <= deg den) as A (companion, first row -a), B = e1, C, D.
inline StateSpace tfToSs(Poly num, Poly den) {
  const double lead = den[0];
  for (auto& c : den) c /= lead;
  for (auto& c : num) c /= lead;
  const int n = static_cast<int>(den.size()) - 1;
  Poly b(n + 1, 0.0);
  for (size_t i = 0; i < num.size(); ++i) b[n + 1 - num.size() + i] = num[i];
  const double d = b[0];
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n), B = Eigen::MatrixXd::Zero(n, 1), C(1, n);
  for (int j = 0; j < n; ++j) A(0, j) = -den[j + 1];
  for (int i = 1; i < n; ++i) A(i, i - 1) = 1.0;
  if (n > 0) B(0, 0) = 1.0;
  for (int j = 0; j < n; ++j) C(0, j) = b[j + 1] - d * den[j + 1];
  return makeStateSpace(A, B, C, Eigen::MatrixXd::Constant(1, 1, d));
}

}  // namespace maxq::test
