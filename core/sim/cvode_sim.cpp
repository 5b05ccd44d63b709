// The CVODE driver of simulate() (IntegratorOptions::Method::Bdf and Adams); see simulator.hpp.
//
// Between events every channel is in one mode, so the closed loop is linear with the constant
// Jacobian Aeff = A + B_v S C_z (S = diagonal of the linear channels):
//
//   dx/dt = Aeff x + Bweff w + ceff,   Bweff = B_w + B_v S D_zw,   ceff = B_v (I - S) lim.
//
// CVODE integrates it in the coordinates xi = Q^T x of the real Schur form Aeff = Q T Q^T
// (LinearSolver::Schur: the Newton systems (I - gamma T) d = r are solved by back substitution)
// or in x itself with a dense LU (LinearSolver::Dense), with the Jacobian given exactly. Its root
// finding watches z_k - upper_k and z_k - lower_k; at a root the mode changes (entry when z
// crosses outward, exit inward) and the integrator restarts.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "common/diagnostics.hpp"
#include "sim/sim_internal.hpp"

namespace maxq::sim_detail {

namespace {

int nl(const PhaseModel& p) { return p.nl(); }

// The matrices in the integration coordinates xi of one mode configuration: xi = Q^T x with the
// real Schur basis Q (Schur solver), or xi = x (Dense solver, Q empty).
struct Coords {
  Eigen::MatrixXd Q;
  Eigen::MatrixXd Ai, Bi, Czi, Cri;  // Q^T Aeff Q (= T), Q^T Bweff, Cz Q, Cr Q
  Eigen::VectorXd ci;                // Q^T ceff
};

// The integrator's view of the current phase and saturation modes.
struct Rhs {
  const PhaseModel* pm = nullptr;
  bool schur = true;
  Eigen::MatrixXd Aeff, Bweff;  // original coordinates
  Eigen::VectorXd ceff;
  Eigen::VectorXd w;
  std::vector<int> mode;  // per channel: 0 linear, +1 upper, -1 lower
  double segEnd = 0.0;
  std::map<std::vector<int>, Coords> cache;  // per mode configuration of the current phase
  const Coords* co = nullptr;

  Eigen::VectorXd toX(const Eigen::VectorXd& xi) const {
    return co->Q.size() ? Eigen::VectorXd(co->Q * xi) : xi;
  }
  Eigen::VectorXd toXi(const Eigen::VectorXd& x) const {
    return co->Q.size() ? Eigen::VectorXd(co->Q.transpose() * x) : x;
  }

