#include "editors.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QLocale>
#include <QFile>
#include <QFileInfo>
#include <QFontMetrics>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QPainter>
#include <QPushButton>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QTextBlock>
#include <QVBoxLayout>
#include <cmath>
#include <functional>

#include "analysis/frequency_response.hpp"
#include "analysis/pole_table.hpp"
#include "common/text.hpp"
#include "prompter.hpp"
#include "session.hpp"

namespace maxq::gui {

// ---- CodeEditor ----

namespace {
class Gutter : public QWidget {
 public:
  explicit Gutter(CodeEditor* e) : QWidget(e), m_editor(e) {}
  QSize sizeHint() const override { return {m_editor->gutterWidth(), 0}; }

 protected:
  void paintEvent(QPaintEvent* event) override { m_editor->paintGutter(event); }

 private:
  CodeEditor* m_editor;
};
}  // namespace

CodeEditor::CodeEditor(QWidget* parent) : QPlainTextEdit(parent), m_gutter(new Gutter(this)) {
  setFont(InpEditor::editorFont());
  setLineWrapMode(QPlainTextEdit::NoWrap);
  connect(this, &QPlainTextEdit::blockCountChanged, this,
          [this] { setViewportMargins(gutterWidth(), 0, 0, 0); });
  connect(this, &QPlainTextEdit::updateRequest, this, [this](const QRect& r, int dy) {
    if (dy)
      m_gutter->scroll(0, dy);
    else
      m_gutter->update(0, r.y(), m_gutter->width(), r.height());
  });
  setViewportMargins(gutterWidth(), 0, 0, 0);
}

int CodeEditor::gutterWidth() const {
  int digits = 1;
  for (int n = std::max(1, blockCount()); n >= 10; n /= 10) ++digits;
  return 8 + fontMetrics().horizontalAdvance(QLatin1Char('9')) * std::max(3, digits);
}

void CodeEditor::resizeEvent(QResizeEvent* event) {
  QPlainTextEdit::resizeEvent(event);
  const QRect cr = contentsRect();
  m_gutter->setGeometry(QRect(cr.left(), cr.top(), gutterWidth(), cr.height()));
}

void CodeEditor::paintGutter(QPaintEvent* event) {
  QPainter painter(m_gutter);
  painter.fillRect(event->rect(), QColor("#f0f0f0"));
  QTextBlock block = firstVisibleBlock();
  int top = qRound(blockBoundingGeometry(block).translated(contentOffset()).top());
  int bottom = top + qRound(blockBoundingRect(block).height());
  const int current = textCursor().blockNumber();
  while (block.isValid() && top <= event->rect().bottom()) {
    if (block.isVisible() && bottom >= event->rect().top()) {
      painter.setPen(block.blockNumber() == current ? QColor("#000000") : QColor("#909090"));
      painter.drawText(0, top, m_gutter->width() - 4, fontMetrics().height(), Qt::AlignRight,
                       QString::number(block.blockNumber() + 1));
    }
    block = block.next();
    top = bottom;
    bottom = top + qRound(blockBoundingRect(block).height());
  }
}

void CodeEditor::gotoLine(int line) {
  QTextBlock block = document()->findBlockByNumber(std::max(0, line - 1));
  if (!block.isValid()) return;
  QTextCursor c(block);
  c.movePosition(QTextCursor::EndOfBlock, QTextCursor::KeepAnchor);
  setTextCursor(c);
  centerCursor();
  setFocus();
}

// ---- InpEditor ----

QFont InpEditor::editorFont() {
  // The first monospace family whose underscore lies inside the line box (above the descent) at
  // 10 pt; the point size grows until it does, since small sizes round the descent down.
  for (int size = 10; size <= 14; ++size)
    for (const char* family :
         {"DejaVu Sans Mono", "Liberation Mono", "Noto Sans Mono", "Monospace"}) {
      QFont f(family, size);
      f.setStyleHint(QFont::Monospace);
      f.setFixedPitch(true);
      const QFontMetrics fm(f);
      const QRect u = fm.boundingRect(QLatin1Char('_'));
      if (u.height() > 0 && u.bottom() < fm.descent() &&
          fm.underlinePos() + fm.lineWidth() <= fm.descent())
        return f;
    }
  QFont f("Monospace", 12);
  f.setStyleHint(QFont::Monospace);
  return f;
}

InpEditor::InpEditor(Session* session, QWidget* parent)
    : QWidget(parent),
      m_session(session),
      m_edit(new CodeEditor),
      m_log(new QPlainTextEdit),
      m_datasets(new QComboBox) {
  auto* v = new QVBoxLayout(this);
  auto* bar = new QHBoxLayout;
  auto* saveButton = new QPushButton(tr("Save"));
  auto* runHere = new QPushButton(tr("Process Dataset at Cursor"));
  auto* runBatch = new QPushButton(tr("Process Batch Set"));
  bar->addWidget(saveButton);
  bar->addWidget(new QLabel(tr("Go to dataset:")));
  bar->addWidget(m_datasets, 1);
  bar->addWidget(runHere);
  bar->addWidget(runBatch);
  v->addLayout(bar);
  auto* split = new QSplitter(Qt::Vertical);
  split->addWidget(m_edit);
  m_log->setReadOnly(true);
  m_log->setObjectName("runLog");
  m_log->setMaximumBlockCount(5000);
  split->addWidget(m_log);
  split->setStretchFactor(0, 4);
  split->setStretchFactor(1, 1);
  v->addWidget(split, 1);
  connect(saveButton, &QPushButton::clicked, this, [this] { save(); });
  connect(runHere, &QPushButton::clicked, this, [this] { processDatasetAtCursor(); });
  connect(runBatch, &QPushButton::clicked, this, [this] { processBatch(); });
  connect(m_datasets, &QComboBox::activated, this,
          [this](int i) { m_edit->gotoLine(m_datasets->itemData(i).toInt()); });
  connect(m_session, &Session::logText, m_log, &QPlainTextEdit::appendPlainText);
  connect(m_edit->document(), &QTextDocument::modificationChanged, this,
          &InpEditor::modificationChanged);
}

bool InpEditor::isModified() const { return m_edit->document()->isModified(); }

bool InpEditor::maybeClose() {
  if (!isModified()) return true;
  Prompter* p = m_session->prompter();
  if (!p) return false;  // nobody to ask: keep the edits
  const int c = p->choose(tr("Input File Editor"),
                          tr("%1 has unsaved changes. Save them, discard them, or cancel?")
                              .arg(QFileInfo(m_path).fileName()),
                          {tr("Save"), tr("Discard"), tr("Cancel")}, 0);
  if (c == 0) return save();
  if (c == 1) {
    m_edit->document()->setModified(false);
    return true;
  }
  return false;
}

bool InpEditor::confirmSaveBeforeRun(const QString& what) {
  if (!isModified()) return true;
  Prompter* p = m_session->prompter();
  return p && p->askYesNo(what, tr("%1 has unsaved changes; the run reads the file on disk.\n"
                                   "Save the changes to %1 and run?")
                                    .arg(QFileInfo(m_path).fileName()));
}

bool InpEditor::openFile(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) {
    if (m_session->prompter())
      m_session->prompter()->showMessage(MessageKind::Error, tr("Input File Editor"),
                                         tr("cannot open '%1': %2").arg(path, f.errorString()));
    return false;
  }
  m_path = path;
  m_edit->setPlainText(QString::fromUtf8(f.readAll()));
  m_edit->document()->setModified(false);
  m_datasets->clear();
  Diagnostics d;
  const InpFile parsed = parseInpText(m_edit->toPlainText().toStdString(), path.toStdString(), d);
  for (const Dataset& ds : parsed.datasets)
    m_datasets->addItem(
        QString("%1: %2").arg(QString::fromStdString(ds.keyword), QString::fromStdString(ds.title)),
        ds.where.line);
  return true;
}

