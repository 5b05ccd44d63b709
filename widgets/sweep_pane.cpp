#include "sweep_pane.hpp"

#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <array>
#include <cmath>

#include "analysis_panes.hpp"
#include "io/qdr_file.hpp"
#include "plot_pane.hpp"
#include "prompter.hpp"
#include "plot/sweep_plots.hpp"

namespace maxq::gui {

namespace {
QTableWidgetItem* numberItem(double v, int decimals) {
  auto* it = new QTableWidgetItem;
  if (std::isfinite(v))
    it->setData(Qt::DisplayRole, QString::number(v, 'f', decimals).toDouble());
  else
    it->setData(Qt::DisplayRole, v > 0 ? QStringLiteral("none") : QStringLiteral("-"));
  it->setFlags(it->flags() & ~Qt::ItemIsEditable);
  return it;
}
QTableWidgetItem* textItem(const QString& s) {
  auto* it = new QTableWidgetItem(s);
  it->setFlags(it->flags() & ~Qt::ItemIsEditable);
  return it;
}
}  // namespace

SweepPane::SweepPane(Prompter* prompter, std::shared_ptr<const SweepModel> model, SweepTable table,
                     QWidget* parent)
    : QWidget(parent), m_prompter(prompter), m_model(std::move(model)), m_data(std::move(table)) {
  auto* layout = new QVBoxLayout(this);
  const SweepMeta& m = m_data.meta;
  long meeting = 0;
  for (const auto& r : m_data.rows) meeting += rowMeetsRequirements(m, r);
  layout->addWidget(new QLabel(
      tr("%1 (%2): %3 of %4 rows, %5 meet GM >= %6 dB and PM >= %7 deg. Double-click a row "
         "for its Nichols loci over the nominal.")
          .arg(QString::fromStdString(m.title), QString::fromStdString(m.kind))
          .arg(m_data.rows.size())
          .arg(m.rows)
          .arg(meeting)
          .arg(m.gmRequirementDb)
          .arg(m.pmRequirementDeg)));
  m_tabs = new QTabWidget(this);
  layout->addWidget(m_tabs, 1);

  auto* page = new QWidget;
  auto* pl = new QVBoxLayout(page);
  m_table = new QTableWidget(page);
  m_table->setObjectName("sweepTable");
  QStringList headers = {tr("Worst"), tr("Row"), tr("Failed engine")};
  for (const auto& p : m.parameterNames) headers << QString::fromStdString(p);
  for (const auto& a : m.axisNames)
    headers << QString::fromStdString(a) + tr(" GM (dB)")
            << QString::fromStdString(a) + tr(" PM (deg)");
  if (m.trim) headers << tr("Trim") << tr("Trim, % of limit") << tr("Min authority");
  if (m.simulation) {
    for (const auto& a : m.attitudeNames)
      headers << tr("Peak %1 error after failure (deg)").arg(QString::fromStdString(a));
    headers << tr("Limit episodes") << tr("Limit time (s)");
  }
  headers << tr("Closed loop") << tr("Worst axis");
  m_table->setColumnCount(headers.size());
  m_table->setHorizontalHeaderLabels(headers);
  m_table->setRowCount(static_cast<int>(m_data.rows.size()));
  for (int i = 0; i < static_cast<int>(m_data.rows.size()); ++i) {
    const SweepRow& r = m_data.rows[static_cast<size_t>(i)];
    int axis = 0;
    std::string margin;
    const double measure = rowWorstMeasure(m, r, &axis, &margin);
    const bool isGm = margin == "GM";
    int c = 0;
    auto* w = numberItem(std::isfinite(measure) ? measure : -1e300, 3);
    if (!std::isfinite(measure)) w->setData(Qt::DisplayRole, -1e300);
    m_table->setItem(i, c++, w);
    auto* idx = numberItem(static_cast<double>(r.index), 0);
    idx->setData(Qt::UserRole, QVariant::fromValue<qlonglong>(r.index));
    m_table->setItem(i, c++, idx);
    m_table->setItem(i, c++, numberItem(r.failedEngine, 0));
    for (double v : r.parameters) m_table->setItem(i, c++, numberItem(v, 6));
    for (size_t a = 0; a < r.axes.size(); ++a) {
      auto* g = numberItem(r.axes[a].gmDb, 2);
      auto* p = numberItem(r.axes[a].pmDeg, 1);
      if (static_cast<int>(a) == axis && (margin == "GM" || margin == "PM")) {
        QFont f = (isGm ? g : p)->font();
        f.setBold(true);
        (isGm ? g : p)->setFont(f);
      }
      m_table->setItem(i, c++, g);
      m_table->setItem(i, c++, p);
    }
    m_table->setItem(i, c++,
                     textItem(r.error    ? tr("ERROR: %1").arg(QString::fromStdString(r.note))
                              : r.stable ? tr("stable")
                                         : tr("UNSTABLE")));
    if (m.trim) {
      m_table->setItem(i, c++,
                       textItem(!r.trim.computed  ? QString("-")
                                : r.trim.feasible ? tr("feasible")
                                                  : tr("INFEASIBLE")));
      m_table->setItem(i, c++, numberItem(r.trim.computed ? 100.0 * r.trim.maxFraction : NAN, 1));
      m_table->setItem(i, c++, numberItem(r.trim.computed ? r.trim.minAuthorityRatio() : NAN, 1));
    }
    if (m.simulation)
      for (size_t a = 0; a < m.attitudeNames.size(); ++a)
        m_table->setItem(
            i, c++,
            numberItem(r.sim.computed && a < r.sim.peakAttitudeErrorAfterFailureDeg.size()
                           ? r.sim.peakAttitudeErrorAfterFailureDeg[a]
                           : NAN,
                       3));
    if (m.simulation) {
      m_table->setItem(i, c++, numberItem(r.sim.computed ? r.sim.limitEpisodes : NAN, 0));
      m_table->setItem(i, c++, numberItem(r.sim.computed ? r.sim.limitDuration : NAN, 3));
    }
    m_table->setItem(i, c++,
                     textItem(r.error    ? tr("ERROR: %1").arg(QString::fromStdString(r.note))
                              : r.stable ? tr("stable")
                                         : tr("UNSTABLE")));
    m_table->setItem(i, c++,
                     textItem(margin == "trim" ? tr("trim infeasible")
                              : margin == "authority"
                                  ? tr("%1 authority")
                                        .arg(QString::fromLatin1(std::array{
                                            "roll", "pitch",
                                            "yaw"}[static_cast<size_t>(std::clamp(axis, 0, 2))]))
                              : axis < static_cast<int>(m.axisNames.size())
                                  ? QString::fromStdString(m.axisNames[static_cast<size_t>(axis)]) +
                                        (isGm ? " GM" : " PM")
                                  : QString()));
  }
  m_table->setSortingEnabled(true);
  m_table->sortItems(0, Qt::AscendingOrder);  // worst first
  m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
  m_table->setSelectionMode(QAbstractItemView::SingleSelection);
  m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  pl->addWidget(m_table, 1);
  auto* buttons = new QHBoxLayout;
  m_export = new QPushButton(tr("Export Case..."), page);
  m_export->setObjectName("exportCase");
  buttons->addStretch(1);
  buttons->addWidget(m_export);
  pl->addLayout(buttons);
  m_tabs->addTab(page, tr("Cases"));
  connect(m_table, &QTableWidget::cellDoubleClicked, this, [this](int row, int) {
    const long r = rowAt(row);
    if (r >= 0) openRow(r);
  });
  connect(m_export, &QPushButton::clicked, this, [this] { exportSelected(); });

  m_margins = new PlotPane(m_prompter, this);
  m_margins->setSpec(plot::sweepMarginsSpec(m_data));
  m_tabs->addTab(m_margins, tr("Margins"));
  if (!m.parameterNames.empty()) {
    m_histogram = new PlotPane(m_prompter, this);
    m_histogram->setSpec(plot::sweepHistogramSpec(m_data));
    m_tabs->addTab(m_histogram, tr("Histograms"));
  }
}

long SweepPane::rowAt(int tableRow) const {
  if (tableRow < 0 || tableRow >= m_table->rowCount()) return -1;
  const QTableWidgetItem* it = m_table->item(tableRow, 1);
  return it ? static_cast<long>(it->data(Qt::UserRole).toLongLong()) : -1;
}

FrequencyAnalysisPane* SweepPane::openRow(long row) {
  LoopAnalysisResult nominal, rowResult;
  try {
    nominal = analyzeLoops(m_model->base, m_model->analysis);
    const SweepRow r = runSweepRow(*m_model, row, true, &rowResult);
    if (r.error) throw MaxqError(r.note);
  } catch (const std::exception& e) {
    m_prompter->showMessage(MessageKind::Error, tr("Sweep"),
                            tr("Row %1: %2").arg(row).arg(e.what()));
    return nullptr;
  }
  // The row over the nominal on one phase branch, labelled "nominal" and "row N".
  nominal.spec.configuration = "nominal";
  rowResult.spec.configuration = "row " + std::to_string(row);
  std::vector<LoopAnalysisResult> configurations{std::move(nominal), std::move(rowResult)};
  alignConfigurations(configurations);
  auto* pane = new FrequencyAnalysisPane(m_prompter, std::move(configurations), this);
  m_tabs->setCurrentIndex(m_tabs->addTab(pane, tr("Row %1 over nominal").arg(row)));
  return pane;
}

bool SweepPane::exportRow(long row, const QString& path, QString* error) {
  Diagnostics d;
  try {
    if (writeFileAtomically(path.toStdString(), rowInputText(*m_model, row), d)) return true;
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    return false;
  }
  if (error) *error = QString::fromStdString(d.toString());
  return false;
}

void SweepPane::exportSelected() {
  const auto sel =
      m_table->selectionModel() ? m_table->selectionModel()->selectedRows() : QModelIndexList{};
  const long row = rowAt(sel.isEmpty() ? 0 : sel.front().row());
  if (row < 0) return;
  const QString dir = QFileInfo(QString::fromStdString(m_model->spec.modelFile)).absolutePath();
  auto path = m_prompter->pickFile(tr("Export Case %1 as an Input File").arg(row), FileMode::Save,
                                   dir, tr("Input files (*.Inp)"));
  if (!path) return;
  QString error;
  if (!exportRow(row, *path, &error))
    m_prompter->showMessage(MessageKind::Error, tr("Export Case"), error);
  else
    m_prompter->showMessage(MessageKind::Info, tr("Export Case"),
                            tr("Row %1 written to %2").arg(row).arg(*path));
}

}  // namespace maxq::gui
