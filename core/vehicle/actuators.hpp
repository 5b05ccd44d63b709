// Actuator models for thrust-vector control and throttling (the Flixan example's section 7).
//
// Second-order gimbal actuator ("Actuator 2nd Order") with load-torque input. The actuator is a
// position servo acting on the nozzle: a torque stiffness K_a = I_e wn^2 and damping
// C_a = 2 zeta wn I_e about the gimbal, so with the load torque T_L that vehicle motion applies
// to the nozzle (vehicle output TLp_i / TLy_i, docs/model.md#outputs-and-load-torque):
//
//   I_e ddelta = K_a (delta_c - delta) - C_a delta_dot + T_L
//   => ddelta = wn^2 (delta_c - delta) - 2 zeta wn delta_dot + T_L / I_e
//
// States [delta (rad), delta_dot (rad/s)]; inputs [delta_c (rad), T_L (ft-lb)]; outputs
// [delta (rad), ddelta (rad/s^2)] (ddelta has direct feedthrough from delta_c and T_L). With the
// load-torque input off (or I_e = 0) the model is the plain second-order servo wn^2/(s^2 + 2
// zeta wn s + wn^2). wn = 2 pi f_bw (f_bw = 3.5 Hz in the example).
//
// First-order gimbal actuator (the Flixan example's engine-out simulation, no TWD): delta_dot =
// w (delta_c - delta); one state, input delta_c, output delta.
//
// Throttle actuator ("Throttle Actuators"): first order, thr_dot = w (thr_c - thr), w = 8 rad/s.
//
// Combined actuator system for a vehicle (buildActuatorSystem): block-diagonal, signal names
// matching the vehicle model so it can be wired by name:
//   inputs  dpc_<i> (rad) ..., dyc_<i> ..., thrc_<k> (-) ..., [TLp_<i> (ft-lb) ..., TLy_<i> ...]
//   outputs dp_<i> (rad) ..., dy_<i> ..., [ddp_<i> (rad/s^2) ..., ddy_<i> ...], thr_<k> ...
// (i = gimbaling engines, k = throttling engines, 1-based engine numbers; bracketed items only
// for the second-order gimbal kind, TL inputs only with loadTorqueInput).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "linear/state_space.hpp"
#include "vehicle/vehicle_data.hpp"

namespace maxq {

struct GimbalActuatorOptions {
  enum class Order { Second, First } order = Order::Second;
  double bandwidthHz = 3.5;     // natural frequency (2nd order) or corner (1st order), Hz
  double damping = 0.7;         // zeta, 2nd order only
  double nozzleInertia = 0.0;   // I_e, slug-ft^2, for the load-torque input (2nd order)
  bool loadTorqueInput = true;  // 2nd order: add the T_L input (needs nozzleInertia > 0)
  void validate() const;  // throws MaxqError "Type.field = value: rule" (common/option_check.hpp)
};

struct ThrottleActuatorOptions {
  double bandwidth = 8.0;  // rad/s
  void validate() const;   // throws MaxqError "Type.field = value: rule" (common/option_check.hpp)
};

// One gimbal actuator; `tag` names its signals: inputs "<p>c<tag>" / "TL<tag>" ... e.g. tag "p_1"
// gives inputs dpc_1, TLp_1 and outputs dp_1, ddp_1. An empty tag gives dc, TL, d, dd.
StateSpace gimbalActuator(const GimbalActuatorOptions& options, const std::string& tag = "",
                          const std::string& title = "Actuator");
// One throttle actuator; tag "4" gives input thrc_4, output thr_4.
StateSpace throttleActuator(const ThrottleActuatorOptions& options, const std::string& tag = "",
                            const std::string& title = "Throttle Actuator");

struct ActuatorSetOptions {
  GimbalActuatorOptions gimbal;  // nozzleInertia is taken per engine from the vehicle data
  ThrottleActuatorOptions throttle;
  // Load-torque inputs for the second-order kind: only when the vehicle has TWD on and this flag.
  bool loadTorqueInputs = true;
  std::string title = "Combined Actuators";
};

// The 2 n_g gimbal and n_t throttle actuators of `vehicle`, names as above.
StateSpace buildActuatorSystem(const VehicleData& vehicle, const ActuatorSetOptions& options);

// A bank of identical actuators for the listed engine numbers (1-based): gimbal kinds get a
// pitch and a yaw actuator per engine (inputs dpc_i..., dyc_i..., [TLp_i..., TLy_i...],
// outputs dp_i..., dy_i..., [ddp_i..., ddy_i...]); throttles get thrc_k -> thr_k.
StateSpace gimbalActuatorBank(const GimbalActuatorOptions& options, const std::vector<int>& engines,
                              const std::string& title);
StateSpace throttleActuatorBank(const ThrottleActuatorOptions& options,
                                const std::vector<int>& engines, const std::string& title);

}  // namespace maxq