bool InpEditor::save() {
  if (m_path.isEmpty()) return false;
  Diagnostics d;
  if (!writeFileAtomically(m_path.toStdString(), m_edit->toPlainText().toStdString(), d)) {
    if (m_session->prompter())
      m_session->prompter()->showMessage(MessageKind::Error, tr("Input File Editor"),
                                         QString::fromStdString(d.toString()));
    return false;
  }
  m_edit->document()->setModified(false);
  return true;
}

QString InpEditor::datasetAtCursor() const {
  Diagnostics d;
  const InpFile parsed = parseInpText(m_edit->toPlainText().toStdString(), m_path.toStdString(), d);
  const int line = m_edit->currentLine();
  QString title;
  for (const Dataset& ds : parsed.datasets) {
    const int last = ds.where.line + static_cast<int>(ds.rawLines.size()) - 1;
    if (line >= ds.where.line && line <= last) title = QString::fromStdString(ds.title);
  }
  return title;
}

bool InpEditor::saveAndReload() {
  if (m_edit->document()->isModified() && !save()) return false;
  if (QFileInfo(m_path).absoluteFilePath() != QFileInfo(m_session->inpPath()).absoluteFilePath())
    return m_session->selectFiles(m_path, m_session->qdrPath()) || true;
  m_session->reloadInp();
  return true;
}

