// CONVERT TO MATLAB FORMAT: export systems and matrices of the systems file to Matlab files.
//
//   CONVERT TO MATLAB FORMAT ......
//   Matlab files for the nominal vehicle
//   System Title : Shuttle with RLB, Max-Q       (or "Matrix Name : Kmix")
//   File Name    : vehicle.m                     (relative to the .Inp folder)
//   Format       : m-file                        (m-file / ascii / mat5; default from the extension:
//                                                 ".m" -> m-file, otherwise ascii)
//   Matrix Name  : Kmix
//   File Name    : ThVC.mat
//   ------------------------------------------------------------
//
// Each "System"/"Matrix" line starts one export; "File" (required) and "Format" (optional)
// follow it. A system in ascii format writes four files <stem>_A<ext> .. <stem>_D<ext>; in mat5
// format one file with variables A, B, C, D. A matrix in mat5 format is stored under the file's
// base name (so `load ThVC.mat` gives ThVC, as with ascii) when that is an identifier, else
// under the matrix name.
#include <filesystem>

#include "common/text.hpp"
#include "io/matlab.hpp"
#include "project/run_context.hpp"

namespace fs = std::filesystem;

namespace maxq {

namespace {

struct ExportItem {
  bool system = true;
  std::string name;
  SourceLocation where;
  std::string file;
  SourceLocation fileWhere;
  std::string format;  // "" = from the extension
};

// Resolves every file the export writes through the project's output policy, then calls the
// one export path (exportToMatlab).
bool exportItem(const ExportItem& it, RunContext& ctx) {
  MatlabExportSpec spec;
  spec.item = it.system ? MatlabExportSpec::Item::System : MatlabExportSpec::Item::Matrix;
  spec.name = it.name;
  spec.format = it.format == "m-file"  ? MatlabExportSpec::Format::MFile
                : it.format == "mat5"  ? MatlabExportSpec::Format::Mat5
                : it.format == "ascii" ? MatlabExportSpec::Format::Ascii
                                       : formatFromExtension(it.file);
  spec.source = fs::path(ctx.qdrPath).filename().string();
  // Every file it writes, as the dataset names it (relative to the .Inp folder), passes the
  // project's output policy first.
  MatlabExportSpec named = spec;
  named.path = it.file;
  for (const std::string& f : matlabExportFiles(named)) {
    std::string resolved;
    if (!ctx.resolveOutput(f, it.fileWhere, resolved, "output file")) return false;
  }
  if (!ctx.resolveOutput(it.file, it.fileWhere, spec.path, "output file")) return false;
  spec.nameWhere = it.where;
  spec.pathWhere = it.fileWhere;
  const bool ok = exportToMatlab(*ctx.qdr, spec, *ctx.diag);
  if (ok)
    ctx.logLine(std::string("  ") + (it.system ? "system '" : "matrix '") + it.name +
                "' exported to " + it.file + " (" + formatName(spec.format) + ")");
  return ok;
}

}  // namespace

bool processConvertDataset(const Dataset& dataset, RunContext& ctx) {
  Diagnostics& diag = *ctx.diag;
  DatasetReader rd(dataset, diag);
  std::vector<ExportItem> items;
  bool ok = true;
  if (rd.atEnd()) {
    rd.next("'System Title : <title>' or 'Matrix Name : <name>'");
    return false;
  }
  while (!rd.atEnd()) {
    const InpLine* l = rd.next("a conversion line");
    const std::string label = lowerCopy(l->label);
    const std::string what =
        "'System Title : <title>', 'Matrix Name : <name>', 'File Name : <path>' or "
        "'Format : m-file / ascii / mat5'";
    if (!l->hasColon) {
      diag.error(rd.at(*l), "missing ':' in '" + trimCopy(l->text) + "': expected " + what);
      ok = false;
      continue;
    }
    if (label.find("format") != std::string::npos) {
      std::string f;
      if (items.empty()) {
        diag.error(rd.at(*l), "'Format' before any 'System Title' or 'Matrix Name' line");
        ok = false;
      } else if (rd.word(*l, 0, {"m-file", "ascii", "mat5"}, f, "the Matlab file format")) {
        if (l->values.size() != 1) {
          diag.error(rd.at(*l), "expected 1 value (the Matlab file format) after ':', found " +
                                    std::to_string(l->values.size()));
          ok = false;
        }
        items.back().format = f;
      } else {
        ok = false;
      }
    } else if (label.find("file") != std::string::npos) {
      std::string f;
      if (items.empty()) {
        diag.error(rd.at(*l), "'File Name' before any 'System Title' or 'Matrix Name' line");
        ok = false;
      } else if (!items.back().file.empty()) {
        diag.error(rd.at(*l), "a second 'File Name' for " +
                                  std::string(items.back().system ? "system '" : "matrix '") +
                                  items.back().name + "' (first at line " +
                                  std::to_string(items.back().fileWhere.line) + ")");
        ok = false;
      } else if (rd.text(*l, f, "the Matlab file name")) {
        items.back().file = f;
        items.back().fileWhere = rd.at(*l);
      } else {
        ok = false;
      }
    } else if (label.rfind("system", 0) == 0 || label.rfind("matrix", 0) == 0) {
      ExportItem it;
      it.system = label.rfind("system", 0) == 0;
      it.where = rd.at(*l);
      if (rd.text(*l, it.name, it.system ? "the system title" : "the matrix name"))
        items.push_back(it);
      else
        ok = false;
    } else {
      diag.error(rd.at(*l), "unexpected line '" + l->label + " : ...': expected " + what);
      ok = false;
    }
  }
  for (const auto& it : items) {
    if (it.file.empty()) {
      diag.error(it.where, "expected a 'File Name : <path>' line after '" +
                               std::string(it.system ? "System" : "Matrix") + " : " + it.name +
                               "'");
      ok = false;
    } else if (it.format == "m-file") {
      std::string fn;  // check the file name before touching anything
      if (!mFileFunctionName(it.file, fn, diag, it.fileWhere)) ok = false;
    }
  }
  if (!ok) return false;
  for (const auto& it : items)
    if (!exportItem(it, ctx)) return false;
  return true;
}

// IMPORT FROM MATLAB FORMAT: bring a system (m-file or four ASCII matrix files) or a matrix
// (ASCII file) into the systems file.
//
//   IMPORT FROM MATLAB FORMAT ......
//   Plant from Matlab
//   System Title   : Plant                 (or "Matrix Name : Kmix" with "Matrix File : kmix.txt")
//   M-File         : plant.m               (or the four lines "A Matrix File : a.txt" .. "D ...")
//   ------------------------------------------------------------
bool processImportDataset(const Dataset& dataset, RunContext& ctx) {
  Diagnostics& diag = *ctx.diag;
  DatasetReader rd(dataset, diag);
  std::string systemTitle, matrixName, mfile, matrixFile;
  std::string abcd[4];
  SourceLocation mfileAt, matrixFileAt, abcdAt[4];
  SourceLocation titleAt = dataset.where;
  bool ok = true;
  if (rd.atEnd()) {
    rd.next("'System Title : <title>' or 'Matrix Name : <name>'");
    return false;
  }
  while (!rd.atEnd()) {
    const InpLine* l = rd.next("an import line");
    const std::string label = lowerCopy(l->label);
    std::string v;
    if (!rd.text(*l, v, "'" + l->label + " : value'")) {
      ok = false;
      continue;
    }
    if (label.rfind("system", 0) == 0) {
      systemTitle = v;
      titleAt = rd.at(*l);
    } else if (label.rfind("matrix name", 0) == 0) {
      matrixName = v;
      titleAt = rd.at(*l);
    } else if (label.rfind("m-file", 0) == 0) {
      mfile = v;
      mfileAt = rd.at(*l);
    } else if (label.rfind("matrix file", 0) == 0) {
      matrixFile = v;
      matrixFileAt = rd.at(*l);
    } else if (label.size() > 2 && label[1] == ' ' && label.find("file") != std::string::npos &&
               label[0] >= 'a' && label[0] <= 'd') {
      abcd[label[0] - 'a'] = v;
      abcdAt[label[0] - 'a'] = rd.at(*l);
    } else {
      diag.error(rd.at(*l),
                 "unexpected line '" + l->label +
                     " : ...': expected 'System Title', 'Matrix Name', 'M-File', 'Matrix File' or "
                     "'A/B/C/D Matrix File'");
      ok = false;
    }
  }
  if (!ok) return false;
  if (!matrixName.empty()) {
    if (matrixFile.empty()) {
      diag.error(titleAt, "expected a 'Matrix File : <path>' line for matrix '" + matrixName + "'");
      return false;
    }
    std::string path;
    if (!ctx.resolveInput(matrixFile, matrixFileAt, path, "matrix file")) return false;
    Diagnostics fileDiag;
    auto m = readAsciiMatrixFile(path, fileDiag);
    ctx.reportFileDiagnostics(fileDiag, path);
    if (!m) return false;
    NamedMatrix nm;
    nm.name = matrixName;
    nm.description = "imported from " + matrixFile;
    nm.value = *m;
    return ctx.saveMatrix(std::move(nm), titleAt);
  }
  if (systemTitle.empty()) {
    diag.error(dataset.where, "expected a 'System Title : <title>' or 'Matrix Name : <name>' line");
    return false;
  }
  std::optional<StateSpace> s;
  Diagnostics fileDiag;
  if (!mfile.empty()) {
    std::string path;
    if (!ctx.resolveInput(mfile, mfileAt, path, "m-file")) return false;
    s = importSystemMFile(path, systemTitle, fileDiag);
    ctx.reportFileDiagnostics(fileDiag, path);
  } else if (!abcd[0].empty() && !abcd[1].empty() && !abcd[2].empty() && !abcd[3].empty()) {
    std::string paths[4];
    bool found = true;
    for (int k = 0; k < 4; ++k)
      found = ctx.resolveInput(abcd[k], abcdAt[k], paths[k],
                               std::string(1, static_cast<char>('A' + k)) + " matrix file") &&
              found;
    if (!found) return false;
    s = importSystemAscii(paths[0], paths[1], paths[2], paths[3], systemTitle, fileDiag);
    ctx.reportFileDiagnostics(fileDiag, paths[0]);
  } else {
    diag.error(
        titleAt,
        "expected an 'M-File : <path>' line or all four 'A/B/C/D Matrix File : <path>' lines for "
        "system '" +
            systemTitle + "'");
    return false;
  }
  if (!s) return false;
  return ctx.saveSystem(std::move(*s), titleAt);
}

}  // namespace maxq
