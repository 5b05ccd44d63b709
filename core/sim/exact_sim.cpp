// The exact driver of simulate() (IntegratorOptions::Method::Exact); see simulator.hpp.
//
// Between events the closed loop of a phase in one saturation mode is linear and autonomous once
// the inputs are replaced by their generators (InputSignal::generator):
//
//   d/dt [x; gh] = [Aeff  Fx; 0  Ge] [x; gh],   gh = [g; 1] (ne1 = ne + 1 entries),
//   Aeff = A + B_v S C_z,  Fx = [(B_w + B_v S D_zw) W_g, B_v (I - S) lim],  w = W_g gh,
//
// so one step of length h is exactly the matrix exponential of that block matrix. In the
// block-diagonal coordinates xi = V^-1 x of Aeff = V T V^-1 (blockDiagonalize) the exponential
// splits into one small exponential per diagonal block k of T:
//
//   expm([T_k  F_k; 0  Ge] h) = [Phi_k(h)  Gam_k(h); 0  expm(Ge h)],   F = V^-1 Fx,
//   xi_k(t + h) = Phi_k xi_k(t) + Gam_k gh(t),    gh(t + h) = expm(Ge h) gh(t).
//
// A step then costs O(sum s_k^2 + n ne1) instead of CVODE's many right-hand sides. Steps of the
// same length are taken in chunks: the forcing Gam gh of a chunk, the limited signals
// z = Zx xi + Zg gh and the recorded outputs are matrix products over the whole chunk; only the
// block recurrence is sequential.
//
// Limits: after a chunk, z is checked at every step end against the current modes (outside a
// limit while linear, back inside while saturated, beyond 1e-12 of the limit's scale). The first
// violating step is re-entered: a cubic Hermite interpolant of z (values and exact derivatives
// at both ends) gives the first guess of the crossing time, safeguarded Newton iterations on the
// exact solution (a fresh exponential per iterate) refine it to rounding, the earliest crossing
// over all channels wins, the mode changes there and stepping resumes from the event. Like any
// end-of-step test, an excursion that leaves and re-enters a limit within one output interval is
// not seen.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <unsupported/Eigen/MatrixFunctions>

#include "common/diagnostics.hpp"
#include "linear/block_diagonal.hpp"
#include "sim/sim_internal.hpp"

namespace maxq::sim_detail {

namespace {

constexpr int kChunk = 256;
constexpr size_t kMaxCachedSteps = 8;

// The input generators of one phase: w(t) = Wg gh(t), d gh/dt = Ge gh, gh = [g; 1].
struct Exo {
  int ne1 = 1;
  Eigen::MatrixXd Ge, Wg;
  std::vector<std::pair<const InputSignal*, int>> parts;  // signal, offset in gh

