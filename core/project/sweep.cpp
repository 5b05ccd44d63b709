#include "project/sweep.hpp"

#include "common/option_check.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <mutex>
#include <numeric>
#include <set>
#include <sstream>
#include <thread>

#include "common/text.hpp"
#include "common/json.hpp"
#include "project/batch.hpp"
#include "project/run_context.hpp"
#include "project/sim_processor.hpp"
#include "project/trim_processor.hpp"
#include "project/vehicle_processors.hpp"
#include "vehicle/vehicle_data.hpp"
#include "vehicle/vehicle_model.hpp"

namespace fs = std::filesystem;

namespace maxq {

namespace {

// Lower case, runs of blanks collapsed to one, trimmed.
std::string normKey(const std::string& s) { return lowerCopy(collapseBlanks(s)); }

std::string num17(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  return std::string(buf, r.ptr);
}

// Shortest text that reads back to the same double (for messages).
std::string numShort(double v) {
  if (!std::isfinite(v)) return num17(v);
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

bool parseDoubleAny(const std::string& s, double& v) {
  if (s == "inf") {
    v = INFINITY;
    return true;
  }
  if (s == "-inf") {
    v = -INFINITY;
    return true;
  }
  if (s == "nan") {
    v = NAN;
    return true;
  }
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::uint64_t fnv1a(const std::string& s, std::uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string hex16(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::vector<std::string> splitBar(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == '|') {
      out.push_back(trimCopy(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(trimCopy(cur));
  return out;
}

std::vector<std::string> splitTabs(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == '\t') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

std::string noTabs(std::string s) {
  for (auto& c : s)
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  return s;
}

// ---- fields of a dataset ----
struct FieldLine {
  int lineIndex;
  std::string label;         // collapsed
  std::string key;           // normalized
  int occurrence;            // 1-based among lines of the same key
  int occurrences;           // how many lines share the key
  std::vector<int> numeric;  // value indices that are numbers
};

std::vector<FieldLine> fieldLines(const Dataset& ds) {
  std::vector<FieldLine> out;
  std::map<std::string, int> count;
  for (size_t i = 0; i < ds.lines.size(); ++i) {
    const InpLine& l = ds.lines[i];
    if (l.comment || l.blank || !l.hasColon) continue;
    FieldLine f{static_cast<int>(i), collapseBlanks(l.label), normKey(l.label), 0, 0, {}};
    for (size_t k = 0; k < l.values.size(); ++k) {
      double v;
      if (parseNumber(l.values[k], v)) f.numeric.push_back(static_cast<int>(k));
    }
    if (f.numeric.empty()) continue;
    f.occurrence = ++count[f.key];
    out.push_back(f);
  }
  for (auto& f : out) f.occurrences = count[f.key];
  return out;
}

std::string canonicalName(const FieldLine& f, int valueIndex) {
  std::string s = f.label;
  if (f.occurrences > 1) s += " #" + std::to_string(f.occurrence);
  if (f.numeric.size() > 1) s += " [" + std::to_string(valueIndex + 1) + "]";
  return s;
}

std::string joinNames(const std::vector<std::string>& names, size_t max = 400) {
  std::string s;
  for (size_t i = 0; i < names.size() && i < max; ++i) s += (i ? "; " : "") + names[i];
  if (names.size() > max) s += "; ... (" + std::to_string(names.size() - max) + " more)";
  return s;
}

const char* const kModelKeywords[] = {"FLIGHT VEHICLE INPUT DATA", "ACTUATOR MODEL",
                                      "SYSTEM OF TRANSFER FUNCTIONS", "MIXING LOGIC MATRIX",
                                      "INTERCONNECTION OF SYSTEMS"};

bool isModelKeyword(const std::string& kw) {
  for (const char* k : kModelKeywords)
    if (kw == k) return true;
  return false;
}

bool resolveField(const InpFile& model, const std::string& title, const std::string& fieldText,
                  const SourceLocation& where, FieldRef& ref, Diagnostics& diag) {
  ref = FieldRef{};
  ref.datasetTitle = title;
  ref.field = fieldText;
  ref.where = where;
  int dsIndex = -1;
  for (size_t i = 0; i < model.datasets.size(); ++i) {
    const Dataset& d = model.datasets[i];
    if (isModelKeyword(d.keyword) && trimCopy(d.title) == trimCopy(title)) {
      dsIndex = static_cast<int>(i);
      break;
    }
  }
  if (dsIndex < 0) {
    std::vector<std::string> titles;
    for (const auto& d : model.datasets)
      if (isModelKeyword(d.keyword)) titles.push_back("'" + d.title + "' (" + d.keyword + ")");
    diag.error(
        where,
        "no vehicle, actuator, transfer-function, mixing-logic or interconnection dataset titled '" +
            title + "' in " + model.path + " (it has: " + joinNames(titles) + ")");
    return false;
  }
  const Dataset& ds = model.datasets[static_cast<size_t>(dsIndex)];
  std::string f = trimCopy(fieldText);
  int valueIndex = -1, occurrence = -1;
  if (!f.empty() && f.back() == ']') {
    auto open = f.rfind('[');
    int k = 0;
    if (open != std::string::npos) {
      std::string inner = trimCopy(f.substr(open + 1, f.size() - open - 2));
      auto r = std::from_chars(inner.data(), inner.data() + inner.size(), k);
      if (r.ec != std::errc() || r.ptr != inner.data() + inner.size() || k < 1) {
        diag.error(where, "field '" + fieldText +
                              "': the value index in [...] must be a positive integer");
        return false;
      }
      valueIndex = k - 1;
      f = trimCopy(f.substr(0, open));
    }
  }
  auto hash = f.rfind('#');
  if (hash != std::string::npos) {
    std::string inner = trimCopy(f.substr(hash + 1));
    int n = 0;
    auto r = std::from_chars(inner.data(), inner.data() + inner.size(), n);
    if (r.ec == std::errc() && r.ptr == inner.data() + inner.size() && n >= 1) {
      occurrence = n;
      f = trimCopy(f.substr(0, hash));
    }
  }
  const std::string key = normKey(f);
  const auto lines = fieldLines(ds);
  // Valid names, one per label: "<label> (#1..#9) [1..2]".
  std::vector<std::string> valid;
  for (const auto& l : lines) {
    if (l.occurrence != 1) continue;
    std::string n = l.label;
    if (l.occurrences > 1) n += " #1..#" + std::to_string(l.occurrences);
    if (l.numeric.size() > 1) {
      n += " [";
      for (size_t i = 0; i < l.numeric.size(); ++i)
        n += (i ? "," : "") + std::to_string(l.numeric[i] + 1);
      n += "]";
    }
    valid.push_back(n);
  }
  auto failList = [&](const std::string& why) {
    diag.error(where, "field '" + fieldText + "' of dataset '" + title + "': " + why +
                          "; valid names: " + joinNames(valid));
    return false;
  };
  if (key.empty()) return failList("no field named");
  // Exact label first, then a unique prefix.
  std::set<std::string> keys;
  for (const auto& l : lines)
    if (l.key == key) keys.insert(l.key);
  if (keys.empty())
    for (const auto& l : lines)
      if (l.key.rfind(key, 0) == 0) keys.insert(l.key);
  if (keys.empty()) return failList("no such field");
  if (keys.size() > 1) {
    std::vector<std::string> c(keys.begin(), keys.end());
    return failList("'" + f + "' is ambiguous (it starts " + std::to_string(c.size()) +
                    " labels: " + joinNames(c, 8) + ")");
  }
  const std::string chosen = *keys.begin();
  const FieldLine* line = nullptr;
  int occurrences = 0;
  for (const auto& l : lines)
    if (l.key == chosen) {
      occurrences = l.occurrences;
      if (occurrence < 0 ? l.occurrence == 1 : l.occurrence == occurrence) line = &l;
    }
  if (occurrence < 0 && occurrences > 1)
    return failList("the label occurs " + std::to_string(occurrences) + " times; add #1 .. #" +
                    std::to_string(occurrences));
  if (!line)
    return failList("occurrence #" + std::to_string(occurrence) +
                    " does not exist (the label occurs " + std::to_string(occurrences) + " times)");
  if (valueIndex < 0) {
    if (line->numeric.size() > 1)
      return failList("the line has " + std::to_string(line->numeric.size()) +
                      " numbers; add [k] to choose one");
    valueIndex = line->numeric.front();
  } else if (std::find(line->numeric.begin(), line->numeric.end(), valueIndex) ==
             line->numeric.end()) {
    return failList("value [" + std::to_string(valueIndex + 1) + "] is not a number of that line");
  }
  ref.datasetIndex = dsIndex;
  ref.lineIndex = line->lineIndex;
  ref.valueIndex = valueIndex;
  ref.canonical = canonicalName(*line, valueIndex);
  parseNumber(
      ds.lines[static_cast<size_t>(line->lineIndex)].values[static_cast<size_t>(valueIndex)],
      ref.nominal);
  return true;
}

void rejoinValues(InpLine& l) {
  std::string t;
  for (size_t i = 0; i < l.values.size(); ++i) t += (i ? "  " : "") + l.values[i];
  l.valueText = t;
}

double currentValue(const InpFile& m, const FieldRef& ref) {
  double v = 0;
  parseNumber(m.datasets[static_cast<size_t>(ref.datasetIndex)]
                  .lines[static_cast<size_t>(ref.lineIndex)]
                  .values[static_cast<size_t>(ref.valueIndex)],
              v);
  return v;
}

void setValue(InpFile& m, const FieldRef& ref, double v) {
  InpLine& l =
      m.datasets[static_cast<size_t>(ref.datasetIndex)].lines[static_cast<size_t>(ref.lineIndex)];
  l.values[static_cast<size_t>(ref.valueIndex)] = num17(v);
  rejoinValues(l);
}

InpLine* lineAt(Dataset& ds, int lineNumber) {
  for (auto& l : ds.lines)
    if (l.line == lineNumber) return &l;
  return nullptr;
}

bool parseEngines(const InpLine& l, const SourceLocation& at, bool allowZero, std::vector<int>& out,
                  Diagnostics& diag) {
  out.clear();
  for (const auto& w : l.values) {
    auto dash = w.find('-');
    int a = 0, b = 0;
    auto toInt = [](const std::string& s, int& v) {
      auto r = std::from_chars(s.data(), s.data() + s.size(), v);
      return r.ec == std::errc() && r.ptr == s.data() + s.size() && !s.empty();
    };
    if (dash != std::string::npos && dash > 0) {
      if (!toInt(w.substr(0, dash), a) || !toInt(w.substr(dash + 1), b) || b < a) {
        diag.error(at,
                   "engine range '" + w + "' must be 'first-last' with first <= last (e.g. 1-9)");
        return false;
      }
    } else if (equalsIgnoreCase(w, "none")) {
      a = b = 0;
    } else if (!toInt(w, a)) {
      diag.error(at, "expected engine numbers or ranges (e.g. 1-9 or 1 4 9), found '" + w + "'");
      return false;
    } else {
      b = a;
    }
    if (a < (allowZero ? 0 : 1) || b > 1000) {
      diag.error(at, "engine number '" + w + "' out of range (" + (allowZero ? "0 = none, " : "") +
                         "engines are numbered from 1)");
      return false;
    }
    for (int e = a; e <= b; ++e) out.push_back(e);
  }
  if (out.empty()) {
    diag.error(at, "expected at least one engine (e.g. 'Engines : 1-9')");
    return false;
  }
  return true;
}

bool parseDistribution(const std::vector<std::string>& words, const SourceLocation& at,
                       UncertainParameter& p, Diagnostics& diag) {
  const std::string usage =
      "expected '<Offset|Scale|Value> <Uniform a b | Normal mean sigma k | List v1 v2 ...>' (e.g. 'Scale Normal 1 0.05 3')";
  if (words.size() < 2) {
    diag.error(at, usage);
    return false;
  }
  if (equalsIgnoreCase(words[0], "Offset"))
    p.mode = ApplyMode::Offset;
  else if (equalsIgnoreCase(words[0], "Scale"))
    p.mode = ApplyMode::Scale;
  else if (equalsIgnoreCase(words[0], "Value"))
    p.mode = ApplyMode::Value;
  else {
    diag.error(at, "unknown mode '" + words[0] + "': " + usage);
    return false;
  }
  std::vector<double> v;
  for (size_t i = 2; i < words.size(); ++i) {
    double x;
    if (!parseNumber(words[i], x)) {
      diag.error(at, "'" + words[i] + "' is not a number: " + usage);
      return false;
    }
    v.push_back(x);
  }
  if (equalsIgnoreCase(words[1], "Uniform")) {
    p.dist = Distribution::Uniform;
    if (v.size() != 2) {
      diag.error(at, "Uniform needs 2 numbers (a b), found " + std::to_string(v.size()));
      return false;
    }
    p.a = v[0];
    p.b = v[1];
    if (p.b < p.a) {
      diag.error(at, "Uniform " + numShort(p.a) + " " + numShort(p.b) +
                         " has a negative width (b - a = " + numShort(p.b - p.a) +
                         "): give a <= b");
      return false;
    }
  } else if (equalsIgnoreCase(words[1], "Normal")) {
    p.dist = Distribution::Normal;
    if (v.size() != 3) {
      diag.error(at, "Normal needs 3 numbers (mean sigma k: truncated at mean +- k sigma), found " +
                         std::to_string(v.size()));
      return false;
    }
    p.a = v[0];
    p.b = v[1];
    p.k = v[2];
    if (p.b < 0) {
      diag.error(at,
                 "Normal sigma = " + numShort(p.b) + " is a negative width: sigma must be >= 0");
      return false;
    }
    if (!(p.k >= 0.5 && p.k <= 10)) {
      diag.error(
          at, "Normal truncation k = " + numShort(p.k) + ": must be between 0.5 and 10 (sigmas)");
      return false;
    }
  } else if (equalsIgnoreCase(words[1], "List")) {
    p.dist = Distribution::List;
    if (v.empty()) {
      diag.error(at, "List needs at least one value");
      return false;
    }
    p.list = v;
  } else {
    diag.error(at, "unknown distribution '" + words[1] + "': " + usage);
    return false;
  }
  return true;
}

// splitmix64: the per-case generator.
struct CaseRng {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

}  // namespace

std::vector<std::string> fieldNames(const Dataset& ds) {
  std::vector<std::string> out;
  for (const auto& f : fieldLines(ds))
    for (int k : f.numeric) out.push_back(canonicalName(f, k));
  return out;
}

void SweepSpec::validate() const {
  auto at = [&](const SourceLocation& w) { return w.known() ? w : where; };
  MAXQ_CHECK_OPTION_AT(cases >= 1, SweepSpec, cases, "the number of cases must be >= 1",
                       at(whereCases));
  MAXQ_CHECK_OPTION_AT(cases <= 10000000, SweepSpec, cases, "at most 1e7 cases", at(whereCases));
  MAXQ_CHECK_OPTION_AT(!configurations.empty(), SweepSpec, configurations,
                       "needs at least one configuration", at(whereEngines));
  MAXQ_CHECK_OPTION_AT(failedThrust >= 0, SweepSpec, failedThrust, "must be >= 0 lb", where);
  MAXQ_CHECK_OPTION_AT(!analysisTitle.empty(), SweepSpec, analysisTitle,
                       "must name a FREQUENCY CONTROL ANALYSIS dataset", at(whereAnalysis));
  MAXQ_CHECK_OPTION_AT(gmRequirementDb >= 0, SweepSpec, gmRequirementDb, "must be >= 0", where);
  MAXQ_CHECK_OPTION_AT(pmRequirementDeg >= 0, SweepSpec, pmRequirementDeg, "must be >= 0", where);
  MAXQ_CHECK_OPTION_AT(authorityRequirement >= 0, SweepSpec, authorityRequirement, "must be >= 0",
                       where);
  MAXQ_CHECK_OPTION_AT(failureTime >= 0, SweepSpec, failureTime, "must be >= 0 s",
                       at(whereSimulation));
}

namespace {

// What the lines of a sweep dataset leave for after the loop: the Set / Parameter lines (they
// need the model file) and whether the case count and the random seed were given.
struct SweepLines {
  struct Pending {
    const InpLine* line;
    bool isSet;
    bool afterFailure = false;
  };
  std::vector<Pending> pending;
  bool haveCases = false, haveSeed = false;
};

void yesNo(DatasetReader& rd, const InpLine& l, bool& out) {
  std::string w;
  if (rd.word(l, 0, {"Yes", "No"}, w, "Yes or No")) out = equalsIgnoreCase(w, "Yes");
}

// One line of the dataset into `spec` (or `lines.pending`); every problem at the line.
void parseSweepLine(const Dataset& ds, const InpLine& l, DatasetReader& rd, SweepSpec& spec,
                    SweepLines& lines, Diagnostics& diag) {
  const SourceLocation at = ds.at(l);
  const std::string label = l.label;
  const std::string k = normKey(label);
  if (!l.hasColon) {
    diag.error(at, "expected 'label : value', found '" + l.text + "'");
  } else if (startsWithIgnoreCase(k, "model input file") || startsWithIgnoreCase(k, "model file")) {
    rd.text(l, spec.modelFile, "the model input file");
  } else if (startsWithIgnoreCase(k, "frequency analysis")) {
    rd.text(l, spec.analysisTitle, "the FREQUENCY CONTROL ANALYSIS dataset title");
    spec.whereAnalysis = at;
  } else if (startsWithIgnoreCase(k, "vehicle")) {
    rd.text(l, spec.vehicleTitle, "the flight vehicle dataset title");
  } else if (startsWithIgnoreCase(k, "interconnection")) {
    std::string t;
    if (rd.text(l, t, "an INTERCONNECTION OF SYSTEMS dataset title"))
      spec.interconnections.push_back(t);
  } else if (startsWithIgnoreCase(k, "engines") || startsWithIgnoreCase(k, "configurations") ||
             startsWithIgnoreCase(k, "failed engines")) {
    spec.whereEngines = at;
    if (l.values.size() == 1 && equalsIgnoreCase(l.values[0], "all"))
      spec.configurations = {-1};
    else
      parseEngines(l, at, spec.kind == SweepKind::Dispersion, spec.configurations, diag);
  } else if (startsWithIgnoreCase(k, "failed thrust")) {
    std::vector<double> v;
    if (rd.numbers(l, 1, v, "the thrust of a failed engine (lb)")) spec.failedThrust = v[0];
    if (!v.empty() && v[0] < 0) diag.error(at, "the failed thrust must be >= 0 lb");
  } else if (startsWithIgnoreCase(k, "rebalance")) {
    std::string w;
    if (rd.word(l, 0, {"None", "Side", "Moments"}, w, "the rebalance rule (None, Side or Moments)"))
      spec.rebalance = equalsIgnoreCase(w, "Side")      ? RebalanceRule::Side
                       : equalsIgnoreCase(w, "Moments") ? RebalanceRule::Moments
                                                        : RebalanceRule::None;
  } else if (startsWithIgnoreCase(k, "keep total thrust")) {
    yesNo(rd, l, spec.keepTotalThrust);
  } else if (startsWithIgnoreCase(k, "recompute ax")) {
    yesNo(rd, l, spec.recomputeAx);
  } else if (k == "set") {
    lines.pending.push_back({&l, true});
  } else if (k == "set after failure") {
    lines.pending.push_back({&l, true, true});
  } else if (startsWithIgnoreCase(k, "trim analysis") || k == "trim") {
    spec.whereTrim = at;
    rd.text(l, spec.trimTitle, "the TRIM / STATIC PERFORMANCE ANALYSIS dataset title");
  } else if (startsWithIgnoreCase(k, "simulation")) {
    spec.whereSimulation = at;
    rd.text(l, spec.simulationTitle, "the SIMULATION dataset title");
  } else if (startsWithIgnoreCase(k, "failure time")) {
    std::vector<double> v;
    if (rd.numbers(l, 1, v, "the failure time of the simulation (s)")) {
      spec.failureTime = v[0];
      if (!(v[0] >= 0)) diag.error(at, "the failure time must be >= 0 s, found " + l.valueText);
    }
  } else if (startsWithIgnoreCase(k, "attitude error")) {
    // "phi , phi_cmd"
    auto w = splitValues(l.valueText);
    if (w.size() != 2)
      diag.error(
          at,
          "expected 'Attitude Error (output, command input) : <output> , <command input>', found '" +
              l.valueText + "'");
    else
      spec.attitudeErrors.push_back({w[0], w[1]});
  } else if (startsWithIgnoreCase(k, "parameter")) {
    lines.pending.push_back({&l, false});
  } else if (startsWithIgnoreCase(k, "number of cases") || k == "cases") {
    spec.whereCases = at;
    lines.haveCases = true;
    std::vector<double> v;
    if (rd.numbers(l, 1, v, "the number of cases")) {
      if (v[0] != std::floor(v[0]) || v[0] < 1 || v[0] > 1e7)
        diag.error(
            at, "the number of cases must be an integer between 1 and 1e7, found " + l.valueText);
      else
        spec.cases = static_cast<int>(v[0]);
    }
  } else if (startsWithIgnoreCase(k, "seed")) {
    lines.haveSeed = true;
    std::uint64_t s = 0;
    const std::string t = trimCopy(l.valueText);
    auto r = std::from_chars(t.data(), t.data() + t.size(), s);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size())
      diag.error(
          at, "'Seed' must be a non-negative integer (the random-number seed), found '" + t + "'");
    else
      spec.seed = s;
  } else if (startsWithIgnoreCase(k, "requirement")) {
    // "GM >= 6 dB" or "PM >= 30 deg"
    auto w = splitValues(l.valueText);
    double v = 0;
    if (w.size() < 3 || w[1] != ">=" || !parseNumber(w[2], v) ||
        !(equalsIgnoreCase(w[0], "GM") || equalsIgnoreCase(w[0], "PM") ||
          equalsIgnoreCase(w[0], "Authority")))
      diag.error(at,
                 "expected 'GM >= <dB> dB', 'PM >= <deg> deg' or 'Authority >= <ratio>', found '" +
                     l.valueText + "'");
    else if (v < 0)
      diag.error(at, "a requirement must be >= 0, found " + w[2]);
    else if (equalsIgnoreCase(w[0], "GM"))
      spec.gmRequirementDb = v;
    else if (equalsIgnoreCase(w[0], "PM"))
      spec.pmRequirementDeg = v;
    else
      spec.authorityRequirement = v;
  } else {
    diag.error(
        at,
        "unknown line '" + label + "' in a " + ds.keyword +
            " dataset (expected Model Input File, Frequency Analysis, Vehicle, Interconnection, Engines, "
            "Failed Thrust, Rebalance, Keep Total Thrust, Recompute Ax, Set, Set After Failure, Parameter, "
            "Number of Cases, Seed, Requirement, Trim Analysis, Simulation, Failure Time, Attitude Error)");
  }
}

// The lines a kind of sweep must have, each missing one an error at the dataset header.
void checkSweepLines(const Dataset& ds, const SweepSpec& spec, const SweepLines& lines, int before,
                     Diagnostics& diag) {
  if (spec.kind == SweepKind::EngineFailure && spec.configurations.empty() &&
      diag.errorCount() == before)
    diag.error(ds.where,
               "dataset '" + ds.title + "' has no 'Engines : <list>' line (e.g. 'Engines : 1-9')");
  if (spec.kind == SweepKind::Dispersion) {
    if (!lines.haveCases)
      diag.error(ds.where, "dataset '" + ds.title + "' has no 'Number of Cases : <n>' line");
    if (!lines.haveSeed)
      diag.error(ds.where, "dataset '" + ds.title + "' has no 'Seed : <integer>' line");
  } else if (lines.haveCases && spec.cases != 1) {
    diag.error(
        spec.whereCases,
        "an ENGINE FAILURE SWEEP has one case per failed engine; use a DISPERSION ANALYSIS for cases");
  }
  if (spec.analysisTitle.empty())
    diag.error(ds.where, "dataset '" + ds.title + "' has no 'Frequency Analysis : <title>' line");
}

// The model file: the input file itself, or the one named (relative to it). False when it
// cannot be read.
bool loadSweepModel(const Dataset& ds, const InpFile& file, SweepSpec& spec, InpFile& model,
                    Diagnostics& diag) {
  const fs::path here = fs::path(file.path).parent_path();
  if (spec.modelFile.empty()) {
    model = file;
    spec.modelFile = file.path;
  } else {
    fs::path p(spec.modelFile);
    if (p.is_relative()) p = here / p;
    spec.modelFile = p.string();
    if (fs::weakly_canonical(p) == fs::weakly_canonical(fs::path(file.path))) {
      model = file;
    } else {
      const int b2 = diag.errorCount();
      model = readInpFile(spec.modelFile, diag);
      if (diag.errorCount() > b2) {
        diag.error(ds.where, "the model input file '" + spec.modelFile + "' could not be read");
        return false;
      }
    }
  }
  return true;
}

// The Set, Set After Failure and Parameter lines, resolved against the model file.
void resolveSweepFields(const Dataset& ds, const InpFile& model, const SweepLines& lines,
                        SweepSpec& spec, int before, Diagnostics& diag) {
  for (const auto& pl : lines.pending) {
    const SourceLocation at = ds.at(*pl.line);
    auto parts = splitBar(pl.line->valueText);
    if (parts.size() != 3) {
      diag.error(at,
                 std::string("expected '") +
                     (pl.isSet ? (pl.afterFailure ? "Set After Failure" : "Set") : "Parameter") +
                     " : <dataset title> | <field> | " +
                     (pl.isSet ? "<value>" : "<mode> <distribution>") +
                     "' (three parts separated by '|'), found " + std::to_string(parts.size()));
      continue;
    }
    FieldRef ref;
    if (!resolveField(model, parts[0], parts[1], at, ref, diag)) continue;
    if (pl.isSet) {
      double v;
      if (!parseNumber(parts[2], v)) {
        diag.error(at, "the value to set, '" + parts[2] + "', is not a number");
        continue;
      }
      (pl.afterFailure ? spec.afterFailure : spec.settings).push_back({ref, v});
    } else {
      UncertainParameter p;
      p.ref = ref;
      p.name = ref.datasetTitle + " | " + ref.canonical;
      if (parseDistribution(splitValues(parts[2]), at, p, diag)) spec.parameters.push_back(p);
    }
  }
  if (spec.kind == SweepKind::Dispersion && spec.parameters.empty() && diag.errorCount() == before)
    diag.error(ds.where,
               "dataset '" + ds.title +
                   "' declares no 'Parameter : <dataset> | <field> | <distribution>' line");
}

}  // namespace

bool parseSweepSpec(const Dataset& ds, const InpFile& file, SweepSpec& spec, InpFile& model,
                    Diagnostics& diag) {
  const int before = diag.errorCount();
  static const SweepSpec
      kFresh;  // (copying a named default avoids a GCC 12 -Wmaybe-uninitialized false positive)
  spec = kFresh;
  spec.title = ds.title;
  spec.where = ds.where;
  spec.kind = ds.keyword == kDispersionKeyword ? SweepKind::Dispersion : SweepKind::EngineFailure;
  if (spec.kind == SweepKind::EngineFailure) spec.configurations.clear();
  SweepLines lines;
  DatasetReader rd(ds, diag);
  for (const InpLine* l : ds.dataLines()) parseSweepLine(ds, *l, rd, spec, lines, diag);
  checkSweepLines(ds, spec, lines, before, diag);
  if (!loadSweepModel(ds, file, spec, model, diag)) return false;
  resolveSweepFields(ds, model, lines, spec, before, diag);
  return diag.errorCount() == before;
}

std::vector<double> drawCase(const SweepSpec& spec, int caseIndex) {
  CaseRng rng{spec.seed ^ (0xd1b54a32d192ed03ull * (static_cast<std::uint64_t>(caseIndex) + 1))};
  std::vector<double> out;
  for (const auto& p : spec.parameters) {
    double x = 0;
    switch (p.dist) {
      case Distribution::Uniform: x = p.a + (p.b - p.a) * rng.uniform(); break;
      case Distribution::Normal: {
        double z = 0;
        for (int t = 0; t < 1000; ++t) {
          const double u1 = 1.0 - rng.uniform();  // (0, 1]
          const double u2 = rng.uniform();
          z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
          if (std::abs(z) <= p.k) break;
          z = 0;  // after 1000 rejections (probability < 0.62^1000) the mean is used
        }
        x = p.a + p.b * z;
        break;
      }
      case Distribution::List: {
        size_t i = static_cast<size_t>(rng.uniform() * static_cast<double>(p.list.size()));
        x = p.list[std::min(i, p.list.size() - 1)];
        break;
      }
    }
    out.push_back(x);
  }
  return out;
}

std::vector<const Dataset*> sweepDatasets(const InpFile& file) {
  std::vector<const Dataset*> out;
  for (const auto& d : file.datasets)
    if (d.keyword == kEngineFailureSweepKeyword || d.keyword == kDispersionKeyword)
      out.push_back(&d);
  return out;
}

const Dataset* requireSweepDataset(const InpFile& file, const std::string& title,
                                   const SourceLocation& where, Diagnostics& diag) {
  std::vector<std::string> titles;
  for (const Dataset* d : sweepDatasets(file)) {
    if (d->title == trimCopy(title)) return d;
    titles.push_back(d->title);
  }
  diag.error(where, std::string("no ") + kEngineFailureSweepKeyword + " or " + kDispersionKeyword +
                        " dataset titled " + quotedName(trimCopy(title)) + " in " + file.path +
                        " (" + namesOnOffer(titles) + ")");
  return nullptr;
}

namespace {

// The vehicle of the sweep (named, or the model file's only one) and, for "all engines", the
// configuration list 1..n; an engine number beyond the vehicle's is an error.
void resolveSweepVehicle(const Dataset& dataset, SweepModel& sm, Diagnostics& diag) {
  SweepSpec& spec = sm.spec;
  InpFile& model = sm.model;
  auto vehicles = model.ofKeyword(kFlightVehicleKeyword);
  const Dataset* vds = nullptr;
  if (spec.vehicleTitle.empty()) {
    if (vehicles.size() == 1)
      vds = vehicles.front();
    else if (!vehicles.empty() || !spec.configurations.empty())
      if (vehicles.size() != 1 &&
          (spec.kind == SweepKind::EngineFailure ||
           std::any_of(spec.configurations.begin(), spec.configurations.end(),
                       [](int e) { return e != 0; })))
        diag.error(dataset.where,
                   "the model file has " + std::to_string(vehicles.size()) +
                       " FLIGHT VEHICLE datasets; name one with 'Vehicle : <title>'");
  } else {
    vds = model.find(kFlightVehicleKeyword, spec.vehicleTitle);
    if (!vds)
      diag.error(dataset.where, "no FLIGHT VEHICLE INPUT DATA dataset titled '" +
                                    spec.vehicleTitle + "' in " + model.path);
  }
  if (vds) {
    spec.vehicleTitle = vds->title;
    VehicleData v;
    if (parseVehicleDataset(*vds, v, diag, model.selectedModalFile)) {
      const int n = static_cast<int>(v.engines.size());
      if (spec.configurations.size() == 1 && spec.configurations[0] == -1) {
        spec.configurations.clear();
        for (int e = 1; e <= n; ++e) spec.configurations.push_back(e);
      }
      for (int e : spec.configurations)
        if (e > n) {
          diag.error(spec.whereEngines.known() ? spec.whereEngines : dataset.where,
                     "engine " + std::to_string(e) + " does not exist: vehicle '" + v.title +
                         "' has engines 1.." + std::to_string(n));
          break;
        }
    }
  }
}

// The batch plan: the model file's batch steps that build the model (exports, simulations and
// analyses left out), the named interconnections checked against them, and the steps re-run
// per row (sm.rebuild). False, with the error, when the batch cannot serve.
bool planSweepBatch(const Dataset& dataset, SweepModel& sm,
                    std::vector<SweepModel::Step>& baseSteps, Diagnostics& diag) {
  const SweepSpec& spec = sm.spec;
  const InpFile& model = sm.model;
  auto batches = model.ofKeyword(kBatchKeyword);
  if (batches.empty()) {
    diag.error(dataset.where, "the model file " + model.path +
                                  " has no BATCH MODE INSTRUCTIONS dataset to build the model");
    return false;
  }
  const Dataset& batch = *batches.front();
  for (const InpLine* l : batch.dataLines()) {
    if (!l->hasColon || startsWithIgnoreCase(l->label, "overwrite")) continue;
    std::string kw;
    for (const auto& k : datasetKinds())
      if (k.batchLabel && equalsIgnoreCase(trimCopy(l->label), k.batchLabel)) kw = k.keyword;
    if (kw.empty() || kw == "CONVERT TO MATLAB FORMAT" || kw == "SIMULATION" ||
        kw == kFrequencyAnalysisKeyword)
      continue;
    if (kw == kBatchKeyword) {
      diag.error(batch.at(*l),
                 "a sweep cannot follow a nested batch line; list the model datasets in one batch");
      return false;
    }
    int idx = -1;
    for (size_t i = 0; i < model.datasets.size(); ++i)
      if (model.datasets[i].keyword == kw &&
          trimCopy(model.datasets[i].title) == trimCopy(l->valueText)) {
        idx = static_cast<int>(i);
        break;
      }
    if (idx < 0) {
      diag.error(batch.at(*l), "batch line refers to a missing dataset '" + l->valueText + "'");
      return false;
    }
    baseSteps.push_back({idx, batch.at(*l)});
  }
  // Named interconnections must be steps of the batch.
  for (const auto& t : spec.interconnections) {
    bool found = false;
    for (const auto& s : baseSteps)
      if (model.datasets[static_cast<size_t>(s.datasetIndex)].keyword ==
              "INTERCONNECTION OF SYSTEMS" &&
          trimCopy(model.datasets[static_cast<size_t>(s.datasetIndex)].title) == trimCopy(t))
        found = true;
    if (!found) {
      std::string known;
      for (const auto& s : baseSteps)
        if (model.datasets[static_cast<size_t>(s.datasetIndex)].keyword ==
            "INTERCONNECTION OF SYSTEMS")
          known += (known.empty() ? "'" : ", '") +
                   model.datasets[static_cast<size_t>(s.datasetIndex)].title + "'";
      diag.error(dataset.where, "interconnection '" + t + "' is not built by the batch of " +
                                    model.path + " (it builds: " + known + ")");
      return false;
    }
  }
  for (const auto& s : baseSteps) {
    const Dataset& d = model.datasets[static_cast<size_t>(s.datasetIndex)];
    if (d.keyword == "IMPORT FROM MATLAB FORMAT") continue;
    if (d.keyword == "INTERCONNECTION OF SYSTEMS" && !spec.interconnections.empty() &&
        std::none_of(spec.interconnections.begin(), spec.interconnections.end(),
                     [&](const std::string& t) { return trimCopy(t) == trimCopy(d.title); }))
      continue;
    sm.rebuild.push_back(s);
  }
  return true;
}

// Builds the base model in memory (every batch step, in order) into sm.base.
bool buildSweepBase(const Dataset& dataset, SweepModel& sm,
                    const std::vector<SweepModel::Step>& baseSteps, Diagnostics& diag) {
  InpFile& model = sm.model;
  RunContext ctx;
  ctx.inp = &model;
  ctx.qdr = &sm.base;
  ctx.qdrPath = "(sweep model in memory)";
  ctx.projectDir = sm.projectDir;
  ctx.overwrite = true;
  ctx.diag = &diag;
  for (const auto& s : baseSteps)
    if (!runDataset(model.datasets[static_cast<size_t>(s.datasetIndex)], ctx)) {
      diag.error(dataset.where, "building the model of the sweep failed at " + s.where.file + ":" +
                                    std::to_string(s.where.line));
      return false;
    }
  return true;
}

// The trim of every row (when the sweep names one): the TRIM dataset, its vehicle, and the
// nominal trim's effectors.
bool prepareSweepTrim(SweepModel& sm, Diagnostics& diag) {
  const SweepSpec& spec = sm.spec;
  const InpFile& model = sm.model;
  if (!spec.trimTitle.empty()) {
    const Dataset* td = model.require(kTrimKeyword, spec.trimTitle, spec.whereTrim, diag);
    if (!td) return false;
    TrimRequest req;
    if (!parseTrimDataset(*td, req, diag)) return false;
    const Dataset* tv = model.find(kFlightVehicleKeyword, req.vehicleTitle);
    if (!tv) {
      diag.error(req.whereVehicle, "the trim's vehicle '" + req.vehicleTitle +
                                       "' is not a FLIGHT VEHICLE dataset of " + model.path);
      return false;
    }
    sm.trimOptions = req.options;
    sm.trimVehicleTitle = tv->title;
    VehicleData v;
    if (!parseVehicleDataset(*tv, v, diag)) return false;
    try {
      const TrimResult tr = computeTrim(v, sm.trimOptions);
      for (const auto& e : tr.effectors) sm.meta.trimEffectors.push_back(e.name);
    } catch (const MaxqError& e) {
      diag.error(spec.whereTrim, std::string("the trim of the nominal model fails: ") + e.what());
      return false;
    }
  }

  return true;
}

// The simulation of every row (when the sweep names one): a one-phase SIMULATION dataset whose
// system is rebuilt per row,
// the failure time inside it, and the attitude errors it records.
bool prepareSweepSimulation(SweepModel& sm, Diagnostics& diag) {
  SweepSpec& spec = sm.spec;
  const InpFile& model = sm.model;
  if (!spec.simulationTitle.empty()) {
    const Dataset* sd =
        model.require(kSimulationKeyword, spec.simulationTitle, spec.whereSimulation, diag);
    if (!sd) return false;
    PathPolicy policy;
    policy.projectDir = sm.projectDir;
    if (!parseSimulationDataset(*sd, sm.base, policy, diag, sm.simulation)) return false;
    auto& sc = sm.simulation.scenario;
    if (sc.phases.size() != 1) {
      diag.error(
          spec.whereSimulation,
          "the simulation '" + sd->title + "' has " + std::to_string(sc.phases.size()) +
              " phases; a sweep adds the failure phase itself and needs a dataset with one phase");
      return false;
    }
    sm.simulationSystem = sc.phases[0].name;
    bool rebuilt = false;
    for (const auto& st : sm.rebuild)
      if (trimCopy(model.datasets[static_cast<size_t>(st.datasetIndex)].title) ==
          trimCopy(sm.simulationSystem))
        rebuilt = true;
    if (!rebuilt) {
      diag.error(spec.whereSimulation, "the simulation's system '" + sm.simulationSystem +
                                           "' is not rebuilt per row; add 'Interconnection : " +
                                           sm.simulationSystem + "'");
      return false;
    }
    if (!(spec.failureTime >= sc.phases[0].startTime && spec.failureTime < sc.tEnd)) {
      diag.error(spec.whereSimulation, "the failure time " + numShort(spec.failureTime) +
                                           " s is outside the simulation (" +
                                           numShort(sc.phases[0].startTime) + " .. " +
                                           numShort(sc.tEnd) + " s)");
      return false;
    }
    const StateSpace& plant = sc.phases[0].plant;
    if (spec.attitudeErrors.empty()) {
      for (const char* a : {"phi", "theta", "psi"})
        if (findSignal(plant.outputs, a) >= 0 &&
            findSignal(plant.inputs, std::string(a) + "_cmd") >= 0)
          spec.attitudeErrors.push_back({a, std::string(a) + "_cmd"});
    }
    for (const auto& [y, c] : spec.attitudeErrors) {
      if (findSignal(plant.outputs, y) < 0 || findSignal(plant.inputs, c) < 0) {
        diag.error(spec.whereSimulation, "attitude error '" + y + " - " + c + "': the system '" +
                                             sm.simulationSystem + "' needs an output '" + y +
                                             "' and an input '" + c + "'");
        return false;
      }
      if (!sc.record.empty() && std::find(sc.record.begin(), sc.record.end(), y) == sc.record.end())
        sc.record.push_back(y);
    }
    sm.simulation.outputFile.clear();  // never written by a sweep
  }

  return true;
}

// The campaign: its identity (a hash of the sweep dataset and the model file) and the metadata
// every row file and report carries.
void setSweepMeta(const Dataset& dataset, SweepModel& sm) {
  const SweepSpec& spec = sm.spec;
  const InpFile& model = sm.model;
  SweepMeta& m = sm.meta;
  std::string text;
  for (const auto& r : dataset.rawLines) text += r + "\n";
  std::uint64_t h = fnv1a(text);
  h = fnv1a(inpText(model), h);
  m.campaign = hex16(h);
  m.seed = spec.seed;
  m.kind = spec.kind == SweepKind::Dispersion ? "dispersion" : "engine failure sweep";
  m.title = spec.title;
  m.rows = spec.rows();
  m.cases = spec.cases;
  m.configurations = spec.configurations;
  for (const auto& p : spec.parameters) m.parameterNames.push_back(p.name);
  m.axisNames = sm.analysis.loopNames;
  m.gmRequirementDb = spec.gmRequirementDb;
  m.pmRequirementDeg = spec.pmRequirementDeg;
  m.authorityRequirement = spec.authorityRequirement;
  m.trim = !spec.trimTitle.empty();
  m.simulation = !spec.simulationTitle.empty();
  m.failureTime = spec.failureTime;
  for (const auto& a : spec.attitudeErrors) m.attitudeNames.push_back(a.first);
}

}  // namespace

bool prepareSweep(const Dataset& dataset, const InpFile& file, SweepModel& sm, Diagnostics& diag) {
  const int before = diag.errorCount();
  static const SweepModel kFreshModel;
  sm = kFreshModel;
  if (!parseSweepSpec(dataset, file, sm.spec, sm.model, diag)) return false;
  SweepSpec& spec = sm.spec;
  InpFile& model = sm.model;
  sm.projectDir = fs::path(spec.modelFile).parent_path().string();

  resolveSweepVehicle(dataset, sm, diag);
  if (diag.errorCount() > before) return false;

  // The analysis.
  const Dataset* fa =
      model.require(kFrequencyAnalysisKeyword, spec.analysisTitle, spec.whereAnalysis, diag);
  if (!fa) return false;
  if (!parseLoopAnalysisSpec(*fa, sm.analysis, diag)) return false;
  sm.analysis.sigmas.clear();

  std::vector<SweepModel::Step> baseSteps;
  if (!planSweepBatch(dataset, sm, baseSteps, diag) ||
      !buildSweepBase(dataset, sm, baseSteps, diag))
    return false;
  try {
    spec.validate();
  } catch (const MaxqError& e) {
    diag.add(e.toDiagnostic());
    return false;
  }
  if (!prepareSweepTrim(sm, diag) || !prepareSweepSimulation(sm, diag)) return false;
  setSweepMeta(dataset, sm);
  return diag.errorCount() == before;
}

namespace {

// Rule Moments (sweep.hpp): per engine the row [d_x, ((r - r_cg) x d)_y, ((r - r_cg) x d)_z]
// times T gives its axial thrust and its pitch and yaw moments about the CG.
void rebalanceMoments(const VehicleData& v, const std::vector<double>& T0, size_t failed,
                      bool keepTotal, std::vector<double>& T, std::string& note) {
  const size_t n = v.engines.size();
  auto effect = [&](size_t i) {
    const Eigen::Vector3d d = thrustDirection(v.engines[i]);
    const Eigen::Vector3d m = (v.engines[i].gimbal - v.mass.cg).cross(d);
    return Eigen::Vector3d(d.x(), m.y(), m.z());
  };
  Eigen::Vector3d target = Eigen::Vector3d::Zero(), scale = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    target += T0[i] * effect(i);
    scale += T0[i] * effect(i).cwiseAbs();
  }
  if (!keepTotal)
    target.x() -= (T0[failed] - T[failed]) * effect(failed).x();  // the lost thrust is not made up
  std::vector<size_t> free;
  for (size_t i = 0; i < n; ++i)
    if (v.engines[i].throttling && i != failed && !v.engines[i].failed() && T0[i] > 0.0)
      free.push_back(i);
  Eigen::Vector3d now = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) now += T[i] * effect(i);
  Eigen::Vector3d residual = target - now;
  if (!free.empty()) {
    // Unknowns u_i = dT_i / T0_i. Rows scaled by the size of their terms (units drop out).
    const Eigen::Index m = static_cast<Eigen::Index>(free.size());
    Eigen::MatrixXd W(3, m);
    Eigen::VectorXd lo(m), hi(m);
    for (Eigen::Index c = 0; c < m; ++c) {
      const size_t i = free[static_cast<size_t>(c)];
      W.col(c) = T0[i] * effect(i);
      lo(c) = -T[i] / T0[i];
      hi(c) = (v.engines[i].thrustMax - T[i]) / T0[i];
    }
    const Eigen::Vector3d rowScale = scale.cwiseMax(1e-300).cwiseInverse();
    const Eigen::MatrixXd Ws = rowScale.asDiagonal() * W;
    const Eigen::VectorXd rs = rowScale.asDiagonal() * residual;
    // A = {u : Ws u is nearest to rs} (the solutions when the equations can be met, else the
    // least-squares set; pseudo-inverse with a relative rank threshold: the boosters' axial and
    // pitch rows are parallel), B = the box of the thrust bounds. Dykstra's alternating
    // projections from u = 0 converge to the point of A and B nearest to 0: the smallest
    // relative change within the bounds. An empty intersection leaves a residual, noted below.
    auto svd = Ws.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV);
    svd.setThreshold(1e-10);
    const Eigen::VectorXd uLs = svd.solve(rs);                      // the minimum-norm point of A
    const Eigen::MatrixXd Vr = svd.matrixV().leftCols(svd.rank());  // A = uLs + null(Ws)
    auto projectA = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
      return z - Vr * (Vr.transpose() * (z - uLs));
    };
    Eigen::VectorXd x = Eigen::VectorXd::Zero(m), p = x, q = x;
    for (int it = 0; it < 200000; ++it) {
      const Eigen::VectorXd y = projectA(x + p);
      p = x + p - y;
      const Eigen::VectorXd xn = (y + q).cwiseMax(lo).cwiseMin(hi);
      q = y + q - xn;
      const double step = (xn - x).lpNorm<Eigen::Infinity>();
      x = xn;
      if (step < 1e-15 && (projectA(x) - x).lpNorm<Eigen::Infinity>() < 1e-13) break;
    }
    // Out of reach within the bounds: the nearest balance the bounds allow instead (projected
    // gradient on |Ws u - rs|^2 over the box, from Dykstra's point).
    if ((Ws * x - rs).lpNorm<Eigen::Infinity>() > 1e-11) {
      const double sigmaMax = svd.singularValues()(0);
      const double stepSize = sigmaMax > 0.0 ? 1.0 / (sigmaMax * sigmaMax) : 0.0;
      for (int it = 0; it < 200000; ++it) {
        const Eigen::VectorXd xn =
            (x - stepSize * (Ws.transpose() * (Ws * x - rs))).cwiseMax(lo).cwiseMin(hi);
        const double moved = (xn - x).lpNorm<Eigen::Infinity>();
        x = xn;
        if (moved < 1e-15) break;
      }
    }
    for (Eigen::Index c = 0; c < m; ++c) {
      const size_t i = free[static_cast<size_t>(c)];
      T[i] = std::clamp(T[i] + T0[i] * x(c), 0.0, v.engines[i].thrustMax);
      if (T[i] >= v.engines[i].thrustMax)
        note += "rebalance Moments: engine " + std::to_string(i + 1) + " at T_max; ";
      if (T[i] <= 0.0) note += "rebalance Moments: engine " + std::to_string(i + 1) + " at 0 lb; ";
    }
    now.setZero();
    for (size_t i = 0; i < n; ++i) now += T[i] * effect(i);
    residual = target - now;
  }
  const char* names[3] = {"axial thrust", "pitch moment", "yaw moment"};
  for (int r = 0; r < 3; ++r)
    if (std::abs(residual(r)) > 1e-9 * std::max(1.0, scale(r)))
      note += std::string("rebalance Moments: ") + names[r] + " not restored (residual " +
              numShort(residual(r)) + (r == 0 ? " lb" : " lb-ft") + "); ";
}

// Applies engine failure `k` (1-based) with the rebalance rule; notes go to `note`.
void applyFailure(const SweepSpec& spec, InpFile& m, int k, std::string& note) {
  Dataset* vds = nullptr;
  for (auto& d : m.datasets)
    if (d.keyword == kFlightVehicleKeyword && trimCopy(d.title) == trimCopy(spec.vehicleTitle))
      vds = &d;
  if (!vds) throw MaxqError("vehicle '" + spec.vehicleTitle + "' not found", spec.where);
  Diagnostics d;
  VehicleData v;
  if (!parseVehicleDataset(*vds, v, d, m.selectedModalFile))
    throw MaxqError("the vehicle dataset does not parse after the overrides", vds->where);
  const size_t n = v.engines.size();
  std::vector<double> T0(n), T(n);
  for (size_t i = 0; i < n; ++i) T0[i] = T[i] = v.engines[i].thrustNominal;
  const size_t f = static_cast<size_t>(k - 1);
  T[f] = spec.failedThrust;
  if (spec.rebalance == RebalanceRule::Side) {
    const double ycg = v.mass.cg.y();
    double remaining = 0, allThrottle = 0;
    std::vector<size_t> left, right;
    for (size_t i = 0; i < n; ++i) {
      if (!v.engines[i].throttling) continue;
      allThrottle += T0[i];
      if (i == f || v.engines[i].failed()) continue;
      const double y = v.engines[i].gimbal.y() - ycg;
      if (y < 0)
        left.push_back(i), remaining += T0[i];
      else if (y > 0)
        right.push_back(i), remaining += T0[i];
    }
    if (left.empty() || right.empty()) {
      note += "rebalance Side: no throttling engine left on one side, thrusts kept; ";
    } else {
      const double side =
          (spec.keepTotalThrust ? allThrottle - (v.engines[f].throttling ? 0.0 : 0.0) : remaining) /
          2.0;
      auto setSide = [&](const std::vector<size_t>& list) {
        const double each = side / static_cast<double>(list.size());
        for (size_t i : list) {
          T[i] = each;
          if (each > v.engines[i].thrustMax) {
            T[i] = v.engines[i].thrustMax;
            note += "engine " + std::to_string(i + 1) + " clipped at T_max; ";
          }
        }
      };
      setSide(left);
      setSide(right);
    }
  }
  if (spec.rebalance == RebalanceRule::Moments)
    rebalanceMoments(v, T0, f, spec.keepTotalThrust, T, note);
  for (size_t i = 0; i < n; ++i) {
    if (T[i] == T0[i]) continue;
    InpLine* l = lineAt(*vds, v.engines[i].whereThrust.line);
    if (!l || l->values.empty()) throw MaxqError("engine thrust line not found", vds->where);
    l->values[0] = num17(T[i]);
    rejoinValues(*l);
  }
  if (spec.recomputeAx) {
    // The change of the thrust force: each engine along its mounted thrust direction.
    Eigen::Vector3d dF = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < n; ++i) dF += (T[i] - T0[i]) * thrustDirection(v.engines[i]);
    InpLine* l = lineAt(*vds, v.flight.whereAccel.line);
    if (!l || l->values.size() < 3)
      throw MaxqError("sensed acceleration line not found", vds->where);
    l->values[0] = num17(v.flight.Ax + dF.x() / v.mass.mass);
    l->values[1] = num17(v.flight.Ay + dF.y() / v.mass.mass);
    l->values[2] = num17(v.flight.Az + dF.z() / v.mass.mass);
    rejoinValues(*l);
  }
  // Mixing logic datasets of this vehicle: add k to the failed engines.
  for (auto& d2 : m.datasets) {
    if (d2.keyword != kMixingLogicKeyword) continue;
    std::vector<InpLine*> data;
    for (auto& l : d2.lines)
      if (!l.comment && !l.blank) data.push_back(&l);
    // Line order of the dataset: Vehicle Title, Controlled Directions, Failed Engines, Output Matrix Name.
    if (data.size() < 3 || trimCopy(data[0]->valueText) != trimCopy(spec.vehicleTitle)) continue;
    InpLine* fl = data[2];
    std::vector<std::string> vals;
    for (const auto& w : fl->values)
      if (w != "0" && !equalsIgnoreCase(w, "none")) vals.push_back(w);
    vals.push_back(std::to_string(k));
    fl->values = vals;
    rejoinValues(*fl);
  }
}

}  // namespace

void SweepRunOptions::validate() const {
  MAXQ_CHECK_OPTION(threads >= 1 && threads <= 256, SweepRunOptions, threads,
                    "must be between 1 and 256");
  MAXQ_CHECK_OPTION(shardCount >= 1, SweepRunOptions, shardCount, "must be >= 1");
  MAXQ_CHECK_OPTION(shardIndex >= 1 && shardIndex <= shardCount, SweepRunOptions, shardIndex,
                    "must be between 1 and shardCount = " + std::to_string(shardCount));
}

std::vector<long> shardRows(long rows, int shardIndex, int shardCount) {
  std::vector<long> out;
  for (long r = shardIndex - 1; r < rows; r += shardCount) out.push_back(r);
  return out;
}

namespace {

// Re-runs the row's model steps on a copy of the base systems file.
QdrFile buildCase(const SweepModel& sm, const InpFile& m) {
  QdrFile q = sm.base;
  Diagnostics d;
  RunContext ctx;
  ctx.inp = &m;
  ctx.qdr = &q;
  ctx.qdrPath = "(sweep case in memory)";
  ctx.projectDir = sm.projectDir;
  ctx.overwrite = true;
  ctx.diag = &d;
  for (const auto& s : sm.rebuild)
    if (!runDataset(m.datasets[static_cast<size_t>(s.datasetIndex)], ctx)) {
      std::string msg;
      for (const auto& e : d.all())
        if (e.severity == Severity::Error) {
          msg = e.format();
          break;
        }
      throw MaxqError("case model did not build: " + msg);
    }
  return q;
}

SweepTrimSummary rowTrim(const SweepModel& sm, const InpFile& m, int failedEngine) {
  const Dataset* vd = m.find(kFlightVehicleKeyword, sm.trimVehicleTitle);
  if (!vd) throw MaxqError("trim: vehicle '" + sm.trimVehicleTitle + "' not found");
  Diagnostics d;
  VehicleData v;
  if (!parseVehicleDataset(*vd, v, d))
    throw MaxqError("trim: the row's vehicle does not parse: " + d.toString());
  TrimOptions o = sm.trimOptions;
  if (failedEngine > 0 && std::find(o.failedEngines.begin(), o.failedEngines.end(), failedEngine) ==
                              o.failedEngines.end())
    o.failedEngines.push_back(failedEngine);
  const TrimResult t = computeTrim(v, o);
  SweepTrimSummary out;
  out.computed = true;
  out.feasible = t.feasible;
  for (const auto& e : t.effectors) {
    out.values.push_back(e.displayValue());
    if (std::abs(e.fraction) > out.maxFraction || out.maxFractionEffector.empty()) {
      out.maxFraction = std::abs(e.fraction);
      out.maxFractionEffector = e.name;
    }
  }
  for (int k = 0; k < 3; ++k) {
    out.residualMoment[static_cast<size_t>(k)] = t.residualMoment(k);
    out.authorityRatio[static_cast<size_t>(k)] = t.authority[static_cast<size_t>(k)].ratio;
  }
  out.binding = t.binding;
  return out;
}

bool startsWith(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }

SweepSimSummary rowSimulation(const SweepModel& sm, const QdrFile& before, const QdrFile& after,
                              int failedEngine) {
  SimScenario sc = sm.simulation.scenario;
  const double tf = sm.spec.failureTime;
  const StateSpace* pa = after.findSystem(sm.simulationSystem);
  const StateSpace* pb = before.findSystem(sm.simulationSystem);
  if (!pa || !pb) throw MaxqError("simulation: system '" + sm.simulationSystem + "' not built");
  if (failedEngine > 0 && tf > sc.phases[0].startTime) {
    sc.phases[0].plant = *pb;
    SimPhase ph = sc.phases[0];
    ph.plant = *pa;
    ph.name = sm.simulationSystem + " (engine " + std::to_string(failedEngine) + " out)";
    ph.startTime = tf;
    ph.initialStates.clear();
    sc.phases.push_back(std::move(ph));
  } else {
    sc.phases[0].plant = *pa;
  }
  const SimResult r = simulate(sc, sm.simulation.options);
  SweepSimSummary out;
  out.computed = true;
  const long n = static_cast<long>(r.t.size());
  constexpr double kDeg = 180.0 / M_PI;
  for (const auto& [y, c] : sm.spec.attitudeErrors) {
    const int col = r.column(y);
    if (col < 0) throw MaxqError("simulation: attitude output '" + y + "' not recorded");
    auto it = sc.inputs.find(c);
    double peak = 0.0, peakAfter = 0.0;
    for (long i = 0; i < n; ++i) {
      const double cmd = it == sc.inputs.end() ? 0.0 : it->second.value(r.t(i));
      const double e = std::abs(r.y(i, col) - cmd) * kDeg;
      peak = std::max(peak, e);
      if (r.t(i) >= tf) peakAfter = std::max(peakAfter, e);
    }
    out.peakAttitudeErrorDeg.push_back(peak);
    out.peakAttitudeErrorAfterFailureDeg.push_back(peakAfter);
  }
  for (size_t c = 0; c < r.columns.size(); ++c) {
    const std::string& name = r.columns[c].name;
    const int kind = startsWith(name, "dp_")    ? 0
                     : startsWith(name, "dy_")  ? 1
                     : startsWith(name, "thr_") ? 2
                                                : -1;
    if (kind < 0) continue;
    double peak = 0.0;
    for (long i = 0; i < n; ++i) peak = std::max(peak, std::abs(r.y(i, static_cast<long>(c))));
    if (kind < 2) peak *= kDeg;
    double& best = kind == 0   ? out.peakPitchGimbalDeg
                   : kind == 1 ? out.peakYawGimbalDeg
                               : out.peakThrottle;
    std::string& who = kind == 0   ? out.peakPitchGimbal
                       : kind == 1 ? out.peakYawGimbal
                                   : out.peakThrottleName;
    if (peak > best || who.empty()) {
      best = peak;
      who = name;
    }
  }
  for (const auto& e : r.limitEvents) {
    ++out.limitEpisodes;
    out.limitDuration += e.duration();
    out.longestEpisode = std::max(out.longestEpisode, e.duration());
  }
  return out;
}

}  // namespace

SweepRow runSweepRow(const SweepModel& sm, long r, bool keepCurves, LoopAnalysisResult* curves,
                     InpFile* caseModelOut, const SweepRowHook* hook) {
  const SweepSpec& spec = sm.spec;
  const long nConf = static_cast<long>(spec.configurations.size());
  SweepRow row;
  row.index = r;
  row.caseIndex = static_cast<int>(r / nConf);
  row.failedEngine = spec.configurations[static_cast<size_t>(r % nConf)];
  InpFile m = sm.model;
  try {
    for (const auto& s : spec.settings) setValue(m, s.ref, s.value);
    row.parameters = drawCase(spec, row.caseIndex);
    for (size_t i = 0; i < spec.parameters.size(); ++i) {
      const auto& p = spec.parameters[i];
      const double nominal = currentValue(m, p.ref);
      const double x = row.parameters[i];
      const double v = p.mode == ApplyMode::Offset  ? nominal + x
                       : p.mode == ApplyMode::Scale ? nominal * x
                                                    : x;
      row.parameters[i] = v;
      setValue(m, p.ref, v);
    }
    // The row's model before the failure (the simulation's first phase).
    const bool simBefore = !sm.simulationSystem.empty() && row.failedEngine > 0;
    std::optional<InpFile> beforeFailure;
    if (simBefore && !(spec.settings.empty() && spec.parameters.empty())) beforeFailure = m;
    if (row.failedEngine > 0) {
      applyFailure(spec, m, row.failedEngine, row.note);
      for (const auto& s : spec.afterFailure) setValue(m, s.ref, s.value);
    }
    const QdrFile q = buildCase(sm, m);
    LoopAnalysisOptions lo;
    lo.freq.threads = 1;
    lo.bode = keepCurves;
    lo.sigmas = false;
    LoopAnalysisResult res = analyzeLoops(q, sm.analysis, lo);
    bool allLoops = true;
    for (const auto& a : res.axes) {
      SweepAxisResult ax;
      for (const auto& g : a.margins.gainMargins) ax.gmDb = std::min(ax.gmDb, std::abs(g.db));
      if (auto lo2 = a.margins.lowerGm()) ax.lowerGmDb = lo2->db;
      if (auto up = a.margins.upperGm()) ax.upperGmDb = up->db;
      for (const auto& p : a.margins.phaseMargins)
        if (p.deg < ax.pmDeg) {
          ax.pmDeg = p.deg;
          ax.pmW = p.w;
        }
      ax.loopStable = a.margins.stable;
      allLoops = allLoops && ax.loopStable;
      row.axes.push_back(ax);
    }
    if (!sm.analysis.closedLoopTitle.empty()) {
      row.stable = res.closedLoopStable;
      row.maxRealPole = res.closedLoopMaxRealPole;
    } else {
      row.stable = allLoops;
      row.maxRealPole = NAN;
    }
    if (!sm.trimVehicleTitle.empty()) row.trim = rowTrim(sm, m, row.failedEngine);
    if (!sm.simulationSystem.empty()) {
      if (beforeFailure) {
        const QdrFile q0 = buildCase(sm, *beforeFailure);
        row.sim = rowSimulation(sm, q0, q, row.failedEngine);
      } else {
        row.sim = rowSimulation(sm, sm.base, q, row.failedEngine);
      }
    }
    if (hook && *hook) (*hook)(m, q, row);
    if (curves) *curves = std::move(res);
    if (caseModelOut) *caseModelOut = m;
  } catch (const std::exception& e) {
    row.error = true;
    row.stable = false;
    row.axes.assign(sm.analysis.loopNames.size(), SweepAxisResult{});
    row.trim = SweepTrimSummary{};
    row.sim = SweepSimSummary{};
    row.note += e.what();
  }
  return row;
}

double SweepTrimSummary::minAuthorityRatio() const {
  return std::min({authorityRatio[0], authorityRatio[1], authorityRatio[2]});
}

std::vector<SweepRow> runSweep(const SweepModel& sm, const SweepRunOptions& opt) {
  opt.validate();
  std::vector<long> todo;
  for (long r : shardRows(sm.spec.rows(), opt.shardIndex, opt.shardCount))
    if (!std::binary_search(opt.skip.begin(), opt.skip.end(), r)) todo.push_back(r);
  std::vector<SweepRow> out(todo.size());
  std::vector<bool> doneFlags(todo.size(), false);
  std::atomic<size_t> next{0};
  std::atomic<bool> cancel{false};
  std::mutex mu;
  long done = 0;
  auto work = [&]() {
    for (;;) {
      if (cancel) return;
      const size_t i = next++;
      if (i >= todo.size()) return;
      SweepRow row = runSweepRow(sm, todo[i], false, nullptr, nullptr, &opt.hook);
      std::lock_guard<std::mutex> lock(mu);
      out[i] = row;
      doneFlags[i] = true;
      ++done;
      if (opt.onRow && !opt.onRow(out[i], done, static_cast<long>(todo.size()))) cancel = true;
    }
  };
  const int nThreads = std::max(1, std::min<int>(opt.threads, static_cast<int>(todo.size())));
  if (nThreads <= 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < nThreads; ++t) pool.emplace_back(work);
    for (auto& t : pool) t.join();
  }
  std::vector<SweepRow> finished;
  for (size_t i = 0; i < out.size(); ++i)
    if (doneFlags[i]) finished.push_back(std::move(out[i]));
  return finished;
}

// ---- statistics ----
double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1.0) * p / 100.0;
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  const double frac = h - static_cast<double>(lo);
  if (frac == 0.0 || v[lo] == v[hi]) return v[lo];
  return v[lo] + frac * (v[hi] - v[lo]);
}

