// Time-domain simulation of linear phases with saturating channels, integrated exactly by matrix
// exponentials (IntegratorOptions::Method::Exact, the default) or by CVODE (Bdf, Adams).
//
// Each phase is one linear system P with named signals,
//
//   dx/dt = A x + B_w w + B_v v          w: external inputs (by name, from SimScenario::inputs)
//       r = C_r x + D_rw w + D_rv v      r: recorded outputs
//       z = C_z x + D_zw w               z: signals to be limited (D_zv = 0 is required)
//       v = sat(z), v_k = min(max(z_k, lower_k), upper_k)
//
// | block | rows | cols |        n = states, nw = external inputs, nl = limit channels,
// |-------|------|------|        nr = other outputs. Inputs of P are [w; v] in any order and
// | A     | n    | n    |        outputs [r; z] in any order: a LimitChannel names its z output
// | B_w   | n    | nw   |        and its v input; every other input is external and every
// | B_v   | n    | nl   |        other output is recordable.
// | C_z   | nl   | n    |
// | D_zw  | nl   | nw   |
//
// D_zv must be zero (a limited signal may not feed through to itself algebraically: then v = sat(z)
// would be an implicit equation); simulate() throws naming the channel pair otherwise. A flight-control
// loop whose limits sit on the mixing-matrix outputs (an Interconnection with those wires opened
// into z outputs and v inputs) satisfies it whenever the actuators are strictly proper.
//
// Between events every channel is in one mode (linear v = z, or held at its lower or upper limit),
// so the dynamics are linear with a constant Jacobian A + B_v S C_z (S = diagonal of the linear
// channels).
//  - Exact method (exact_sim.cpp): with the inputs replaced by their exact generators
//    (InputSignal::generator) the loop is autonomous between events, and each step (one per
//    output interval, or maxStep) is the matrix exponential of the augmented system, applied in
//    the block-diagonal coordinates of A + B_v S C_z (linear/block_diagonal.hpp). z is checked at
//    every step end and on the cubic Hermite interpolant inside the step; a crossing is located
//    by Newton iterations on the exact solution, the mode changes there and stepping resumes.
//  - CVODE (cvode_sim.cpp): the Jacobian is given exactly; CVODE's root finding watches
//    z_k - upper_k and z_k - lower_k; at a root the mode changes (entry when z crosses outward,
//    exit inward) and the integrator restarts.
// Both stop and restart at every input breakpoint (InputSignal) and at every phase switch, in
// one phase loop (phase_loop.cpp).
//
// Phase switch at time t_s (phases[i].startTime): P is replaced and the state is carried BY NAME:
//  - a state present in both phases keeps its value; if its unit differs, simulate() throws;
//  - a state new in phase i starts at phases[i].initialStates[name] if given, else at 0;
//  - a state of the old phase absent in the new one is dropped.
// Each switch is reported (PhaseSwitch) with the carried, new (zero / given) and dropped names.
// State names within a phase must be unique (throws otherwise). Saturation modes carry over by
// channel name; a limit episode continues across a switch when its channel keeps saturating.
//
// Output: a row at every t0 + k * outputInterval <= tEnd, plus a row at every event time (input
// breakpoint inside the run, saturation entry/exit, phase switch) unless it falls on a grid time
// (within 1e-9 * outputInterval). At a time where a signal jumps (step input with D != 0, phase
// switch) the row holds the value just after the jump (right-continuous).
#pragma once

#include <Eigen/Dense>
#include <map>
#include <string>
#include <vector>

#include "linear/state_space.hpp"
#include "sim/input_signal.hpp"
#include "sim/integrator_options.hpp"

namespace maxq {

struct LimitChannel {
  std::string name;    // reported name, e.g. "pitch gimbal 9"; empty = the z output's name
  std::string output;  // the z output of P (by name)
  std::string input;   // the v input of P (by name)
  double lower = 0.0;  // lower < upper; -INFINITY / INFINITY allowed for one-sided limits
  double upper = 0.0;
};

struct SimPhase {
  std::string name;  // for reports; empty = the plant title
  StateSpace plant;  // P of this phase
  std::vector<LimitChannel> limits;
  double startTime = 0.0;                       // phase 0: the run's start time t0
  std::map<std::string, double> initialStates;  // by state name; others start at 0 (phase 0) or
                                                // are carried (later phases)
};

struct SimScenario {
  std::vector<SimPhase> phases;               // startTime strictly increasing, at least 1
  std::map<std::string, InputSignal> inputs;  // by external input name; absent inputs are 0
  double tEnd = 0.0;                          // > phases[0].startTime
  // Signals to record, in column order: output names of P (recorded or limited z) or limit-channel
  // input names (the saturated v). Empty = every output of phase 0 that is not a z.
  std::vector<std::string> record;
};

struct SimOptions {
  IntegratorOptions integrator;
  double outputInterval = 0.01;     // > 0 (s); ignored when outputTimes is given
  std::vector<double> outputTimes;  // optional explicit grid (increasing, within [t0, tEnd])
  bool eventRows = true;            // add rows at event times
  void validate() const;            // also validates integrator
};

struct LimitEvent {
  std::string channel;  // LimitChannel name
  bool upper = true;    // at the upper (true) or lower limit
  double limit = 0.0;   // the limit value hit
  double start = 0.0;   // entry time
  double end = 0.0;     // exit time, or tEnd when still saturated at the end (endedByRunEnd)
  bool endedByRunEnd = false;
  double duration() const { return end - start; }
};

struct PhaseSwitch {
  double time = 0.0;
  std::string from, to;
  std::vector<std::string> carried, startedAtZero, givenInitial, dropped;
};

struct SimStats {
  long steps = 0, rhsEvals = 0, jacEvals = 0, rootEvals = 0;
  int restarts = 0;  // CVodeReInit calls
};

struct SimResult {
  std::vector<Signal> columns;          // one per recorded signal (name, unit)
  Eigen::VectorXd t;                    // N times
  Eigen::MatrixXd y;                    // N x columns
  std::vector<LimitEvent> limitEvents;  // in order of entry
  std::vector<PhaseSwitch> switches;
  std::vector<std::string> notes;  // e.g. external inputs with no signal (held at 0)
  Eigen::VectorXd finalState;      // of the last phase, its state order
  std::vector<std::string> finalStateNames;
  SimStats stats;
  // Index of a column by name, or -1.
  int column(const std::string& name) const;
  // Human-readable limit report: one line per episode "t=1.234 s: 'name' hit upper limit 0.45 for 0.5 s".
  std::string limitReport() const;
};

// Runs the scenario. Throws MaxqError on inconsistent input (unknown names, D_zv != 0, unit clash,
// bad options) and on integrator failure (naming the time and CVODE's flag).
SimResult simulate(const SimScenario& scenario, const SimOptions& options = {});

// CSV: header "t (s),<label of each column>", then rows, each value in its shortest exact form.
std::string simResultCsv(const SimResult& result);

}  // namespace maxq
