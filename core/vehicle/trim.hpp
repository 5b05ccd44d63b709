// Trim and static performance (control authority) of a flight vehicle at its flight condition
// (docs/trim.md). A core function: input the vehicle data and options, output a result struct;
// an infeasible trim is a result, not an error.
//
// Trim. With u the n_u effector inputs in model order (dp_<i>, dy_<i> in rad, thr_<k> in
// dT/T_nom), the moment about the CG is, linear in u (small deflections, as in the model):
//
//   M(u) = M_0 + B_M u,   M_0 = sum_i l_g,i x T_nom,i d_i  +  M_aero(alpha0, beta0)
//   M_aero = M_mrc + l_mrc x F_aero,   M_mrc = qbar S [b Cl, c Cm, b Cn](alpha0, beta0)
//   F_aero = [m Ax - sum T_nom d_x,  qbar S Cy(alpha0, beta0),  qbar S Cz(alpha0, beta0)]
//
// (the axial aero force follows from the sensed Ax; the dataset has no zero-incidence
// coefficients, so Cm(alpha0, beta0) = Cm_alpha alpha0 + Cm_beta beta0 etc.). B_M = I B_c with
// B_c the mixing logic's rigid effectiveness (rigidEffectiveness(), 3 x n_u rows pdot qdot rdot).
// With force trim also F_yz(u) = F_0,yz + B_F u = m [Ay Az] (the sensed specific force).
//
// In the mixing logic's own normalized coordinates, z = S^-1 u (S = diag(u_max), the
// mixing-logic authorities, effectorAuthority()), rows scaled by r_i = |row i of B_c S|:
//
//   minimize || N z + a_0 / r ||^2, then || z ||^2,   subject to -1 <= z_j <= 1,
//   N = diag(1/r) B_c S   (n_d x n_u),  a_0 = [I^-1 M_0 ; (F_0 - m A) / m]
//
// i.e. first the smallest residual in units of full authority, then among the minimizers the
// smallest sum (u_j / u_max,j)^2: the mixing logic's weights W = S^2. When no limit binds the
// answer is exactly u = -K a_0 with K the mixing matrix (computeMixingLogic): trim and mixing
// agree. Solved by a primal active-set bounded least squares (a tiny Tikhonov term 1e-10 |z|^2
// decides ties; the final free set is re-solved without it, so a feasible residual is exact).
//
// Static performance, about the trim u_t: through the mixing logic a demand s e_k (axis k)
// commands u_t + K e_k s; pos/neg are the largest |s| before any effector reaches its limit
// (B_c K = I, so that is the angular acceleration obtained). Attainable bounds without the
// mixing logic: max/min of (B_c u)_k - (B_c u_t)_k over the box (the other axes free).
// Disturbance: the aero moment of the dispersions +-Delta alpha, +-Delta beta (all four sign
// combinations), as angular acceleration I^-1 (dM_aero/d(alpha,beta)) [Da; Db]; the ratio per
// axis is the worst case of (mixing-logic authority opposing it) / |disturbance|: > 1 means the
// mixing logic can hold the dispersed vehicle on that axis with the travel left after trim.
//
// | Quantity        | Size        |
// |-----------------|-------------|
// | B_c (moments)   | 3 x n_u     |
// | K               | n_u x 3     |
// | u, u_max        | n_u         |
#pragma once

#include <Eigen/Dense>
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "vehicle/vehicle_data.hpp"

namespace maxq {

struct TrimOptions {
  bool trimForces = false;          // also balance the lateral and normal forces (Ay Az rows)
  std::vector<int> failedEngines;   // 1-based, treated as failed in addition to T_nom < 1e-3 T_max
  double dispersionAlphaDeg = 0.0;  // Delta alpha for the authority ratio, deg (>= 0)
  double dispersionBetaDeg = 0.0;   // Delta beta, deg (>= 0)
  double regularization = 1e-10;  // Tikhonov weight on |z|^2 in the active-set search (> 0, < 1e-4)
  double feasibilityTolerance = 1e-9;  // residual (units of full authority) counted as exact
  void validate() const;  // throws MaxqError "Type.field = value: rule" (common/option_check.hpp)
};

enum class EffectorKind { PitchGimbal, YawGimbal, Throttle };
const char* effectorKindName(EffectorKind k);  // "pitch gimbal", "yaw gimbal", "throttle"

struct TrimEffector {
  std::string name;        // the vehicle input it sets: dp_<i>, dy_<i>, thr_<k>
  std::string engineName;  // e.g. "LRB-4L"
  int engine = 0;          // 1-based engine number
  EffectorKind kind = EffectorKind::PitchGimbal;
  double value = 0.0;     // rad (gimbal) or dT/T_nom (throttle)
  double limit = 0.0;     // u_max, same unit (0 for a failed engine)
  double fraction = 0.0;  // value / limit (0 when limit = 0)
  bool binding = false;   // at its limit
  // Display units: deg for gimbals, dT/T_nom for throttles.
  double displayValue() const;
  double displayLimit() const;
};

struct AxisAuthority {
  double pos = 0.0, neg = 0.0;                      // rad/s^2 through the mixing logic (both >= 0)
  double attainablePos = 0.0, attainableNeg = 0.0;  // rad/s^2 without it (box bounds, both >= 0)
  double disturbance = 0.0;  // worst |aero angular acceleration| of the dispersions, rad/s^2
  // authority opposing the disturbance / |disturbance|; +inf when there is no disturbance.
  double ratio = std::numeric_limits<double>::infinity();
  bool hasAuthority = true;  // false: no working effector acts on this axis
};

struct TrimResult {
  std::string vehicleTitle;
  bool feasible = false;  // residual below tolerance on every trimmed row
  bool forcesTrimmed = false;
  std::vector<TrimEffector> effectors;                       // model order
  Eigen::Vector3d thrustMoment = Eigen::Vector3d::Zero();    // ft-lb about the CG, untrimmed
  Eigen::Vector3d aeroMoment = Eigen::Vector3d::Zero();      // ft-lb about the CG at alpha0, beta0
  Eigen::Vector3d residualMoment = Eigen::Vector3d::Zero();  // ft-lb, after trim [roll pitch yaw]
  Eigen::Vector2d residualForce = Eigen::Vector2d::Zero();   // lb [Fy Fz] - m [Ay Az] (force trim)
  std::vector<std::string> binding;        // names of the effectors at their limits
  std::array<AxisAuthority, 3> authority;  // roll, pitch, yaw
  std::vector<std::string> notes;          // e.g. "no authority in yaw: ..."
  int iterations = 0;                      // active-set iterations
};

// Throws MaxqError only for invalid options or vehicle input errors (at their lines).
TrimResult computeTrim(const VehicleData& vehicle, const TrimOptions& options = {});

// The bounded least-squares core (exposed for tests): minimize |A z - b|^2 then |z|^2 with
// lo <= z <= hi (lo_j <= 0 <= hi_j). Returns z; *iterations receives the active-set steps.
Eigen::VectorXd boundedLeastSquares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                    const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                                    double regularization = 1e-10, int* iterations = nullptr);

}  // namespace maxq