namespace {
std::vector<double> ranks(const std::vector<double>& x) {
  std::vector<size_t> idx(x.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return x[a] < x[b]; });
  std::vector<double> r(x.size());
  for (size_t i = 0; i < idx.size();) {
    size_t j = i;
    while (j + 1 < idx.size() && x[idx[j + 1]] == x[idx[i]]) ++j;
    const double avg = (static_cast<double>(i) + static_cast<double>(j)) / 2.0 + 1.0;
    for (size_t t = i; t <= j; ++t) r[idx[t]] = avg;
    i = j + 1;
  }
  return r;
}
}  // namespace

double rankCorrelation(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 2) return NAN;
  const auto rx = ranks(x), ry = ranks(y);
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(rx.begin(), rx.end(), 0.0) / n;
  const double my = std::accumulate(ry.begin(), ry.end(), 0.0) / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < rx.size(); ++i) {
    sxy += (rx[i] - mx) * (ry[i] - my);
    sxx += (rx[i] - mx) * (rx[i] - mx);
    syy += (ry[i] - my) * (ry[i] - my);
  }
  if (sxx <= 0 || syy <= 0) return NAN;
  return sxy / std::sqrt(sxx * syy);
}

bool rowMeetsRequirements(const SweepMeta& meta, const SweepRow& row) {
  if (row.error || !row.stable) return false;
  for (const auto& a : row.axes)
    if (!(a.gmDb >= meta.gmRequirementDb) || !(a.pmDeg >= meta.pmRequirementDeg)) return false;
  if (meta.trim && row.trim.computed) {
    if (!row.trim.feasible) return false;
    if (meta.authorityRequirement > 0 &&
        !(row.trim.minAuthorityRatio() >= meta.authorityRequirement))
      return false;
  }
  return true;
}

