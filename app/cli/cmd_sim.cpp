// maxq-cli sim FILE.Qdr --system TITLE --u INPUT.csv --csv OUT.csv [--method foh|cvode]
//                       [--rtol R] [--atol A]
//
// Simulates one linear system of the systems file from rest with a piecewise-linear input table
// (header row, then t,u1..um) and writes a header row and t,y1..yp at the input's time points
// with 17 significant digits. Exit 0 ok, 1 input errors, 2 usage errors.
#include <fstream>
#include <iostream>

#include "cli_project_folder.hpp"
#include "analysis_verbs.hpp"
#include "cli_files_util.hpp"
#include "commands.hpp"
#include "common/diagnostics.hpp"
#include "io/qdr_file.hpp"
#include "sim/input_table.hpp"
#include "sim/linear_sim.hpp"

namespace maxq::cli {

namespace {
const char* kSimUsage =
    "usage: maxq-cli sim FILE.Qdr --system TITLE --u INPUT.csv --csv OUT.csv [--method foh|cvode] "
    "[--rtol R] [--atol A]\n";
}  // namespace

using namespace analysis_verbs;

int cmdSim(const Args& args, std::ostream& out, std::ostream& err) {
  ArgParser ap(args);
  const std::string title = ap.value("system");
  const std::string inputPath = ap.value("u");
  const std::string csvPath = ap.value("csv");
  const std::string method = ap.value("method", "foh");
  const std::string rtol = ap.value("rtol"), atol = ap.value("atol");
  const auto pos = ap.positional();
  const auto unknown = ap.unused();
  if (!unknown.empty()) {
    err << "maxq-cli sim: unknown option '" << unknown[0] << "'\n" << kSimUsage;
    return 2;
  }
  if (pos.size() != 1 || title.empty() || inputPath.empty() || csvPath.empty()) {
    err << "maxq-cli sim: need a systems file, --system, --u and --csv\n" << kSimUsage;
    return 2;
  }
  if (!mayWriteBeside(csvPath, err)) return 1;
  LinearSimOptions opt;
  if (method == "cvode") {
    opt.method = LinearSimOptions::Method::Cvode;
  } else if (method != "foh") {
    err << "maxq-cli sim: --method must be 'foh' or 'cvode', not '" << method << "'\n";
    return 2;
  }
  std::string why;
  if (!rtol.empty() && !parseDouble(rtol, opt.integrator.relTol, &why)) {
    err << "maxq-cli sim: --rtol: " << why << "\n" << kSimUsage;
    return 2;
  }
  if (!atol.empty() && !parseDouble(atol, opt.integrator.absTol, &why)) {
    err << "maxq-cli sim: --atol: " << why << "\n" << kSimUsage;
    return 2;
  }
  // The integrator's rules (core/sim/integrator_options.hpp), as usage errors naming the flag.
  if (!(opt.integrator.relTol > 0 && opt.integrator.relTol < 1)) {
    err << "maxq-cli sim: --rtol " << rtol << " must be > 0 and < 1\n" << kSimUsage;
    return 2;
  }
  if (!(opt.integrator.absTol > 0)) {
    err << "maxq-cli sim: --atol " << atol << " must be > 0\n" << kSimUsage;
    return 2;
  }
  if (refuseOutput("sim", "csv", csvPath, {pos[0], inputPath}, err)) return 2;

  StateSpace system;
  if (!loadSystem("sim", pos[0], title, system, err)) return 1;
  Diagnostics diag;
  const InputTable table = readInputTableCsv(inputPath, diag);
  if (diag.hasErrors()) {
    diag.print(err);
    return 1;
  }
  if (table.ninputs() != system.ninputs()) {
    err << inputPath << ":1: error: the table has " << table.ninputs() << " input column"
        << (table.ninputs() == 1 ? "" : "s") << " but system '" << title << "' has "
        << system.ninputs() << " input" << (system.ninputs() == 1 ? "" : "s") << "\n";
    return 1;
  }
  LinearSimResult r;
  try {
    r = simulateLinear(system, table.t, table.u, opt);
  } catch (const MaxqError& e) {
    if (e.where().known())
      err << e.what() << '\n';
    else
      err << pos[0] << ": error: " << e.message() << '\n';  // the systems file the system came from
    return 1;
  }
  std::vector<std::string> header{"t"};
  for (const auto& o : system.outputs) header.push_back(o.label());
  const std::string text = formatCsv(header, r.t, r.y);
  if (!writeFileAtomically(csvPath, text, diag, FileDurability::Regenerable)) {
    diag.print(err);
    return 1;
  }
  out << "sim: '" << title << "' (" << system.nstates() << " states, " << system.ninputs()
      << " inputs, " << system.noutputs() << " outputs), " << table.npoints() << " points, "
      << (opt.method == LinearSimOptions::Method::Cvode ? "CVODE" : "exact FOH") << " -> "
      << csvPath << '\n';
  return 0;
}

}  // namespace maxq::cli
