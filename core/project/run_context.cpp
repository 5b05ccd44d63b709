#include "project/run_context.hpp"

#include <filesystem>

namespace maxq {

namespace {
bool checkSystem(StateSpace& system, const SourceLocation& where, Diagnostics& diag) {
  if (system.title.empty()) {
    diag.error(where, "cannot save a system without a title");
    return false;
  }
  try {
    system.validate();
  } catch (const MaxqError& e) {
    diag.error(where, e.message());
    return false;
  }
  return true;
}
}  // namespace

bool RunContext::saveSystem(StateSpace system, const SourceLocation& where) {
  if (!qdr || !diag) return false;
  if (!checkSystem(system, where, *diag)) return false;
  const std::string title = system.title;
  auto r = qdr->putSystem(system, overwrite);
  if (r == QdrFile::PutResult::Exists) {
    if (askOverwrite && askOverwrite("system", title)) {
      r = qdr->putSystem(std::move(system), true);
    } else {
      diag->error(where, "system '" + title + "' already exists in " + qdrPath, "overwrite");
      return false;
    }
  }
  logLine("  system '" + title + "' " +
          (r == QdrFile::PutResult::Replaced ? "replaced in " : "saved in ") + qdrPath);
  return true;
}

bool RunContext::saveMatrix(NamedMatrix matrix, const SourceLocation& where) {
  if (!qdr || !diag) return false;
  if (matrix.name.empty()) {
    diag->error(where, "cannot save a matrix without a name");
    return false;
  }
  if ((!matrix.rowNames.empty() &&
       static_cast<long>(matrix.rowNames.size()) != matrix.value.rows()) ||
      (!matrix.colNames.empty() &&
       static_cast<long>(matrix.colNames.size()) != matrix.value.cols())) {
    diag->error(where, "matrix '" + matrix.name + "' is " + std::to_string(matrix.value.rows()) +
                           "x" + std::to_string(matrix.value.cols()) + " but has " +
                           std::to_string(matrix.rowNames.size()) + " row names and " +
                           std::to_string(matrix.colNames.size()) + " column names");
    return false;
  }
  const std::string name = matrix.name;
  auto r = qdr->putMatrix(matrix, overwrite);
  if (r == QdrFile::PutResult::Exists) {
    if (askOverwrite && askOverwrite("matrix", name)) {
      r = qdr->putMatrix(std::move(matrix), true);
    } else {
      diag->error(where, "matrix '" + name + "' already exists in " + qdrPath, "overwrite");
      return false;
    }
  }
  logLine("  matrix '" + name + "' " +
          (r == QdrFile::PutResult::Replaced ? "replaced in " : "saved in ") + qdrPath);
  return true;
}

std::string RunContext::resolve(const std::string& path) const {
  std::filesystem::path p(path);
  if (p.is_absolute() || projectDir.empty()) return path;
  return (std::filesystem::path(projectDir) / p).string();
}

PathPolicy RunContext::pathPolicy() const {
  PathPolicy p;
  p.projectDir = projectDir;
  p.allowOutsideProject = allowOutsideProject;
  if (!inpPath.empty()) p.protectedFiles.push_back(inpPath);
  if (!qdrPath.empty()) p.protectedFiles.push_back(qdrPath);
  return p;
}

bool RunContext::resolveInput(const std::string& name, const SourceLocation& where,
                              std::string& out, const std::string& what) const {
  return resolveProjectPath(pathPolicy(), name, PathUse::Input, where, *diag, out, what);
}

bool RunContext::resolveOutput(const std::string& name, const SourceLocation& where,
                               std::string& out, const std::string& what) const {
  return resolveProjectPath(pathPolicy(), name, PathUse::Output, where, *diag, out, what);
}

void RunContext::reportFileDiagnostics(const Diagnostics& fileDiag,
                                       const std::string& resolvedPath) const {
  if (diag) appendFileDiagnostics(*diag, fileDiag, resolvedPath, projectDir);
}

void RunContext::logLine(const std::string& text) const {
  if (log) *log << text << '\n';
}

}  // namespace maxq
