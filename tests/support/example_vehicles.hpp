// Test vehicles: a one-engine, one-tank pitch case with analytic values, and a 9-engine, 6-tank
// vehicle like the Shuttle with a liquid reusable booster of the Flixan Multi-Engine First-Stage
// Liquid Booster example (also used by bench/bench_vehicle.cpp). Numbers other than the
// example's are plausible choices, not data.
#pragma once

#include <cmath>
#include <string>

#include "vehicle/vehicle_data.hpp"

namespace maxq::test {

// The reference's test data: m = 102567, Iyy = 2.6e8, Izz = 2.7e8, V = 1400, qbar = 700,
// S = 2690, c = 39.6, theta0 = 60 deg, A_x0 = 42.2; Cz_alpha = -0.040/deg, Cm_alpha = 0.012/deg;
// one engine T = 350000 lb on the axis at l_g = (-80, 0, 0), m_e = 217, l_n = 5, I_e = 7600;
// one tank m_s = 5000, w_1g = 2.07, zeta = 0.01 at l_s = (40, 0, 0). CG at the VRP origin.
inline VehicleData pitchCase(bool withTank = true, bool twd = false) {
  VehicleData v;
  v.title = "Pitch test case";
  v.mass.mass = 102567.0;
  v.mass.gravity = 32.174;
  v.mass.Ixx = 3.0e7;
  v.mass.Iyy = 2.6e8;
  v.mass.Izz = 2.7e8;
  v.flight.mach = 1.3;
  v.flight.velocity = 1400.0;
  v.flight.dynamicPressure = 700.0;
  v.flight.altitude = 35000.0;
  v.flight.Ax = 42.2;
  v.flight.thetaDeg = 60.0;
  v.aero.S = 2690.0;
  v.aero.c = 39.6;
  v.aero.b = 39.6;
  v.aero.czAlpha = -0.040;
  v.aero.cmAlpha = 0.012;
  Engine e;
  e.name = "E1";
  e.gimbaling = true;
  e.thrustNominal = e.thrustMax = 350000.0;
  e.gimbal = {-80.0, 0.0, 0.0};
  e.nozzleMass = 217.0;
  e.nozzleInertia = 7600.0;
  e.cgToGimbal = 5.0;
  e.maxPitchDeg = e.maxYawDeg = 8.0;
  v.engines.push_back(e);
  if (withTank) {
    SloshTank t;
    t.name = "T1";
    t.mass = 5000.0;
    t.freqY1g = t.freqZ1g = 2.07;
    t.dampingY = t.dampingZ = 0.01;
    t.location = {40.0, 0.0, 0.0};
    v.tanks.push_back(t);
  }
  v.options.tailWagsDog = twd;
  return v;
}

inline void aeroOff(VehicleData& v) {  // keep the reference lengths, zero every coefficient
  AeroData a;
  a.S = v.aero.S;
  a.c = v.aero.c;
  a.b = v.aero.b;
  v.aero = a;
}

// Nine engines: 3 SSME-like (1-3, 471,000 lb, +-10 deg, not throttled) and 6 liquid booster
// engines (4-6 left, 7-9 right, 961,000 lb nominal, 1.4e6 lb max, +-5 deg pitch, +-1 deg yaw,
// throttling), 6 slosh tanks, TWD on. `engineOut`: engine 9 thrust ~0, 7-8 at 1.2e6, 4-6 at 0.8e6.
inline VehicleData exampleVehicle(bool engineOut = false, int numTanks = 6) {
  VehicleData v;
  v.title = engineOut ? "Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec, Engine-9 Out"
                      : "Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec";
  v.options.tailWagsDog = true;
  v.mass.mass = 130000.0;
  v.mass.gravity = 32.05;
  v.mass.Ixx = 4.0e7;
  v.mass.Iyy = 4.2e8;
  v.mass.Izz = 4.4e8;
  v.mass.Ixz = 2.0e6;
  v.mass.cg = {-120.0, 0.0, 4.0};
  v.flight.mach = 1.25;
  v.flight.velocity = 1350.0;
  v.flight.dynamicPressure = 684.0;
  v.flight.altitude = 36000.0;
  v.flight.Ax = 45.0;
  v.flight.alphaDeg = 1.0;
  v.flight.thetaDeg = 55.0;
  v.flight.gustAzimuthDeg = 30.0;
  v.aero.S = 2900.0;
  v.aero.c = 40.0;
  v.aero.b = 80.0;
  v.aero.mrc = {-110.0, 0.0, 0.0};
  v.aero.cyBeta = -0.030;
  v.aero.cyR = 0.5;
  v.aero.czAlpha = -0.045;
  v.aero.czQ = -1.0;
  v.aero.clBeta = 0.001;
  v.aero.clP = -0.3;
  v.aero.cmAlpha = 0.010;
  v.aero.cmQ = -2.0;
  v.aero.cnBeta = -0.008;
  v.aero.cnR = -1.5;
  auto add = [&](const std::string& name, bool throttling, double tnom, double tmax,
                 Eigen::Vector3d loc, double elev, double azim, double pitchLim, double yawLim,
                 double me, double ie, double ln) {
    Engine e;
    e.name = name;
    e.gimbaling = true;
    e.throttling = throttling;
    e.thrustNominal = tnom;
    e.thrustMax = tmax;
    e.gimbal = loc;
    e.elevationDeg = elev;
    e.azimuthDeg = azim;
    e.maxPitchDeg = pitchLim;
    e.maxYawDeg = yawLim;
    e.nozzleMass = me;
    e.nozzleInertia = ie;
    e.cgToGimbal = ln;
    v.engines.push_back(e);
  };
  // SSMEs on the orbiter, above the stack (-z), canted to point the thrust near the CG.
  add("SSME-1", false, 471000, 471000, {-190.0, 0.0, -22.0}, -10.0, 0.0, 10, 10, 220, 7600, 5.0);
  add("SSME-2", false, 471000, 471000, {-192.0, -8.5, -14.0}, -8.0, 3.0, 10, 10, 220, 7600, 5.0);
  add("SSME-3", false, 471000, 471000, {-192.0, 8.5, -14.0}, -8.0, -3.0, 10, 10, 220, 7600, 5.0);
  // Booster engines below the stack (+z), three left (y < 0) and three right, slightly canted
  // outboard so differential throttling also has a small roll arm.
  const double tb = 0.96097e6;
  const double tl = engineOut ? 0.8e6 : tb, tr = engineOut ? 1.2e6 : tb;
  add("F1-4L", true, tl, 1.4e6, {-185.0, -30.0, 25.0}, 4.0, -2.0, 5, 1, 300, 9500, 5.5);
  add("F1-5L", true, tl, 1.4e6, {-185.0, -20.0, 30.0}, 4.0, -2.0, 5, 1, 300, 9500, 5.5);
  add("F1-6L", true, tl, 1.4e6, {-185.0, -10.0, 25.0}, 4.0, -2.0, 5, 1, 300, 9500, 5.5);
  add("F1-7R", true, tr, 1.4e6, {-185.0, 10.0, 25.0}, 4.0, 2.0, 5, 1, 300, 9500, 5.5);
  add("F1-8R", true, tr, 1.4e6, {-185.0, 20.0, 30.0}, 4.0, 2.0, 5, 1, 300, 9500, 5.5);
  add("F1-9R", true, engineOut ? 1.0 : tb, 1.4e6, {-185.0, 30.0, 25.0}, 4.0, 2.0, 5, 1, 300, 9500,
      5.5);
  for (int j = 0; j < numTanks; ++j) {
    SloshTank t;
    t.name = "Tank-" + std::to_string(j + 1);
    t.mass = 600.0 + 50.0 * (j % 7);
    t.freqY1g = 1.6 + 0.05 * (j % 11);
    t.freqZ1g = t.freqY1g * 1.01;
    t.dampingY = 0.005;
    t.dampingZ = 0.006;
    t.location = {-60.0 - 110.0 * j / std::max(1, numTanks - 1), (j % 3 - 1) * 12.0,
                  -10.0 + 8.0 * (j % 4)};
    v.tanks.push_back(t);
  }
  v.sensors.accelerometer = {-100.0, 0.0, 0.0};
  v.sensors.gyro = {-100.0, 0.0, 0.0};
  return v;
}

}  // namespace maxq::test