double rowWorstMeasure(const SweepMeta& meta, const SweepRow& row, int* axis, std::string* margin) {
  double worst = INFINITY;
  int wa = 0;
  std::string wm = "GM";
  for (size_t i = 0; i < row.axes.size(); ++i) {
    const auto& a = row.axes[i];
    const double g = meta.gmRequirementDb > 0 ? a.gmDb / meta.gmRequirementDb : a.gmDb;
    const double p = meta.pmRequirementDeg > 0 ? a.pmDeg / meta.pmRequirementDeg : a.pmDeg;
    if (g < worst) worst = g, wa = static_cast<int>(i), wm = "GM";
    if (p < worst) worst = p, wa = static_cast<int>(i), wm = "PM";
  }
  if (meta.trim && row.trim.computed) {
    if (meta.authorityRequirement > 0)
      for (int k = 0; k < 3; ++k) {
        const double q =
            row.trim.authorityRatio[static_cast<size_t>(k)] / meta.authorityRequirement;
        if (q < worst) worst = q, wa = k, wm = "authority";
      }
    if (!row.trim.feasible && worst > 0) worst = 0, wm = "trim";
  }
  if (row.error || !row.stable) worst = -INFINITY;
  if (axis) *axis = wa;
  if (margin) *margin = wm;
  return worst;
}

