// PlotPane: an on-screen plot of one PlotSpec (QCustomPlot), with zoom (wheel), pan (drag),
// "Reset view", a cursor read-out of the x (frequency or time) and y under the mouse, and
// export to PNG, PDF, SVG or CSV of the plotted data (the file is picked through the Prompter).
#pragma once

#include <QWidget>

#include "plot_adapter.hpp"
#include "plot_spec.hpp"

class QCustomPlot;
class QLabel;
class QMouseEvent;

namespace maxq::gui {

class Prompter;

class PlotPane : public QWidget {
  Q_OBJECT
 public:
  explicit PlotPane(Prompter* prompter, QWidget* parent = nullptr);

  void setSpec(plot::PlotSpec spec);
  const plot::PlotSpec& spec() const { return m_spec; }
  // What is drawn (panels, plottables, point counts, axis ranges), for tests.
  std::vector<plot::DrawnPanel> drawn() const;
  // Exports to `path` (format by extension); error text in *error.
  bool exportTo(const QString& path, int width, int height, QString* error);
  void resetView();
  // The read-out text for a widget pixel, e.g. "frequency = 1.23 rad/s, magnitude = -3.1 dB".
  QString readoutAt(double px, double py) const;
  QCustomPlot* plotWidget() const { return m_plot; }

 public slots:
  void exportInteractive();  // asks for a file name through the Prompter

 private:
  void onMouseMove(QMouseEvent* event);

  Prompter* m_prompter;
  plot::PlotSpec m_spec;
  QCustomPlot* m_plot;
  QLabel* m_readout;
};

}  // namespace maxq::gui
