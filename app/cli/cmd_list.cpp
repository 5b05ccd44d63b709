// maxq-cli list FILE   (.Inp: "KEYWORD<TAB>title" per dataset; .Qdr: "system<TAB>title" / "matrix<TAB>name")
#include <variant>

#include "cli_files_util.hpp"
#include "io/inp_file.hpp"

namespace maxq::cli {

int cmdList(const Args& args, std::ostream& out, std::ostream& err) {
  ArgParser p(args);
  if (!checkUsage(p, 1, "list", "FILE.Inp|FILE.Qdr", err)) return 2;
  const std::string path = p.positional()[0];
  if (hasExtension(path, ".Inp")) {
    Diagnostics diag;
    InpFile f = readInpFile(path, diag);
    for (const auto& d : f.datasets) out << d.keyword << '\t' << d.title << '\n';
    diag.print(err);
    return diag.hasErrors() ? 1 : 0;
  }
  if (hasExtension(path, ".Qdr")) {
    auto q = loadExistingQdr(path, err);
    if (!q) return 1;
    for (const auto& e : q->entries()) {
      if (const auto* s = std::get_if<StateSpace>(&e))
        out << "system\t" << s->title << '\n';
      else
        out << "matrix\t" << std::get<NamedMatrix>(e).name << '\n';
    }
    return 0;
  }
  err << "maxq-cli list: '" << path
      << "' is neither an input file (.Inp) nor a systems file (.Qdr)\n";
  return 2;
}

}  // namespace maxq::cli