  void evalW(double t) {
    const bool left = t >= segEnd;
    const double te = std::min(t, segEnd);
    for (size_t j = 0; j < pm->wSignal.size(); ++j)
      w(static_cast<Eigen::Index>(j)) = pm->wSignal[j] ? pm->wSignal[j]->value(te, left) : 0.0;
  }
  void evalWRight(double t) {
    for (size_t j = 0; j < pm->wSignal.size(); ++j)
      w(static_cast<Eigen::Index>(j)) = pm->wSignal[j] ? pm->wSignal[j]->value(t, false) : 0.0;
  }
  void rebuild() {
    const auto& p = *pm;
    Aeff = p.A;
    Bweff = p.Bw;
    ceff = Eigen::VectorXd::Zero(p.n);
    for (int k = 0; k < nl(p); ++k) {
      if (mode[k] == 0) {
        Aeff.noalias() += p.Bv.col(k) * p.Cz.row(k);
        Bweff.noalias() += p.Bv.col(k) * p.Dzw.row(k);
      } else {
        ceff += p.Bv.col(k) * (mode[k] > 0 ? p.upper(k) : p.lower(k));
      }
    }
    w.resize(static_cast<Eigen::Index>(p.wSignal.size()));
    auto it = cache.find(mode);
    if (it == cache.end()) {
      Coords c;
      if (schur) {
        Eigen::RealSchur<Eigen::MatrixXd> rs(Aeff, true);
        if (rs.info() != Eigen::Success)
          throw MaxqError("simulation: the real Schur form of the closed-loop A (" +
                          std::to_string(p.n) +
                          " states) did not converge; use IntegratorOptions::LinearSolver::Dense");
        c.Q = rs.matrixU();
        c.Ai = rs.matrixT();
        c.Bi = c.Q.transpose() * Bweff;
        c.ci = c.Q.transpose() * ceff;
        c.Czi = p.Cz * c.Q;
        c.Cri = p.Cr * c.Q;
      } else {
        c.Ai = Aeff;
        c.Bi = Bweff;
        c.ci = ceff;
        c.Czi = p.Cz;
        c.Cri = p.Cr;
      }
      it = cache.emplace(mode, std::move(c)).first;
    }
    co = &it->second;
  }
  // v for the current modes given z.
  Eigen::VectorXd vOf(const Eigen::VectorXd& z) const {
    Eigen::VectorXd v = z;
    for (int k = 0; k < nl(*pm); ++k)
      if (mode[k] != 0) v(k) = mode[k] > 0 ? pm->upper(k) : pm->lower(k);
    return v;
  }
};

int rhsFn(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* r = static_cast<Rhs*>(user);
  const auto n = static_cast<Eigen::Index>(r->pm->n);
  Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer(y), n);
  Eigen::Map<Eigen::VectorXd> dx(N_VGetArrayPointer(ydot), n);
  r->evalW(t);
  dx.noalias() = r->co->Ai * x;
  if (r->w.size()) dx.noalias() += r->co->Bi * r->w;
  dx += r->co->ci;
  return 0;
}

int jacFn(sunrealtype, N_Vector, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector, N_Vector) {
  auto* r = static_cast<Rhs*>(user);
  const auto n = static_cast<Eigen::Index>(r->pm->n);
  Eigen::Map<Eigen::MatrixXd>(SUNDenseMatrix_Data(J), n, n) = r->co->Ai;
  return 0;
}

int rootFn(sunrealtype t, N_Vector y, sunrealtype* g, void* user) {
  auto* r = static_cast<Rhs*>(user);
  const auto& p = *r->pm;
  Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer(y), p.n);
  r->evalW(t);
  for (int k = 0; k < nl(p); ++k) {
    const double z = r->co->Czi.row(k).dot(x) + (p.Dzw.cols() ? p.Dzw.row(k).dot(r->w) : 0.0);
    g[2 * k] = std::isfinite(p.upper(k)) ? z - p.upper(k) : -1.0;
    g[2 * k + 1] = std::isfinite(p.lower(k)) ? z - p.lower(k) : 1.0;
  }
  return 0;
}

// Matrix-embedded SUNDIALS linear solver for the Schur coordinates: solves (I - gamma T) d = r with
// T upper quasi-triangular (1x1 and 2x2 diagonal blocks) by column-oriented back substitution.
struct SchurLS {
  Rhs* rhs = nullptr;
  void* mem = nullptr;
};

SUNLinearSolver_Type schurType(SUNLinearSolver) { return SUNLINEARSOLVER_MATRIX_EMBEDDED; }
int schurSetup(SUNLinearSolver, SUNMatrix) { return SUNLS_SUCCESS; }
int schurSolve(SUNLinearSolver S, SUNMatrix, N_Vector xv, N_Vector bv, sunrealtype) {
  auto* c = static_cast<SchurLS*>(S->content);
  sunrealtype gamma = 0;
  if (CVodeGetCurrentGamma(c->mem, &gamma) != CV_SUCCESS) return SUNLS_MEM_NULL;
  const Eigen::MatrixXd& T = c->rhs->co->Ai;
  const auto n = T.rows();
  Eigen::Map<Eigen::VectorXd> x(N_VGetArrayPointer(xv), n);
  Eigen::Map<const Eigen::VectorXd> b(N_VGetArrayPointer(bv), n);
  x = b;
  Eigen::Index i = n - 1;
  while (i >= 0) {
    if (i > 0 && T(i, i - 1) != 0.0) {
      const Eigen::Index j = i - 1;
      const double a11 = 1 - gamma * T(j, j), a12 = -gamma * T(j, i), a21 = -gamma * T(i, j),
                   a22 = 1 - gamma * T(i, i);
      const double det = a11 * a22 - a12 * a21;
      if (det == 0.0) return SUNLS_PACKAGE_FAIL_REC;
      const double xj = (a22 * x(j) - a12 * x(i)) / det, xi = (a11 * x(i) - a21 * x(j)) / det;
      x(j) = xj;
      x(i) = xi;
      if (j > 0) x.head(j).noalias() += gamma * (T.block(0, j, j, 2) * x.segment(j, 2));
      i -= 2;
    } else {
      const double d = 1 - gamma * T(i, i);
      if (d == 0.0) return SUNLS_PACKAGE_FAIL_REC;
      x(i) /= d;
      if (i > 0) x.head(i) += (gamma * x(i)) * T.col(i).head(i);
      i -= 1;
    }
  }
  return SUNLS_SUCCESS;
}
int schurFree(SUNLinearSolver S) {
  if (!S) return SUNLS_SUCCESS;
  delete static_cast<SchurLS*>(S->content);
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

SUNLinearSolver makeSchurSolver(SUNContext ctx, Rhs* rhs, void* mem) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) throw MaxqError("SUNDIALS: out of memory");
  S->content = new SchurLS{rhs, mem};
  S->ops->gettype = schurType;
  S->ops->setup = schurSetup;
  S->ops->solve = schurSolve;
  S->ops->free = schurFree;
  return S;
}

