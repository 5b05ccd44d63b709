// Trim / Static Performance Analysis results pane: a table per effector (value, limit, fraction
// of the limit, at limit), the trim's feasibility, residual moment and binding limits, and per
// axis the authority bars (through the mixing logic, + and -, as a fraction of what the effectors
// could attain without it) with the authority ratio. The numbers come from the core
// (project/trim_processor.hpp, vehicle/trim.hpp); this widget only shows them.
#pragma once

#include <QWidget>

#include "project/trim_processor.hpp"

class QLabel;
class QProgressBar;
class QTableWidget;

namespace maxq::gui {

class TrimPane : public QWidget {
  Q_OBJECT
 public:
  explicit TrimPane(const TrimRun& run, QWidget* parent = nullptr);
  QTableWidget* effectorTable() const { return m_effectors; }
  QLabel* summary() const { return m_summary; }
  // Axis 0 roll, 1 pitch, 2 yaw; sign +1 / -1. Value in per mille of the attainable bound.
  QProgressBar* authorityBar(int axis, int sign) const {
    return m_bars[static_cast<size_t>(2 * axis + (sign > 0 ? 0 : 1))];
  }
  const TrimRun& run() const { return m_run; }

 private:
  TrimRun m_run;
  QTableWidget* m_effectors;
  QLabel* m_summary;
  std::vector<QProgressBar*> m_bars;
};

}  // namespace maxq::gui
