// PlotSpec: what a plot shows, as plain data (no Qt), so the same description is drawn on screen,
// rendered offscreen to PNG/PDF/SVG, written as CSV and inspected by tests.
//
// A PlotSpec is one or more panels stacked vertically (Bode: magnitude over phase; time
// histories: one panel per signal group, like the Flixan example's figures 13.1/13.3). Each panel has an x
// and a y axis (label, linear or log, optional fixed range) and a list of curves.
//
//   PlotSpec spec;  spec.title = "Pitch Axis Open-Loop Stability";
//   PlotPanel& p = spec.addPanel();
//   p.x = {"Phase (deg)"};  p.y = {"Magnitude (dB)"};
//   p.curves.push_back({"nominal", phaseDeg, magDb});   // x/y of equal length
//
// Curves are either functions of x (x sorted ascending: drawn with adaptive sampling, so 25,000
// points stay responsive) or parametric (x not monotonic, e.g. a Nichols locus). The spec holds
// values already converted for display (dB, deg); the core keeps raw complex responses.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace maxq::plot {

// The colours curves take in order when PlotCurve::color is empty (each panel starts again).
inline constexpr const char* kPalette[10] = {"#2ca02c", "#1f77b4", "#d62728", "#ff7f0e", "#9467bd",
                                             "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};

enum class CurveRole {
  Data,       // a result; shown in the legend and in the CSV
  Grid,       // decoration (Nichols closed-loop grid); thin grey, no legend, not in the CSV
  Reference,  // a reference line or point (e.g. the critical point); in the legend
};

enum class LineStyle { Solid, Dashed, Dotted, None };

struct PlotCurve {
  std::string name;
  std::vector<double> x, y;  // equal lengths
  CurveRole role = CurveRole::Data;
  bool parametric = false;  // true when x is not sorted (drawn in point order)
  LineStyle line = LineStyle::Solid;
  bool markers = false;  // draw a marker at every point (used for single points)
  std::string color;     // "#rrggbb"; empty = the next colour of the palette
  double width = 1.5;
  // The parameter of each point when the curve is parametric (a Nichols locus: frequency in
  // rad/s); empty when none. Shown by the hover read-out of the nearest point.
  std::vector<double> t;
  std::string tLabel;  // e.g. "w"

  // A Data curve y(x) with x sorted ascending.
  static PlotCurve of(std::string name, std::vector<double> x, std::vector<double> y) {
    PlotCurve c;
    c.name = std::move(name);
    c.x = std::move(x);
    c.y = std::move(y);
    return c;
  }
};

struct PlotAxis {
  std::string label;
  bool log = false;
  bool fixedRange = false;  // when false the range fits the data curves
  double lo = 0.0, hi = 1.0;
};

// A text label at a point of the panel, e.g. "(-180, 0 dB)" at the critical point.
struct PlotLabel {
  double x = 0.0, y = 0.0;
  std::string text;
};

struct PlotPanel {
  std::string title;
  PlotAxis x, y;
  std::vector<PlotCurve> curves;
  std::vector<PlotLabel> labels;
  bool legend = true;

  // Number of curves with role Data.
  int dataCurveCount() const;
};

enum class PlotKind { Generic, Nichols, Bode, Sigma, TimeHistory };

// An event marked on every panel at the same x (time): a line when x0 == x1 (e.g. the model
// switch at 8 s), a band from x0 to x1 otherwise (e.g. an actuator at its limit).
struct PlotMark {
  double x0 = 0.0, x1 = 0.0;
  std::string text;
};

struct PlotSpec {
  std::string title;
  PlotKind kind = PlotKind::Generic;
  std::vector<PlotPanel> panels;  // stacked top to bottom; an empty spec draws nothing
  std::vector<PlotMark> marks;    // drawn on every panel
  bool linkX = false;             // one x range for every panel: zoom and pan move them together
  bool legendsBeside = false;     // each panel's legend right of its plot area, not inside it

  PlotPanel& addPanel(std::string title = {});
  // Empty when the data are consistent, else e.g. "panel 1 curve 'nominal': x has 10 points, y
  // has 9". Also reports non-positive values on a log axis. (A check of data a builder made, not
  // of user options: those have validate(), common/option_check.hpp.)
  std::string inconsistency() const;
};

// Data curves as CSV: one block per curve, "panel,curve,x_label,y_label" header then x,y rows
// (17 significant digits); grid curves are left out.
std::string toCsv(const PlotSpec& spec);

// The x (or y) range of the Data and Reference curves of a panel; false if there are none.
bool dataRange(const PlotPanel& panel, bool xAxis, double& lo, double& hi);

// Builders from core results (Nichols with its grid, Bode, sigma, time histories) are in
// plot_builders.hpp.

}  // namespace maxq::plot
