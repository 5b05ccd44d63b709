#include "test_systems.hpp"

#include <cmath>
#include <vector>
#include <sstream>
#include <iomanip>
#include <fstream>
#include <random>

#include "analysis/frequency_response.hpp"
#include "common/diagnostics.hpp"

namespace maxq {

StateSpace oracleModalSystem(int n, int m, int p, unsigned seed) {
  if (n <= 0 || n % 2 != 0 || m <= 0 || p <= 0)
    throw MaxqError("oracleModalSystem: need even n > 0 and m, p > 0 (got n " + std::to_string(n) +
                    ", m " + std::to_string(m) + ", p " + std::to_string(p) + ")");
  std::minstd_rand0 gen(seed);
  auto u = [&gen] { return static_cast<double>(gen()) / 2147483647.0; };
  const int npair = n / 2;
  std::vector<double> wn = logspace(-2.0, 2.0, npair);
  Eigen::MatrixXd Ab = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < npair; ++k) {
    const double zeta = 0.01 + 0.2 * u();
    const double s = -zeta * wn[k], wd = wn[k] * std::sqrt(1.0 - zeta * zeta);
    Ab(2 * k, 2 * k) = s;
    Ab(2 * k, 2 * k + 1) = wd;
    Ab(2 * k + 1, 2 * k) = -wd;
    Ab(2 * k + 1, 2 * k + 1) = s;
  }
  Eigen::MatrixXd T(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      T(i, j) = (i == j ? 1.0 : 0.0) + (2.0 * u() - 1.0) / std::sqrt(double(n));
  Eigen::MatrixXd B(n, m), C(p, n);
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) B(i, j) = 2.0 * u() - 1.0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < p; ++i) C(i, j) = 2.0 * u() - 1.0;
  // A = T Ab T^-1  <=>  A^T = T^-T (T Ab)^T
  Eigen::MatrixXd A = T.transpose().partialPivLu().solve((T * Ab).transpose()).transpose();
  return makeStateSpace(A, B, C, Eigen::MatrixXd::Zero(p, m),
                        "modal n=" + std::to_string(n) + " seed=" + std::to_string(seed));
}

namespace test {

void writeAsciiMatrix(const std::string& path, const Eigen::MatrixXd& m) {
  std::ofstream out(path);
  out << std::setprecision(17) << std::scientific;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) out << ' ' << m(i, j);
    out << '\n';
  }
}

Eigen::MatrixXd readAsciiMatrix(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::vector<double> r;
    double v;
    while (ls >> v) r.push_back(v);
    if (!r.empty()) rows.push_back(r);
  }
  if (rows.empty()) return Eigen::MatrixXd(0, 0);
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()),
                    static_cast<Eigen::Index>(rows[0].size()));
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < rows[i].size() && j < rows[0].size(); ++j)
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
  return m;
}

}  // namespace test

}  // namespace maxq
