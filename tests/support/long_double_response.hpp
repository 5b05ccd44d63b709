// Reference frequency response for accuracy tests: C (jw I - A)^-1 B + D of a SISO system by a
// partial-pivoting LU of (jw I - A) in std::complex<long double> (64-bit mantissa on x86-64),
// O(n^3) per point: independent of the Schur and Hessenberg engines under test.
#pragma once

#include <complex>
#include <utility>
#include <vector>

#include "linear/state_space.hpp"

namespace maxq::test {

inline std::complex<long double> longDoubleResponse(const StateSpace& s, double w) {
  using cld = std::complex<long double>;
  const int n = s.nstates();
  const auto at = [n](int i, int j) {
    return static_cast<size_t>(i) * static_cast<size_t>(n) + static_cast<size_t>(j);
  };
  std::vector<cld> M(static_cast<size_t>(n) * n), x(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) M[at(i, j)] = -static_cast<long double>(s.A(i, j));
    M[at(i, i)] += cld(0.0L, w);
    x[static_cast<size_t>(i)] = static_cast<long double>(s.B(i, 0));
  }
  for (int k = 0; k < n; ++k) {
    int piv = k;
    for (int i = k + 1; i < n; ++i)
      if (std::abs(M[at(i, k)]) > std::abs(M[at(piv, k)])) piv = i;
    if (piv != k) {
      for (int j = 0; j < n; ++j) std::swap(M[at(k, j)], M[at(piv, j)]);
      std::swap(x[static_cast<size_t>(k)], x[static_cast<size_t>(piv)]);
    }
    const cld p = M[at(k, k)];
    for (int i = k + 1; i < n; ++i) {
      const cld l = M[at(i, k)] / p;
      if (l == cld(0.0L)) continue;
      for (int j = k; j < n; ++j) M[at(i, j)] -= l * M[at(k, j)];
      x[static_cast<size_t>(i)] -= l * x[static_cast<size_t>(k)];
    }
  }
  for (int i = n - 1; i >= 0; --i) {
    cld acc = x[static_cast<size_t>(i)];
    for (int j = i + 1; j < n; ++j) acc -= M[at(i, j)] * x[static_cast<size_t>(j)];
    x[static_cast<size_t>(i)] = acc / M[at(i, i)];
  }
  cld g = static_cast<long double>(s.D(0, 0));
  for (int j = 0; j < n; ++j) g += static_cast<long double>(s.C(0, j)) * x[static_cast<size_t>(j)];
  return g;
}

}  // namespace maxq::test