  explicit Exo(const PhaseModel& pm) {
    const int nw = static_cast<int>(pm.wSignal.size());
    std::vector<InputSignal::Generator> gens(static_cast<size_t>(nw));
    int ne = 0;
    for (int j = 0; j < nw; ++j)
      if (pm.wSignal[static_cast<size_t>(j)]) {
        gens[static_cast<size_t>(j)] = pm.wSignal[static_cast<size_t>(j)]->generator();
        parts.emplace_back(pm.wSignal[static_cast<size_t>(j)], ne);
        ne += static_cast<int>(gens[static_cast<size_t>(j)].G.rows());
      }
    ne1 = ne + 1;
    Ge = Eigen::MatrixXd::Zero(ne1, ne1);
    Wg = Eigen::MatrixXd::Zero(nw, ne1);
    size_t q = 0;
    for (int j = 0; j < nw; ++j) {
      if (!pm.wSignal[static_cast<size_t>(j)]) continue;
      const auto& g = gens[static_cast<size_t>(j)];
      const int o = parts[q++].second, k = static_cast<int>(g.G.rows());
      Ge.block(o, o, k, k) = g.G;
      Wg.block(j, o, 1, k) = g.c;
    }
  }
  Eigen::VectorXd state(double t) const {
    Eigen::VectorXd gh = Eigen::VectorXd::Zero(ne1);
    gh(ne1 - 1) = 1.0;
    for (const auto& [sig, o] : parts) {
      const Eigen::VectorXd g = sig->generatorState(t);
      gh.segment(o, g.size()) = g;
    }
    return gh;
  }
};

struct StepMap {
  double h = 0.0;
  std::vector<double> phi;  // diagonal blocks of Phi, each column-major, in block order
  Eigen::MatrixXd Gam;      // n x ne1
  Eigen::MatrixXd PhiG;     // ne1 x ne1
};

// One saturation mode of one phase in block-diagonal coordinates.
struct Mode {
  std::vector<DiagonalBlock> blocks;
  Eigen::MatrixXd V, Vinv, T, F;
  Eigen::MatrixXd Zx, Zg, ZdX, ZdG;  // z = Zx xi + Zg gh, dz/dt = ZdX xi + ZdG gh
  Eigen::MatrixXd Yx, Yg;            // recorded row = Yx xi + Yg gh
  std::vector<StepMap> steps;        // cached step maps
};

Mode makeMode(const PhaseModel& pm, const Exo& exo, const std::vector<int>& mode) {
  const int n = pm.n, nlim = pm.nl(), ne1 = exo.ne1;
  Eigen::MatrixXd Aeff = pm.A, Bweff = pm.Bw;
  Eigen::VectorXd ceff = Eigen::VectorXd::Zero(n);
  const int nrec = static_cast<int>(pm.recV.size());
  Eigen::MatrixXd Yx = pm.Cr;
  Eigen::MatrixXd YwPart = pm.Drw;  // multiplies w
  Eigen::VectorXd Yc = Eigen::VectorXd::Zero(nrec);
  for (int k = 0; k < nlim; ++k) {
    const int m = mode[static_cast<size_t>(k)];
    if (m == 0) {
      Aeff.noalias() += pm.Bv.col(k) * pm.Cz.row(k);
      Bweff.noalias() += pm.Bv.col(k) * pm.Dzw.row(k);
      Yx.noalias() += pm.Drv.col(k) * pm.Cz.row(k);
      YwPart.noalias() += pm.Drv.col(k) * pm.Dzw.row(k);
    } else {
      const double lim = m > 0 ? pm.upper(k) : pm.lower(k);
      ceff += pm.Bv.col(k) * lim;
      Yc += pm.Drv.col(k) * lim;
    }
  }
  for (int c = 0; c < nrec; ++c) {
    const int k = pm.recV[static_cast<size_t>(c)];
    if (k < 0) continue;
    const int m = mode[static_cast<size_t>(k)];
    if (m == 0) {
      Yx.row(c) = pm.Cz.row(k);
      YwPart.row(c) = pm.Dzw.row(k);
      Yc(c) = 0.0;
    } else {
      Yx.row(c).setZero();
      YwPart.row(c).setZero();
      Yc(c) = m > 0 ? pm.upper(k) : pm.lower(k);
    }
  }
  Mode md;
  BlockDiagonalForm bd = blockDiagonalize(Aeff);
  md.blocks = std::move(bd.blocks);
  md.V = std::move(bd.V);
  md.Vinv = std::move(bd.Vinv);
  md.T = std::move(bd.T);
  Eigen::MatrixXd Fx = Bweff * exo.Wg;
  Fx.col(ne1 - 1) += ceff;
  md.F = md.Vinv * Fx;
  md.Zx = pm.Cz * md.V;
  md.Zg = pm.Dzw * exo.Wg;
  md.ZdX = md.Zx * md.T;
  md.ZdG = md.Zx * md.F + md.Zg * exo.Ge;
  md.Yx = Yx * md.V;
  md.Yg = YwPart * exo.Wg;
  md.Yg.col(ne1 - 1) += Yc;
  return md;
}

StepMap computeStep(const Mode& md, const Exo& exo, double h) {
  StepMap s;
  s.h = h;
  const int n = static_cast<int>(md.T.rows()), ne1 = exo.ne1;
  s.Gam.resize(n, ne1);
  size_t total = 0;
  for (const auto& b : md.blocks) total += static_cast<size_t>(b.size) * b.size;
  s.phi.resize(total);
  size_t off = 0;
  Eigen::MatrixXd M;
  for (const auto& b : md.blocks) {
    const int sz = b.size;
    M.setZero(sz + ne1, sz + ne1);
    M.topLeftCorner(sz, sz) = md.T.block(b.start, b.start, sz, sz) * h;
    M.topRightCorner(sz, ne1) = md.F.middleRows(b.start, sz) * h;
    M.bottomRightCorner(ne1, ne1) = exo.Ge * h;
    const Eigen::MatrixXd E = M.exp();
    Eigen::Map<Eigen::MatrixXd>(s.phi.data() + off, sz, sz) = E.topLeftCorner(sz, sz);
    s.Gam.middleRows(b.start, sz) = E.topRightCorner(sz, ne1);
    off += static_cast<size_t>(sz) * sz;
  }
  s.PhiG = (exo.Ge * h).exp();
  return s;
}

// xout = Phi xin + f, Phi block diagonal (xin and xout must not alias).
void stepBlocks(const Mode& md, const StepMap& s, const double* xin, const double* f,
                double* xout) {
  const double* P = s.phi.data();
  for (const auto& b : md.blocks) {
    const int st = b.start, sz = b.size;
    if (sz == 1) {
      xout[st] = P[0] * xin[st] + f[st];
    } else if (sz == 2) {
      const double x0 = xin[st], x1 = xin[st + 1];
      xout[st] = P[0] * x0 + P[2] * x1 + f[st];
      xout[st + 1] = P[1] * x0 + P[3] * x1 + f[st + 1];
    } else {
      for (int i = 0; i < sz; ++i) {
        double acc = f[st + i];
        for (int j = 0; j < sz; ++j) acc += P[i + j * sz] * xin[st + j];
        xout[st + i] = acc;
      }
    }
    P += static_cast<size_t>(sz) * sz;
  }
}

struct Point {
  Eigen::VectorXd xi, gh, z, zd;
};

Point pointAt(const Mode& md, const Eigen::VectorXd& xi, const Eigen::VectorXd& gh) {
  Point p;
  p.xi = xi;
  p.gh = gh;
  p.z = md.Zx * xi + md.Zg * gh;
  p.zd = md.ZdX * xi + md.ZdG * gh;
  return p;
}

// Exact solution at tau after the point (xi0, gh0).
Point advanceExact(const Mode& md, const Exo& exo, const Point& p0, double tau) {
  if (tau <= 0.0) return p0;
  const StepMap s = computeStep(md, exo, tau);
  const Eigen::VectorXd f = s.Gam * p0.gh;
  Eigen::VectorXd xi(p0.xi.size());
  stepBlocks(md, s, p0.xi.data(), f.data(), xi.data());
  return pointAt(md, xi, s.PhiG * p0.gh);
}

// The limit channel k crosses in its current mode m: the limit crossed, or NaN when z(k) is
// where the mode says it should be.
double crossedLimit(const PhaseModel& pm, int k, int m, double z) {
  const double hi = pm.upper(k), lo = pm.lower(k);
  const double tol = 1e-12 * std::max({1.0, std::isfinite(hi) ? std::abs(hi) : 0.0,
                                       std::isfinite(lo) ? std::abs(lo) : 0.0});
  if (m == 0) {
    if (z > hi + tol) return hi;
    if (z < lo - tol) return lo;
  } else if (m > 0) {
    if (z < hi - tol) return hi;
  } else {
    if (z > lo + tol) return lo;
  }
  return NAN;
}

// The cubic Hermite interpolant p(s), s in [0, 1], of z_k over a step (values z0, z1, scaled
// derivatives d0 = h dz/dt(0), d1 = h dz/dt(h)): the first interior extremum s where p is beyond
// a limit for mode m, or 2 when there is none.
double hermitePeakBeyond(const PhaseModel& pm, int k, int m, double z0, double z1, double d0,
                         double d1) {
  // Cheap exclusion: on [0, 1] the Hermite basis bounds p within [min(z0, z1) - r, max(z0, z1) + r],
  // r = 4/27 (|d0| + |d1|).
  const double r = 0.1482 * (std::abs(d0) + std::abs(d1));
  if (std::isnan(crossedLimit(pm, k, m, std::max(z0, z1) + r)) &&
      std::isnan(crossedLimit(pm, k, m, std::min(z0, z1) - r)))
    return 2.0;
  const double a = 2 * z0 + d0 - 2 * z1 + d1, b = -3 * z0 - 2 * d0 + 3 * z1 - d1, c = d0;
  // p'(s) = 3a s^2 + 2b s + c
  double roots[2];
  int nr = 0;
  if (std::abs(a) < 1e-300) {
    if (b != 0) roots[nr++] = -c / (2 * b);
  } else {
    const double disc = b * b - 3 * a * c;
    if (disc >= 0) {
      const double q = -(b + std::copysign(std::sqrt(disc), b));
      if (q != 0) {
        roots[nr++] = q / (3 * a);
        roots[nr++] = c / q;
      } else {
        roots[nr++] = 0.0;
      }
    }
  }
  double best = 2.0;
  for (int i = 0; i < nr; ++i) {
    const double s = roots[i];
    if (!(s > 0.0 && s < 1.0) || s >= best) continue;
    const double p = ((a * s + b) * s + c) * s + z0;
    if (!std::isnan(crossedLimit(pm, k, m, p))) best = s;
  }
  return best;
}

// First time in [0, h] where z_k crosses L, from the Hermite cubic of z_k on the step and
// safeguarded Newton iterations on the exact solution. f(0) is on the inside, f(h) beyond.
double locateRoot(const Mode& md, const Exo& exo, const Point& p0, const Point& p1, double h, int k,
                  double L, double tScale, long& evals) {
  const double f0 = p0.z(k) - L, f1 = p1.z(k) - L;
  if (f0 == 0.0 || (f0 > 0) == (f1 > 0)) return 0.0;  // already at (or within rounding beyond) L
  const double d0 = p0.zd(k) * h, d1 = p1.zd(k) * h;
  auto cubic = [&](double s) {
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * f0 + (s3 - 2 * s2 + s) * d0 + (-2 * s3 + 3 * s2) * f1 +
           (s3 - s2) * d1;
  };
  double a = 0.0, b = 1.0;
  for (int i = 0; i < 60; ++i) {  // bisection of the cubic (f0, f1 of opposite sign)
    const double m = 0.5 * (a + b);
    if ((cubic(m) > 0) == (f1 > 0))
      b = m;
    else
      a = m;
  }
  double lo = 0.0, hi = h, tau = 0.5 * (a + b) * h;
  const double tolTau = 4e-16 * (tScale + h);
  for (int it = 0; it < 50; ++it) {
    const Point p = advanceExact(md, exo, p0, tau);
    ++evals;
    const double f = p.z(k) - L;
    if (f == 0.0) return tau;
    if ((f > 0) == (f1 > 0))
      hi = tau;
    else
      lo = tau;
    double next = p.zd(k) != 0.0 ? tau - f / p.zd(k) : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - tau) <= tolTau || hi - lo <= tolTau) return next;
    tau = next;
  }
  return tau;
}

