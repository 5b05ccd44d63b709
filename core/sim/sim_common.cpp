#include "common/limits.hpp"
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

#include "common/diagnostics.hpp"
#include "sim/sim_internal.hpp"

namespace maxq::sim_detail {

std::string fmtNum(double v) {
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

namespace {

// Resolves a phase against the scenario: which inputs are external, which are limited, what is
// recorded. Throws MaxqError with names on any inconsistency.
PhaseModel buildPhase(const SimPhase& ph, const SimScenario& sc,
                      const std::vector<std::string>& record, std::vector<Signal>* columnsOut) {
  PhaseModel pm;
  pm.src = &ph;
  StateSpace P = ph.plant;
  if (!P.consistent()) P.validate();
  pm.name = ph.name.empty() ? P.title : ph.name;
  const std::string who = "phase '" + pm.name + "'";
  pm.n = P.nstates();
  if (pm.n == 0) throw MaxqError(who + ": the system has no states; nothing to integrate");
  {
    std::set<std::string> seen;
    for (const auto& s : P.states)
      if (!seen.insert(s.name).second)
        throw MaxqError(
            who + ": state name '" + s.name +
            "' appears twice; states are carried across phases by name, so names must be unique");
  }
  const int nlim = static_cast<int>(ph.limits.size());
  std::vector<int> zRow(nlim), vCol(nlim);
  std::vector<bool> inputIsV(P.ninputs(), false), outputIsZ(P.noutputs(), false);
  pm.lower.resize(nlim);
  pm.upper.resize(nlim);
  for (int k = 0; k < nlim; ++k) {
    const auto& L = ph.limits[k];
    zRow[k] = findSignal(P.outputs, L.output);
    vCol[k] = findSignal(P.inputs, L.input);
    const std::string ch = "limit channel " + std::to_string(k + 1) + " ('" +
                           (L.name.empty() ? L.output : L.name) + "')";
    if (zRow[k] < 0)
      throw MaxqError(who + ": " + ch + ": output '" + L.output + "' not found among the " +
                      std::to_string(P.noutputs()) + " outputs of system '" + P.title + "'");
    if (vCol[k] < 0)
      throw MaxqError(who + ": " + ch + ": input '" + L.input + "' not found among the " +
                      std::to_string(P.ninputs()) + " inputs of system '" + P.title + "'");
    if (std::isnan(L.lower) || std::isnan(L.upper) || !(L.lower < L.upper))
      throw MaxqError(who + ": " + ch + ": lower limit " + fmtNum(L.lower) +
                      " must be below upper limit " + fmtNum(L.upper));
    if (inputIsV[vCol[k]] || outputIsZ[zRow[k]])
      throw MaxqError(who + ": " + ch + " reuses input '" + L.input + "' or output '" + L.output +
                      "' of another limit channel");
    inputIsV[vCol[k]] = true;
    outputIsZ[zRow[k]] = true;
    pm.lower(k) = L.lower;
    pm.upper(k) = L.upper;
    pm.limitNames.push_back(L.name.empty() ? L.output : L.name);
  }
  for (int k = 0; k < nlim; ++k)
    for (int j = 0; j < nlim; ++j)
      if (P.D(zRow[k], vCol[j]) != 0.0)
        throw MaxqError(
            who + ": limited output '" + P.outputs[zRow[k]].name +
            "' feeds through directly (D = " + fmtNum(P.D(zRow[k], vCol[j])) +
            ") from limited input '" + P.inputs[vCol[j]].name +
            "'; D_zv must be 0 (an algebraic loop through a saturation is not supported)");
  std::vector<int> wCol;
  for (int j = 0; j < P.ninputs(); ++j)
    if (!inputIsV[j]) {
      wCol.push_back(j);
      pm.wNames.push_back(P.inputs[j].name);
      auto it = sc.inputs.find(P.inputs[j].name);
      pm.wSignal.push_back(it == sc.inputs.end() || it->second.isZero() ? nullptr : &it->second);
    }
  const int nw = static_cast<int>(wCol.size());
  pm.A = P.A;
  pm.Bw.resize(pm.n, nw);
  pm.Bv.resize(pm.n, nlim);
  pm.Cz.resize(nlim, pm.n);
  pm.Dzw.resize(nlim, nw);
  for (int j = 0; j < nw; ++j) pm.Bw.col(j) = P.B.col(wCol[j]);
  for (int k = 0; k < nlim; ++k) {
    pm.Bv.col(k) = P.B.col(vCol[k]);
    pm.Cz.row(k) = P.C.row(zRow[k]);
    for (int j = 0; j < nw; ++j) pm.Dzw(k, j) = P.D(zRow[k], wCol[j]);
  }
  // Recorded columns.
  const int nrec = static_cast<int>(record.size());
  pm.Cr = Eigen::MatrixXd::Zero(nrec, pm.n);
  pm.Drw = Eigen::MatrixXd::Zero(nrec, nw);
  pm.Drv = Eigen::MatrixXd::Zero(nrec, nlim);
  pm.recV.assign(nrec, -1);
  std::vector<Signal> cols(nrec);
  for (int c = 0; c < nrec; ++c) {
    const int o = findSignal(P.outputs, record[c]);
    if (o >= 0) {
      pm.Cr.row(c) = P.C.row(o);
      for (int j = 0; j < nw; ++j) pm.Drw(c, j) = P.D(o, wCol[j]);
      for (int k = 0; k < nlim; ++k) pm.Drv(c, k) = P.D(o, vCol[k]);
      cols[c] = P.outputs[o];
      continue;
    }
    int v = -1;
    for (int k = 0; k < nlim; ++k)
      if (ph.limits[k].input == record[c]) v = k;
    if (v < 0)
      throw MaxqError(who + ": recorded signal '" + record[c] +
                      "' is neither an output of system '" + P.title +
                      "' nor the input of one of its limit channels");
    pm.recV[c] = v;
    cols[c] = P.inputs[vCol[v]];
  }
  if (columnsOut) {
    if (columnsOut->empty()) {
      *columnsOut = cols;
    } else {
      for (int c = 0; c < nrec; ++c)
        if ((*columnsOut)[c].unit != cols[c].unit)
          throw MaxqError(who + ": recorded signal '" + record[c] + "' has unit '" + cols[c].unit +
                          "' but '" + (*columnsOut)[c].unit + "' in an earlier phase");
    }
  }
  return pm;
}

}  // namespace

Prepared prepare(const SimScenario& sc, const SimOptions& opt, SimResult& res) {
  Prepared p;
  if (sc.phases.empty()) throw MaxqError("simulation: no phases given");
  const double t0 = sc.phases[0].startTime;
  if (!std::isfinite(t0) || !std::isfinite(sc.tEnd) || !(sc.tEnd > t0))
    throw MaxqError("simulation: end time " + fmtNum(sc.tEnd) + " must be after the start time " +
                    fmtNum(t0));
  for (size_t i = 1; i < sc.phases.size(); ++i)
    if (!(sc.phases[i].startTime > sc.phases[i - 1].startTime) ||
        !(sc.phases[i].startTime < sc.tEnd))
      throw MaxqError("simulation: phase " + std::to_string(i + 1) + " starts at " +
                      fmtNum(sc.phases[i].startTime) +
                      "; phase start times must increase and lie before the end time " +
                      fmtNum(sc.tEnd));

  for (size_t i = 0; i < sc.phases.size(); ++i) {
    const StateSpace& g = sc.phases[i].plant;
    const char* bad = !g.A.allFinite()   ? "A"
                      : !g.B.allFinite() ? "B"
                      : !g.C.allFinite() ? "C"
                      : !g.D.allFinite() ? "D"
                                         : nullptr;
    if (bad)
      throw MaxqError("simulation: the system '" + g.title + "' of phase " + std::to_string(i + 1) +
                      " has a non-finite entry "
                      "(NaN or Inf) in matrix " +
                      bad + "; it cannot be simulated");
  }

  // What to record (default: the non-limited outputs of phase 0).
  std::vector<std::string>& record = p.record;
  record = sc.record;
  if (record.empty()) {
    for (const auto& o : sc.phases[0].plant.outputs) {
      bool z = false;
      for (const auto& L : sc.phases[0].limits) z = z || L.output == o.name;
      if (!z) record.push_back(o.name);
    }
  }
  std::vector<PhaseModel>& models = p.models;
  for (const auto& ph : sc.phases) models.push_back(buildPhase(ph, sc, record, &res.columns));

  // Every input signal must drive something.
  for (const auto& [name, sig] : sc.inputs) {
    bool used = false;
    for (const auto& m : models)
      used = used || std::find(m.wNames.begin(), m.wNames.end(), name) != m.wNames.end();
    if (!used) {
      std::string list;
      for (const auto& w : models[0].wNames) list += (list.empty() ? "" : ", ") + w;
      throw MaxqError("simulation: input signal '" + name +
                      "' drives no external input of any phase (external inputs of phase '" +
                      models[0].name + "': " + (list.empty() ? "none" : list) + ")");
    }
  }
  for (const auto& m : models)
    for (size_t j = 0; j < m.wNames.size(); ++j)
      if (!m.wSignal[j] && !sc.inputs.count(m.wNames[j]))
        res.notes.push_back("phase '" + m.name + "': external input '" + m.wNames[j] +
                            "' has no signal; held at 0");

  // Breakpoints (input discontinuities and phase switches) inside (t0, tEnd).
  const double tolT = 1e-12 * std::max({1.0, std::abs(t0), std::abs(sc.tEnd)});
  std::vector<double>& brk = p.brk;
  for (const auto& [name, sig] : sc.inputs)
    for (double b : sig.breakpoints())
      if (b > t0 + tolT && b < sc.tEnd - tolT) brk.push_back(b);
  for (size_t i = 1; i < sc.phases.size(); ++i) brk.push_back(sc.phases[i].startTime);
  brk.push_back(sc.tEnd);
  std::sort(brk.begin(), brk.end());
  {
    std::vector<double> u;
    for (double b : brk)
      if (u.empty() || b - u.back() > tolT)
        u.push_back(b);
      else
        u.back() = std::max(u.back(), b);
    brk = std::move(u);
  }
  // Output grid.
  std::vector<double>& grid = p.grid;
  grid = opt.outputTimes;
  double mergeTol = tolT;
  if (grid.empty()) {
    const double dt = opt.outputInterval;
    const double rows = (sc.tEnd - t0) / dt * (1 + 1e-12);
    if (!(dt > 0) || !std::isfinite(rows) ||
        rows + 2 > static_cast<double>(limits::kMaxSimulationRows))
      throw MaxqError("simulation: the run " + fmtNum(t0) + ".." + fmtNum(sc.tEnd) +
                      " s with output interval " + fmtNum(dt) + " s gives " + fmtNum(rows + 1) +
                      " output rows; the limit is " + std::to_string(limits::kMaxSimulationRows) +
                      " rows (docs/limits.md)");
    const long count = static_cast<long>(std::floor(rows));
    grid.reserve(static_cast<size_t>(count + 2));
    for (long k = 0; k <= count; ++k) grid.push_back(t0 + static_cast<double>(k) * dt);
    if (sc.tEnd - grid.back() > 1e-9 * dt) grid.push_back(sc.tEnd);
    mergeTol = 1e-9 * dt;
  } else {
    if (grid.front() < t0 - tolT || grid.back() > sc.tEnd + tolT)
      throw MaxqError("simulation: output times " + fmtNum(grid.front()) + ".." +
                      fmtNum(grid.back()) + " must lie within the run " + fmtNum(t0) + ".." +
                      fmtNum(sc.tEnd));
  }

  p.t0 = t0;
  p.tolT = tolT;
  p.mergeTol = mergeTol;
  return p;
}

Eigen::VectorXd initialState(const SimScenario& sc, const PhaseModel& pm) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(pm.n);
  for (const auto& [name, value] : sc.phases[0].initialStates) {
    const int i = findSignal(sc.phases[0].plant.states, name);
    if (i < 0)
      throw MaxqError("phase '" + pm.name + "': initial state '" + name +
                      "' is not a state of system '" + sc.phases[0].plant.title + "'");
    x(i) = value;
  }
  return x;
}

RowSink::RowSink(int ncols, double mergeTol, const std::vector<double>& grid)
    : m_n(ncols), m_tol(mergeTol), m_grid(grid) {
  m_t.reserve(grid.size() + 16);
  m_data.reserve((grid.size() + 16) * static_cast<size_t>(ncols));
}

void RowSink::add(double t, const double* row) {
  if (!m_t.empty() && std::abs(t - m_t.back()) <= m_tol) {
    std::copy(row, row + m_n, m_data.end() - m_n);  // the later value at the same time wins
    return;
  }
  m_t.push_back(t);
  m_data.insert(m_data.end(), row, row + m_n);
}

bool RowSink::isGrid(double t) {
  while (m_gi < m_grid.size() && m_grid[m_gi] < t - m_tol) ++m_gi;
  return m_gi < m_grid.size() && std::abs(m_grid[m_gi] - t) <= m_tol;
}

void RowSink::finish(SimResult& res) const {
  const auto N = static_cast<Eigen::Index>(m_t.size());
  res.t = Eigen::Map<const Eigen::VectorXd>(m_t.data(), N);
  res.y.resize(N, m_n);
  if (m_n)
    res.y =
        Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            m_data.data(), N, m_n);
}

