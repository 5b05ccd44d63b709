#include "dialogs.hpp"

#include <QCheckBox>
#include <algorithm>
#include <QDialogButtonBox>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QRadioButton>
#include <QRegularExpression>
#include <QVBoxLayout>

#include "common/option_check.hpp"
#include "project/batch.hpp"
#include "prompter.hpp"
#include "session.hpp"

namespace maxq::gui {

namespace {
bool selectIn(QListWidget* list, const QString& name) {
  for (int i = 0; i < list->count(); ++i)
    if (list->item(i)->text().compare(name, Qt::CaseInsensitive) == 0) {
      list->setCurrentRow(i);
      return true;
    }
  return false;
}
QString currentText(QListWidget* list) {
  return list->currentItem() ? list->currentItem()->text() : QString();
}
bool validName(const std::string& s) {
  return QRegularExpression("^[A-Za-z][A-Za-z0-9_]{0,62}$")
      .match(QString::fromStdString(s))
      .hasMatch();
}
}  // namespace

// ---- Select Input and System Filenames ----

FileSelectDialog::FileSelectDialog(const QString& projectDir, Prompter* prompter, QWidget* parent)
    : QDialog(parent),
      m_dir(projectDir),
      m_prompter(prompter),
      m_inp(new QListWidget),
      m_qdr(new QListWidget),
      m_modal(new QLineEdit) {
  setWindowTitle(tr("Select Input and System Filenames"));
  setObjectName("fileSelectDialog");
  auto* grid = new QGridLayout(this);
  grid->addWidget(new QLabel(tr("Select a File Name containing the Input Data Set (x.Inp)")), 0, 0);
  grid->addWidget(new QLabel(tr("Select a File Name containing the State Systems (x.Qdr)")), 0, 1);
  m_inp->setObjectName("inpList");
  m_qdr->setObjectName("qdrList");
  grid->addWidget(m_inp, 1, 0);
  grid->addWidget(m_qdr, 1, 1);
  auto* modalRow = new QHBoxLayout;
  modalRow->addWidget(new QLabel(tr("Modal Data File (x.Mod or CSV), for 'Modal Data File : *'")));
  m_modal->setObjectName("modalEdit");
  m_modal->setPlaceholderText(tr("none"));
  modalRow->addWidget(m_modal, 1);
  auto* browse = new QPushButton(tr("Browse..."));
  browse->setObjectName("modalBrowse");
  modalRow->addWidget(browse);
  grid->addLayout(modalRow, 2, 0, 1, 2);
  connect(browse, &QPushButton::clicked, this, [this] { browseModalFile(); });
  auto* buttons = new QHBoxLayout;
  auto* create = new QPushButton(tr("Create New Input Set"));
  auto* exitButton = new QPushButton(tr("Exit"));
  auto* process = new QPushButton(tr("Process Files"));
  process->setDefault(true);
  buttons->addWidget(create);
  buttons->addStretch(1);
  buttons->addWidget(exitButton);
  buttons->addWidget(process);
  grid->addLayout(buttons, 3, 0, 1, 2);
  connect(create, &QPushButton::clicked, this, [this] { createNewInputSet(); });
  // Choosing an input file chooses its systems file (same stem: what its batch writes), so the
  // nominal vehicle is not built into the engine-out systems file by mistake.
  connect(m_inp, &QListWidget::currentTextChanged, this, [this](const QString& inp) {
    if (!inp.isEmpty()) selectIn(m_qdr, pairedQdrName(m_dir, inp));
  });
  connect(exitButton, &QPushButton::clicked, this, &QDialog::reject);
  connect(process, &QPushButton::clicked, this, [this] {
    if (!inpName().isEmpty() && !qdrName().isEmpty())
      accept();
    else if (m_prompter)
      m_prompter->showMessage(MessageKind::Warning, windowTitle(),
                              tr("Select an input file and a systems file"));
  });
  resize(640, 360);
}

void FileSelectDialog::setFiles(const QStringList& inps, const QStringList& qdrs,
                                const QString& currentInp, const QString& currentQdr) {
  m_inp->blockSignals(true);
  m_inp->clear();
  m_qdr->clear();
  m_inp->addItems(inps);
  // A systems file that does not exist yet (created on the first save) is offered too: the
  // current one and one per input file without its own (Vehicle.Inp -> Vehicle.Qdr). One sorted
  // list, so its order does not depend on which file is current.
  QStringList all = qdrs;
  QStringList extra;
  if (!currentQdr.isEmpty()) extra << currentQdr;
  for (const QString& i : inps) extra << pairedQdrName(m_dir, i);
  for (const QString& q : extra)
    if (!all.contains(q, Qt::CaseInsensitive)) all << q;
  std::sort(all.begin(), all.end(), [](const QString& a, const QString& b) {
    return a.compare(b, Qt::CaseInsensitive) < 0;
  });
  m_qdr->addItems(all);
  if (!selectIn(m_inp, currentInp) && m_inp->count()) m_inp->setCurrentRow(0);
  if (!selectIn(m_qdr, currentQdr) && m_qdr->count()) m_qdr->setCurrentRow(0);
  m_inp->blockSignals(false);
}

QString FileSelectDialog::inpName() const { return currentText(m_inp); }
QString FileSelectDialog::qdrName() const { return currentText(m_qdr); }
bool FileSelectDialog::selectInp(const QString& name) { return selectIn(m_inp, name); }
bool FileSelectDialog::selectQdr(const QString& name) { return selectIn(m_qdr, name); }

QString FileSelectDialog::modalName() const { return m_modal->text().trimmed(); }
void FileSelectDialog::setModalName(const QString& name) { m_modal->setText(name); }

bool FileSelectDialog::browseModalFile() {
  if (!m_prompter) return false;
  auto f = m_prompter->pickFile(tr("Modal Data File"), FileMode::Open, m_dir,
                                tr("Modal data (*.Mod *.mod *.csv *.CSV);;All files (*)"));
  if (!f || f->trimmed().isEmpty()) return false;
  const QString abs = QFileInfo(QDir(m_dir), *f).absoluteFilePath();
  const QString rel = QDir(m_dir).relativeFilePath(abs);
  m_modal->setText(rel.startsWith("..") || QFileInfo(rel).isAbsolute() ? abs : rel);
  return true;
}

bool FileSelectDialog::createNewInputSet() {
  if (!m_prompter) return false;
  auto name = m_prompter->getText(tr("Create New Input Set"),
                                  tr("Name of the new input file (.Inp):"), "NewFile.Inp");
  if (!name || name->trimmed().isEmpty()) return false;
  QString n = name->trimmed();
  if (!n.endsWith(".inp", Qt::CaseInsensitive)) n += ".Inp";
  const QString path = QDir(m_dir).filePath(n);
  if (QFile::exists(path)) {
    m_prompter->showMessage(MessageKind::Error, tr("Create New Input Set"),
                            tr("'%1' already exists").arg(n));
    return false;
  }
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly)) {
    m_prompter->showMessage(MessageKind::Error, tr("Create New Input Set"),
                            tr("cannot create '%1': %2").arg(path, f.errorString()));
    return false;
  }
  f.close();
  m_inp->addItem(n);
  selectIn(m_inp, n);
  const QString qdr = pairedQdrName(m_dir, n);
  if (!selectIn(m_qdr, qdr)) {
    m_qdr->addItem(qdr);
    selectIn(m_qdr, qdr);
  }
  return true;
}

