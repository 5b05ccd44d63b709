#include "vehicle/vehicle_data.hpp"

#include <cmath>
#include <sstream>

namespace maxq {

namespace {
std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
// The first known location among the candidates (a check that concerns several lines points at
// the most specific one that was read).
SourceLocation firstKnown(std::initializer_list<SourceLocation> list) {
  for (const auto& l : list)
    if (l.known()) return l;
  return {};
}
}  // namespace

Eigen::Matrix3d MassProperties::inertiaTensor() const {
  Eigen::Matrix3d I;
  I << Ixx, -Ixy, -Ixz,  //
      -Ixy, Iyy, -Iyz,   //
      -Ixz, -Iyz, Izz;
  return I;
}

std::vector<int> VehicleData::gimbalingEngines() const {
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(engines.size()); ++i)
    if (engines[i].gimbaling) out.push_back(i);
  return out;
}

std::vector<int> VehicleData::throttlingEngines() const {
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(engines.size()); ++i)
    if (engines[i].throttling) out.push_back(i);
  return out;
}

Diagnostics validate(const VehicleData& v) {
  Diagnostics d;
  const auto& mp = v.mass;
  const auto& fc = v.flight;
  const SourceLocation atMass = firstKnown({mp.whereMass, v.whereTitle});
  const SourceLocation atInertia = firstKnown({mp.whereInertia, v.whereTitle});

  if (!(mp.mass > 0.0)) d.error(atMass, "vehicle mass must be > 0 slug, found " + num(mp.mass));
  if (!(mp.gravity >= 0.0))
    d.error(atMass, "gravity acceleration must be >= 0 ft/s^2, found " + num(mp.gravity));

  {
    Eigen::Matrix3d I = mp.inertiaTensor();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
    const double lmin = es.eigenvalues().minCoeff();
    if (!I.allFinite() || !(lmin > 0.0)) {
      std::ostringstream os;
      os << "inertia tensor [Ixx -Ixy -Ixz; -Ixy Iyy -Iyz; -Ixz -Iyz Izz] is not positive definite "
         << "(smallest principal moment " << lmin << " slug-ft^2; Ixx Iyy Izz = " << mp.Ixx << " "
         << mp.Iyy << " " << mp.Izz << ")";
      d.error(atInertia, os.str());
    }
  }

  const SourceLocation atSpeed = firstKnown({fc.whereSpeed, v.whereTitle});
  if (!(fc.velocity > 0.0))
    d.error(atSpeed, "velocity V0 must be > 0 ft/s, found " + num(fc.velocity));
  if (!(fc.dynamicPressure >= 0.0))
    d.error(atSpeed, "dynamic pressure must be >= 0 psf, found " + num(fc.dynamicPressure));
  if (v.options.attitude == AttitudeKind::Euler &&
      std::abs(std::cos(fc.thetaDeg * M_PI / 180.0)) < 1e-6)
    d.error(
        firstKnown({fc.whereAttitude, v.whereTitle}),
        "theta0 = " + num(fc.thetaDeg) +
            " deg makes the Euler-angle kinematics singular; use Attitude=Body in the option line");

  const SourceLocation atRef = firstKnown({v.aero.whereReference, v.whereTitle});
  if (!(v.aero.S > 0.0) || !(v.aero.c > 0.0) || !(v.aero.b > 0.0))
    d.warning(atRef, "reference area, chord and span should be > 0 (found " + num(v.aero.S) + " " +
                         num(v.aero.c) + " " + num(v.aero.b) +
                         "); the aero terms using them vanish");

  // Engines.
  const SourceLocation atCount = firstKnown({v.whereEngineCount, v.whereTitle});
  double thrustSum = 0.0, thrustAxial = 0.0;
  for (size_t i = 0; i < v.engines.size(); ++i) {
    const Engine& e = v.engines[i];
    const std::string who =
        "engine " + std::to_string(i + 1) + (e.name.empty() ? "" : " (" + e.name + ")");
    const SourceLocation atName = firstKnown({e.whereName, atCount});
    const SourceLocation atThrust = firstKnown({e.whereThrust, atName});
    if (!(e.thrustNominal >= 0.0))
      d.error(atThrust, who + ": nominal thrust must be >= 0 lb, found " + num(e.thrustNominal));
    if (!(e.thrustMax >= e.thrustNominal))
      d.error(atThrust, who + ": max thrust " + num(e.thrustMax) +
                            " lb is below the nominal thrust " + num(e.thrustNominal) + " lb");
    if (!e.gimbaling && !e.throttling)
      d.error(atName, who + ": type must be Gimbaling and/or Throttling");
    // One limit may be 0 (that gimbal axis is then held: weight 0 in the mixing logic, no trim
    // or authority from it); both 0 is not a gimbaling engine.
    if (e.gimbaling && (!(e.maxPitchDeg >= 0.0) || !(e.maxYawDeg >= 0.0) ||
                        !(e.maxPitchDeg > 0.0 || e.maxYawDeg > 0.0)))
      d.error(firstKnown({e.whereLimits, atName}),
              who +
                  ": a gimbaling engine needs max deflections >= 0 deg, not both 0, found pitch " +
                  num(e.maxPitchDeg) + " yaw " + num(e.maxYawDeg));
    if (!(e.nozzleMass >= 0.0) || !(e.nozzleInertia >= 0.0) || !(e.cgToGimbal >= 0.0))
      d.error(firstKnown({e.whereNozzle, atName}),
              who + ": nozzle mass, inertia and CG-to-gimbal distance must be >= 0, found " +
                  num(e.nozzleMass) + " " + num(e.nozzleInertia) + " " + num(e.cgToGimbal));
    if (e.throttling && !e.failed() && !(e.thrustMax > e.thrustNominal))
      d.warning(atThrust,
                who +
                    ": a throttling engine with max thrust = nominal thrust has no "
                    "throttle range above nominal; its throttle weight is 0 in the mixing logic");
    thrustSum += std::max(0.0, e.thrustNominal);
    const double E = e.elevationDeg * M_PI / 180.0, Az = e.azimuthDeg * M_PI / 180.0;
    thrustAxial += std::max(0.0, e.thrustNominal) * std::cos(E) * std::cos(Az);
  }
  if (!(thrustSum > 0.0))
    d.error(atCount, v.engines.empty() ? "the vehicle has no engines: no thrust at all"
                                       : "no thrust at all: every engine has zero nominal thrust");
  const SourceLocation atAccel = firstKnown({fc.whereAccel, v.whereTitle});
  if (mp.mass > 0.0 && thrustSum > 0.0 && fc.Ax > 1.02 * thrustAxial / mp.mass) {
    std::ostringstream os;
    os << "sensed axial acceleration Ax = " << fc.Ax << " ft/s^2 exceeds the thrust acceleration "
       << "sum(T d_x)/m = " << thrustAxial / mp.mass << " ft/s^2 (that needs negative drag)";
    d.warning(atAccel, os.str());
  } else if (mp.mass > 0.0 && thrustAxial > 0.0 && fc.Ax < 0.5 * thrustAxial / mp.mass) {
    std::ostringstream os;
    os << "sensed axial acceleration Ax = " << fc.Ax
       << " ft/s^2 is far below the thrust acceleration "
       << "sum(T d_x)/m = " << thrustAxial / mp.mass << " ft/s^2 (drag above half the thrust"
       << (fc.Ax <= 0.0 ? "; Ax = 0 is probably a value left out" : "")
       << "); Ax scales the slosh frequencies, the nozzle and slosh displaced-mass moments and the "
          "load torques";
    d.warning(atAccel, os.str());
  }
  if (fc.Ay != 0.0 || fc.Az != 0.0)
    d.note(atAccel,
           "sensed Ay Az are informational for the linear model (perturbations about the trim); "
           "only the force trim of a TRIM / STATIC PERFORMANCE ANALYSIS dataset uses them, as the "
           "specific force to balance");
  {
    const SourceLocation atSpeedLine = firstKnown({fc.whereSpeed, v.whereTitle});
    if (fc.mach != 0.0 || fc.altitude != 0.0)
      d.note(atSpeedLine,
             "Mach and altitude are informational: the aero derivatives are taken as given for "
             "this flight condition and the model has no speed or altitude states");
    const SourceLocation atAtt = firstKnown({fc.whereAttitude, v.whereTitle});
    if (fc.psiDeg != 0.0)
      d.note(atAtt, "psi0 = " + num(fc.psiDeg) +
                        " deg is informational: heading enters neither gravity nor "
                        "the linearized kinematics");
    if (fc.qDeg != 0.0 || fc.rDeg != 0.0)
      d.warning(
          atAtt,
          "nominal rates q0 = " + num(fc.qDeg) + ", r0 = " + num(fc.rDeg) +
              " deg/s are not modelled except in the gyroscopic moment: the kinematics and the "
              "alpha/beta equations assume q0 = r0 = 0 (only p0 enters them)");
  }
  // Derivative magnitudes: static derivatives are per deg, rate derivatives per rad of the
  // normalized rate. A static value above 0.5/deg (28.6/rad) is almost surely entered per rad.
  {
    const AeroData& a = v.aero;
    struct Item {
      const char* name;
      double value;
      SourceLocation where;
    };
    const Item statics[] = {
        {"Cy_beta", a.cyBeta, a.whereSide},    {"Cy_alfa", a.cyAlpha, a.whereSide},
        {"Cz_alfa", a.czAlpha, a.whereNormal}, {"Cz_beta", a.czBeta, a.whereNormal},
        {"Cl_beta", a.clBeta, a.whereRoll},    {"Cl_alfa", a.clAlpha, a.whereRoll},
        {"Cm_alfa", a.cmAlpha, a.wherePitch},  {"Cm_beta", a.cmBeta, a.wherePitch},
        {"Cn_beta", a.cnBeta, a.whereYaw},     {"Cn_alfa", a.cnAlpha, a.whereYaw}};
    for (const Item& it : statics)
      if (std::abs(it.value) > 0.5)
        d.warning(firstKnown({it.where, v.whereTitle}),
                  std::string(it.name) + " = " + num(it.value) + " per deg is implausible (" +
                      num(it.value * 180.0 / M_PI) +
                      " per rad); static derivatives are entered per deg: "
                      "was it entered per rad?");
    const Item rates[] = {{"Cy_p", a.cyP, a.whereSide},
                          {"Cy_r", a.cyR, a.whereSide},
                          {"Cy_betdot", a.cyBetaDot, a.whereSide},
                          {"Cz_q", a.czQ, a.whereNormal},
                          {"Cz_alfdot", a.czAlphaDot, a.whereNormal},
                          {"Cl_p", a.clP, a.whereRoll},
                          {"Cl_r", a.clR, a.whereRoll},
                          {"Cl_betdot", a.clBetaDot, a.whereRoll},
                          {"Cm_q", a.cmQ, a.wherePitch},
                          {"Cm_alfdot", a.cmAlphaDot, a.wherePitch},
                          {"Cn_p", a.cnP, a.whereYaw},
                          {"Cn_r", a.cnR, a.whereYaw},
                          {"Cn_betdot", a.cnBetaDot, a.whereYaw}};
    for (const Item& it : rates)
      if (std::abs(it.value) > 200.0)
        d.warning(
            firstKnown({it.where, v.whereTitle}),
            std::string(it.name) + " = " + num(it.value) +
                " per rad of the normalized rate is implausible "
                "(typical magnitudes are below 50); rate derivatives are per rad of q c/2V, p b/2V, r b/2V");
  }

  // Slosh.
  double sloshSum = 0.0;
  for (size_t j = 0; j < v.tanks.size(); ++j) {
    const SloshTank& t = v.tanks[j];
    const std::string who =
        "slosh tank " + std::to_string(j + 1) + (t.name.empty() ? "" : " (" + t.name + ")");
    const SourceLocation at =
        firstKnown({t.whereData, t.whereName, v.whereTankCount, v.whereTitle});
    if (!(t.mass > 0.0)) d.error(at, who + ": slosh mass must be > 0 slug, found " + num(t.mass));
    if (!(t.freqY1g >= 0.0) || !(t.freqZ1g >= 0.0))
      d.error(at, who + ": slosh frequencies must be >= 0 rad/s, found " + num(t.freqY1g) + " " +
                      num(t.freqZ1g));
    if (!(t.dampingY >= 0.0) || !(t.dampingZ >= 0.0))
      d.error(at, who + ": slosh damping must be >= 0, found " + num(t.dampingY) + " " +
                      num(t.dampingZ));
    sloshSum += std::max(0.0, t.mass);
  }
  if (!v.tanks.empty()) {
    if (mp.mass > 0.0 && sloshSum >= mp.mass)
      d.error(firstKnown({v.whereTankCount, atMass}), "total slosh mass " + num(sloshSum) +
                                                          " slug is not below the vehicle mass " +
                                                          num(mp.mass));
    if (!(fc.Ax > 0.0))
      d.error(
          firstKnown({fc.whereAccel, v.whereTitle}),
          "slosh frequencies scale with sqrt(Ax/g0): the sensed axial acceleration Ax must be > 0, found " +
              num(fc.Ax));
  }

  // Flexibility (docs/model.md#flexible-vehicle).
  for (const FlexMode& fm : v.flex.modes) {
    const SourceLocation at = firstKnown({fm.where, v.flex.whereFile, v.whereTitle});
    const std::string who = "bending mode " + std::to_string(fm.number);
    if (!(fm.omega > 0.0))
      d.error(at, who + ": frequency must be > 0 rad/s, found " + num(fm.omega));
    if (!(fm.damping >= 0.0 && fm.damping < 1.0))
      d.error(at, who + ": damping must be in [0, 1), found " + num(fm.damping));
    if (!(fm.genMass > 0.0))
      d.error(at, who + ": generalized mass must be > 0 slug, found " + num(fm.genMass));
    if (fm.phiGimbal.size() != v.engines.size() || fm.sigmaGimbal.size() != v.engines.size() ||
        fm.phiTank.size() != v.tanks.size()) {
      d.error(at, who + ": needs one gimbal shape per engine (" + std::to_string(v.engines.size()) +
                      ") and one tank shape per slosh tank (" + std::to_string(v.tanks.size()) +
                      ")");
      continue;
    }
    bool finite = fm.sigmaGyro.allFinite() && fm.sigmaAttitude.allFinite() &&
                  fm.phiAccel.allFinite() && fm.sigmaAccel.allFinite();
    for (const auto& s : fm.phiGimbal) finite = finite && s.allFinite();
    for (const auto& s : fm.sigmaGimbal) finite = finite && s.allFinite();
    for (const auto& s : fm.phiTank) finite = finite && s.allFinite();
    if (!finite) d.error(at, who + ": a mode shape is not finite (NaN or infinite)");
  }
  return d;
}

}  // namespace maxq
