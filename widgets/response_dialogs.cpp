#include "response_dialogs.hpp"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QLocale>
#include <QPushButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "common/option_check.hpp"

namespace maxq::gui {

namespace {
QString shortest(double v) { return QString::number(v, 'g', QLocale::FloatingPointShortest); }
constexpr int kNameRole = Qt::UserRole + 1;
}  // namespace

void SigmaOptions::validate() const {
  MAXQ_CHECK_OPTION(!system.empty(), SigmaOptions, system,
                    "must name a system of the systems file");
  MAXQ_CHECK_OPTION(!inputs.empty(), SigmaOptions, inputs, "must hold at least one input");
  MAXQ_CHECK_OPTION(!outputs.empty(), SigmaOptions, outputs, "must hold at least one output");
  grid.validate();
}

void StepResponseOptions::validate() const {
  MAXQ_CHECK_OPTION(!system.empty(), StepResponseOptions, system,
                    "must name a system of the systems file");
  StepResponseSpec::validate();
}

// ---- shared part ----

ResponseDialogBase::ResponseDialogBase(const QString& title, const QString& objectName,
                                       std::vector<SystemSignals> systems, QWidget* parent)
    : QDialog(parent),
      m_systems(std::move(systems)),
      m_system(new QComboBox),
      m_inputs(new QListWidget),
      m_outputs(new QListWidget),
      m_form(new QFormLayout),
      m_error(new QLabel) {
  setWindowTitle(title);
  setObjectName(objectName);
  auto* v = new QVBoxLayout(this);
  auto* top = new QFormLayout;
  m_system->setObjectName("systemBox");
  for (const SystemSignals& s : m_systems) m_system->addItem(s.title);
  top->addRow(tr("State-space system of the systems file:"), m_system);
  v->addLayout(top);
  auto* lists = new QGridLayout;
  lists->addWidget(new QLabel(tr("Inputs")), 0, 0);
  lists->addWidget(new QLabel(tr("Outputs")), 0, 1);
  m_inputs->setObjectName("inputList");
  m_outputs->setObjectName("outputList");
  for (QListWidget* l : {m_inputs, m_outputs})
    l->setSelectionMode(QAbstractItemView::MultiSelection);
  lists->addWidget(m_inputs, 1, 0);
  lists->addWidget(m_outputs, 1, 1);
  v->addLayout(lists, 1);
  v->addLayout(m_form);
  m_error->setObjectName("errorLabel");
  m_error->setStyleSheet("color: #b00000");
  m_error->setWordWrap(true);
  v->addWidget(m_error);
  auto* bb = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  m_ok = bb->button(QDialogButtonBox::Ok);
  v->addWidget(bb);
  connect(bb, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(bb, &QDialogButtonBox::rejected, this, &QDialog::reject);
  resize(640, 480);
}

QLineEdit* ResponseDialogBase::addField(const QString& label, const QString& objectName) {
  auto* e = new QLineEdit;
  e->setObjectName(objectName);
  m_form->addRow(label, e);
  return e;
}

void ResponseDialogBase::finishLayout() {
  // Connected once the subclass is complete (updateOk is virtual).
  const bool firstOnly = objectName() == "stepResponseDialog";
  connect(m_system, &QComboBox::currentIndexChanged, this, [this, firstOnly] {
    refillLists(firstOnly);
    updateOk();
  });
  for (QListWidget* l : {m_inputs, m_outputs})
    connect(l, &QListWidget::itemSelectionChanged, this, [this] { updateOk(); });
  for (QLineEdit* e : findChildren<QLineEdit*>())
    connect(e, &QLineEdit::textChanged, this, [this] { updateOk(); });
  refillLists(firstOnly);
}

void ResponseDialogBase::refillLists(bool firstInputOnly) {
  const int i = m_system->currentIndex();
  QSignalBlocker bi(m_inputs), bo(m_outputs);
  m_inputs->clear();
  m_outputs->clear();
  if (i < 0 || i >= static_cast<int>(m_systems.size())) return;
  const SystemSignals& s = m_systems[static_cast<size_t>(i)];
  auto fill = [](QListWidget* l, const QStringList& names, const QStringList& labels) {
    for (int k = 0; k < names.size(); ++k) {
      auto* item = new QListWidgetItem(k < labels.size() ? labels[k] : names[k], l);
      item->setData(kNameRole, names[k]);
    }
  };
  fill(m_inputs, s.inputs, s.inputLabels);
  fill(m_outputs, s.outputs, s.outputLabels);
  for (int k = 0; k < m_inputs->count(); ++k)
    m_inputs->item(k)->setSelected(!firstInputOnly || k == 0);
  for (int k = 0; k < m_outputs->count(); ++k) m_outputs->item(k)->setSelected(true);
}

void ResponseDialogBase::selectChannels(const std::string& system,
                                        const std::vector<std::string>& inputs,
                                        const std::vector<std::string>& outputs,
                                        bool firstInputOnly) {
  const int i = m_system->findText(QString::fromStdString(system));
  if (i >= 0 && i != m_system->currentIndex())
    m_system->setCurrentIndex(i);  // refills the lists
  else
    refillLists(firstInputOnly);
  auto pick = [](QListWidget* l, const std::vector<std::string>& names) {
    if (names.empty()) return;
    QSignalBlocker b(l);
    for (int k = 0; k < l->count(); ++k) {
      const std::string n = l->item(k)->data(kNameRole).toString().toStdString();
      l->item(k)->setSelected(std::find(names.begin(), names.end(), n) != names.end());
    }
  };
  pick(m_inputs, inputs);
  pick(m_outputs, outputs);
}

std::string ResponseDialogBase::systemTitle() const {
  return m_system->currentText().toStdString();
}

std::vector<std::string> ResponseDialogBase::chosen(QListWidget* list) const {
  std::vector<std::string> out;  // in the system's order
  for (int k = 0; k < list->count(); ++k)
    if (list->item(k)->isSelected())
      out.push_back(list->item(k)->data(kNameRole).toString().toStdString());
  return out;
}

bool ResponseDialogBase::number(QLineEdit* e, const char* field, double& v, std::string& err) {
  bool ok = false;
  const QString t = e->text().trimmed();
  v = t.toDouble(&ok);
  if (!ok && err.empty())
    err = std::string(field) + " = '" + t.toStdString() + "': must be a number";
  return ok;
}

void ResponseDialogBase::setError(const std::string& err) {
  m_error->setText(QString::fromStdString(err));
  m_ok->setEnabled(err.empty());
}

QString ResponseDialogBase::errorText() const { return m_error->text(); }

// ---- Closed-Loop Singular Values ----

SigmaDialog::SigmaDialog(std::vector<SystemSignals> systems, QWidget* parent)
    : ResponseDialogBase(tr("Closed-Loop Singular Values"), "sigmaDialog", std::move(systems),
                         parent) {
  m_wmin = addField(tr("Lowest frequency wmin (rad/s):"), "wmin");
  m_wmax = addField(tr("Highest frequency wmax (rad/s):"), "wmax");
  m_points = addField(tr("Points (logarithmically spaced):"), "points");
  finishLayout();
  setOptions(SigmaOptions{});
}

void SigmaDialog::setOptions(const SigmaOptions& o) {
  selectChannels(o.system, o.inputs, o.outputs, false);
  m_wmin->setText(shortest(o.grid.wmin));
  m_wmax->setText(shortest(o.grid.wmax));
  m_points->setText(QString::number(o.grid.points));
  updateOk();
}

SigmaOptions SigmaDialog::options(std::string* errOut) const {
  SigmaOptions o;
  std::string err;
  o.system = systemTitle();
  o.inputs = chosen(inputList());
  o.outputs = chosen(outputList());
  number(m_wmin, "wmin", o.grid.wmin, err);
  number(m_wmax, "wmax", o.grid.wmax, err);
  bool ok = false;
  const QString p = m_points->text().trimmed();
  o.grid.points = p.toInt(&ok);
  if (!ok && err.empty()) err = "points = '" + p.toStdString() + "': must be a whole number";
  if (err.empty()) err = validationProblem(o);
  if (errOut) *errOut = err;
  return o;
}

void SigmaDialog::updateOk() {
  std::string err;
  options(&err);
  setError(err);
}

// ---- Closed-Loop Time Response ----

StepResponseDialog::StepResponseDialog(std::vector<SystemSignals> systems, QWidget* parent)
    : ResponseDialogBase(tr("Closed-Loop Time Response"), "stepResponseDialog", std::move(systems),
                         parent) {
  m_amp = addField(tr("Step amplitude (input units):"), "amplitude");
  m_tEnd = addField(tr("Final time tEnd (s):"), "tEnd");
  m_dt = addField(tr("Output step dt (s):"), "dt");
  finishLayout();
  setOptions(StepResponseOptions{});
}

void StepResponseDialog::setOptions(const StepResponseOptions& o) {
  selectChannels(o.system, o.inputs, o.outputs, true);
  m_amp->setText(shortest(o.amplitude));
  m_tEnd->setText(shortest(o.tEnd));
  m_dt->setText(shortest(o.dt));
  updateOk();
}

StepResponseOptions StepResponseDialog::options(std::string* errOut) const {
  StepResponseOptions o;
  std::string err;
  o.system = systemTitle();
  o.inputs = chosen(inputList());
  o.outputs = chosen(outputList());
  number(m_amp, "amplitude", o.amplitude, err);
  number(m_tEnd, "tEnd", o.tEnd, err);
  number(m_dt, "dt", o.dt, err);
  if (err.empty()) err = validationProblem(o);
  if (errOut) *errOut = err;
  return o;
}

void StepResponseDialog::updateOk() {
  std::string err;
  options(&err);
  setError(err);
}

}  // namespace maxq::gui
