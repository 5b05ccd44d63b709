// The frequency grid of every frequency-domain analysis: `points` frequencies spaced
// logarithmically from wmin to wmax (rad/s), w_k = 10^(log10 wmin + k (log10 wmax - log10 wmin)
// / (points - 1)), k = 0 .. points-1 (Matlab's logspace(log10 wmin, log10 wmax, points)).
// One type for the FREQUENCY CONTROL ANALYSIS dataset (LoopAnalysisSpec::grid), the command
// line's --wmin --wmax --points and the GUI's singular-value dialog, with one rule set and one
// default: the Flixan example's logspace(-4, 2.5, 25000).
#pragma once

#include <vector>

namespace maxq {

struct FrequencyGrid {
  double wmin = 1e-4;                // rad/s, finite, > 0
  double wmax = 316.22776601683796;  // rad/s (10^2.5), finite, > wmin
  int points = 25000;                // 2 .. limits::kMaxFrequencyPoints (docs/limits.md)

  // Throws MaxqError "FrequencyGrid.<field> = <value>: <rule>" (common/option_check.hpp).
  void validate() const;
  // The frequencies, ascending (validate() first: an invalid grid gives what logspace gives).
  std::vector<double> frequencies() const;
  bool operator==(const FrequencyGrid&) const = default;
};

}  // namespace maxq
