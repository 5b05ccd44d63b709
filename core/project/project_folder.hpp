// Project folders: may a run write into this folder, and the user's own copy of the bundled
// example project.
//
// An installation puts the bundled example under <prefix>/share/maxq/examples (read-only, owned
// by the package). No front end ever writes there: `maxq-cli` refuses (and says to copy the example
// first with `maxq-cli example DIR`), and the workbench `maxq` copies the example into the user's
// documents folder on first start and opens that copy. Both go through the functions below.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "common/diagnostics.hpp"

namespace maxq {

// The name of the bundled example project (a folder under the examples folder).
inline constexpr const char* kBundledExampleName = "multi-engine-rlb";

// <prefix>/share/maxq/examples for an executable in <prefix>/bin, when that folder exists;
// otherwise empty.
std::filesystem::path installedExamplesDir(const std::filesystem::path& exeDir);

// Where the bundled examples are: the installed folder (above) when there is one, else
// `sourceTreeDir` (the source tree's data/examples, for executables run from a build tree).
std::filesystem::path bundledExamplesDir(const std::filesystem::path& exeDir,
                                         const std::filesystem::path& sourceTreeDir);

// The folder of the running executable (Linux: /proc/self/exe); empty when unknown.
std::filesystem::path currentExecutableDir();

// Empty when a run may write into the folder `dir`; otherwise the reason, one sentence naming
// the folder. Refused: a folder inside the installed examples folder of `exeDir` (whatever the
// permissions say: root may write anywhere), a folder without any write permission bit, and a
// folder the process cannot write (access(W_OK)). A folder that does not exist is not refused
// here (the writer reports it).
std::string projectWriteRefusal(const std::filesystem::path& dir,
                                const std::filesystem::path& exeDir);

// Copies the project folder `from` (its files and subfolders, not following links) to `to`,
// which must not exist. The copy is made in a sibling scratch folder and renamed into place, so
// `to` is either complete or absent. The copy is made writable by its owner. Errors (with the
// folder or file named) go to `diag`; returns false on error. With `onlyExampleFiles` only the
// files a bundled example is made of are copied (isBundledExampleFile): a source-tree example
// folder also holds the outputs of earlier runs, which the installed one never has.
bool copyProjectFolder(const std::filesystem::path& from, const std::filesystem::path& to,
                       Diagnostics& diag, bool onlyExampleFiles = false);

// The files of a bundled example, as packaging/CMakeLists.txt installs them: the input files
// (.Inp), modal data (.Mod) and README.md at the top of the folder. `rel` is relative to it.
bool isBundledExampleFile(const std::filesystem::path& rel);

// The input files of a folder: regular files whose extension is .inp in any case, the first
// `limit` found, sorted by name. An unreadable folder gives what could be listed.
std::vector<std::filesystem::path> projectInputFiles(const std::filesystem::path& dir,
                                                     size_t limit = 10000);

}  // namespace maxq
