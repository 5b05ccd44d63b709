#include "commands.hpp"

#include <exception>
#include <new>

#include "common/diagnostics.hpp"
#include "common/version.hpp"

namespace maxq::cli {

// Verb implementations (cmd_*.cpp). Add a declaration and a table row per verb.
int cmdVersion(const Args&, std::ostream& out, std::ostream&);
int cmdBatch(const Args&, std::ostream& out, std::ostream& err);
int cmdList(const Args&, std::ostream& out, std::ostream& err);
int cmdShow(const Args&, std::ostream& out, std::ostream& err);
int cmdExport(const Args&, std::ostream& out, std::ostream& err);
int cmdImport(const Args&, std::ostream& out, std::ostream& err);
int cmdSim(const Args&, std::ostream& out, std::ostream& err);
int cmdSimulate(const Args&, std::ostream& out, std::ostream& err);
int cmdFreq(const Args&, std::ostream& out, std::ostream& err);
int cmdMargins(const Args&, std::ostream& out, std::ostream& err);
int cmdSigma(const Args&, std::ostream& out, std::ostream& err);
int cmdAnalyze(const Args&, std::ostream& out, std::ostream& err);
int cmdPlot(const Args&, std::ostream& out, std::ostream& err);
int cmdExample(const Args&, std::ostream& out, std::ostream& err);
int cmdTrim(const Args&, std::ostream& out, std::ostream& err);
int cmdSweep(const Args&, std::ostream& out, std::ostream& err);
int cmdMerge(const Args&, std::ostream& out, std::ostream& err);
int cmdModes(const Args&, std::ostream& out, std::ostream& err);

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"version", "print the MaxQ version", cmdVersion},
      {"batch", "run the batch dataset (or --dataset TITLE ...) of an .Inp into its .Qdr",
       cmdBatch},
      {"list", "list the datasets of an .Inp or the systems and matrices of a .Qdr", cmdList},
      {"show", "show one system or matrix of a .Qdr (--json for JSON)", cmdShow},
      {"export", "export a system or matrix of a .Qdr to Matlab (m-file, ASCII, MAT v5)",
       cmdExport},
      {"import", "import a system (ASCII matrices or m-file) or a matrix into a .Qdr", cmdImport},
      {"sim", "simulate one linear system of a .Qdr from rest with a CSV input table", cmdSim},
      {"simulate", "run a SIMULATION dataset (phases, limits, inputs) and write its CSV",
       cmdSimulate},
      {"freq", "frequency response of one channel of a .Qdr system to CSV", cmdFreq},
      {"margins", "gain/phase/delay margins of one channel as a negative-feedback loop",
       cmdMargins},
      {"sigma", "singular values of a .Qdr system over frequency to CSV", cmdSigma},
      {"analyze", "Frequency Control Analysis of a project folder: report.json/.md, CSVs, plots",
       cmdAnalyze},
      {"trim",
       "trim and static performance (control authority) of a TRIM dataset (--json for JSON)",
       cmdTrim},
      {"plot",
       "render a Nichols, Bode or sigma plot of a .Qdr system, or simulation time histories (--kind time), offscreen (PNG/PDF/SVG/CSV)",
       cmdPlot},
      {"example", "copy the bundled example project into DIR/multi-engine-rlb, to run it there",
       cmdExample},
      {"sweep",
       "run an ENGINE FAILURE SWEEP or DISPERSION ANALYSIS dataset (--out DIR, --shard K/N, --threads N; resumable)",
       cmdSweep},
      {"merge", "merge sweep shard folders of one campaign into one report (--out DIR)", cmdMerge},
      {"modes",
       "Flex Mode Selection: rank a flexible vehicle's bending modes (--select, --save, --json)",
       cmdModes},
  };
  return table;
}

int cmdVersion(const Args&, std::ostream& out, std::ostream&) {
  out << "maxq-cli " << kVersion << '\n';
  return 0;
}

static void printUsage(std::ostream& os) {
  os << "usage: maxq-cli VERB [options]\n\nverbs:\n";
  for (const auto& c : commands()) os << "  " << c.name << "  " << c.synopsis << '\n';
  os << "\nmaxq-cli --version prints the version.\n"
        "See docs/cli.md (installed: share/doc/maxq/cli.md). Exit status: 0 ok, 1 input errors, 2 usage errors.\n";
}

// The command line's wording of the core's options (Diagnostic::option): the core speaks of
// options, the command line names its flags.
static std::string cliOptionHint(const std::string& option) {
  if (option == "overwrite") return "use --overwrite to replace it";
  if (option == "allowOutsideProject") return "allow it with --allow-outside-project";
  if (option == "datasets") return "give them with --dataset TITLE";
  if (option == "csvPath") return "give one, or --csv PATH";
  return {};
}

int runCli(const Args& argv, std::ostream& out, std::ostream& err) {
  setOptionHints(&cliOptionHint);
  if (argv.empty() || argv[0] == "--help" || argv[0] == "-h" || argv[0] == "help") {
    printUsage(argv.empty() ? err : out);
    return argv.empty() ? 2 : 0;
  }
  if (argv[0] == "--version") return cmdVersion(Args(argv.begin() + 1, argv.end()), out, err);
  for (const auto& c : commands()) {
    if (argv[0] == c.name) {
      try {
        return c.run(Args(argv.begin() + 1, argv.end()), out, err);
      } catch (const std::bad_alloc&) {
        err << "maxq-cli " << c.name
            << ": error: out of memory: a size in the input is too large for this "
            << "machine (see docs/limits.md)\n";
        return 1;
      } catch (const std::exception& e) {
        err << e.what() << '\n';
        return 1;
      }
    }
  }
  err << "maxq-cli: unknown verb '" << argv[0] << "'\n";
  printUsage(err);
  return 2;
}

}  // namespace maxq::cli
