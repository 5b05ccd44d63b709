// VehicleData: the input data of one flight condition of a launch vehicle (rigid body, engines
// with thrust-vector control and throttling, spring-mass propellant slosh).
//
// These are plain structs in *file units* (the units of the "FLIGHT VEHICLE INPUT DATA" dataset,
// docs/file-formats/vehicle.md): ft, slug, lb, s, angles in deg, static aero derivatives per deg,
// rate derivatives per rad of the normalized rate (p b/2V, q c/2V, r b/2V, alphadot c/2V,
// betadot b/2V). buildVehicleModel() (vehicle_model.hpp) converts to rad internally.
//
// Axes (docs/model.md): body x forward (toward the nose), y right, z down. Every location is
// given w.r.t. the Vehicle Reference Point (VRP) along body axes; lever arms are taken from the
// CG. Every item keeps the SourceLocation of the line it was read from, so checks that run later
// (validate(), the mixing logic) still name the input line.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "common/diagnostics.hpp"
#include "vehicle/flex_data.hpp"

namespace maxq {

// Standard gravity used to scale 1-g slosh frequencies: omega = omega_1g sqrt(A_x0 / kG0).
inline constexpr double kG0 = 32.174;  // ft/s^2

// How the attitude outputs/states are defined.
enum class AttitudeKind {
  Euler,  // phi theta psi: perturbations of the 3-2-1 Euler angles w.r.t. the local level frame
  Body    // integrals of p q r (attitude w.r.t. the nominal body frame; use near theta0 = +-90 deg)
};

struct VehicleOptions {
  AttitudeKind attitude = AttitudeKind::Euler;
  bool angularAccelerationOutputs = false;  // add outputs pdot qdot rdot (rad/s^2)
  bool tailWagsDog = false;  // TWD: gimbal-acceleration inputs and load-torque outputs
  bool nozzleMassMoment =
      false;             // displaced-nozzle-mass moment (docs/model.md#engines) m_e l_n A_x0 (...)
  SourceLocation where;  // the option line
};

// Mass properties. Ixy, Ixz, Iyz are the products of inertia integral(x y dm) etc.; the tensor is
// [Ixx -Ixy -Ixz; -Ixy Iyy -Iyz; -Ixz -Iyz Izz] about the composite CG, slosh masses and nozzles
// included at their neutral positions.
struct MassProperties {
  double mass = 0.0;     // slug, total vehicle mass
  double gravity = kG0;  // ft/s^2, local gravity acceleration g
  double Ixx = 0.0, Iyy = 0.0, Izz = 0.0, Ixy = 0.0, Ixz = 0.0, Iyz = 0.0;  // slug-ft^2
  Eigen::Vector3d cg = Eigen::Vector3d::Zero();                             // ft, CG w.r.t. the VRP
  SourceLocation whereMass, whereInertia, whereCg;
  Eigen::Matrix3d inertiaTensor() const;
};

// The trim (nominal) flight condition.
struct FlightCondition {
  double mach = 0.0;
  double velocity = 0.0;                 // V0, ft/s
  double dynamicPressure = 0.0;          // qbar, lb/ft^2
  double altitude = 0.0;                 // ft (informative)
  double Ax = 0.0, Ay = 0.0, Az = 0.0;   // sensed (specific-force) accelerations, ft/s^2; Ax = A_x0
  double alphaDeg = 0.0, betaDeg = 0.0;  // alpha0, beta0, deg
  double phiDeg = 0.0, thetaDeg = 0.0, psiDeg = 0.0;  // Euler angles phi0 theta0 psi0, deg
  double pDeg = 0.0, qDeg = 0.0, rDeg = 0.0;          // nominal body rates, deg/s
  // Gust direction n_g = [sin E, cos E sin A, cos E cos A] in body axes: A (azimuth) measured in
  // the body y-z plane from +z toward +y, E (elevation) out of that plane toward +x.
  double gustAzimuthDeg = 0.0, gustElevationDeg = 0.0;
  SourceLocation whereSpeed, whereAccel, whereIncidence, whereAttitude, whereGust;
};

// Aerodynamic perturbation coefficients about the moment reference centre (MRC).
// Static derivatives (alpha, beta) are per deg; rate derivatives (p, q, r, alphadot, betadot)
// per rad of the normalized rate (p b/2V, q c/2V, r b/2V, alphadot c/2V, betadot b/2V).
// Cz is along +z (down), so a normal force that grows with alpha has Cz_alpha < 0.
struct AeroData {
  double S = 0.0;                                 // reference area, ft^2
  double c = 0.0;                                 // reference chord (pitch), ft
  double b = 0.0;                                 // reference span (roll, yaw), ft
  Eigen::Vector3d mrc = Eigen::Vector3d::Zero();  // moment reference centre w.r.t. the VRP, ft
  double cyBeta = 0, cyAlpha = 0, cyP = 0, cyR = 0, cyBetaDot = 0;
  double czAlpha = 0, czBeta = 0, czQ = 0, czAlphaDot = 0;
  double clBeta = 0, clAlpha = 0, clP = 0, clR = 0, clBetaDot = 0;
  double cmAlpha = 0, cmBeta = 0, cmQ = 0, cmAlphaDot = 0;
  double cnBeta = 0, cnAlpha = 0, cnP = 0, cnR = 0, cnBetaDot = 0;
  SourceLocation whereReference, whereMrc, whereSide, whereNormal, whereRoll, wherePitch, whereYaw;
};

// One engine. Mounting: elevation E tilts the thrust toward -z, azimuth Az toward +y:
// d = [cos E cos Az, cos E sin Az, -sin E]. Gimbal axes e_p = normalize(y - (y.d) d), e_y = d x e_p.
// A positive deflection is a right-hand rotation of the thrust vector about e_p (pitch) or e_y
// (yaw): for d = x, +dp pushes the tail up (force -z), +dy pushes it right (force +y).
struct Engine {
  std::string name;
  bool gimbaling = true;                        // has pitch and yaw deflection inputs
  bool throttling = false;                      // has a throttle input (dT / T_nom)
  double thrustNominal = 0.0;                   // T_nom, lb
  double thrustMax = 0.0;                       // T_max, lb (= T_nom for a fixed-thrust engine)
  double elevationDeg = 0.0, azimuthDeg = 0.0;  // mounting angles, deg
  Eigen::Vector3d gimbal = Eigen::Vector3d::Zero();  // gimbal point w.r.t. the VRP, ft
  double nozzleMass = 0.0;                           // m_e, slug (moving part)
  double nozzleInertia = 0.0;                        // I_e, slug-ft^2, about the gimbal axis
  double cgToGimbal = 0.0;                    // l_n, ft, nozzle CG aft of the gimbal along -d
  double maxPitchDeg = 0.0, maxYawDeg = 0.0;  // deflection limits from trim, deg
  SourceLocation whereName, whereThrust, whereMounting, whereGimbal, whereNozzle, whereLimits;

