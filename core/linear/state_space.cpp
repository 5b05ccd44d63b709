#include "linear/state_space.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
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
    os << "system '" << title << "': " << have << " " << what << " names for " << want << " "
       << what;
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

// ---- block-diagram operations ----

namespace {

std::string quoted(const StateSpace& g) { return "'" + g.title + "'"; }

std::string plural(long n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

// Copies of the arguments, validated (fills default signal names) so the operations can rely on
// consistent sizes and signal lists.
StateSpace checked(const StateSpace& g) {
  StateSpace c = g;
  c.validate();
  return c;
}

Eigen::MatrixXd blockDiag(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(a.rows() + b.rows(), a.cols() + b.cols());
  m.topLeftCorner(a.rows(), a.cols()) = a;
  m.bottomRightCorner(b.rows(), b.cols()) = b;
  return m;
}

template <class T>
std::vector<T> concat(const std::vector<T>& a, const std::vector<T>& b) {
  std::vector<T> r = a;
  r.insert(r.end(), b.begin(), b.end());
  return r;
}

}  // namespace

StateSpace series(const StateSpace& g1in, const StateSpace& g2in) {
  const StateSpace g1 = checked(g1in), g2 = checked(g2in);
  if (g1.noutputs() != g2.ninputs()) {
    std::ostringstream os;
    os << "series: " << quoted(g1) << " has " << plural(g1.noutputs(), "output") << " but "
       << quoted(g2) << " has " << plural(g2.ninputs(), "input");
    throw MaxqError(os.str());
  }
  const int n1 = g1.nstates(), n2 = g2.nstates();
  StateSpace r;
  r.title = g1.title + " -> " + g2.title;
  r.A = Eigen::MatrixXd::Zero(n1 + n2, n1 + n2);
  r.A.topLeftCorner(n1, n1) = g1.A;
  r.A.bottomLeftCorner(n2, n1) = g2.B * g1.C;
  r.A.bottomRightCorner(n2, n2) = g2.A;
  r.B.resize(n1 + n2, g1.ninputs());
  r.B.topRows(n1) = g1.B;
  r.B.bottomRows(n2) = g2.B * g1.D;
  r.C.resize(g2.noutputs(), n1 + n2);
  r.C.leftCols(n1) = g2.D * g1.C;
  r.C.rightCols(n2) = g2.C;
  r.D = g2.D * g1.D;
  r.states = concat(g1.states, g2.states);
  r.inputs = g1.inputs;
  r.outputs = g2.outputs;
  return r;
}

StateSpace parallel(const StateSpace& g1in, const StateSpace& g2in) {
  const StateSpace g1 = checked(g1in), g2 = checked(g2in);
  if (g1.ninputs() != g2.ninputs() || g1.noutputs() != g2.noutputs()) {
    std::ostringstream os;
    os << "parallel: " << quoted(g1) << " has " << plural(g1.ninputs(), "input") << " and "
       << plural(g1.noutputs(), "output") << " but " << quoted(g2) << " has "
       << plural(g2.ninputs(), "input") << " and " << plural(g2.noutputs(), "output");
    throw MaxqError(os.str());
  }
  StateSpace r;
  r.title = g1.title + " + " + g2.title;
  r.A = blockDiag(g1.A, g2.A);
  r.B.resize(g1.nstates() + g2.nstates(), g1.ninputs());
  r.B << g1.B, g2.B;
  r.C.resize(g1.noutputs(), g1.nstates() + g2.nstates());
  r.C << g1.C, g2.C;
  r.D = g1.D + g2.D;
  r.states = concat(g1.states, g2.states);
  r.inputs = g1.inputs;
  r.outputs = g1.outputs;
  return r;
}

StateSpace feedback(const StateSpace& gin, const StateSpace& hin, double sign) {
  const StateSpace g = checked(gin), h = checked(hin);
  if (h.ninputs() != g.noutputs() || h.noutputs() != g.ninputs()) {
    std::ostringstream os;
    os << "feedback: " << quoted(g) << " has " << plural(g.ninputs(), "input") << " and "
       << plural(g.noutputs(), "output") << " but the feedback path " << quoted(h) << " has "
       << plural(h.ninputs(), "input") << " and " << plural(h.noutputs(), "output") << " (it needs "
       << g.noutputs() << " inputs and " << g.ninputs() << " outputs)";
    throw MaxqError(os.str());
  }
  const int ng = g.nstates(), nh = h.nstates(), m = g.ninputs(), p = g.noutputs();
  // y_g = Cg x_g + Dg u_g, u_g = r + s (Ch x_h + Dh y_g)
  //   => (I - s Dg Dh) y_g = Cg x_g + s Dg Ch x_h + Dg r.
  const Eigen::MatrixXd loop = Eigen::MatrixXd::Identity(p, p) - sign * g.D * h.D;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(loop);
  const double rc = p == 0 ? 1.0 : lu.rcond();
  if (!(rc > 1e3 * std::numeric_limits<double>::epsilon())) {
    std::ostringstream os;
    os << "feedback: algebraic loop is singular (I - sign*D_g*D_h is not invertible, rcond="
       << std::setprecision(3) << rc << ") for " << quoted(g) << " with " << quoted(h) << ", sign "
       << sign;
    throw MaxqError(os.str());
  }
  Eigen::MatrixXd yx(p, ng + nh);  // y_g as a function of [x_g; x_h]
  yx << g.C, sign * g.D * h.C;
  const Eigen::MatrixXd Cy = lu.solve(yx);
  const Eigen::MatrixXd Dy = lu.solve(g.D);
  Eigen::MatrixXd Cu = sign * h.D * Cy;  // u_g as a function of [x; r]
  Cu.rightCols(nh) += sign * h.C;
  const Eigen::MatrixXd Du = Eigen::MatrixXd::Identity(m, m) + sign * h.D * Dy;

  StateSpace r;
  r.title = g.title + " with feedback " + h.title;
  r.A = blockDiag(g.A, h.A);
  r.A.topRows(ng) += g.B * Cu;
  r.A.bottomRows(nh) += h.B * Cy;
  r.B.resize(ng + nh, m);
  r.B << g.B * Du, h.B * Dy;
  r.C = Cy;
  r.D = Dy;
  r.states = concat(g.states, h.states);
  r.inputs = g.inputs;
  r.outputs = g.outputs;
  return r;
}

StateSpace feedback(const StateSpace& g, const Eigen::MatrixXd& K, double sign) {
  StateSpace k = staticGain(K, "K");
  return feedback(g, k, sign);
}

StateSpace append(const StateSpace& g1, const StateSpace& g2) { return append({g1, g2}); }

StateSpace append(const std::vector<StateSpace>& systems) {
  int n = 0, m = 0, p = 0;
  std::vector<StateSpace> gs;
  gs.reserve(systems.size());
  for (const auto& s : systems) {
    gs.push_back(checked(s));
    n += gs.back().nstates();
    m += gs.back().ninputs();
    p += gs.back().noutputs();
  }
  StateSpace r;
  r.A = Eigen::MatrixXd::Zero(n, n);
  r.B = Eigen::MatrixXd::Zero(n, m);
  r.C = Eigen::MatrixXd::Zero(p, n);
  r.D = Eigen::MatrixXd::Zero(p, m);
  int i = 0, j = 0, k = 0;
  for (const auto& g : gs) {
    const int gn = g.nstates(), gm = g.ninputs(), gp = g.noutputs();
    r.A.block(i, i, gn, gn) = g.A;
    r.B.block(i, j, gn, gm) = g.B;
    r.C.block(k, i, gp, gn) = g.C;
    r.D.block(k, j, gp, gm) = g.D;
    i += gn;
    j += gm;
    k += gp;
    r.title += (r.title.empty() ? "" : ", ") + g.title;
    r.states.insert(r.states.end(), g.states.begin(), g.states.end());
    r.inputs.insert(r.inputs.end(), g.inputs.begin(), g.inputs.end());
    r.outputs.insert(r.outputs.end(), g.outputs.begin(), g.outputs.end());
  }
  return r;
}

namespace {
void checkIndices(const char* op, const StateSpace& g, const std::vector<int>& idx, int count,
                  const char* what) {
  for (int i : idx)
    if (i < 0 || i >= count) {
      std::ostringstream os;
      os << op << ": " << quoted(g) << " has " << plural(count, what) << ", " << what << " "
         << i + 1 << " does not exist (0-based index " << i << ")";
      throw MaxqError(os.str());
    }
}
}  // namespace

StateSpace selectInputs(const StateSpace& gin, const std::vector<int>& inputs) {
  const StateSpace g = checked(gin);
  checkIndices("selectInputs", g, inputs, g.ninputs(), "input");
  StateSpace r = g;
  const int k = static_cast<int>(inputs.size());
  r.B.resize(g.nstates(), k);
  r.D.resize(g.noutputs(), k);
  r.inputs.clear();
  for (int j = 0; j < k; ++j) {
    r.B.col(j) = g.B.col(inputs[j]);
    r.D.col(j) = g.D.col(inputs[j]);
    r.inputs.push_back(g.inputs[inputs[j]]);
  }
  return r;
}

StateSpace selectOutputs(const StateSpace& gin, const std::vector<int>& outputs) {
  const StateSpace g = checked(gin);
  checkIndices("selectOutputs", g, outputs, g.noutputs(), "output");
  StateSpace r = g;
  const int k = static_cast<int>(outputs.size());
  r.C.resize(k, g.nstates());
  r.D.resize(k, g.ninputs());
  r.outputs.clear();
  for (int i = 0; i < k; ++i) {
    r.C.row(i) = g.C.row(outputs[i]);
    r.D.row(i) = g.D.row(outputs[i]);
    r.outputs.push_back(g.outputs[outputs[i]]);
  }
  return r;
}

StateSpace scaleInputs(const StateSpace& gin, const Eigen::VectorXd& scale) {
  StateSpace r = checked(gin);
  if (scale.size() != r.ninputs()) {
    std::ostringstream os;
    os << "scaleInputs: " << quoted(r) << " has " << plural(r.ninputs(), "input") << " but "
       << plural(scale.size(), "scale factor") << " were given";
    throw MaxqError(os.str());
  }
  r.B = r.B * scale.asDiagonal();
  r.D = r.D * scale.asDiagonal();
  return r;
}

StateSpace scaleOutputs(const StateSpace& gin, const Eigen::VectorXd& scale) {
  StateSpace r = checked(gin);
  if (scale.size() != r.noutputs()) {
    std::ostringstream os;
    os << "scaleOutputs: " << quoted(r) << " has " << plural(r.noutputs(), "output") << " but "
       << plural(scale.size(), "scale factor") << " were given";
    throw MaxqError(os.str());
  }
  r.C = scale.asDiagonal() * r.C;
  r.D = scale.asDiagonal() * r.D;
  return r;
}

}  // namespace maxq
