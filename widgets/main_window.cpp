#include "main_window.hpp"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QFileInfo>
#include <QKeySequence>
#include <QLabel>
#include <QListWidget>
#include <QMenuBar>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QStatusBar>
#include <QTabWidget>
#include <filesystem>
#include <optional>
#include <sstream>
#include <thread>

#include "analysis_panes.hpp"
#include "dialogs.hpp"
#include "editors.hpp"
#include "first_start.hpp"
#include "io/matlab.hpp"
#include "plot_pane.hpp"
#include "plot_builders.hpp"
#include "project/flex_selection.hpp"
#include "project/sim_processor.hpp"
#include "project/trim_processor.hpp"
#include "prompter.hpp"
#include "session.hpp"
#include "trim_pane.hpp"
#include "sim/simulator.hpp"
#include "sweep_pane.hpp"
#include "tf_dialog.hpp"

namespace maxq::gui {

namespace {
constexpr int kFileRole = Qt::UserRole + 1;
constexpr int kLineRole = Qt::UserRole + 2;
const char* kVehicleKeyword = "FLIGHT VEHICLE INPUT DATA";
const char* kActuatorKeyword = "ACTUATOR MODEL";
const char* kMixingKeyword = "MIXING LOGIC MATRIX";
const char* kTfKeyword = "SYSTEM OF TRANSFER FUNCTIONS";
const char* kInterconnectKeyword = "INTERCONNECTION OF SYSTEMS";
const char* kBatchKeyword = "BATCH MODE INSTRUCTIONS";
}  // namespace

MainWindow::MainWindow(QWidget* parent, Prompter* prompter, bool restoreSettings)
    : QMainWindow(parent), m_useSettings(restoreSettings) {
  if (!prompter) {
    m_ownPrompter = std::make_unique<WidgetPrompter>(this);
    prompter = m_ownPrompter.get();
  }
  m_prompter = prompter;
  m_session = new Session(prompter, this);
  setObjectName("mainWindow");

  m_tabs = new QTabWidget(this);
  m_tabs->setTabsClosable(true);
  m_tabs->setDocumentMode(true);
  connect(m_tabs, &QTabWidget::tabCloseRequested, this, [this](int i) {
    QWidget* w = m_tabs->widget(i);
    m_tabs->removeTab(i);
    w->deleteLater();
  });
  auto* welcome = new QLabel(tr("<h2>MaxQ</h2><p>Launch-vehicle flight-control analysis.</p>"
                                "<p>Program Functions &gt; Flight Vehicle/Spacecraft Modeling Tools &gt; "
                                "Flight Vehicle State-Space to start, or File Management &gt; "
                                "Managing Input Files to edit and run the input datasets.</p>"));
  welcome->setAlignment(Qt::AlignCenter);
  welcome->setWordWrap(true);
  m_tabs->addTab(welcome, tr("Start"));
  setCentralWidget(m_tabs);

  auto* dock = new QDockWidget(tr("Diagnostics"), this);
  dock->setObjectName("diagnosticsDock");
  m_diagList = new QListWidget(dock);
  m_diagList->setObjectName("diagnostics");
  dock->setWidget(m_diagList);
  addDockWidget(Qt::BottomDockWidgetArea, dock);
  connect(m_diagList, &QListWidget::itemDoubleClicked, this,
          [this](QListWidgetItem* item) { openDiagnostic(m_diagList->row(item)); });

  m_progress = new QProgressBar(this);
  m_progress->setRange(0, 1000);
  m_progress->setMaximumWidth(240);
  m_progress->setVisible(false);
  auto* cancel = new QPushButton(tr("Cancel"), this);
  cancel->setVisible(false);
  statusBar()->addPermanentWidget(m_progress);
  statusBar()->addPermanentWidget(cancel);
  connect(cancel, &QPushButton::clicked, m_session, &Session::cancel);
  connect(m_session, &Session::busyChanged, this, [this, cancel](bool busy) {
    m_progress->setVisible(busy);
    cancel->setVisible(busy);
    m_progress->setValue(0);
  });
  connect(m_session, &Session::progress, this, [this](double f, const QString& what) {
    m_progress->setValue(static_cast<int>(f * 1000));
    statusBar()->showMessage(what);
  });
  connect(m_session, &Session::diagnosticsChanged, this, &MainWindow::refreshDiagnostics);
  connect(m_session, &Session::runFinished, this, [this](bool ok, const QString& name) {
    statusBar()->showMessage(ok ? tr("%1: done").arg(name) : tr("%1: failed (see Diagnostics)").arg(name), 8000);
  });
  connect(m_session, &Session::projectChanged, this, &MainWindow::updateTitle);
  connect(m_session, &Session::inpChanged, this, &MainWindow::updateTitle);

  buildMenus();
  resize(1200, 800);
  updateTitle();

  if (m_useSettings) {
    QSettings s;
    m_recent = s.value("recent/files").toStringList();
    updateRecentMenu();
    restoreGeometry(s.value("window/geometry").toByteArray());
    restoreState(s.value("window/state").toByteArray());
    QString dir = s.value("project/last").toString();
    // First start (or the last folder is gone): the user's copy of the bundled example.
    QString firstStartError;
    if (dir.isEmpty() || !QFileInfo(dir).isDir()) dir = firstStartProject(&firstStartError);
    if (!dir.isEmpty())
      openProject(dir);  // remembered as project/last
    else
      statusBar()->showMessage(tr("Could not copy the bundled example: %1").arg(firstStartError));
  }
}

MainWindow::~MainWindow() = default;

QAction* MainWindow::action(const QString& objectName) const { return findChild<QAction*>(objectName); }

int MainWindow::execDialog(QDialog* dialog) {
  if (m_dialogHook) return m_dialogHook(dialog);
  return dialog->exec();
}

void MainWindow::buildMenus() {
  auto act = [this](QMenu* menu, const QString& text, const char* name, auto slot,
                    const QKeySequence& key = {}) {
    QAction* a = menu->addAction(text);
    a->setObjectName(name);
    if (!key.isEmpty()) a->setShortcut(key);
    connect(a, &QAction::triggered, this, slot);
    return a;
  };

  QMenu* util = menuBar()->addMenu(tr("&Utilities"));
  act(util, tr("Select Project Folder..."), "actProject", [this] {
    if (auto d = m_prompter->pickFile(tr("Select Project Folder"), FileMode::Directory, m_session->projectDir()))
      openProject(*d);
  }, QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_O));
  m_recentMenu = util->addMenu(tr("Recent Files"));
  util->addSeparator();
  act(util, tr("Select Input and System Files..."), "actSelectFiles", [this] { selectFilesFlow(); },
      QKeySequence(Qt::CTRL | Qt::Key_O));
  util->addSeparator();
  act(util, tr("Exit"), "actExit", [this] { close(); }, QKeySequence::Quit);

