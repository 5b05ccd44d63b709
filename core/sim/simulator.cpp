#include "sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <memory>
#include <set>
#include <sstream>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "common/diagnostics.hpp"
#include "common/option_check.hpp"
#include "sim/input_table.hpp"
#include "sim/sim_internal.hpp"

namespace maxq {

namespace {


using sim_detail::PhaseModel;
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

  Eigen::VectorXd toX(const Eigen::VectorXd& xi) const { return co->Q.size() ? Eigen::VectorXd(co->Q * xi) : xi; }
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
          throw MaxqError("simulation: the real Schur form of the closed-loop A (" + std::to_string(p.n) +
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
  if (flag < 0) throw MaxqError(std::string("CVODE ") + call + " failed with flag " + std::to_string(flag));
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
    CVodeGetNumSteps(m_mem, &v); s.steps += v;
    CVodeGetNumRhsEvals(m_mem, &v); s.rhsEvals += v;
    CVodeGetNumJacEvals(m_mem, &v); s.jacEvals += v;
    CVodeGetNumGEvals(m_mem, &v); s.rootEvals += v;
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

}  // namespace

void SimOptions::validate() const {
  integrator.validate();
  if (outputTimes.empty()) {
    MAXQ_CHECK_OPTION(outputInterval > 0 && std::isfinite(outputInterval), SimOptions, outputInterval,
                      "must be > 0 (seconds)");
  } else {
    for (size_t i = 0; i < outputTimes.size(); ++i) {
      if (!std::isfinite(outputTimes[i]) || (i && !(outputTimes[i] > outputTimes[i - 1]))) {
        const std::string field = "outputTimes[" + std::to_string(i) + "]";
        throwOptionError("SimOptions", field.c_str(), optionValueText(outputTimes[i]),
                         "output times must be finite and strictly increasing");
      }
    }
  }
}

int SimResult::column(const std::string& name) const { return findSignal(columns, name); }

std::string SimResult::limitReport() const {
  std::ostringstream os;
  if (limitEvents.empty()) os << "no limit was reached\n";
  for (const auto& e : limitEvents) {
    os << "t = " << std::setprecision(6) << std::fixed << e.start << " s: '" << e.channel << "' at "
       << (e.upper ? "upper" : "lower") << " limit " << std::defaultfloat << std::setprecision(6)
       << e.limit << " for " << std::fixed << e.duration() << " s"
       << (e.endedByRunEnd ? " (still saturated at the end)" : "") << std::defaultfloat << '\n';
  }
  return os.str();
}

std::string simResultCsv(const SimResult& r) {
  std::vector<std::string> header{"t (s)"};
  for (const auto& c : r.columns) header.push_back(c.label());
  return formatCsv(header, r.t, r.y);
}

SimResult simulate(const SimScenario& sc, const SimOptions& opt) {
  opt.validate();
  SimResult res;
  const sim_detail::Prepared prep = sim_detail::prepare(sc, opt, res);
  if (opt.integrator.method == IntegratorOptions::Method::Exact) {
    sim_detail::simulateExact(sc, opt, prep, res);
    return res;
  }
  const std::vector<PhaseModel>& models = prep.models;
  const std::vector<double>& brk = prep.brk;
  const std::vector<double>& grid = prep.grid;
  const double t0 = prep.t0, tolT = prep.tolT, mergeTol = prep.mergeTol;
  ContextGuard guard;
  const int nrec = static_cast<int>(prep.record.size());
  sim_detail::RowSink sink(nrec, mergeTol, grid);

  size_t phaseIdx = 0;
  const PhaseModel* pm = &models[0];
  Rhs rhs;
  rhs.pm = pm;
  Eigen::VectorXd x = sim_detail::initialState(sc, *pm);
  rhs.schur = opt.integrator.linearSolver == IntegratorOptions::LinearSolver::Schur;
  rhs.mode.assign(static_cast<size_t>(nl(*pm)), 0);
  rhs.rebuild();

  sim_detail::LimitLog log(res, opt.integrator.maxEvents);
  auto openOrClose = [&](int k, int oldMode, int newMode, double t) { log.change(*pm, k, oldMode, newMode, t); };
  auto zOf = [&](const Eigen::VectorXd& xs) {
    Eigen::VectorXd z = pm->Cz * xs;
    if (pm->Dzw.cols()) z.noalias() += pm->Dzw * rhs.w;
    return z;
  };
  // Modes from the state at a restart (not a root): outside a limit -> saturated there; exactly at
  // a limit -> decided by the direction z moves under the current modes.
  auto settleModes = [&](double t, const Eigen::VectorXd& xs) {
    rhs.evalWRight(t);
    const Eigen::VectorXd z = zOf(xs);
    Eigen::VectorXd zdot;
    bool haveDot = false;
    for (int k = 0; k < nl(*pm); ++k) {
      const double hi = pm->upper(k), lo = pm->lower(k);
      const int m = rhs.mode[static_cast<size_t>(k)];
      const bool onLimit = sim_detail::onLimit(z(k), lo, hi);
      if (onLimit && !haveDot) {
        // Direction of z under the current modes: one explicit Euler probe.
        const double d = 1e-7 * std::max(1.0, std::abs(t));
        Eigen::VectorXd dx = rhs.Aeff * xs + rhs.Bweff * rhs.w + rhs.ceff;
        Eigen::VectorXd w0 = rhs.w;
        rhs.evalWRight(t + d);
        Eigen::VectorXd z1 = zOf(xs + d * dx);
        rhs.w = w0;
        zdot = (z1 - z) / d;
        haveDot = true;
      }
      const int nm = sim_detail::restartMode(z(k), onLimit ? zdot(k) : 0.0, lo, hi, m);
      if (nm != m) {
        openOrClose(k, m, nm, t);
        rhs.mode[static_cast<size_t>(k)] = nm;
      }
    }
    rhs.rebuild();
  };
  auto recordRow = [&](double t, const Eigen::VectorXd& xs, bool force) {
    const bool onGridOrForced = force;
    if (!onGridOrForced) return;
    rhs.evalWRight(t);
    Eigen::VectorXd row(nrec);
    if (nrec) {
      Eigen::VectorXd z = rhs.co->Czi * xs;  // xs in integration coordinates
      if (pm->Dzw.cols()) z.noalias() += pm->Dzw * rhs.w;
      const Eigen::VectorXd v = rhs.vOf(z);
      row.noalias() = rhs.co->Cri * xs;
      if (pm->Drw.cols()) row.noalias() += pm->Drw * rhs.w;
      if (pm->Drv.cols()) row.noalias() += pm->Drv * v;
      for (int c = 0; c < nrec; ++c)
        if (pm->recV[static_cast<size_t>(c)] >= 0) row(c) = v(pm->recV[static_cast<size_t>(c)]);
    }
    sink.add(t, row.data());
  };

  settleModes(t0, x);
  auto cv = std::make_unique<Cvode>(guard.ctx, pm->n, 2 * nl(*pm), &rhs, opt.integrator, t0, rhs.toXi(x));
  size_t gi = 0;  // next grid index
  auto isGrid = [&](double t) { return sink.isGrid(t); };
  recordRow(t0, rhs.toXi(x), isGrid(t0) || opt.eventRows);

  double t = t0;
  size_t bi = 0;
  std::vector<int> rootsFound;
  while (t < sc.tEnd) {
    while (bi < brk.size() && brk[bi] <= t + tolT) ++bi;
    const double tStop = bi < brk.size() ? brk[bi] : sc.tEnd;
    rhs.segEnd = tStop;
    while (true) {
      check(CVodeSetStopTime(cv->mem(), tStop), "CVodeSetStopTime");
      while (gi < grid.size() && grid[gi] <= t + mergeTol) ++gi;
      const bool toGrid = gi < grid.size() && grid[gi] < tStop - mergeTol;
      const double tout = toGrid ? grid[gi] : tStop;
      sunrealtype tret = t;
      const int flag = CVode(cv->mem(), tout, cv->y(), &tret, CV_NORMAL);
      if (flag < 0)
        throw MaxqError("simulation: CVODE failed at t = " + sim_detail::fmtNum(tret) + " s in phase '" + pm->name +
                        "' (flag " + std::to_string(flag) + ", " + CVodeGetReturnFlagName(flag) +
                        "); try looser tolerances or a smaller maxStep");
      if (flag == CV_ROOT_RETURN) {
        t = tret;
        rootsFound.assign(static_cast<size_t>(cv->nroots()), 0);
        CVodeGetRootInfo(cv->mem(), rootsFound.data());
        bool changed = false;
        for (int k = 0; k < nl(*pm); ++k) {
          int m = rhs.mode[static_cast<size_t>(k)], nm = m;
          const int up = rootsFound[static_cast<size_t>(2 * k)], lo = rootsFound[static_cast<size_t>(2 * k + 1)];
          if (up > 0 && m == 0) nm = 1;
          else if (up < 0 && m > 0) nm = 0;
          if (lo < 0 && m == 0) nm = -1;
          else if (lo > 0 && m < 0) nm = 0;
          if (nm != m) {
            openOrClose(k, m, nm, t);
            rhs.mode[static_cast<size_t>(k)] = nm;
            changed = true;
          }
        }
        if (changed) {
          const Eigen::VectorXd xOrig = rhs.toX(cv->x());
          rhs.rebuild();
          cv->x() = rhs.toXi(xOrig);
        }
        const Eigen::VectorXd xs = cv->x();
        recordRow(t, xs, opt.eventRows || isGrid(t));
        cv->reinit(t, res.stats);
        continue;
      }
      t = tret;
      if (toGrid) recordRow(t, cv->x(), true);
      if (!toGrid || t >= tStop) break;
    }
    t = tStop;
    Eigen::VectorXd xs = cv->x();  // integration coordinates
    // Left-limit row at the segment end when it is a grid time (replaced below if a jump follows).
    const bool gridHere = isGrid(t);
    if (gridHere) recordRow(t, xs, true);
    if (t >= sc.tEnd) break;
    xs = rhs.toX(xs);  // original coordinates from here
    const bool phaseSwitch = phaseIdx + 1 < sc.phases.size() &&
                             std::abs(sc.phases[phaseIdx + 1].startTime - t) <= tolT;
    if (phaseSwitch) {
      const SimPhase& oldPh = sc.phases[phaseIdx];
      const SimPhase& newPh = sc.phases[phaseIdx + 1];
      const PhaseModel* oldPm = pm;
      const PhaseModel* newPm = &models[phaseIdx + 1];
      sim_detail::Carried carried = sim_detail::carryAcross(oldPh, newPh, *oldPm, *newPm, xs, rhs.mode, t);
      log.endMissing(*oldPm, *newPm, t);
      cv->harvest(res.stats);
      cv.reset();
      ++phaseIdx;
      pm = newPm;
      rhs.pm = pm;
      rhs.cache.clear();
      rhs.mode = carried.modes;
      rhs.rebuild();
      res.switches.push_back(std::move(carried.report));
      xs = carried.x;
      settleModes(t, xs);
      cv = std::make_unique<Cvode>(guard.ctx, pm->n, 2 * nl(*pm), &rhs, opt.integrator, t, rhs.toXi(xs));
    } else {
      settleModes(t, xs);
      cv->x() = rhs.toXi(xs);
      cv->reinit(t, res.stats);
    }
    rhs.segEnd = sc.tEnd;  // right-side values for the row below
    recordRow(t, cv->x(), opt.eventRows || gridHere);
  }
  cv->harvest(res.stats);
  log.finish(sc.tEnd);
  sink.finish(res);
  res.finalState = rhs.toX(cv->x());
  for (const auto& s : sc.phases[phaseIdx].plant.states) res.finalStateNames.push_back(s.name);
  return res;
}

}  // namespace maxq