// The exact stepper in the phase loop: the input generators and saturation modes of the current
// phase, the state xi in the block-diagonal coordinates of the current mode, gh of the inputs.
class ExactDriver final : public PhaseDriver {
 public:
  explicit ExactDriver(LoopContext& c)
      : m_c(c),
        m_nrec(static_cast<int>(c.p.record.size())),
        m_exo(std::make_unique<Exo>(*c.pm)),
        m_mode(static_cast<size_t>(c.pm->nl()), 0),
        m_row(m_nrec) {
    m_md = &modeFor();
  }

  void restart(double t, const Eigen::VectorXd& x, Restart, bool row) override {
    m_gh = m_exo->state(t);  // right-continuous: the input just after the breakpoint
    settle(t, x, m_gh);
    m_xi = m_md->Vinv * x;
    if (row) recordPoint(t, m_xi, m_gh);
  }

  void segment(double& t, double tStop) override {
    ++m_c.res.stats.restarts;
    while (t < tStop) {
      const int c = planChunk(t, tStop);
      const double h = m_targets[0] - t;
      const StepMap* sp = stepFor(h, c > 1);
      StepMap tmp;
      if (!sp) {
        tmp = computeStep(*m_md, *m_exo, h);
        sp = &tmp;
      }
      stepChunk(*sp, c);
      double tauV = h;  // where the crossing is known to have happened (step end or a peak)
      Point peV;
      const int jv = firstViolation(c, h, tauV, peV);
      accept(jv, t);
      if (jv == c) continue;
      crossLimit(t, tauV, tauV < h ? peV : pointAt(*m_md, m_Xc.col(jv + 1), m_Gh.col(jv + 1)));
      if (t >= tStop - m_c.p.mergeTol) t = tStop;  // the crossing is at the segment end
    }
  }