void check(int flag, const char* call) {
  if (flag < 0)
    throw MaxqError(std::string("CVODE ") + call + " failed with flag " + std::to_string(flag));
}

// CVODE's own error printing is off: every failing call is turned into a MaxqError by check(),
// and the caller reports it once, at its dataset or file.
void quietCvodeErrors(int, const char*, const char*, char*, void*) {}

// CVODE objects for one phase (state dimension fixed).
class Cvode {
 public:
  Cvode(SUNContext ctx, int n, int nroots, Rhs* rhs, const IntegratorOptions& o, double t0,
        const Eigen::VectorXd& x0)
      : m_n(n) {
    m_y = N_VNew_Serial(n, ctx);
    std::copy(x0.data(), x0.data() + n, N_VGetArrayPointer(m_y));
    m_mem = CVodeCreate(o.method == IntegratorOptions::Method::Bdf ? CV_BDF : CV_ADAMS, ctx);
    if (!m_mem || !m_y) throw MaxqError("CVODE: out of memory");
    CVodeSetErrHandlerFn(m_mem, quietCvodeErrors, nullptr);
    check(CVodeInit(m_mem, rhsFn, t0, m_y), "CVodeInit");
    check(CVodeSStolerances(m_mem, o.relTol, o.absTol), "CVodeSStolerances");
    check(CVodeSetUserData(m_mem, rhs), "CVodeSetUserData");
    if (rhs->schur) {
      m_LS = makeSchurSolver(ctx, rhs, m_mem);
      check(CVodeSetLinearSolver(m_mem, m_LS, nullptr), "CVodeSetLinearSolver");
      CVodeSetLinearSolutionScaling(m_mem, SUNFALSE);  // the solve is exact for the current gamma
    } else {
      m_J = SUNDenseMatrix(n, n, ctx);
      m_LS = SUNLinSol_Dense(m_y, m_J, ctx);
      check(CVodeSetLinearSolver(m_mem, m_LS, m_J), "CVodeSetLinearSolver");
      check(CVodeSetJacFn(m_mem, jacFn), "CVodeSetJacFn");
    }
    check(CVodeSetMaxNumSteps(m_mem, o.maxStepsPerOutput), "CVodeSetMaxNumSteps");
    if (o.maxStep > 0) check(CVodeSetMaxStep(m_mem, o.maxStep), "CVodeSetMaxStep");
    if (o.initialStep > 0) check(CVodeSetInitStep(m_mem, o.initialStep), "CVodeSetInitStep");
    if (o.maxOrder > 0) check(CVodeSetMaxOrd(m_mem, o.maxOrder), "CVodeSetMaxOrd");
    if (o.method == IntegratorOptions::Method::Bdf && o.stabilityLimitDetection)
      check(CVodeSetStabLimDet(m_mem, SUNTRUE), "CVodeSetStabLimDet");
    check(CVodeRootInit(m_mem, nroots, nroots ? rootFn : nullptr), "CVodeRootInit");
    m_nroots = nroots;
  }
  ~Cvode() {
    CVodeFree(&m_mem);
    SUNLinSolFree(m_LS);
    if (m_J) SUNMatDestroy(m_J);
    N_VDestroy(m_y);
  }
  Cvode(const Cvode&) = delete;
  Cvode& operator=(const Cvode&) = delete;

  void reinit(double t, SimStats& s) {
    harvest(s);
    check(CVodeReInit(m_mem, t, m_y), "CVodeReInit");
    ++s.restarts;
  }
  void harvest(SimStats& s) {
    long v = 0;
    CVodeGetNumSteps(m_mem, &v);
    s.steps += v;
    CVodeGetNumRhsEvals(m_mem, &v);
    s.rhsEvals += v;
    CVodeGetNumJacEvals(m_mem, &v);
    s.jacEvals += v;
    CVodeGetNumGEvals(m_mem, &v);
    s.rootEvals += v;
  }
  void* mem() { return m_mem; }
  N_Vector y() { return m_y; }
  Eigen::Map<Eigen::VectorXd> x() { return {N_VGetArrayPointer(m_y), m_n}; }
  int nroots() const { return m_nroots; }

