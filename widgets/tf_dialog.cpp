#include "tf_dialog.hpp"

#include "common/text.hpp"

#include <algorithm>
#include <map>
#include <set>

#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QRegularExpression>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>

#include "project/run_context.hpp"
#include "prompter.hpp"
#include "session.hpp"

namespace maxq::gui {

namespace {
constexpr int kRawRole = Qt::UserRole + 7;
const char* kTabTitles[] = {"Input to Output Direct",
                            "Inputs to TF",
                            "TF to Output",
                            "TF to TF",
                            "System Input Definitions",
                            "System Output Definitions",
                            "User Comments"};
bool isConnectionTab(int t) { return t <= TfInterconnectionDialog::TfToTf; }
}  // namespace

TfInterconnectionDialog::TfInterconnectionDialog(Session* session, const Dataset& ds,
                                                 QWidget* parent)
    : QDialog(parent),
      m_session(session),
      m_keyword(ds.keyword),
      m_title(ds.title),
      m_tabs(new QTabWidget),
      m_coeffs(new QTableWidget(0, CoefficientColumnCount)),
      m_status(new QLabel) {
  setWindowTitle(tr("Transfer Functions Interconnection"));
  setObjectName("tfDialog");
  m_headerLine = !ds.rawLines.empty() ? ds.rawLines.front() : m_keyword + " ......";
  m_separatorLine = ds.terminated && ds.rawLines.size() > 1 && isSeparatorLine(ds.rawLines.back())
                        ? ds.rawLines.back()
                        : std::string(60, '-');

  // The core reads the lines (one path: the processor's own parser).
  TfSystemSpec spec;
  Diagnostics problems;
  if (!parseTransferFunctionSystem(ds, spec, problems)) {
    QStringList lines;
    for (const Diagnostic& d : problems.all())
      if (d.severity == Severity::Error) lines << QString::fromStdString(d.format());
    m_parseProblems = lines.join("\n");
  }
  for (const TfSystemBlock& b : spec.blocks) m_blockNames << QString::fromStdString(b.name);
  for (const Signal& sig : spec.inputs) m_inputNames << QString::fromStdString(sig.name);
  for (const Signal& sig : spec.outputs) m_outputNames << QString::fromStdString(sig.name);
  std::map<int, const TfSystemLink*> linkAt;
  for (const TfSystemLink& l : spec.links) linkAt[l.where.line] = &l;
  std::set<int> inputDefAt, outputDefAt;
  for (const SourceLocation& w : spec.inputAt) inputDefAt.insert(w.line);
  for (const SourceLocation& w : spec.outputAt) outputDefAt.insert(w.line);
  std::map<int, std::pair<int, HeadLine::Role>> blockLineAt;
  for (int b = 0; b < static_cast<int>(spec.blocks.size()); ++b) {
    blockLineAt[spec.blocks[b].where.line] = {b, HeadLine::Title};
    if (spec.blocks[b].numeratorLine > 0)
      blockLineAt[spec.blocks[b].numeratorLine] = {b, HeadLine::Numerator};
    if (spec.blocks[b].denominatorLine > 0)
      blockLineAt[spec.blocks[b].denominatorLine] = {b, HeadLine::Denominator};
  }
  m_blockCoeffs.resize(spec.blocks.size());

  auto* v = new QVBoxLayout(this);
  v->addWidget(new QLabel(tr("Combined Transfer Functions System Title: <b>%1</b>")
                              .arg(QString::fromStdString(m_title).toHtmlEscaped())));
  v->addWidget(new QLabel(
      tr("Transfer functions to be combined (systems file %1); coefficients in descending "
         "powers of s, editable:")
          .arg(QFileInfo(session->qdrPath()).fileName())));
  m_coeffs->setObjectName("tfCoefficients");
  m_coeffs->setHorizontalHeaderLabels(
      {tr("Transfer Function"), tr("Numerator"), tr("Denominator")});
  m_coeffs->horizontalHeader()->setSectionResizeMode(TfColumn, QHeaderView::ResizeToContents);
  m_coeffs->horizontalHeader()->setSectionResizeMode(NumeratorColumn, QHeaderView::Stretch);
  m_coeffs->horizontalHeader()->setSectionResizeMode(DenominatorColumn, QHeaderView::Stretch);
  m_coeffs->verticalHeader()->setVisible(false);
  v->addWidget(m_coeffs);
  for (int t = 0; t < TabCount; ++t) {
    m_tables[t] = new QTableWidget(0, isConnectionTab(t) ? 3 : 1);
    if (isConnectionTab(t))
      m_tables[t]->setHorizontalHeaderLabels({tr("From"), tr("To"), tr("Gain")});
    else
      m_tables[t]->setHorizontalHeaderLabels({tr("Text")});
    if (isConnectionTab(t)) {
      m_tables[t]->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
      m_tables[t]->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Stretch);
    }
    m_tables[t]->horizontalHeader()->setStretchLastSection(true);
    m_tabs->addTab(m_tables[t], tr(kTabTitles[t]));
  }

