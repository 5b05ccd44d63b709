// Building the simulator's phase system P from blocks wired by name, with limits on signals.
//
// Blocks G_i (StateSpace, each with a label) are stacked, x = [x_1; ...; x_k], and wired:
//
//   u = M y + N w + L v        every block input is the sum of the wires into it (gain each)
//   y = C x + D u              stacked block outputs
//   v = sat(z), z = selected entries of y (the limited block outputs, see LoopLimit)
//
// so that with F = (I - D M)^-1 (an algebraic loop through feedthrough terms is solved exactly;
// singular I - D M throws):
//
//   P.A = A + B M F C
//   P.B = [ B (M F D N + N),  B (M F D L + L) ]      inputs  [w; v]
//   P.C = F C                                        outputs y (every block output)
//   P.D = [ F D N,  F D L ]
//
// Signal references (strings):
//   "label.name"  the output (or input) `name` of the block `label`
//   "label#k"     its k-th output (or input), 1-based
//   "name"        a name found in exactly one block (ambiguous or unknown names throw, listing
//                 the candidates)
//   "ext:name"    (wire sources only) the external input `name` of P
// Block inputs that no wire drives also become external inputs of P, named by the input's name;
// undriven inputs of equal name share one external input.
//
// A LoopLimit on a block output replaces that output by sat(output) on every wire leaving it;
// the raw output stays an output of P (the z of the channel) and P gets an input v named
// "sat:<limit name>". The matching LimitChannel list is returned with P (LoopPlant::limits),
// ready for SimPhase. D_zv = 0 is checked here (throws naming the channel).
//
// Names in P: states "label.state", outputs "label.output" (units kept), external inputs by
// name. States keep their names across phases when the block labels are the same, so a phase
// switch (new vehicle, new mixing matrix) carries the states by name automatically.
#pragma once

#include <string>
#include <vector>

#include "linear/state_space.hpp"
#include "sim/simulator.hpp"

namespace maxq {

struct LoopBlock {
  std::string label;  // unique, no '.' or '#'
  StateSpace system;
};

struct LoopWire {
  std::string from;  // a block output reference or "ext:name"
  std::string to;    // a block input reference
  double gain = 1.0;
};

struct LoopLimit {
  std::string name;    // channel name for reports; empty = the reference text
  std::string signal;  // a block output reference
  double lower = 0.0, upper = 0.0;
};

struct LoopPlant {
  StateSpace plant;                  // P
  std::vector<LimitChannel> limits;  // for SimPhase::limits
  std::vector<std::string> externalInputs;
};

// Throws MaxqError naming both ends of a bad wire (block, signal, sizes).
LoopPlant buildLoopPlant(const std::vector<LoopBlock>& blocks, const std::vector<LoopWire>& wires,
                         const std::vector<LoopLimit>& limits, const std::string& title = "closed loop");

// count wires from consecutive outputs of `fromLabel` (starting at fromFirst, 1-based) to
// consecutive inputs of `toLabel` (from toFirst).
std::vector<LoopWire> chainWires(const std::string& fromLabel, const std::string& toLabel, int count,
                                 int fromFirst = 1, int toFirst = 1, double gain = 1.0);

// The launch-vehicle loop: FCS -> mixing matrix K -> [limits] -> actuators -> vehicle -> FCS.
// Labels are "fcs", "mixing", "actuators", "vehicle".
//   - all FCS outputs drive the K inputs in order (sizes must agree);
//   - the K outputs drive actuator inputs 1..K.noutputs in order, through limits[k] when given;
//   - actuator outputs 1..actuatorOutputs (0 = all) drive vehicleControlInputs in order
//     (references; empty = vehicle inputs 1..actuatorOutputs);
//   - `feedback` wires (e.g. {"vehicle.theta", "fcs.theta_err", -1}) and `commands`
//     ({"ext:theta_cmd", "fcs.theta_err", +1}) are added as given;
//   - every other undriven input (wind, unused vehicle inputs) is external.
struct FcsLoopSpec {
  StateSpace fcs, mixing, actuators, vehicle;
  std::vector<LoopWire> feedback;
  std::vector<LoopWire> commands;
  std::vector<std::string> vehicleControlInputs;
  int actuatorOutputs = 0;
  // One per K output (or empty: no limits); name empty = the K output's name.
  struct Limit {
    std::string name;
    double lower = 0.0, upper = 0.0;
  };
  std::vector<Limit> limits;
};
LoopPlant buildFcsLoop(const FcsLoopSpec& spec, const std::string& title = "closed loop");

}  // namespace maxq
