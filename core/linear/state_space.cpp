#include "linear/state_space.hpp"

#include <sstream>

#include "common/diagnostics.hpp"

namespace maxq {

namespace {
std::string sizeText(const Eigen::MatrixXd& m) {
  std::ostringstream os;
  os << m.rows() << "x" << m.cols();
  return os.str();
}
void fillDefaults(std::vector<Signal>& list, int n, const char* prefix) {
  if (list.empty())
    for (int i = 0; i < n; ++i) list.push_back({prefix + std::to_string(i + 1), ""});
}
}  // namespace

bool StateSpace::consistent() const {
  const auto n = A.rows(), m = B.cols(), p = C.rows();
  return A.cols() == n && B.rows() == n && C.cols() == n && D.rows() == p && D.cols() == m &&
         static_cast<long>(states.size()) == n && static_cast<long>(inputs.size()) == m &&
         static_cast<long>(outputs.size()) == p;
}

void StateSpace::validate() {
  const auto n = A.rows(), m = B.cols(), p = C.rows();
  auto bad = [&](const char* name, const Eigen::MatrixXd& M, long r, long c) {
    std::ostringstream os;
    os << "system '" << title << "': matrix " << name << " is " << sizeText(M) << ", expected " << r
       << "x" << c << " (states " << n << ", inputs " << m << ", outputs " << p << ")";
    throw MaxqError(os.str());
  };
  if (A.cols() != n) bad("A", A, n, n);
  if (B.rows() != n) bad("B", B, n, m);
  if (C.cols() != n) bad("C", C, p, n);
  if (D.rows() != p || D.cols() != m) bad("D", D, p, m);
  fillDefaults(states, static_cast<int>(n), "x");
  fillDefaults(inputs, static_cast<int>(m), "u");
  fillDefaults(outputs, static_cast<int>(p), "y");
  auto badList = [&](const char* what, size_t have, long want) {
    std::ostringstream os;
    os << "system '" << title << "': " << have << " " << what << " names for " << want << " " << what;
    throw MaxqError(os.str());
  };
  if (static_cast<long>(states.size()) != n) badList("state", states.size(), n);
  if (static_cast<long>(inputs.size()) != m) badList("input", inputs.size(), m);
  if (static_cast<long>(outputs.size()) != p) badList("output", outputs.size(), p);
}

StateSpace makeStateSpace(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C,
                          Eigen::MatrixXd D, std::string title) {
  StateSpace s;
  s.title = std::move(title);
  s.A = std::move(A);
  s.B = std::move(B);
  s.C = std::move(C);
  s.D = std::move(D);
  s.validate();
  return s;
}

StateSpace staticGain(const Eigen::MatrixXd& K, std::string title) {
  return makeStateSpace(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, K.cols()),
                        Eigen::MatrixXd(K.rows(), 0), K, std::move(title));
}

int findSignal(const std::vector<Signal>& list, const std::string& name) {
  for (size_t i = 0; i < list.size(); ++i)
    if (list[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace maxq