  std::map<int, const InpLine*> lineAt;
  for (const InpLine& l : ds.lines) lineAt[l.line] = &l;
  auto endCell = [this](const TfEndpoint& e) {
    return namedEnd(QString::fromStdString(
        tfEndpointText(e) + (e.label.empty() ? std::string() : " {" + e.label + "}")));
  };
  for (const InpLine& l : ds.lines) {
    const QString raw = QString::fromStdString(l.text);
    if (l.blank) continue;
    if (l.comment) {
      addRow(Comments, {raw.trimmed().mid(1).trimmed()}, raw);
    } else if (auto it = linkAt.find(l.line); it != linkAt.end()) {
      const TfSystemLink& k = *it->second;
      const bool fromTf = k.from.kind == TfEndKind::Tf, toTf = k.to.kind == TfEndKind::Tf;
      const Tab t = fromTf ? (toTf ? TfToTf : TfToOutput) : (toTf ? InputsToTf : Direct);
      addRow(t, {endCell(k.from), endCell(k.to), QString::fromStdString(l.valueText)}, raw);
    } else if (inputDefAt.count(l.line)) {
      addRow(InputDefs, {raw.trimmed()}, raw);
    } else if (outputDefAt.count(l.line)) {
      addRow(OutputDefs, {raw.trimmed()}, raw);
    } else if (auto b = blockLineAt.find(l.line); b != blockLineAt.end()) {
      m_headLines.push_back({raw, b->second.first, b->second.second});
      Coefficients& c = m_blockCoeffs[b->second.first];
      QStringList values;
      for (const std::string& x : l.values) values << QString::fromStdString(x);
      if (b->second.second == HeadLine::Title) m_blockLines << raw.trimmed();
      if (b->second.second == HeadLine::Numerator)
        c.numerator = c.originalNumerator = values.join("  ");
      if (b->second.second == HeadLine::Denominator)
        c.denominator = c.originalDenominator = values.join("  ");
    } else {
      m_headLines.push_back({raw, -1, HeadLine::Other});
    }
  }
  // The coefficient table: one row per TF; editable when both polynomial lines are present.
  for (int b = 0; b < static_cast<int>(spec.blocks.size()); ++b) {
    m_coeffs->insertRow(b);
    auto* title = new QTableWidgetItem(QString("TF %1 : %2").arg(b + 1).arg(m_blockNames[b]));
    title->setFlags(title->flags() & ~Qt::ItemIsEditable);
    m_coeffs->setItem(b, TfColumn, title);
    const bool editable = spec.blocks[b].numeratorLine > 0 && spec.blocks[b].denominatorLine > 0;
    for (int c : {int(NumeratorColumn), int(DenominatorColumn)}) {
      auto* item = new QTableWidgetItem(c == NumeratorColumn ? m_blockCoeffs[b].numerator
                                                             : m_blockCoeffs[b].denominator);
      if (!editable) {
        item->setFlags(item->flags() & ~Qt::ItemIsEditable);
        item->setToolTip(
            tr("this TF's numerator or denominator line is missing: edit the input file"));
      } else {
        item->setToolTip(tr("coefficients, highest power of s first, separated by blanks"));
      }
      m_coeffs->setItem(b, c, item);
    }
  }
  m_coeffs->resizeRowsToContents();
  {
    int h = m_coeffs->horizontalHeader()->sizeHint().height() + 2 * m_coeffs->frameWidth();
    for (int r = 0; r < m_coeffs->rowCount(); ++r) h += m_coeffs->rowHeight(r);
    m_coeffs->setMinimumHeight(std::min(h, 96));
    m_coeffs->setMaximumHeight(std::max(std::min(h, 220), 60));
  }
  connect(m_coeffs, &QTableWidget::itemChanged, this, &TfInterconnectionDialog::coefficientEdited);
  for (int t = 0; t < TabCount; ++t) {
    if (isConnectionTab(t))
      connect(m_tables[t], &QTableWidget::itemChanged, this,
              [this, t](QTableWidgetItem* it) { connectionEdited(Tab(t), it); });
    else if (t == InputDefs || t == OutputDefs)
      connect(m_tables[t], &QTableWidget::itemChanged, this, [this] { refreshNames(); });
  }