std::vector<AxisStatistics> sweepStatistics(const SweepTable& t) {
  std::vector<AxisStatistics> out;
  for (int conf : t.meta.configurations) {
    for (size_t a = 0; a < t.meta.axisNames.size(); ++a) {
      AxisStatistics s;
      s.axis = t.meta.axisNames[a];
      s.configuration = conf;
      std::vector<double> gm, pm;
      long meeting = 0, all = 0;
      for (const auto& r : t.rows) {
        if (r.failedEngine != conf) continue;
        ++all;
        if (rowMeetsRequirements(t.meta, r)) ++meeting;
        if (r.error || a >= r.axes.size()) continue;
        gm.push_back(r.axes[a].gmDb);
        pm.push_back(r.axes[a].pmDeg);
      }
      s.count = static_cast<long>(gm.size());
      if (!gm.empty()) {
        s.gmMin = *std::min_element(gm.begin(), gm.end());
        s.pmMin = *std::min_element(pm.begin(), pm.end());
        s.gmP1 = percentile(gm, 1), s.gmP5 = percentile(gm, 5), s.gmP50 = percentile(gm, 50);
        s.pmP1 = percentile(pm, 1), s.pmP5 = percentile(pm, 5), s.pmP50 = percentile(pm, 50);
      } else {
        s.gmMin = s.gmP1 = s.gmP5 = s.gmP50 = s.pmMin = s.pmP1 = s.pmP5 = s.pmP50 = NAN;
      }
      s.fractionMeeting = all ? static_cast<double>(meeting) / static_cast<double>(all) : NAN;
      out.push_back(s);
    }
  }
  return out;
}

