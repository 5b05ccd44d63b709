// maxq-cli trim FILE.Inp --dataset TITLE [--json] [--csv PATH]
// Runs one TRIM / STATIC PERFORMANCE ANALYSIS dataset (core/project/trim_processor.hpp) and prints
// the trim, its residual, the binding limits and the control authority; --json prints the fields
// documented in docs/cli.md; --csv writes the trajectory table (or the single point).
#include <iostream>

#include "cli_files_util.hpp"
#include "io/inp_file.hpp"
#include "io/qdr_file.hpp"
#include "project/trim_processor.hpp"

namespace maxq::cli {

int cmdTrim(const Args& args, std::ostream& out, std::ostream& err) {
  ArgParser p(args);
  const std::string title = p.value("dataset");
  const bool json = p.flag("json");
  const std::string csv = p.value("csv");
  if (!checkUsage(p, 1, "trim", "FILE.Inp --dataset TITLE [--json] [--csv PATH]", err)) return 2;
  if (title.empty()) {
    err << "maxq-cli trim: --dataset TITLE (a TRIM / STATIC PERFORMANCE ANALYSIS dataset) is required\n"
        << "usage: maxq-cli trim FILE.Inp --dataset TITLE [--json] [--csv PATH]\n";
    return 2;
  }
  const std::string path = p.positional()[0];
  if (refuseOutput("trim", "csv", csv, {path}, err)) return 2;
  Diagnostics diag;
  InpFile inp = readInpFile(path, diag);
  if (diag.hasErrors()) {
    diag.print(err);
    return 1;
  }
  const Dataset* ds = inp.find(kTrimKeyword, title);
  if (!ds) {
    std::vector<std::string> names;
    for (const Dataset* d : inp.ofKeyword(kTrimKeyword)) names.push_back(d->title);
    err << path << ": error: no TRIM / STATIC PERFORMANCE ANALYSIS dataset titled '" << title
        << "' (" << namesOnOffer(names) << ")\n";
    return 1;
  }
  TrimRun run;
  const bool ok = runTrimDataset(*ds, inp, run, diag);
  diag.print(err);
  if (!ok) return 1;
  if (!csv.empty() &&
      !writeFileAtomically(csv, trimTrajectoryCsv(run), diag, FileDurability::Regenerable)) {
    diag.print(err);
    return 1;
  }
  if (json) {
    out << trimResultJson(run);
  } else {
    out << "Trim / Static Performance: " << ds->title << " (vehicle '" << run.vehicle.title
        << "')\n"
        << trimReportText(run.point);
    if (!run.trajectory.empty()) {
      int feasible = 0;
      for (const auto& t : run.trajectory) feasible += t.result.feasible ? 1 : 0;
      out << "  trajectory: " << run.trajectory.size() << " rows, " << feasible << " feasible"
          << (csv.empty() ? " (--csv PATH writes the table)" : ", table in " + csv) << "\n";
    }
  }
  return 0;
}

}  // namespace maxq::cli