  Eigen::VectorXd state() override { return m_md->V * m_xi; }
  const std::vector<int>& modes() const override { return m_mode; }

  void enterPhase(const std::vector<int>& modes) override {
    m_exo = std::make_unique<Exo>(*m_c.pm);
    m_cache.clear();
    m_mode = modes;
    m_md = &modeFor();
  }

 private:
  Mode& modeFor() {
    auto it = m_cache.find(m_mode);
    if (it == m_cache.end()) it = m_cache.emplace(m_mode, makeMode(*m_c.pm, *m_exo, m_mode)).first;
    return it->second;
  }

  const StepMap* stepFor(double h, bool keep) {
    for (const auto& s : m_md->steps)
      if (std::abs(s.h - h) <= 1e-10 * h) return &s;
    if (!keep || m_md->steps.size() >= kMaxCachedSteps) return nullptr;
    m_md->steps.push_back(computeStep(*m_md, *m_exo, h));
    return &m_md->steps.back();
  }

  void recordPoint(double t, const Eigen::VectorXd& xi, const Eigen::VectorXd& gh) {
    if (m_nrec) m_row.noalias() = m_md->Yx * xi + m_md->Yg * gh;
    m_c.sink.add(t, m_row.data());
  }

  // Modes at a restart (not at a located crossing): outside a limit -> saturated there; at a
  // limit -> by the direction z moves under the current modes.
  void settle(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& gh) {
    const PhaseModel* pm = m_c.pm;
    const Point pt = pointAt(*m_md, m_md->Vinv * x, gh);
    bool changed = false;
    for (int k = 0; k < pm->nl(); ++k) {
      const int m = m_mode[static_cast<size_t>(k)];
      const int nm = restartMode(pt.z(k), pt.zd(k), pm->lower(k), pm->upper(k), m);
      if (nm != m) {
        m_c.log.change(*pm, k, m, nm, t);
        m_mode[static_cast<size_t>(k)] = nm;
        changed = true;
      }
    }
    if (changed) m_md = &modeFor();
  }

