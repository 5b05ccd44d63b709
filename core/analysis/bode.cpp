#include "analysis/bode.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <functional>

#include "common/diagnostics.hpp"
#include "common/option_check.hpp"

namespace maxq {

namespace {
using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

bool finite(cd z) { return std::isfinite(z.real()) && std::isfinite(z.imag()); }

// wrap into (-180, 180]
double wrap180(double deg) {
  double x = std::fmod(deg, 360.0);
  if (x > 180.0) x -= 360.0;
  if (x <= -180.0) x += 360.0;
  return x;
}

std::string num(double v) { return std::to_string(v); }
}  // namespace

SigmaData sigma(const FrequencyResponse& r) {
  SigmaData s;
  s.w = r.w;
  const int q = std::min(r.noutputs, r.ninputs);
  s.sv.resize(q, static_cast<Eigen::Index>(r.size()));
  for (size_t k = 0; k < r.size(); ++k) {
    Eigen::MatrixXcd G = r.at(k);
    if (!G.allFinite()) {
      s.sv.col(k).setConstant(INFINITY);
    } else if (q > 0) {
      s.sv.col(k) = Eigen::JacobiSVD<Eigen::MatrixXcd>(G).singularValues();
    }
    if (q > 0 && std::isfinite(s.sv(0, k)) && (k == 0 || s.sv(0, k) > s.peak)) {
      s.peak = s.sv(0, k);
      s.wPeak = r.w[k];
    }
  }
  return s;
}

SigmaData sigma(const StateSpace& sys, const std::vector<double>& w, const FreqOptions& options) {
  FreqOptions o = options;
  o.normwiseCancellation = true;  // singular values are accurate to eps sigma_max at best
  return sigma(freqResponse(sys, w, o));
}

BodeData bode(const StateSpace& sys, int out, int in, const std::vector<double>& w,
              const FreqOptions& options) {
  const StateSpace g = sisoChannel(sys, out, in);
  return bode(FrequencyEvaluator(g, options), w, options);
}

BodeData bode(const FrequencyEvaluator& ev, const std::vector<double>& w,
              const FreqOptions& options) {
  if (ev.ninputs() != 1 || ev.noutputs() != 1)
    throw MaxqError("bode: the evaluator must be SISO, it has " + std::to_string(ev.noutputs()) +
                    " outputs and " + std::to_string(ev.ninputs()) + " inputs");
  for (size_t k = 0; k < w.size(); ++k) {
    if (!(w[k] > 0.0) || !std::isfinite(w[k]))
      throw MaxqError("bode: frequency " + std::to_string(k + 1) + " = " + num(w[k]) +
                      " must be finite and > 0");
    if (k > 0 && !(w[k] > w[k - 1]))
      throw MaxqError("bode: frequencies must increase (point " + std::to_string(k + 1) + ")");
  }
  BodeData b;
  b.w = w;
  b.response = freqResponse(ev, w, options).channel(0, 0);
  b.magDb.resize(w.size());
  b.phaseDeg.assign(w.size(), NAN);
  for (size_t k = 0; k < w.size(); ++k) b.magDb[k] = 20.0 * std::log10(std::abs(b.response[k]));
  if (w.empty()) return b;
  auto G = [&ev](double x) { return ev.atFrequency(x)(0, 0); };

  // Poles: lightly damped ones are visited explicitly; the smallest nonzero |p| sets the start.
  const Eigen::VectorXcd poles = ev.poles();
  double pmax = 0.0, pmin = INFINITY;
  for (Eigen::Index k = 0; k < poles.size(); ++k) pmax = std::max(pmax, std::abs(poles(k)));
  std::vector<double> visit;
  for (Eigen::Index k = 0; k < poles.size(); ++k) {
    const double a = std::abs(poles(k));
    if (a > 1e-10 * std::max(1.0, pmax)) pmin = std::min(pmin, a);
    const double wi = std::abs(poles(k).imag()), sr = std::abs(poles(k).real());
    if (wi > 0.0 && sr < 0.5 * a) {
      visit.push_back(wi);
      if (wi - sr > 0.0) visit.push_back(wi - sr);
      visit.push_back(wi + sr);
    }
  }
  std::sort(visit.begin(), visit.end());

  // Reference frequency in the low-frequency asymptote G ~ K s^-k.
  auto slope = [&](double x) {
    return (std::log(std::abs(G(x))) - std::log(std::abs(G(x / 10.0)))) / std::log(10.0);
  };
  double wr = std::min(w.front(), std::isfinite(pmin) ? 1e-4 * pmin : w.front()) / 10.0;
  int order = 0;
  for (int it = 0; it < 12; ++it) {
    const double s1 = slope(wr), s2 = slope(wr / 10.0);
    if (!std::isfinite(s1) || !std::isfinite(s2)) break;
    const double r1 = std::round(s1);
    order = static_cast<int>(-r1);
    if (std::abs(s1 - r1) < 0.01 && std::abs(s2 - r1) < 0.01) break;
    if (wr / 1000.0 < std::numeric_limits<double>::min())
      break;  // a (sub)normal grid start: no lower
    wr /= 100.0;
  }
  b.lowFrequencyOrder = order;

  // Continuous phase: advance with subdivision of big steps.
  std::function<double(double, cd, double, cd, int)> step = [&](double wa, cd ga, double wb, cd gb,
                                                                int depth) {
    const double d = wrap180((std::arg(gb) - std::arg(ga)) * kDeg);
    if (std::abs(d) <= 30.0 || depth >= 40 || !(wb > wa * (1.0 + 1e-14))) return d;
    const double wm = std::sqrt(wa * wb);
    const cd gm = G(wm);
    if (!finite(gm) || gm == 0.0) return d;
    return step(wa, ga, wm, gm, depth + 1) + step(wm, gm, wb, gb, depth + 1);
  };
  size_t vi = 0;
  // from (wa, ga, phase) to (wb, gb) visiting the pole frequencies inside (wa, wb)
  auto advance = [&](double wa, cd ga, double phase, double wb, cd gb) {
    while (vi < visit.size() && visit[vi] <= wa) ++vi;
    while (vi < visit.size() && visit[vi] < wb) {
      const cd gv = G(visit[vi]);
      if (finite(gv) && gv != 0.0) {
        phase += step(wa, ga, visit[vi], gv, 0);
        wa = visit[vi];
        ga = gv;
      }
      ++vi;
    }
    return phase + step(wa, ga, wb, gb, 0);
  };

  cd ga = G(wr);
  double wa = wr;
  double phase;
  if (finite(ga) && ga != 0.0) {
    phase = wrap180(std::arg(ga) * kDeg + 90.0 * order) - 90.0 * order;
    // walk from wr to the first grid point, 10 points per decade
    const double decades = std::log10(w.front() / wr);  // finite and <= about 630 for wr > 0
    const int nsteps =
        std::isfinite(decades) && decades > 0.0
            ? std::max(1, static_cast<int>(std::ceil(10.0 * std::min(decades, 700.0))))
            : 1;
    for (int j = 1; j <= nsteps; ++j) {
      const double wb = j == nsteps ? w.front() : wr * std::pow(w.front() / wr, double(j) / nsteps);
      const cd gb = j == nsteps ? b.response.front() : G(wb);
      if (!finite(gb) || gb == 0.0) continue;
      phase = advance(wa, ga, phase, wb, gb);
      wa = wb;
      ga = gb;
    }
  } else {
    ga = b.response.front();
    wa = w.front();
    phase = std::arg(ga) * kDeg;
  }
  bool started = finite(ga) && ga != 0.0 && wa == w.front();
  if (started) b.phaseDeg[0] = phase;
  for (size_t k = started ? 1 : 0; k < w.size(); ++k) {
    const cd gb = b.response[k];
    if (!finite(gb) || gb == 0.0) continue;  // exactly on a pole or zero: NaN phase here
    if (!finite(ga) || ga == 0.0) {
      phase = std::arg(gb) * kDeg;
    } else
      phase = advance(wa, ga, phase, w[k], gb);
    b.phaseDeg[k] = phase;
    wa = w[k];
    ga = gb;
  }
  return b;
}

namespace {
// Phase of b at frequency x, linear in log w between grid points (NaN outside or on a NaN).
double phaseAt(const BodeData& b, double x) {
  if (b.w.empty() || !(x >= b.w.front()) || !(x <= b.w.back())) return NAN;
  const auto it = std::lower_bound(b.w.begin(), b.w.end(), x);
  const size_t k = static_cast<size_t>(it - b.w.begin());
  if (k == 0 || b.w[k] == x) return b.phaseDeg[k];
  const double t = std::log(x / b.w[k - 1]) / std::log(b.w[k] / b.w[k - 1]);
  return b.phaseDeg[k - 1] + t * (b.phaseDeg[k] - b.phaseDeg[k - 1]);
}
}  // namespace

std::vector<double> alignPhaseBranches(const std::vector<BodeData*>& curves) {
  std::vector<double> shifts(curves.size(), 0.0);
  if (curves.size() < 2 || !curves[0]) return shifts;
  const BodeData& ref = *curves[0];
  for (size_t c = 1; c < curves.size(); ++c) {
    BodeData* b = curves[c];
    if (!b) continue;
    // the overlay's gain crossovers on its grid
    std::vector<size_t> at;
    for (size_t k = 0; k + 1 < b->w.size(); ++k)
      if (std::isfinite(b->magDb[k]) && std::isfinite(b->magDb[k + 1]) &&
          (b->magDb[k] >= 0.0) != (b->magDb[k + 1] >= 0.0))
        at.push_back(std::abs(b->magDb[k]) <= std::abs(b->magDb[k + 1]) ? k : k + 1);
    if (at.empty()) {
      size_t best = b->w.size();
      for (size_t k = 0; k < b->w.size(); ++k)
        if (std::isfinite(b->magDb[k]) && std::isfinite(b->phaseDeg[k]) &&
            (best == b->w.size() || std::abs(b->magDb[k]) < std::abs(b->magDb[best])))
          best = k;
      if (best < b->w.size()) at.push_back(best);
    }
    double sum = 0.0;
    int count = 0;
    for (size_t k : at) {
      const double r = phaseAt(ref, b->w[k]);
      if (std::isfinite(r) && std::isfinite(b->phaseDeg[k])) {
        sum += r - b->phaseDeg[k];
        ++count;
      }
    }
    if (count == 0) continue;
    const double turns = std::round(sum / count / 360.0);
    if (turns == 0.0) continue;
    shifts[c] = 360.0 * turns;
    for (double& p : b->phaseDeg) p += shifts[c];
  }
  return shifts;
}

NicholsData nichols(const BodeData& b) { return {b.w, b.phaseDeg, b.magDb}; }

NicholsData nichols(const StateSpace& sys, int out, int in, const std::vector<double>& w,
                    const FreqOptions& options) {
  return nichols(bode(sys, out, in, w, options));
}

void NicholsGridOptions::validate() const {
  MAXQ_CHECK_OPTION(phaseMax > phaseMin, NicholsGridOptions, phaseMax,
                    "must exceed phaseMin = " + optionValueText(phaseMin));
  MAXQ_CHECK_OPTION(dbMax > dbMin, NicholsGridOptions, dbMax,
                    "must exceed dbMin = " + optionValueText(dbMin));
  MAXQ_CHECK_OPTION(pointsPerCurve >= 16, NicholsGridOptions, pointsPerCurve, "must be >= 16");
  for (size_t k = 0; k < phasesDeg.size(); ++k) {
    const std::string field = "phasesDeg[" + std::to_string(k) + "]";
    if (!(phasesDeg[k] < 0.0 && phasesDeg[k] > -360.0))
      throwOptionError("NicholsGridOptions", field.c_str(), optionValueText(phasesDeg[k]),
                       "closed-loop phases must be in (-360, 0)");
  }
}

std::vector<NicholsGridLine> nicholsGrid(const NicholsGridOptions& o) {
  o.validate();
  std::vector<NicholsGridLine> lines;
  auto emit = [&](NicholsGridLine::Kind kind, double value, const std::vector<cd>& Ls) {
    // continuous open-loop phase along the curve
    std::vector<double> ph, mg;
    double prev = 0.0;
    bool first = true;
    for (const cd& L : Ls) {
      if (!finite(L) || L == 0.0) continue;
      const double a = std::arg(L) * kDeg;
      prev = first ? a : prev + wrap180(a - prev);
      first = false;
      ph.push_back(prev);
      mg.push_back(20.0 * std::log10(std::abs(L)));
    }
    if (ph.empty()) return;
    const double lo = *std::min_element(ph.begin(), ph.end()),
                 hi = *std::max_element(ph.begin(), ph.end());
    const int j0 = static_cast<int>(std::floor((o.phaseMin - hi) / 360.0));
    const int j1 = static_cast<int>(std::ceil((o.phaseMax - lo) / 360.0));
    for (int j = j0; j <= j1; ++j) {
      NicholsGridLine cur{kind, value, {}, {}};
      auto flush = [&] {
        if (cur.phaseDeg.size() >= 2) lines.push_back(cur);
        cur.phaseDeg.clear();
        cur.magDb.clear();
      };
      for (size_t k = 0; k < ph.size(); ++k) {
        const double p = ph[k] + 360.0 * j;
        if (p >= o.phaseMin && p <= o.phaseMax && mg[k] >= o.dbMin && mg[k] <= o.dbMax) {
          cur.phaseDeg.push_back(p);
          cur.magDb.push_back(mg[k]);
        } else {
          flush();
        }
      }
      flush();
    }
  };
  const int N = o.pointsPerCurve;
  for (double mdb : o.magnitudesDb) {
    const double M = std::pow(10.0, mdb / 20.0);
    std::vector<cd> Ls(N);
    for (int k = 0; k < N; ++k) {
      const double th = -kPi + 2.0 * kPi * (k + 0.5) / N;  // never exactly 0
      const cd T = std::polar(M, th);
      Ls[k] = T / (1.0 - T);
    }
    emit(NicholsGridLine::Kind::ClosedLoopMagnitude, mdb, Ls);
  }
  for (double pdeg : o.phasesDeg) {
    std::vector<cd> Ls(N);
    for (int k = 0; k < N; ++k) {
      const double r = std::pow(10.0, -4.0 + 8.0 * k / (N - 1.0));
      const cd T = std::polar(r, pdeg / kDeg);
      Ls[k] = T / (1.0 - T);
    }
    emit(NicholsGridLine::Kind::ClosedLoopPhase, pdeg, Ls);
  }
  return lines;
}

}  // namespace maxq