namespace {
void axisObject(JsonWriter& j, const SweepMeta& m, const SweepRow& r,
                double SweepAxisResult::*field) {
  j.beginObject();
  for (size_t a = 0; a < m.axisNames.size() && a < r.axes.size(); ++a)
    j.key(m.axisNames[a]).value(r.axes[a].*field);
  j.endObject();
}

void rowParameters(JsonWriter& j, const SweepMeta& m, const SweepRow& r) {
  j.beginObject();
  for (size_t p = 0; p < m.parameterNames.size() && p < r.parameters.size(); ++p)
    j.key(m.parameterNames[p]).value(r.parameters[p]);
  j.endObject();
}

const char* const kTrimAxes[3] = {"roll", "pitch", "yaw"};

void rowTrimJson(JsonWriter& j, const SweepMeta& m, const SweepRow& r) {
  const SweepTrimSummary& t = r.trim;
  if (!t.computed) {
    j.null();
    return;
  }
  j.beginObject();
  j.key("feasible").value(t.feasible);
  j.key("max_fraction_of_limit").value(t.maxFraction);
  j.key("max_fraction_effector").value(t.maxFractionEffector);
  j.key("residual_moment_ftlb").beginObject();
  for (int k = 0; k < 3; ++k) j.key(kTrimAxes[k]).value(t.residualMoment[static_cast<size_t>(k)]);
  j.endObject();
  j.key("binding").beginArray();
  for (const auto& b : t.binding) j.value(b);
  j.endArray();
  j.key("authority_ratio").beginObject();
  for (int k = 0; k < 3; ++k) j.key(kTrimAxes[k]).value(t.authorityRatio[static_cast<size_t>(k)]);
  j.endObject();
  j.key("min_authority_ratio").value(t.minAuthorityRatio());
  j.key("values").beginObject();
  for (size_t e = 0; e < m.trimEffectors.size() && e < t.values.size(); ++e)
    j.key(m.trimEffectors[e]).value(t.values[e]);
  j.endObject();
  j.endObject();
}

void rowSimJson(JsonWriter& j, const SweepMeta& m, const SweepRow& r) {
  const SweepSimSummary& s = r.sim;
  if (!s.computed) {
    j.null();
    return;
  }
  j.beginObject();
  j.key("peak_attitude_error_deg").beginObject();
  for (size_t a = 0; a < m.attitudeNames.size() && a < s.peakAttitudeErrorDeg.size(); ++a)
    j.key(m.attitudeNames[a]).value(s.peakAttitudeErrorDeg[a]);
  j.endObject();
  j.key("peak_attitude_error_after_failure_deg").beginObject();
  for (size_t a = 0; a < m.attitudeNames.size() && a < s.peakAttitudeErrorAfterFailureDeg.size();
       ++a)
    j.key(m.attitudeNames[a]).value(s.peakAttitudeErrorAfterFailureDeg[a]);
  j.endObject();
  j.key("peak_pitch_gimbal_deg")
      .value(s.peakPitchGimbalDeg)
      .key("peak_pitch_gimbal")
      .value(s.peakPitchGimbal);
  j.key("peak_yaw_gimbal_deg")
      .value(s.peakYawGimbalDeg)
      .key("peak_yaw_gimbal")
      .value(s.peakYawGimbal);
  j.key("peak_throttle")
      .value(s.peakThrottle)
      .key("peak_throttle_signal")
      .value(s.peakThrottleName);
  j.key("limit_episodes").value(static_cast<long>(s.limitEpisodes));
  j.key("limit_duration_s").value(s.limitDuration);
  j.key("longest_limit_episode_s").value(s.longestEpisode);
  j.endObject();
}

std::vector<const SweepRow*> worstOrder(const SweepTable& t) {
  std::vector<std::pair<double, const SweepRow*>> v;
  for (const auto& r : t.rows) v.push_back({rowWorstMeasure(t.meta, r), &r});
  std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first < b.first;
    return a.second->index < b.second->index;
  });
  std::vector<const SweepRow*> out;
  for (auto& p : v) out.push_back(p.second);
  return out;
}

