// Small analytic systems shared by the GUI tests (header only).
//
// thirdOrderLoop(k, name): L(s) = k / (s (s+1) (s+2)) as the open-loop system G = -L (it closes
// physically with u = +y): phase crossover at sqrt(2) rad/s, |L| = k/6 there, so
// GM = 20 log10(6/k) dB. Input and output carry the same units (rad/s^2), so it pairs up as an
// open loop. threeAxisOpenLoop: roll, pitch and yaw such loops side by side (3 inputs, 3 outputs).
#pragma once

#include <Eigen/Dense>
#include <string>

#include "linear/state_space.hpp"

namespace maxq::gui::fixtures {

inline StateSpace thirdOrderLoop(double k, const std::string& name) {
  Eigen::MatrixXd A(3, 3), B(3, 1), C(1, 3), D(1, 1);
  A << 0, 1, 0, 0, 0, 1, 0, -2, -3;
  B << 0, 0, 1;
  C << -k, 0, 0;
  D << 0;
  StateSpace s = makeStateSpace(A, B, C, D, name);
  s.inputs = {{name + " demand", "rad/s^2"}};
  s.outputs = {{name + " fcs", "rad/s^2"}};
  return s;
}

inline StateSpace threeAxisOpenLoop(double kRoll, double kPitch, double kYaw,
                                    const std::string& title) {
  StateSpace g = append({thirdOrderLoop(kRoll, "roll"), thirdOrderLoop(kPitch, "pitch"),
                         thirdOrderLoop(kYaw, "yaw")});
  g.title = title;
  return g;
}

}  // namespace maxq::gui::fixtures
