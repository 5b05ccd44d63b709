// Gain, phase and delay margins of a SISO loop transfer L under NEGATIVE feedback (u = -y),
// in the style of Matlab allmargin: every crossing is reported once.
//
// * Gain crossings |L(jw)| = 1 and phase crossings (L(jw) real negative, phase = -180 mod 360)
//   are bracketed on a dense log grid (plus the frequencies |Im p| of the poles of L, so a
//   resonance between grid points is not skipped) and refined by bisection on the exact L(jw)
//   until the bracket is below 1e-13 relative in w.
// * w = 0 is checked exactly: when L(0) is finite, real and negative (aero-unstable loops) it is a
//   phase crossing; |L(0)| > 1 there gives the LOWER gain margin (< 0 dB).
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

#include <optional>
#include <string>
#include <vector>

#include "analysis/frequency_response.hpp"
#include "linear/state_space.hpp"

namespace maxq {

struct MarginOptions {
  int points = 25000;         // log grid points (ignored when `grid` is given)
  double wmin = 0.0;          // rad/s; 0 = automatic (1/100 of the smallest nonzero |pole|)
  double wmax = 0.0;          // rad/s; 0 = automatic (100 x the largest |pole|)
  std::vector<double> grid;   // explicit grid (positive, increasing); overrides the above
  FreqOptions freq;           // engine and thread options for the grid pass
  void validate() const;      // throws MaxqError quoting field, value and rule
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

struct MarginReport {
  std::vector<GainMargin> gainMargins;    // increasing w
  std::vector<PhaseMargin> phaseMargins;  // increasing w
  std::vector<DelayMargin> delayMargins;  // PM > 0 crossings, increasing w
  std::optional<GainMargin> gm;           // closest to 0 dB
  std::optional<PhaseMargin> pm;          // smallest |PM|
  bool stable = false;                    // closed loop (unity negative feedback)
  Eigen::VectorXcd closedLoopPoles;
  double wmin = 0.0, wmax = 0.0;          // grid actually scanned
  int gridPoints = 0;
  // The lower (most negative dB, closest to 0) and upper (closest to 0 dB above 0) margins.
  std::optional<GainMargin> lowerGm() const;
  std::optional<GainMargin> upperGm() const;
};

// L must be SISO (1 input, 1 output); throws MaxqError otherwise, or when 1 + D = 0.
MarginReport margins(const StateSpace& L, const MarginOptions& options = {});

}  // namespace maxq
