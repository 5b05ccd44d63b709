// maxq-cli import FILE.Qdr --title TITLE --A a.txt --B b.txt --C c.txt --D d.txt [--overwrite]
//          import FILE.Qdr [--title TITLE] --mfile PATH.m [--overwrite]
//          import FILE.Qdr --matrix NAME --ascii K.txt [--overwrite]
// The systems file is created when missing; it is written atomically and only on success.
#include <filesystem>

#include "cli_project_folder.hpp"
#include "cli_files_util.hpp"
#include "io/matlab.hpp"

namespace maxq::cli {

int cmdImport(const Args& args, std::ostream& out, std::ostream& err) {
  ArgParser p(args);
  const bool overwrite = p.flag("overwrite");
  const bool hasTitle = p.has("title"), hasMFile = p.has("mfile"), hasMatrix = p.has("matrix");
  const std::string title = p.value("title"), mfile = p.value("mfile"), matrix = p.value("matrix");
  const std::string ascii = p.value("ascii");
  const std::string a = p.value("A"), b = p.value("B"), c = p.value("C"), d = p.value("D");
  const char* synopsis =
      "FILE.Qdr (--title TITLE --A a.txt --B b.txt --C c.txt --D d.txt | [--title TITLE] --mfile PATH.m | "
      "--matrix NAME --ascii K.txt) [--overwrite]";
  if (!checkUsage(p, 1, "import", synopsis, err)) return 2;
  const int abcd = !a.empty() + !b.empty() + !c.empty() + !d.empty();
  const int modes = (abcd > 0) + hasMFile + hasMatrix;
  if (modes != 1 || (abcd > 0 && (abcd != 4 || !hasTitle)) ||
      (hasMatrix && (ascii.empty() || hasTitle)) || (!hasMatrix && !ascii.empty())) {
    err << "maxq-cli import: give --title with all of --A --B --C --D, or --mfile, or --matrix with --ascii\n"
        << "usage: maxq-cli import " << synopsis << "\n";
    return 2;
  }
  const std::string path = p.positional()[0];
  if (!mayWriteBeside(path, err)) return 1;
  Diagnostics diag;
  QdrFile q = QdrFile::load(path, diag);
  if (diag.hasErrors()) {
    diag.print(err);
    err << path << ": error: the systems file has errors and was not changed\n";
    return 1;
  }
  std::string what;
  QdrFile::PutResult r;
  if (hasMatrix) {
    auto m = readAsciiMatrixFile(ascii, diag);
    if (!m) {
      diag.print(err);
      return 1;
    }
    r = q.putMatrix(
        {matrix, "imported from " + std::filesystem::path(ascii).filename().string(), *m, {}, {}},
        overwrite);
    what = "matrix '" + matrix + "'";
  } else {
    auto s = hasMFile ? importSystemMFile(mfile, title, diag)
                      : importSystemAscii(a, b, c, d, title, diag);
    if (!s) {
      diag.print(err);
      return 1;
    }
    what = "system '" + s->title + "'";
    r = q.putSystem(std::move(*s), overwrite);
  }
  if (r == QdrFile::PutResult::Exists) {
    err << path << ": error: " << what << " already exists; use --overwrite to replace it\n";
    return 1;
  }
  if (!q.save(path, diag)) {
    diag.print(err);
    return 1;
  }
  diag.print(err);
  out << (r == QdrFile::PutResult::Replaced ? "replaced " : "added ") << what << " in " << path
      << "\n";
  return 0;
}

}  // namespace maxq::cli
