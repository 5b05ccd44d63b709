// maxq-cli export FILE.Qdr --system TITLE --mfile PATH.m
//          export FILE.Qdr --system TITLE --mat PATH [--mat5]   (ascii: PATH_A.. PATH_D; mat5: A,B,C,D)
//          export FILE.Qdr --matrix NAME --mat PATH [--mat5]    (ascii by default)
//          export FILE.Qdr --matrix NAME --mfile PATH.m
#include <filesystem>

#include "cli_project_folder.hpp"
#include "cli_files_util.hpp"
#include "io/matlab.hpp"

namespace fs = std::filesystem;

namespace maxq::cli {

int cmdExport(const Args& args, std::ostream& out, std::ostream& err) {
  ArgParser p(args);
  const bool hasSystem = p.has("system"), hasMatrix = p.has("matrix");
  const bool hasMFile = p.has("mfile"), hasMat = p.has("mat");
  const std::string system = p.value("system"), matrix = p.value("matrix");
  const std::string mfile = p.value("mfile"), mat = p.value("mat");
  const bool mat5 = p.flag("mat5");
  const char* synopsis =
      "FILE.Qdr (--system TITLE | --matrix NAME) (--mfile PATH.m | --mat PATH [--mat5])";
  if (!checkUsage(p, 1, "export", synopsis, err)) return 2;
  if (hasSystem == hasMatrix || hasMFile == hasMat || (mat5 && !hasMat)) {
    err << "maxq-cli export: give one of --system/--matrix and one of --mfile/--mat (--mat5 only with --mat)\n"
        << "usage: maxq-cli export " << synopsis << "\n";
    return 2;
  }
  const std::string path = p.positional()[0];
  MatlabExportSpec spec;
  spec.item = hasSystem ? MatlabExportSpec::Item::System : MatlabExportSpec::Item::Matrix;
  spec.name = hasSystem ? system : matrix;
  spec.format = hasMFile ? MatlabExportSpec::Format::MFile
                : mat5   ? MatlabExportSpec::Format::Mat5
                         : MatlabExportSpec::Format::Ascii;
  spec.path = hasMFile ? mfile : mat;
  spec.source = fs::path(path).filename().string();
  spec.nameWhere = {path, 0};
  if (!mayWriteBeside(spec.path, err)) return 1;
  for (const std::string& f : matlabExportFiles(spec))
    if (refuseOutput("export", hasMFile ? "mfile" : "mat", f, {path}, err)) return 2;
  auto q = loadExistingQdr(path, err);
  if (!q) return 1;
  Diagnostics diag;
  const bool ok = exportToMatlab(*q, spec, diag);
  diag.print(err);
  if (!ok || diag.hasErrors()) return 1;
  out << "exported " << (hasSystem ? "system '" + system + "'" : "matrix '" + matrix + "'")
      << " to " << (hasMFile ? mfile : mat) << "\n";
  return 0;
}

}  // namespace maxq::cli
