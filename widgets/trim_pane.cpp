#include "trim_pane.hpp"

#include <QGridLayout>
#include <QGroupBox>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

namespace maxq::gui {

namespace {
QString num(double v, int prec = 4) { return QString::number(v, 'g', prec); }
}  // namespace

TrimPane::TrimPane(const TrimRun& run, QWidget* parent) : QWidget(parent), m_run(run) {
  setObjectName("trimPane");
  const TrimResult& r = m_run.point;
  auto* layout = new QVBoxLayout(this);
  const Eigen::Vector3d M0 = r.thrustMoment + r.aeroMoment;
  QString binding = r.binding.empty() ? tr("none") : QString();
  for (const auto& b : r.binding)
    binding += (binding.isEmpty() ? "" : " ") + QString::fromStdString(b);
  QString text =
      tr("<b>%1</b> (vehicle '%2'): trim <b>%3</b>. Untrimmed moment [%4, %5, %6] ft-lb; residual "
         "[%7, %8, %9] ft-lb; binding limits: %10.")
          .arg(QString::fromStdString(m_run.request.title),
               QString::fromStdString(m_run.vehicle.title),
               r.feasible ? tr("feasible") : tr("INFEASIBLE"), num(M0.x()), num(M0.y()),
               num(M0.z()), num(r.residualMoment.x()), num(r.residualMoment.y()),
               num(r.residualMoment.z()))
          .arg(binding);
  for (const auto& n : r.notes)
    text += "<br>" + tr("Note: ") + QString::fromStdString(n).toHtmlEscaped();
  m_summary = new QLabel(text, this);
  m_summary->setObjectName("trimSummary");
  m_summary->setWordWrap(true);
  layout->addWidget(m_summary);

  m_effectors = new QTableWidget(static_cast<int>(r.effectors.size()), 7, this);
  m_effectors->setObjectName("trimEffectors");
  m_effectors->setHorizontalHeaderLabels({tr("Effector"), tr("Engine"), tr("Kind"), tr("Value"),
                                          tr("Limit"), tr("Fraction"), tr("At limit")});
  for (int i = 0; i < static_cast<int>(r.effectors.size()); ++i) {
    const TrimEffector& e = r.effectors[static_cast<size_t>(i)];
    const QString unit = e.kind == EffectorKind::Throttle ? tr(" dT/T") : tr(" deg");
    const QStringList cells = {
        QString::fromStdString(e.name),
        QString::number(e.engine) + " " + QString::fromStdString(e.engineName),
        QString::fromUtf8(effectorKindName(e.kind)),
        QString::number(e.displayValue(), 'f', 4) + unit,
        QString::number(e.displayLimit(), 'f', 4) + unit,
        QString::number(e.fraction, 'f', 4),
        e.binding ? tr("yes") : QString()};
    for (int c = 0; c < cells.size(); ++c)
      m_effectors->setItem(i, c, new QTableWidgetItem(cells[c]));
  }
  m_effectors->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  m_effectors->setEditTriggers(QAbstractItemView::NoEditTriggers);
  layout->addWidget(m_effectors, 1);

  auto* box = new QGroupBox(
      tr("Control authority about the trim (through the mixing logic, as a fraction of the "
         "attainable bound without it)"),
      this);
  auto* grid = new QGridLayout(box);
  const char* axes[3] = {"Roll", "Pitch", "Yaw"};
  for (int k = 0; k < 3; ++k) {
    const AxisAuthority& a = r.authority[static_cast<size_t>(k)];
    const QString ratio = std::isfinite(a.ratio) ? num(a.ratio, 3) : tr("inf");
    grid->addWidget(
        new QLabel(tr("%1 (ratio %2%3)")
                       .arg(tr(axes[k]), ratio, a.hasAuthority ? "" : tr(", no authority")),
                   box),
        k, 0);
    for (int s = 0; s < 2; ++s) {
      const double have = s == 0 ? a.pos : a.neg,
                   attain = s == 0 ? a.attainablePos : a.attainableNeg;
      auto* bar = new QProgressBar(box);
      bar->setObjectName(QString("authority%1%2").arg(axes[k], s == 0 ? "Pos" : "Neg"));
      bar->setRange(0, 1000);
      bar->setValue(
          attain > 0.0 ? static_cast<int>(std::lround(1000.0 * std::min(1.0, have / attain))) : 0);
      bar->setFormat(QString("%1%2 rad/s^2 of %3").arg(s == 0 ? "+" : "-", num(have), num(attain)));
      grid->addWidget(bar, k, 1 + s);
      m_bars.push_back(bar);
    }
  }
  layout->addWidget(box);
}

}  // namespace maxq::gui
