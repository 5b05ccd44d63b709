// From core results to PlotSpecs: display layout only (which curve goes in which panel, axis
// labels, log axes, the Nichols grid and critical point). All numbers come from the core
// (analysis/bode.hpp: bode, nichols, nicholsGrid, sigma; sim/simulator.hpp: SimResult).
// No Qt here: the CLI uses these with renderPlot (maxq_render).
#pragma once

#include <string>
#include <vector>

#include "analysis/bode.hpp"
#include "analysis/margins.hpp"
#include "plot_spec.hpp"
#include "project/loop_analysis.hpp"
#include "project/sim_figures.hpp"
#include "sim/simulator.hpp"

namespace maxq::plot {

struct NamedNichols {
  std::string name;  // legend text, e.g. "nominal", "engine 9 out"
  NicholsData data;
};
struct NamedBode {
  std::string name;
  BodeData data;
  const MarginReport* margins =
      nullptr;  // optional: marks GM at phase crossings, PM at gain crossings
};

// Nichols chart: each locus (open-loop phase deg, magnitude dB; parametric) over the closed-loop
// grid of `grid` (core nicholsGrid), and the critical points (-180 + k 360 deg, 0 dB) in the window.
// The phase window of `grid` is shifted (and widened) by whole turns when the loci inside the
// magnitude window lie outside it.
PlotSpec nicholsSpec(const std::string& title, const std::vector<NamedNichols>& loci,
                     const NicholsGridOptions& grid = {});
// Bode: magnitude (dB) over phase (deg), log frequency axis in rad/s. With margins, each gain
// margin is marked on the magnitude panel at its phase crossing (|G| = -GM dB there) and each
// phase margin on the phase panel at its gain crossing, labelled "GM x dB" / "PM x deg".
PlotSpec bodeSpec(const std::string& title, const std::vector<NamedBode>& curves);
// Singular values in dB versus log frequency, one curve per singular value.
PlotSpec sigmaSpec(const std::string& title, const SigmaData& sv,
                   const std::string& name = "sigma");

// Time histories: one panel per group of column names; each panel overlays the named columns
// of every run (e.g. nominal and engine-out). Columns missing in a run are skipped. A column keeps
// its colour in every run (the palette by its position in the group); runs after the first are
// dashed. An empty yLabel is derived from the unit of the group's first column found in a run:
// "(unit)"; with `degrees` every "rad" in it reads "deg"; with another scale "(unit) x scale".
struct NamedRun {
  std::string name;
  const SimResult* result = nullptr;
};
// The panel and figure structs are core data (project/sim_figures.hpp: a SIMULATION dataset's
// Figure / Plot Panel lines, or defaultSimulationFigures); this library only draws them.
using PanelGroup = maxq::PanelGroup;
PlotSpec timeHistorySpec(const std::string& title, const std::vector<NamedRun>& runs,
                         const std::vector<PanelGroup>& panels);

// The groups of `panels` with at least one column present in some run, each keeping only those
// columns. `missing` (optional) receives the titles of the groups left out.
std::vector<PanelGroup> presentPanels(const std::vector<PanelGroup>& panels,
                                      const std::vector<NamedRun>& runs,
                                      std::vector<std::string>* missing = nullptr);

// The figures of a loop analysis over configurations (`maxq-cli analyze`), in this order: per
// axis a Nichols chart of every configuration overlaid ("nichols_<axis>.png", 1000 x 700) and a
// Bode plot with the margins marked ("bode_<axis>.png", 1000 x 800); then per configuration and
// singular-value set a sigma plot ("sigma_<configuration>_<set>.png", 1000 x 600); names
// slugified. The axes are those of the first configuration; call alignConfigurations first.
struct FigureFile {
  std::string fileName;
  PlotSpec spec;
  int width = 0, height = 0;
};
std::vector<FigureFile> loopAnalysisFigures(const std::vector<LoopAnalysisResult>& results);

}  // namespace maxq::plot