  // The next steps: grid times up to the segment end, then the segment end (with substeps when a
  // gap exceeds maxStep). Returns c, the number of leading steps of the same length.
  int planChunk(double t, double tStop) {
    const auto& grid = m_c.p.grid;
    const double mt = m_c.p.mergeTol, maxStep = m_c.opt.integrator.maxStep;
    while (m_gi < grid.size() && grid[m_gi] <= t + mt) ++m_gi;
    m_targets.clear();
    double prev = t;
    auto push = [&](double tt) {
      if (maxStep > 0 && tt - prev > maxStep * (1 + 1e-12)) {
        const double m = std::ceil((tt - prev) / maxStep);
        for (double i = 1; i < m; ++i) m_targets.push_back(prev + (tt - prev) * (i / m));
      }
      m_targets.push_back(tt);
      prev = tt;
    };
    for (size_t g = m_gi; g < grid.size() && grid[g] < tStop - mt && m_targets.size() < kChunk; ++g)
      push(grid[g]);
    if (m_targets.size() < kChunk) push(tStop);
    const double h = m_targets[0] - t;
    int c = 1;
    while (c < static_cast<int>(m_targets.size()) &&
           std::abs((m_targets[c] - m_targets[c - 1]) - h) <= 1e-10 * h)
      ++c;
    return c;
  }

