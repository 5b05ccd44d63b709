// The systems file (.Qdr): many titled state-space systems and named matrices in one text file.
//
//   STATE-SPACE SYSTEM ......
//   <title>
//   ! comments
//   Number of Inputs, Outputs, States = ni no ns
//   Matrix A   Size = ns X ns
//   <rows, 17 significant digits>
//   ... B, C, D ...
//   Definitions of States = ns
//       1  name (unit)
//   ... Inputs, Outputs ...
//   ----------------------------------------
//   MATRIX ......
//   <name>
//   ! <description>
//   Size = r X c
//   <rows>
//   ----------------------------------------
//
// Values are written with 17 significant digits, so a load/save round trip is exact.
// Saving is atomic: the text goes to a temporary file in the same folder, which is then renamed
// over the old file; a failed or interrupted write leaves the old file byte-identical.
// A title (system) or name (matrix) is unique per kind; replacing one needs explicit overwrite.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <variant>
#include <vector>

#include "common/diagnostics.hpp"
#include "linear/state_space.hpp"

namespace maxq {

struct NamedMatrix {
  std::string name;                   // e.g. "ThVC"; unique among the file's matrices
  std::string description;            // free text (one line)
  Eigen::MatrixXd value;
  std::vector<std::string> rowNames;  // optional, empty or one per row
  std::vector<std::string> colNames;  // optional, empty or one per column
};

class QdrFile {
 public:
  enum class PutResult { Added, Replaced, Exists };
  using Entry = std::variant<StateSpace, NamedMatrix>;

  // A missing file loads as an empty QdrFile without error; a malformed one reports
  // "file.Qdr:LINE: error: ..." for every problem found and keeps the entries that parsed.
  static QdrFile load(const std::string& path, Diagnostics& diag);
  static QdrFile parseText(const std::string& text, const std::string& fileName, Diagnostics& diag);
  std::string toText() const;
  // Atomic save; on failure reports why and leaves any existing file untouched.
  bool save(const std::string& path, Diagnostics& diag) const;

  const StateSpace* findSystem(const std::string& title) const;
  const NamedMatrix* findMatrix(const std::string& name) const;
  // Adds at the end, or replaces in place when `overwrite`; Exists (nothing changed) otherwise.
  PutResult putSystem(StateSpace system, bool overwrite);
  PutResult putMatrix(NamedMatrix matrix, bool overwrite);
  bool removeSystem(const std::string& title);
  bool removeMatrix(const std::string& name);

  std::vector<std::string> systemTitles() const;
  std::vector<std::string> matrixNames() const;
  const std::vector<Entry>& entries() const { return m_entries; }
  bool empty() const { return m_entries.empty(); }

 private:
  std::vector<Entry> m_entries;
};

// Writes `text` to `path` atomically (temporary file in the same folder + fsync + rename).
bool writeFileAtomically(const std::string& path, const std::string& text, Diagnostics& diag);

}  // namespace maxq
