// Display data from frequency responses: singular values, Bode, Nichols, and the Nichols chart
// grid. Everything returns data; nothing plots.
//
// * sigma: the singular values of G(jw) (p x m), descending, min(p, m) per frequency, plus the
//   largest value over the grid and its frequency (a grid peak, not an H-infinity norm).
//   sigma(sys, w, options) evaluates G with FreqOptions::normwiseCancellation set: singular
//   values are accurate to about eps sigma_max in any case, so a weak channel is not re-solved.
// * bode: |G_ij(jw)| in dB and the phase in degrees on a CONSISTENT branch, independent of the
//   grid: the branch is fixed at a reference frequency far below the grid where
//   G(s) ~ K s^-k (k = integrators minus zeros at the origin, found from the slope of |G|), so
//   that the phase there is arg(K) - 90 k with arg(K) in (-180, 180]: k integrators start at
//   -90 k deg, a negative gain at +180. The phase is then followed continuously from that
//   frequency through the grid; a step of more than 30 deg between neighbours is subdivided on the
//   exact response (and every lightly damped pole frequency inside an interval is visited), so a
//   coarse grid gives the same branch as a dense one. A jump left at a pole exactly on the axis is
//   taken as the principal step.
// * nichols: the same phase (deg) and magnitude (dB) of the channel, paired per frequency.
// * nicholsGrid: curves of constant closed-loop magnitude |T| (dB) and constant closed-loop
//   phase arg T (deg), T = L / (1 + L), drawn as open-loop phase (deg) vs open-loop |L| (dB)
//   over a phase window (default [-360, 0]).
#pragma once

#include <string>
#include <vector>

#include "analysis/frequency_response.hpp"

namespace maxq {

struct SigmaData {
  std::vector<double> w;  // rad/s
  Eigen::MatrixXd sv;     // min(p, m) x N, absolute (not dB), descending per column
  double peak = 0.0;      // max over the grid of the largest singular value
  double wPeak = 0.0;     // its frequency
};
SigmaData sigma(const FrequencyResponse& r);
SigmaData sigma(const StateSpace& sys, const std::vector<double>& w,
                const FreqOptions& options = {});

struct BodeData {
  std::vector<double> w;                       // rad/s
  std::vector<std::complex<double>> response;  // G_ij(jw)
  std::vector<double> magDb;                   // 20 log10 |G|
  std::vector<double> phaseDeg;                // continuous phase on the branch described above
  int lowFrequencyOrder = 0;                   // k: G ~ K s^-k as w -> 0
};
// Channel (out, in), 0-based, of sys on the grid w (positive, increasing).
BodeData bode(const StateSpace& sys, int out, int in, const std::vector<double>& w,
              const FreqOptions& options = {});
// The same on an existing evaluator of a SISO system (1 input, 1 output; MaxqError otherwise), so
// that one reduction of A serves the Bode data and the margins of a loop (core/project/loop_analysis).
BodeData bode(const FrequencyEvaluator& siso, const std::vector<double>& w,
              const FreqOptions& options = {});

// Overlays on one phase branch (e.g. nominal and engine-out loci of one axis). Every curve after
// the first is shifted by one whole number of turns (360 k deg, the same k at every frequency) so
// that, at its own gain crossovers (grid intervals where |G| passes 0 dB; where |G| is closest to
// 0 dB when it never does), its phase lies closest to the first curve's phase at the same
// frequencies (linear in log w on the first curve's grid). Returns the shift of each curve in deg
// (0 for the first). Curves without a finite phase are left alone.
std::vector<double> alignPhaseBranches(const std::vector<BodeData*>& curves);

struct NicholsData {
  std::vector<double> w, phaseDeg, magDb;
};
NicholsData nichols(const StateSpace& sys, int out, int in, const std::vector<double>& w,
                    const FreqOptions& options = {});
NicholsData nichols(const BodeData& b);

struct NicholsGridOptions {
  std::vector<double> magnitudesDb = {-20, -12, -6, -3, -1, -0.5, 0, 0.25, 0.5, 1, 3, 6, 12};
  std::vector<double> phasesDeg = {-1,   -5,   -10,  -20,  -30,  -45,  -60,  -90, -120,
                                   -150, -180, -210, -240, -270, -300, -330, -359};
  double phaseMin = -360.0, phaseMax = 0.0;  // open-loop phase window, deg
  double dbMin = -40.0, dbMax = 40.0;        // open-loop magnitude window, dB
  int pointsPerCurve = 721;
  void validate() const;
};
struct NicholsGridLine {
  enum class Kind { ClosedLoopMagnitude, ClosedLoopPhase } kind;
  double value = 0.0;            // |T| in dB or arg T in deg
  std::vector<double> phaseDeg;  // open-loop phase, deg
  std::vector<double> magDb;     // open-loop magnitude, dB
};
// One line per (value, 360-deg copy, connected piece) inside the window.
std::vector<NicholsGridLine> nicholsGrid(const NicholsGridOptions& options = {});

}  // namespace maxq