// ---- Select a Set of Data from Input File ----

DatasetSelectDialog::DatasetSelectDialog(const QString& kindLabel, const QString& inpName,
                                         const QStringList& titles, QWidget* parent)
    : QDialog(parent), m_list(new QListWidget) {
  setWindowTitle(tr("Select a Set of Data from Input File"));
  setObjectName("datasetSelectDialog");
  auto* grid = new QGridLayout(this);
  grid->addWidget(new QLabel(tr("Select a Set of Input Data for \"%1\" from an Input File: %2")
                                 .arg(kindLabel, inpName)),
                  0, 0, 1, 2);
  m_list->setObjectName("datasetList");
  m_list->addItems(titles);
  if (m_list->count()) m_list->setCurrentRow(0);
  grid->addWidget(m_list, 1, 0, 3, 1);
  auto* run = new QPushButton(tr("Run Input Set"));
  auto* exitButton = new QPushButton(tr("Exit"));
  auto* create = new QPushButton(tr("Create New"));
  run->setDefault(true);
  grid->addWidget(run, 1, 1);
  grid->addWidget(exitButton, 2, 1);
  grid->addWidget(create, 3, 1, Qt::AlignBottom);
  connect(run, &QPushButton::clicked, this, [this] {
    if (!title().isEmpty()) done(Run);
  });
  connect(m_list, &QListWidget::itemDoubleClicked, this, [this] { done(Run); });
  connect(exitButton, &QPushButton::clicked, this, [this] { done(Exit); });
  connect(create, &QPushButton::clicked, this, [this] { done(CreateNew); });
  resize(620, 300);
}

QString DatasetSelectDialog::title() const { return currentText(m_list); }
bool DatasetSelectDialog::selectTitle(const QString& t) { return selectIn(m_list, t); }

// ---- Acceleration Control (mixing logic) ----

