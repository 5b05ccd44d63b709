// Analysis panes: Frequency Control Analysis (one tab per axis: Nichols chart and Bode plot of the
// loop opened at a time, the others closed; every configuration overlaid, e.g. nominal and
// engine out) with the margins table of the shown axis beside them.
//
// The numbers are the core's (project/loop_analysis.hpp: analyzeConfigurations, the same as
// `maxq-cli analyze`), computed on the Session's worker; this file only arranges them. Legends are
// the configuration names of the results (the dataset's Configuration Name, or the system title).
//
// Layout: one splitter for all axes, the axis tabs on the left and a stack of margin tables on
// the right that follows the current axis tab, so a widened table applies to every axis. The
// table columns are sized to their contents and the table keeps the width they need. The
// governing margins of each configuration (the core's picks: the gain margin closest to 0 dB, the
// smallest |phase margin|) are bold and marked "governing" in the last column.
#pragma once

#include <QWidget>
#include <string>
#include <vector>

#include "project/loop_analysis.hpp"

class QSplitter;
class QStackedWidget;
class QTabWidget;
class QTableWidget;

namespace maxq::gui {

class PlotPane;
class Prompter;

class FrequencyAnalysisPane : public QWidget {
  Q_OBJECT
 public:
  // `configurations` as analyzeConfigurations returns them (on one phase branch); axis a of the
  // pane is axes[a] of every configuration that has it.
  FrequencyAnalysisPane(Prompter* prompter, std::vector<LoopAnalysisResult> configurations,
                        QWidget* parent = nullptr);
  int axisCount() const { return static_cast<int>(m_plots.size()); }
  PlotPane* nicholsPane(int axis) const { return m_plots[static_cast<size_t>(axis)]; }
  PlotPane* bodePane(int axis) const { return m_bodes[static_cast<size_t>(axis)]; }
  QTableWidget* marginTable(int axis) const { return m_tables[static_cast<size_t>(axis)]; }
  QTabWidget* tabs() const { return m_tabs; }
  QSplitter* splitter() const { return m_split; }
  QStackedWidget* tableStack() const { return m_tableStack; }
  const std::vector<LoopAnalysisResult>& configurations() const { return m_results; }

  // Columns of the margin tables.
  enum Column { CaseColumn, MarginColumn, ValueColumn, FrequencyColumn, GoverningColumn };

 private:
  std::vector<LoopAnalysisResult> m_results;
  QSplitter* m_split;
  QTabWidget* m_tabs;
  QStackedWidget* m_tableStack;
  std::vector<PlotPane*> m_plots, m_bodes;
  std::vector<QTableWidget*> m_tables;
};

}  // namespace maxq::gui