  for (int t = 0; t <= TfToTf; ++t)  // open on the first connection tab that has rows
    if (m_tables[t]->rowCount() > 0) {
      m_tabs->setCurrentIndex(t);
      break;
    }

  v->addWidget(
      new QLabel(tr("Use the Tabs below to View or Modify the Transf. Function Interconnections, "
                    "Modify the Input/Output Labels, or write Notes and Comments")));
  v->addWidget(m_tabs, 1);
  auto* row = new QHBoxLayout;
  auto* modify = new QPushButton(tr("Modify a Connection"));
  auto* add = new QPushButton(tr("Add New Connection"));
  auto* del = new QPushButton(tr("Delete a Connection"));
  auto* runButton = new QPushButton(tr("Run"));
  auto* save = new QPushButton(tr("Save in File"));
  auto* update = new QPushButton(tr("Update Input File"));
  auto* exitButton = new QPushButton(tr("Exit"));
  for (QPushButton* b : {modify, add, del, runButton, save, update, exitButton}) row->addWidget(b);
  v->addLayout(row);
  m_status->setWordWrap(true);
  m_status->setTextInteractionFlags(Qt::TextSelectableByMouse);
  if (!m_parseProblems.isEmpty())
    m_status->setText(
        tr("The dataset has errors (lines the core could not read are kept as written; Run "
           "reports them):\n%1")
            .arg(m_parseProblems));
  v->addWidget(m_status);
  connect(modify, &QPushButton::clicked, this, [this] {
    QTableWidget* t = m_tables[m_tabs->currentIndex()];
    if (t->currentItem()) t->editItem(t->currentItem());
  });
  connect(add, &QPushButton::clicked, this, [this] {
    const int t = m_tabs->currentIndex();
    if (isConnectionTab(t))
      addConnection(Tab(t), t == TfToTf || t == TfToOutput ? "TF 1" : "Input 1",
                    t == Direct || t == TfToOutput ? "Output 1" : "TF 1", 1.0);
    else
      addRow(Tab(t), {QString()}, QString());
  });
  connect(del, &QPushButton::clicked, this, [this] {
    QTableWidget* t = m_tables[m_tabs->currentIndex()];
    deleteConnection(Tab(m_tabs->currentIndex()), t->currentRow());
  });
  connect(runButton, &QPushButton::clicked, this, [this] { run(); });
  connect(save, &QPushButton::clicked, this, [this] { saveInSystemsFile(); });
  connect(update, &QPushButton::clicked, this, [this] { updateInputFile(); });
  connect(exitButton, &QPushButton::clicked, this, &QDialog::reject);
  resize(980, 680);
}

QString TfInterconnectionDialog::statusText() const { return m_status->text(); }

QString TfInterconnectionDialog::namedEnd(const QString& end) const {
  const std::optional<TfEndpoint> e = parseTfEndpoint(end.trimmed().toStdString());
  if (!e) return end.trimmed();
  const QStringList& names = e->kind == TfEndKind::Input ? m_inputNames
                             : e->kind == TfEndKind::Tf  ? m_blockNames
                                                         : m_outputNames;
  QString label = QString::fromStdString(e->label);
  if (e->index >= 0 && e->index < names.size()) {
    const QString& name = names[e->index];
    const bool tfMismatch = e->kind == TfEndKind::Tf && !label.isEmpty() && label != name;
    if (!tfMismatch && !name.contains('{') && !name.contains('}')) label = name;
  }
  const QString base = QString::fromStdString(tfEndpointText(*e));
  return label.isEmpty() ? base : base + " {" + label + "}";
}

