#include "tf_dialog.hpp"

#include "common/text.hpp"

#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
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
const char* kTabTitles[] = {"Input to Output Direct", "Inputs to TF", "TF to Output", "TF to TF",
                            "System Input Definitions", "System Output Definitions", "User Comments"};
bool isConnectionTab(int t) { return t <= TfInterconnectionDialog::TfToTf; }
}  // namespace

TfInterconnectionDialog::TfInterconnectionDialog(Session* session, const Dataset& ds, QWidget* parent)
    : QDialog(parent), m_session(session), m_keyword(ds.keyword), m_title(ds.title), m_tabs(new QTabWidget),
      m_status(new QLabel) {
  setWindowTitle(tr("Transfer Functions Interconnection"));
  setObjectName("tfDialog");
  auto* v = new QVBoxLayout(this);
  v->addWidget(new QLabel(tr("Combined Transfer Functions System Title: <b>%1</b>")
                              .arg(QString::fromStdString(m_title).toHtmlEscaped())));
  auto* blockList = new QListWidget;
  blockList->setMaximumHeight(110);
  v->addWidget(new QLabel(tr("Transfer functions to be combined (systems file %1):")
                              .arg(QFileInfo(session->qdrPath()).fileName())));
  v->addWidget(blockList);
  for (int t = 0; t < TabCount; ++t) {
    m_tables[t] = new QTableWidget(0, isConnectionTab(t) ? 3 : 1);
    if (isConnectionTab(t)) m_tables[t]->setHorizontalHeaderLabels({tr("From"), tr("To"), tr("Gain")});
    else m_tables[t]->setHorizontalHeaderLabels({tr("Text")});
    m_tables[t]->horizontalHeader()->setStretchLastSection(true);
    m_tabs->addTab(m_tables[t], tr(kTabTitles[t]));
  }
  // "Input 2 {Pitch Rate} -> TF 1 {MQHP}, Gain : 1.0" (docs/file-formats/transfer-functions.md)
  static const QRegularExpression conn(
      R"(^\s*(Input|TF)\s+(\d+)\s*(?:\{[^}]*\})?\s*->\s*(TF|Output)\s+(\d+)\s*(?:\{[^}]*\})?)",
      QRegularExpression::CaseInsensitiveOption);
  static const QRegularExpression inName(R"(^\s*Input\s+\d+\s+Name\b)", QRegularExpression::CaseInsensitiveOption);
  static const QRegularExpression outName(R"(^\s*Output\s+\d+\s+Name\b)", QRegularExpression::CaseInsensitiveOption);
  static const QRegularExpression block(R"(^\s*TF\s+\d+\s*$)", QRegularExpression::CaseInsensitiveOption);
  for (const InpLine& l : ds.lines) {
    const QString raw = QString::fromStdString(l.text);
    if (l.blank) continue;
    if (l.comment) {
      addRow(Comments, {raw.trimmed().mid(1).trimmed()}, raw);
      continue;
    }
    const QString label = QString::fromStdString(l.label);
    if (auto m = conn.match(label); m.hasMatch()) {
      const bool fromTf = m.captured(1).compare("TF", Qt::CaseInsensitive) == 0;
      const bool toTf = m.captured(3).compare("TF", Qt::CaseInsensitive) == 0;
      const Tab t = fromTf ? (toTf ? TfToTf : TfToOutput) : (toTf ? InputsToTf : Direct);
      addRow(t, {m.captured(1) + " " + m.captured(2), m.captured(3) + " " + m.captured(4),
                 QString::fromStdString(l.valueText)}, raw);
    } else if (inName.match(label).hasMatch()) {
      addRow(InputDefs, {raw.trimmed()}, raw);
    } else if (outName.match(label).hasMatch()) {
      addRow(OutputDefs, {raw.trimmed()}, raw);
    } else {
      m_headLines << raw;
      if (block.match(label).hasMatch()) {
        m_blockLines << raw.trimmed();
        blockList->addItem(raw.trimmed());
      }
    }
  }
  v->addWidget(new QLabel(tr("Use the Tabs below to View or Modify the Transf. Function Interconnections, "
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
  v->addWidget(m_status);
  connect(modify, &QPushButton::clicked, this, [this] {
    QTableWidget* t = m_tables[m_tabs->currentIndex()];
    if (t->currentItem()) t->editItem(t->currentItem());
  });
  connect(add, &QPushButton::clicked, this, [this] {
    const int t = m_tabs->currentIndex();
    if (isConnectionTab(t)) addConnection(Tab(t), t == TfToTf || t == TfToOutput ? "TF 1" : "Input 1",
                                          t == Direct || t == TfToOutput ? "Output 1" : "TF 1", 1.0);
    else addRow(Tab(t), {QString()}, QString());
  });
  connect(del, &QPushButton::clicked, this, [this] {
    QTableWidget* t = m_tables[m_tabs->currentIndex()];
    deleteConnection(Tab(m_tabs->currentIndex()), t->currentRow());
  });
  connect(runButton, &QPushButton::clicked, this, [this] { run(); });
  connect(save, &QPushButton::clicked, this, [this] { saveInSystemsFile(); });
  connect(update, &QPushButton::clicked, this, [this] { updateInputFile(); });
  connect(exitButton, &QPushButton::clicked, this, &QDialog::reject);
  resize(820, 600);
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

void TfInterconnectionDialog::addConnection(Tab t, const QString& from, const QString& to, double gain) {
  addRow(t, {from, to, QString::number(gain, 'g', 10)}, QString());
}

bool TfInterconnectionDialog::modifyConnection(Tab t, int row, const QString& from, const QString& to, double gain) {
  QTableWidget* table = m_tables[t];
  if (row < 0 || row >= table->rowCount() || !isConnectionTab(t)) return false;
  table->item(row, 0)->setText(from);
  table->item(row, 1)->setText(to);
  table->item(row, 2)->setText(QString::number(gain, 'g', 10));
  return true;
}

bool TfInterconnectionDialog::deleteConnection(Tab t, int row) {
  if (row < 0 || row >= m_tables[t]->rowCount()) return false;
  m_tables[t]->removeRow(row);
  return true;
}

std::string TfInterconnectionDialog::datasetText() const {
  QStringList out;
  out << QString::fromStdString(m_keyword) + " ......" << QString::fromStdString(m_title);
  for (int r = 0; r < m_tables[Comments]->rowCount(); ++r) out << "! " + m_tables[Comments]->item(r, 0)->text();
  out << m_headLines;
  for (int t : {InputsToTf, TfToTf, TfToOutput, Direct, InputDefs, OutputDefs}) {
    QTableWidget* table = m_tables[t];
    for (int r = 0; r < table->rowCount(); ++r) {
      QStringList cells;
      for (int c = 0; c < table->columnCount(); ++c) cells << (table->item(r, c) ? table->item(r, c)->text() : QString());
      const QString raw = table->item(r, 0)->data(kRawRole).toString();
      const bool unchanged = !raw.isEmpty() && table->item(r, 0)->data(kRawRole + 1).toString() == cells.join("\x1f");
      if (unchanged) out << raw;
      else if (isConnectionTab(t)) out << QString("%1 -> %2, Gain : %3").arg(cells[0], cells[1], cells[2]);
      else out << cells[0];
    }
  }
  out << QString(60, '-');
  return (out.join("\n") + "\n").toStdString();
}

bool TfInterconnectionDialog::run() {
  m_result.reset();
  const std::string text = datasetText();
  const std::string title = m_title;
  auto result = std::make_shared<std::optional<StateSpace>>();
  const bool started = m_session->runJob(QString("Transfer Functions: %1").arg(QString::fromStdString(title)),
      [text, title, result](RunContext& ctx) {
        InpFile parsed = parseInpText(text, "(Transfer Functions Interconnection dialog)", *ctx.diag);
        if (parsed.datasets.empty()) return false;
        InpFile combined = *ctx.inp;
        combined.datasets.push_back(parsed.datasets.front());
        QdrFile scratch = *ctx.qdr;
        RunContext c2 = ctx;
        c2.inp = &combined;
        c2.qdr = &scratch;
        c2.overwrite = true;
        if (!maxq::runDataset(combined.datasets.back(), c2)) return false;
        if (const StateSpace* s = scratch.findSystem(title)) *result = *s;
        else ctx.diag->error({}, "the run produced no system '" + title + "'");
        return result->has_value();
      });
  if (!started || !m_session->waitForIdle()) return false;
  m_result = *result;
  m_status->setText(m_result ? tr("Run: %1, %2, %3")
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
      ds = parsed.datasets.front();
      replaced = true;
    }
  if (!replaced) file.datasets.push_back(parsed.datasets.front());
  const bool ok = saveInpFile(file, m_session->inpPath().toStdString(), d);
  m_session->reloadInp();
  return ok;
}

}  // namespace maxq::gui
