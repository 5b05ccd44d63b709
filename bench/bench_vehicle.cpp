// Vehicle-model benchmark: building the example-like 9-engine / 6-tank vehicle plus its mixing
// logic, and a 9-engine / 50-tank vehicle (median of repeats). Not a test; prints a table.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "../tests/support/example_vehicles.hpp"
#include "vehicle/actuators.hpp"
#include "vehicle/mixing_logic.hpp"
#include "vehicle/vehicle_model.hpp"

using namespace maxq;

template <class F>
double medianMs(F&& f, int repeats) {
  std::vector<double> t;
  for (int k = 0; k < repeats; ++k) {
    auto t0 = std::chrono::steady_clock::now();
    f();
    auto t1 = std::chrono::steady_clock::now();
    t.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

int main() {
  const VehicleData v6 = maxq::test::exampleVehicle(false, 6);
  const VehicleData v50 = maxq::test::exampleVehicle(false, 50);
  double sink = 0.0;
  const double model6 = medianMs([&] { sink += buildVehicleModel(v6).A(0, 0); }, 201);
  const double mix6 = medianMs([&] { sink += computeMixingLogic(v6).K(0, 0); }, 201);
  const double both6 = medianMs(
      [&] {
        sink += buildVehicleModel(v6).A(0, 0) + computeMixingLogic(v6).K(0, 0) +
                buildActuatorSystem(v6, {}).A(0, 0);
      },
      201);
  const double model50 = medianMs([&] { sink += buildVehicleModel(v50).A(0, 0); }, 51);
  const double mix50 = medianMs([&] { sink += computeMixingLogic(v50).K(0, 0); }, 51);
  const StateSpace g6 = buildVehicleModel(v6), g50 = buildVehicleModel(v50);
  std::printf("Vehicle model benchmark (median of repeats, ms)\n");
  std::printf("%-44s %6s %6s %8s\n", "case", "states", "inputs", "ms");
  std::printf("%-44s %6d %6d %8.3f\n", "9 engines, 6 tanks: vehicle model", g6.nstates(),
              g6.ninputs(), model6);
  std::printf("%-44s %6d %6d %8.3f\n", "9 engines, 6 tanks: mixing logic (24x3)", g6.nstates(),
              g6.ninputs(), mix6);
  std::printf("%-44s %6d %6d %8.3f\n", "9 engines, 6 tanks: model + mixing + actuators",
              g6.nstates(), g6.ninputs(), both6);
  std::printf("%-44s %6d %6d %8.3f\n", "9 engines, 50 tanks: vehicle model", g50.nstates(),
              g50.ninputs(), model50);
  std::printf("%-44s %6d %6d %8.3f\n", "9 engines, 50 tanks: mixing logic", g50.nstates(),
              g50.ninputs(), mix50);
  std::printf("(checksum %g)\n", sink);
  return 0;
}
