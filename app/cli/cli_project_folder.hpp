// The write guard of the verbs that write files: a verb refuses, before it reads or writes
// anything, to write into a read-only folder or into the installed example folder
// (core project/project_folder.hpp), and says to copy the example first (`maxq-cli example DIR`).
#pragma once

#include <filesystem>
#include <ostream>
#include <string>

#include "project/project_folder.hpp"

namespace maxq::cli {

// The bundled examples folder: installed beside this executable, else the source tree's.
inline std::filesystem::path cliBundledExamplesDir() {
  return bundledExamplesDir(currentExecutableDir(), MAXQ_EXAMPLES_DIR);
}

// True when the folder `dir` may be written; otherwise prints the reason to `err`.
inline bool mayWriteFolder(const std::filesystem::path& dir, std::ostream& err) {
  const std::string why =
      projectWriteRefusal(dir.empty() ? std::filesystem::path(".") : dir, currentExecutableDir());
  if (why.empty()) return true;
  err << why << '\n';
  return false;
}

// The same for the folder that holds the file `path` (an output file, or an input file whose
// folder receives the run's files).
inline bool mayWriteBeside(const std::string& path, std::ostream& err) {
  if (path.empty()) return true;
  return mayWriteFolder(std::filesystem::path(path).parent_path(), err);
}

}  // namespace maxq::cli