bool InpEditor::processDatasetAtCursor() {
  const QString title = datasetAtCursor();
  if (title.isEmpty()) {
    if (m_session->prompter())
      m_session->prompter()->showMessage(MessageKind::Warning, tr("Process Dataset"),
                                         tr("The cursor is not inside a dataset"));
    return false;
  }
  if (!confirmSaveBeforeRun(tr("Process Dataset")) || !saveAndReload()) return false;
  return m_session->runDataset({}, title);
}

bool InpEditor::processBatch() {
  if (!confirmSaveBeforeRun(tr("Process Batch Set")) || !saveAndReload()) return false;
  const QStringList batches = m_session->datasetTitles("BATCH MODE INSTRUCTIONS");
  if (batches.isEmpty()) {
    if (m_session->prompter())
      m_session->prompter()->showMessage(
          MessageKind::Warning, tr("Process Batch Set"),
          tr("The input file has no BATCH MODE INSTRUCTIONS dataset"));
    return false;
  }
  return m_session->runDataset("BATCH MODE INSTRUCTIONS", batches.front());
}

// ---- QdrViewer ----

namespace {
void fillMatrix(QTableWidget* t, const Eigen::MatrixXd& m,
                const std::function<QString(double)>& number,
                const std::vector<Signal>* rows = nullptr,
                const std::vector<Signal>* cols = nullptr) {
  t->clear();
  t->setRowCount(static_cast<int>(m.rows()));
  t->setColumnCount(static_cast<int>(m.cols()));
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) {
      auto* item = new QTableWidgetItem(number(m(i, j)));
      item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      t->setItem(i, j, item);
    }
  if (rows && static_cast<int>(rows->size()) == m.rows())
    for (int i = 0; i < m.rows(); ++i)
      t->setVerticalHeaderItem(i, new QTableWidgetItem(QString::fromStdString((*rows)[i].name)));
  if (cols && static_cast<int>(cols->size()) == m.cols())
    for (int j = 0; j < m.cols(); ++j)
      t->setHorizontalHeaderItem(j, new QTableWidgetItem(QString::fromStdString((*cols)[j].name)));
}
// Every column as wide as its widest cell or its header (which is never clipped).
void fitColumns(QTableWidget* t) {
  t->resizeColumnsToContents();
  QHeaderView* h = t->horizontalHeader();
  for (int j = 0; j < t->columnCount(); ++j) {
    const int need = h->sectionSizeHint(j);
    if (t->columnWidth(j) < need) t->setColumnWidth(j, need);
  }
}
const char* kTabNames[7] = {"A", "B", "C", "D", "Matrix", "Definitions", "Eigenvalues"};
}  // namespace

