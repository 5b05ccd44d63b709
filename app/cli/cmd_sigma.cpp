// maxq-cli sigma FILE.Qdr --system TITLE [--inputs LIST --outputs LIST]
//                         [--wmin W --wmax W --points N] --csv PATH
//
// Singular values of G(jw) for the selected inputs and outputs (1-based, comma separated, e.g.
// "1,3"; default all). Writes a header row then w_rad_s,sv1,..,svq (absolute, descending,
// q = min(#outputs, #inputs)) with 17 significant digits; prints the grid peak. Default grid
// logspace(-4, 2.5, 25000).
#include <cmath>
#include <sstream>

#include "cli_project_folder.hpp"
#include "analysis/bode.hpp"
#include "analysis_verbs.hpp"
#include "cli_files_util.hpp"
#include "commands.hpp"
#include "common/diagnostics.hpp"
#include "io/qdr_file.hpp"

namespace maxq::cli {

using namespace analysis_verbs;

namespace {
const char* kSigmaUsage =
    "usage: maxq-cli sigma FILE.Qdr --system TITLE [--inputs LIST --outputs LIST] [--wmin W --wmax W "
    "--points N] --csv PATH\n";

// "1,3" -> {0, 2}; empty -> all. Returns 0 ok, 1 out of range, 2 malformed.
int parseList(const std::string& text, const std::string& what, int count, const std::string& title,
              std::vector<int>& idx, std::ostream& err) {
  idx.clear();
  if (text.empty()) {
    for (int i = 0; i < count; ++i) idx.push_back(i);
    return 0;
  }
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    int v = 0;
    std::string why;
    if (!parseInt(item, v, &why)) {
      err << "maxq-cli sigma: --" << what << " '" << text << "': " << why << "\n";
      return 2;
    }
    if (v < 1 || v > count) {
      err << "maxq-cli sigma: --" << what << " " << v << " is out of range: system '" << title
          << "' has " << count << " " << what << " (1-based)\n";
      return 1;
    }
    idx.push_back(v - 1);
  }
  return 0;
}
}  // namespace

int cmdSigma(const Args& args, std::ostream& out, std::ostream& err) {
  ArgParser ap(args);
  const std::string title = ap.value("system"), csvPath = ap.value("csv");
  const std::string inText = ap.value("inputs"), outText = ap.value("outputs");
  std::vector<double> w;
  if (int rc = parseGrid(ap, "sigma", w, err, nullptr)) {
    err << kSigmaUsage;
    return rc;
  }
  const auto pos = ap.positional();
  const auto unknown = ap.unused();
  if (!unknown.empty()) {
    err << "maxq-cli sigma: unknown option '" << unknown[0] << "'\n" << kSigmaUsage;
    return 2;
  }
  if (pos.size() != 1 || title.empty() || csvPath.empty()) {
    err << "maxq-cli sigma: need a systems file, --system and --csv\n" << kSigmaUsage;
    return 2;
  }
  if (!mayWriteBeside(csvPath, err)) return 1;
  if (refuseOutput("sigma", "csv", csvPath, {pos[0]}, err)) return 2;
  StateSpace sys;
  if (!loadSystem("sigma", pos[0], title, sys, err)) return 1;
  std::vector<int> ins, outs;
  if (int rc = parseList(inText, "inputs", sys.ninputs(), title, ins, err)) return rc;
  if (int rc = parseList(outText, "outputs", sys.noutputs(), title, outs, err)) return rc;
  StateSpace sub;
  sub.title = sys.title;
  sub.A = sys.A;
  sub.states = sys.states;
  sub.B.resize(sys.nstates(), ins.size());
  sub.C.resize(outs.size(), sys.nstates());
  sub.D.resize(outs.size(), ins.size());
  for (size_t j = 0; j < ins.size(); ++j) {
    sub.B.col(j) = sys.B.col(ins[j]);
    sub.inputs.push_back(sys.inputs[ins[j]]);
  }
  for (size_t i = 0; i < outs.size(); ++i) {
    sub.C.row(i) = sys.C.row(outs[i]);
    sub.outputs.push_back(sys.outputs[outs[i]]);
  }
  for (size_t i = 0; i < outs.size(); ++i)
    for (size_t j = 0; j < ins.size(); ++j) sub.D(i, j) = sys.D(outs[i], ins[j]);
  SigmaData s;
  try {
    s = sigma(sub, w);
  } catch (const MaxqError& e) {
    err << e.what() << '\n';
    return 1;
  }
  std::ostringstream csv;
  csv << "w_rad_s";
  for (Eigen::Index i = 0; i < s.sv.rows(); ++i) csv << ",sv" << i + 1;
  csv << '\n';
  for (size_t k = 0; k < s.w.size(); ++k) {
    csv << g17(s.w[k]);
    for (Eigen::Index i = 0; i < s.sv.rows(); ++i) csv << ',' << g17(s.sv(i, k));
    csv << '\n';
  }
  Diagnostics diag;
  if (!writeFileAtomically(csvPath, csv.str(), diag, FileDurability::Regenerable)) {
    diag.print(err);
    return 1;
  }
  out << "sigma: '" << title << "' " << outs.size() << " outputs x " << ins.size() << " inputs, "
      << s.w.size() << " frequencies; peak " << g17(s.peak) << " (" << g17(20 * std::log10(s.peak))
      << " dB) at " << g17(s.wPeak) << " rad/s -> " << csvPath << '\n';
  return 0;
}

}  // namespace maxq::cli
