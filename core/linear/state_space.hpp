// StateSpace: a continuous linear time-invariant system with named, unit-carrying signals.
//
//   dx/dt = A x + B u
//       y = C x + D u
//
// | Matrix | Rows        | Columns     |
// |--------|-------------|-------------|
// | A      | num states  | num states  |
// | B      | num states  | num inputs  |
// | C      | num outputs | num states  |
// | D      | num outputs | num inputs  |
//
// A static system (a gain matrix, e.g. the mixing logic K) has zero states: A is 0x0, B is 0xm,
// C is px0 and D = K. Every state, input and output has a Signal (name and unit); a default
// name is "x1", "u1", "y1" (1-based, as users count) with an empty unit.
//
// Vocabulary follows python-control: ninputs/noutputs/nstates, feedback(sign = -1) is negative
// feedback. Frequencies elsewhere in MaxQ are in rad/s and responses are complex; conversion to
// dB/deg happens only for display.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace maxq {

struct Signal {
  std::string name;
  std::string unit;  // e.g. "rad", "rad/s", "ft/s^2", "" when dimensionless
  // "name (unit)" or "name" when the unit is empty.
  std::string label() const { return unit.empty() ? name : name + " (" + unit + ")"; }
  bool operator==(const Signal&) const = default;
};

struct StateSpace {
  std::string title;
  Eigen::MatrixXd A, B, C, D;
  std::vector<Signal> states, inputs, outputs;

  int nstates() const { return static_cast<int>(A.rows()); }
  int ninputs() const { return static_cast<int>(B.cols()); }
  int noutputs() const { return static_cast<int>(C.rows()); }

  // Checks the matrix sizes against each other and the signal lists; throws MaxqError naming
  // the offending matrix, its size and the expected size. Fills missing signal names with the
  // defaults x1.., u1.., y1.. when a list is empty.
  void validate();
  // True when sizes are consistent (no throw, no defaults filled).
  bool consistent() const;
};

// Builds a validated system; empty signal lists get the default names.
StateSpace makeStateSpace(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C,
                          Eigen::MatrixXd D, std::string title = {});
// A constant matrix as a static system y = K u (0 states).
StateSpace staticGain(const Eigen::MatrixXd& K, std::string title = {});

// Index of the signal named `name` in `list`, or -1. Exact match on name.
int findSignal(const std::vector<Signal>& list, const std::string& name);

// ---- block-diagram operations (all validate their arguments; size mismatches throw MaxqError
// naming both systems by title and their sizes, e.g.
// "series: 'Actuators' has 42 outputs but 'Vehicle' has 43 inputs") ----
// Result titles: series "<g1> -> <g2>", parallel "<g1> + <g2>", feedback "<g> with feedback <h>",
// append "<g1>, <g2>, ..."; select/scale keep the title. Signal names carry through; states are
// concatenated without renaming (core/linear/interconnect.hpp prefixes colliding names).

// y = G2 (G1 u): the output of g1 drives the input of g2. Sizes: g1.noutputs == g2.ninputs.
// States: [x1; x2]. Inputs of g1, outputs of g2.
StateSpace series(const StateSpace& g1, const StateSpace& g2);
// y = G1 u + G2 u. Same ninputs and noutputs. States [x1; x2].
StateSpace parallel(const StateSpace& g1, const StateSpace& g2);
// Closed loop of plant g with controller h in the feedback path:
//   u_g = r + sign * y_h,  y_h = H y_g,  output y_g.  sign = -1 is negative feedback.
// Sizes: h.ninputs == g.noutputs, h.noutputs == g.ninputs. Algebraic loops are solved exactly;
// a singular (I - sign*Dg*Dh) throws MaxqError. States [x_g; x_h].
StateSpace feedback(const StateSpace& g, const StateSpace& h, double sign = -1.0);
// feedback with a static gain K in the loop (K: g.ninputs x g.noutputs).
StateSpace feedback(const StateSpace& g, const Eigen::MatrixXd& K, double sign = -1.0);
// Block-diagonal stacking: inputs [u1; u2], outputs [y1; y2], states [x1; x2].
StateSpace append(const StateSpace& g1, const StateSpace& g2);
StateSpace append(const std::vector<StateSpace>& systems);
// Keep only the listed (0-based) inputs / outputs, in the given order.
StateSpace selectInputs(const StateSpace& g, const std::vector<int>& inputs);
StateSpace selectOutputs(const StateSpace& g, const std::vector<int>& outputs);
// u_new = diag(scale)^-1 u (i.e. B*diag(s), D*diag(s)); outputs y_new = diag(scale) y.
StateSpace scaleInputs(const StateSpace& g, const Eigen::VectorXd& scale);
StateSpace scaleOutputs(const StateSpace& g, const Eigen::VectorXd& scale);

}  // namespace maxq