  QMenu* files = menuBar()->addMenu(tr("&File Management"));
  QMenu* inpMenu = files->addMenu(tr("Managing Input Files (.Inp)"));
  act(inpMenu, tr("Edit / Process Batch Data Sets"), "actBatch", [this] {
    if (InpEditor* e = openInputEditor()) {
      const QStringList b = m_session->datasetTitles(kBatchKeyword);
      if (!b.isEmpty()) {
        if (const Dataset* d = m_session->dataset(kBatchKeyword, b.front())) e->editor()->gotoLine(d->where.line);
        if (m_prompter->askYesNo(tr("Batch"), tr("Execute the batch set '%1'?\nExisting systems in %2 are replaced.")
                                                  .arg(b.front(), QFileInfo(m_session->qdrPath()).fileName())))
          m_session->runDataset(kBatchKeyword, b.front(), true);
      }
    }
  }, QKeySequence(Qt::CTRL | Qt::Key_B));
  act(inpMenu, tr("Edit / Process Input Data Files"), "actEditInp", [this] { openInputEditor(); },
      QKeySequence(Qt::CTRL | Qt::Key_E));
  QMenu* qdrMenu = files->addMenu(tr("Managing System Files (.Qdr)"));
  act(qdrMenu, tr("View Systems File"), "actViewQdr", [this] { openQdrViewer(); });
  act(qdrMenu, tr("Export Systems to Matlab..."), "actExportMatlab", [this] { exportMatlabFlow(); },
      QKeySequence(Qt::CTRL | Qt::Key_M));

  QMenu* prog = menuBar()->addMenu(tr("&Program Functions"));
  QMenu* veh = prog->addMenu(tr("Flight Vehicle/Spacecraft Modeling Tools"));
  act(veh, tr("Flight Vehicle State-Space"), "actVehicle",
      [this] { runProgramFlow(kVehicleKeyword, "FLIGHT VEHICLE"); }, QKeySequence(Qt::CTRL | Qt::Key_1));
  act(veh, tr("Actuator State-Space"), "actActuator",
      [this] { runProgramFlow(kActuatorKeyword, "ACTUATOR"); }, QKeySequence(Qt::CTRL | Qt::Key_2));
  act(veh, tr("Create Mixing Logic/ TVC"), "actMixing", [this] { mixingLogicFlow(); },
      QKeySequence(Qt::CTRL | Qt::Key_3));
  act(veh, tr("Trim/ Static Performance Analysis"), "actTrim", [this] { trimFlow(); },
      QKeySequence(Qt::CTRL | Qt::Key_6));
  act(veh, tr("Flex Mode Selection"), "actFlexModes", [this] { flexModeSelectionFlow(); });
  act(veh, tr("Modal Data Viewer"), "actModalViewer", [this] { modalDataViewerFlow(); });
  QMenu* freq = prog->addMenu(tr("Frequency Control Analysis"));
  act(freq, tr("Open-Loop Stability, Loop at a Time (Nichols, Bode, Margins)"), "actFreqAnalysis",
      [this] { frequencyAnalysisFlow(); }, QKeySequence(Qt::CTRL | Qt::Key_F));
  act(freq, tr("Closed-Loop Time Response"), "actSimulation", [this] { simulationFlow(); },
      QKeySequence(Qt::CTRL | Qt::Key_T));
  act(freq, tr("Time Simulation (Simulation Data Sets)"), "actTimeSimulation", [this] { timeSimulationFlow(); },
      QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_T));
  act(freq, tr("Closed-Loop Singular Values (Sigma)"), "actSigma", [this] { sigmaFlow(); },
      QKeySequence(Qt::CTRL | Qt::Key_G));
  act(freq, tr("Sweeps: Every Engine Failure, Dispersions"), "actSweep", [this] { sweepFlow(); });
  QMenu* lin = prog->addMenu(tr("Creating and Modifying Linear Systems"));
  act(lin, tr("Combine State-Space Systems and Matrices"), "actCombine",
      [this] { runProgramFlow(kInterconnectKeyword, "INTERCONNECTION OF SYSTEMS"); },
      QKeySequence(Qt::CTRL | Qt::Key_4));
  act(lin, tr("Combine Transfer Functions to State System"), "actTf", [this] { transferFunctionsFlow(); },
      QKeySequence(Qt::CTRL | Qt::Key_5));

  QMenu* view = menuBar()->addMenu(tr("&View Quad"));
  act(view, tr("View Systems File (.Qdr)"), "actViewQuad", [this] { openQdrViewer(); },
      QKeySequence(Qt::CTRL | Qt::Key_Q));

  QMenu* help = menuBar()->addMenu(tr("&Help Files"));
  act(help, tr("About MaxQ"), "actAbout", [this] {
    QFile f(":/maxq/about.txt");
    QString text = f.open(QIODevice::ReadOnly) ? QString::fromUtf8(f.readAll()) : QString("MaxQ");
    m_prompter->showMessage(MessageKind::Info, tr("About MaxQ"), text);
  }, QKeySequence::HelpContents);
}

void MainWindow::updateTitle() {
  QString t = "MaxQ";
  if (!m_session->projectDir().isEmpty()) t += " - " + QFileInfo(m_session->projectDir()).fileName();
  if (!m_session->inpPath().isEmpty()) t += " - " + QFileInfo(m_session->inpPath()).fileName();
  setWindowTitle(t);
}

