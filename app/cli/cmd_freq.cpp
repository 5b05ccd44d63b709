// maxq-cli freq FILE.Qdr --system TITLE --input I --output O [--wmin W --wmax W --points N]
//                        --csv PATH
//
// Frequency response of one channel (1-based input I, output O) of a system of the .Qdr file.
// Writes a header row, then w_rad_s,re,im,mag_db,phase_deg per frequency with 17 significant
// digits; phase_deg is the continuous Bode phase (core/analysis/bode.hpp). Default grid
// logspace(-4, 2.5, 25000). Exit 0 ok, 1 input errors, 2 usage errors.
//
// This file also holds the helpers shared by the analysis verbs (freq, margins, sigma, plot),
// declared in analysis_verbs.hpp.
#include <cmath>
#include <filesystem>
#include <limits>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "cli_project_folder.hpp"
#include "analysis/bode.hpp"
#include "analysis/frequency_grid.hpp"
#include "analysis_verbs.hpp"
#include "commands.hpp"
#include "cli_files_util.hpp"
#include "common/diagnostics.hpp"
#include "common/limits.hpp"
#include "common/option_check.hpp"
#include "common/parse_number.hpp"
#include "io/qdr_file.hpp"

namespace maxq::cli::analysis_verbs {

// Loads `path` and finds `title`; prints diagnostics to err and returns false on failure.
bool loadSystem(const std::string& verb, const std::string& path, const std::string& title,
                StateSpace& sys, std::ostream& err) {
  {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {  // (never opened here: it may be a FIFO)
      err << path << ": error: cannot open the systems file\n";
      return false;
    }
  }
  Diagnostics diag;
  const QdrFile qdr = QdrFile::load(path, diag);
  if (diag.hasErrors()) {
    diag.print(err);
    return false;
  }
  const StateSpace* s = qdr.findSystem(title);
  if (!s) {
    err << path << ": error: no system titled '" << title << "'";
    const auto titles = qdr.systemTitles();
    if (titles.empty())
      err << " (the file has no systems)";
    else {
      err << "; the file has:";
      for (const auto& t : titles) err << "\n  " << t;
    }
    err << '\n';
    (void)verb;
    return false;
  }
  sys = *s;
  return true;
}

bool parseDouble(const std::string& s, double& v, std::string* why) { return parseReal(s, v, why); }

bool parseInt(const std::string& s, int& v, std::string* why) {
  return parseInteger(s, std::numeric_limits<int>::min(), std::numeric_limits<int>::max(), v, why);
}

// 1-based index option `--name` in [1, count] -> 0-based `index`; `fallback` (1-based) when absent.
// Returns 0 ok, 1 out of range (input error), 2 malformed (usage error).
int parseIndex(ArgParser& ap, const std::string& verb, const std::string& name, int count,
               int fallback, const std::string& title, int& index, std::ostream& err) {
  const std::string v = ap.value(name);
  int i = fallback;
  std::string why;
  if (!v.empty() && !parseInt(v, i, &why)) {
    err << "maxq-cli " << verb << ": --" << name << ": " << why << "\n";
    return 2;
  }
  if (i < 1 || i > count) {
    err << "maxq-cli " << verb << ": --" << name << " " << i << " is out of range: system '"
        << title << "' has " << count << " " << name << (count == 1 ? "" : "s") << " (1-based)\n";
    return 1;
  }
  index = i - 1;
  return 0;
}

// --wmin --wmax --points -> grid (FrequencyGrid: its default, logspace(-4, 2.5, 25000), and its
// rules). Returns 0 or 2 (usage).
int parseGrid(ArgParser& ap, const std::string& verb, std::vector<double>& w, std::ostream& err,
              bool* given) {
  const std::string smin = ap.value("wmin"), smax = ap.value("wmax"), sn = ap.value("points");
  if (given) *given = !smin.empty() || !smax.empty() || !sn.empty();
  FrequencyGrid grid;
  long long n = grid.points;
  std::string why;
  if (!smin.empty() && !parseDouble(smin, grid.wmin, &why)) {
    err << "maxq-cli " << verb << ": --wmin: " << why << "\n";
    return 2;
  }
  if (!smax.empty() && !parseDouble(smax, grid.wmax, &why)) {
    err << "maxq-cli " << verb << ": --wmax: " << why << "\n";
    return 2;
  }
  // The same cap as the FREQUENCY CONTROL ANALYSIS dataset (docs/limits.md).
  if (!sn.empty() &&
      !parseInteger(sn, 2LL, static_cast<long long>(limits::kMaxFrequencyPoints), n, &why)) {
    err << "maxq-cli " << verb << ": --points: " << why << "\n";
    return 2;
  }
  grid.points = static_cast<int>(n);
  if (!validationProblem(grid).empty()) {
    err << "maxq-cli " << verb << ": need 0 < --wmin < --wmax and --points >= 2 (got " << grid.wmin
        << ", " << grid.wmax << ", " << n << ")\n";
    return 2;
  }
  w = grid.frequencies();
  return 0;
}

std::string g17(double v) {
  std::ostringstream os;
  os << std::setprecision(17) << v;
  return os.str();
}

}  // namespace maxq::cli::analysis_verbs