std::string worstAxisName(const SweepMeta& m, int wa, const std::string& margin) {
  if (margin == "trim") return "trim";
  if (margin == "authority") return wa >= 0 && wa < 3 ? kTrimAxes[wa] : "";
  return wa >= 0 && wa < static_cast<int>(m.axisNames.size()) ? m.axisNames[static_cast<size_t>(wa)]
                                                              : "";
}

double worstValue(const SweepRow& w, int wa, const std::string& margin) {
  if (margin == "trim") return w.trim.maxFraction;
  if (margin == "authority")
    return wa >= 0 && wa < 3 ? w.trim.authorityRatio[static_cast<size_t>(wa)] : NAN;
  if (w.axes.empty() || wa < 0 || wa >= static_cast<int>(w.axes.size())) return NAN;
  return margin == "GM" ? w.axes[static_cast<size_t>(wa)].gmDb
                        : w.axes[static_cast<size_t>(wa)].pmDeg;
}

std::string csvQuote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}
}  // namespace

SweepCurves worstRowCurves(const SweepModel& model, const SweepTable& table, size_t maxRows) {
  std::vector<const SweepRow*> shown;
  for (const auto& r : table.rows) shown.push_back(&r);
  std::stable_sort(shown.begin(), shown.end(), [&](const SweepRow* a, const SweepRow* b) {
    return rowWorstMeasure(table.meta, *a) < rowWorstMeasure(table.meta, *b);
  });
  if (shown.size() > maxRows) shown.resize(maxRows);
  std::sort(shown.begin(), shown.end(),
            [](const SweepRow* a, const SweepRow* b) { return a->index < b->index; });
  SweepCurves out;
  out.nominal = analyzeLoops(model.base, model.analysis);
  for (const SweepRow* r : shown) {
    LoopAnalysisResult c;
    const SweepRow again = runSweepRow(model, r->index, true, &c);
    if (again.error) continue;
    out.rows.push_back(std::move(c));
    out.names.push_back(
        "row " + std::to_string(r->index) +
        (r->failedEngine ? ", engine " + std::to_string(r->failedEngine) + " out" : ""));
  }
  return out;
}

std::string sweepJson(const SweepTable& t) {
  const SweepMeta& m = t.meta;
  JsonWriter j;
  j.beginObject();
  j.key("campaign").value(m.campaign);
  j.key("seed").value(std::to_string(m.seed));
  j.key("kind").value(m.kind);
  j.key("title").value(m.title);
  j.key("rows_total").value(m.rows);
  j.key("rows_present").value(static_cast<long>(t.rows.size()));
  j.key("complete").value(static_cast<long>(t.rows.size()) == m.rows);
  j.key("case_count").value(m.cases);
  j.key("configurations").beginArray();
  for (int c : m.configurations) j.value(c);
  j.endArray();
  j.key("parameters").beginArray();
  for (const auto& p : m.parameterNames) j.value(p);
  j.endArray();
  j.key("axes").beginArray();
  for (const auto& a : m.axisNames) j.value(a);
  j.endArray();
  j.key("requirements")
      .beginObject()
      .key("gm_db")
      .value(m.gmRequirementDb)
      .key("pm_deg")
      .value(m.pmRequirementDeg);
  if (m.trim)
    j.key("trim_feasible").value(true).key("authority_ratio").value(m.authorityRequirement);
  j.endObject();
  j.key("trim").value(m.trim);
  j.key("trim_effectors").beginArray();
  for (const auto& e : m.trimEffectors) j.value(e);
  j.endArray();
  j.key("simulation").value(m.simulation);
  if (m.simulation) {
    j.key("failure_time_s").value(m.failureTime);
    j.key("attitudes").beginArray();
    for (const auto& a : m.attitudeNames) j.value(a);
    j.endArray();
  }
  j.key("convention")
      .value(
          "gm_db: smallest |GM| over every phase crossing; pm_deg: smallest PM over every gain crossing; "
          "loop-at-a-time (one loop opened, the others closed), negative feedback; null = no crossing");
  j.key("cases").beginArray();
  for (const auto& r : t.rows) {
    int wa = 0;
    std::string wg;
    const double wm = rowWorstMeasure(m, r, &wa, &wg);
    j.beginObject();
    j.key("row").value(r.index);
    j.key("case").value(r.caseIndex);
    j.key("failed_engine").value(r.failedEngine);
    j.key("parameters");
    rowParameters(j, m, r);
    j.key("gm_db");
    axisObject(j, m, r, &SweepAxisResult::gmDb);
    j.key("pm_deg");
    axisObject(j, m, r, &SweepAxisResult::pmDeg);
    j.key("lower_gm_db");
    axisObject(j, m, r, &SweepAxisResult::lowerGmDb);
    j.key("upper_gm_db");
    axisObject(j, m, r, &SweepAxisResult::upperGmDb);
    j.key("pm_w");
    axisObject(j, m, r, &SweepAxisResult::pmW);
    j.key("stable").value(r.stable);
    j.key("max_real_pole").value(r.maxRealPole);
    j.key("meets_requirements").value(rowMeetsRequirements(m, r));
    j.key("worst_axis").value(worstAxisName(m, wa, wg));
    j.key("worst_margin").value(wg);
    j.key("worst_measure").value(wm);
    if (m.trim) {
      j.key("trim");
      rowTrimJson(j, m, r);
    }
    if (m.simulation) {
      j.key("simulation");
      rowSimJson(j, m, r);
    }
    j.key("error").value(r.error);
    j.key("note").value(r.note);
    j.endObject();
  }
  j.endArray();
  const auto order = worstOrder(t);
  j.key("worst");
  if (order.empty()) {
    j.null();
  } else {
    const SweepRow& w = *order.front();
    int wa = 0;
    std::string wg;
    const double wm = rowWorstMeasure(m, w, &wa, &wg);
    j.beginObject();
    j.key("row")
        .value(w.index)
        .key("case")
        .value(w.caseIndex)
        .key("failed_engine")
        .value(w.failedEngine);
    j.key("axis").value(worstAxisName(m, wa, wg));
    j.key("margin").value(wg);
    j.key("value").value(worstValue(w, wa, wg));
    j.key("measure").value(wm);
    j.key("parameters");
    rowParameters(j, m, w);
    j.endObject();
  }
  j.key("worst_by_axis").beginArray();
  for (size_t a = 0; a < m.axisNames.size(); ++a) {
    const SweepRow *g = nullptr, *p = nullptr;
    for (const auto& r : t.rows) {
      if (r.error || a >= r.axes.size()) continue;
      if (!g || r.axes[a].gmDb < g->axes[a].gmDb) g = &r;
      if (!p || r.axes[a].pmDeg < p->axes[a].pmDeg) p = &r;
    }
    j.beginObject().key("axis").value(m.axisNames[a]);
    j.key("gm_db").value(g ? g->axes[a].gmDb : NAN).key("gm_row").value(g ? g->index : -1L);
    j.key("pm_deg").value(p ? p->axes[a].pmDeg : NAN).key("pm_row").value(p ? p->index : -1L);
    j.endObject();
  }
  j.endArray();
  if (m.trim) {
    const SweepRow *frac = nullptr, *auth = nullptr;
    long infeasible = 0, computed = 0;
    for (const auto& r : t.rows) {
      if (!r.trim.computed) continue;
      ++computed;
      if (!r.trim.feasible) ++infeasible;
      if (!frac || r.trim.maxFraction > frac->trim.maxFraction) frac = &r;
      if (!auth || r.trim.minAuthorityRatio() < auth->trim.minAuthorityRatio()) auth = &r;
    }
    j.key("worst_trim").beginObject();
    j.key("rows_trimmed").value(computed).key("rows_infeasible").value(infeasible);
    j.key("max_fraction_of_limit")
        .value(frac ? frac->trim.maxFraction : NAN)
        .key("max_fraction_row")
        .value(frac ? frac->index : -1L);
    j.key("min_authority_ratio")
        .value(auth ? auth->trim.minAuthorityRatio() : NAN)
        .key("min_authority_row")
        .value(auth ? auth->index : -1L);
    j.endObject();
  }
  if (m.simulation) {
    j.key("worst_simulation").beginObject();
    j.key("peak_attitude_error_after_failure_deg").beginArray();
    for (size_t a = 0; a < m.attitudeNames.size(); ++a) {
      const SweepRow* w = nullptr;
      for (const auto& r : t.rows)
        if (r.sim.computed && a < r.sim.peakAttitudeErrorAfterFailureDeg.size() &&
            (!w || r.sim.peakAttitudeErrorAfterFailureDeg[a] >
                       w->sim.peakAttitudeErrorAfterFailureDeg[a]))
          w = &r;
      j.beginObject().key("attitude").value(m.attitudeNames[a]);
      j.key("value")
          .value(w ? w->sim.peakAttitudeErrorAfterFailureDeg[a] : NAN)
          .key("row")
          .value(w ? w->index : -1L);
      j.endObject();
    }
    j.endArray();
    const SweepRow* e = nullptr;
    for (const auto& r : t.rows)
      if (r.sim.computed && (!e || r.sim.limitDuration > e->sim.limitDuration)) e = &r;
    j.key("max_limit_duration_s")
        .value(e ? e->sim.limitDuration : NAN)
        .key("max_limit_duration_row")
        .value(e ? e->index : -1L);
    j.endObject();
  }
  j.key("worst_cases").beginArray();
  for (size_t i = 0; i < order.size() && i < 10; ++i) {
    const SweepRow& w = *order[i];
    int wa = 0;
    std::string wg;
    const double wm = rowWorstMeasure(m, w, &wa, &wg);
    j.beginObject()
        .key("row")
        .value(w.index)
        .key("case")
        .value(w.caseIndex)
        .key("failed_engine")
        .value(w.failedEngine);
    j.key("axis").value(worstAxisName(m, wa, wg));
    j.key("margin").value(wg).key("measure").value(wm);
    j.key("parameters");
    rowParameters(j, m, w);
    j.endObject();
  }
  j.endArray();
  j.key("statistics").beginArray();
  for (const auto& s : sweepStatistics(t)) {
    j.beginObject()
        .key("failed_engine")
        .value(s.configuration)
        .key("axis")
        .value(s.axis)
        .key("count")
        .value(s.count);
    j.key("gm_db")
        .beginObject()
        .key("min")
        .value(s.gmMin)
        .key("p1")
        .value(s.gmP1)
        .key("p5")
        .value(s.gmP5)
        .key("p50")
        .value(s.gmP50)
        .endObject();
    j.key("pm_deg")
        .beginObject()
        .key("min")
        .value(s.pmMin)
        .key("p1")
        .value(s.pmP1)
        .key("p5")
        .value(s.pmP5)
        .key("p50")
        .value(s.pmP50)
        .endObject();
    j.key("fraction_meeting_requirements").value(s.fractionMeeting);
    j.endObject();
  }
  j.endArray();
  j.key("sensitivity").beginArray();
  if (!m.parameterNames.empty()) {
    for (int conf : m.configurations)
      for (size_t a = 0; a < m.axisNames.size(); ++a)
        for (size_t p = 0; p < m.parameterNames.size(); ++p) {
          std::vector<double> x, g, ph;
          for (const auto& r : t.rows) {
            if (r.failedEngine != conf || r.error || a >= r.axes.size() || p >= r.parameters.size())
              continue;
            x.push_back(r.parameters[p]);
            g.push_back(r.axes[a].gmDb);
            ph.push_back(r.axes[a].pmDeg);
          }
          j.beginObject()
              .key("failed_engine")
              .value(conf)
              .key("axis")
              .value(m.axisNames[a])
              .key("parameter")
              .value(m.parameterNames[p]);
          j.key("gm_db_rank_correlation").value(rankCorrelation(x, g));
          j.key("pm_deg_rank_correlation").value(rankCorrelation(x, ph));
          j.endObject();
        }
  }
  j.endArray();
  j.endObject();
  return j.str() + "\n";
}

