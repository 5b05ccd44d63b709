// maxq-cli show FILE.Qdr (--system TITLE | --matrix NAME) [--json]
//
// JSON: {"kind":"system","title":...,"nstates":n,"ninputs":m,"noutputs":p,
//        "states":[{"name":...,"unit":...}],"inputs":[...],"outputs":[...],
//        "A":[[row],...],"B":...,"C":...,"D":...}
//       {"kind":"matrix","name":...,"description":...,"rows":r,"cols":c,
//        "rowNames":[...],"colNames":[...],"value":[[row],...]}
// Numbers have 17 significant digits (exact); non-finite values are null. A matrix with zero
// rows is [], one with zero columns is a list of empty rows.
#include <cmath>

#include "cli_files_util.hpp"
#include "common/json.hpp"

namespace maxq::cli {

namespace {

std::string jsonString(const std::string& s) { return JsonWriter::quote(s); }

std::string jsonNumber(double v) { return std::isfinite(v) ? formatDouble17(v) : "null"; }

std::string jsonMatrix(const Eigen::MatrixXd& m) {
  std::string out = "[";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    out += r ? ",[" : "[";
    for (Eigen::Index c = 0; c < m.cols(); ++c) out += (c ? "," : "") + jsonNumber(m(r, c));
    out += "]";
  }
  return out + "]";
}

std::string jsonSignals(const std::vector<Signal>& list) {
  std::string out = "[";
  for (size_t k = 0; k < list.size(); ++k)
    out += std::string(k ? "," : "") + "{\"name\":" + jsonString(list[k].name) +
           ",\"unit\":" + jsonString(list[k].unit) + "}";
  return out + "]";
}

std::string jsonNames(const std::vector<std::string>& list) {
  std::string out = "[";
  for (size_t k = 0; k < list.size(); ++k) out += (k ? "," : "") + jsonString(list[k]);
  return out + "]";
}

void textMatrix(std::ostream& out, const char* name, const Eigen::MatrixXd& m) {
  out << name << " (" << m.rows() << " x " << m.cols() << ")\n";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) out << ' ' << formatDouble17(m(r, c));
    out << '\n';
  }
}

void textSignals(std::ostream& out, const char* what, const std::vector<Signal>& list) {
  out << what << " (" << list.size() << "):\n";
  for (size_t k = 0; k < list.size(); ++k) out << "  " << k + 1 << "  " << list[k].label() << '\n';
}

}  // namespace

int cmdShow(const Args& args, std::ostream& out, std::ostream& err) {
  ArgParser p(args);
  const bool json = p.flag("json");
  const bool hasSystem = p.has("system"), hasMatrix = p.has("matrix");
  const std::string system = p.value("system"), matrix = p.value("matrix");
  const char* synopsis = "FILE.Qdr (--system TITLE | --matrix NAME) [--json]";
  if (!checkUsage(p, 1, "show", synopsis, err)) return 2;
  if (hasSystem == hasMatrix) {
    err << "maxq-cli show: give exactly one of --system TITLE or --matrix NAME\nusage: maxq-cli show "
        << synopsis << "\n";
    return 2;
  }
  const std::string path = p.positional()[0];
  auto q = loadExistingQdr(path, err);
  if (!q) return 1;
  if (hasSystem) {
    const StateSpace* s = q->findSystem(system);
    if (!s) {
      err << path << ": error: no system titled '" << system << "' ("
          << namesOnOffer(q->systemTitles()) << ")\n";
      return 1;
    }
    if (json) {
      out << "{\"kind\":\"system\",\"title\":" << jsonString(s->title)
          << ",\"nstates\":" << s->nstates() << ",\"ninputs\":" << s->ninputs()
          << ",\"noutputs\":" << s->noutputs() << ",\"states\":" << jsonSignals(s->states)
          << ",\"inputs\":" << jsonSignals(s->inputs) << ",\"outputs\":" << jsonSignals(s->outputs)
          << ",\"A\":" << jsonMatrix(s->A) << ",\"B\":" << jsonMatrix(s->B)
          << ",\"C\":" << jsonMatrix(s->C) << ",\"D\":" << jsonMatrix(s->D) << "}\n";
    } else {
      out << "System: " << s->title << "\n"
          << s->nstates() << " states, " << s->ninputs() << " inputs, " << s->noutputs()
          << " outputs\n";
      textSignals(out, "States", s->states);
      textSignals(out, "Inputs", s->inputs);
      textSignals(out, "Outputs", s->outputs);
      textMatrix(out, "A", s->A);
      textMatrix(out, "B", s->B);
      textMatrix(out, "C", s->C);
      textMatrix(out, "D", s->D);
    }
    return 0;
  }
  const NamedMatrix* m = q->findMatrix(matrix);
  if (!m) {
    err << path << ": error: no matrix named '" << matrix << "' (" << namesOnOffer(q->matrixNames())
        << ")\n";
    return 1;
  }
  if (json) {
    out << "{\"kind\":\"matrix\",\"name\":" << jsonString(m->name)
        << ",\"description\":" << jsonString(m->description) << ",\"rows\":" << m->value.rows()
        << ",\"cols\":" << m->value.cols() << ",\"rowNames\":" << jsonNames(m->rowNames)
        << ",\"colNames\":" << jsonNames(m->colNames) << ",\"value\":" << jsonMatrix(m->value)
        << "}\n";
  } else {
    out << "Matrix: " << m->name << "\n";
    if (!m->description.empty()) out << m->description << "\n";
    textMatrix(out, "value", m->value);
  }
  return 0;
}

}  // namespace maxq::cli