bool MainWindow::openProject(const QString& dir) {
  // A read-only folder (e.g. the installed example) is opened as the user's copy, or not at all.
  const QString target = QFileInfo(dir).isDir() ? writableProjectFolder(dir, m_prompter) : dir;
  if (target.isEmpty() || !m_session->openProject(target)) return false;
  if (m_useSettings) QSettings().setValue("project/last", m_session->projectDir());
  updateTitle();
  return true;
}

void MainWindow::addRecent(const QString& path) {
  if (path.isEmpty()) return;
  m_recent.removeAll(path);
  m_recent.prepend(path);
  while (m_recent.size() > 8) m_recent.removeLast();
  if (m_useSettings) QSettings().setValue("recent/files", m_recent);
  updateRecentMenu();
}

void MainWindow::updateRecentMenu() {
  if (!m_recentMenu) return;
  m_recentMenu->clear();
  for (const QString& p : m_recent) {
    QAction* a = m_recentMenu->addAction(p);
    connect(a, &QAction::triggered, this, [this, p] {
      const QFileInfo fi(p);
      if (fi.absolutePath() != m_session->projectDir()) m_session->openProject(fi.absolutePath());
      m_session->selectFiles(fi.fileName(), fi.completeBaseName() + ".Qdr");
      openInputEditor(p);
    });
  }
  m_recentMenu->setEnabled(!m_recent.isEmpty());
}

void MainWindow::saveSettings() {
  if (!m_useSettings) return;
  QSettings s;
  s.setValue("window/geometry", saveGeometry());
  s.setValue("window/state", saveState());
  s.setValue("project/last", m_session->projectDir());
  s.setValue("recent/files", m_recent);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  saveSettings();
  QMainWindow::closeEvent(event);
}

void MainWindow::refreshDiagnostics() {
  m_diagList->clear();
  for (const Diagnostic& d : m_session->diagnostics().all()) {
    auto* item = new QListWidgetItem(QString::fromStdString(d.format()), m_diagList);
    item->setData(kFileRole, QString::fromStdString(d.where.file));
    item->setData(kLineRole, d.where.line);
    item->setForeground(d.severity == Severity::Error     ? QColor("#b00000")
                        : d.severity == Severity::Warning ? QColor("#a06000")
                                                          : QColor("#404040"));
  }
}

void MainWindow::openDiagnostic(int row) {
  QListWidgetItem* item = m_diagList->item(row);
  if (!item) return;
  QString file = item->data(kFileRole).toString();
  const int line = item->data(kLineRole).toInt();
  if (file.isEmpty()) return;
  if (QFileInfo(file).isRelative()) file = QDir(m_session->projectDir()).filePath(file);
  if (file.endsWith(".qdr", Qt::CaseInsensitive)) {
    openQdrViewer();
    return;
  }
  openInputEditor(file, line);
}

// ---- flows ----

bool MainWindow::selectFilesFlow() {
  if (m_session->projectDir().isEmpty()) {
    auto d = m_prompter->pickFile(tr("Select Project Folder"), FileMode::Directory, {});
    if (!d || !openProject(*d)) return false;
  }
  FileSelectDialog dlg(m_session->projectDir(), m_prompter, this);
  dlg.setFiles(m_session->inpFiles(), m_session->qdrFiles(), QFileInfo(m_session->inpPath()).fileName(),
               QFileInfo(m_session->qdrPath()).fileName());
  dlg.setModalName(m_session->modalFile());
  if (execDialog(&dlg) != QDialog::Accepted) return false;
  m_session->setModalFile(dlg.modalName());
  const bool ok = m_session->selectFiles(dlg.inpName(), dlg.qdrName());
  addRecent(m_session->inpPath());
  if (!ok)
    m_prompter->showMessage(MessageKind::Warning, tr("Select Files"),
                            tr("The files were read with errors; see the Diagnostics pane."));
  return true;
}

bool MainWindow::runProgramFlow(const QString& keyword, const QString& kindLabel) {
  if (!selectFilesFlow()) return false;
  DatasetSelectDialog dlg(kindLabel, QFileInfo(m_session->inpPath()).fileName(), m_session->datasetTitles(keyword), this);
  const int r = execDialog(&dlg);
  if (r == DatasetSelectDialog::CreateNew) {
    openInputEditor(m_session->inpPath(), 1 << 30);
    return false;
  }
  if (r != DatasetSelectDialog::Run) return false;
  return m_session->runDataset(keyword, dlg.title());
}

bool MainWindow::flexModeSelectionFlow() {
  if (!selectFilesFlow()) return false;
  const QString title = tr("Flex Mode Selection");
  DatasetSelectDialog pick("FLIGHT VEHICLE", QFileInfo(m_session->inpPath()).fileName(),
                           m_session->datasetTitles(kVehicleKeyword), this);
  if (execDialog(&pick) != DatasetSelectDialog::Run) return false;
  Diagnostics diag;
  FlexRanking r;
  if (!rankModes(m_session->inp(), pick.title().toStdString(), "", r, diag)) {
    m_prompter->showMessage(MessageKind::Error, title, tr("Cannot rank the modes of '%1'.").arg(pick.title()),
                            QString::fromStdString(diag.toString()));
    return false;
  }
  const QString current = QString::fromStdString(selectionText(r.vehicle.flex.selection));
  m_prompter->showMessage(MessageKind::Info, title,
                          tr("%1 modes, selection '%2' keeps %3.").arg(r.ranks.size()).arg(current).arg(r.vehicle.flex.modes.size()),
                          QString::fromStdString(modeRankingTable(r.vehicle, r.ranks)));
  const auto sel = m_prompter->getText(title, tr("Mode selection to save (All, List 1 3 5-7, Band 1 8 Hz, Largest N):"), current);
  if (!sel || sel->trimmed().isEmpty() || sel->trimmed() == current) return true;
  InpFile copy = m_session->inp();
  if (!saveModeSelection(copy, m_session->inpPath().toStdString(), r, sel->trimmed().toStdString(), diag)) {
    m_prompter->showMessage(MessageKind::Error, title, tr("The selection was not saved."), QString::fromStdString(diag.toString()));
    return false;
  }
  m_session->reloadInp();
  return true;
}

