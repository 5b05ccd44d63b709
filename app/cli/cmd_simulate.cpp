// maxq-cli simulate FILE.Inp --dataset TITLE --csv PATH [--qdr FILE.Qdr] [--allow-outside-project]
//
// Runs one SIMULATION dataset of the input file against the systems file (default: FILE.Qdr
// next to the input) and writes the recorded signals as CSV; prints the phase switches and the
// limit report. Exit 0 ok, 1 input errors, 2 usage errors.
#include <filesystem>

#include "cli_project_folder.hpp"
#include "cli_files_util.hpp"
#include "commands.hpp"
#include "io/inp_file.hpp"
#include "io/qdr_file.hpp"
#include "project/batch.hpp"
#include "project/sim_processor.hpp"

namespace maxq::cli {

int cmdSimulate(const Args& args, std::ostream& out, std::ostream& err) {
  const char* usage =
      "usage: maxq-cli simulate FILE.Inp --dataset TITLE --csv PATH [--qdr FILE.Qdr] [--allow-outside-project]\n";
  ArgParser ap(args);
  const bool allowOutside = ap.flag("allow-outside-project");
  const std::string title = ap.value("dataset"), csv = ap.value("csv");
  std::string qdrPath = ap.value("qdr");
  const auto pos = ap.positional();
  if (!ap.unused().empty()) {
    err << "maxq-cli simulate: unknown option '" << ap.unused()[0] << "'\n" << usage;
    return 2;
  }
  if (pos.size() != 1 || title.empty() || csv.empty()) {
    err << "maxq-cli simulate: need an input file, --dataset and --csv\n" << usage;
    return 2;
  }
  namespace fs = std::filesystem;
  // The dataset's Output File goes beside the input file, the table to --csv.
  if (!mayWriteBeside(pos[0], err) || !mayWriteBeside(csv, err)) return 1;
  if (qdrPath.empty()) qdrPath = defaultQdrPath(pos[0]);
  if (refuseOutput("simulate", "csv", csv, {pos[0], qdrPath}, err)) return 2;
  Diagnostics diag;
  const InpFile inp = readInpFile(pos[0], diag);
  if (diag.hasErrors()) {
    diag.print(err);
    return 1;
  }
  const Dataset* ds = inp.find(kSimulationKeyword, title);
  if (!ds) {
    err << pos[0] << ": error: no SIMULATION dataset titled '" << title << "'";
    const auto all = inp.ofKeyword(kSimulationKeyword);
    if (!all.empty()) {
      err << "; the file has:";
      for (const auto* d : all) err << "\n  " << d->title;
    }
    err << '\n';
    return 1;
  }
  if (!fs::exists(qdrPath)) {
    err << qdrPath << ": error: systems file not found\n";
    return 1;
  }
  const QdrFile qdr = QdrFile::load(qdrPath, diag);
  if (diag.hasErrors()) {
    diag.print(err);
    return 1;
  }
  PathPolicy policy;
  policy.projectDir = fs::path(pos[0]).parent_path().string();
  policy.allowOutsideProject = allowOutside;
  policy.protectedFiles = {pos[0], qdrPath};
  const bool ok = runSimulation(*ds, qdr, policy, csv, diag, &out);
  diag.print(err);
  return ok ? 0 : 1;
}

}  // namespace maxq::cli
