// Structural modal data (free-free normal modes of the vehicle from a finite-element run) and its
// two file layouts: the line-oriented .Mod file and a plain CSV table (docs/file-formats/modal-data.md).
//
// Per mode i: frequency omega_i (rad/s), damping zeta_i, generalized mass M_i (slug per unit modal
// coordinate eta_i). Per node P: an id, a name, a location (ft, w.r.t. the Vehicle Reference
// Point), and for every mode the translation phi_i(P) = [phi_x phi_y phi_z] (ft per unit eta_i)
// and the rotation sigma_i(P) = [sigma_x sigma_y sigma_z] (rad per unit eta_i, a right-handed
// rotation vector in body axes: x forward, y right, z down).
//
// The modes are assumed to carry the slosh masses and the nozzles rigidly at their nodes (their
// generalized masses include them); the flexible vehicle model (docs/model.md#flexible-vehicle)
// adds only the forces that act at the nodes.
//
// | Member     | Size                 |
// |------------|----------------------|
// | modes      | n_modes              |
// | nodes      | n_nodes              |
// | phi, sigma | n_modes x n_nodes (3-vectors) |
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "common/diagnostics.hpp"

namespace maxq {

inline constexpr const char* kModalDataKeyword = "MODAL DATA";

struct ModalMode {
  int number = 0;        // mode number as written in the file (names eta_<number>)
  double omega = 0.0;    // rad/s
  double damping = 0.0;  // zeta
  double genMass = 0.0;  // slug
  SourceLocation where;
};

struct ModalNode {
  int id = 0;
  std::string name;
  Eigen::Vector3d location = Eigen::Vector3d::Zero();  // ft, VRP
  SourceLocation where;
};

struct ModalData {
  std::string path;  // the file it was read from
  std::string title;
  std::vector<ModalMode> modes;
  std::vector<ModalNode> nodes;
  std::vector<std::vector<Eigen::Vector3d>> phi, sigma;  // [mode index][node index]

  int nodeIndex(int id) const;      // -1 when absent
  int modeIndex(int number) const;  // -1 when absent
};

// The .Mod layout (an .Inp-style dataset "MODAL DATA ......"). Every problem is reported at its
// line: a mode or node count that disagrees with the lines, non-positive frequency or generalized
// mass, negative damping, a duplicate or missing shape, an unknown node or mode in a shape line,
// non-numeric (NaN, inf) values. Returns false on errors.
bool parseModalText(const std::string& text, const std::string& fileName, ModalData& out,
                    Diagnostics& diag);
// The CSV layout (records MODE / NODE / SHAPE, frequency in Hz); same checks.
bool parseModalCsv(const std::string& text, const std::string& fileName, ModalData& out,
                   Diagnostics& diag);
// Reads either layout by extension (.csv: CSV, otherwise .Mod). A missing file is an error at
// `requestedAt` (the line that named it).
bool readModalFile(const std::string& path, const SourceLocation& requestedAt, ModalData& out,
                   Diagnostics& diag);

// Writes the .Mod layout (%.10g), for converting CSV data and for tests.
std::string modalText(const ModalData& data);

}  // namespace maxq
