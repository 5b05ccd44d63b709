// The path policy for files named inside input files (docs/limits.md, "Files named in
// datasets"). An input file is often someone else's file: the names it contains must not reach
// outside the project, and must not destroy the project's own files.
//
//   * A name resolves relative to the project folder (the folder of the input file).
//   * An absolute name, or one with a '..' component, or one that leads outside the project
//     through a symbolic link, is an error at its line unless allowOutsideProject is set (the
//     CLI's --allow-outside-project; BatchOptions::allowOutsideProject for the GUI).
//   * An output may not be one of the protected files (the .Inp being run, the .Qdr in use),
//     and may not end in .Inp or .Qdr at all.
//   * An input must exist and be a regular file (no folder, FIFO or device); that is checked at
//     the line too, so the message names the line that names the file.
#pragma once

#include <string>
#include <vector>

#include "common/diagnostics.hpp"

namespace maxq {

struct PathPolicy {
  std::string projectDir;                   // "" = the current folder
  bool allowOutsideProject = false;         // the user's opt-in
  std::vector<std::string> protectedFiles;  // never written: the .Inp being run, the .Qdr in use
};

enum class PathUse { Input, Output };

// Resolves `name`, as written at `where`, to `out`; reports at `where` and returns false when
// the policy forbids it. `what` names the file in messages ("output file", "input table").
bool resolveProjectPath(const PathPolicy& policy, const std::string& name, PathUse use,
                        const SourceLocation& where, Diagnostics& diag, std::string& out,
                        const std::string& what = "file");

// True when `a` and `b` name the same file: the same existing file (also through links), or,
// when either does not exist, the same absolute normalised path.
bool sameFile(const std::string& a, const std::string& b);

// True when `path` is inside `dir` (both made absolute and normalised, symbolic links of the
// existing part resolved).
bool isInsideFolder(const std::string& path, const std::string& dir);

// Adds the diagnostics of reading the file `path` to `to`; for a file outside `projectDir` (read
// under the opt-in) only where each problem is, never what the file contains.
void appendFileDiagnostics(Diagnostics& to, const Diagnostics& from, const std::string& path,
                           const std::string& projectDir);

}  // namespace maxq
