#include "vehicle/trim.hpp"

#include "common/option_check.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "vehicle/mixing_logic.hpp"
#include "vehicle/vehicle_model.hpp"

namespace maxq {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kPerDeg = 180.0 / M_PI;
const char* const kAxisName[3] = {"roll", "pitch", "yaw"};

std::string num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

Eigen::Matrix3d skew(const Eigen::Vector3d& l) {
  Eigen::Matrix3d S;
  S << 0, -l.z(), l.y(), l.z(), 0, -l.x(), -l.y(), l.x(), 0;
  return S;
}

void throwOnInputErrors(const VehicleData& v) {
  const Diagnostics diag = validate(v);
  if (!diag.hasErrors()) return;
  for (const auto& d : diag.all())
    if (d.severity == Severity::Error)
      throw MaxqError("trim of vehicle '" + v.title + "': " + d.message, d.where);
}

}  // namespace

const char* effectorKindName(EffectorKind k) {
  switch (k) {
    case EffectorKind::PitchGimbal: return "pitch gimbal";
    case EffectorKind::YawGimbal: return "yaw gimbal";
    case EffectorKind::Throttle: return "throttle";
  }
  return "?";
}

double TrimEffector::displayValue() const {
  return kind == EffectorKind::Throttle ? value : value * kPerDeg;
}
double TrimEffector::displayLimit() const {
  return kind == EffectorKind::Throttle ? limit : limit * kPerDeg;
}

void TrimOptions::validate() const {
  MAXQ_CHECK_OPTION(dispersionAlphaDeg >= 0.0 && dispersionAlphaDeg < 90.0, TrimOptions,
                    dispersionAlphaDeg, "must be >= 0 and < 90 (deg)");
  MAXQ_CHECK_OPTION(dispersionBetaDeg >= 0.0 && dispersionBetaDeg < 90.0, TrimOptions,
                    dispersionBetaDeg, "must be >= 0 and < 90 (deg)");
  MAXQ_CHECK_OPTION(regularization > 0.0 && regularization < 1e-4, TrimOptions, regularization,
                    "must be > 0 and < 1e-4");
  MAXQ_CHECK_OPTION(feasibilityTolerance > 0.0 && feasibilityTolerance < 1e-2, TrimOptions,
                    feasibilityTolerance, "must be > 0 and < 1e-2");
  for (size_t k = 0; k < failedEngines.size(); ++k)
    if (failedEngines[k] < 1)
      throwOptionError("TrimOptions", ("failedEngines[" + std::to_string(k) + "]").c_str(),
                       optionValueText(failedEngines[k]), "engine numbers are >= 1");
}