void LimitLog::change(const PhaseModel& pm, int k, int oldMode, int newMode, double t) {
  if (oldMode == newMode) return;
  const std::string& name = pm.limitNames[static_cast<size_t>(k)];
  if (oldMode != 0) {
    auto it = m_open.find(name);
    if (it != m_open.end()) {
      m_res.limitEvents[static_cast<size_t>(it->second)].end = t;
      m_open.erase(it);
    }
  }
  if (newMode != 0) {
    LimitEvent e;
    e.channel = name;
    e.upper = newMode > 0;
    e.limit = newMode > 0 ? pm.upper(k) : pm.lower(k);
    e.start = t;
    e.end = t;
    m_open[name] = static_cast<int>(m_res.limitEvents.size());
    m_res.limitEvents.push_back(e);
  }
  if (++m_count > m_max)
    throw MaxqError("simulation: more than " + std::to_string(m_max) +
                    " limit entries/exits by t = " + fmtNum(t) + " s (channel '" + name +
                    "' chatters?); raise maxEvents or check the loop");
}

void LimitLog::endMissing(const PhaseModel& oldPm, const PhaseModel& newPm, double t) {
  for (const auto& nm : oldPm.limitNames) {
    if (std::find(newPm.limitNames.begin(), newPm.limitNames.end(), nm) != newPm.limitNames.end())
      continue;
    auto it = m_open.find(nm);
    if (it != m_open.end()) {
      m_res.limitEvents[static_cast<size_t>(it->second)].end = t;
      m_open.erase(it);
    }
  }
}