 private:
  int m_n;
  int m_nroots = 0;
  void* m_mem = nullptr;
  N_Vector m_y = nullptr;
  SUNMatrix m_J = nullptr;
  SUNLinearSolver m_LS = nullptr;
};

struct ContextGuard {
  SUNContext ctx = nullptr;
  ContextGuard() {
    if (SUNContext_Create(nullptr, &ctx) != 0) throw MaxqError("SUNDIALS: cannot create a context");
  }
  ~ContextGuard() { SUNContext_Free(&ctx); }
};

// The CVODE integrator in the phase loop: the right-hand side of the current phase and modes,
// and one Cvode object per phase.
class CvodeDriver final : public PhaseDriver {
 public:
  explicit CvodeDriver(LoopContext& c) : m_c(c), m_nrec(static_cast<int>(c.p.record.size())) {
    m_rhs.pm = c.pm;
    m_rhs.schur = c.opt.integrator.linearSolver == IntegratorOptions::LinearSolver::Schur;
    m_rhs.mode.assign(static_cast<size_t>(nl(*c.pm)), 0);
  }

  void restart(double t, const Eigen::VectorXd& x, Restart kind, bool row) override {
    if (kind == Restart::First) m_rhs.rebuild();
    settleModes(t, x);
    if (kind == Restart::Breakpoint) {
      m_cv->x() = m_rhs.toXi(x);
      m_cv->reinit(t, m_c.res.stats);
    } else {
      m_cv = std::make_unique<Cvode>(m_guard.ctx, m_c.pm->n, 2 * nl(*m_c.pm), &m_rhs,
                                     m_c.opt.integrator, t, m_rhs.toXi(x));
    }
    if (kind != Restart::First) m_rhs.segEnd = m_c.sc.tEnd;  // right-side values for the row below
    recordRow(t, m_cv->x(), row);
  }

  void segment(double& t, double tStop) override {
    m_rhs.segEnd = tStop;
    const std::vector<double>& grid = m_c.p.grid;
    const double mergeTol = m_c.p.mergeTol;
    while (true) {
      check(CVodeSetStopTime(m_cv->mem(), tStop), "CVodeSetStopTime");
      while (m_gi < grid.size() && grid[m_gi] <= t + mergeTol) ++m_gi;
      const bool toGrid = m_gi < grid.size() && grid[m_gi] < tStop - mergeTol;
      const double tout = toGrid ? grid[m_gi] : tStop;
      sunrealtype tret = t;
      const int flag = CVode(m_cv->mem(), tout, m_cv->y(), &tret, CV_NORMAL);
      if (flag < 0)
        throw MaxqError("simulation: CVODE failed at t = " + fmtNum(tret) + " s in phase '" +
                        m_c.pm->name + "' (flag " + std::to_string(flag) + ", " +
                        CVodeGetReturnFlagName(flag) +
                        "); try looser tolerances or a smaller maxStep");
      t = tret;
      if (flag == CV_ROOT_RETURN) {
        atRoot(t);
        continue;
      }
      if (toGrid) recordRow(t, m_cv->x(), true);
      if (!toGrid || t >= tStop) break;
    }
  }

  // Left-limit row at the segment end when it is a grid time (replaced by the restart row if a
  // jump follows).
  void segmentEnd(double t, bool gridHere) override {
    if (gridHere) recordRow(t, m_cv->x(), true);
  }

  Eigen::VectorXd state() override { return m_rhs.toX(m_cv->x()); }
  const std::vector<int>& modes() const override { return m_rhs.mode; }

  void enterPhase(const std::vector<int>& modes) override {
    m_cv->harvest(m_c.res.stats);
    m_cv.reset();
    m_rhs.pm = m_c.pm;
    m_rhs.cache.clear();
    m_rhs.mode = modes;
    m_rhs.rebuild();
  }

  void finish() override { m_cv->harvest(m_c.res.stats); }

 private:
  Eigen::VectorXd zOf(const Eigen::VectorXd& xs) const {
    Eigen::VectorXd z = m_c.pm->Cz * xs;
    if (m_c.pm->Dzw.cols()) z.noalias() += m_c.pm->Dzw * m_rhs.w;
    return z;
  }

