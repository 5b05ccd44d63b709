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
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "common/diagnostics.hpp"
#include "linear/state_space.hpp"

namespace maxq {

struct NamedMatrix {
  std::string name;         // e.g. "ThVC"; unique among the file's matrices
  std::string description;  // free text (one line)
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
// On any failure the temporary file is removed, the error is reported at `path`, and an
// existing file at `path` is left byte-identical.
// The temporary file is ".<name>.tmp-<pid>-XXXXXX" (pid of the writer, 6 mkstemp characters).
// Before writing, the temporary files that killed writers of the same `path` left behind are
// removed (removeStaleTemporaryFiles).
// Durability: Durable (systems files, input files, exports, a sweep's resumable case file)
// flushes the temporary file to disk before the rename and the folder after it, so the new
// content survives a power loss. Regenerable (results a rerun writes again: simulation, trim,
// frequency-response and analysis CSV/report files) skips both flushes: still atomic for every
// reader (the old file stays in place until the rename, a half-written file is never visible),
// but after a power loss the file may be the previous one (or, on file systems without
// ext4's rename-replace flush, empty). The flush of a 6 MB simulation CSV costs about 35 ms, a
// third of `maxq-cli simulate` (docs/performance.md).
enum class FileDurability { Durable, Regenerable };
bool writeFileAtomically(const std::string& path, const std::string& text, Diagnostics& diag,
                         FileDurability durability = FileDurability::Durable);

// Removes, in the folder of `path`, the temporary files of writeFileAtomically for this `path`
// that no writer will finish: regular files (not symlinks, not folders) owned by this user, named
// exactly ".<name>.tmp-<pid>-XXXXXX" whose process <pid> no longer exists, or matching that
// pattern or the older ".<name>.tmp-XXXXXX" and unmodified for more than `maxAgeSeconds`.
// Files of other targets and of live writers are never touched. Returns how many were removed.
int removeStaleTemporaryFiles(const std::string& path, double maxAgeSeconds = 300.0);

// Test hook: called before each step of writeFileAtomically ("create", "write", "fsync",
// "rename"); returning true makes that step fail as if its system call had failed ("write" fails
// after half the bytes went to the temporary file). Null (the default) injects nothing.
using WriteFaultHook = std::function<bool(const std::string& step)>;
void setWriteFaultHookForTesting(WriteFaultHook hook);

// Signal definition lines of the .Qdr: "name (unit)"; the unit is the last balanced
// parenthesised group. A name that itself ends in ')' with no unit is written "name ()".
std::string formatSignalDefinition(const Signal& s);
Signal parseSignalDefinition(const std::string& text);
// 17 significant digits, C locale, e.g. "-1.2345678901234567e-02" (exact round trip).
std::string formatDouble17(double v);
// Parses a number written by formatDouble17 (also "inf", "-inf", "nan") or parseNumber's forms.
bool parseQdrNumber(const std::string& text, double& value);

}  // namespace maxq