  // c steps of the map sp from (xi, gh): columns 0..c of Gh and Xc.
  void stepChunk(const StepMap& sp, int c) {
    const int n = static_cast<int>(m_xi.size());
    m_Gh.resize(m_exo->ne1, c + 1);
    m_Gh.col(0) = m_gh;
    for (int j = 0; j < c; ++j) m_Gh.col(j + 1).noalias() = sp.PhiG * m_Gh.col(j);
    m_Fc.noalias() = sp.Gam * m_Gh.leftCols(c);
    m_Xc.resize(n, c + 1);
    m_Xc.col(0) = m_xi;
    for (int j = 0; j < c; ++j)
      stepBlocks(*m_md, sp, m_Xc.col(j).data(), m_Fc.col(j).data(), m_Xc.col(j + 1).data());
  }

  // Whether channel k is beyond a limit for its current mode at z.
  bool beyond(int k, double z) const {
    return !std::isnan(crossedLimit(*m_c.pm, k, m_mode[static_cast<size_t>(k)], z));
  }

  // The first step of the chunk in which a limit is crossed (c when none); for a crossing seen
  // only at an interior peak, tauV and peV are the peak's time in the step and point.
  int firstViolation(int c, double h, double& tauV, Point& peV) {
    const PhaseModel* pm = m_c.pm;
    if (!pm->nl()) return c;
    m_Zc.noalias() = m_md->Zx * m_Xc;
    m_Zc.noalias() += m_md->Zg * m_Gh;
    m_Zd.noalias() = m_md->ZdX * m_Xc;
    m_Zd.noalias() += m_md->ZdG * m_Gh;
    for (int j = 0; j < c; ++j) {
      for (int k = 0; k < pm->nl(); ++k)
        if (beyond(k, m_Zc(k, j + 1))) return j;
      // Inside at both ends: a peak of the cubic Hermite interpolant of z beyond a limit
      // is checked on the exact solution.
      double sPeak = 2.0;
      for (int k = 0; k < pm->nl(); ++k) {
        const double s1 = hermitePeakBeyond(*pm, k, m_mode[static_cast<size_t>(k)], m_Zc(k, j),
                                            m_Zc(k, j + 1), m_Zd(k, j) * h, m_Zd(k, j + 1) * h);
        sPeak = std::min(sPeak, s1);
      }
      if (sPeak < 1.0) {
        const Point q0 = pointAt(*m_md, m_Xc.col(j), m_Gh.col(j));
        Point q = advanceExact(*m_md, *m_exo, q0, sPeak * h);
        ++m_c.res.stats.rootEvals;
        for (int k = 0; k < pm->nl(); ++k)
          if (beyond(k, q.z(k))) {
            tauV = sPeak * h;
            peV = std::move(q);
            return j;
          }
      }
    }
    return c;
  }

  // Accepts the steps before jv: their grid rows, and t, xi, gh at the last of them.
  void accept(int jv, double& t) {
    m_c.res.stats.steps += jv;
    if (jv == 0) return;
    if (m_nrec) {
      m_Yc.noalias() = m_md->Yx * m_Xc.middleCols(1, jv);
      m_Yc.noalias() += m_md->Yg * m_Gh.middleCols(1, jv);
    }
    for (int j = 0; j < jv; ++j)
      if (m_c.sink.isGrid(m_targets[static_cast<size_t>(j)]))
        m_c.sink.add(m_targets[static_cast<size_t>(j)], m_nrec ? m_Yc.col(j).data() : m_row.data());
    t = m_targets[static_cast<size_t>(jv - 1)];
    m_xi = m_Xc.col(jv);
    m_gh = m_Gh.col(jv);
  }

