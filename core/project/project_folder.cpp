#include "project/project_folder.hpp"

#include <unistd.h>

#include <algorithm>
#include <random>
#include <system_error>

#include "common/text.hpp"

namespace maxq {

namespace fs = std::filesystem;

namespace {

// True when `p` is `root` or inside it (both made canonical where they exist).
bool isInside(const fs::path& p, const fs::path& root) {
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(p, ec);
  if (ec) return false;
  const fs::path b = fs::weakly_canonical(root, ec);
  if (ec) return false;
  auto ai = a.begin();
  for (auto bi = b.begin(); bi != b.end(); ++bi, ++ai) {
    if (bi->empty()) continue;  // trailing separator
    if (ai == a.end() || *ai != *bi) return false;
  }
  return true;
}

}  // namespace

fs::path installedExamplesDir(const fs::path& exeDir) {
  if (exeDir.empty()) return {};
  const fs::path dir = exeDir / ".." / "share" / "maxq" / "examples";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return {};
  return fs::weakly_canonical(dir, ec);
}

fs::path bundledExamplesDir(const fs::path& exeDir, const fs::path& sourceTreeDir) {
  fs::path installed = installedExamplesDir(exeDir);
  return installed.empty() ? sourceTreeDir : installed;
}

fs::path currentExecutableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return exe.parent_path();
}

std::string projectWriteRefusal(const fs::path& dir, const fs::path& exeDir) {
  std::error_code ec;
  const fs::path d = dir.empty() ? fs::path(".") : dir;
  const fs::path installed = installedExamplesDir(exeDir);
  if (!installed.empty() && isInside(d, installed))
    return d.string() +
           ": error: this is the installed example folder, which is read-only; nothing was written. "
           "Copy the example first with 'maxq-cli example DIR' and run in DIR/" +
           std::string(kBundledExampleName) +
           " (the workbench maxq makes the same copy in Documents/MaxQ on first start)";
  if (!fs::is_directory(d, ec)) return {};
  const fs::perms p = fs::status(d, ec).permissions();
  const bool anyWriteBit =
      (p & (fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write)) !=
      fs::perms::none;
  if (ec || !anyWriteBit || ::access(d.c_str(), W_OK) != 0)
    return d.string() +
           ": error: the folder is read-only; nothing was written. Copy the project to a folder of yours first "
           "(the bundled example: 'maxq-cli example DIR')";
  return {};
}

bool isBundledExampleFile(const fs::path& rel) {
  if (rel.has_parent_path()) return false;
  const std::string ext = rel.extension().string();
  return ext == ".Inp" || ext == ".Mod" || rel == "README.md";
}

bool copyProjectFolder(const fs::path& from, const fs::path& to, Diagnostics& diag,
                       bool onlyExampleFiles) {
  std::error_code ec;
  if (!fs::is_directory(from, ec)) {
    diag.error({from.string(), 0}, "no such project folder to copy");
    return false;
  }
  if (fs::exists(to, ec)) {
    diag.error({to.string(), 0}, "already exists; nothing copied");
    return false;
  }
  const fs::path parent = to.parent_path().empty() ? fs::path(".") : to.parent_path();
  fs::create_directories(parent, ec);
  if (ec) {
    diag.error({parent.string(), 0}, "cannot create the folder: " + ec.message());
    return false;
  }
  std::random_device rd;
  const fs::path scratch =
      parent / ("." + to.filename().string() + ".partial-" + std::to_string(rd() % 1000000));
  auto fail = [&](const fs::path& what, const std::string& why) {
    diag.error({what.string(), 0}, why);
    std::error_code ignored;
    fs::remove_all(scratch, ignored);
    return false;
  };
  fs::create_directory(scratch, ec);
  if (ec) return fail(scratch, "cannot create the folder: " + ec.message());
  for (auto it = fs::recursive_directory_iterator(from, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const fs::path rel = fs::relative(it->path(), from, ec);
    if (ec) return fail(it->path(), "cannot copy: " + ec.message());
    const fs::path dst = scratch / rel;
    if (onlyExampleFiles && !isBundledExampleFile(rel)) {
      if (it->is_directory(ec)) it.disable_recursion_pending();
      continue;
    }
    if (it->is_directory(ec)) {
      fs::create_directory(dst, ec);
    } else if (it->is_regular_file(ec)) {
      fs::copy_file(it->path(), dst, ec);
    } else {
      continue;  // links and special files are not part of a project
    }
    if (ec) return fail(it->path(), "cannot copy: " + ec.message());
    fs::permissions(dst, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::add, ec);
    if (ec) return fail(dst, "cannot make the copy writable: " + ec.message());
  }
  if (ec) return fail(from, "cannot read the folder: " + ec.message());
  fs::rename(scratch, to, ec);
  if (ec) return fail(to, "cannot create the copy: " + ec.message());
  return true;
}

std::vector<std::filesystem::path> projectInputFiles(const std::filesystem::path& dir,
                                                     size_t limit) {
  std::vector<std::filesystem::path> paths;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end;
       !ec && it != end && paths.size() < limit; it.increment(ec))
    if (it->is_regular_file(ec) && endsWithIgnoreCase(it->path().filename().string(), ".inp"))
      paths.push_back(it->path());
  std::sort(paths.begin(), paths.end());
  return paths;
}

}  // namespace maxq