void LimitLog::finish(double tEnd) {
  for (auto& [name, idx] : m_open) {
    m_res.limitEvents[static_cast<size_t>(idx)].end = tEnd;
    m_res.limitEvents[static_cast<size_t>(idx)].endedByRunEnd = true;
  }
  m_open.clear();
}

namespace {
double limitTol(double limit, double relTol) {
  return std::isfinite(limit) ? relTol * std::max(1.0, std::abs(limit)) : 0.0;
}
}  // namespace

bool onLimit(double z, double lo, double hi, double relTol) {
  return (std::isfinite(hi) && std::abs(z - hi) <= limitTol(hi, relTol)) ||
         (std::isfinite(lo) && std::abs(z - lo) <= limitTol(lo, relTol));
}

int restartMode(double z, double zd, double lo, double hi, int m, double relTol) {
  const bool finHi = std::isfinite(hi), finLo = std::isfinite(lo);  // one-sided limits: +-inf
  const double tolHi = limitTol(hi, relTol), tolLo = limitTol(lo, relTol);
  if (finHi && z > hi + tolHi) return 1;
  if (finLo && z < lo - tolLo) return -1;
  const bool atHi = finHi && std::abs(z - hi) <= tolHi, atLo = finLo && std::abs(z - lo) <= tolLo;
  if (!atHi && !atLo) return 0;
  if (m != 0 && ((atHi && m > 0) || (atLo && m < 0)) && zd == 0) return m;
  return atHi ? (zd > 0 ? 1 : 0) : (zd < 0 ? -1 : 0);
}