void TfInterconnectionDialog::connectionEdited(Tab, QTableWidgetItem* item) {
  if (m_updating || !item || item->column() > 1) return;
  const QString named = namedEnd(item->text());
  if (named == item->text()) return;
  m_updating = true;
  item->setText(named);
  m_updating = false;
}

// The definitions changed: read them again (through the core) and rename the connection ends.
void TfInterconnectionDialog::refreshNames() {
  if (m_updating) return;
  Diagnostics quiet;
  const InpFile parsed =
      parseInpText(datasetText(), "(Transfer Functions Interconnection dialog)", quiet);
  if (parsed.datasets.empty()) return;
  TfSystemSpec spec;
  parseTransferFunctionSystem(parsed.datasets.front(), spec, quiet);
  m_inputNames.clear();
  m_outputNames.clear();
  for (const Signal& sig : spec.inputs) m_inputNames << QString::fromStdString(sig.name);
  for (const Signal& sig : spec.outputs) m_outputNames << QString::fromStdString(sig.name);
  m_updating = true;
  for (int t = 0; t <= TfToTf; ++t)
    for (int r = 0; r < m_tables[t]->rowCount(); ++r)
      for (int c = 0; c < 2; ++c)
        if (QTableWidgetItem* it = m_tables[t]->item(r, c)) {
          const QString named = namedEnd(it->text());
          if (named != it->text()) it->setText(named);
        }
  m_updating = false;
}

void TfInterconnectionDialog::coefficientEdited(QTableWidgetItem* item) {
  if (m_updating || !item || item->column() == TfColumn) return;
  const int b = item->row();
  if (b < 0 || b >= static_cast<int>(m_blockCoeffs.size())) return;
  const QString num = item->column() == NumeratorColumn ? item->text() : m_blockCoeffs[b].numerator;
  const QString den =
      item->column() == DenominatorColumn ? item->text() : m_blockCoeffs[b].denominator;
  if (!setCoefficients(b, num, den)) {
    m_updating = true;  // back to the accepted text
    item->setText(item->column() == NumeratorColumn ? m_blockCoeffs[b].numerator
                                                    : m_blockCoeffs[b].denominator);
    m_updating = false;
  }
}

void TfInterconnectionDialog::refuse(const QString& why) {
  m_status->setText(why);
  if (m_session->prompter())
    m_session->prompter()->showMessage(MessageKind::Warning,
                                       tr("Transfer Functions Interconnection"), why);
}

