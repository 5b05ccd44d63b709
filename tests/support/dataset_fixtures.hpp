// Shared fixtures for the dataset tests: the doc examples and a synthetic systems file with the
// example's sizes (random systems, named signals).
#pragma once

#include <random>
#include <string>
#include <vector>

#include "io/inp_file.hpp"
#include "io/qdr_file.hpp"
#include "random_systems.hpp"
#include "test_support.hpp"

namespace maxq::test {

// All ```inp blocks of a docs file, in order.
inline std::vector<std::string> inpBlocks(const std::string& docPath) {
  const std::string text = readFile(docPath);
  std::vector<std::string> out;
  size_t pos = 0;
  while ((pos = text.find("```inp\n", pos)) != std::string::npos) {
    const size_t start = pos + 7, end = text.find("```", start);
    out.push_back(text.substr(start, end - start));
    pos = end + 3;
  }
  return out;
}

inline const char* kVehicleTitle = "Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec";
inline const char* kActuatorTitle = "Combined Actuator TVC and Throttle Control Actuators";
inline const char* kFcsTitle = "Combined Flight Control System (Roll, Pitch, Yaw)";

// Vehicle 43 in / 28 out, actuators 42 in / 42 out, FCS 8 in / 3 out, ThVC 24x3. The actuators
// and the vehicle have feedthrough so the load-torque loop is a true algebraic loop.
inline QdrFile exampleSystems(unsigned seed = 2024) {
  std::mt19937 rng(seed);
  StateSpace veh = randomSystem(rng, 20, 43, 28, kVehicleTitle);
  veh.D *= 0.2;
  const char* vo[] = {"p", "q", "r", "phi", "theta", "psi", "alpha", "beta", "Nz", "Ny"};
  for (int k = 0; k < 10; ++k) veh.outputs[k] = {vo[k], ""};
  for (int k = 0; k < 9; ++k) {
    veh.outputs[10 + k].name = "TLp" + std::to_string(k + 1);
    veh.outputs[19 + k].name = "TLy" + std::to_string(k + 1);
  }
  veh.inputs[42] = {"gust", "ft/sec"};
  StateSpace act = randomSystem(rng, 12, 42, 42, kActuatorTitle);
  act.D *= 0.2;
  StateSpace fcs = randomSystem(rng, 6, 8, 3, kFcsTitle);
  const char* fi[] = {"phi error", "theta error", "psi error", "p", "q", "r", "Nz", "Ny"};
  for (int k = 0; k < 8; ++k) fcs.inputs[k] = {fi[k], ""};
  QdrFile qdr;
  qdr.putSystem(veh, false);
  qdr.putSystem(act, false);
  qdr.putSystem(fcs, false);
  qdr.putMatrix({"ThVC", "mixing logic (random)", randomMatrix(rng, 24, 3, 0.5), {}, {}}, false);
  return qdr;
}

}  // namespace maxq::test