  // A limit is crossed in the step from t, beyond at tauV into it (point pe): the earliest crossing,
  // the mode changes there, the event row; t becomes the event time.
  void crossLimit(double& t, double tauV, Point pe) {
    const PhaseModel* pm = m_c.pm;
    const Point p0 = pointAt(*m_md, m_xi, m_gh);
    double tau = tauV;
    int located = -1;  // the channel whose crossing is the earliest found so far
    // Every channel beyond its limit at tau crossed earlier: each round finds the earliest such
    // crossing and moves tau back to it, until no channel is beyond at tau.
    for (int round = 0; round < 4 * pm->nl() + 4; ++round) {
      int kFirst = -1;
      double best = tau;
      for (int k = 0; k < pm->nl(); ++k) {
        const double L = crossedLimit(*pm, k, m_mode[static_cast<size_t>(k)], pe.z(k));
        if (std::isnan(L)) continue;
        const double r =
            locateRoot(*m_md, *m_exo, p0, pe, tau, k, L, std::abs(t), m_c.res.stats.rootEvals);
        if (kFirst < 0 || r < best) {
          best = r;
          kFirst = k;
        }
      }
      if (kFirst < 0 || (located >= 0 && best >= tau)) break;
      located = kFirst;
      tau = best;
      pe = advanceExact(*m_md, *m_exo, p0, tau);
      ++m_c.res.stats.rootEvals;
    }
    const double te = t + tau;
    ++m_c.res.stats.steps;  // the partial step to the event
    switchModes(pe, located, te);
    t = te;
    if (m_c.opt.eventRows || m_c.sink.isGrid(t)) recordPoint(t, m_xi, m_gh);
  }

  // The located channel switches; others on a limit at the same instant (symmetric engines
  // commanded alike, within 1e-10 of the limit's scale) switch when z moves across it.
  void switchModes(const Point& pe, int located, double te) {
    const PhaseModel* pm = m_c.pm;
    for (int k = 0; k < pm->nl(); ++k) {
      const int m = m_mode[static_cast<size_t>(k)];
      int nm;
      if (k == located) {
        nm = m != 0                                                                 ? 0
             : std::abs(pe.z(k) - pm->upper(k)) <= std::abs(pe.z(k) - pm->lower(k)) ? 1
                                                                                    : -1;
      } else {
        nm = restartMode(pe.z(k), pe.zd(k), pm->lower(k), pm->upper(k), m, 1e-10);
      }
      if (nm != m) {
        m_c.log.change(*pm, k, m, nm, te);
        m_mode[static_cast<size_t>(k)] = nm;
      }
    }
    const Eigen::VectorXd x = m_md->V * pe.xi;
    m_md = &modeFor();
    m_xi = m_md->Vinv * x;
    m_gh = pe.gh;
  }

  LoopContext& m_c;
  int m_nrec;
  std::unique_ptr<Exo> m_exo;
  std::map<std::vector<int>, Mode> m_cache;
  std::vector<int> m_mode;
  Mode* m_md = nullptr;
  Eigen::VectorXd m_row, m_xi, m_gh;
  size_t m_gi = 0;
  std::vector<double> m_targets;
  Eigen::MatrixXd m_Gh, m_Fc, m_Xc, m_Zc, m_Zd, m_Yc;
};

}  // namespace

void simulateExact(const SimScenario& sc, const SimOptions& opt, const Prepared& p,
                   SimResult& res) {
  LoopContext c(sc, opt, p, res);
  ExactDriver driver(c);
  runPhaseLoop(c, driver);
}

}  // namespace maxq::sim_detail
