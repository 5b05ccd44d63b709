// The phase loop shared by simulate()'s two drivers; see sim_internal.hpp and simulator.hpp.
#include <cmath>

#include "sim/sim_internal.hpp"

namespace maxq::sim_detail {

void runPhaseLoop(LoopContext& c, PhaseDriver& d) {
  const SimScenario& sc = c.sc;
  const Prepared& p = c.p;
  double t = p.t0;
  d.restart(t, initialState(sc, *c.pm), PhaseDriver::Restart::First,
            c.sink.isGrid(t) || c.opt.eventRows);
  size_t bi = 0;
  while (t < sc.tEnd) {
    // One segment up to the next breakpoint (input breakpoint, phase switch or the run end).
    while (bi < p.brk.size() && p.brk[bi] <= t + p.tolT) ++bi;
    const double tStop = bi < p.brk.size() ? p.brk[bi] : sc.tEnd;
    d.segment(t, tStop);
    t = tStop;
    const bool gridHere = c.sink.isGrid(t);
    d.segmentEnd(t, gridHere);
    if (t >= sc.tEnd) break;
    // Entering the next phase: the state mapped across the switch by name.
    Eigen::VectorXd x = d.state();
    auto kind = PhaseDriver::Restart::Breakpoint;
    if (c.phaseIdx + 1 < sc.phases.size() &&
        std::abs(sc.phases[c.phaseIdx + 1].startTime - t) <= p.tolT) {
      const PhaseModel* newPm = &p.models[c.phaseIdx + 1];
      Carried carried = carryAcross(sc.phases[c.phaseIdx], sc.phases[c.phaseIdx + 1], *c.pm, *newPm,
                                    x, d.modes(), t);
      c.log.endMissing(*c.pm, *newPm, t);
      ++c.phaseIdx;
      c.pm = newPm;
      d.enterPhase(carried.modes);
      c.res.switches.push_back(std::move(carried.report));
      x = std::move(carried.x);
      kind = PhaseDriver::Restart::NewPhase;
    }
    d.restart(t, x, kind, c.opt.eventRows || gridHere);
  }
  d.finish();
  c.log.finish(sc.tEnd);
  c.sink.finish(c.res);
  c.res.finalState = d.state();
  for (const auto& s : sc.phases[c.phaseIdx].plant.states) c.res.finalStateNames.push_back(s.name);
}

}  // namespace maxq::sim_detail
