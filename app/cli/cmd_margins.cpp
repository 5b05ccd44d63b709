// maxq-cli margins FILE.Qdr --system TITLE [--input I --output O] [--wmin W --wmax W --points N]
//                           [--json]
//
// Treats channel (I, O) (1-based, default 1, 1) of the system as the loop transfer L under
// NEGATIVE feedback and reports every gain, phase and delay margin (core/analysis/margins.hpp).
// With --json prints
//   {"system":..,"input":I,"output":O,"gain_margins":[{"w":..,"db":..}],
//    "phase_margins":[{"w":..,"deg":..}],"delay_margins":[{"w":..,"s":..}],
//    "gm_db":..,"gm_w":..,"pm_deg":..,"pm_w":..,"stable":..}
// with empty lists and null picks when there are none; numbers with 17 significant digits, never
// inf/NaN (null instead). Without --json a text table. Default grid: automatic from the poles.
#include <cmath>
#include <sstream>

#include "analysis/margins.hpp"
#include "analysis_verbs.hpp"
#include "commands.hpp"
#include "common/diagnostics.hpp"

namespace maxq::cli {

using namespace analysis_verbs;

namespace {
const char* kMarginsUsage =
    "usage: maxq-cli margins FILE.Qdr --system TITLE [--input I --output O] [--wmin W --wmax W "
    "--points N] [--json]\n";

std::string jnum(double v) { return std::isfinite(v) ? g17(v) : "null"; }
std::string jstr(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else
      o += c;
  }
  return o + "\"";
}
}  // namespace

int cmdMargins(const Args& args, std::ostream& out, std::ostream& err) {
  ArgParser ap(args);
  const std::string title = ap.value("system");
  const bool json = ap.flag("json");
  const std::string inText = ap.value("input"), outText = ap.value("output");
  std::vector<double> w;
  bool gridGiven = false;
  if (int rc = parseGrid(ap, "margins", w, err, &gridGiven)) {
    err << kMarginsUsage;
    return rc;
  }
  const auto pos = ap.positional();
  const auto unknown = ap.unused();
  if (!unknown.empty()) {
    err << "maxq-cli margins: unknown option '" << unknown[0] << "'\n" << kMarginsUsage;
    return 2;
  }
  if (pos.size() != 1 || title.empty()) {
    err << "maxq-cli margins: need a systems file and --system\n" << kMarginsUsage;
    return 2;
  }
  StateSpace sys;
  if (!loadSystem("margins", pos[0], title, sys, err)) return 1;
  Args idx;
  if (!inText.empty()) {
    idx.push_back("--input");
    idx.push_back(inText);
  }
  if (!outText.empty()) {
    idx.push_back("--output");
    idx.push_back(outText);
  }
  ArgParser ip(idx);
  int in = 0, o = 0;
  if (int rc = parseIndex(ip, "margins", "input", sys.ninputs(), 1, title, in, err)) return rc;
  if (int rc = parseIndex(ip, "margins", "output", sys.noutputs(), 1, title, o, err)) return rc;
  MarginReport r;
  try {
    MarginOptions mo;
    if (gridGiven) mo.grid = w;
    r = margins(sisoChannel(sys, o, in), mo);
  } catch (const MaxqError& e) {
    err << e.what() << '\n';
    return 1;
  }
  if (json) {
    std::ostringstream j;
    j << "{\"system\":" << jstr(title) << ",\"input\":" << in + 1 << ",\"output\":" << o + 1
      << ",\"gain_margins\":[";
    for (size_t k = 0; k < r.gainMargins.size(); ++k)
      j << (k ? "," : "") << "{\"w\":" << jnum(r.gainMargins[k].w)
        << ",\"db\":" << jnum(r.gainMargins[k].db) << "}";
    j << "],\"phase_margins\":[";
    for (size_t k = 0; k < r.phaseMargins.size(); ++k)
      j << (k ? "," : "") << "{\"w\":" << jnum(r.phaseMargins[k].w)
        << ",\"deg\":" << jnum(r.phaseMargins[k].deg) << "}";
    j << "],\"delay_margins\":[";
    for (size_t k = 0; k < r.delayMargins.size(); ++k)
      j << (k ? "," : "") << "{\"w\":" << jnum(r.delayMargins[k].w)
        << ",\"s\":" << jnum(r.delayMargins[k].s) << "}";
    j << "],\"gm_db\":" << (r.gm ? jnum(r.gm->db) : "null")
      << ",\"gm_w\":" << (r.gm ? jnum(r.gm->w) : "null")
      << ",\"pm_deg\":" << (r.pm ? jnum(r.pm->deg) : "null")
      << ",\"pm_w\":" << (r.pm ? jnum(r.pm->w) : "null")
      << ",\"stable\":" << (r.stable ? "true" : "false") << "}\n";
    out << j.str();
    return 0;
  }
  out << "margins of '" << title << "' input " << in + 1 << " -> output " << o + 1
      << " as L under negative feedback (grid " << r.wmin << ".." << r.wmax << " rad/s, "
      << r.gridPoints << " points)\n";
  out << "  gain margins:\n";
  if (r.gainMargins.empty()) out << "    none\n";
  for (const auto& g : r.gainMargins)
    out << "    " << g.db << " dB at " << g.w << " rad/s" << (g.db < 0 ? " (lower)" : " (upper)")
        << '\n';
  out << "  phase margins:\n";
  if (r.phaseMargins.empty()) out << "    none\n";
  for (const auto& p : r.phaseMargins)
    out << "    " << p.deg << " deg at " << p.w << " rad/s"
        << (p.deg > 0 ? ", delay margin " + g17(p.delay) + " s" : "") << '\n';
  out << "  picks: GM " << (r.gm ? g17(r.gm->db) + " dB" : "none") << ", PM "
      << (r.pm ? g17(r.pm->deg) + " deg" : "none") << "; closed loop "
      << (r.stable ? "stable" : "UNSTABLE") << '\n';
  out << "  L(0): " << (r.dc.infinite ? std::string("inf") : g17(r.dc.value.real())) << " ("
      << r.dc.rule << ")\n";
  for (const auto& n : r.notes) out << "  note: " << n << '\n';
  return 0;
}

}  // namespace maxq::cli