QdrViewer::QdrViewer(Session* session, QWidget* parent)
    : QWidget(parent),
      m_session(session),
      m_entries(new QListWidget),
      m_tabs(new QTabWidget),
      m_summary(new QLabel) {
  auto* h = new QHBoxLayout(this);
  auto* split = new QSplitter;
  m_entries->setObjectName("qdrEntries");
  split->addWidget(m_entries);
  auto* right = new QWidget;
  auto* v = new QVBoxLayout(right);
  m_summary->setWordWrap(true);
  v->addWidget(m_summary);
  m_precisionBox = new QCheckBox(tr("Full precision"));
  m_precisionBox->setObjectName("fullPrecision");
  m_precisionBox->setToolTip(
      tr("Show every number as the shortest text that reads back as the stored value "
         "(otherwise 6 significant digits)"));
  v->addWidget(m_precisionBox);
  connect(m_precisionBox, &QCheckBox::toggled, this, &QdrViewer::setFullPrecision);
  for (int i = 0; i < 7; ++i) {
    m_tables[i] = new QTableWidget;
    m_tables[i]->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_tabs->addTab(m_tables[i], tr(kTabNames[i]));
  }
  v->addWidget(m_tabs, 1);
  split->addWidget(right);
  split->setStretchFactor(1, 3);
  h->addWidget(split);
  connect(m_entries, &QListWidget::currentRowChanged, this, &QdrViewer::showRow);
  connect(m_session, &Session::qdrChanged, this, &QdrViewer::refresh);
  refresh();
}

QString QdrViewer::number(double v) const {
  return m_fullPrecision ? QString::number(v, 'g', QLocale::FloatingPointShortest)
                         : QString::number(v, 'g', 6);
}

void QdrViewer::setFullPrecision(bool on) {
  if (on == m_fullPrecision) return;
  m_fullPrecision = on;
  {
    QSignalBlocker b(m_precisionBox);
    m_precisionBox->setChecked(on);
  }
  const int tab = m_tabs->currentIndex();
  showRow(m_entries->currentRow());
  m_tabs->setCurrentIndex(tab);
}

QTableWidget* QdrViewer::table(const QString& which) const {
  for (int i = 0; i < 7; ++i)
    if (which == kTabNames[i]) return m_tables[i];
  return nullptr;
}

void QdrViewer::refresh() {
  const QString current = m_entries->currentItem() ? m_entries->currentItem()->text() : QString();
  m_entries->clear();
  for (const QdrFile::Entry& e : m_session->qdr().entries()) {
    if (auto* s = std::get_if<StateSpace>(&e))
      m_entries->addItem("System: " + QString::fromStdString(s->title));
    else
      m_entries->addItem("Matrix: " + QString::fromStdString(std::get<NamedMatrix>(e).name));
  }
  for (int i = 0; i < m_entries->count(); ++i)
    if (m_entries->item(i)->text() == current) m_entries->setCurrentRow(i);
  if (!m_entries->currentItem() && m_entries->count()) m_entries->setCurrentRow(0);
}

bool QdrViewer::showEntry(const QString& name) {
  for (int i = 0; i < m_entries->count(); ++i) {
    const QString t = m_entries->item(i)->text();
    if (t == "System: " + name || t == "Matrix: " + name) {
      m_entries->setCurrentRow(i);
      return true;
    }
  }
  return false;
}

