#include "analysis/margins.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include <Eigen/QR>

#include "common/diagnostics.hpp"
#include "common/option_check.hpp"

namespace maxq {

namespace {
using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

// Bisection in log w on the sign of f between lo and hi (f(lo) and f(hi) differ in sign class
// `f >= 0`), to a relative bracket of 1e-13 (or 200 halvings).
double bisect(double lo, double hi, const std::function<double(double)>& f) {
  const bool posLo = f(lo) >= 0.0;
  double a = std::log(lo), b = std::log(hi);
  for (int it = 0; it < 200 && (b - a) > 1e-13; ++it) {
    const double mid = 0.5 * (a + b);
    if ((f(std::exp(mid)) >= 0.0) == posLo)
      a = mid;
    else
      b = mid;
  }
  return std::exp(0.5 * (a + b));
}

double wrapPhaseMargin(double deg) {
  double pm = std::fmod(deg, 360.0);
  if (pm > 180.0) pm -= 360.0;
  if (pm <= -180.0) pm += 360.0;
  return pm;
}
std::string freqText(double w) {
  std::ostringstream os;
  os.precision(6);
  os << w;
  return os.str();
}

// |L| side of 1: +1 above 1 + 1e-12, -1 below 1 - 1e-12, 0 on the line (or not finite).
int gainSide(double mag) {
  if (!std::isfinite(mag)) return mag > 0 ? 1 : 0;
  if (mag > 1.0 + 1e-12) return 1;
  if (mag < 1.0 - 1e-12) return -1;
  return 0;
}
}  // namespace

ZeroFrequencyValue zeroFrequencyValue(const StateSpace& L) {
  ZeroFrequencyValue z;
  const int n = L.nstates();
  const double d = L.D.size() ? L.D(0, 0) : 0.0;
  if (n == 0 || L.B.isZero(0.0) || L.C.isZero(0.0)) {
    z.value = d;
    z.rule = n == 0 ? "static gain: L(0) = D" : "B = 0 or C = 0: L(s) = D";
    return z;
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(L.A);
  z.nullity = n - static_cast<int>(qr.rank());
  if (z.nullity == 0) {
    z.value = d - (L.C * qr.solve(L.B))(0, 0);
    z.rule = "A nonsingular: L(0) = D - C A^-1 B";
    return z;
  }
  const Eigen::MatrixXd Acl = L.A - L.B * L.C;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qrCl(Acl);
  if (qrCl.rank() == n) {
    z.infinite = true;
    z.rule = "A singular (nullity " + std::to_string(z.nullity) +
             "), A - B C nonsingular: a pole at s = 0, |L(0)| = inf";
    return z;
  }
  // Both singular: the order at s = 0 from the slope of |L| far below the smallest nonzero pivot.
  double sigma = 0.0;
  const auto& R = qr.matrixR();
  for (Eigen::Index k = 0; k < qr.rank(); ++k) {
    const double a = std::abs(R(k, k));
    if (a > 0.0 && (sigma == 0.0 || a < sigma)) sigma = a;
  }
  if (!(sigma > 0.0)) sigma = 1.0;
  FreqOptions fo;
  fo.method = FreqMethod::Hessenberg;
  FrequencyEvaluator ev(L, fo);
  const double w1 = 1e-9 * sigma, w2 = 1e-8 * sigma;
  const cd l1 = ev.atFrequency(w1)(0, 0), l2 = ev.atFrequency(w2)(0, 0);
  const double slope = (std::log10(std::abs(l2)) - std::log10(std::abs(l1)));
  if (!std::isfinite(std::abs(l1)) || slope <= -0.5) {
    z.infinite = true;
    z.rule =
        "A and A - B C singular; |L| rises as w -> 0 (slope " + freqText(slope) + "): |L(0)| = inf";
  } else {
    z.value = l1.real();
    z.rule = "A and A - B C singular; |L| flat as w -> 0 (slope " + freqText(slope) +
             "): L(0) ~ L(j" + freqText(w1) + ")";
  }
  return z;
}

void MarginOptions::validate() const {
  MAXQ_CHECK_OPTION(!grid.empty() || points >= 16, MarginOptions, points, "must be >= 16");
  MAXQ_CHECK_OPTION(wmin >= 0.0 && std::isfinite(wmin), MarginOptions, wmin,
                    "must be finite and >= 0 (0 = automatic)");
  MAXQ_CHECK_OPTION(wmax >= 0.0 && std::isfinite(wmax), MarginOptions, wmax,
                    "must be finite and >= 0 (0 = automatic)");
  MAXQ_CHECK_OPTION(!(wmin > 0.0 && wmax > 0.0) || wmax > wmin, MarginOptions, wmax,
                    "must exceed wmin = " + optionValueText(wmin));
  for (size_t k = 0; k < grid.size(); ++k) {
    const std::string field = "grid[" + std::to_string(k) + "]";
    if (!(grid[k] > 0.0) || !std::isfinite(grid[k]))
      throwOptionError("MarginOptions", field.c_str(), optionValueText(grid[k]),
                       "must be finite and > 0");
    if (k > 0 && !(grid[k] > grid[k - 1]))
      throwOptionError("MarginOptions", field.c_str(), optionValueText(grid[k]),
                       "must be greater than the previous point");
  }
  if (gridValues && gridValues->size() != grid.size())
    throwOptionError("MarginOptions", "gridValues", std::to_string(gridValues->size()) + " values",
                     "must have one value per grid point (" + std::to_string(grid.size()) + ")");
  freq.validate();
}

std::optional<GainMargin> MarginReport::lowerGm() const {
  std::optional<GainMargin> best;
  for (const auto& g : gainMargins)
    if (g.db < 0.0 && (!best || g.db > best->db)) best = g;
  return best;
}

std::optional<GainMargin> MarginReport::upperGm() const {
  std::optional<GainMargin> best;
  for (const auto& g : gainMargins)
    if (g.db > 0.0 && (!best || g.db < best->db)) best = g;
  return best;
}

namespace {
// The loop checks shared by both overloads (SISO, finite, 1 + D != 0).
void checkLoop(StateSpace& L) {
  L.validate();
  if (L.ninputs() != 1 || L.noutputs() != 1)
    throw MaxqError("margins: loop transfer '" + L.title + "' must be SISO, it has " +
                    std::to_string(L.noutputs()) + " outputs and " + std::to_string(L.ninputs()) +
                    " inputs (pick a channel or open one loop with loopAtATime)");
  auto allFinite = [](const Eigen::MatrixXd& M) { return M.size() == 0 || M.allFinite(); };
  if (!allFinite(L.A) || !allFinite(L.B) || !allFinite(L.C) || !allFinite(L.D))
    throw MaxqError("margins: loop transfer '" + L.title +
                    "' has a non-finite entry (NaN or Inf) in A, B, C or D");
  if (1.0 + L.D(0, 0) == 0.0)
    throw MaxqError("margins: 1 + D = 0 for '" + L.title + "': the closed loop is ill-posed");
}
}  // namespace

MarginReport margins(const StateSpace& Lin, const MarginOptions& options) {
  options.validate();
  StateSpace L = Lin;
  checkLoop(L);
  return margins(L, FrequencyEvaluator(L, options.freq), options, nullptr);
}

MarginReport margins(const StateSpace& Lin, const FrequencyEvaluator& ev,
                     const MarginOptions& options, const Eigen::VectorXcd* closedLoopPoles) {
  options.validate();
  StateSpace L = Lin;
  checkLoop(L);
  MarginReport rep;
  const double d = L.D(0, 0);

  // Closed-loop stability.
  const int n = L.nstates();
  if (ev.nstates() != n || ev.ninputs() != 1 || ev.noutputs() != 1)
    throw MaxqError("margins: the evaluator given for '" + L.title + "' has " +
                    std::to_string(ev.nstates()) + " states, " + std::to_string(ev.noutputs()) +
                    " outputs and " + std::to_string(ev.ninputs()) + " inputs; the loop has " +
                    std::to_string(n) + " states and is SISO");
  if (closedLoopPoles && closedLoopPoles->size() != n)
    throw MaxqError("margins: " + std::to_string(closedLoopPoles->size()) +
                    " closed-loop poles given for '" + L.title + "', which has " +
                    std::to_string(n) + " states");
  if (n > 0) {
    Eigen::MatrixXd Acl = L.A - L.B * (1.0 / (1.0 + d)) * L.C;
    rep.closedLoopPoles = closedLoopPoles
                              ? *closedLoopPoles
                              : Eigen::EigenSolver<Eigen::MatrixXd>(Acl, false).eigenvalues();
    const double tol = 1e-12 * std::max(1.0, Acl.cwiseAbs().colwise().sum().maxCoeff());
    rep.stable = (rep.closedLoopPoles.real().array() < -tol).all();
  } else {
    rep.stable = true;
  }

  rep.dc = zeroFrequencyValue(L);
  auto Lat = [&ev](double w) { return ev.atFrequency(w)(0, 0); };
  const Eigen::VectorXcd poles = ev.poles();
  const bool constantLoop = n == 0 || L.B.isZero(0.0) || L.C.isZero(0.0);
  if (constantLoop)
    rep.notes.push_back(
        d == 0.0
            ? "L = 0 at every frequency: no gain or phase crossing"
            : "L = D = " + freqText(d) +
                  " at every frequency: no gain crossing; a phase crossing only at w = 0, when D < 0");
  // Undamped poles away from the origin: |L| is infinite there, Im L may change sign through them.
  std::vector<double> axisPoles;
  for (Eigen::Index k = 0; k < poles.size(); ++k) {
    const double a = std::abs(poles(k)), wi = poles(k).imag();
    if (wi > 0.0 && std::abs(poles(k).real()) <= 1e-9 * a) axisPoles.push_back(wi);
  }
  std::sort(axisPoles.begin(), axisPoles.end());
  for (double wp : axisPoles)
    rep.notes.push_back(
        "pole on the imaginary axis at w = " + freqText(wp) +
        " rad/s: |L| is infinite there; a sign change of Im L through it is not a phase crossing");
  auto nearAxisPole = [&](double w) {
    for (double wp : axisPoles)
      if (std::abs(w - wp) <= 1e-8 * wp) return true;
    return false;
  };

  // Grid.
  std::vector<double> grid = options.grid;
  if (grid.empty()) {
    double pmin = INFINITY, pmax = 0.0;
    for (Eigen::Index k = 0; k < poles.size(); ++k) pmax = std::max(pmax, std::abs(poles(k)));
    // With exact poles at s = 0 (structural nullity > 0) the reduced ones scatter up to about
    // (n eps ||A||)^(1/n) around the origin; they do not set the low end of the grid.
    double zeroRadius = 1e-10 * std::max(1.0, pmax);
    if (rep.dc.nullity > 0)
      zeroRadius =
          std::max(zeroRadius,
                   std::pow(n * 2.2e-16 * std::max(1.0, L.A.cwiseAbs().colwise().sum().maxCoeff()),
                            1.0 / std::max(1, n)));
    for (Eigen::Index k = 0; k < poles.size(); ++k) {
      const double a = std::abs(poles(k));
      if (a > zeroRadius) pmin = std::min(pmin, a);
    }
    if (!std::isfinite(pmin)) pmin = pmax = 1.0;
    double wlo = options.wmin > 0.0 ? options.wmin : 0.01 * pmin;
    double whi = options.wmax > 0.0 ? options.wmax : 100.0 * std::max(pmax, pmin);
    if (options.wmax == 0.0)  // gain crossings of a high-gain loop beyond the poles
      for (int k = 0; k < 12 && std::abs(Lat(whi)) >= 1.0 && std::abs(d) < 1.0; ++k) whi *= 10.0;
    if (options.wmin == 0.0) {  // a crossing between 0 and wlo (none when |L(0)| is on the line)
      const int dcSide = rep.dc.infinite ? 1 : gainSide(std::abs(rep.dc.value));
      for (int k = 0; k < 12 && dcSide != 0 && gainSide(std::abs(Lat(wlo))) == -dcSide; ++k)
        wlo /= 10.0;
    }
    if (!(whi > wlo)) whi = wlo * 1e4;
    grid = logspace(std::log10(wlo), std::log10(whi), options.points);
    // resonances between grid points
    for (Eigen::Index k = 0; k < poles.size(); ++k) {
      const double wi = std::abs(poles(k).imag());
      if (wi > wlo && wi < whi) grid.push_back(wi);
    }
    std::sort(grid.begin(), grid.end());
    grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  }
  rep.wmin = grid.front();
  rep.wmax = grid.back();
  rep.gridPoints = static_cast<int>(grid.size());
  const bool haveValues = options.gridValues && !options.grid.empty();
  const std::vector<cd> evaluated =
      haveValues ? std::vector<cd>() : freqResponse(ev, grid, options.freq).channel(0, 0);
  const std::vector<cd>& Lg = haveValues ? *options.gridValues : evaluated;

  auto finite = [](cd z) { return std::isfinite(z.real()) && std::isfinite(z.imag()); };

  // DC phase crossing, from the structural L(0): never when L has a pole at s = 0.
  if (!rep.dc.infinite) {
    const cd l0 = rep.dc.value;
    if (finite(l0) && l0.real() < 0.0 && std::abs(l0.imag()) <= 1e-12 * std::abs(l0))
      rep.gainMargins.push_back({0.0, -20.0 * std::log10(std::abs(l0))});
  }
  if (constantLoop) {
    for (const auto& p : rep.phaseMargins)
      if (p.deg > 0.0) rep.delayMargins.push_back({p.w, p.delay});
    for (const auto& g : rep.gainMargins)
      if (!rep.gm || std::abs(g.db) < std::abs(rep.gm->db)) rep.gm = g;
    return rep;
  }

  auto logMag = [&](double w) { return std::log(std::abs(Lat(w))); };
  auto imagPart = [&](double w) { return Lat(w).imag(); };
  // Gain crossings: between the last point strictly on one side of |L| = 1 and the next point
  // strictly on the other side (points within 1e-12 of 1 are on neither side).
  size_t lastSided = grid.size();
  int lastSide = 0;
  for (size_t k = 0; k < grid.size(); ++k) {
    if (!finite(Lg[k])) {
      lastSided = grid.size();
      lastSide = 0;
      continue;
    }
    const int side = gainSide(std::abs(Lg[k]));
    if (side == 0) continue;
    if (lastSide != 0 && side != lastSide && lastSided < k) {
      const double wc = bisect(grid[lastSided], grid[k], logMag);
      const cd lc = Lat(wc);
      if (finite(lc) && !nearAxisPole(wc)) {
        const double pm = wrapPhaseMargin(180.0 + std::arg(lc) * 180.0 / kPi);
        rep.phaseMargins.push_back({wc, pm, pm * kPi / 180.0 / wc});
      }
    }
    lastSided = k;
    lastSide = side;
  }
  for (size_t k = 0; k + 1 < grid.size(); ++k) {
    const cd a = Lg[k], b = Lg[k + 1];
    if (!finite(a) || !finite(b)) continue;
    // phase crossing: Im L changes sign; keep it when L is real negative at the refined point
    if ((a.imag() >= 0.0) != (b.imag() >= 0.0) && (a.real() < 0.0 || b.real() < 0.0)) {
      const double wp = bisect(grid[k], grid[k + 1], imagPart);
      const cd lp = Lat(wp);
      if (finite(lp) && lp.real() < 0.0 && std::abs(lp.imag()) <= 1e-6 * std::abs(lp) &&
          !nearAxisPole(wp))
        rep.gainMargins.push_back({wp, -20.0 * std::log10(std::abs(lp))});
    }
  }
  for (const auto& p : rep.phaseMargins)
    if (p.deg > 0.0) rep.delayMargins.push_back({p.w, p.delay});
  for (const auto& g : rep.gainMargins)
    if (!rep.gm || std::abs(g.db) < std::abs(rep.gm->db)) rep.gm = g;
  for (const auto& p : rep.phaseMargins)
    if (!rep.pm || std::abs(p.deg) < std::abs(rep.pm->deg)) rep.pm = p;
  return rep;
}

}  // namespace maxq
