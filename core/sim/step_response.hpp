// Step responses of one linear system: one run per stepped input u_k, with
//   u_k(t) = amplitude for t >= 0, every other input 0, x(0) = 0,
// from t = 0 to tEnd, the outputs `outputs` recorded every dt (simulate() on the single-phase
// scenario, no limits). The GUI's Closed-Loop Time Response.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "linear/state_space.hpp"
#include "sim/simulator.hpp"

namespace maxq {

struct StepResponseSpec {
  std::vector<std::string> inputs;   // stepped one at a time: one run each, at least one
  std::vector<std::string> outputs;  // recorded, at least one
  double amplitude = 1.0;            // input units, finite and nonzero
  double tEnd = 20.0;                // s, > 0: each run spans [0, tEnd]
  double dt = 0.01;                  // output interval (s), 0 < dt <= tEnd, tEnd / dt <= 1e6

  // Throws MaxqError "StepResponseSpec.<field> = <value>: <rule>" (common/option_check.hpp).
  void validate() const;
};

// One SimResult per spec.inputs entry, in order. Unknown input or output names throw MaxqError
// naming the system's signals. `progress` (optional) is called before each run with the fraction
// done and "step in <input>"; returning false cancels: MaxqError "cancelled before the step in
// <input> (k of n runs done)".
std::vector<SimResult> stepResponses(
    const StateSpace& system, const StepResponseSpec& spec,
    const std::function<bool(double fraction, const std::string& what)>& progress = {});

}  // namespace maxq