  // A failed engine keeps its place in every vector, with a tiny thrust (Decision 2).
  bool failed() const { return thrustNominal < 1e-3 * thrustMax; }
};

// One spring-mass slosh model. Frequencies are given at 1 g and scaled by sqrt(A_x0 / kG0).
struct SloshTank {
  std::string name;
  double mass = 0.0;                      // m_s, slug
  double freqY1g = 0.0, freqZ1g = 0.0;    // rad/s at 1 g, lateral (y) and normal (z) direction
  double dampingY = 0.0, dampingZ = 0.0;  // zeta (fraction of critical)
  Eigen::Vector3d location = Eigen::Vector3d::Zero();  // neutral slosh-mass position, ft, VRP
  SourceLocation whereName, whereData, whereLocation;
};

struct SensorData {
  Eigen::Vector3d accelerometer = Eigen::Vector3d::Zero();  // Nz, Ny accelerometer, ft, VRP
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();  // rate gyros, ft, VRP (rigid body: unused)
  SourceLocation whereAccelerometer, whereGyro;
};

struct VehicleData {
  std::string title;
  SourceLocation whereTitle;
  VehicleOptions options;
  MassProperties mass;
  FlightCondition flight;
  AeroData aero;
  std::vector<Engine> engines;
  std::vector<SloshTank> tanks;
  SensorData sensors;
  FlexData flex;  // structural bending modes (flex.modes empty: rigid vehicle)
  SourceLocation whereEngineCount, whereTankCount;

  // Engine indices (0-based) that have pitch/yaw inputs, and those that have a throttle input.
  std::vector<int> gimbalingEngines() const;
  std::vector<int> throttlingEngines() const;
};

// Checks values against physical rules and reports every problem at its input line:
// errors for non-positive mass, a non-positive-definite inertia tensor, V <= 0, no thrust at
// all, negative thrust, T_max < T_nom, an engine that neither gimbals nor throttles, deflection
// limits <= 0 for a gimbaling engine, negative nozzle data, theta0 = +-90 deg with Euler
// attitude, slosh data out of range (mass <= 0, frequency or damping < 0, total slosh mass >= m,
// A_x0 <= 0 with tanks). Warnings: A_x0 larger than the thrust acceleration sum(T d_x)/m (that
// would need negative drag) or below half of it (Ax = 0 left out), a throttling engine without
// throttle range, S/c/b <= 0, nonzero nominal rates q0/r0 (not modelled), a static derivative
// above 0.5/deg (entered per rad?) or a rate derivative above 200/rad. Notes at the line of
// inputs that are read but informational: Mach, altitude, psi0, sensed Ay Az (used only by trim).
// Flexible vehicle: every selected mode needs omega > 0, 0 <= zeta < 1, M > 0, finite shapes
// and one gimbal shape per engine and one tank shape per tank.
Diagnostics validate(const VehicleData& vehicle);

}  // namespace maxq