void QdrViewer::showRow(int row) {
  const auto& entries = m_session->qdr().entries();
  for (QTableWidget* t : m_tables) {
    t->clear();
    t->setRowCount(0);
    t->setColumnCount(0);
  }
  if (row < 0 || row >= static_cast<int>(entries.size())) {
    m_summary->clear();
    return;
  }
  const QdrFile::Entry& e = entries[static_cast<size_t>(row)];
  if (auto* s = std::get_if<StateSpace>(&e)) {
    m_summary->setText(tr("<b>%1</b><br>%2, %3, %4")
                           .arg(QString::fromStdString(s->title).toHtmlEscaped(),
                                QString::fromStdString(countOf(s->ninputs(), "input")),
                                QString::fromStdString(countOf(s->noutputs(), "output")),
                                QString::fromStdString(countOf(s->nstates(), "state"))));
    const auto num = [this](double x) { return number(x); };
    fillMatrix(m_tables[0], s->A, num, &s->states, &s->states);
    fillMatrix(m_tables[1], s->B, num, &s->states, &s->inputs);
    fillMatrix(m_tables[2], s->C, num, &s->outputs, &s->states);
    fillMatrix(m_tables[3], s->D, num, &s->outputs, &s->inputs);
    QTableWidget* defs = m_tables[5];
    const int n = static_cast<int>(s->states.size() + s->inputs.size() + s->outputs.size());
    defs->setColumnCount(4);
    defs->setHorizontalHeaderLabels({tr("Kind"), tr("#"), tr("Name"), tr("Unit")});
    defs->setRowCount(n);
    int r = 0;
    for (auto [kind, list] :
         {std::pair{"State", &s->states}, {"Input", &s->inputs}, {"Output", &s->outputs}}) {
      for (size_t i = 0; i < list->size(); ++i, ++r) {
        defs->setItem(r, 0, new QTableWidgetItem(tr(kind)));
        defs->setItem(r, 1, new QTableWidgetItem(QString::number(i + 1)));
        defs->setItem(r, 2, new QTableWidgetItem(QString::fromStdString((*list)[i].name)));
        defs->setItem(r, 3, new QTableWidgetItem(QString::fromStdString((*list)[i].unit)));
      }
    }
    defs->horizontalHeader()->setStretchLastSection(true);
    QTableWidget* eig = m_tables[6];
    eig->setColumnCount(4);
    eig->setHorizontalHeaderLabels(
        {tr("Real"), tr("Imaginary"), tr("Frequency (rad/s)"), tr("Damping")});
    if (s->nstates() > 0) {
      try {
        const std::vector<PoleRow> poles = poleTable(FrequencyEvaluator(*s).poles());
        eig->setRowCount(static_cast<int>(poles.size()));
        for (int i = 0; i < static_cast<int>(poles.size()); ++i) {
          const PoleRow& p = poles[static_cast<size_t>(i)];
          const QString cells[4] = {number(p.pole.real()), number(p.pole.imag()), number(p.wn),
                                    std::isnan(p.zeta) ? QString("-") : number(p.zeta)};
          for (int c = 0; c < 4; ++c) {
            auto* item = new QTableWidgetItem(cells[c]);
            item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
            eig->setItem(i, c, item);
          }
        }
      } catch (const std::exception& ex) {
        m_summary->setText(m_summary->text() + "<br>" +
                           QString::fromStdString(ex.what()).toHtmlEscaped());
      }
    }
    m_tabs->setCurrentIndex(0);
  } else {
    const NamedMatrix& m = std::get<NamedMatrix>(e);
    m_summary->setText(tr("<b>%1</b> (%2 x %3)<br>%4")
                           .arg(QString::fromStdString(m.name).toHtmlEscaped())
                           .arg(m.value.rows())
                           .arg(m.value.cols())
                           .arg(QString::fromStdString(m.description).toHtmlEscaped()));
    fillMatrix(m_tables[4], m.value, [this](double x) { return number(x); });
    if (static_cast<int>(m.rowNames.size()) == m.value.rows())
      for (int i = 0; i < m.value.rows(); ++i)
        m_tables[4]->setVerticalHeaderItem(
            i, new QTableWidgetItem(QString::fromStdString(m.rowNames[i])));
    if (static_cast<int>(m.colNames.size()) == m.value.cols())
      for (int j = 0; j < m.value.cols(); ++j)
        m_tables[4]->setHorizontalHeaderItem(
            j, new QTableWidgetItem(QString::fromStdString(m.colNames[j])));
    m_tabs->setCurrentIndex(4);
  }
  for (QTableWidget* t : m_tables) fitColumns(t);
}

}  // namespace maxq::gui
