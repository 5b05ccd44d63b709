#include "analysis/margins.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include "common/diagnostics.hpp"

namespace maxq {

namespace {
using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// Bisection in log w on the sign of f between lo and hi (f(lo) and f(hi) differ in sign class
// `f >= 0`), to a relative bracket of 1e-13 (or 200 halvings).
double bisect(double lo, double hi, const std::function<double(double)>& f) {
  const bool posLo = f(lo) >= 0.0;
  double a = std::log(lo), b = std::log(hi);
  for (int it = 0; it < 200 && (b - a) > 1e-13; ++it) {
    const double mid = 0.5 * (a + b);
    if ((f(std::exp(mid)) >= 0.0) == posLo) a = mid;
    else b = mid;
  }
  return std::exp(0.5 * (a + b));
}

double wrapPhaseMargin(double deg) {
  double pm = std::fmod(deg, 360.0);
  if (pm > 180.0) pm -= 360.0;
  if (pm <= -180.0) pm += 360.0;
  return pm;
}
}  // namespace

void MarginOptions::validate() const {
  auto bad = [](const std::string& field, const std::string& value, const std::string& rule) {
    throw MaxqError("MarginOptions." + field + " = " + value + ": " + rule);
  };
  if (grid.empty() && points < 16) bad("points", std::to_string(points), "must be >= 16");
  if (!(wmin >= 0.0) || !std::isfinite(wmin)) bad("wmin", num(wmin), "must be finite and >= 0 (0 = automatic)");
  if (!(wmax >= 0.0) || !std::isfinite(wmax)) bad("wmax", num(wmax), "must be finite and >= 0 (0 = automatic)");
  if (wmin > 0.0 && wmax > 0.0 && !(wmax > wmin)) bad("wmax", num(wmax), "must exceed wmin = " + num(wmin));
  for (size_t k = 0; k < grid.size(); ++k) {
    if (!(grid[k] > 0.0) || !std::isfinite(grid[k]))
      bad("grid[" + std::to_string(k) + "]", num(grid[k]), "must be finite and > 0");
    if (k > 0 && !(grid[k] > grid[k - 1]))
      bad("grid[" + std::to_string(k) + "]", num(grid[k]), "must be greater than the previous point");
  }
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

MarginReport margins(const StateSpace& Lin, const MarginOptions& options) {
  options.validate();
  StateSpace L = Lin;
  L.validate();
  if (L.ninputs() != 1 || L.noutputs() != 1)
    throw MaxqError("margins: loop transfer '" + L.title + "' must be SISO, it has " +
                    std::to_string(L.noutputs()) + " outputs and " + std::to_string(L.ninputs()) +
                    " inputs (pick a channel or open one loop with loopAtATime)");
  MarginReport rep;
  const double d = L.D(0, 0);
  if (1.0 + d == 0.0) throw MaxqError("margins: 1 + D = 0 for '" + L.title + "': the closed loop is ill-posed");

  // Closed-loop stability.
  const int n = L.nstates();
  if (n > 0) {
    Eigen::MatrixXd Acl = L.A - L.B * (1.0 / (1.0 + d)) * L.C;
    rep.closedLoopPoles = Eigen::EigenSolver<Eigen::MatrixXd>(Acl, false).eigenvalues();
    const double tol = 1e-12 * std::max(1.0, Acl.cwiseAbs().colwise().sum().maxCoeff());
    rep.stable = (rep.closedLoopPoles.real().array() < -tol).all();
  } else {
    rep.stable = true;
  }

  FrequencyEvaluator ev(L, options.freq);
  auto Lat = [&ev](double w) { return ev.atFrequency(w)(0, 0); };
  const Eigen::VectorXcd poles = ev.poles();

  // Grid.
  std::vector<double> grid = options.grid;
  if (grid.empty()) {
    double pmin = INFINITY, pmax = 0.0;
    for (Eigen::Index k = 0; k < poles.size(); ++k) pmax = std::max(pmax, std::abs(poles(k)));
    for (Eigen::Index k = 0; k < poles.size(); ++k) {
      const double a = std::abs(poles(k));
      if (a > 1e-10 * std::max(1.0, pmax)) pmin = std::min(pmin, a);
    }
    if (!std::isfinite(pmin)) pmin = pmax = 1.0;
    double wlo = options.wmin > 0.0 ? options.wmin : 0.01 * pmin;
    double whi = options.wmax > 0.0 ? options.wmax : 100.0 * std::max(pmax, pmin);
    if (options.wmax == 0.0)  // gain crossings of a high-gain loop beyond the poles
      for (int k = 0; k < 12 && std::abs(Lat(whi)) >= 1.0 && std::abs(d) < 1.0; ++k) whi *= 10.0;
    if (options.wmin == 0.0) {  // a crossing between 0 and wlo
      const double l0 = std::abs(Lat(0.0));
      const bool dcAbove = !std::isfinite(l0) || l0 >= 1.0;
      for (int k = 0; k < 12 && ((std::abs(Lat(wlo)) >= 1.0) != dcAbove); ++k) wlo /= 10.0;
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
  const std::vector<cd> Lg = freqResponse(ev, grid, options.freq).channel(0, 0);

  auto finite = [](cd z) { return std::isfinite(z.real()) && std::isfinite(z.imag()); };

  // DC phase crossing.
  const cd l0 = Lat(0.0);
  if (finite(l0) && l0.real() < 0.0 && std::abs(l0.imag()) <= 1e-12 * std::abs(l0))
    rep.gainMargins.push_back({0.0, -20.0 * std::log10(std::abs(l0))});

  auto logMag = [&](double w) { return std::log(std::abs(Lat(w))); };
  auto imagPart = [&](double w) { return Lat(w).imag(); };
  for (size_t k = 0; k + 1 < grid.size(); ++k) {
    const cd a = Lg[k], b = Lg[k + 1];
    if (!finite(a) || !finite(b)) continue;
    // gain crossing
    if ((std::abs(a) >= 1.0) != (std::abs(b) >= 1.0)) {
      const double wc = bisect(grid[k], grid[k + 1], logMag);
      const cd lc = Lat(wc);
      if (finite(lc)) {
        const double pm = wrapPhaseMargin(180.0 + std::arg(lc) * 180.0 / kPi);
        rep.phaseMargins.push_back({wc, pm, pm * kPi / 180.0 / wc});
      }
    }
    // phase crossing: Im L changes sign; keep it when L is real negative at the refined point
    if ((a.imag() >= 0.0) != (b.imag() >= 0.0) && (a.real() < 0.0 || b.real() < 0.0)) {
      const double wp = bisect(grid[k], grid[k + 1], imagPart);
      const cd lp = Lat(wp);
      if (finite(lp) && lp.real() < 0.0 && std::abs(lp.imag()) <= 1e-6 * std::abs(lp))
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
