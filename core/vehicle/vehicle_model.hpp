// The linearized flight-vehicle model: rigid body + spring-mass slosh + gimbaled, throttled
// engines with optional tail-wags-dog (TWD), about one trim condition (docs/model.md).
//
// The equations are assembled in descriptor form and solved with an LU factorization of E:
//
//   E xdot = F x + G u            A = E^-1 F,  B = E^-1 G
//        y = Hx x + Hxd xdot + Hu u  =>  C = Hx + Hxd A,  D = Hu + Hxd B
//
// (outputs such as accelerometers, load torques and pdot qdot rdot depend on xdot).
//
// States (n = 8 + 4 n_tanks + 2 n_modes):
//                               p q r (rad/s), phi theta psi (rad), alpha beta (rad),
//                               per tank j: slosh<j>_y (ft), slosh<j>_ydot (ft/s),
//                                           slosh<j>_z (ft), slosh<j>_zdot (ft/s),
//                               per selected bending mode k (number in the modal file):
//                                           eta_<k>, etadot_<k> (docs/model.md#flexible-vehicle)
// Inputs (m = 2 n_g + n_t [+ 2 n_g] + 1):
//                               dp_<i> for each gimbaling engine i (rad), then dy_<i> (rad),
//                               thr_<k> for each throttling engine k (dT/T_nom, dimensionless),
//                               [TWD: ddp_<i>, then ddy_<i> (rad/s^2)], gust (ft/s)
// Outputs (p = 10 [+3] [+ 2 n_g]): p q r phi theta psi alpha beta Nz Ny,
//                               [pdot qdot rdot (rad/s^2)], [TWD: TLp_<i>, then TLy_<i> (ft-lb)]
// Engine numbers <i>, <k> and tank numbers <j> are 1-based positions in the input data.
//
// | Matrix | Rows | Columns |
// |--------|------|---------|
// | E, F   | n    | n       |
// | G      | n    | m       |
// | Hx,Hxd | p    | n       |
// | Hu     | p    | m       |
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "linear/state_space.hpp"
#include "vehicle/vehicle_data.hpp"

namespace maxq {

struct VehicleDescriptor {
  Eigen::MatrixXd E, F, G;      // n x n, n x n, n x m
  Eigen::MatrixXd Hx, Hxd, Hu;  // p x n, p x n, p x m
  // Specific-force perturbation at the CG (body x y z, ft/s^2), from forces:
  //   A_O = (dF_aero + sum dF_eng - sum m_s sddot_s) / m = Sx x + Sxd xdot + Su u   (3 rows)
  Eigen::MatrixXd Sx, Sxd, Su;
  std::vector<Signal> states, inputs, outputs;
  // Longer, human descriptions (one per signal), e.g. "Pitch gimbal deflection, engine 4 (SRB-L1)".
  std::vector<std::string> stateText, inputText, outputText;
  int numEffectors = 0;  // the first numEffectors inputs are dp, dy, thr (the mixing-logic outputs)
};

// Assembles E, F, G and the output forms. Throws MaxqError (at the first error's input line,
// listing all errors) when validate(vehicle) reports errors.
VehicleDescriptor buildVehicleDescriptor(const VehicleData& vehicle);

// A = E^-1 F, B = E^-1 G by LU (partial pivoting) and the output matrices; title = vehicle title.
StateSpace descriptorToStateSpace(const VehicleDescriptor& desc, const std::string& title);

// buildVehicleDescriptor + descriptorToStateSpace.
StateSpace buildVehicleModel(const VehicleData& vehicle);

// Rigid-body control effectiveness (6 x numEffectors), no slosh, no TWD, no aero:
// rows 0-2: angular acceleration I^-1 dM_j (rad/s^2 per unit input j), rows 3-5: dF_j / m
// (ft/s^2). Deflection columns include the displaced-nozzle-mass moment when that option is on.
Eigen::MatrixXd rigidEffectiveness(const VehicleData& vehicle);

// Instantaneous response of the full model to the effector inputs (6 x numEffectors): rows 0-2
// pdot qdot rdot = B(p..r rows), rows 3-5 the CG specific force Sxd B + Su (x = 0).
Eigen::MatrixXd modelEffectiveness(const VehicleDescriptor& desc, const StateSpace& model);

// Nominal thrust direction of an engine in body axes from its mounting angles (unit vector):
// d = [cos E cos Az, cos E sin Az, -sin E].
Eigen::Vector3d thrustDirection(const Engine& engine);

// Slosh frequency of a tank direction at the flight condition: omega_1g sqrt(A_x0 / kG0), rad/s.
double scaledSloshFrequency(double omega1g, double Ax);

// An engine's thrust direction d and gimbal axes e_p, e_y (unit vectors, body axes; docs/model.md).
struct EngineAxes {
  Eigen::Vector3d d, ep, ey;
};
EngineAxes engineAxes(const Engine& engine);

}  // namespace maxq