Carried carryAcross(const SimPhase& oldPh, const SimPhase& newPh, const PhaseModel& oldPm,
                    const PhaseModel& newPm, const Eigen::VectorXd& xs,
                    const std::vector<int>& oldModes, double t) {
  Carried out;
  PhaseSwitch& rep = out.report;
  rep.time = t;
  rep.from = oldPm.name;
  rep.to = newPm.name;
  out.x = Eigen::VectorXd::Zero(newPm.n);
  for (const auto& [name, value] : newPh.initialStates)
    if (findSignal(newPh.plant.states, name) < 0)
      throw MaxqError("phase '" + newPm.name + "': initial state '" + name +
                      "' is not a state of system '" + newPh.plant.title + "'");
  for (int i = 0; i < newPm.n; ++i) {
    const Signal& s = newPh.plant.states[static_cast<size_t>(i)];
    const int j = findSignal(oldPh.plant.states, s.name);
    if (j >= 0) {
      if (oldPh.plant.states[static_cast<size_t>(j)].unit != s.unit)
        throw MaxqError("phase switch at t = " + fmtNum(t) + " s: state '" + s.name +
                        "' has unit '" + oldPh.plant.states[static_cast<size_t>(j)].unit +
                        "' in phase '" + oldPm.name + "' but '" + s.unit + "' in phase '" +
                        newPm.name + "'");
      out.x(i) = xs(j);
      rep.carried.push_back(s.name);
    } else if (auto it = newPh.initialStates.find(s.name); it != newPh.initialStates.end()) {
      out.x(i) = it->second;
      rep.givenInitial.push_back(s.name);
    } else {
      rep.startedAtZero.push_back(s.name);
    }
  }
  for (const auto& s : oldPh.plant.states)
    if (findSignal(newPh.plant.states, s.name) < 0) rep.dropped.push_back(s.name);
  // Saturation modes carry by channel name.
  out.modes.assign(static_cast<size_t>(newPm.nl()), 0);
  for (int k = 0; k < newPm.nl(); ++k)
    for (int j = 0; j < oldPm.nl(); ++j)
      if (oldPm.limitNames[static_cast<size_t>(j)] == newPm.limitNames[static_cast<size_t>(k)])
        out.modes[static_cast<size_t>(k)] = oldModes[static_cast<size_t>(j)];
  return out;
}

}  // namespace maxq::sim_detail
