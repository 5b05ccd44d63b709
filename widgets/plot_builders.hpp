// From core results to PlotSpecs: display layout only (which curve goes in which panel, axis
// labels, log axes, the Nichols grid and critical point). All numbers come from the core
// (analysis/bode.hpp: bode, nichols, nicholsGrid, sigma; sim/simulator.hpp: SimResult).
// No Qt here: the CLI uses these with renderPlot (maxq_render).
#pragma once

#include <string>
#include <vector>

#include "analysis/bode.hpp"
#include "plot_spec.hpp"
#include "sim/simulator.hpp"

namespace maxq::plot {

struct NamedNichols {
  std::string name;  // legend text, e.g. "nominal", "engine 9 out"
  NicholsData data;
};
struct NamedBode {
  std::string name;
  BodeData data;
};

// Nichols chart: each locus (open-loop phase deg, magnitude dB; parametric) over the closed-loop
// grid of `grid` (core nicholsGrid), and the critical points (-180 + k 360 deg, 0 dB) in the window.
// The phase window of `grid` is shifted (and widened) by whole turns when the loci inside the
// magnitude window lie outside it.
PlotSpec nicholsSpec(const std::string& title, const std::vector<NamedNichols>& loci,
                     const NicholsGridOptions& grid = {});
// Bode: magnitude (dB) over phase (deg), log frequency axis in rad/s.
PlotSpec bodeSpec(const std::string& title, const std::vector<NamedBode>& curves);
// Singular values in dB versus log frequency, one curve per singular value.
PlotSpec sigmaSpec(const std::string& title, const SigmaData& sv, const std::string& name = "sigma");

// Time histories: one panel per group of column names; each panel overlays the named columns
// of every run (e.g. nominal and engine-out). Columns missing in a run are skipped.
struct NamedRun {
  std::string name;
  const SimResult* result = nullptr;
};
struct PanelGroup {
  std::string title;    // panel title, e.g. "Attitude errors"
  std::string yLabel;   // e.g. "(deg)"
  std::vector<std::string> columns;
  double scale = 1.0;   // display scale, e.g. 180/pi for rad -> deg
};
PlotSpec timeHistorySpec(const std::string& title, const std::vector<NamedRun>& runs,
                         const std::vector<PanelGroup>& panels);

}  // namespace maxq::plot
