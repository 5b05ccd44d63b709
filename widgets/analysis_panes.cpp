#include "analysis_panes.hpp"

#include <QHeaderView>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

#include "analysis/loops.hpp"
#include "io/qdr_file.hpp"
#include "plot_pane.hpp"

namespace maxq::gui {

std::string FrequencyAnalysisOptions::validate() const {
  if (cases.empty()) return "FrequencyAnalysisOptions.cases = (none): choose at least one open-loop system";
  for (size_t i = 0; i < cases.size(); ++i)
    if (cases[i].title.empty())
      return "FrequencyAnalysisOptions.cases[" + std::to_string(i) + "].title = '': name a system of the systems file";
  if (axes.empty()) return "FrequencyAnalysisOptions.axes = (none): at least one loop";
  if (!(decadeLo < decadeHi))
    return "FrequencyAnalysisOptions.decadeLo = " + std::to_string(decadeLo) + ": must be below decadeHi = " +
           std::to_string(decadeHi);
  if (points < 2 || points > 1000000)
    return "FrequencyAnalysisOptions.points = " + std::to_string(points) + ": must be in 2..1000000";
  return {};
}

std::vector<AxisAnalysis> computeFrequencyAnalysis(const FrequencyAnalysisOptions& o, const QdrFile& current) {
  if (const std::string err = o.validate(); !err.empty()) throw MaxqError(err);
  const std::vector<double> w = logspace(o.decadeLo, o.decadeHi, o.points);
  std::vector<AxisAnalysis> out(o.axes.size());
  for (size_t a = 0; a < o.axes.size(); ++a) out[a].axis = o.axes[a];
  for (const auto& c : o.cases) {
    QdrFile other;
    const QdrFile* file = &current;
    if (!c.qdrPath.empty()) {
      Diagnostics d;
      other = QdrFile::load(c.qdrPath, d);
      if (d.hasErrors()) throw MaxqError(d.toString());
      file = &other;
    }
    const StateSpace* g = file->findSystem(c.title);
    if (!g) throw MaxqError("no system '" + c.title + "' in " + (c.qdrPath.empty() ? "the systems file" : c.qdrPath));
    // The loops are the first M inputs and outputs (as in the core's FREQUENCY CONTROL ANALYSIS,
    // project/loop_analysis.hpp); further inputs (commands, gust) and outputs do not take part.
    const int M = static_cast<int>(o.axes.size());
    if (g->ninputs() < M || g->noutputs() < M)
      throw MaxqError("open-loop system '" + c.title + "' has " + std::to_string(g->ninputs()) + " inputs and " +
                      std::to_string(g->noutputs()) + " outputs, but the analysis of " + std::to_string(M) +
                      " loops needs at least " + std::to_string(M) + " of each (the loops are its first " +
                      std::to_string(M) + " inputs and outputs)");
    std::vector<int> first(static_cast<size_t>(M));
    for (int k = 0; k < M; ++k) first[static_cast<size_t>(k)] = k;
    const StateSpace gLoop = selectOutputs(selectInputs(*g, first), first);
    const StateSpace L = o.positiveClosure ? loopFromOpenLoopSystem(gLoop).L : gLoop;
    for (size_t a = 0; a < o.axes.size(); ++a) {
      const LoopTransfer lt = loopAtATime(L, static_cast<int>(a));
      MarginOptions mo;
      mo.grid = w;
      out[a].bode.push_back({c.name, bode(lt.L, 0, 0, w)});
      out[a].margins.push_back(margins(lt.L, mo));
      out[a].descriptions.push_back(lt.description);
    }
  }
  // Overlays on the first case's phase branch (core rule, as maxq-cli analyze and plot).
  for (AxisAnalysis& ax : out) {
    std::vector<BodeData*> curves;
    for (auto& b : ax.bode) curves.push_back(&b.data);
    alignPhaseBranches(curves);
    for (const auto& b : ax.bode) ax.loci.push_back({b.name, nichols(b.data)});
  }
  return out;
}

namespace {
void fillMargins(QTableWidget* t, const AxisAnalysis& a) {
  t->setColumnCount(4);
  t->setHorizontalHeaderLabels({QObject::tr("Case"), QObject::tr("Margin"), QObject::tr("Value"),
                                QObject::tr("Frequency (rad/s)")});
  auto add = [t](const QString& c, const QString& m, const QString& v, const QString& f) {
    const int r = t->rowCount();
    t->insertRow(r);
    t->setItem(r, 0, new QTableWidgetItem(c));
    t->setItem(r, 1, new QTableWidgetItem(m));
    t->setItem(r, 2, new QTableWidgetItem(v));
    t->setItem(r, 3, new QTableWidgetItem(f));
  };
  for (size_t c = 0; c < a.margins.size(); ++c) {
    const QString name = QString::fromStdString(a.loci[c].name);
    const MarginReport& m = a.margins[c];
    add(name, QObject::tr("closed loop"), m.stable ? QObject::tr("stable") : QObject::tr("UNSTABLE"), "");
    for (const GainMargin& g : m.gainMargins)
      add(name, g.db >= 0 ? QObject::tr("gain margin (upper)") : QObject::tr("gain margin (lower)"),
          QString("%1 dB").arg(g.db, 0, 'f', 2), QString::number(g.w, 'g', 5));
    for (const PhaseMargin& p : m.phaseMargins)
      add(name, QObject::tr("phase margin"), QString("%1 deg").arg(p.deg, 0, 'f', 2), QString::number(p.w, 'g', 5));
    for (const DelayMargin& d : m.delayMargins)
      add(name, QObject::tr("delay margin"), QString("%1 s").arg(d.s, 0, 'g', 4), QString::number(d.w, 'g', 5));
  }
  t->resizeColumnsToContents();
  t->horizontalHeader()->setStretchLastSection(true);
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
}
}  // namespace

FrequencyAnalysisPane::FrequencyAnalysisPane(Prompter* prompter, const std::vector<AxisAnalysis>& axes,
                                             QWidget* parent)
    : QWidget(parent), m_tabs(new QTabWidget) {
  auto* v = new QVBoxLayout(this);
  v->setContentsMargins(0, 0, 0, 0);
  v->addWidget(m_tabs);
  for (const AxisAnalysis& a : axes) {
    auto* split = new QSplitter;
    auto* plots = new QTabWidget;
    auto* nich = new PlotPane(prompter);
    nich->setSpec(plot::nicholsSpec(a.axis + " Axis Open-Loop Stability", a.loci));
    auto* bodePane = new PlotPane(prompter);
    std::vector<plot::NamedBode> withMargins = a.bode;
    for (size_t c = 0; c < withMargins.size() && c < a.margins.size(); ++c) withMargins[c].margins = &a.margins[c];
    bodePane->setSpec(plot::bodeSpec(a.axis + " Axis Open-Loop Frequency Response", withMargins));
    plots->addTab(nich, tr("Nichols"));
    plots->addTab(bodePane, tr("Bode"));
    auto* table = new QTableWidget;
    fillMargins(table, a);
    if (!a.descriptions.empty()) table->setToolTip(QString::fromStdString(a.descriptions.front()));
    split->addWidget(plots);
    split->addWidget(table);
    split->setStretchFactor(0, 3);
    split->setStretchFactor(1, 1);
    m_tabs->addTab(split, QString::fromStdString(a.axis));
    m_plots.push_back(nich);
    m_bodes.push_back(bodePane);
    m_tables.push_back(table);
  }
}

}  // namespace maxq::gui
