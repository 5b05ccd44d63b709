// Bending-mode resolution, ranking and selection for the flexible vehicle
// (docs/model.md#flexible-vehicle, section "Mode selection").
//
// Ranking: each mode alone (no coupling to the rigid body, slosh or other modes) is the
// second-order system M (s^2 + 2 zeta w s + w^2) eta = b u, with b (1 x n_eff) the generalized
// force per unit effector input (dp_k, dy_k: phi(G_k).T_k (e x d) [+ sigma(G_k).m_e l_n A_x0
// ((e x d) x x_hat) with NozzleMoment=On]; thr_k: phi(G_k).T_k d). At its peak s = j w:
//
//   gyro gain  g_R = |sigma(R)| |b| / (2 zeta w M)                     (rad/s per unit input)
//   accel gain g_A = |c_A| |b| / (2 zeta w^2 M),  c_A = [-w^2 phi_z(A) + A_x0 sigma_y(A);
//                                                       -w^2 phi_y(A) - A_x0 sigma_z(A)]  (Nz, Ny)
//   score      s   = g_R + g_A / V0   (Nz / V0 is the flight-path rate it implies)
//
// |.| of the rank-one gain matrices is their largest singular value, the product of the norms.
#pragma once

#include <string>
#include <vector>

#include "vehicle/modal_data.hpp"
#include "vehicle/vehicle_data.hpp"

namespace maxq {

struct ModeRank {
  int number = 0;
  double omega = 0.0, damping = 0.0, genMass = 0.0;
  double inputGain = 0.0;  // |b| / M, generalized acceleration per unit effector input
  double gyroGain = 0.0, accelGain = 0.0, score = 0.0;
  int rank = 0;  // 1 = largest score
  bool selected = false;
};

// Shapes of every mode of `data` at the nodes named in v.flex (gimbal, tank, sensor node ids).
// Unknown node ids are errors at the vehicle line that names them. Fills v.flex.candidates.
bool resolveFlexModes(VehicleData& v, const ModalData& data, Diagnostics& diag);

// Ranks `modes` (in their order; rank 1 = largest score; ties keep the file order).
std::vector<ModeRank> rankFlexModes(const VehicleData& v, const std::vector<FlexMode>& modes);

// Applies v.flex.selection to v.flex.candidates, filling v.flex.modes (file order). A selection
// that picks no mode, or lists a mode the file does not have, is an error at its line.
bool selectFlexModes(VehicleData& v, Diagnostics& diag);

// The ranking as a text table and as JSON (the `modes` CLI verb and the GUI show these).
std::string modeRankingTable(const VehicleData& v, const std::vector<ModeRank>& ranks);
std::string modeRankingJson(const VehicleData& v, const std::vector<ModeRank>& ranks);

// The modal data as the vehicle sees them (the modal-data viewer): the mode table, then per mode
// its shapes at the named points (each gimbal, tank, the gyro, attitude sensor, accelerometer).
std::string modalDataText(const VehicleData& v);

// "Largest 8", "List 1 3 5-7", "Band 1 10 Hz", "All": the text of a selection.
std::string selectionText(const ModeSelection& s);

}  // namespace maxq
