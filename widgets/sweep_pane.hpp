// The sweep pane: the rows of an engine-failure sweep or a dispersion (core/project/sweep.hpp)
// in a sortable table, worst first; the margin plots; a double-click on a row opens its Nichols
// loci over the nominal (a FrequencyAnalysisPane tab); "Export Case..." writes the row as a
// standalone input file (core rowInputText). All numbers come from the core.
#pragma once

#include <QWidget>
#include <memory>

#include "project/sweep.hpp"

class QTabWidget;
class QTableWidget;
class QPushButton;

namespace maxq::gui {

class FrequencyAnalysisPane;
class PlotPane;
class Prompter;

class SweepPane : public QWidget {
  Q_OBJECT
 public:
  SweepPane(Prompter* prompter, std::shared_ptr<const SweepModel> model, SweepTable table,
            QWidget* parent = nullptr);

  QTableWidget* table() const { return m_table; }
  QTabWidget* tabs() const { return m_tabs; }
  PlotPane* marginsPlot() const { return m_margins; }
  PlotPane* histogramPlot() const { return m_histogram; }  // null for a failure sweep
  const SweepTable& sweep() const { return m_data; }
  // The sweep row shown in table row `tableRow` (after sorting), or -1.
  long rowAt(int tableRow) const;
  // Opens row `row`'s Nichols loci over the nominal as a new tab; null (and a message) on error.
  FrequencyAnalysisPane* openRow(long row);
  // Writes row `row` as a standalone input file; false with *error.
  bool exportRow(long row, const QString& path, QString* error);

 private:
  void exportSelected();
  Prompter* m_prompter;
  std::shared_ptr<const SweepModel> m_model;
  SweepTable m_data;
  QTabWidget* m_tabs = nullptr;
  QTableWidget* m_table = nullptr;
  PlotPane* m_margins = nullptr;
  PlotPane* m_histogram = nullptr;
  QPushButton* m_export = nullptr;
};

}  // namespace maxq::gui
