// Mixing logic: the matrix K that turns acceleration demands from the flight-control system into
// gimbal deflections and throttle commands (docs/model.md#mixing-logic).
//
// With B_c the rigid-body control effectiveness (n_d x n_u; rows = chosen directions: angular
// acceleration pdot qdot rdot from I^-1 dM_j and/or CG specific force dF_j/m; columns = the
// vehicle's effector inputs dp_i, dy_i, thr_k in model order) and S = diag(u_max,j),
//
//   K = S (B_c S)^+ = W B_c^T (B_c W B_c^T)^-1,   W = S^2,    B_c K = I (n_d x n_d)
//
// i.e. the minimum of sum (u_j / u_max,j)^2 subject to B_c u = demand. u_max is the deflection
// limit (rad) for dp/dy columns and min(T_max - T_nom, T_nom) / T_nom for a (normalized)
// throttle column (a throttle cannot go below zero thrust). Every column of a failed engine
// (T_nom < 1e-3 T_max) gets u_max = 0, so its rows of K are exactly zero.
//
// The pseudo-inverse is computed by SVD of the row-normalized B_c S; a direction the effectors
// cannot reach (sigma_min / sigma_max < 1e-8, or a zero row) throws MaxqError naming it.
//
// | Matrix        | Rows            | Columns         |
// |---------------|-----------------|-----------------|
// | K             | n_u effectors   | n_d directions  |
// | effectiveness | n_d             | n_u             |
// | check         | n_d             | n_d             |
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "io/qdr_file.hpp"
#include "linear/state_space.hpp"
#include "vehicle/vehicle_data.hpp"

namespace maxq {

enum class MixingDirection { Roll, Pitch, Yaw, Ax, Ay, Az };

// "Roll", "Pitch", "Yaw", "Ax", "Ay", "Az" (parse is case-insensitive; also accepts
// "pdot", "qdot", "rdot").
const char* directionName(MixingDirection d);
std::optional<MixingDirection> parseDirection(const std::string& word);

// How the throttle authority u_max is computed (docs/model.md#mixing-logic). Literal is the uncorrected rule
// (T_max - T_nom)/T_nom, kept only to demonstrate why it fails for a failed engine.
enum class ThrottleRange { MinOfUpAndDown, UpOnlyLiteral };

struct MixingOptions {
  std::vector<MixingDirection> directions{MixingDirection::Roll, MixingDirection::Pitch,
                                          MixingDirection::Yaw};
  ThrottleRange throttleRange = ThrottleRange::MinOfUpAndDown;
  bool zeroFailedEngines = true;  // weight 0 for every column of a failed engine
  // Engine numbers (1-based) treated as failed in addition to those with T_nom < 1e-3 T_max.
  std::vector<int> failedEngines;
  double rankTolerance = 1e-8;  // sigma_min / sigma_max below this is a lost direction
  std::string matrixName = "Kmix";
  void validate() const;  // throws MaxqError "Type.field = value: rule" (common/option_check.hpp)
};

struct MixingLogic {
  std::string name;          // matrix name, e.g. "ThVC"
  std::string vehicleTitle;  // the vehicle it was computed for
  std::vector<MixingDirection> directions;
  Eigen::MatrixXd K;              // n_u x n_d
  Eigen::MatrixXd effectiveness;  // B_c, n_d x n_u (rigid body, per unit effector input)
  Eigen::MatrixXd check;          // model effectiveness (full model, x = 0) times K, n_d x n_d
  Eigen::VectorXd uMax;           // n_u authority per effector (0 for failed engines)
  // K's rows: the actuator commands dpc_<i>, dyc_<i>, thrc_<k>; they drive the vehicle inputs
  // `effectorInputs` (dp_<i>, dy_<i>, thr_<k>) through the actuators.
  std::vector<Signal> rows;
  std::vector<std::string> effectorInputs;
  // K's columns: pdot_cmd qdot_cmd rdot_cmd (rad/s^2), Ax_cmd Ay_cmd Az_cmd (ft/s^2).
  std::vector<Signal> cols;
  double conditionNumber = 0.0;  // sigma_max / sigma_min of the row-normalized B_c S

  // Static system y = K u (inputs `cols`, outputs `rows`), title = name.
  StateSpace toStateSpace() const;
  NamedMatrix toNamedMatrix() const;
};

// Authority u_max per effector input (model order dp..., dy..., thr...): the deflection limits
// (rad), min(T_max - T_nom, T_nom) / T_nom for throttles (or the literal rule), 0 for every
// column of a failed engine. The mixing weights are W = diag(u_max)^2. Throws MaxqError for an
// engine number in options.failedEngines that is out of range.
Eigen::VectorXd effectorAuthority(const VehicleData& vehicle, const MixingOptions& options = {});

// The mixing formula without checks: r_i = |row i of B_c S|, N = diag(1/r) B_c S,
// K = S N^+ diag(1/r) by SVD (n_u x n_d), S = diag(uMax). Rows with r_i = 0 must not be passed.
// `singular` (optional) receives the singular values of N.
Eigen::MatrixXd weightedPseudoInverse(const Eigen::MatrixXd& Bc, const Eigen::VectorXd& uMax,
                                      Eigen::VectorXd* singular = nullptr);

// Throws MaxqError for invalid options, vehicle input errors (at their lines) and unreachable
// directions ("mixing logic 'Kmix': direction Roll cannot be reached by the effectors ...").
MixingLogic computeMixingLogic(const VehicleData& vehicle, const MixingOptions& options = {});

}  // namespace maxq