Eigen::VectorXd boundedLeastSquares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                    const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, double mu,
                                    int* iterations) {
  const int n = static_cast<int>(A.cols());
  // state: 0 free, +1 at hi, -1 at lo, 2 fixed (lo == hi)
  std::vector<int> state(n, 0);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
  for (int j = 0; j < n; ++j) {
    z(j) = std::clamp(0.0, lo(j), hi(j));
    if (!(hi(j) > lo(j))) state[j] = 2, z(j) = lo(j);
  }
  const double sq = std::sqrt(mu);
  auto freeSet = [&] {
    std::vector<int> F;
    for (int j = 0; j < n; ++j)
      if (state[j] == 0) F.push_back(j);
    return F;
  };
  // Minimizer over the free variables with the others held: [A_F; sqrt(mu) I] z_F = [r; 0], or
  // (mu = 0) the minimum-norm least-squares solution.
  auto solveFree = [&](const std::vector<int>& F, bool regularized) {
    Eigen::VectorXd r = b;
    for (int j = 0; j < n; ++j)
      if (state[j] != 0) r -= A.col(j) * z(j);
    const int nf = static_cast<int>(F.size());
    Eigen::MatrixXd AF(A.rows(), nf);
    for (int k = 0; k < nf; ++k) AF.col(k) = A.col(F[k]);
    if (!regularized) return Eigen::VectorXd(AF.completeOrthogonalDecomposition().solve(r));
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(A.rows() + nf, nf);
    M.topRows(A.rows()) = AF;
    M.bottomRows(nf) = sq * Eigen::MatrixXd::Identity(nf, nf);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(A.rows() + nf);
    rhs.head(A.rows()) = r;
    return Eigen::VectorXd(M.colPivHouseholderQr().solve(rhs));
  };
  const double gtol = 1e-12 * std::max(1.0, (A.transpose() * b).cwiseAbs().maxCoeff());
  int it = 0;
  const int maxIt = 20 * (n + 1);
  for (; it < maxIt; ++it) {
    const std::vector<int> F = freeSet();
    bool moved = false;
    if (!F.empty()) {
      const Eigen::VectorXd zs = solveFree(F, true);
      double t = 1.0;
      for (size_t k = 0; k < F.size(); ++k) {
        const int j = F[k];
        const double d = zs(k) - z(j);
        if (zs(k) > hi(j) && d > 0.0) t = std::min(t, (hi(j) - z(j)) / d);
        if (zs(k) < lo(j) && d < 0.0) t = std::min(t, (lo(j) - z(j)) / d);
      }
      t = std::max(0.0, t);
      for (size_t k = 0; k < F.size(); ++k) z(F[k]) += t * (zs(k) - z(F[k]));
      if (t < 1.0) {
        moved = true;
        for (int j : F) {
          const double tol = 1e-13 * (hi(j) - lo(j));
          if (z(j) >= hi(j) - tol)
            z(j) = hi(j), state[j] = 1;
          else if (z(j) <= lo(j) + tol)
            z(j) = lo(j), state[j] = -1;
        }
      }
    }
    if (moved) continue;
    // Optimal on the free set: check the multipliers of the bound variables.
    const Eigen::VectorXd g = A.transpose() * (A * z - b) + mu * z;
    int release = -1;
    double worst = gtol;
    for (int j = 0; j < n; ++j) {
      const double viol = state[j] == 1 ? g(j) : state[j] == -1 ? -g(j) : 0.0;
      if (viol > worst) worst = viol, release = j;
    }
    if (release < 0) break;
    state[release] = 0;
  }
  // Polish: the free variables again without the Tikhonov term (exact residual, exact minimum
  // norm), kept when it stays inside the bounds.
  const std::vector<int> F = freeSet();
  if (!F.empty()) {
    const Eigen::VectorXd zs = solveFree(F, false);
    bool inside = true;
    for (size_t k = 0; k < F.size(); ++k) {
      const int j = F[k];
      const double tol = 1e-12 * (hi(j) - lo(j));
      if (zs(k) > hi(j) + tol || zs(k) < lo(j) - tol) inside = false;
    }
    if (inside)
      for (size_t k = 0; k < F.size(); ++k) z(F[k]) = std::clamp(zs(k), lo(F[k]), hi(F[k]));
  }
  if (iterations) *iterations = it + 1;
  return z;
}

