#include "analysis/frequency_grid.hpp"

#include <cmath>

#include "analysis/frequency_response.hpp"
#include "common/limits.hpp"
#include "common/option_check.hpp"

namespace maxq {

void FrequencyGrid::validate() const {
  MAXQ_CHECK_OPTION(std::isfinite(wmin) && wmin > 0, FrequencyGrid, wmin,
                    "must be > 0 rad/s and finite");
  MAXQ_CHECK_OPTION(std::isfinite(wmax) && wmax > wmin, FrequencyGrid, wmax,
                    "must be > wmin = " + optionValueText(wmin) + " rad/s and finite");
  MAXQ_CHECK_OPTION(
      points >= 2 && points <= limits::kMaxFrequencyPoints, FrequencyGrid, points,
      "must be between 2 and " + std::to_string(limits::kMaxFrequencyPoints) + " (docs/limits.md)");
}

std::vector<double> FrequencyGrid::frequencies() const {
  return logspace(std::log10(wmin), std::log10(wmax), points);
}

}  // namespace maxq
