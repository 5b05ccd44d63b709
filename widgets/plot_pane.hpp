// PlotPane: an on-screen plot of one PlotSpec (QCustomPlot), with zoom (wheel), pan (drag),
// "Reset view", a cursor read-out of the x (frequency or time) and y under the mouse, and
// export to PNG, PDF, SVG or CSV of the plotted data (the file is picked through the Prompter).
#pragma once

#include <QWidget>
#include <cmath>
#include <string>

#include "plot_adapter.hpp"
#include "plot/plot_spec.hpp"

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
  // Exports to `path` (format by extension: .png .pdf .svg .csv; no extension = PNG, written to
  // exportPathFor(path)); error text in *error. The CSV is one block per data curve (toCsv).
  bool exportTo(const QString& path, int width, int height, QString* error);
  static QString exportPathFor(const QString& path);
  void resetView();
  // The read-out text for a widget pixel, e.g. "frequency = 1.23 rad/s, magnitude = -3.1 dB".
  // On a Nichols chart: the nearest locus point (in pixels), "nominal: w = 2.75 rad/s (0.438 Hz),
  // gain = 0.01 dB, phase = -136.1 deg".
  QString readoutAt(double px, double py) const;
  // The Data curve point nearest to the widget pixel (px, py) in the panel under it, in pixels.
  struct NearestPoint {
    bool found = false;
    std::string curve;
    size_t index = 0;
    double x = 0.0, y = 0.0;
    double w = NAN;       // the curve's parameter there (frequency, rad/s), NaN when it has none
    double pixels = 0.0;  // distance
  };
  NearestPoint nearestPointAt(double px, double py) const;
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
