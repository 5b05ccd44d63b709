// PlotSpecs of sweep results (core/project/sweep.hpp): display layout only, the numbers are the
// table's. No Qt here (part of maxq_plotspec): `maxq-cli sweep` renders them offscreen.
#pragma once

#include <string>
#include <vector>

#include "plot_builders.hpp"
#include "plot_spec.hpp"
#include "project/sweep.hpp"

namespace maxq::plot {

// Margins against the failed engine (engine-failure sweeps; x = engine number) or against the
// row number (dispersions): a GM panel (smallest |GM|, dB) over a PM panel (smallest PM, deg),
// one marked curve per axis (and configuration), the requirements as dashed reference lines.
PlotSpec sweepMarginsSpec(const SweepTable& table);
// Histograms of the smallest |GM| and PM of every axis (one panel per margin; one outline per
// axis and configuration), `bins` equal bins over the finite values.
PlotSpec sweepHistogramSpec(const SweepTable& table, int bins = 30);
// Scatter of every axis' margins against parameter `parameter` (index into the parameter names).
PlotSpec sweepScatterSpec(const SweepTable& table, size_t parameter);
// Nichols charts per axis of the nominal model and the worst rows (worstRowCurves).
// The figures of `maxq-cli sweep`, in this order: "margins.png" (1000 x 800); with dispersed
// parameters "histograms.png" and "scatter_<k>.png" per parameter (k from 1); then
// "nichols_<axis>.png" per axis (1000 x 700) of `curves`.
std::vector<FigureFile> sweepFigures(const SweepTable& table, const SweepCurves& curves);

}  // namespace maxq::plot
