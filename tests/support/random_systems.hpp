// Seeded random systems for the linear-algebra tests (std::mt19937, never Eigen::Random).
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <random>
#include <string>

#include "linear/state_space.hpp"

namespace maxq::test {

inline Eigen::MatrixXd randomMatrix(std::mt19937& rng, int rows, int cols, double scale = 1.0) {
  std::normal_distribution<double> n(0.0, scale);
  Eigen::MatrixXd m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = n(rng);
  return m;
}

// A random system whose A has its eigenvalues shifted to the left half plane (max Re = -0.2),
// so frequency responses on the imaginary axis are well defined. Signals named "<title>.u1"...
inline StateSpace randomSystem(std::mt19937& rng, int n, int m, int p, const std::string& title,
                               bool feedthrough = true) {
  Eigen::MatrixXd A = randomMatrix(rng, n, n);
  if (n > 0) {
    const double shift = A.eigenvalues().real().maxCoeff() + 0.2;
    A -= shift * Eigen::MatrixXd::Identity(n, n);
  }
  Eigen::MatrixXd D = feedthrough ? randomMatrix(rng, p, m, 0.3) : Eigen::MatrixXd::Zero(p, m);
  StateSpace g = makeStateSpace(A, randomMatrix(rng, n, m), randomMatrix(rng, p, n), D, title);
  for (int i = 0; i < m; ++i) g.inputs[i].name = title + ".u" + std::to_string(i + 1);
  for (int i = 0; i < p; ++i) g.outputs[i].name = title + ".y" + std::to_string(i + 1);
  return g;
}

}  // namespace maxq::test
