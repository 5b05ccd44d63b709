#include "plot_pane.hpp"

#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>
#include <qcustomplot.h>

#include "prompter.hpp"

namespace maxq::gui {

PlotPane::PlotPane(Prompter* prompter, QWidget* parent)
    : QWidget(parent),
      m_prompter(prompter),
      m_plot(new QCustomPlot(this)),
      m_readout(new QLabel(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  auto* bar = new QHBoxLayout;
  auto* reset = new QPushButton(tr("Reset View"), this);
  reset->setObjectName("resetView");
  reset->setToolTip(tr("Back to the full data range (wheel zooms, drag pans)"));
  auto* exportButton = new QPushButton(tr("Export..."), this);
  exportButton->setObjectName("exportPlot");
  exportButton->setToolTip(tr("Save as PNG, PDF, SVG or CSV of the plotted data"));
  bar->addWidget(reset);
  bar->addWidget(exportButton);
  bar->addStretch(1);
  m_readout->setObjectName("readout");
  m_readout->setMinimumWidth(320);
  bar->addWidget(m_readout);
  layout->addLayout(bar);
  layout->addWidget(m_plot, 1);
  m_plot->setMinimumSize(320, 240);
  connect(reset, &QPushButton::clicked, this, &PlotPane::resetView);
  connect(exportButton, &QPushButton::clicked, this, &PlotPane::exportInteractive);
  connect(m_plot, &QCustomPlot::mouseMove, this, &PlotPane::onMouseMove);
}

void PlotPane::setSpec(plot::PlotSpec spec) {
  m_spec = std::move(spec);
  plot::drawPlot(m_spec, m_plot);
}

std::vector<plot::DrawnPanel> PlotPane::drawn() const { return plot::describe(m_plot); }

QString PlotPane::exportPathFor(const QString& path) {
  // A name without an extension (or ending in '.') is a PNG: "pitch" -> "pitch.png".
  QString p = path;
  while (p.endsWith('.')) p.chop(1);
  return QFileInfo(p).suffix().isEmpty() ? p + ".png" : p;
}

bool PlotPane::exportTo(const QString& path, int width, int height, QString* error) {
  return plot::exportPlot(m_spec, m_plot, exportPathFor(path), width, height, error);
}

void PlotPane::resetView() { plot::resetRanges(m_spec, m_plot); }

QString PlotPane::readoutAt(double px, double py) const {
  int panel = 0;
  double x = 0, y = 0;
  if (!plot::coordinatesAt(m_plot, px, py, panel, x, y) ||
      panel >= static_cast<int>(m_spec.panels.size()))
    return {};
  const plot::PlotPanel& p = m_spec.panels[static_cast<size_t>(panel)];
  if (m_spec.kind == plot::PlotKind::Nichols) {
    const NearestPoint n = nearestPointAt(px, py);
    if (n.found && n.pixels <= 40.0) {
      QString text = QString("%1: ").arg(QString::fromStdString(n.curve));
      if (std::isfinite(n.w))
        text += QString("w = %1 rad/s (%2 Hz), ")
                    .arg(n.w, 0, 'g', 4)
                    .arg(n.w / (2.0 * M_PI), 0, 'g', 4);
      return text + QString("gain = %1 dB, phase = %2 deg").arg(n.y, 0, 'f', 2).arg(n.x, 0, 'f', 1);
    }
  }
  const QString xl = p.x.label.empty() ? QString("x") : QString::fromStdString(p.x.label);
  const QString yl = p.y.label.empty() ? QString("y") : QString::fromStdString(p.y.label);
  return QString("%1 = %2,  %3 = %4").arg(xl).arg(x, 0, 'g', 5).arg(yl).arg(y, 0, 'g', 5);
}

PlotPane::NearestPoint PlotPane::nearestPointAt(double px, double py) const {
  NearestPoint best;
  int panel = 0;
  double x = 0, y = 0;
  if (!plot::coordinatesAt(m_plot, px, py, panel, x, y) ||
      panel >= static_cast<int>(m_spec.panels.size()))
    return best;
  QCPAxisRect* rect = m_plot->axisRects().at(panel);
  QCPAxis* xa = rect->axis(QCPAxis::atBottom);
  QCPAxis* ya = rect->axis(QCPAxis::atLeft);
  double bestD2 = INFINITY;
  for (const plot::PlotCurve& c : m_spec.panels[static_cast<size_t>(panel)].curves) {
    if (c.role != plot::CurveRole::Data) continue;
    const size_t n = std::min(c.x.size(), c.y.size());
    for (size_t k = 0; k < n; ++k) {
      if (!std::isfinite(c.x[k]) || !std::isfinite(c.y[k])) continue;
      const double dx = xa->coordToPixel(c.x[k]) - px, dy = ya->coordToPixel(c.y[k]) - py;
      const double d2 = dx * dx + dy * dy;
      if (d2 < bestD2) {
        bestD2 = d2;
        best.found = true;
        best.curve = c.name;
        best.index = k;
        best.x = c.x[k];
        best.y = c.y[k];
        best.w = k < c.t.size() ? c.t[k] : NAN;
      }
    }
  }
  best.pixels = std::sqrt(bestD2);
  return best;
}

void PlotPane::onMouseMove(QMouseEvent* event) {
  m_readout->setText(readoutAt(event->position().x(), event->position().y()));
}

void PlotPane::exportInteractive() {
  if (!m_prompter) return;
  auto path =
      m_prompter->pickFile(tr("Export Plot"), FileMode::Save, {},
                           tr("PNG image (*.png);;PDF (*.pdf);;SVG (*.svg);;CSV data (*.csv)"));
  if (!path) return;
  QString error;
  if (!exportTo(*path, 1000, 700, &error))
    m_prompter->showMessage(MessageKind::Error, tr("Export Plot"), error);
}

}  // namespace maxq::gui
