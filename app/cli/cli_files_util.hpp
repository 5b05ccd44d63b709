// Helpers shared by the file verbs (batch, list, show, export, import): usage errors and
// loading a systems file strictly (a missing or malformed file is an input error).
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common/paths.hpp"
#include "common/text.hpp"
#include "io/qdr_file.hpp"

namespace maxq::cli {

// Reports unknown options and a wrong number of positional arguments; returns false (exit 2).
inline bool checkUsage(const ArgParser& p, size_t positional, const char* verb,
                       const char* synopsis, std::ostream& err) {
  bool ok = true;
  for (const auto& u : p.unused()) {
    err << "maxq-cli " << verb << ": unknown option or missing value '" << u << "'\n";
    ok = false;
  }
  if (p.positional().size() != positional) {
    err << "maxq-cli " << verb << ": expected " << positional << " file argument"
        << (positional == 1 ? "" : "s") << ", got " << p.positional().size() << "\n";
    ok = false;
  }
  if (!ok) err << "usage: maxq-cli " << verb << " " << synopsis << "\n";
  return ok;
}

inline bool hasExtension(const std::string& path, const char* ext) {
  std::string e = std::filesystem::path(path).extension().string();
  std::string want = ext;
  if (e.size() != want.size()) return false;
  for (size_t i = 0; i < e.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(e[i])) !=
        std::tolower(static_cast<unsigned char>(want[i])))
      return false;
  return true;
}

// Loads an existing systems file; prints diagnostics and returns nullopt when it is missing or
// malformed.
inline std::optional<QdrFile> loadExistingQdr(const std::string& path, std::ostream& err) {
  if (!std::filesystem::exists(path)) {
    err << path << ": error: no such systems file\n";
    return std::nullopt;
  }
  Diagnostics diag;
  QdrFile q = QdrFile::load(path, diag);
  diag.print(err);
  if (diag.hasErrors()) return std::nullopt;
  return q;
}

// The CLI side of the path policy (docs/limits.md): an output flag (--csv, --mfile, --mat, ...)
// may not name a file the verb reads or runs (the .Qdr in use, the .Inp being run, an input
// table), nor any input file (.Inp) or systems file (.Qdr). Prints why and returns true (exit 2).
inline bool refuseOutput(const char* verb, const char* flag, const std::string& output,
                         const std::vector<std::string>& inUse, std::ostream& err) {
  if (output.empty()) return false;
  for (const auto& f : inUse) {
    if (!f.empty() && sameFile(output, f)) {
      err << "maxq-cli " << verb << ": --" << flag << " " << quoteForMessage(output, 200) << " is "
          << (hasExtension(f, ".Qdr")   ? "the systems file in use"
              : hasExtension(f, ".Inp") ? "the input file being run"
                                        : "an input of this command")
          << "; choose another output file\n";
      return true;
    }
  }
  if (hasExtension(output, ".Qdr") || hasExtension(output, ".Inp")) {
    err << "maxq-cli " << verb << ": --" << flag << " " << quoteForMessage(output, 200)
        << " ends in " << std::filesystem::path(output).extension().string()
        << ": an output of this command must not be named like an input file (.Inp) or a systems file (.Qdr)\n";
    return true;
  }
  return false;
}

}  // namespace maxq::cli