namespace maxq::cli {

using namespace analysis_verbs;

namespace {
const char* kFreqUsage =
    "usage: maxq-cli freq FILE.Qdr --system TITLE --input I --output O [--wmin W --wmax W --points N] "
    "--csv PATH\n";
}

int cmdFreq(const Args& args, std::ostream& out, std::ostream& err) {
  ArgParser ap(args);
  const std::string title = ap.value("system"), csvPath = ap.value("csv");
  const bool haveIn = ap.has("input"), haveOut = ap.has("output");
  std::vector<double> w;
  if (int rc = parseGrid(ap, "freq", w, err)) {
    err << kFreqUsage;
    return rc;
  }
  // indices are checked once the system is known; consume them before reading positionals
  const std::string inText = ap.value("input"), outText = ap.value("output");
  const auto pos = ap.positional();
  const auto unknown = ap.unused();
  if (!unknown.empty()) {
    err << "maxq-cli freq: unknown option '" << unknown[0] << "'\n" << kFreqUsage;
    return 2;
  }
  if (pos.size() != 1 || title.empty() || csvPath.empty() || !haveIn || !haveOut) {
    err << "maxq-cli freq: need a systems file, --system, --input, --output and --csv\n"
        << kFreqUsage;
    return 2;
  }
  if (!mayWriteBeside(csvPath, err)) return 1;
  if (refuseOutput("freq", "csv", csvPath, {pos[0]}, err)) return 2;
  StateSpace sys;
  if (!loadSystem("freq", pos[0], title, sys, err)) return 1;
  ArgParser ip({"--input", inText, "--output", outText});
  int in = 0, o = 0;
  if (int rc = parseIndex(ip, "freq", "input", sys.ninputs(), 1, title, in, err)) return rc;
  if (int rc = parseIndex(ip, "freq", "output", sys.noutputs(), 1, title, o, err)) return rc;
  BodeData b;
  try {
    b = bode(sys, o, in, w);
  } catch (const MaxqError& e) {
    err << e.what() << '\n';
    return 1;
  }
  std::ostringstream csv;
  csv << "w_rad_s,re,im,mag_db,phase_deg\n";
  for (size_t k = 0; k < b.w.size(); ++k)
    csv << g17(b.w[k]) << ',' << g17(b.response[k].real()) << ',' << g17(b.response[k].imag())
        << ',' << g17(b.magDb[k]) << ',' << g17(b.phaseDeg[k]) << '\n';
  Diagnostics diag;
  if (!writeFileAtomically(csvPath, csv.str(), diag, FileDurability::Regenerable)) {
    diag.print(err);
    return 1;
  }
  out << "freq: '" << title << "' input " << in + 1 << " (" << sys.inputs[in].label()
      << ") -> output " << o + 1 << " (" << sys.outputs[o].label() << "), " << b.w.size()
      << " frequencies " << b.w.front() << ".." << b.w.back() << " rad/s -> " << csvPath << '\n';
  return 0;
}

}  // namespace maxq::cli
