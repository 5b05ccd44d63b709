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
  const char* synopsis = "FILE.Qdr (--system TITLE | --matrix NAME) (--mfile PATH.m | --mat PATH [--mat5])";
  if (!checkUsage(p, 1, "export", synopsis, err)) return 2;
  if (hasSystem == hasMatrix || hasMFile == hasMat || (mat5 && !hasMat)) {
    err << "maxq-cli export: give one of --system/--matrix and one of --mfile/--mat (--mat5 only with --mat)\n"
        << "usage: maxq-cli export " << synopsis << "\n";
    return 2;
  }
  const std::string path = p.positional()[0];
  if (!mayWriteBeside(hasMFile ? mfile : mat, err)) return 1;
  if (refuseOutput("export", hasMFile ? "mfile" : "mat", hasMFile ? mfile : mat, {path}, err)) return 2;
  if (hasSystem && hasMat && !mat5) {
    const fs::path base(mat);
    for (const char* part : {"A", "B", "C", "D"})
      if (refuseOutput("export", "mat", (base.parent_path() / (base.stem().string() + "_" + part + base.extension().string())).string(),
                       {path}, err))
        return 2;
  }
  auto q = loadExistingQdr(path, err);
  if (!q) return 1;
  Diagnostics diag;
  bool ok = true;
  const std::string source = fs::path(path).filename().string();
  if (hasSystem) {
    const StateSpace* s = q->findSystem(system);
    if (!s) {
      err << path << ": error: no system titled '" << system << "' (" << listOf(q->systemTitles()) << ")\n";
      return 1;
    }
    if (hasMFile) {
      ok = exportSystemMFile(*s, mfile, diag, {}, source);
    } else if (mat5) {
      ok = exportMat5({{"A", s->A}, {"B", s->B}, {"C", s->C}, {"D", s->D}}, mat, diag);
    } else {
      fs::path base(mat);
      for (const char* part : {"A", "B", "C", "D"}) {
        const Eigen::MatrixXd& m = part[0] == 'A' ? s->A : part[0] == 'B' ? s->B : part[0] == 'C' ? s->C : s->D;
        fs::path f = base.parent_path() / (base.stem().string() + "_" + part + base.extension().string());
        ok = exportMatrixAscii(m, f.string(), diag) && ok;
      }
    }
  } else {
    const NamedMatrix* m = q->findMatrix(matrix);
    if (!m) {
      err << path << ": error: no matrix named '" << matrix << "' (" << listOf(q->matrixNames()) << ")\n";
      return 1;
    }
    if (hasMFile) {
      ok = exportMatrixMFile(*m, mfile, diag, {}, source);
    } else if (mat5) {
      std::string var = fs::path(mat).stem().string();
      if (!isMatlabIdentifier(var)) var = m->name;
      ok = exportMat5({{var, m->value}}, mat, diag);
    } else {
      ok = exportMatrixAscii(m->value, mat, diag);
    }
  }
  diag.print(err);
  if (!ok || diag.hasErrors()) return 1;
  out << "exported " << (hasSystem ? "system '" + system + "'" : "matrix '" + matrix + "'") << " to "
      << (hasMFile ? mfile : mat) << "\n";
  return 0;
}

}  // namespace maxq::cli
