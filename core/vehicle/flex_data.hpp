// Structural flexibility of a FLIGHT VEHICLE dataset: which modal-data file, which node is each
// engine gimbal, slosh tank, gyro, attitude sensor and accelerometer, and which modes are kept
// (docs/model.md#flexible-vehicle, docs/file-formats/modal-data.md).
//
// The parser (project/vehicle_processors.cpp) reads the modal file, resolves every mode at the
// named nodes into a FlexMode (the candidates) and applies the selection; the model builder
// (vehicle_model.cpp) uses only `modes`, so a test can also fill them directly.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "common/diagnostics.hpp"

namespace maxq {

// One bending mode with its shapes at the vehicle's points. phi: translation (ft per unit eta),
// sigma: rotation vector (rad per unit eta), body axes.
struct FlexMode {
  int number = 0;        // mode number in the modal file; names the states eta_<n>, etadot_<n>
  double omega = 0.0;    // rad/s
  double damping = 0.0;  // zeta
  double genMass = 0.0;  // slug
  std::vector<Eigen::Vector3d> phiGimbal, sigmaGimbal;      // one per engine (vehicle order)
  std::vector<Eigen::Vector3d> phiTank;                     // one per slosh tank
  Eigen::Vector3d sigmaGyro = Eigen::Vector3d::Zero();      // at the rate-gyro node
  Eigen::Vector3d sigmaAttitude = Eigen::Vector3d::Zero();  // at the attitude-sensor node
  Eigen::Vector3d phiAccel = Eigen::Vector3d::Zero();       // at the accelerometer node
  Eigen::Vector3d sigmaAccel = Eigen::Vector3d::Zero();
  SourceLocation where;  // its Mode line in the modal file
};

struct ModeSelection {
  enum class Kind { All, List, Band, Largest };
  Kind kind = Kind::All;
  std::vector<int> list;                  // List: mode numbers
  double omegaMin = 0.0, omegaMax = 0.0;  // Band: rad/s, inclusive
  int count = 0;                          // Largest: how many
  SourceLocation where;
};

struct FlexData {
  bool enabled = false;
  std::string modalFile;                    // as written in the dataset
  std::string modalPath;                    // resolved (relative to the input file's folder)
  std::vector<int> gimbalNodes, tankNodes;  // node ids, one per engine / tank
  int gyroNode = 0, attitudeNode = 0, accelNode = 0;
  ModeSelection selection;
  std::vector<FlexMode> candidates;  // every mode of the file, resolved at the nodes
  std::vector<FlexMode> modes;       // the selected modes, in the file's order
  SourceLocation whereFile, whereGimbals, whereTanks, whereSensors;
};

}  // namespace maxq