bool TfInterconnectionDialog::setCoefficients(int b, const QString& numerator,
                                              const QString& denominator, QString* why) {
  auto fail = [&](const QString& w) {
    if (why) *why = w;
    refuse(w);
    return false;
  };
  if (b < 0 || b >= m_coeffs->rowCount()) return fail(tr("there is no TF %1").arg(b + 1));
  const QString who = tr("TF %1 (%2)").arg(b + 1).arg(m_blockNames.value(b));
  if (!(m_coeffs->item(b, NumeratorColumn)->flags() & Qt::ItemIsEditable))
    return fail(
        tr("%1: its numerator or denominator line is missing; edit the input file").arg(who));
  // Blank- or comma-separated tokens, shown and written joined by two blanks.
  static const QRegularExpression sep(R"([\s,]+)");
  for (const QString& t : {numerator, denominator})
    if (t.contains('\n') || t.contains('\r'))
      return fail(tr("%1: coefficients must be on one line").arg(who));
  const QString num = numerator.split(sep, Qt::SkipEmptyParts).join("  ");
  const QString den = denominator.split(sep, Qt::SkipEmptyParts).join("  ");
  // The core reads the dataset as it would be written: numbers, their count, the order limit.
  Diagnostics d;
  const InpFile parsed =
      parseInpText(textWith(b, num, den), "(Transfer Functions Interconnection dialog)", d);
  TfSystemSpec spec;
  if (parsed.datasets.size() == 1) parseTransferFunctionSystem(parsed.datasets.front(), spec, d);
  if (b >= static_cast<int>(spec.blocks.size()))
    return fail(tr("%1: the edited dataset cannot be read: %2")
                    .arg(who, QString::fromStdString(d.toString())));
  const TfSystemBlock& nb = spec.blocks[b];
  for (const Diagnostic& x : d.all())
    if (x.severity == Severity::Error &&
        (x.where.line == nb.where.line || x.where.line == nb.numeratorLine ||
         x.where.line == nb.denominatorLine))
      return fail(tr("%1: %2").arg(who, QString::fromStdString(x.message)));
  if (!nb.complete) return fail(tr("%1: the coefficients cannot be read").arg(who));
  if (nb.tf.den.front() == 0.0)
    return fail(
        tr("%1: the leading (highest power of s) denominator coefficient must be non-zero; found '%2'")
            .arg(who, den));
  if (const std::string p = realizationProblem(nb.tf, nb.name); !p.empty())
    return fail(tr("%1: %2").arg(who, QString::fromStdString(p)));
  m_blockCoeffs[b].numerator = num;
  m_blockCoeffs[b].denominator = den;
  m_updating = true;
  m_coeffs->item(b, NumeratorColumn)->setText(num);
  m_coeffs->item(b, DenominatorColumn)->setText(den);
  m_updating = false;
  m_status->setText(
      tr("%1: numerator %2, denominator %3 (Run to rebuild the system)").arg(who, num, den));
  if (why) why->clear();
  return true;
}

void TfInterconnectionDialog::addRow(Tab t, const QStringList& cells, const QString& raw) {
  QTableWidget* table = m_tables[t];
  const int r = table->rowCount();
  table->insertRow(r);
  for (int c = 0; c < cells.size() && c < table->columnCount(); ++c) {
    auto* item = new QTableWidgetItem(cells[c]);
    item->setData(kRawRole, c == 0 ? raw : QString());
    table->setItem(r, c, item);
  }
  // Remember the original cell texts so an edit is detected.
  table->item(r, 0)->setData(kRawRole + 1, cells.join("\x1f"));
}

void TfInterconnectionDialog::addConnection(Tab t, const QString& from, const QString& to,
                                            double gain) {
  addRow(t, {namedEnd(from), namedEnd(to), QString::number(gain, 'g', 10)}, QString());
}

bool TfInterconnectionDialog::modifyConnection(Tab t, int row, const QString& from,
                                               const QString& to, double gain) {
  QTableWidget* table = m_tables[t];
  if (row < 0 || row >= table->rowCount() || !isConnectionTab(t)) return false;
  m_updating = true;
  table->item(row, 0)->setText(namedEnd(from));
  table->item(row, 1)->setText(namedEnd(to));
  table->item(row, 2)->setText(QString::number(gain, 'g', 10));
  m_updating = false;
  return true;
}

bool TfInterconnectionDialog::deleteConnection(Tab t, int row) {
  if (row < 0 || row >= m_tables[t]->rowCount()) return false;
  m_tables[t]->removeRow(row);
  return true;
}

std::string TfInterconnectionDialog::datasetText() const { return textWith(-1, {}, {}); }