std::vector<std::string> MixingDialogOptions::directions() const {
  std::vector<std::string> d;
  if (pdot) d.push_back("Roll");
  if (qdot) d.push_back("Pitch");
  if (rdot) d.push_back("Yaw");
  if (ax) d.push_back("X");
  if (ay) d.push_back("Y");
  if (az) d.push_back("Z");
  return d;
}

void MixingDialogOptions::validate() const {
  MAXQ_CHECK_OPTION(validName(matrixName), MixingDialogOptions, matrixName,
                    "must be a name of letters, digits and '_', starting with a letter, at most 63 "
                    "characters");
  if (directions().empty())
    throwOptionError("MixingDialogOptions", "directions", "none",
                     "select at least one acceleration direction");
}

MixingLogicDialog::MixingLogicDialog(QWidget* parent)
    : QDialog(parent), m_name(new QLineEdit), m_error(new QLabel) {
  setWindowTitle(tr("Acceleration Control"));
  setObjectName("mixingLogicDialog");
  auto* v = new QVBoxLayout(this);
  auto* nameRow = new QHBoxLayout;
  nameRow->addWidget(new QLabel(tr("Enter a Matrix Name for the new Mixing Logic")));
  m_name->setObjectName("matrixName");
  nameRow->addWidget(m_name);
  v->addLayout(nameRow);
  auto* help = new QLabel(
      tr("Select the directions along which the mixing logic will steer the vehicle. "
         "Typically it is 3 rotations (roll, pitch, yaw). You may add a few translations "
         "along X, Y, and Z axes assuming of course there are enough effectors along "
         "these directions"));
  help->setWordWrap(true);
  v->addWidget(help);
  const char* labels[6] = {
      "P-dot  Roll Accel Demand About X Axis", "Q-dot  Pitch Accel Demand About Y Axis",
      "R-dot  Yaw Accel Demand About Z Axis",  "Ax  Forward Accel Demand Along X Axis",
      "Ay  Side Accel Demand Along Y Axis",    "Az  Normal Accel Demand Along Z Axis"};
  const char* names[6] = {"pdot", "qdot", "rdot", "ax", "ay", "az"};
  for (int i = 0; i < 6; ++i) {
    m_box[i] = new QCheckBox(tr(labels[i]));
    m_box[i]->setObjectName(names[i]);
    v->addWidget(m_box[i]);
    connect(m_box[i], &QCheckBox::toggled, this, &MixingLogicDialog::updateOk);
  }
  m_error->setStyleSheet("color: #b00000");
  m_error->setWordWrap(true);
  v->addWidget(m_error);
  auto* bb = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  m_ok = bb->button(QDialogButtonBox::Ok);
  v->addWidget(bb);
  connect(bb, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(bb, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(m_name, &QLineEdit::textChanged, this, &MixingLogicDialog::updateOk);
  setOptions(MixingDialogOptions{});
}

void MixingLogicDialog::setOptions(const MixingDialogOptions& o) {
  m_name->setText(QString::fromStdString(o.matrixName));
  const bool v[6] = {o.pdot, o.qdot, o.rdot, o.ax, o.ay, o.az};
  for (int i = 0; i < 6; ++i) m_box[i]->setChecked(v[i]);
  updateOk();
}

MixingDialogOptions MixingLogicDialog::options() const {
  MixingDialogOptions o;
  o.matrixName = m_name->text().trimmed().toStdString();
  o.pdot = m_box[0]->isChecked();
  o.qdot = m_box[1]->isChecked();
  o.rdot = m_box[2]->isChecked();
  o.ax = m_box[3]->isChecked();
  o.ay = m_box[4]->isChecked();
  o.az = m_box[5]->isChecked();
  return o;
}

void MixingLogicDialog::updateOk() {
  const std::string err = validationProblem(options());
  m_error->setText(QString::fromStdString(err));
  m_ok->setEnabled(err.empty());
}

// ---- Export Systems to Matlab ----

void ExportMatlabOptions::validate() const {
  MAXQ_CHECK_OPTION(!name.empty(), ExportMatlabOptions, name,
                    "must name a matrix or a system of the systems file");
  MAXQ_CHECK_OPTION(validName(fileName), ExportMatlabOptions, fileName,
                    "must be a Matlab name (letters, digits, '_', starting with a letter, at most "
                    "63 characters)");
}

ExportMatlabDialog::ExportMatlabDialog(const QString& qdrName, const QStringList& systems,
                                       const QStringList& matrices, QWidget* parent)
    : QDialog(parent), m_systems(systems), m_matrices(matrices) {
  setWindowTitle(tr("Export Systems to Matlab"));
  setObjectName("exportMatlabDialog");
  auto* v = new QVBoxLayout(this);
  auto* what =
      new QGroupBox(tr("Select a Matrix or System to Read from Systems File: %1").arg(qdrName));
  auto* wl = new QHBoxLayout(what);
  m_matrix = new QRadioButton(tr("Single Matrix"));
  m_system = new QRadioButton(tr("System [A,B,C,D]"));
  m_matrix->setObjectName("itemMatrix");
  m_system->setObjectName("itemSystem");
  wl->addWidget(m_matrix);
  wl->addWidget(m_system);
  v->addWidget(what);
  auto* fmt =
      new QGroupBox(tr("Save the System Data as Separate Matrix Files \"A.Mat, B.Mat, C.Mat\" "
                       "or as a Single Function File: \"abcd.m\""));
  auto* fl = new QHBoxLayout(fmt);
  m_matFiles = new QRadioButton(tr("Matrix Files (*.Mat)"));
  m_mfile = new QRadioButton(tr("Function (m-file)"));
  m_matFiles->setObjectName("formatMatrixFiles");
  m_mfile->setObjectName("formatMFile");
  fl->addWidget(m_matFiles);
  fl->addWidget(m_mfile);
  v->addWidget(fmt);
  v->addWidget(new QLabel(tr("Choose a System Title or Matrix Name:")));
  m_items = new QListWidget;
  m_items->setObjectName("itemList");
  v->addWidget(m_items);
  auto* fileRow = new QHBoxLayout;
  fileRow->addWidget(new QLabel(tr("Enter a file name (ex. vehicle):")));
  m_file = new QLineEdit;
  m_file->setObjectName("fileName");
  fileRow->addWidget(m_file);
  v->addLayout(fileRow);
  m_error = new QLabel;
  m_error->setStyleSheet("color: #b00000");
  v->addWidget(m_error);
  auto* bb = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  bb->button(QDialogButtonBox::Cancel)->setText(tr("Exit"));
  v->addWidget(bb);
  connect(bb, &QDialogButtonBox::accepted, this, [this] {
    const std::string err = validationProblem(options());
    m_error->setText(QString::fromStdString(err));
    if (err.empty()) accept();
  });
  connect(bb, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(m_matrix, &QRadioButton::toggled, this, &ExportMatlabDialog::refill);
  connect(m_items, &QListWidget::currentTextChanged, this, [this](const QString& t) {
    if (m_file->text().isEmpty() || !m_file->isModified()) {
      // Unique among the items' defaults (two titles may sanitize alike): assigned in list order.
      QStringList names;
      QString mine;
      for (const QString& item : m_matrix->isChecked() ? m_matrices : m_systems) {
        names << defaultFileName(item, names);
        if (item == t) mine = names.back();
      }
      m_file->setText(mine);
    }
  });
  setOptions(ExportMatlabOptions{});
  resize(620, 460);
}

QString ExportMatlabDialog::defaultFileName(const QString& title, const QStringList& taken) {
  QString stem = title;
  stem.replace(QRegularExpression("[^A-Za-z0-9_]+"), "_");
  while (stem.endsWith('_')) stem.chop(1);
  while (stem.startsWith('_')) stem.remove(0, 1);
  if (stem.isEmpty() || !stem[0].isLetter()) stem.prepend("m");
  if (stem.size() > 63) stem = stem.left(40) + "_" + stem.right(22);
  QString name = stem;
  for (int k = 2; taken.contains(name, Qt::CaseInsensitive); ++k) {
    const QString suffix = QString("_%1").arg(k);
    name = stem.left(63 - suffix.size()) + suffix;
  }
  return name;
}

void ExportMatlabDialog::refill() {
  m_items->clear();
  m_items->addItems(m_matrix->isChecked() ? m_matrices : m_systems);
  if (m_items->count()) m_items->setCurrentRow(0);
}

void ExportMatlabDialog::setOptions(const ExportMatlabOptions& o) {
  (o.item == ExportMatlabOptions::Item::Matrix ? m_matrix : m_system)->setChecked(true);
  (o.format == ExportMatlabOptions::Format::MatrixFiles ? m_matFiles : m_mfile)->setChecked(true);
  refill();
  if (!o.name.empty()) selectIn(m_items, QString::fromStdString(o.name));
  if (!o.fileName.empty()) m_file->setText(QString::fromStdString(o.fileName));
}

ExportMatlabOptions ExportMatlabDialog::options() const {
  ExportMatlabOptions o;
  o.item =
      m_matrix->isChecked() ? ExportMatlabOptions::Item::Matrix : ExportMatlabOptions::Item::System;
  o.format = m_matFiles->isChecked() ? ExportMatlabOptions::Format::MatrixFiles
                                     : ExportMatlabOptions::Format::FunctionMFile;
  o.name = currentText(m_items).toStdString();
  o.fileName = m_file->text().trimmed().toStdString();
  return o;
}

}  // namespace maxq::gui
