// Simulation figures as data: the stacked time-history figures a SIMULATION dataset asks for
// (docs/file-formats/simulation.md, "Figures"). No Qt; the plot library (widgets/plot_builders)
// only draws what these structs say.
//
//   Figure     : Controls                                      <- starts a figure (its name)
//   Plot Panel : Engine 9 gimbals (pitch, yaw) |  | dp_9, dy_9 | deg
//   Plot Panel : Throttles | (dT/T) | thr_4, thr_9
//
// A panel is "TITLE | Y LABEL | COL1, COL2, ... [| SCALE]" (the grammar of the CLI's --panel):
// an empty Y LABEL is derived from the first column's unit; SCALE is "deg" (radians shown in
// degrees: scale 180/pi and "rad" in the unit reads "deg"), a non-zero number, or "-" / empty (1).
// The value is the text after the first ':' of the line, so a title may hold ',' and ':'.
// Limits (docs/limits.md): kMaxSimFigures figures per dataset, kMaxFigurePanels panels per
// figure, kMaxPanelColumns columns per panel, names up to kMaxFigureNameLength characters.
#pragma once

#include <string>
#include <vector>

#include "common/diagnostics.hpp"
#include "linear/state_space.hpp"

namespace maxq {

struct Dataset;
struct InpFile;

inline constexpr std::size_t kMaxSimFigures = 32;
inline constexpr std::size_t kMaxFigurePanels = 16;
inline constexpr std::size_t kMaxPanelColumns = 64;
inline constexpr std::size_t kMaxFigureNameLength = 200;

// One stacked panel: the named columns of every run times `scale`.
struct PanelGroup {
  std::string title;   // panel title, e.g. "Attitude errors"
  std::string yLabel;  // e.g. "(deg)"; empty = derived from the unit
  std::vector<std::string> columns;
  double scale = 1.0;    // display scale, e.g. 180/pi for rad -> deg
  bool degrees = false;  // the scale is 180/pi: radians shown in degrees
};

// One figure: a name ("Vehicle response") and its panels, top to bottom.
struct SimFigure {
  std::string name;
  std::vector<PanelGroup> panels;
  SourceLocation where;                    // its "Figure" line (empty when not from a file)
  std::vector<SourceLocation> panelWhere;  // panelWhere[i]: the "Plot Panel" line of panels[i]
};

// True for the labels of figure lines ("Figure", "Plot Panel"; case-insensitive).
bool isFigureLineLabel(const std::string& label);

// Parses "TITLE | Y LABEL | COL1, COL2, ... [| SCALE]" into `panel` (title, yLabel, columns,
// scale, degrees). False with `why` (no location) on bad syntax or over the column limit.
bool parsePanelText(const std::string& text, PanelGroup& panel, std::string& why);

// The figures of a SIMULATION dataset's "Figure" and "Plot Panel" lines (other lines are
// ignored). Every problem is an error at its line: a panel before any Figure line, an empty or
// repeated figure name, a figure without panels, bad panel syntax, the limits above. Returns
// false on any error; `figures` then holds what parsed.
bool parseSimulationFigures(const Dataset& dataset, Diagnostics& diag,
                            std::vector<SimFigure>& figures);

// Checks every figure column against the simulation's output columns: each unknown name is an
// error at its Plot Panel line that lists the columns there are. False on any error.
bool checkFigureColumns(const std::vector<SimFigure>& figures, const std::vector<Signal>& columns,
                        Diagnostics& diag);

// The figures drawn when a dataset names none, from the run's columns and the naming convention
// of the vehicle's outputs only (no engine numbers): "Vehicle response" (phi, theta, psi; p, q, r;
// alpha, beta in deg; Nz, Ny) and "Controls" (every pitch and yaw gimbal column dp_* / dy_* in
// deg, every throttle column thr_*). Panels with no column in `columns` are left out, and a
// figure with no panel left.
std::vector<SimFigure> defaultSimulationFigures(const std::vector<Signal>& columns);

// The figures to draw for runs of `dataset` (nullptr: no dataset known): its Figure / Plot Panel
// lines, else defaultSimulationFigures(columns), the runs' columns. False, with the errors in
// `diag`, when those lines do not parse. The one rule of the GUI and `maxq-cli plot`.
bool simulationFigures(const Dataset* dataset, const std::vector<Signal>& columns,
                       Diagnostics& diag, std::vector<SimFigure>& figures);

// The figure called `name`: equal ignoring case, else the one figure whose name starts with it
// ("vehicle" finds "Vehicle response"). nullptr when none or several (`why` says which).
const SimFigure* findFigure(const std::vector<SimFigure>& figures, const std::string& name,
                            std::string* why = nullptr);

// The SIMULATION dataset of `inp` whose "Output File" (relative to `projectDir`) is the file
// `csvPath`, or nullptr.
const Dataset* simulationDatasetWriting(const InpFile& inp, const std::string& projectDir,
                                        const std::string& csvPath);

}  // namespace maxq
