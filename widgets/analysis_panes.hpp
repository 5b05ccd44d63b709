// Analysis panes: Frequency Control Analysis (one tab per axis: Nichols chart with the loops
// opened one at a time, the others closed, and the margins in a table beside it; overlays such
// as nominal vs engine-out) and time histories (stacked panels).
//
// The numbers come from the core on the Session's worker: analysis/loops.hpp (loopAtATime,
// loopFromOpenLoopSystem), analysis/bode.hpp (nichols, bode), analysis/margins.hpp (margins),
// sim/simulator.hpp (simulate). This file only arranges them.
#pragma once

#include <QWidget>
#include <string>
#include <vector>

#include "analysis/margins.hpp"
#include "io/qdr_file.hpp"
#include "plot_builders.hpp"

class QTabWidget;
class QTableWidget;

namespace maxq::gui {

class PlotPane;
class Prompter;
class Session;

struct FrequencyAnalysisOptions {
  struct Case {
    std::string name;     // legend, e.g. "nominal"
    std::string qdrPath;  // "" = the Session's current systems file
    std::string title;    // open-loop system title: loop i from input i to output i, i < M = axes
                          // (further inputs, e.g. gust, and outputs do not take part)
  };
  std::vector<Case> cases;                                  // 1 = single, 2+ = overlays
  std::vector<std::string> axes = {"Roll", "Pitch", "Yaw"};  // one per loop, in loop order
  // true: the system closes physically with u = +y (the open-loop systems built by the
  // interconnection / Simulink linmod), so L = -G; false: the system is already the loop transfer.
  bool positiveClosure = true;
  double decadeLo = -4.0, decadeHi = 2.5;  // w = logspace(decadeLo, decadeHi, points) rad/s
  int points = 25000;
  // Empty when valid, else "FrequencyAnalysisOptions.<field> = <value>: <rule>".
  std::string validate() const;
};

struct AxisAnalysis {
  std::string axis;                          // "Pitch"
  std::vector<plot::NamedNichols> loci;      // one per case
  std::vector<plot::NamedBode> bode;         // one per case
  std::vector<MarginReport> margins;         // one per case
  std::vector<std::string> descriptions;     // the core's loop description, per case
};

// Runs the core analysis for every axis and case (call on a worker). Throws MaxqError.
std::vector<AxisAnalysis> computeFrequencyAnalysis(const FrequencyAnalysisOptions& options,
                                                   const QdrFile& current);

class FrequencyAnalysisPane : public QWidget {
  Q_OBJECT
 public:
  FrequencyAnalysisPane(Prompter* prompter, const std::vector<AxisAnalysis>& axes, QWidget* parent = nullptr);
  int axisCount() const { return static_cast<int>(m_plots.size()); }
  PlotPane* nicholsPane(int axis) const { return m_plots[static_cast<size_t>(axis)]; }
  PlotPane* bodePane(int axis) const { return m_bodes[static_cast<size_t>(axis)]; }
  QTableWidget* marginTable(int axis) const { return m_tables[static_cast<size_t>(axis)]; }
  QTabWidget* tabs() const { return m_tabs; }

 private:
  QTabWidget* m_tabs;
  std::vector<PlotPane*> m_plots, m_bodes;
  std::vector<QTableWidget*> m_tables;
};

}  // namespace maxq::gui
