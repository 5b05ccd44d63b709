#include "sim/integrator_options.hpp"

#include <cmath>
#include <sstream>

#include "common/diagnostics.hpp"

#include <sundials/sundials_config.h>

namespace maxq {

namespace {
template <class T>
[[noreturn]] void bad(const char* field, T value, const char* rule) {
  std::ostringstream os;
  os << "integrator option " << field << " = " << value << ": " << rule;
  throw MaxqError(os.str());
}
}  // namespace

void IntegratorOptions::validate() const {
  if (!(relTol > 0 && relTol < 1)) bad("relTol", relTol, "must be > 0 and < 1");
  if (!(absTol > 0 && std::isfinite(absTol))) bad("absTol", absTol, "must be > 0 and finite");
  if (!(maxStep >= 0 && std::isfinite(maxStep))) bad("maxStep", maxStep, "must be 0 (no limit) or > 0");
  if (!(initialStep >= 0 && std::isfinite(initialStep)))
    bad("initialStep", initialStep, "must be 0 (automatic) or > 0");
  const int top = method == Method::Adams ? 12 : 5;
  if (maxOrder < 0 || maxOrder > top)
    bad("maxOrder", maxOrder, method != Method::Adams ? "must be 0 (default) or 1..5 for BDF"
                                                    : "must be 0 (default) or 1..12 for Adams");
  if (maxStepsPerOutput < 1) bad("maxStepsPerOutput", maxStepsPerOutput, "must be >= 1");
  if (maxEvents < 1) bad("maxEvents", maxEvents, "must be >= 1");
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