bool MainWindow::modalDataViewerFlow() {
  if (!selectFilesFlow()) return false;
  const QString title = tr("Modal Data Viewer");
  DatasetSelectDialog pick("FLIGHT VEHICLE", QFileInfo(m_session->inpPath()).fileName(),
                           m_session->datasetTitles(kVehicleKeyword), this);
  if (execDialog(&pick) != DatasetSelectDialog::Run) return false;
  Diagnostics diag;
  FlexRanking r;
  if (!rankModes(m_session->inp(), pick.title().toStdString(), "", r, diag)) {
    m_prompter->showMessage(MessageKind::Error, title, tr("Cannot read the modal data of '%1'.").arg(pick.title()),
                            QString::fromStdString(diag.toString()));
    return false;
  }
  m_prompter->showMessage(MessageKind::Info, title,
                          tr("%1: %2 modes").arg(QString::fromStdString(r.vehicle.flex.modalFile)).arg(r.ranks.size()),
                          QString::fromStdString(modalDataText(r.vehicle)));
  return true;
}

bool MainWindow::mixingLogicFlow() {
  if (!selectFilesFlow()) return false;
  DatasetSelectDialog pick("FLIGHT VEHICLE", QFileInfo(m_session->inpPath()).fileName(),
                           m_session->datasetTitles(kVehicleKeyword), this);
  if (execDialog(&pick) != DatasetSelectDialog::Run) return false;
  const QString vehicle = pick.title();
  MixingLogicDialog dlg(this);
  if (execDialog(&dlg) != QDialog::Accepted) return false;
  const MixingDialogOptions opt = dlg.options();
  if (const std::string err = opt.validate(); !err.empty()) {
    m_prompter->showMessage(MessageKind::Error, dlg.windowTitle(), QString::fromStdString(err));
    return false;
  }
  // The run goes through the core's mixing-logic processor with a dataset built from the dialog
  // (the MIXING LOGIC MATRIX layout of docs/file-formats/vehicle.md); its result lands in a scratch copy of the systems file, and is
  // saved only after the user says so.
  std::string dirs;
  for (const std::string& d : opt.directions()) dirs += (dirs.empty() ? "" : " ") + d;
  const std::string text = std::string(kMixingKeyword) + " ......\n" + opt.matrixName + " " +
                           vehicle.toStdString() + "\nVehicle Title                    : " +
                           vehicle.toStdString() + "\nControlled Directions            : " + dirs +
                           "\nFailed Engines (none = 0)        : 0\nOutput Matrix Name               : " +
                           opt.matrixName + "\n----------------------------------------\n";
  auto result = std::make_shared<std::optional<NamedMatrix>>();
  const std::string matrixName = opt.matrixName;
  const std::string inpPath = m_session->inpPath().toStdString();
  return m_session->runJob(QString("Mixing Logic %1").arg(QString::fromStdString(matrixName)),
      [text, result, matrixName, inpPath](RunContext& ctx) {
        Diagnostics& diag = *ctx.diag;
        InpFile generated = parseInpText(text, "(Acceleration Control dialog)", diag);
        if (generated.datasets.empty()) return false;
        // The vehicle dataset is found by title in the real input file: give the processor both.
        InpFile combined = *ctx.inp;
        combined.datasets.push_back(generated.datasets.front());
        QdrFile scratch = *ctx.qdr;
        RunContext c2 = ctx;
        c2.inp = &combined;
        c2.qdr = &scratch;
        c2.overwrite = true;
        if (!maxq::runDataset(combined.datasets.back(), c2)) return false;
        if (const NamedMatrix* m = scratch.findMatrix(matrixName)) *result = *m;
        else diag.error({}, "the mixing-logic run produced no matrix '" + matrixName + "'");
        return result->has_value();
      },
      [this, result](bool ok) {
        if (!ok || !*result) return;
        const NamedMatrix& m = **result;
        if (m_prompter->askYesNo(tr("Mixing Logic"),
                                 tr("Mixing logic matrix %1 (%2 x %3) created.\nSave it in systems file %4?")
                                     .arg(QString::fromStdString(m.name)).arg(m.value.rows()).arg(m.value.cols())
                                     .arg(QFileInfo(m_session->qdrPath()).fileName())))
          m_session->saveMatrix(m);
      });
}

bool MainWindow::exportMatlabFlow() {
  if (m_session->qdrPath().isEmpty() && !selectFilesFlow()) return false;
  QStringList systems, matrices;
  for (const auto& t : m_session->qdr().systemTitles()) systems << QString::fromStdString(t);
  for (const auto& n : m_session->qdr().matrixNames()) matrices << QString::fromStdString(n);
  ExportMatlabDialog dlg(QFileInfo(m_session->qdrPath()).fileName(), systems, matrices, this);
  if (execDialog(&dlg) != QDialog::Accepted) return false;
  const ExportMatlabOptions o = dlg.options();
  if (const std::string err = o.validate(); !err.empty()) {
    m_prompter->showMessage(MessageKind::Error, dlg.windowTitle(), QString::fromStdString(err));
    return false;
  }
  return m_session->runJob(QString("Export to Matlab: %1").arg(QString::fromStdString(o.fileName)),
      [o](RunContext& ctx) {
        Diagnostics& diag = *ctx.diag;
        const std::string src = ctx.qdrPath;
        auto path = [&](const std::string& stem, const char* ext) { return ctx.resolve(stem + ext); };
        if (o.item == ExportMatlabOptions::Item::Matrix) {
          const NamedMatrix* m = ctx.qdr->findMatrix(o.name);
          if (!m) {
            diag.error({ctx.qdrPath, 0}, "no matrix '" + o.name + "' in " + ctx.qdrPath);
            return false;
          }
          const bool ok = o.format == ExportMatlabOptions::Format::FunctionMFile
                              ? exportMatrixMFile(*m, path(o.fileName, ".m"), diag, {}, src)
                              : exportMatrixAscii(m->value, path(o.fileName, ".mat"), diag);
          if (ok) ctx.logLine("Matrix " + o.name + " exported to " + o.fileName);
          return ok;
        }
        const StateSpace* s = ctx.qdr->findSystem(o.name);
        if (!s) {
          diag.error({ctx.qdrPath, 0}, "no system '" + o.name + "' in " + ctx.qdrPath);
          return false;
        }
        if (o.format == ExportMatlabOptions::Format::FunctionMFile) {
          const bool ok = exportSystemMFile(*s, path(o.fileName, ".m"), diag, {}, src);
          if (ok) ctx.logLine("System '" + o.name + "' exported to " + o.fileName + ".m");
          return ok;
        }
        bool ok = true;
        for (auto [m, n] : {std::pair{&s->A, "A"}, {&s->B, "B"}, {&s->C, "C"}, {&s->D, "D"}})
          ok = exportMatrixAscii(*m, path(o.fileName + "_" + n, ".mat"), diag) && ok;
        if (ok) ctx.logLine("System '" + o.name + "' exported to " + o.fileName + "_[ABCD].mat");
        return ok;
      });
}

