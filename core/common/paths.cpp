#include "common/paths.hpp"

#include <sys/stat.h>

#include <cctype>
#include <filesystem>

#include "common/text.hpp"

namespace fs = std::filesystem;

namespace maxq {

namespace {

fs::path normalAbsolute(const std::string& p) {
  std::error_code ec;
  fs::path a = fs::weakly_canonical(fs::absolute(p, ec), ec);
  if (ec) a = fs::absolute(p, ec).lexically_normal();
  return a;
}

const char* const kOptIn =
    "; files named in datasets must be inside the project folder (the folder of the input file)";
const char* const kOptInOption = "allowOutsideProject";

}  // namespace

bool sameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  return normalAbsolute(a) == normalAbsolute(b);
}

bool isInsideFolder(const std::string& path, const std::string& dir) {
  const fs::path p = normalAbsolute(path);
  const fs::path d = normalAbsolute(dir.empty() ? "." : dir);
  auto pi = p.begin();
  for (auto di = d.begin(); di != d.end(); ++di, ++pi) {
    if (di->empty()) continue;  // a trailing separator
    if (pi == p.end() || *pi != *di) return false;
  }
  return true;
}

bool resolveProjectPath(const PathPolicy& policy, const std::string& name, PathUse use,
                        const SourceLocation& where, Diagnostics& diag, std::string& out,
                        const std::string& what) {
  const std::string shown = quoteForMessage(name, 200);
  if (name.empty()) {
    diag.error(where, "expected the name of the " + what);
    return false;
  }
  const fs::path p(name);
  if (!policy.allowOutsideProject) {
    if (p.is_absolute()) {
      diag.error(where, "the " + what + " " + shown + " is an absolute path" + kOptIn,
                 kOptInOption);
      return false;
    }
    for (const auto& part : p)
      if (part == "..") {
        diag.error(where,
                   "the " + what + " " + shown + " leaves the project folder through '..'" + kOptIn,
                   kOptInOption);
        return false;
      }
  }
  out = p.is_absolute() || policy.projectDir.empty() ? name
                                                     : (fs::path(policy.projectDir) / p).string();
  if (!policy.allowOutsideProject && !isInsideFolder(out, policy.projectDir)) {
    diag.error(where,
               "the " + what + " " + shown +
                   " leads outside the project folder through a symbolic link" + kOptIn,
               kOptInOption);
    return false;
  }
  if (use == PathUse::Output) {
    for (const auto& f : policy.protectedFiles) {
      if (!f.empty() && sameFile(out, f)) {
        diag.error(where, "the " + what + " " + shown + " is " +
                              (endsWithIgnoreCase(f, ".Inp") ? "the input file being run"
                                                             : "the systems file in use") +
                              ", which must not be overwritten; choose another name");
        return false;
      }
    }
    if (endsWithIgnoreCase(name, ".Inp") || endsWithIgnoreCase(name, ".Qdr")) {
      diag.error(
          where,
          "the " + what + " " + shown + " ends in " + name.substr(name.size() - 4) +
              ": outputs named in datasets must not be input files (.Inp) or systems files (.Qdr)");
      return false;
    }
    std::error_code ec;
    if (fs::is_directory(out, ec)) {
      diag.error(where, "the " + what + " " + shown + " is a folder");
      return false;
    }
    return true;
  }
  struct stat st {};
  if (::stat(out.c_str(), &st) != 0) {
    diag.error(where, "cannot open the " + what + " " + shown + " for reading: no such file");
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    diag.error(where, "cannot open the " + what + " " + shown + " for reading: " +
                          (S_ISDIR(st.st_mode)    ? "it is a folder, not a file"
                           : S_ISFIFO(st.st_mode) ? "it is a FIFO (named pipe), not a regular file"
                           : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)
                               ? "it is a device, not a regular file"
                               : "it is not a regular file"));
    return false;
  }
  return true;
}

void appendFileDiagnostics(Diagnostics& to, const Diagnostics& from, const std::string& path,
                           const std::string& projectDir) {
  if (isInsideFolder(path, projectDir)) {
    to.append(from);
    return;
  }
  for (const auto& d : from.all()) {
    Diagnostic r = d;
    r.message =
        "the file is outside the project folder: its contents are not shown in messages (a problem was found here)";
    to.add(std::move(r));
  }
}

}  // namespace maxq
