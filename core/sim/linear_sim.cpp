#include "sim/linear_sim.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <iomanip>
#include <sstream>
#include <unsupported/Eigen/MatrixFunctions>

#include "common/demand.hpp"
#include "common/diagnostics.hpp"
#include "sim/simulator.hpp"

namespace maxq {

void LinearSimOptions::validate() const {
  if (method == Method::Cvode) integrator.validate();
}

FohStep fohDiscretize(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double h) {
  const auto n = A.rows(), m = B.cols();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 2 * m, n + 2 * m);
  M.topLeftCorner(n, n) = A * h;
  M.block(0, n, n, m) = B * h;
  M.block(n, n + m, m, m) = Eigen::MatrixXd::Identity(m, m);
  const Eigen::MatrixXd E = M.exp();
  return {E.topLeftCorner(n, n), E.block(0, n, n, m), E.block(0, n + m, n, m)};
}

LinearSimResult simulateLinear(const StateSpace& sysIn, const Eigen::VectorXd& t,
                               const Eigen::MatrixXd& u, const LinearSimOptions& opt,
                               const Eigen::VectorXd& x0In) {
  opt.validate();
  StateSpace sys = sysIn;
  if (!sys.consistent()) sys.validate();
  const auto N = t.size(), n = sys.A.rows(), m = sys.B.cols(), p = sys.C.rows();
  const std::string who = "linear simulation of '" + sys.title + "'";
  if (N < 1) throw MaxqError(who + ": no time points");
  if (u.rows() != N || u.cols() != m) {
    std::ostringstream os;
    os << who << ": input table is " << u.rows() << "x" << u.cols() << " but the system has " << m
       << " inputs and there are " << N << " time points (expected " << N << "x" << m << ")";
    throw MaxqError(os.str());
  }
  for (Eigen::Index k = 0; k < N; ++k) {
    if (!std::isfinite(t(k)) || (k && !(t(k) - t(k - 1) > 1e-12 * std::max(1.0, std::abs(t(k)))))) {
      std::ostringstream os;
      os << std::setprecision(17) << who << ": time point " << k + 1 << " (t = " << t(k)
         << ") must be finite and after the previous one by more than 1e-12*max(1,|t|)";
      throw MaxqError(os.str());
    }
  }
  // Both methods reject what CVODE, the margins and the plots reject.
  const std::pair<const char*, const Eigen::MatrixXd*> matrices[] = {
      {"A", &sys.A}, {"B", &sys.B}, {"C", &sys.C}, {"D", &sys.D}};
  for (const auto& [name, M] : matrices) {
    if (M->allFinite()) continue;
    for (Eigen::Index i = 0; i < M->rows(); ++i)
      for (Eigen::Index j = 0; j < M->cols(); ++j)
        if (!std::isfinite((*M)(i, j))) {
          std::ostringstream os;
          os << who << ": matrix " << name << " has a non-finite entry (" << (*M)(i, j)
             << ") at row " << i + 1 << ", column " << j + 1
             << "; a system with NaN or Inf entries cannot be simulated";
          throw MaxqError(os.str());
        }
  }
  if (!u.allFinite())
    throw MaxqError(who + ": the input table contains a value that is not finite");
  Eigen::VectorXd x0 = x0In.size() ? x0In : Eigen::VectorXd::Zero(n);
  if (x0.size() != n)
    throw MaxqError(who + ": initial state has " + std::to_string(x0.size()) + " values for " +
                    std::to_string(n) + " states");

  LinearSimResult r;
  r.t = t;
  r.y.resize(N, p);
  if (opt.keepStates) r.x.resize(N, n);

  if (opt.method == LinearSimOptions::Method::ExactFoh || n == 0) {
    Eigen::VectorXd x = x0, xn(n);
    FohStep step;
    double hCached = -1.0;
    const Eigen::MatrixXd uT = u.transpose();  // columns = samples (contiguous)
    Eigen::MatrixXd Y(p, N);
    for (Eigen::Index k = 0; k < N; ++k) {
      Y.col(k).noalias() = sys.C * x;
      Y.col(k).noalias() += sys.D * uT.col(k);
      if (opt.keepStates) r.x.row(k) = x.transpose();
      if (k + 1 == N) break;
      const double h = t(k + 1) - t(k);
      if (n > 0) {
        if (!(std::abs(h - hCached) <= 1e-10 * h)) {
          step = fohDiscretize(sys.A, sys.B, h);
          hCached = h;
        }
        xn.noalias() = step.Phi * x;
        xn.noalias() += step.G1 * uT.col(k);
        xn.noalias() += step.G2 * (uT.col(k + 1) - uT.col(k));
        x.swap(xn);
      }
    }
    r.y = Y.transpose();
    return r;
  }

  // CVODE path: one phase, no limits, one table per input, outputs at the samples.
  // Signals by position: internal names, so duplicate names in the user's system do not matter.
  for (Eigen::Index i = 0; i < n; ++i)
    sys.states[static_cast<size_t>(i)] = {"x" + std::to_string(i), ""};
  for (Eigen::Index j = 0; j < m; ++j)
    sys.inputs[static_cast<size_t>(j)] = {"u" + std::to_string(j), ""};
  for (Eigen::Index i = 0; i < p; ++i)
    sys.outputs[static_cast<size_t>(i)] = {"y" + std::to_string(i), ""};
  SimScenario sc;
  SimPhase ph;
  ph.plant = sys;
  ph.startTime = t(0);
  for (Eigen::Index i = 0; i < n; ++i)
    ph.initialStates[sys.states[static_cast<size_t>(i)].name] = x0(i);
  sc.phases.push_back(ph);
  std::vector<double> tt(t.data(), t.data() + N);
  for (Eigen::Index j = 0; j < m; ++j) {
    std::vector<double> col(static_cast<size_t>(N));
    for (Eigen::Index k = 0; k < N; ++k) col[static_cast<size_t>(k)] = u(k, j);
    sc.inputs[sys.inputs[static_cast<size_t>(j)].name] = InputSignal::table(tt, col);
  }
  for (const auto& o : sys.outputs) sc.record.push_back(o.name);
  if (N == 1) {
    r.y = (sys.C * x0 + sys.D * u.row(0).transpose()).transpose();
    if (opt.keepStates) r.x.row(0) = x0.transpose();
    return r;
  }
  sc.tEnd = t(N - 1);
  SimOptions so;
  so.integrator = opt.integrator;
  so.outputTimes = tt;
  so.eventRows = false;
  // States are recorded through an augmented output map when asked.
  if (opt.keepStates) {
    StateSpace aug = sys;
    aug.C.conservativeResize(p + n, n);
    aug.C.bottomRows(n) = Eigen::MatrixXd::Identity(n, n);
    aug.D.conservativeResize(p + n, m);
    aug.D.bottomRows(n).setZero();
    for (Eigen::Index i = 0; i < n; ++i) {
      aug.outputs.push_back({"__state_" + std::to_string(i), ""});
      sc.record.push_back(aug.outputs.back().name);
    }
    sc.phases[0].plant = aug;
  }
  const SimResult s = simulate(sc, so);
  MAXQ_DEMAND(static_cast<size_t>(s.t.size()) ==
              static_cast<size_t>(N));  // one output row per time point
  r.y = s.y.leftCols(p);
  if (opt.keepStates) r.x = s.y.rightCols(n);
  return r;
}

}  // namespace maxq