bool MainWindow::transferFunctionsFlow() {
  if (!selectFilesFlow()) return false;
  DatasetSelectDialog pick("SYSTEM OF TRANSFER FUNCT", QFileInfo(m_session->inpPath()).fileName(),
                           m_session->datasetTitles(kTfKeyword), this);
  if (execDialog(&pick) != DatasetSelectDialog::Run) return false;
  const Dataset* ds = m_session->dataset(kTfKeyword, pick.title());
  if (!ds) return false;
  TfInterconnectionDialog dlg(m_session, *ds, this);
  execDialog(&dlg);
  return dlg.ranOk();
}

bool MainWindow::frequencyAnalysisFlow() {
  if (m_session->qdrPath().isEmpty() && !selectFilesFlow()) return false;
  QStringList systems;
  for (const auto& t : m_session->qdr().systemTitles()) systems << QString::fromStdString(t);
  if (systems.isEmpty()) {
    m_prompter->showMessage(MessageKind::Warning, tr("Frequency Control Analysis"),
                            tr("The systems file %1 has no systems").arg(QFileInfo(m_session->qdrPath()).fileName()));
    return false;
  }
  FrequencyAnalysisOptions opt;
  const int i = m_prompter->choose(tr("Select a State-Space System from Quad File"),
                                   tr("Open-loop system (loops: roll, pitch, yaw), from %1:")
                                       .arg(QFileInfo(m_session->qdrPath()).fileName()),
                                   systems);
  if (i < 0) return false;
  opt.cases.push_back({"nominal", "", systems[i].toStdString()});
  if (m_prompter->askYesNo(tr("Frequency Control Analysis"),
                           tr("Overlay a second open-loop system (e.g. the engine-out vehicle)?"))) {
    auto path = m_prompter->pickFile(tr("Systems File of the Overlay"), FileMode::Open, m_session->projectDir(),
                                     tr("Systems files (*.Qdr *.qdr)"));
    if (path) {
      Diagnostics d;
      const QdrFile other = QdrFile::load(path->toStdString(), d);
      QStringList titles;
      for (const auto& t : other.systemTitles()) titles << QString::fromStdString(t);
      const int j = titles.isEmpty() ? -1
                                     : m_prompter->choose(tr("Select a State-Space System from Quad File"),
                                                          tr("Overlay system from %1:").arg(QFileInfo(*path).fileName()),
                                                          titles);
      if (j >= 0) {
        auto name = m_prompter->getText(tr("Frequency Control Analysis"), tr("Legend name of the overlay:"), "engine out");
        opt.cases.push_back({name ? name->toStdString() : "overlay", path->toStdString(), titles[j].toStdString()});
      }
    }
  }
  if (const std::string err = opt.validate(); !err.empty()) {
    m_prompter->showMessage(MessageKind::Error, tr("Frequency Control Analysis"), QString::fromStdString(err));
    return false;
  }
  auto result = std::make_shared<std::vector<AxisAnalysis>>();
  return m_session->runJob(tr("Frequency Control Analysis: %1").arg(systems[i]),
      [opt, result](RunContext& ctx) {
        if (ctx.progress) ctx.progress(0.1, "loop-at-a-time frequency responses and margins");
        *result = computeFrequencyAnalysis(opt, *ctx.qdr);
        for (const AxisAnalysis& a : *result)
          for (size_t c = 0; c < a.margins.size(); ++c) {
            const MarginReport& m = a.margins[c];
            std::string line = a.axis + " (" + a.loci[c].name + "): " + (m.stable ? "stable" : "UNSTABLE");
            if (m.gm) line += ", GM " + std::to_string(m.gm->db) + " dB at " + std::to_string(m.gm->w) + " rad/s";
            if (m.pm) line += ", PM " + std::to_string(m.pm->deg) + " deg at " + std::to_string(m.pm->w) + " rad/s";
            ctx.logLine(line);
          }
        return true;
      },
      [this, result, title = systems[i]](bool ok) {
        if (!ok) return;
        auto* pane = new FrequencyAnalysisPane(m_prompter, *result, this);
        m_tabs->setCurrentIndex(m_tabs->addTab(pane, tr("Analysis: %1").arg(title)));
        m_lastAnalysis = pane;
      });
}