  // Modes from the state at a restart (not a root): outside a limit -> saturated there; exactly at
  // a limit -> decided by the direction z moves under the current modes.
  void settleModes(double t, const Eigen::VectorXd& xs) {
    const PhaseModel* pm = m_c.pm;
    m_rhs.evalWRight(t);
    const Eigen::VectorXd z = zOf(xs);
    Eigen::VectorXd zdot;
    bool haveDot = false;
    for (int k = 0; k < nl(*pm); ++k) {
      const double hi = pm->upper(k), lo = pm->lower(k);
      const int m = m_rhs.mode[static_cast<size_t>(k)];
      const bool onLim = onLimit(z(k), lo, hi);
      if (onLim && !haveDot) {
        // Direction of z under the current modes: one explicit Euler probe.
        const double d = 1e-7 * std::max(1.0, std::abs(t));
        Eigen::VectorXd dx = m_rhs.Aeff * xs + m_rhs.Bweff * m_rhs.w + m_rhs.ceff;
        Eigen::VectorXd w0 = m_rhs.w;
        m_rhs.evalWRight(t + d);
        Eigen::VectorXd z1 = zOf(xs + d * dx);
        m_rhs.w = w0;
        zdot = (z1 - z) / d;
        haveDot = true;
      }
      const int nm = restartMode(z(k), onLim ? zdot(k) : 0.0, lo, hi, m);
      if (nm != m) {
        m_c.log.change(*pm, k, m, nm, t);
        m_rhs.mode[static_cast<size_t>(k)] = nm;
      }
    }
    m_rhs.rebuild();
  }

  // The row at t from xs (integration coordinates), when force.
  void recordRow(double t, const Eigen::VectorXd& xs, bool force) {
    if (!force) return;
    const PhaseModel* pm = m_c.pm;
    m_rhs.evalWRight(t);
    Eigen::VectorXd row(m_nrec);
    if (m_nrec) {
      Eigen::VectorXd z = m_rhs.co->Czi * xs;
      if (pm->Dzw.cols()) z.noalias() += pm->Dzw * m_rhs.w;
      const Eigen::VectorXd v = m_rhs.vOf(z);
      row.noalias() = m_rhs.co->Cri * xs;
      if (pm->Drw.cols()) row.noalias() += pm->Drw * m_rhs.w;
      if (pm->Drv.cols()) row.noalias() += pm->Drv * v;
      for (int c = 0; c < m_nrec; ++c)
        if (pm->recV[static_cast<size_t>(c)] >= 0) row(c) = v(pm->recV[static_cast<size_t>(c)]);
    }
    m_c.sink.add(t, row.data());
  }

  // A root of CVODE's limit functions at t: the modes change, the row, the restart.
  void atRoot(double t) {
    const PhaseModel* pm = m_c.pm;
    m_roots.assign(static_cast<size_t>(m_cv->nroots()), 0);
    CVodeGetRootInfo(m_cv->mem(), m_roots.data());
    bool changed = false;
    for (int k = 0; k < nl(*pm); ++k) {
      int m = m_rhs.mode[static_cast<size_t>(k)], nm = m;
      const int up = m_roots[static_cast<size_t>(2 * k)],
                lo = m_roots[static_cast<size_t>(2 * k + 1)];
      if (up > 0 && m == 0)
        nm = 1;
      else if (up < 0 && m > 0)
        nm = 0;
      if (lo < 0 && m == 0)
        nm = -1;
      else if (lo > 0 && m < 0)
        nm = 0;
      if (nm != m) {
        m_c.log.change(*pm, k, m, nm, t);
        m_rhs.mode[static_cast<size_t>(k)] = nm;
        changed = true;
      }
    }
    if (changed) {
      const Eigen::VectorXd xOrig = m_rhs.toX(m_cv->x());
      m_rhs.rebuild();
      m_cv->x() = m_rhs.toXi(xOrig);
    }
    const Eigen::VectorXd xs = m_cv->x();
    recordRow(t, xs, m_c.opt.eventRows || m_c.sink.isGrid(t));
    m_cv->reinit(t, m_c.res.stats);
  }

  LoopContext& m_c;
  ContextGuard m_guard;
  int m_nrec;
  Rhs m_rhs;
  std::unique_ptr<Cvode> m_cv;
  size_t m_gi = 0;  // next grid index
  std::vector<int> m_roots;
};

}  // namespace

void simulateCvode(const SimScenario& sc, const SimOptions& opt, const Prepared& p,
                   SimResult& res) {
  LoopContext c(sc, opt, p, res);
  CvodeDriver driver(c);
  runPhaseLoop(c, driver);
}

}  // namespace maxq::sim_detail
