// maxq-cli batch FILE.Inp [--dataset TITLE]... [--overwrite] [--qdr PATH] [--keep-succeeded] [--quiet]
//                [--allow-outside-project]
#include <filesystem>
#include <iostream>

#include "cli_project_folder.hpp"
#include "cli_files_util.hpp"
#include "project/batch.hpp"

namespace maxq::cli {

int cmdBatch(const Args& args, std::ostream& out, std::ostream& err) {
  ArgParser p(args);
  BatchOptions opt;
  opt.datasets = p.values("dataset");
  opt.overwrite = p.flag("overwrite");
  opt.qdrPath = p.value("qdr");
  opt.batchTitle = p.value("batch");
  if (p.flag("keep-succeeded")) opt.savePolicy = SavePolicy::KeepSucceeded;
  opt.allowOutsideProject = p.flag("allow-outside-project");
  const bool quiet = p.flag("quiet");
  if (!checkUsage(
          p, 1, "batch",
          "FILE.Inp [--dataset TITLE]... [--batch TITLE] [--overwrite] [--qdr PATH] [--keep-succeeded] [--quiet] "
          "[--allow-outside-project]",
          err))
    return 2;
  std::error_code ec;
  if (!opt.qdrPath.empty() && std::filesystem::is_directory(opt.qdrPath, ec)) {
    err << "maxq-cli batch: --qdr " << quoteForMessage(opt.qdrPath, 200)
        << " is a folder; give the name of the systems file (.Qdr)\n";
    return 2;
  }
  if (!opt.qdrPath.empty() && sameFile(opt.qdrPath, p.positional()[0])) {
    err << "maxq-cli batch: --qdr " << quoteForMessage(opt.qdrPath, 200)
        << " is the input file being run\n";
    return 2;
  }
  Diagnostics check;
  if (!opt.validate(check)) {
    check.print(err);
    return 2;
  }
  // The run writes the systems file and its exports beside the input file.
  if (!mayWriteBeside(p.positional()[0], err) || !mayWriteBeside(opt.qdrPath, err)) return 1;
  if (!quiet) opt.log = &out;
  BatchResult r = runBatch(p.positional()[0], opt);
  r.diagnostics.print(err);
  if (!r.ok) {
    err << "batch failed; "
        << (r.saved ? r.qdrPath + " keeps the steps that succeeded"
                    : r.qdrPath + " was not changed")
        << "\n";
    return 1;
  }
  return 0;
}

}  // namespace maxq::cli