bool MainWindow::sweepFlow() {
  const QString what = tr("Sweeps");
  QString path = m_session->inpPath();
  auto sweepTitles = [](const InpFile& f) {
    QStringList t;
    for (const auto& d : f.datasets)
      if (d.keyword == kEngineFailureSweepKeyword || d.keyword == kDispersionKeyword) t << QString::fromStdString(d.title);
    return t;
  };
  Diagnostics d;
  InpFile inp = path.isEmpty() ? InpFile{} : readInpFile(path.toStdString(), d);
  QStringList titles = sweepTitles(inp);
  if (titles.isEmpty()) {
    auto other = m_prompter->pickFile(tr("Input File with Sweep Data Sets"), FileMode::Open,
                                      m_session->projectDir(), tr("Input files (*.Inp *.inp)"));
    if (!other) return false;
    path = *other;
    d.clear();
    inp = readInpFile(path.toStdString(), d);
    titles = sweepTitles(inp);
    if (titles.isEmpty()) {
      m_prompter->showMessage(MessageKind::Warning, what,
                              tr("%1 has no ENGINE FAILURE SWEEP or DISPERSION ANALYSIS dataset").arg(QFileInfo(path).fileName()),
                              QString::fromStdString(d.toString()));
      return false;
    }
  }
  const int i = m_prompter->choose(what, tr("Sweep dataset of %1:").arg(QFileInfo(path).fileName()), titles);
  if (i < 0) return false;
  const std::string title = titles[i].toStdString();
  auto model = std::make_shared<SweepModel>();
  auto table = std::make_shared<SweepTable>();
  auto file = std::make_shared<InpFile>(std::move(inp));
  return m_session->runJob(what + ": " + titles[i],
      [model, table, file, title](RunContext& ctx) {
        const Dataset* ds = nullptr;
        for (const auto& x : file->datasets)
          if (x.title == title && (x.keyword == kEngineFailureSweepKeyword || x.keyword == kDispersionKeyword)) ds = &x;
        if (!ds || !prepareSweep(*ds, *file, *model, *ctx.diag)) return false;
        SweepRunOptions opt;
        opt.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        opt.onRow = [&ctx](const SweepRow&, long done, long total) {
          return !ctx.progress || ctx.progress(static_cast<double>(done) / static_cast<double>(total),
                                               std::to_string(done) + "/" + std::to_string(total) + " rows");
        };
        table->meta = model->meta;
        table->rows = runSweep(*model, opt);
        ctx.logLine("Sweep '" + title + "': " + std::to_string(table->rows.size()) + " of " +
                    std::to_string(model->meta.rows) + " rows");
        return true;
      },
      [this, model, table, t = titles[i]](bool ok) {
        if (!ok) return;
        auto* pane = new SweepPane(m_prompter, model, *table, this);
        m_tabs->setCurrentIndex(m_tabs->addTab(pane, tr("Sweep: %1").arg(t)));
      });
}

bool MainWindow::sigmaFlow() {
  if (m_session->qdrPath().isEmpty() && !selectFilesFlow()) return false;
  QStringList systems;
  for (const auto& t : m_session->qdr().systemTitles()) systems << QString::fromStdString(t);
  if (systems.isEmpty()) return false;
  const QString what = tr("Closed-Loop Singular Values");
  const int i = m_prompter->choose(tr("Select a State-Space System from Quad File"),
                                   tr("Closed-loop system for the singular values:"), systems);
  if (i < 0) return false;
  const StateSpace* sys = m_session->qdr().findSystem(systems[i].toStdString());
  auto names = [](const std::vector<Signal>& list) {
    QStringList n;
    for (const Signal& s : list) n << QString::fromStdString(s.name);
    return n.join(' ');
  };
  auto ins = m_prompter->getText(what, tr("Input names (blank separated):"), names(sys->inputs));
  auto outs = ins ? m_prompter->getText(what, tr("Output names (blank separated):"), names(sys->outputs)) : std::nullopt;
  if (!ins || !outs) return false;
  // Names to indices; an unknown name is reported with the candidates.
  auto indices = [&](const QString& text, const std::vector<Signal>& list, const QString& kind, std::vector<int>& idx) {
    for (const QString& n : text.split(' ', Qt::SkipEmptyParts)) {
      const int k = findSignal(list, n.toStdString());
      if (k < 0) {
        m_prompter->showMessage(MessageKind::Error, what,
                                tr("'%1' has no %2 named '%3' (it has: %4)").arg(systems[i], kind, n, names(list)));
        return false;
      }
      idx.push_back(k);
    }
    if (idx.empty()) {
      m_prompter->showMessage(MessageKind::Error, what, tr("choose at least one %1").arg(kind));
      return false;
    }
    return true;
  };
  std::vector<int> in, out;
  if (!indices(*ins, sys->inputs, tr("input"), in) || !indices(*outs, sys->outputs, tr("output"), out)) return false;
  const std::string title = systems[i].toStdString();
  const std::string label = ins->toStdString() + " -> " + outs->toStdString();
  auto result = std::make_shared<SigmaData>();
  return m_session->runJob(tr("Singular values: %1").arg(systems[i]),
      [title, in, out, result, label](RunContext& ctx) {
        const StateSpace* s = ctx.qdr->findSystem(title);
        if (!s) return false;
        if (ctx.progress) ctx.progress(0.1, "singular values on 25,000 frequencies");
        *result = sigma(selectOutputs(selectInputs(*s, in), out), logspace(-4.0, 2.5, 25000));
        ctx.logLine("singular values of '" + title + "' (" + label + "): peak " + std::to_string(result->peak) +
                    " at " + std::to_string(result->wPeak) + " rad/s");
        return true;
      },
      [this, result, title, label](bool ok) {
        if (!ok) return;
        openPlot(plot::sigmaSpec(title + ": " + label, *result, label),
                 tr("Sigma: %1").arg(QString::fromStdString(title)));
      });
}

