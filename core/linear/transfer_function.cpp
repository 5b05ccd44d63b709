#include "linear/transfer_function.hpp"

#include <sstream>

#include "common/diagnostics.hpp"

namespace maxq {

std::vector<double> trimLeadingZeros(const std::vector<double>& p) {
  size_t k = 0;
  while (k < p.size() && p[k] == 0.0) ++k;
  return std::vector<double>(p.begin() + static_cast<long>(k), p.end());
}

int TransferFunction::numDegree() const {
  return static_cast<int>(trimLeadingZeros(num).size()) - 1;
}
int TransferFunction::denDegree() const {
  return static_cast<int>(trimLeadingZeros(den).size()) - 1;
}
bool TransferFunction::proper() const { return denDegree() >= 0 && numDegree() <= denDegree(); }

namespace {
std::complex<double> horner(const std::vector<double>& p, std::complex<double> s) {
  std::complex<double> v = 0.0;
  for (double c : p) v = v * s + c;
  return v;
}
std::string polyText(const std::vector<double>& p) {
  std::ostringstream os;
  os << "[";
  for (size_t i = 0; i < p.size(); ++i) os << (i ? " " : "") << p[i];
  os << "]";
  return os.str();
}
}  // namespace

std::complex<double> TransferFunction::evaluate(std::complex<double> s) const {
  return horner(num, s) / horner(den, s);
}

std::string realizationProblem(const TransferFunction& tf, const std::string& name) {
  const std::string who = "transfer function '" + name + "'";
  const int n = tf.denDegree(), m = tf.numDegree();
  if (n < 0) return who + ": the denominator " + polyText(tf.den) + " is zero";
  if (m > n) {
    std::ostringstream os;
    os << who << " is improper: numerator degree " << m << " > denominator degree " << n
       << " (numerator " << polyText(tf.num) << ", denominator " << polyText(tf.den) << ")";
    return os.str();
  }
  return {};
}

StateSpace realize(const TransferFunction& tf, const std::string& name) {
  if (std::string why = realizationProblem(tf, name); !why.empty()) throw MaxqError(why);
  const std::vector<double> den = trimLeadingZeros(tf.den);
  std::vector<double> num = trimLeadingZeros(tf.num);
  const int n = static_cast<int>(den.size()) - 1;
  const int m = static_cast<int>(num.size()) - 1;
  // Normalise: monic denominator, numerator padded to n+1 coefficients.
  const double d0 = den[0];
  Eigen::VectorXd a(n + 1), b = Eigen::VectorXd::Zero(n + 1);
  for (int k = 0; k <= n; ++k) a[k] = den[k] / d0;
  for (int k = 0; k <= m; ++k) b[n - m + k] = num[k] / d0;

  StateSpace g;
  g.title = name;
  g.A = Eigen::MatrixXd::Zero(n, n);
  g.B = Eigen::MatrixXd::Zero(n, 1);
  g.C = Eigen::MatrixXd::Zero(1, n);
  g.D = Eigen::MatrixXd::Constant(1, 1, b[0]);
  for (int k = 0; k < n; ++k) {
    g.A(0, k) = -a[k + 1];
    g.C(0, k) = b[k + 1] - b[0] * a[k + 1];
    if (k + 1 < n) g.A(k + 1, k) = 1.0;
  }
  if (n > 0) g.B(0, 0) = 1.0;
  const std::string prefix = name.empty() ? "" : name + ".";
  for (int k = 0; k < n; ++k) g.states.push_back({prefix + "x" + std::to_string(k + 1), ""});
  g.inputs.push_back({name.empty() ? "u" : prefix + "u", ""});
  g.outputs.push_back({name.empty() ? "y" : prefix + "y", ""});
  g.validate();
  return g;
}

Eigen::MatrixXcd evaluate(const StateSpace& g, std::complex<double> s) {
  const int n = g.nstates();
  Eigen::MatrixXcd D = g.D.cast<std::complex<double>>();
  if (n == 0) return D;
  Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(n, n) - g.A.cast<std::complex<double>>();
  Eigen::MatrixXcd X = M.partialPivLu().solve(g.B.cast<std::complex<double>>());
  return g.C.cast<std::complex<double>>() * X + D;
}

}  // namespace maxq
