// simulate()'s entry (options, preparation, the choice of driver) and the result helpers; see
// simulator.hpp. The drivers: exact_sim.cpp (matrix exponentials) and cvode_sim.cpp (CVODE).
#include "sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "common/diagnostics.hpp"
#include "common/option_check.hpp"
#include "sim/input_table.hpp"
#include "sim/sim_internal.hpp"

namespace maxq {

void SimOptions::validate() const {
  integrator.validate();
  if (outputTimes.empty()) {
    MAXQ_CHECK_OPTION(outputInterval > 0 && std::isfinite(outputInterval), SimOptions,
                      outputInterval, "must be > 0 (seconds)");
  } else {
    for (size_t i = 0; i < outputTimes.size(); ++i) {
      if (!std::isfinite(outputTimes[i]) || (i && !(outputTimes[i] > outputTimes[i - 1]))) {
        const std::string field = "outputTimes[" + std::to_string(i) + "]";
        throwOptionError("SimOptions", field.c_str(), optionValueText(outputTimes[i]),
                         "output times must be finite and strictly increasing");
      }
    }
  }
}

int SimResult::column(const std::string& name) const { return findSignal(columns, name); }

std::string SimResult::limitReport() const {
  std::ostringstream os;
  if (limitEvents.empty()) os << "no limit was reached\n";
  for (const auto& e : limitEvents) {
    os << "t = " << std::setprecision(6) << std::fixed << e.start << " s: '" << e.channel << "' at "
       << (e.upper ? "upper" : "lower") << " limit " << std::defaultfloat << std::setprecision(6)
       << e.limit << " for " << std::fixed << e.duration() << " s"
       << (e.endedByRunEnd ? " (still saturated at the end)" : "") << std::defaultfloat << '\n';
  }
  return os.str();
}

std::string simResultCsv(const SimResult& r) {
  std::vector<std::string> header{"t (s)"};
  for (const auto& c : r.columns) header.push_back(c.label());
  return formatCsv(header, r.t, r.y);
}

SimResult simulate(const SimScenario& sc, const SimOptions& opt) {
  opt.validate();
  SimResult res;
  const sim_detail::Prepared prep = sim_detail::prepare(sc, opt, res);
  if (opt.integrator.method == IntegratorOptions::Method::Exact)
    sim_detail::simulateExact(sc, opt, prep, res);
  else
    sim_detail::simulateCvode(sc, opt, prep, res);
  return res;
}

}  // namespace maxq
