#include "sim/integrator_options.hpp"

#include <cmath>
#include <sstream>

#include "common/diagnostics.hpp"
#include "common/option_check.hpp"

#include <sundials/sundials_config.h>

namespace maxq {

void IntegratorOptions::validate() const {
  MAXQ_CHECK_OPTION(relTol > 0 && relTol < 1, IntegratorOptions, relTol, "must be > 0 and < 1");
  MAXQ_CHECK_OPTION(absTol > 0 && std::isfinite(absTol), IntegratorOptions, absTol,
                    "must be > 0 and finite");
  MAXQ_CHECK_OPTION(maxStep >= 0 && std::isfinite(maxStep), IntegratorOptions, maxStep,
                    "must be 0 (no limit) or > 0");
  MAXQ_CHECK_OPTION(initialStep >= 0 && std::isfinite(initialStep), IntegratorOptions, initialStep,
                    "must be 0 (automatic) or > 0");
  const int top = method == Method::Adams ? 12 : 5;
  MAXQ_CHECK_OPTION(maxOrder >= 0 && maxOrder <= top, IntegratorOptions, maxOrder,
                    method != Method::Adams ? "must be 0 (default) or 1..5 for BDF"
                                            : "must be 0 (default) or 1..12 for Adams");
  MAXQ_CHECK_OPTION(maxStepsPerOutput >= 1, IntegratorOptions, maxStepsPerOutput, "must be >= 1");
  MAXQ_CHECK_OPTION(maxEvents >= 1, IntegratorOptions, maxEvents, "must be >= 1");
}

std::string methodName(IntegratorOptions::Method m) {
  switch (m) {
    case IntegratorOptions::Method::Bdf: return "BDF";
    case IntegratorOptions::Method::Adams: return "Adams";
    case IntegratorOptions::Method::Exact: return "exact";
  }
  return "?";
}

std::string sundialsVersion() { return SUNDIALS_VERSION; }

}  // namespace maxq
