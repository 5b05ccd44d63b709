#include "analysis_panes.hpp"

#include <QHeaderView>
#include <QScrollBar>
#include <QSplitter>
#include <QStackedWidget>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>

#include "plot/plot_builders.hpp"
#include "plot_pane.hpp"

namespace maxq::gui {

namespace {

void fillMargins(QTableWidget* t, const std::vector<LoopAnalysisResult>& results, size_t axis) {
  t->setColumnCount(5);
  t->setHorizontalHeaderLabels({QObject::tr("Case"), QObject::tr("Margin"), QObject::tr("Value"),
                                QObject::tr("Frequency (rad/s)"), QString()});
  auto add = [t](const QString& c, const QString& m, const QString& v, const QString& f,
                 bool governing) {
    const int r = t->rowCount();
    t->insertRow(r);
    const QStringList cells{c, m, v, f, governing ? QObject::tr("governing") : QString()};
    for (int k = 0; k < cells.size(); ++k) {
      auto* item = new QTableWidgetItem(cells[k]);
      if (governing) {
        QFont font = item->font();
        font.setBold(true);
        item->setFont(font);
      }
      item->setData(Qt::UserRole, governing);
      t->setItem(r, k, item);
    }
  };
  for (const LoopAnalysisResult& res : results) {
    if (axis >= res.axes.size()) continue;
    const QString name = QString::fromStdString(res.spec.configuration);
    const MarginReport& m = res.axes[axis].margins;
    add(name, QObject::tr("closed loop"),
        m.stable ? QObject::tr("stable") : QObject::tr("UNSTABLE"), "", false);
    for (const GainMargin& g : m.gainMargins)
      add(name, g.db >= 0 ? QObject::tr("gain margin (upper)") : QObject::tr("gain margin (lower)"),
          QString("%1 dB").arg(g.db, 0, 'f', 2), QString::number(g.w, 'g', 5),
          m.gm && m.gm->w == g.w && m.gm->db == g.db);
    for (const PhaseMargin& p : m.phaseMargins)
      add(name, QObject::tr("phase margin"), QString("%1 deg").arg(p.deg, 0, 'f', 2),
          QString::number(p.w, 'g', 5), m.pm && m.pm->w == p.w && m.pm->deg == p.deg);
    for (const DelayMargin& d : m.delayMargins)
      add(name, QObject::tr("delay margin"), QString("%1 s").arg(d.s, 0, 'g', 4),
          QString::number(d.w, 'g', 5), false);
  }
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  t->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  t->horizontalHeader()->setStretchLastSection(false);
  t->resizeColumnsToContents();
  t->setToolTip(QString::fromStdString(results.empty() || axis >= results.front().axes.size()
                                           ? std::string()
                                           : results.front().axes[axis].description));
}

// The width that shows every column of `t` without a horizontal scroll bar.
int neededWidth(QTableWidget* t) {
  t->resizeColumnsToContents();
  int w = t->verticalHeader()->sizeHint().width() + 2 * t->frameWidth() +
          t->verticalScrollBar()->sizeHint().width() + 4;
  for (int c = 0; c < t->columnCount(); ++c)
    w += std::max(t->columnWidth(c), t->horizontalHeader()->sectionSizeHint(c));
  return w;
}

}  // namespace

FrequencyAnalysisPane::FrequencyAnalysisPane(Prompter* prompter,
                                             std::vector<LoopAnalysisResult> configurations,
                                             QWidget* parent)
    : QWidget(parent),
      m_results(std::move(configurations)),
      m_split(new QSplitter(Qt::Horizontal)),
      m_tabs(new QTabWidget),
      m_tableStack(new QStackedWidget) {
  auto* v = new QVBoxLayout(this);
  v->setContentsMargins(0, 0, 0, 0);
  v->addWidget(m_split);
  m_split->addWidget(m_tabs);
  m_split->addWidget(m_tableStack);
  m_split->setChildrenCollapsible(false);
  m_split->setStretchFactor(0, 3);
  m_split->setStretchFactor(1, 1);
  const size_t axes = m_results.empty() ? 0 : m_results.front().axes.size();
  int tableWidth = 0;
  for (size_t a = 0; a < axes; ++a) {
    const std::string axis = m_results.front().axes[a].name;
    std::vector<plot::NamedNichols> loci;
    std::vector<plot::NamedBode> curves;
    for (const LoopAnalysisResult& r : m_results) {
      if (a >= r.axes.size()) continue;
      loci.push_back({r.spec.configuration, nichols(r.axes[a].bode)});
      curves.push_back({r.spec.configuration, r.axes[a].bode, &r.axes[a].margins});
    }
    auto* plots = new QTabWidget;
    auto* nich = new PlotPane(prompter);
    nich->setSpec(plot::nicholsSpec(axis + " Axis Open-Loop Stability", loci));
    auto* bodePane = new PlotPane(prompter);
    bodePane->setSpec(plot::bodeSpec(axis + " Axis Open-Loop Frequency Response", curves));
    plots->addTab(nich, tr("Nichols"));
    plots->addTab(bodePane, tr("Bode"));
    auto* table = new QTableWidget;
    table->setObjectName(QString("margins%1").arg(QString::fromStdString(axis)));
    fillMargins(table, m_results, a);
    tableWidth = std::max(tableWidth, neededWidth(table));
    m_tabs->addTab(plots, QString::fromStdString(axis));
    m_tableStack->addWidget(table);
    m_plots.push_back(nich);
    m_bodes.push_back(bodePane);
    m_tables.push_back(table);
  }
  // The table keeps the width its columns need (the Value and Frequency columns were hidden at
  // the default width); one width for every axis.
  m_tableStack->setMinimumWidth(tableWidth);
  connect(m_tabs, &QTabWidget::currentChanged, m_tableStack, &QStackedWidget::setCurrentIndex);
}

}  // namespace maxq::gui
