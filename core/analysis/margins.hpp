// Gain, phase and delay margins of a SISO loop transfer L under NEGATIVE feedback (u = -y),
// in the style of Matlab allmargin: every crossing is reported once.
//
// * Gain crossings |L(jw)| = 1 and phase crossings (L(jw) real negative, phase = -180 mod 360)
//   are bracketed on a dense log grid (plus the frequencies |Im p| of the poles of L, so a
//   resonance between grid points is not skipped) and refined by bisection on the exact L(jw)
//   until the bracket is below 1e-13 relative in w.
// * w = 0 is decided from the structure of (A, B, C, D) before any reduction (zeroFrequencyValue):
//   a pole of L at s = 0 (a free integrator) gives |L(0)| = inf and never a w = 0 crossing. When
//   L(0) is finite, real and negative (aero-unstable loops) it is a phase crossing; |L(0)| > 1 there
//   gives the LOWER gain margin (< 0 dB).
// * |L| = 1 counts as a crossing only when |L| goes from strictly above 1 + 1e-12 to strictly below
//   1 - 1e-12 (or back) between grid points; points inside that band are on neither side. So a
//   loop with |L(0)| = 1 and |L| < 1 above (1/(s+1)) has no gain crossing (python-control agrees).
// * Poles on the imaginary axis away from the origin (|Re p| <= 1e-9 |p|): |L| is infinite there;
//   a sign change of Im L through such a pole is not a phase crossing. A note says so.
// * Gain margin at a phase crossing w_p: GM = -20 log10 |L(jw_p)| dB (> 0: upper, gain may rise;
//   < 0: lower, gain may fall by that much).
// * Phase margin at a gain crossing w_c: PM = 180 + arg L(jw_c), wrapped into (-180, 180] deg.
// * Delay margin: DM = PM pi/180 / w_c seconds. Listed in delayMargins only when PM > 0; a
//   crossing with PM <= 0 keeps its (negative or zero) value in PhaseMargin::delay but has no
//   delay margin (no positive delay is needed to reach -1 there; the loop is usually already on
//   the wrong side of -1).
// * Closed-loop stability from the eigenvalues of A - B (1 + D)^-1 C (unity negative feedback):
//   stable when every Re(p) < -1e-12 max(1, ||A_cl||_1).
// * Matlab margin picks: gm = the gain margin closest to 0 dB, pm = the phase margin closest to
//   0 deg (smallest |PM|).
#pragma once

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "analysis/frequency_response.hpp"
#include "linear/state_space.hpp"

namespace maxq {

struct MarginOptions {
  int points = 25000;        // log grid points (ignored when `grid` is given)
  double wmin = 0.0;         // rad/s; 0 = automatic (1/100 of the smallest nonzero |pole|)
  double wmax = 0.0;         // rad/s; 0 = automatic (100 x the largest |pole|)
  std::vector<double> grid;  // explicit grid (positive, increasing); overrides the above
  // L(jw) already evaluated on `grid` (e.g. the Bode pass of the same loop, same evaluator), so
  // the grid pass is not repeated; must have grid.size() entries. Not owned: it must outlive
  // the margins() call. nullptr = evaluate here.
  const std::vector<std::complex<double>>* gridValues = nullptr;
  FreqOptions freq;       // engine and thread options for the grid pass
  void validate() const;  // throws MaxqError quoting field, value and rule
};

struct GainMargin {
  double w = 0.0;   // phase-crossing frequency, rad/s (0 for the DC crossing)
  double db = 0.0;  // -20 log10 |L(jw)|: > 0 upper margin, < 0 lower margin
};
struct PhaseMargin {
  double w = 0.0;      // gain-crossing frequency, rad/s
  double deg = 0.0;    // in (-180, 180]
  double delay = 0.0;  // deg pi/180 / w, seconds (may be <= 0)
};
struct DelayMargin {
  double w = 0.0;  // gain-crossing frequency, rad/s
  double s = 0.0;  // seconds, > 0
};

// L(0) decided from the structure, before any reduction of A:
//  * n = 0, or B = 0 or C = 0 exactly: L(0) = D.
//  * rank(A) = n (column-pivoted Householder QR of A as given, pivots below n eps times the largest
//    count as zero): L(0) = D - C A^-1 B, finite.
//  * rank(A) < n and rank(A - B C) = n: infinite. (det(sI - A + BC) = det(sI - A) (1 + L(s) - D),
//    so 1 + L(0) - D = det(BC - A) / det(-A) with det(-A) = 0 and det(BC - A) != 0.)
//  * both singular (an integrator of A that L does not see shares s = 0 with one it may see): the
//    order at s = 0 is read from the slope of |L| (Hessenberg solve, no eigenvalues) between
//    1e-9 and 1e-8 times the scale of A; slope <= -0.5 means infinite, else L(0) ~ L(j 1e-9 s).
// `rule` names the case used, for the report.
struct ZeroFrequencyValue {
  bool infinite = false;             // a pole at s = 0 reaches L: |L(0)| = inf
  std::complex<double> value = 0.0;  // L(0) when finite
  int nullity = 0;                   // n - rank(A)
  std::string rule;
};
// L must be SISO with finite entries.
ZeroFrequencyValue zeroFrequencyValue(const StateSpace& L);

struct MarginReport {
  std::vector<GainMargin> gainMargins;    // increasing w
  std::vector<PhaseMargin> phaseMargins;  // increasing w
  std::vector<DelayMargin> delayMargins;  // PM > 0 crossings, increasing w
  std::optional<GainMargin> gm;           // closest to 0 dB
  std::optional<PhaseMargin> pm;          // smallest |PM|
  bool stable = false;                    // closed loop (unity negative feedback)
  Eigen::VectorXcd closedLoopPoles;
  double wmin = 0.0, wmax = 0.0;  // grid actually scanned
  int gridPoints = 0;
  ZeroFrequencyValue dc;           // L(0), decided from the structure
  std::vector<std::string> notes;  // e.g. "L = 0 at every frequency: no crossing"
  // The lower (most negative dB, closest to 0) and upper (closest to 0 dB above 0) margins.
  std::optional<GainMargin> lowerGm() const;
  std::optional<GainMargin> upperGm() const;
};

// L must be SISO (1 input, 1 output); throws MaxqError otherwise, when an entry of A, B, C or D
// is not finite, or when 1 + D = 0.
MarginReport margins(const StateSpace& L, const MarginOptions& options = {});
// The same with the reduction of L shared with the caller: `ev` must be an evaluator of L itself
// (same n, SISO; MaxqError otherwise), e.g. the one that also gives the loop's Bode data. With
// `closedLoopPoles`, the eigenvalues of A - B (1 + D)^-1 C are taken from the caller (for
// loop-at-a-time transfers of one system every loop closes to the same all-loops-closed matrix,
// so one eigenvalue computation serves them all) instead of being computed here.
MarginReport margins(const StateSpace& L, const FrequencyEvaluator& ev,
                     const MarginOptions& options,
                     const Eigen::VectorXcd* closedLoopPoles = nullptr);

}  // namespace maxq
