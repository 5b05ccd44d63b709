// maxq-cli example DIR: copies the bundled example project (installed under
// share/maxq/examples, or the source tree's data/examples) into DIR/multi-engine-rlb, the same
// copy the workbench makes in Documents/MaxQ on first start. An existing DIR/multi-engine-rlb is
// left alone (error, exit 1). Exit 0 ok, 1 input errors, 2 usage errors.
#include <filesystem>

#include "cli_files_util.hpp"
#include "cli_project_folder.hpp"

namespace maxq::cli {

int cmdExample(const Args& args, std::ostream& out, std::ostream& err) {
  ArgParser p(args);
  if (!checkUsage(p, 1, "example", "DIR", err)) return 2;
  const std::filesystem::path from = cliBundledExamplesDir() / kBundledExampleName;
  const std::filesystem::path to = std::filesystem::path(p.positional()[0]) / kBundledExampleName;
  if (!mayWriteFolder(p.positional()[0], err)) return 1;
  Diagnostics diag;
  const bool ok = copyProjectFolder(from, to, diag, /*onlyExampleFiles=*/true);
  diag.print(err);
  if (!ok) return 1;
  out << "Copied the example to " << to.string() << "; run it there:\n"
      << "  cd " << to.string() << "\n"
      << "  maxq-cli batch Multi-Eng-RLB.Inp --overwrite\n"
      << "  maxq-cli batch Eng-Out-RLB.Inp --overwrite\n"
      << "  maxq-cli analyze . --out analysis\n";
  return 0;
}

}  // namespace maxq::cli
