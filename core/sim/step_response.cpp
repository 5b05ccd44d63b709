#include "sim/step_response.hpp"

#include <cmath>

#include "common/option_check.hpp"
#include "common/text.hpp"

namespace maxq {

void StepResponseSpec::validate() const {
  MAXQ_CHECK_OPTION(!inputs.empty(), StepResponseSpec, inputs,
                    "must hold at least one input to step");
  MAXQ_CHECK_OPTION(!outputs.empty(), StepResponseSpec, outputs, "must hold at least one output");
  MAXQ_CHECK_OPTION(std::isfinite(amplitude) && amplitude != 0, StepResponseSpec, amplitude,
                    "must be a finite, nonzero number (input units)");
  MAXQ_CHECK_OPTION(std::isfinite(tEnd) && tEnd > 0, StepResponseSpec, tEnd,
                    "must be > 0 s and finite");
  MAXQ_CHECK_OPTION(std::isfinite(dt) && dt > 0 && dt <= tEnd, StepResponseSpec, dt,
                    "must be > 0 and <= tEnd = " + optionValueText(tEnd) + " s");
  MAXQ_CHECK_OPTION(
      tEnd / dt <= 1e6, StepResponseSpec, dt,
      "must give at most 1000000 output rows (tEnd / dt, tEnd = " + optionValueText(tEnd) + " s)");
}

namespace {
void requireSignals(const std::vector<std::string>& names, const std::vector<Signal>& list,
                    const char* what, const StateSpace& system) {
  for (const std::string& n : names)
    if (findSignal(list, n) < 0) {
      std::vector<std::string> known;
      for (const Signal& s : list) known.push_back(s.name);
      throw MaxqError("system " + quotedName(system.title) + " has no " + what + " named " +
                      quotedName(n) + " (" + namesOnOffer(known) + ")");
    }
}
}  // namespace

std::vector<SimResult> stepResponses(
    const StateSpace& system, const StepResponseSpec& spec,
    const std::function<bool(double fraction, const std::string& what)>& progress) {
  spec.validate();
  requireSignals(spec.inputs, system.inputs, "input", system);
  requireSignals(spec.outputs, system.outputs, "output", system);
  std::vector<SimResult> results;
  const size_t n = spec.inputs.size();
  for (size_t k = 0; k < n; ++k) {
    const std::string& input = spec.inputs[k];
    if (progress && !progress(static_cast<double>(k) / static_cast<double>(n), "step in " + input))
      throw MaxqError("cancelled before the step in " + input + " (" + std::to_string(k) + " of " +
                      std::to_string(n) + " runs done)");
    SimScenario sc;
    SimPhase ph;
    ph.plant = system;
    sc.phases.push_back(ph);
    sc.inputs[input] = InputSignal::step(spec.amplitude, 0.0);
    sc.tEnd = spec.tEnd;
    sc.record = spec.outputs;
    SimOptions so;
    so.outputInterval = spec.dt;
    results.push_back(simulate(sc, so));
  }
  return results;
}

}  // namespace maxq