std::string sweepCsv(const SweepTable& t) {
  const SweepMeta& m = t.meta;
  std::ostringstream os;
  os << "row,case,failed_engine";
  for (const auto& p : m.parameterNames) os << ',' << csvQuote(p);
  for (const auto& a : m.axisNames)
    os << ',' << a << "_gm_db," << a << "_lower_gm_db," << a << "_upper_gm_db," << a << "_pm_deg,"
       << a << "_pm_w";
  if (m.trim) {
    os << ",trim_feasible,trim_max_fraction,trim_max_fraction_effector,trim_residual_roll_ftlb,trim_residual_pitch_ftlb,"
          "trim_residual_yaw_ftlb,trim_binding,authority_roll,authority_pitch,authority_yaw,authority_min";
    for (const auto& e : m.trimEffectors) os << ",trim_" << e;
  }
  if (m.simulation) {
    for (const auto& a : m.attitudeNames) os << ",sim_peak_" << a << "_err_deg";
    for (const auto& a : m.attitudeNames) os << ",sim_peak_" << a << "_err_after_failure_deg";
    os << ",sim_peak_pitch_gimbal_deg,sim_peak_pitch_gimbal,sim_peak_yaw_gimbal_deg,sim_peak_yaw_gimbal,sim_peak_throttle,"
          "sim_peak_throttle_signal,sim_limit_episodes,sim_limit_duration_s,sim_longest_limit_episode_s";
  }
  os << ",stable,max_real_pole,meets_requirements,worst_axis,worst_margin,worst_measure,error,note\n";
  for (const auto& r : t.rows) {
    int wa = 0;
    std::string wg;
    const double wm = rowWorstMeasure(m, r, &wa, &wg);
    os << r.index << ',' << r.caseIndex << ',' << r.failedEngine;
    for (double v : r.parameters) os << ',' << num17(v);
    for (const auto& a : r.axes)
      os << ',' << num17(a.gmDb) << ',' << num17(a.lowerGmDb) << ',' << num17(a.upperGmDb) << ','
         << num17(a.pmDeg) << ',' << num17(a.pmW);
    if (m.trim) {
      const SweepTrimSummary& tr = r.trim;
      if (!tr.computed) {
        for (size_t k = 0; k < 11 + m.trimEffectors.size(); ++k) os << ',';
      } else {
        std::string binding;
        for (const auto& b : tr.binding) binding += (binding.empty() ? "" : " ") + b;
        os << ',' << (tr.feasible ? 1 : 0) << ',' << num17(tr.maxFraction) << ','
           << tr.maxFractionEffector;
        for (double v : tr.residualMoment) os << ',' << num17(v);
        os << ',' << csvQuote(binding);
        for (double v : tr.authorityRatio) os << ',' << num17(v);
        os << ',' << num17(tr.minAuthorityRatio());
        for (size_t e = 0; e < m.trimEffectors.size(); ++e)
          os << ',' << (e < tr.values.size() ? num17(tr.values[e]) : "");
      }
    }
    if (m.simulation) {
      const SweepSimSummary& sr = r.sim;
      if (!sr.computed) {
        for (size_t k = 0; k < 9 + 2 * m.attitudeNames.size(); ++k) os << ',';
      } else {
        for (size_t a = 0; a < m.attitudeNames.size(); ++a)
          os << ','
             << (a < sr.peakAttitudeErrorDeg.size() ? num17(sr.peakAttitudeErrorDeg[a]) : "");
        for (size_t a = 0; a < m.attitudeNames.size(); ++a)
          os << ','
             << (a < sr.peakAttitudeErrorAfterFailureDeg.size()
                     ? num17(sr.peakAttitudeErrorAfterFailureDeg[a])
                     : "");
        os << ',' << num17(sr.peakPitchGimbalDeg) << ',' << sr.peakPitchGimbal << ','
           << num17(sr.peakYawGimbalDeg) << ',' << sr.peakYawGimbal << ',' << num17(sr.peakThrottle)
           << ',' << sr.peakThrottleName << ',' << sr.limitEpisodes << ','
           << num17(sr.limitDuration) << ',' << num17(sr.longestEpisode);
      }
    }
    os << ',' << (r.stable ? 1 : 0) << ',' << num17(r.maxRealPole) << ','
       << (rowMeetsRequirements(m, r) ? 1 : 0) << ',' << worstAxisName(m, wa, wg) << ',' << wg
       << ',' << num17(wm) << ',' << (r.error ? 1 : 0) << ',' << csvQuote(r.note) << '\n';
  }
  return os.str();
}

std::string sweepMarkdownTable(const SweepTable& t, size_t maxRows) {
  const SweepMeta& m = t.meta;
  std::ostringstream os;
  os << std::fixed;
  os << "| row | failed engine |";
  for (const auto& a : m.axisNames) os << ' ' << a << " GM / PM |";
  if (m.trim) os << " trim, % of limit | min authority |";
  if (m.simulation) {
    os << " peak";
    for (const auto& a : m.attitudeNames) os << ' ' << a;
    os << " error after t_f (deg) | limit episodes |";
  }
  os << " closed loop | worst |\n|---|---|";
  for (size_t i = 0; i < m.axisNames.size(); ++i) os << "---|";
  if (m.trim) os << "---|---|";
  if (m.simulation) os << "---|---|";
  os << "---|---|\n";
  const auto order = worstOrder(t);
  for (size_t i = 0; i < order.size() && i < maxRows; ++i) {
    const SweepRow& r = *order[i];
    int wa = 0;
    std::string wg;
    rowWorstMeasure(m, r, &wa, &wg);
    os << "| " << r.index << " | "
       << (r.failedEngine ? std::to_string(r.failedEngine) : std::string("none")) << " |";
    for (size_t a = 0; a < r.axes.size(); ++a) {
      const bool mark = static_cast<int>(a) == wa;
      const bool g = mark && wg == "GM", p = mark && wg == "PM";
      os << ' ' << (g ? "**" : "") << std::setprecision(2) << r.axes[a].gmDb << (g ? "**" : "")
         << " / " << (p ? "**" : "") << std::setprecision(1) << r.axes[a].pmDeg << (p ? "**" : "")
         << " |";
    }
    if (m.trim) {
      if (!r.trim.computed)
        os << " - | - |";
      else
        os << ' ' << (r.trim.feasible ? "" : "**INFEASIBLE** ") << std::setprecision(1)
           << 100.0 * r.trim.maxFraction << " | " << std::setprecision(1)
           << r.trim.minAuthorityRatio() << " |";
    }
    if (m.simulation) {
      if (!r.sim.computed) {
        os << " - | - |";
      } else {
        os << ' ';
        for (size_t k = 0; k < r.sim.peakAttitudeErrorAfterFailureDeg.size(); ++k)
          os << (k ? " / " : "") << std::setprecision(2)
             << r.sim.peakAttitudeErrorAfterFailureDeg[k];
        os << " | " << r.sim.limitEpisodes << " (" << std::setprecision(2) << r.sim.limitDuration
           << " s) |";
      }
    }
    os << ' '
       << (r.error    ? "ERROR"
           : r.stable ? "stable"
                      : "UNSTABLE")
       << " | " << worstAxisName(m, wa, wg) << ' ' << wg
       << (rowMeetsRequirements(m, r) ? "" : " (misses)") << " |\n";
  }
  return os.str();
}

// ---- case file ----
std::string caseFileHeader(const SweepMeta& m) {
  std::ostringstream os;
  os << "#maxq-sweep\t2\n";
  os << "#campaign\t" << m.campaign << '\n';
  os << "#seed\t" << m.seed << '\n';
  os << "#kind\t" << noTabs(m.kind) << '\n';
  os << "#title\t" << noTabs(m.title) << '\n';
  os << "#rows\t" << m.rows << '\n';
  os << "#cases\t" << m.cases << '\n';
  os << "#configurations";
  for (int c : m.configurations) os << '\t' << c;
  os << "\n#parameters";
  for (const auto& p : m.parameterNames) os << '\t' << noTabs(p);
  os << "\n#axes";
  for (const auto& a : m.axisNames) os << '\t' << noTabs(a);
  os << "\n#requirements\t" << num17(m.gmRequirementDb) << '\t' << num17(m.pmRequirementDeg) << '\t'
     << num17(m.authorityRequirement) << '\n';
  os << "#trim\t" << (m.trim ? 1 : 0);
  for (const auto& e : m.trimEffectors) os << '\t' << noTabs(e);
  os << "\n#simulation\t" << (m.simulation ? 1 : 0) << '\t' << num17(m.failureTime);
  for (const auto& a : m.attitudeNames) os << '\t' << noTabs(a);
  os << '\n';
  os << "#end\n";
  return os.str();
}

std::string caseFileLine(const SweepRow& r) {
  std::ostringstream os;
  os << "R\t" << r.index << '\t' << r.caseIndex << '\t' << r.failedEngine << '\t'
     << (r.stable ? 1 : 0) << '\t' << (r.error ? 1 : 0) << '\t' << num17(r.maxRealPole) << '\t'
     << r.parameters.size();
  for (double v : r.parameters) os << '\t' << num17(v);
  os << '\t' << r.axes.size();
  for (const auto& a : r.axes)
    os << '\t' << num17(a.gmDb) << '\t' << num17(a.lowerGmDb) << '\t' << num17(a.upperGmDb) << '\t'
       << num17(a.pmDeg) << '\t' << num17(a.pmW) << '\t' << (a.loopStable ? 1 : 0);
  const SweepTrimSummary& t = r.trim;
  os << '\t' << (t.computed ? 1 : 0);
  if (t.computed) {
    os << '\t' << (t.feasible ? 1 : 0) << '\t' << num17(t.maxFraction) << '\t'
       << noTabs(t.maxFractionEffector);
    for (double v : t.residualMoment) os << '\t' << num17(v);
    for (double v : t.authorityRatio) os << '\t' << num17(v);
    os << '\t' << t.binding.size();
    for (const auto& b : t.binding) os << '\t' << noTabs(b);
    os << '\t' << t.values.size();
    for (double v : t.values) os << '\t' << num17(v);
  }
  const SweepSimSummary& sm = r.sim;
  os << '\t' << (sm.computed ? 1 : 0);
  if (sm.computed) {
    os << '\t' << sm.peakAttitudeErrorDeg.size();
    for (double v : sm.peakAttitudeErrorDeg) os << '\t' << num17(v);
    for (double v : sm.peakAttitudeErrorAfterFailureDeg) os << '\t' << num17(v);
    os << '\t' << num17(sm.peakPitchGimbalDeg) << '\t' << noTabs(sm.peakPitchGimbal) << '\t'
       << num17(sm.peakYawGimbalDeg) << '\t' << noTabs(sm.peakYawGimbal) << '\t'
       << num17(sm.peakThrottle) << '\t' << noTabs(sm.peakThrottleName) << '\t' << sm.limitEpisodes
       << '\t' << num17(sm.limitDuration) << '\t' << num17(sm.longestEpisode);
  }
  os << '\t' << noTabs(r.note);
  const std::string body = os.str();
  return body + '\t' + hex16(fnv1a(body)) + '\n';
}

namespace {
bool parseRowLine(const std::string& line, SweepRow& r) {
  auto lastTab = line.rfind('\t');
  if (lastTab == std::string::npos) return false;
  const std::string body = line.substr(0, lastTab);
  if (line.substr(lastTab + 1) != hex16(fnv1a(body))) return false;
  auto f = splitTabs(body);
  size_t i = 0;
  auto take = [&]() -> const std::string* { return i < f.size() ? &f[i++] : nullptr; };
  auto takeLong = [&](long& v) {
    const std::string* s = take();
    if (!s) return false;
    auto res = std::from_chars(s->data(), s->data() + s->size(), v);
    return res.ec == std::errc() && res.ptr == s->data() + s->size();
  };
  auto takeDouble = [&](double& v) {
    const std::string* s = take();
    return s && parseDoubleAny(*s, v);
  };
  const std::string* tag = take();
  if (!tag || *tag != "R") return false;
  long idx, c, e, st, er, np, na;
  if (!takeLong(idx) || !takeLong(c) || !takeLong(e) || !takeLong(st) || !takeLong(er))
    return false;
  r.index = idx;
  r.caseIndex = static_cast<int>(c);
  r.failedEngine = static_cast<int>(e);
  r.stable = st != 0;
  r.error = er != 0;
  if (!takeDouble(r.maxRealPole) || !takeLong(np) || np < 0 || np > 100000) return false;
  r.parameters.resize(static_cast<size_t>(np));
  for (auto& v : r.parameters)
    if (!takeDouble(v)) return false;
  if (!takeLong(na) || na < 0 || na > 1000) return false;
  r.axes.resize(static_cast<size_t>(na));
  for (auto& a : r.axes) {
    long ls;
    if (!takeDouble(a.gmDb) || !takeDouble(a.lowerGmDb) || !takeDouble(a.upperGmDb) ||
        !takeDouble(a.pmDeg) || !takeDouble(a.pmW) || !takeLong(ls))
      return false;
    a.loopStable = ls != 0;
  }
  auto takeText = [&](std::string& v) {
    const std::string* t = take();
    if (!t) return false;
    v = *t;
    return true;
  };
  long tc = 0;
  if (!takeLong(tc)) return false;
  r.trim = SweepTrimSummary{};
  if (tc) {
    SweepTrimSummary& t = r.trim;
    t.computed = true;
    long feas = 0, nb = 0, nv = 0;
    if (!takeLong(feas) || !takeDouble(t.maxFraction) || !takeText(t.maxFractionEffector))
      return false;
    t.feasible = feas != 0;
    for (double& v : t.residualMoment)
      if (!takeDouble(v)) return false;
    for (double& v : t.authorityRatio)
      if (!takeDouble(v)) return false;
    if (!takeLong(nb) || nb < 0 || nb > 100000) return false;
    t.binding.resize(static_cast<size_t>(nb));
    for (auto& b : t.binding)
      if (!takeText(b)) return false;
    if (!takeLong(nv) || nv < 0 || nv > 100000) return false;
    t.values.resize(static_cast<size_t>(nv));
    for (double& v : t.values)
      if (!takeDouble(v)) return false;
  }
  long sc = 0;
  if (!takeLong(sc)) return false;
  r.sim = SweepSimSummary{};
  if (sc) {
    SweepSimSummary& s = r.sim;
    s.computed = true;
    long na2 = 0, ep = 0;
    if (!takeLong(na2) || na2 < 0 || na2 > 1000) return false;
    s.peakAttitudeErrorDeg.resize(static_cast<size_t>(na2));
    s.peakAttitudeErrorAfterFailureDeg.resize(static_cast<size_t>(na2));
    for (double& v : s.peakAttitudeErrorDeg)
      if (!takeDouble(v)) return false;
    for (double& v : s.peakAttitudeErrorAfterFailureDeg)
      if (!takeDouble(v)) return false;
    if (!takeDouble(s.peakPitchGimbalDeg) || !takeText(s.peakPitchGimbal) ||
        !takeDouble(s.peakYawGimbalDeg) || !takeText(s.peakYawGimbal) ||
        !takeDouble(s.peakThrottle) || !takeText(s.peakThrottleName) || !takeLong(ep) ||
        !takeDouble(s.limitDuration) || !takeDouble(s.longestEpisode))
      return false;
    s.limitEpisodes = static_cast<int>(ep);
  }
  const std::string* note = take();
  if (!note || i != f.size()) return false;
  r.note = *note;
  return true;
}
}  // namespace