TrimResult computeTrim(const VehicleData& v, const TrimOptions& opt) {
  opt.validate();
  throwOnInputErrors(v);
  for (int e : opt.failedEngines)
    if (e > static_cast<int>(v.engines.size()))
      throw MaxqError("trim of vehicle '" + v.title + "': failed engine " + std::to_string(e) +
                          " is out of range: the vehicle has engines 1.." +
                          std::to_string(v.engines.size()),
                      v.whereEngineCount);

  TrimResult res;
  res.vehicleTitle = v.title;
  res.forcesTrimmed = opt.trimForces;
  MixingOptions mo;
  mo.failedEngines = opt.failedEngines;
  const Eigen::VectorXd uMax = effectorAuthority(v, mo);
  const Eigen::MatrixXd Bc6 = rigidEffectiveness(v);  // 6 x nu: I^-1 dM, dF/m
  const int nu = static_cast<int>(uMax.size());
  const Eigen::Matrix3d I = v.mass.inertiaTensor();
  const double m = v.mass.mass;

  // ---- effectors ----
  {
    const auto gim = v.gimbalingEngines(), thr = v.throttlingEngines();
    auto add = [&](int engine, EffectorKind kind, const char* prefix) {
      TrimEffector e;
      e.engine = engine + 1;
      e.engineName = v.engines[engine].name;
      e.kind = kind;
      e.name = std::string(prefix) + std::to_string(engine + 1);
      res.effectors.push_back(e);
    };
    for (int i : gim) add(i, EffectorKind::PitchGimbal, "dp_");
    for (int i : gim) add(i, EffectorKind::YawGimbal, "dy_");
    for (int i : thr) add(i, EffectorKind::Throttle, "thr_");
  }

  // ---- untrimmed moment and force about the CG ----
  Eigen::Vector3d thrustForce = Eigen::Vector3d::Zero();
  for (const Engine& e : v.engines) {
    const Eigen::Vector3d F = e.thrustNominal * thrustDirection(e);
    thrustForce += F;
    res.thrustMoment += (e.gimbal - v.mass.cg).cross(F);
  }
  const AeroData& a = v.aero;
  const double qS = v.flight.dynamicPressure * a.S;
  const double al = v.flight.alphaDeg * kDeg, be = v.flight.betaDeg * kDeg;
  const Eigen::Vector3d lmrc = a.mrc - v.mass.cg;
  Eigen::Vector3d Faero(m * v.flight.Ax - thrustForce.x(),
                        qS * kPerDeg * (a.cyBeta * be + a.cyAlpha * al),
                        qS * kPerDeg * (a.czAlpha * al + a.czBeta * be));
  const Eigen::Vector3d Mmrc(qS * a.b * kPerDeg * (a.clBeta * be + a.clAlpha * al),
                             qS * a.c * kPerDeg * (a.cmAlpha * al + a.cmBeta * be),
                             qS * a.b * kPerDeg * (a.cnBeta * be + a.cnAlpha * al));
  res.aeroMoment = Mmrc + lmrc.cross(Faero);
  const Eigen::Vector3d M0 = res.thrustMoment + res.aeroMoment;
  const Eigen::Vector3d F0 = thrustForce + Faero;

  // ---- rows to trim (pdot qdot rdot [Ay Az]) ----
  std::vector<int> rows = {0, 1, 2};
  if (opt.trimForces) rows.insert(rows.end(), {4, 5});
  const int nr = static_cast<int>(rows.size());
  Eigen::VectorXd a0(nr);
  const Eigen::Vector3d w0 = I.ldlt().solve(M0);
  for (int k = 0; k < 3; ++k) a0(k) = w0(k);
  if (opt.trimForces) {
    a0(3) = (F0.y() - m * v.flight.Ay) / m;
    a0(4) = (F0.z() - m * v.flight.Az) / m;
  }
  Eigen::MatrixXd Bc(nr, nu);
  for (int k = 0; k < nr; ++k) Bc.row(k) = Bc6.row(rows[k]);
  const Eigen::MatrixXd BS = Bc * uMax.asDiagonal();
  const Eigen::VectorXd r = BS.rowwise().norm();
  const double rmax = r.size() ? r.maxCoeff() : 0.0;
  std::vector<int> active;  // rows with authority
  for (int k = 0; k < nr; ++k) {
    if (r(k) > 1e-12 * rmax && r(k) > 0.0) {
      active.push_back(k);
    } else {
      const std::string what = k < 3
                                   ? std::string("no authority in ") + kAxisName[k]
                                   : std::string("no authority in ") + (rows[k] == 4 ? "Ay" : "Az");
      res.notes.push_back(what + ": no working effector (with a limit > 0) acts on this axis");
      if (k < 3) res.authority[k].hasAuthority = false;
    }
  }
  const int na = static_cast<int>(active.size());
  Eigen::MatrixXd N(na, nu);
  Eigen::VectorXd bn(na);
  for (int k = 0; k < na; ++k) {
    N.row(k) = BS.row(active[k]) / r(active[k]);
    bn(k) = -a0(active[k]) / r(active[k]);
  }
  const Eigen::VectorXd lo = -Eigen::VectorXd::Ones(nu), hi = Eigen::VectorXd::Ones(nu);
  Eigen::VectorXd lo2 = lo, hi2 = hi;
  for (int j = 0; j < nu; ++j)
    if (!(uMax(j) > 0.0)) lo2(j) = hi2(j) = 0.0;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(nu);
  if (na > 0) z = boundedLeastSquares(N, bn, lo2, hi2, opt.regularization, &res.iterations);
  const Eigen::VectorXd u = uMax.cwiseProduct(z);

  // ---- results ----
  for (int j = 0; j < nu; ++j) {
    TrimEffector& e = res.effectors[j];
    e.value = u(j);
    e.limit = uMax(j);
    e.fraction = uMax(j) > 0.0 ? z(j) : 0.0;
    e.binding = uMax(j) > 0.0 && std::abs(z(j)) >= 1.0 - 1e-12;
    if (e.binding) res.binding.push_back(e.name);
  }
  const Eigen::MatrixXd BM = I * Bc6.topRows(3);  // ft-lb per unit input
  res.residualMoment = M0 + BM * u;
  if (opt.trimForces) {
    const Eigen::Vector3d Fres = F0 + m * (Bc6.bottomRows(3) * u);
    res.residualForce = Eigen::Vector2d(Fres.y() - m * v.flight.Ay, Fres.z() - m * v.flight.Az);
  }
  // Feasible: every trimmed row's residual below tolerance, in units of full authority (rows
  // without authority: relative to the untrimmed moment's scale).
  res.feasible = true;
  const Eigen::VectorXd resid = na > 0 ? Eigen::VectorXd(N * z - bn) : Eigen::VectorXd();
  if (na > 0 && resid.cwiseAbs().maxCoeff() > opt.feasibilityTolerance) res.feasible = false;
  {
    double momentScale = 1.0 + res.aeroMoment.norm(), forceScale = 1.0 + Faero.norm();
    for (const Engine& e : v.engines) {
      momentScale += std::abs(e.thrustNominal) * (e.gimbal - v.mass.cg).norm();
      forceScale += std::abs(e.thrustNominal);
    }
    for (int k = 0; k < nr; ++k)
      if (std::find(active.begin(), active.end(), k) == active.end()) {
        const bool bad = k < 3 ? std::abs(res.residualMoment(k)) > 1e-12 * momentScale
                               : std::abs(res.residualForce(k - 3)) > 1e-12 * forceScale;
        if (bad) res.feasible = false;
      }
  }
  if (!res.feasible) {
    std::ostringstream os;
    os << "trim infeasible: residual moment [" << num(res.residualMoment.x()) << ", "
       << num(res.residualMoment.y()) << ", " << num(res.residualMoment.z()) << "] ft-lb";
    if (!res.binding.empty()) {
      os << " with";
      for (const auto& b : res.binding) os << ' ' << b;
      os << " at their limits";
    }
    res.notes.push_back(os.str());
  }

  // ---- static performance about the trim ----
  // Through the mixing logic (moment rows with authority only).
  std::vector<int> axes;
  for (int k = 0; k < 3; ++k)
    if (res.authority[k].hasAuthority) axes.push_back(k);
  if (!axes.empty()) {
    Eigen::MatrixXd Bm(axes.size(), nu);
    for (size_t k = 0; k < axes.size(); ++k) Bm.row(k) = Bc6.row(axes[k]);
    const Eigen::MatrixXd K = weightedPseudoInverse(Bm, uMax);
    for (size_t k = 0; k < axes.size(); ++k) {
      auto reach = [&](double sign) {
        double s = std::numeric_limits<double>::infinity();
        for (int j = 0; j < nu; ++j) {
          const double kj = sign * K(j, k);
          if (!(uMax(j) > 0.0) || std::abs(kj) < 1e-300) continue;
          const double room = kj > 0.0 ? uMax(j) - u(j) : -uMax(j) - u(j);
          s = std::min(s, std::max(0.0, room / kj));
        }
        return std::isfinite(s) ? s : 0.0;
      };
      res.authority[axes[k]].pos = reach(1.0);
      res.authority[axes[k]].neg = reach(-1.0);
    }
  }
  // Attainable bounds without the mixing logic (each axis on its own, the others free).
  for (int k = 0; k < 3; ++k) {
    double up = 0.0, dn = 0.0;
    for (int j = 0; j < nu; ++j) {
      if (!(uMax(j) > 0.0)) continue;
      const double e1 = Bc6(k, j) * (uMax(j) - u(j)), e2 = Bc6(k, j) * (-uMax(j) - u(j));
      up += std::max({e1, e2, 0.0});
      dn += std::max({-e1, -e2, 0.0});
    }
    res.authority[k].attainablePos = up;
    res.authority[k].attainableNeg = dn;
  }
  // Aero disturbance of the dispersions.
  {
    const Eigen::Vector3d dFda(0.0, qS * kPerDeg * a.cyAlpha, qS * kPerDeg * a.czAlpha);
    const Eigen::Vector3d dFdb(0.0, qS * kPerDeg * a.cyBeta, qS * kPerDeg * a.czBeta);
    const Eigen::Vector3d dMda =
        Eigen::Vector3d(qS * a.b * kPerDeg * a.clAlpha, qS * a.c * kPerDeg * a.cmAlpha,
                        qS * a.b * kPerDeg * a.cnAlpha) +
        skew(lmrc) * dFda;
    const Eigen::Vector3d dMdb =
        Eigen::Vector3d(qS * a.b * kPerDeg * a.clBeta, qS * a.c * kPerDeg * a.cmBeta,
                        qS * a.b * kPerDeg * a.cnBeta) +
        skew(lmrc) * dFdb;
    const Eigen::LDLT<Eigen::Matrix3d> Ild = I.ldlt();
    const double da = opt.dispersionAlphaDeg * kDeg, db = opt.dispersionBetaDeg * kDeg;
    for (int k = 0; k < 3; ++k) {
      AxisAuthority& ax = res.authority[k];
      for (double sa : {1.0, -1.0})
        for (double sb : {1.0, -1.0}) {
          const Eigen::Vector3d acc = Ild.solve(dMda * (sa * da) + dMdb * (sb * db));
          const double d = acc(k);
          ax.disturbance = std::max(ax.disturbance, std::abs(d));
          if (std::abs(d) > 0.0) {
            const double have = d > 0.0 ? ax.neg : ax.pos;
            ax.ratio = std::min(ax.ratio, have / std::abs(d));
          }
        }
    }
  }
  return res;
}

}  // namespace maxq