bool MainWindow::timeSimulationFlow() {
  if (!selectFilesFlow()) return false;
  DatasetSelectDialog dlg("SIMULATION", QFileInfo(m_session->inpPath()).fileName(),
                          m_session->datasetTitles(kSimulationKeyword), this);
  if (execDialog(&dlg) != DatasetSelectDialog::Run) return false;
  const std::string title = dlg.title().toStdString();
  const std::string projectDir = m_session->projectDir().toStdString();
  // Optional overlay: a SIMULATION dataset of another input file (e.g. the nominal run under the
  // engine failure), run against that file's systems file; it writes no CSV.
  struct Overlay {
    std::string inp, qdr, title, legend;
  };
  std::optional<Overlay> overlay;
  if (m_prompter->askYesNo(tr("Time Simulation"),
                           tr("Overlay a run from another input file (e.g. the nominal vehicle)?"))) {
    auto path = m_prompter->pickFile(tr("Input File of the Overlay"), FileMode::Open, m_session->projectDir(),
                                     tr("Input files (*.Inp *.inp)"));
    if (path) {
      Diagnostics d;
      const InpFile other = readInpFile(path->toStdString(), d);
      QStringList titles;
      for (const Dataset* ds : other.ofKeyword(kSimulationKeyword)) titles << QString::fromStdString(ds->title);
      const int j = titles.isEmpty() ? -1
                                     : m_prompter->choose(tr("Time Simulation"),
                                                          tr("Overlay run from %1:").arg(QFileInfo(*path).fileName()),
                                                          titles);
      if (titles.isEmpty())
        m_prompter->showMessage(MessageKind::Warning, tr("Time Simulation"),
                                tr("%1 has no SIMULATION dataset; no overlay.").arg(QFileInfo(*path).fileName()));
      if (j >= 0) {
        auto name = m_prompter->getText(tr("Time Simulation"), tr("Legend name of the overlay:"), "nominal");
        const QFileInfo fi(*path);
        overlay = Overlay{path->toStdString(), fi.dir().filePath(fi.completeBaseName() + ".Qdr").toStdString(),
                          titles[j].toStdString(), name ? name->toStdString() : "overlay"};
      }
    }
  }
  const std::string legend = QFileInfo(m_session->inpPath()).completeBaseName().toStdString();
  auto result = std::make_shared<SimResult>();
  auto overlayResult = std::make_shared<SimResult>();
  return m_session->runJob(tr("Simulation: %1").arg(dlg.title()),
      [title, projectDir, result, overlay, overlayResult](RunContext& ctx) {
        const Dataset* ds = ctx.inp->find(kSimulationKeyword, title);
        if (!ds) {
          ctx.diag->error({}, "no SIMULATION dataset '" + title + "' in the input file");
          return false;
        }
        std::ostringstream log;
        bool ok = runSimulation(*ds, *ctx.qdr, projectDir, "", *ctx.diag, &log, result.get());
        std::istringstream lines(log.str());
        for (std::string l; std::getline(lines, l);) ctx.logLine(l);
        if (!ok || !overlay) return ok;
        const InpFile other = readInpFile(overlay->inp, *ctx.diag);
        const QdrFile otherQdr = QdrFile::load(overlay->qdr, *ctx.diag);
        const Dataset* ods = other.find(kSimulationKeyword, overlay->title);
        SimulationSpec spec;
        if (ctx.diag->hasErrors() || !ods ||
            !parseSimulationDataset(*ods, otherQdr, std::filesystem::path(overlay->inp).parent_path().string(),
                                    *ctx.diag, spec))
          return false;
        *overlayResult = simulate(spec.scenario, spec.options);
        ctx.logLine("overlay '" + overlay->title + "': " + std::to_string(overlayResult->t.size()) + " rows");
        return true;
      },
      [this, result, overlayResult, overlay, title, legend](bool ok) {
        if (!ok) return;
        std::vector<plot::NamedRun> runs{{legend, result.get()}};
        if (overlay) runs.push_back({overlay->legend, overlayResult.get()});
        int opened = 0;
        for (auto [fig, name] : {std::pair{plot::ExampleFigure::VehicleResponse, tr("vehicle response")},
                                 std::pair{plot::ExampleFigure::Controls, tr("controls")}}) {
          const auto groups = plot::presentPanels(plot::exampleSimulationPanels(fig), runs);
          if (groups.empty()) continue;
          openPlot(plot::timeHistorySpec(title, runs, groups), tr("Simulation %1: %2").arg(name, QString::fromStdString(title)));
          ++opened;
        }
        if (opened) return;
        std::vector<plot::PanelGroup> groups;
        for (const Signal& c : result->columns) groups.push_back({c.name, "", {c.name}, 1.0, false});
        if (groups.size() > 6) groups.resize(6);
        openPlot(plot::timeHistorySpec(title, runs, groups), tr("Simulation: %1").arg(QString::fromStdString(title)));
      });
}

bool MainWindow::trimFlow() {
  if (!selectFilesFlow()) return false;
  DatasetSelectDialog dlg("TRIM / STATIC PERFORMANCE ANALYSIS", QFileInfo(m_session->inpPath()).fileName(),
                          m_session->datasetTitles(kTrimKeyword), this);
  if (execDialog(&dlg) != DatasetSelectDialog::Run) return false;
  const std::string title = dlg.title().toStdString();
  auto run = std::make_shared<TrimRun>();
  return m_session->runJob(tr("Trim: %1").arg(dlg.title()),
      [title, run](RunContext& ctx) {
        const Dataset* ds = ctx.inp->find(kTrimKeyword, title);
        if (!ds) {
          ctx.diag->error({}, "no TRIM / STATIC PERFORMANCE ANALYSIS dataset '" + title + "' in the input file");
          return false;
        }
        if (!runTrimDataset(*ds, *ctx.inp, *run, *ctx.diag)) return false;
        std::istringstream lines(trimReportText(run->point));
        for (std::string l; std::getline(lines, l);) ctx.logLine(l);
        return true;
      },
      [this, run, title](bool ok) {
        if (!ok) return;
        auto* pane = new TrimPane(*run, this);
        m_tabs->setCurrentIndex(m_tabs->addTab(pane, tr("Trim: %1").arg(QString::fromStdString(title))));
        if (run->trajectory.empty()) return;
        // Trim histories along the trajectory: gimbals, throttles, authority ratios.
        auto hist = std::make_shared<SimResult>();
        const auto& eff = run->point.effectors;
        const int n = static_cast<int>(run->trajectory.size()), m = static_cast<int>(eff.size()) + 3;
        hist->t.resize(n);
        hist->y.resize(n, m);
        for (const auto& e : eff) hist->columns.push_back({e.name, e.kind == EffectorKind::Throttle ? "dT/T" : "deg"});
        for (const char* a : {"ratio_roll", "ratio_pitch", "ratio_yaw"}) hist->columns.push_back({a, ""});
        for (int i = 0; i < n; ++i) {
          const TrimResult& r = run->trajectory[static_cast<size_t>(i)].result;
          hist->t(i) = run->trajectory[static_cast<size_t>(i)].time;
          for (size_t j = 0; j < r.effectors.size(); ++j) hist->y(i, static_cast<int>(j)) = r.effectors[j].displayValue();
          for (int k = 0; k < 3; ++k)
            hist->y(i, m - 3 + k) = std::isfinite(r.authority[static_cast<size_t>(k)].ratio) ? r.authority[static_cast<size_t>(k)].ratio : 0.0;
        }
        std::vector<plot::PanelGroup> groups(3);
        groups[0] = {"Pitch gimbal trim", "(deg)", {}, 1.0, false};
        groups[1] = {"Yaw gimbal and throttle trim", "(deg, dT/T)", {}, 1.0, false};
        groups[2] = {"Authority ratio (> 1: controllable)", "", {"ratio_roll", "ratio_pitch", "ratio_yaw"}, 1.0, false};
        for (const auto& e : eff) (e.kind == EffectorKind::PitchGimbal ? groups[0] : groups[1]).columns.push_back(e.name);
        openPlot(plot::timeHistorySpec(title, {{"trim", hist.get()}}, groups),
                 tr("Trim history: %1").arg(QString::fromStdString(title)));
      });
}