bool readCaseFile(const std::string& path, SweepTable& t, Diagnostics& diag, int* dropped) {
  t = SweepTable{};
  if (dropped) *dropped = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    diag.error({path, 0}, "cannot read the case file");
    return false;
  }
  std::string line;
  int n = 0;
  bool end = false, sawMagic = false;
  std::map<long, SweepRow> rows;
  SweepMeta& m = t.meta;
  while (std::getline(in, line)) {
    ++n;
    if (!end) {
      auto f = splitTabs(line);
      const std::string& k = f[0];
      auto need = [&](size_t count) {
        if (f.size() < count) {
          diag.error({path, n}, "malformed sweep case-file header line '" + line + "'");
          return false;
        }
        return true;
      };
      if (n == 1) {
        if (k != "#maxq-sweep") {
          diag.error({path, n}, "not a MaxQ sweep case file (expected '#maxq-sweep' on line 1)");
          return false;
        }
        if (f.size() < 2 || f[1] != "2") {
          diag.error(
              {path, n},
              "sweep case file version '" + (f.size() < 2 ? std::string() : f[1]) +
                  "' is not 2 (written by another MaxQ version); run into a new output folder");
          return false;
        }
        sawMagic = true;
      } else if (k == "#campaign") {
        if (!need(2)) return false;
        m.campaign = f[1];
      } else if (k == "#seed") {
        if (!need(2)) return false;
        std::from_chars(f[1].data(), f[1].data() + f[1].size(), m.seed);
      } else if (k == "#kind") {
        if (!need(2)) return false;
        m.kind = f[1];
      } else if (k == "#title") {
        if (!need(2)) return false;
        m.title = f[1];
      } else if (k == "#rows") {
        if (!need(2)) return false;
        std::from_chars(f[1].data(), f[1].data() + f[1].size(), m.rows);
      } else if (k == "#cases") {
        if (!need(2)) return false;
        std::from_chars(f[1].data(), f[1].data() + f[1].size(), m.cases);
      } else if (k == "#configurations") {
        for (size_t i = 1; i < f.size(); ++i) {
          int c = 0;
          std::from_chars(f[i].data(), f[i].data() + f[i].size(), c);
          m.configurations.push_back(c);
        }
      } else if (k == "#parameters") {
        m.parameterNames.assign(f.begin() + 1, f.end());
      } else if (k == "#axes") {
        m.axisNames.assign(f.begin() + 1, f.end());
      } else if (k == "#requirements") {
        if (!need(4) || !parseDoubleAny(f[1], m.gmRequirementDb) ||
            !parseDoubleAny(f[2], m.pmRequirementDeg) ||
            !parseDoubleAny(f[3], m.authorityRequirement)) {
          diag.error({path, n}, "malformed requirements line");
          return false;
        }
      } else if (k == "#trim") {
        if (!need(2)) return false;
        m.trim = f[1] == "1";
        m.trimEffectors.assign(f.begin() + 2, f.end());
      } else if (k == "#simulation") {
        if (!need(3) || !parseDoubleAny(f[2], m.failureTime)) {
          diag.error({path, n}, "malformed simulation line");
          return false;
        }
        m.simulation = f[1] == "1";
        m.attitudeNames.assign(f.begin() + 3, f.end());
      } else if (k == "#end") {
        end = true;
      } else {
        diag.error({path, n}, "unknown sweep case-file header line '" + line + "'");
        return false;
      }
      continue;
    }
    SweepRow r;
    if (!parseRowLine(line, r) || r.index < 0 || r.index >= m.rows ||
        r.axes.size() != m.axisNames.size() || r.parameters.size() != m.parameterNames.size() ||
        (r.trim.computed && r.trim.values.size() != m.trimEffectors.size()) ||
        (r.sim.computed && r.sim.peakAttitudeErrorDeg.size() != m.attitudeNames.size())) {
      if (dropped) ++*dropped;
      continue;
    }
    auto it = rows.find(r.index);
    if (it != rows.end()) {
      if (caseFileLine(it->second) != caseFileLine(r)) {
        diag.error({path, n},
                   "row " + std::to_string(r.index) + " appears twice with different results");
        return false;
      }
      continue;
    }
    rows.emplace(r.index, std::move(r));
  }
  if (!sawMagic || !end) {
    diag.error({path, n}, "the sweep case file's header is incomplete (no '#end' line)");
    return false;
  }
  for (auto& [k, r] : rows) t.rows.push_back(std::move(r));
  return true;
}

bool mergeTables(const std::vector<SweepTable>& parts, const std::vector<std::string>& names,
                 SweepTable& out, Diagnostics& diag) {
  out = SweepTable{};
  if (parts.empty()) {
    diag.error({}, "nothing to merge");
    return false;
  }
  out.meta = parts.front().meta;
  std::map<long, SweepRow> rows;
  for (size_t i = 0; i < parts.size(); ++i) {
    const SweepMeta& m = parts[i].meta;
    const std::string who = i < names.size() ? names[i] : "part " + std::to_string(i + 1);
    const std::string first = names.empty() ? "part 1" : names[0];
    if (m.campaign != out.meta.campaign || m.seed != out.meta.seed || m.rows != out.meta.rows) {
      diag.error({who, 0}, "belongs to another campaign (campaign " + m.campaign + ", seed " +
                               std::to_string(m.seed) + ", " + std::to_string(m.rows) +
                               " rows) than " + first + " (campaign " + out.meta.campaign +
                               ", seed " + std::to_string(out.meta.seed) + ", " +
                               std::to_string(out.meta.rows) + " rows); not merged");
      return false;
    }
    for (const auto& r : parts[i].rows) {
      auto it = rows.find(r.index);
      if (it != rows.end()) {
        if (caseFileLine(it->second) != caseFileLine(r)) {
          diag.error({who, 0}, "row " + std::to_string(r.index) +
                                   " differs from the same row of an earlier part");
          return false;
        }
        continue;
      }
      rows.emplace(r.index, r);
    }
  }
  for (auto& [k, r] : rows) out.rows.push_back(std::move(r));
  return true;
}

std::string caseFileText(const SweepTable& t) {
  std::string s = caseFileHeader(t.meta);
  for (const auto& r : t.rows) s += caseFileLine(r);
  return s;
}

bool writeSweepReports(const SweepTable& t, const std::string& dir, Diagnostics& diag) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    diag.error({dir, 0}, "cannot create the folder: " + ec.message());
    return false;
  }
  return writeFileAtomically((fs::path(dir) / "sweep.json").string(), sweepJson(t), diag) &&
         writeFileAtomically((fs::path(dir) / "sweep.csv").string(), sweepCsv(t), diag);
}

bool runSweepToDir(const SweepModel& sm, const std::string& dir, SweepRunOptions opt,
                   SweepTable& table, SweepDirResult& result, Diagnostics& diag) {
  result = SweepDirResult{};
  try {
    opt.validate();
  } catch (const MaxqError& e) {
    diag.add(e.toDiagnostic());
    return false;
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    diag.error({dir, 0}, "cannot create the output folder: " + ec.message());
    return false;
  }
  const std::string casePath = (fs::path(dir) / "cases.tsv").string();
  SweepTable existing;
  existing.meta = sm.meta;
  if (fs::exists(casePath)) {
    SweepTable onDisk;
    if (!readCaseFile(casePath, onDisk, diag, &result.dropped)) return false;
    if (onDisk.meta.campaign != sm.meta.campaign || onDisk.meta.seed != sm.meta.seed ||
        onDisk.meta.rows != sm.meta.rows) {
      diag.error({casePath, 1},
                 "holds another campaign (campaign " + onDisk.meta.campaign + ", seed " +
                     std::to_string(onDisk.meta.seed) + ", " + std::to_string(onDisk.meta.rows) +
                     " rows) than this run (campaign " + sm.meta.campaign + ", seed " +
                     std::to_string(sm.meta.seed) + ", " + std::to_string(sm.meta.rows) +
                     " rows); use another output folder (the dataset or its model changed?)");
      return false;
    }
    existing.rows = std::move(onDisk.rows);
  }
  result.resumed = static_cast<long>(existing.rows.size());
  // Rewrite the file without cut lines before appending.
  if (!writeFileAtomically(casePath, caseFileText(existing), diag)) return false;
  for (const auto& r : existing.rows) opt.skip.push_back(r.index);
  std::sort(opt.skip.begin(), opt.skip.end());
  std::FILE* f = std::fopen(casePath.c_str(), "ab");
  if (!f) {
    diag.error({casePath, 0}, "cannot append to the case file");
    return false;
  }
  bool writeFailed = false;
  auto userOnRow = opt.onRow;
  opt.onRow = [&](const SweepRow& row, long done, long total) {
    const std::string line = caseFileLine(row);
    if (std::fwrite(line.data(), 1, line.size(), f) != line.size() || std::fflush(f) != 0) {
      writeFailed = true;
      return false;
    }
    return userOnRow ? userOnRow(row, done, total) : true;
  };
  std::vector<SweepRow> ran = runSweep(sm, opt);
  std::fclose(f);
  result.ran = static_cast<long>(ran.size());
  if (writeFailed) {
    diag.error({casePath, 0},
               "writing the case file failed (disk full?); the rows written so far are kept");
    return false;
  }
  const long expected =
      static_cast<long>(shardRows(sm.spec.rows(), opt.shardIndex, opt.shardCount).size());
  SweepTable all;
  int dropped = 0;
  if (!readCaseFile(casePath, all, diag, &dropped)) return false;
  long inShard = 0;
  for (const auto& r : all.rows)
    if ((r.index % opt.shardCount) == opt.shardIndex - 1) ++inShard;
  result.cancelled = inShard < expected;
  table = all;
  return writeSweepReports(all, dir, diag);
}

std::string defaultSweepOutputDir(const std::string& inputFile, const std::string& title) {
  return (fs::path(inputFile).parent_path() / ("sweep_" + slugify(title))).string();
}

long sweepRowsInDir(const std::string& dir, long* total, std::string* campaign) {
  if (total) *total = 0;
  if (campaign) campaign->clear();
  const std::string p = (fs::path(dir) / "cases.tsv").string();
  std::error_code ec;
  if (!fs::exists(p, ec)) return 0;
  SweepTable t;
  Diagnostics d;
  if (!readCaseFile(p, t, d)) return 0;
  if (total) *total = t.meta.rows;
  if (campaign) *campaign = t.meta.campaign;
  return static_cast<long>(t.rows.size());
}

bool clearSweepDir(const std::string& dir, Diagnostics& diag) {
  for (const char* f : {"cases.tsv", "sweep.json", "sweep.csv"}) {
    std::error_code ec;
    fs::remove(fs::path(dir) / f, ec);
    if (ec) {
      diag.error({(fs::path(dir) / f).string(), 0}, "cannot remove: " + ec.message());
      return false;
    }
  }
  return true;
}

std::string rowInputText(const SweepModel& sm, long r) {
  InpFile m;
  const SweepRow row = runSweepRow(sm, r, false, nullptr, &m);
  if (row.error)
    throw MaxqError("row " + std::to_string(r) + " does not build: " + row.note, sm.spec.where);
  for (size_t d = 0; d < m.datasets.size() && d < sm.model.datasets.size(); ++d) {
    Dataset& ds = m.datasets[d];
    const Dataset& orig = sm.model.datasets[d];
    for (size_t i = 0; i < ds.lines.size() && i < orig.lines.size(); ++i) {
      const InpLine& l = ds.lines[i];
      if (l.values == orig.lines[i].values) continue;
      const long raw = static_cast<long>(l.line) - ds.where.line;
      if (raw < 0 || raw >= static_cast<long>(ds.rawLines.size())) continue;
      const std::string& text = ds.rawLines[static_cast<size_t>(raw)];
      const auto colon = text.rfind(':');
      if (colon == std::string::npos) continue;
      std::string values;
      for (size_t k = 0; k < l.values.size(); ++k) values += (k ? "  " : "") + l.values[k];
      ds.rawLines[static_cast<size_t>(raw)] = text.substr(0, colon + 1) + " " + values;
    }
  }
  if (!m.datasets.empty()) {
    std::vector<std::string> note = {
        "! Row " + std::to_string(r) + " of the sweep '" + sm.spec.title + "' (campaign " +
            sm.meta.campaign + ", seed " + std::to_string(sm.meta.seed) + "): case " +
            std::to_string(row.caseIndex) +
            (row.failedEngine ? ", engine " + std::to_string(row.failedEngine) + " failed"
                              : std::string()) +
            ".",
        "! Exported by the MaxQ sweep from " + fs::path(sm.spec.modelFile).filename().string() +
            "; the lines holding the row's numbers are rewritten, every other line is the model file's."};
    auto& pre = m.datasets.front().preamble;
    pre.insert(pre.begin(), note.begin(), note.end());
  }
  return inpText(m);
}

bool processSweepDataset(const Dataset& dataset, RunContext& ctx) {
  if (!ctx.inp) {
    ctx.diag->error(dataset.where, "a sweep needs the input file that holds it");
    return false;
  }
  SweepModel sm;
  if (!prepareSweep(dataset, *ctx.inp, sm, *ctx.diag)) return false;
  SweepRunOptions opt;
  opt.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  SweepTable t;
  t.meta = sm.meta;
  t.rows = runSweep(sm, opt);
  ctx.logLine(std::string(dataset.keyword == kDispersionKeyword ? "Dispersion Analysis: "
                                                                : "Engine Failure Sweep: ") +
              dataset.title + " (" + std::to_string(t.rows.size()) + " rows, worst first)");
  std::istringstream is(sweepMarkdownTable(t));
  for (std::string l; std::getline(is, l);) ctx.logLine("  " + l);
  return true;
}

}  // namespace maxq
