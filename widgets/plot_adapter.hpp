// The only place a PlotSpec meets QCustomPlot: draws the spec's panels into a QCustomPlot (one
// axis rect per panel, stacked; legends; log axes; labels), resets ranges, exports.
// QCustomPlot is forward-declared: include <qcustomplot.h> only in the .cpp files that need it.
#pragma once

#include <QString>
#include <vector>

#include "plot/plot_spec.hpp"

class QCustomPlot;

namespace maxq::plot {

// Clears `plot` and draws `spec`: functions of x go to QCPGraph with adaptive sampling (data set
// with alreadySorted = true), parametric curves to QCPCurve. Enables drag/zoom interactions.
void drawPlot(const PlotSpec& spec, QCustomPlot* plot);
// Back to the spec's ranges (fixed ranges, or the data range with a small margin).
void resetRanges(const PlotSpec& spec, QCustomPlot* plot);

// Writes the plot drawn from `spec`: format by extension .png .pdf .svg .csv (CSV from the spec).
bool exportPlot(const PlotSpec& spec, QCustomPlot* plot, const QString& path, int width, int height,
                QString* error);

// What was drawn, for tests (no pixels): per axis rect the number of plottables and their points.
struct DrawnPanel {
  int plottables = 0;
  std::vector<int> pointCounts;  // one per plottable, in drawing order
  double xLo = 0, xHi = 0, yLo = 0, yHi = 0;
  bool xLog = false, yLog = false;
  int legendItems = 0;
};
std::vector<DrawnPanel> describe(QCustomPlot* plot);

// The axis rect (panel index) under the widget pixel (px, py) and the coordinates there; false
// when the pixel is outside every panel. Used by the cursor read-out.
bool coordinatesAt(QCustomPlot* plot, double px, double py, int& panel, double& x, double& y);

}  // namespace maxq::plot
