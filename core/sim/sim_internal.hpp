// Internal to core/sim: the parts of simulate() shared by its two drivers, the CVODE integrator
// (cvode_sim.cpp) and the exact matrix-exponential stepper (exact_sim.cpp), and the phase loop
// both run in (phase_loop.cpp). Not installed, not used outside core/sim.
#pragma once

#include <Eigen/Dense>
#include <map>
#include <string>
#include <vector>

#include "sim/simulator.hpp"

namespace maxq::sim_detail {

// One phase, split into the blocks of simulator.hpp's equations.
struct PhaseModel {
  const SimPhase* src = nullptr;
  std::string name;
  int n = 0;
  Eigen::MatrixXd A, Bw, Bv, Cz, Dzw;
  std::vector<const InputSignal*> wSignal;  // per external input; null = 0
  std::vector<std::string> wNames;
  std::vector<std::string> limitNames;
  Eigen::VectorXd lower, upper;
  // Recording: rows of y = Cr x + Drw w + Drv v, and columns taken directly from v.
  Eigen::MatrixXd Cr, Drw, Drv;
  std::vector<int> recV;  // per record column: limit channel index or -1
  int nl() const { return static_cast<int>(limitNames.size()); }
};

// Everything simulate() resolves before integrating: phases, breakpoints, output grid.
struct Prepared {
  std::vector<std::string> record;
  std::vector<PhaseModel> models;  // one per scenario phase
  std::vector<double> brk;         // sorted breakpoints in (t0, tEnd], tEnd last
  std::vector<double> grid;        // output times
  double t0 = 0.0, tolT = 0.0, mergeTol = 0.0;
};
// Fills res.columns and res.notes; throws MaxqError on any inconsistency.
Prepared prepare(const SimScenario& sc, const SimOptions& opt, SimResult& res);

// Initial state of phase 0 by name (others 0); throws naming an unknown state.
Eigen::VectorXd initialState(const SimScenario& sc, const PhaseModel& pm);

// Output rows; a row at (nearly) the same time as the last one replaces it (right-continuous).
class RowSink {
 public:
  RowSink(int ncols, double mergeTol, const std::vector<double>& grid);
  void add(double t, const double* row);  // row: ncols values
  // Whether t is an output grid time (monotone queries).
  bool isGrid(double t);
  void finish(SimResult& res) const;  // fills res.t and res.y
  int ncols() const { return m_n; }
  double mergeTol() const { return m_tol; }

 private:
  int m_n;
  double m_tol;
  const std::vector<double>& m_grid;
  size_t m_gi = 0;
  std::vector<double> m_t, m_data;
};

// Limit episodes: entry/exit bookkeeping with the maxEvents guard.
class LimitLog {
 public:
  LimitLog(SimResult& res, int maxEvents) : m_res(res), m_max(maxEvents) {}
  // Channel k of pm changes from oldMode to newMode (0 linear, +1 upper, -1 lower) at t.
  void change(const PhaseModel& pm, int k, int oldMode, int newMode, double t);
  // Open episodes of channels absent from the new phase end at t.
  void endMissing(const PhaseModel& oldPm, const PhaseModel& newPm, double t);
  void finish(double tEnd);

 private:
  SimResult& m_res;
  int m_max;
  int m_count = 0;
  std::map<std::string, int> m_open;  // channel name -> index in res.limitEvents
};

// A phase switch at t from phase i to i + 1: the new state (carried by name, given, or 0), the
// saturation modes carried by channel name, and the report. Throws on a unit clash or an unknown
// initial-state name. xOld in the old phase's original coordinates.
struct Carried {
  Eigen::VectorXd x;
  std::vector<int> modes;
  PhaseSwitch report;
};
Carried carryAcross(const SimPhase& oldPh, const SimPhase& newPh, const PhaseModel& oldPm,
                    const PhaseModel& newPm, const Eigen::VectorXd& xOld,
                    const std::vector<int>& oldModes, double t);

// Whether z is on a finite limit: within relTol * max(1, |limit|) of lower or upper.
bool onLimit(double z, double lower, double upper, double relTol = 1e-12);
// The mode of a limit channel at a restart that is not a located crossing (t0, breakpoints,
// phase switches, other channels at a located crossing), from z and dz/dt under the current
// mode m: beyond a limit -> saturated there; strictly inside -> linear; on a limit (onLimit with
// relTol) -> by the direction z moves.
int restartMode(double z, double zdot, double lower, double upper, int m, double relTol = 1e-12);

// What both drivers share while they run: the scenario, the output rows, the limit episodes and
// the current phase (index into sc.phases and p.models).
struct LoopContext {
  LoopContext(const SimScenario& scenario, const SimOptions& options, const Prepared& prepared,
              SimResult& result)
      : sc(scenario),
        opt(options),
        p(prepared),
        res(result),
        sink(static_cast<int>(prepared.record.size()), prepared.mergeTol, prepared.grid),
        log(result, options.integrator.maxEvents),
        pm(&prepared.models[0]) {}
  const SimScenario& sc;
  const SimOptions& opt;
  const Prepared& p;
  SimResult& res;
  RowSink sink;
  LimitLog log;
  const PhaseModel* pm;  // the current phase
  size_t phaseIdx = 0;
};

// One integrator as seen by runPhaseLoop. States handed in and out are in the original
// coordinates x of the current phase c.pm; a driver may integrate in others.
class PhaseDriver {
 public:
  enum class Restart { First, NewPhase, Breakpoint };
  virtual ~PhaseDriver() = default;
  // (Re)starts at t from x: settles the saturation modes (restartMode), sets the state (a fresh
  // integrator for First and NewPhase) and, when row, records the row at t (right-continuous).
  virtual void restart(double t, const Eigen::VectorXd& x, Restart kind, bool row) = 0;
  // Integrates from t to tStop (no breakpoint or phase switch strictly inside), recording the grid
  // rows before tStop and the located limit events; leaves t = tStop.
  virtual void segment(double& t, double tStop) = 0;
  // At tStop before any jump: gridHere says tStop is an output grid time.
  virtual void segmentEnd(double /*t*/, bool /*gridHere*/) {}
  virtual Eigen::VectorXd state() = 0;
  virtual const std::vector<int>& modes() const = 0;
  // The phase has changed to c.pm, with these saturation modes carried by channel name.
  virtual void enterPhase(const std::vector<int>& modes) = 0;
  // Run end, before the result is filled (e.g. integrator statistics).
  virtual void finish() {}
};

// The phase loop: from p.t0 to sc.tEnd, stops at every breakpoint of p.brk; at a phase switch
// maps the state across it (carryAcross, LimitLog::endMissing, SimResult::switches); then the
// restart row. Fills res.t, res.y, res.limitEvents, res.finalState and res.finalStateNames.
void runPhaseLoop(LoopContext& c, PhaseDriver& d);

// The exact driver (exact_sim.cpp): integrates with matrix exponentials instead of CVODE.
void simulateExact(const SimScenario& sc, const SimOptions& opt, const Prepared& p, SimResult& res);
// The CVODE driver (cvode_sim.cpp): IntegratorOptions::Method::Bdf and Adams.
void simulateCvode(const SimScenario& sc, const SimOptions& opt, const Prepared& p, SimResult& res);

std::string fmtNum(double v);

}  // namespace maxq::sim_detail