std::string TfInterconnectionDialog::textWith(int block, const QString& numerator,
                                              const QString& denominator) const {
  QStringList out;
  out << QString::fromStdString(m_headerLine) << QString::fromStdString(m_title);
  for (int r = 0; r < m_tables[Comments]->rowCount(); ++r) {
    const QString raw = m_tables[Comments]->item(r, 0)->data(kRawRole).toString();
    const QString text = m_tables[Comments]->item(r, 0)->text();
    const bool unchanged =
        !raw.isEmpty() && m_tables[Comments]->item(r, 0)->data(kRawRole + 1).toString() == text;
    out << (unchanged ? raw : "! " + text);
  }
  for (const HeadLine& h : m_headLines) {
    if (h.block < 0 || (h.role != HeadLine::Numerator && h.role != HeadLine::Denominator)) {
      out << h.raw;
      continue;
    }
    const Coefficients& c = m_blockCoeffs[h.block];
    const bool isNum = h.role == HeadLine::Numerator;
    const QString now = h.block == block ? (isNum ? numerator : denominator)
                                         : (isNum ? c.numerator : c.denominator);
    if (now == (isNum ? c.originalNumerator : c.originalDenominator))
      out << h.raw;
    else
      out << h.raw.left(h.raw.lastIndexOf(':') + 1) + " " + now;
  }
  for (int t : {InputsToTf, TfToTf, TfToOutput, Direct, InputDefs, OutputDefs}) {
    QTableWidget* table = m_tables[t];
    for (int r = 0; r < table->rowCount(); ++r) {
      QStringList cells;
      for (int c = 0; c < table->columnCount(); ++c)
        cells << (table->item(r, c) ? table->item(r, c)->text() : QString());
      const QString raw = table->item(r, 0)->data(kRawRole).toString();
      const bool unchanged =
          !raw.isEmpty() && table->item(r, 0)->data(kRawRole + 1).toString() == cells.join("\x1f");
      if (unchanged)
        out << raw;
      else if (isConnectionTab(t))
        out << QString("%1 -> %2, Gain : %3").arg(cells[0], cells[1], cells[2]);
      else
        out << cells[0];
    }
  }
  out << QString::fromStdString(m_separatorLine);
  return (out.join("\n") + "\n").toStdString();
}

bool TfInterconnectionDialog::run() {
  m_result.reset();
  const std::string text = datasetText();
  const std::string title = m_title;
  auto result = std::make_shared<std::optional<StateSpace>>();
  const bool started =
      m_session->runJob(QString("Transfer Functions: %1").arg(QString::fromStdString(title)),
                        [text, title, result](RunContext& ctx) {
                          InpFile parsed = parseInpText(
                              text, "(Transfer Functions Interconnection dialog)", *ctx.diag);
                          if (parsed.datasets.empty()) return false;
                          InpFile combined = *ctx.inp;
                          combined.datasets.push_back(parsed.datasets.front());
                          QdrFile scratch = *ctx.qdr;
                          RunContext c2 = ctx;
                          c2.inp = &combined;
                          c2.qdr = &scratch;
                          c2.overwrite = true;
                          if (!maxq::runDataset(combined.datasets.back(), c2)) return false;
                          if (const StateSpace* s = scratch.findSystem(title))
                            *result = *s;
                          else
                            ctx.diag->error({}, "the run produced no system '" + title + "'");
                          return result->has_value();
                        });
  if (!started || !m_session->waitForIdle()) return false;
  m_result = *result;
  m_status->setText(m_result
                        ? tr("Run: %1, %2, %3")
                              .arg(QString::fromStdString(countOf(m_result->ninputs(), "input")),
                                   QString::fromStdString(countOf(m_result->noutputs(), "output")),
                                   QString::fromStdString(countOf(m_result->nstates(), "state")))
                        : tr("Run failed: see the Diagnostics pane"));
  return m_result.has_value();
}

bool TfInterconnectionDialog::saveInSystemsFile() {
  if (!m_result && !run()) return false;
  return m_session->saveSystem(*m_result);
}

bool TfInterconnectionDialog::updateInputFile() {
  Diagnostics d;
  InpFile file = readInpFile(m_session->inpPath().toStdString(), d);
  InpFile parsed = parseInpText(datasetText(), m_session->inpPath().toStdString(), d);
  if (parsed.datasets.empty()) return false;
  bool replaced = false;
  for (Dataset& ds : file.datasets)
    if (ds.keyword == m_keyword && ds.title == m_title) {
      std::vector<std::string> preamble =
          std::move(ds.preamble);  // the text before the header stays
      ds = parsed.datasets.front();
      ds.preamble = std::move(preamble);
      replaced = true;
    }
  if (!replaced) file.datasets.push_back(parsed.datasets.front());
  const bool ok = saveInpFile(file, m_session->inpPath().toStdString(), d);
  m_session->reloadInp();
  return ok;
}

}  // namespace maxq::gui
