#include "project/sim_processor.hpp"

#include "common/limits.hpp"
#include "common/parse_number.hpp"
#include "common/paths.hpp"
#include "common/text.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <sstream>

#include "io/inp_file.hpp"
#include "project/dataset_kinds.hpp"
#include "project/sim_figures.hpp"
#include "sim/input_table.hpp"

namespace maxq {

namespace {

std::string fmtNumber(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
PathPolicy policyOf(const std::string& projectDir) {
  PathPolicy p;
  p.projectDir = projectDir;
  return p;
}

class LineParser {
 public:
  LineParser(const Dataset& d, const InpLine& l, Diagnostics& diag)
      : m_at(d.at(l)), m_diag(diag), m_f(splitTrimmed(l.valueText, ',')) {}
  const std::vector<std::string>& fields() const { return m_f; }
  bool count(size_t minN, size_t maxN, const std::string& what) {
    if (m_f.size() >= minN && m_f.size() <= maxN && !(m_f.size() == 1 && m_f[0].empty()))
      return true;
    std::ostringstream os;
    os << "expected "
       << (minN == maxN ? std::to_string(minN)
                        : std::to_string(minN) + " to " + std::to_string(maxN))
       << " comma-separated values (" << what << ") after ':', found "
       << (m_f.size() == 1 && m_f[0].empty() ? 0 : m_f.size());
    m_diag.error(m_at, os.str());
    return false;
  }
  bool number(size_t i, double& v, const std::string& what) {
    if (i < m_f.size() && parseNumber(m_f[i], v)) return true;
    m_diag.error(m_at, "value " + std::to_string(i + 1) + " (" + what + "): '" +
                           (i < m_f.size() ? m_f[i] : "") + "' is not a number");
    return false;
  }
  const SourceLocation& at() const { return m_at; }

 private:
  SourceLocation m_at;
  Diagnostics& m_diag;
  std::vector<std::string> m_f;
};

// A Phase line as read: the phase's start time and system title, at its line.
struct PhaseLine {
  double start;
  std::string title;
  SourceLocation at;
};

// What the data lines give besides the spec itself: the phases in input order, the limit
// channels (applied to every phase), the initial states of the first phase, and whether the
// Duration and Output Interval lines were read (the latter's line for the run-length check).
struct SimulationLines {
  std::vector<PhaseLine> phases;
  std::vector<LimitChannel> limits;
  std::map<std::string, double> initial;
  bool haveDuration = false, haveInterval = false;
  SourceLocation intervalAt;
};

// "Phase (start time, system title) : t, title": the system must be in the systems file.
void parsePhaseLine(LineParser& p, const SourceLocation& at, const QdrFile& qdr, Diagnostics& diag,
                    std::vector<PhaseLine>& phases) {
  const auto& f = p.fields();
  double t;
  if (p.count(2, 2, "start time, system title") && p.number(0, t, "start time")) {
    if (!qdr.findSystem(f[1]))
      diag.error(at, "system '" + f[1] + "' is not in the systems file");
    else
      phases.push_back({t, f[1], at});
  }
}

// "Limit (z output, v input, lower, upper[, name])": a limit channel with lower < upper.
void parseLimitLine(LineParser& p, const SourceLocation& at, Diagnostics& diag,
                    std::vector<LimitChannel>& limits) {
  const auto& f = p.fields();
  LimitChannel ch;
  if (p.count(4, 5, "z output, v input, lower, upper[, name]") &&
      p.number(2, ch.lower, "lower limit") && p.number(3, ch.upper, "upper limit")) {
    ch.output = f[0];
    ch.input = f[1];
    ch.name = f.size() > 4 ? f[4] : "";
    if (!(ch.lower < ch.upper))
      diag.error(at, "lower limit " + f[2] + " must be below upper limit " + f[3]);
    else
      limits.push_back(ch);
  }
}

// Values 2.. of an Input line as numbers into v (v[0] unused, v has one entry per field); false
// (reported) on a wrong count or the first value that is not a number.
bool inputNumbers(LineParser& p, size_t minN, size_t maxN, const std::string& what,
                  std::vector<double>& v) {
  const auto& f = p.fields();
  if (!p.count(minN, maxN, what)) return false;
  v.assign(f.size(), 0.0);
  for (size_t i = 1; i < f.size(); ++i)
    if (!p.number(i, v[i], what)) return false;
  return true;
}

// The 0-based column of `tab` that value 3 of an Input Table line names: a 1-based column
// number, or a column name (-1 when there is none of that name); column 0 without value 3.
// False (reported) when the number is out of range.
bool inputTableColumn(const InputTable& tab, const std::vector<std::string>& f,
                      const SourceLocation& at, Diagnostics& diag, int& col) {
  col = 0;
  double c;
  std::string why;
  if (f.size() > 2 && parseNumber(f[2], c) &&
      !parseInteger(f[2], 1, std::max(1, tab.ninputs()), col, &why)) {
    diag.error(at, "column of input table " + quoteForMessage(f[1], 200) + ": " + why);
    col = -1;
    return false;
  }
  if (f.size() > 2 && parseNumber(f[2], c)) {
    col -= 1;
  } else if (f.size() > 2) {
    col = findSignal(
        [&] {
          std::vector<Signal> s;
          for (const auto& n : tab.names) s.push_back({n, ""});
          return s;
        }(),
        f[2]);
  }
  return true;
}

// "Input Table (input, csv file[, column])": the signal u(t) of one column of a CSV input table,
// read relative to the project folder under `policy`. False (reported) on any error.
bool parseTableInput(LineParser& p, const SourceLocation& at, const PathPolicy& policy,
                     Diagnostics& diag, InputSignal& sig) {
  const auto& f = p.fields();
  if (!p.count(2, 3, "input, csv file[, column]")) return false;
  std::string tablePath;
  if (!resolveProjectPath(policy, f[1], PathUse::Input, at, diag, tablePath, "input table"))
    return false;
  Diagnostics td;
  const InputTable tab = readInputTableCsv(tablePath, td);
  if (td.hasErrors()) {
    diag.error(at, "input table " + quoteForMessage(f[1], 200) + " has errors:");
    appendFileDiagnostics(diag, td, tablePath, policy.projectDir);
    return false;
  }
  int col = 0;
  if (!inputTableColumn(tab, f, at, diag, col)) return false;
  if (col < 0 || col >= tab.ninputs()) {
    diag.error(at,
               "input table '" + f[1] + "' has no column '" + (f.size() > 2 ? f[2] : "1") + "'");
    return false;
  }
  std::vector<double> tt(tab.t.data(), tab.t.data() + tab.t.size()), uu(tab.t.size());
  for (Eigen::Index k = 0; k < tab.t.size(); ++k) uu[k] = tab.u(k, col);
  sig = InputSignal::table(tt, uu);
  return true;
}

// "Input <kind> (input, ...)": the signal of the kind (Step, Ramp, Lag, Second Order, Sine,
// Constant, Table) into sig. False (reported) on any error.
bool parseInputSignal(const InpLine& l, LineParser& p, const SourceLocation& at,
                      const PathPolicy& policy, Diagnostics& diag, InputSignal& sig) {
  const std::string kind = trimCopy(lowerCopy(l.label).substr(5));
  const auto& f = p.fields();
  std::vector<double> v;
  auto nums = [&](size_t minN, size_t maxN, const std::string& what) {
    return inputNumbers(p, minN, maxN, what, v);
  };
  bool ok = true;
  if (kind.starts_with("step")) {
    ok = nums(3, 3, "input, amplitude, time");
    if (ok) sig = InputSignal::step(v[1], v[2]);
  } else if (kind.starts_with("ramp")) {
    ok = nums(3, 4, "input, slope, start[, end]");
    if (ok) sig = InputSignal::ramp(v[1], v[2], f.size() > 3 ? v[3] : InputSignal::INFINITY_TIME);
  } else if (kind.starts_with("lag")) {
    ok = nums(4, 4, "input, amplitude, time, tau");
    if (ok) sig = InputSignal::lag(v[1], v[2], v[3]);
  } else if (kind.starts_with("second")) {
    ok = nums(5, 5, "input, amplitude, time, wn, zeta");
    if (ok) sig = InputSignal::secondOrder(v[1], v[2], v[3], v[4]);
  } else if (kind.starts_with("sine")) {
    ok = nums(3, 5, "input, amplitude, omega[, phase, time]");
    if (ok)
      sig = InputSignal::sine(v[1], v[2], f.size() > 3 ? v[3] : 0.0, f.size() > 4 ? v[4] : 0.0);
  } else if (kind.starts_with("constant")) {
    ok = nums(2, 2, "input, value");
    if (ok) sig = InputSignal::constant(v[1]);
  } else if (kind.starts_with("table")) {
    ok = parseTableInput(p, at, policy, diag, sig);
  } else {
    diag.error(at, "unknown input kind '" + trimCopy(l.label.substr(5)) +
                       "' (known: Step, Ramp, Lag, Second Order, Sine, Constant, Table)");
    ok = false;
  }
  return ok;
}

// An Input line: its signal is added to the scenario's input of that name; a MaxqError from the
// signal is reported at the line.
void parseInputLine(const InpLine& l, LineParser& p, const SourceLocation& at,
                    const PathPolicy& policy, Diagnostics& diag, SimulationSpec& spec) {
  const auto& f = p.fields();
  try {
    InputSignal sig;
    if (parseInputSignal(l, p, at, policy, diag, sig)) spec.scenario.inputs[f[0]] += sig;
  } catch (const MaxqError& e) {
    diag.error(at, e.message());
  }
}

// "Method : Exact | BDF | Adams" (any case).
void parseMethodLine(const InpLine& l, const SourceLocation& at, Diagnostics& diag,
                     SimulationSpec& spec) {
  const std::string m = lowerCopy(trimCopy(l.valueText));
  if (m == "bdf")
    spec.options.integrator.method = IntegratorOptions::Method::Bdf;
  else if (m == "adams")
    spec.options.integrator.method = IntegratorOptions::Method::Adams;
  else if (m == "exact")
    spec.options.integrator.method = IntegratorOptions::Method::Exact;
  else
    diag.error(at, "method must be Exact, BDF or Adams, not '" + trimCopy(l.valueText) + "'");
}

// One data line of the dataset, by its label, into spec or `lines` (Figure and Plot Panel lines
// are left to parseSimulationFigures).
void parseSimulationLine(const Dataset& ds, const InpLine& l, const QdrFile& qdr,
                         const PathPolicy& policy, Diagnostics& diag, SimulationSpec& spec,
                         SimulationLines& lines) {
  const SourceLocation at = ds.at(l);
  if (!l.hasColon) {
    diag.error(at, "expected 'label : values', found '" + trimCopy(l.text) + "'");
    return;
  }
  if (isFigureLineLabel(l.label)) return;  // Figure / Plot Panel: parseSimulationFigures
  LineParser p(ds, l, diag);
  const std::string label = lowerCopy(l.label);
  const auto& f = p.fields();
  if (label.starts_with("phase")) {
    parsePhaseLine(p, at, qdr, diag, lines.phases);
  } else if (label.starts_with("limit")) {
    parseLimitLine(p, at, diag, lines.limits);
  } else if (label.starts_with("input")) {
    parseInputLine(l, p, at, policy, diag, spec);
  } else if (label.starts_with("duration")) {
    if (p.count(1, 1, "seconds") && p.number(0, spec.scenario.tEnd, "duration"))
      lines.haveDuration = true;
  } else if (label.starts_with("output interval")) {
    if (p.count(1, 1, "seconds") && p.number(0, spec.options.outputInterval, "output interval"))
      lines.haveInterval = true;
    lines.intervalAt = at;
  } else if (label.starts_with("output file")) {
    spec.outputFile = trimCopy(l.valueText);
    spec.outputWhere = at;
  } else if (label.starts_with("record")) {
    for (const auto& s : f)
      if (!s.empty()) spec.scenario.record.push_back(s);
  } else if (label.starts_with("initial state")) {
    double v;
    if (p.count(2, 2, "state name, value") && p.number(1, v, "value")) lines.initial[f[0]] = v;
  } else if (label.starts_with("method")) {
    parseMethodLine(l, at, diag, spec);
  } else if (label.starts_with("relative tolerance")) {
    p.count(1, 1, "relTol") && p.number(0, spec.options.integrator.relTol, "relative tolerance");
  } else if (label.starts_with("absolute tolerance")) {
    p.count(1, 1, "absTol") && p.number(0, spec.options.integrator.absTol, "absolute tolerance");
  } else {
    diag.error(
        at,
        "unknown line '" + l.label +
            "' (known: Phase, Limit, Input <kind>, Duration, Output Interval, Output File, Record, "
            "Initial State, Method, Relative Tolerance, Absolute Tolerance, Figure, Plot Panel)");
  }
}

// The run length: output interval dt > 0, duration > 0, and duration / dt + 1 output rows within
// limits::kMaxSimulationRows; reported at the Output Interval line.
void checkRunLength(const SimulationSpec& spec, const SourceLocation& intervalAt,
                    Diagnostics& diag) {
  const double dt = spec.options.outputInterval, rows = spec.scenario.tEnd / dt + 1;
  if (!(dt > 0))
    diag.error(intervalAt, "the output interval must be > 0 s, found " + fmtNumber(dt));
  else if (!(spec.scenario.tEnd > 0))
    diag.error(intervalAt, "the duration must be > 0 s, found " + fmtNumber(spec.scenario.tEnd));
  else if (!(rows <= static_cast<double>(limits::kMaxSimulationRows)))
    diag.error(intervalAt,
               "duration " + fmtNumber(spec.scenario.tEnd) + " s / output interval " +
                   fmtNumber(dt) + " s gives " + fmtNumber(rows) + " output rows; the limit is " +
                   std::to_string(limits::kMaxSimulationRows) + " rows (docs/limits.md)");
}

// The scenario's phases from the Phase lines: each phase's plant from the systems file, the
// limits on every phase, the initial states on the first; start times must increase.
void buildPhases(const QdrFile& qdr, const SimulationLines& lines, Diagnostics& diag,
                 SimulationSpec& spec) {
  const std::vector<PhaseLine>& phases = lines.phases;
  for (size_t i = 0; i < phases.size(); ++i) {
    SimPhase ph;
    ph.plant = *qdr.findSystem(phases[i].title);
    ph.name = phases[i].title;
    ph.startTime = phases[i].start;
    if (i == 0) ph.initialStates = lines.initial;
    // Limits apply to every phase.
    ph.limits = lines.limits;
    if (i > 0 && !(phases[i].start > phases[i - 1].start))
      diag.error(phases[i].at, "phase start times must increase");
    spec.scenario.phases.push_back(std::move(ph));
  }
}

}  // namespace

bool parseSimulationDataset(const Dataset& ds, const QdrFile& qdr, const std::string& projectDir,
                            Diagnostics& diag, SimulationSpec& spec) {
  return parseSimulationDataset(ds, qdr, policyOf(projectDir), diag, spec);
}

bool parseSimulationDataset(const Dataset& ds, const QdrFile& qdr, const PathPolicy& policy,
                            Diagnostics& diag, SimulationSpec& spec) {
  const int errors0 = diag.errorCount();
  spec = {};
  SimulationLines lines;
  for (const InpLine* lp : ds.dataLines())
    parseSimulationLine(ds, *lp, qdr, policy, diag, spec, lines);
  parseSimulationFigures(ds, diag, spec.figures);
  if (lines.haveDuration && lines.haveInterval) checkRunLength(spec, lines.intervalAt, diag);
  if (lines.phases.empty() && diag.errorCount() == errors0)
    diag.error(ds.titleWhere,
               "simulation '" + ds.title + "' has no 'Phase (start time, system title)' line");
  if (!lines.haveDuration)
    diag.error(ds.titleWhere, "simulation '" + ds.title + "' has no 'Duration (sec)' line");
  if (!lines.haveInterval)
    diag.error(ds.titleWhere, "simulation '" + ds.title + "' has no 'Output Interval (sec)' line");
  buildPhases(qdr, lines, diag, spec);
  // A first phase may start after 0: the run starts at the first phase's start time.
  if (lines.haveDuration && !lines.phases.empty())
    spec.scenario.tEnd = lines.phases[0].start + spec.scenario.tEnd;
  return diag.errorCount() == errors0;
}

bool runSimulation(const Dataset& ds, const QdrFile& qdr, const std::string& projectDir,
                   const std::string& csvPath, Diagnostics& diag, std::ostream* log,
                   SimResult* out) {
  return runSimulation(ds, qdr, policyOf(projectDir), csvPath, diag, log, out);
}

bool runSimulation(const Dataset& ds, const QdrFile& qdr, const PathPolicy& policy,
                   const std::string& csvPath, Diagnostics& diag, std::ostream* log,
                   SimResult* out) {
  SimulationSpec spec;
  if (!parseSimulationDataset(ds, qdr, policy, diag, spec)) return false;
  std::string path = csvPath;
  if (path.empty()) {
    if (spec.outputFile.empty()) {
      diag.error(ds.titleWhere, "simulation '" + ds.title + "' has no 'Output File' line",
                 "csvPath");
      return false;
    }
    if (!resolveProjectPath(policy, spec.outputFile, PathUse::Output, spec.outputWhere, diag, path,
                            "output file"))
      return false;
  } else {
    for (const auto& f : policy.protectedFiles)
      if (!f.empty() && sameFile(path, f)) {
        diag.error(
            {}, "the output file " + quoteForMessage(path, 200) + " is " +
                    (f == ds.where.file ? "the input file being run" : "the systems file in use") +
                    ", which must not be overwritten; choose another name");
        return false;
      }
  }
  SimResult r;
  try {
    r = simulate(spec.scenario, spec.options);
  } catch (const MaxqError& e) {
    diag.error(ds.titleWhere, "simulation '" + ds.title + "': " + e.message());
    return false;
  }
  // The figures' columns exist only now: each unknown one is an error at its Plot Panel line.
  if (!checkFigureColumns(spec.figures, r.columns, diag)) return false;
  if (!writeFileAtomically(path, simResultCsv(r), diag, FileDurability::Regenerable)) return false;
  if (log) {
    *log << "Simulation: " << ds.title << ": " << r.t.size() << " rows x " << r.columns.size()
         << " signals, " << r.stats.steps << " steps -> " << path << '\n';
    for (const auto& s : r.switches)
      *log << "  switch at t = " << s.time << " s to '" << s.to << "': " << s.carried.size()
           << " states carried, " << s.startedAtZero.size() << " new at 0, "
           << s.givenInitial.size() << " given, " << s.dropped.size() << " dropped\n";
    std::istringstream rep(r.limitReport());
    std::string line;
    while (std::getline(rep, line)) *log << "  " << line << '\n';
    for (const auto& n : r.notes) *log << "  note: " << n << '\n';
  }
  if (out) *out = std::move(r);
  return true;
}

bool processSimulationDataset(const Dataset& ds, RunContext& ctx) {
  if (!ctx.qdr || !ctx.diag) return false;
  return runSimulation(ds, *ctx.qdr, ctx.pathPolicy(), "", *ctx.diag, ctx.log);
}

bool simulateDatasetOf(const std::string& inpPath, const std::string& qdrPath,
                       const std::string& title, SimResult& result, Diagnostics& diag) {
  const int before = diag.errorCount();
  const InpFile inp = readInpFile(inpPath, diag);
  const QdrFile qdr = QdrFile::load(qdrPath, diag);
  if (diag.errorCount() > before) return false;
  const Dataset* ds = inp.require(kSimulationKeyword, title, {inpPath, 0}, diag);
  SimulationSpec spec;
  if (!ds || !parseSimulationDataset(
                 *ds, qdr, std::filesystem::path(inpPath).parent_path().string(), diag, spec))
    return false;
  result = simulate(spec.scenario, spec.options);
  return true;
}

}  // namespace maxq