bool MainWindow::simulationFlow() {
  if (m_session->qdrPath().isEmpty() && !selectFilesFlow()) return false;
  QStringList systems;
  for (const auto& t : m_session->qdr().systemTitles()) systems << QString::fromStdString(t);
  if (systems.isEmpty()) return false;
  const int i = m_prompter->choose(tr("Select a State-Space System from Quad File"),
                                   tr("Closed-loop system to simulate:"), systems);
  if (i < 0) return false;
  const StateSpace* sys = m_session->qdr().findSystem(systems[i].toStdString());
  QStringList inputs;
  for (const Signal& s : sys->inputs) inputs << QString::fromStdString(s.label());
  const int in = m_prompter->choose(tr("Closed-Loop Time Response"), tr("Step input:"), inputs);
  if (in < 0) return false;
  auto amp = m_prompter->getText(tr("Closed-Loop Time Response"), tr("Step amplitude (input units):"), "1");
  auto tend = amp ? m_prompter->getText(tr("Closed-Loop Time Response"), tr("Final time (s):"), "20") : std::nullopt;
  if (!amp || !tend) return false;
  bool ok1 = false, ok2 = false;
  const double a = amp->toDouble(&ok1), tEnd = tend->toDouble(&ok2);
  if (!ok1 || !ok2 || !(tEnd > 0)) {
    m_prompter->showMessage(MessageKind::Error, tr("Closed-Loop Time Response"),
                            tr("amplitude '%1' and final time '%2' must be numbers, final time > 0").arg(*amp, *tend));
    return false;
  }
  const std::string title = systems[i].toStdString();
  const std::string inputName = sys->inputs[static_cast<size_t>(in)].name;
  auto result = std::make_shared<SimResult>();
  return m_session->runJob(tr("Simulation: %1").arg(systems[i]),
      [title, inputName, a, tEnd, result](RunContext& ctx) {
        const StateSpace* s = ctx.qdr->findSystem(title);
        if (!s) return false;
        SimScenario sc;
        SimPhase ph;
        ph.plant = *s;
        sc.phases.push_back(ph);
        sc.inputs[inputName] = InputSignal::step(a, 0.0);
        sc.tEnd = tEnd;
        SimOptions so;
        so.outputInterval = tEnd / 2000.0;
        *result = simulate(sc, so);
        ctx.logLine("simulated '" + title + "' to t = " + std::to_string(tEnd) + " s: " +
                    std::to_string(result->t.size()) + " rows, " + std::to_string(result->stats.steps) + " steps");
        return true;
      },
      [this, result, title, inputName](bool ok) {
        if (!ok) return;
        // Stacked panels, one per output (like the Flixan example's figures 13.1 / 13.3), at most six.
        std::vector<plot::PanelGroup> groups;
        for (const Signal& c : result->columns) groups.push_back({c.name, c.label(), {c.name}, 1.0, false});
        if (groups.size() > 6) groups.resize(6);
        openPlot(plot::timeHistorySpec(title + ": step in " + inputName, {{"run", result.get()}}, groups),
                 tr("Simulation: %1").arg(QString::fromStdString(title)));
      });
}

InpEditor* MainWindow::openInputEditor(const QString& pathIn, int line) {
  QString path = pathIn.isEmpty() ? m_session->inpPath() : pathIn;
  if (path.isEmpty()) {
    if (!selectFilesFlow()) return nullptr;
    path = m_session->inpPath();
  }
  for (int i = 0; i < m_tabs->count(); ++i)
    if (auto* e = qobject_cast<InpEditor*>(m_tabs->widget(i));
        e && QFileInfo(e->path()).absoluteFilePath() == QFileInfo(path).absoluteFilePath()) {
      m_tabs->setCurrentIndex(i);
      if (line > 0) e->editor()->gotoLine(std::min(line, e->editor()->blockCount()));
      return e;
    }
  auto* e = new InpEditor(m_session, this);
  if (!e->openFile(path)) {
    delete e;
    return nullptr;
  }
  m_tabs->setCurrentIndex(m_tabs->addTab(e, QFileInfo(path).fileName()));
  if (line > 0) e->editor()->gotoLine(std::min(line, e->editor()->blockCount()));
  addRecent(QFileInfo(path).absoluteFilePath());
  return e;
}

QdrViewer* MainWindow::openQdrViewer() {
  for (int i = 0; i < m_tabs->count(); ++i)
    if (auto* v = qobject_cast<QdrViewer*>(m_tabs->widget(i))) {
      m_tabs->setCurrentIndex(i);
      v->refresh();
      return v;
    }
  auto* v = new QdrViewer(m_session, this);
  m_tabs->setCurrentIndex(m_tabs->addTab(v, tr("Systems: %1").arg(QFileInfo(m_session->qdrPath()).fileName())));
  return v;
}

PlotPane* MainWindow::openPlot(const plot::PlotSpec& spec, const QString& tabTitle) {
  auto* pane = new PlotPane(m_prompter, this);
  pane->setSpec(spec);
  m_tabs->setCurrentIndex(m_tabs->addTab(pane, tabTitle));
  return pane;
}

}  // namespace maxq::gui
