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
#include <qcustomplot.h>
#include <filesystem>
#include <optional>
#include <sstream>
#include <thread>

#include "analysis_panes.hpp"
#include "common/option_check.hpp"
#include "common/version.hpp"
#include "sim/integrator_options.hpp"
#include "dialogs.hpp"
#include "editors.hpp"
#include "first_start.hpp"
#include "io/matlab.hpp"
#include "plot_pane.hpp"
#include "plot/plot_builders.hpp"
#include "project/batch.hpp"
#include "project/dataset_kinds.hpp"
#include "project/flex_selection.hpp"
#include "project/loop_analysis.hpp"
#include "project/sim_processor.hpp"
#include "project/trim_processor.hpp"
#include "project/vehicle_processors.hpp"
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
// A menu entry's text: the GUI menu column of the dataset-kind table (project/dataset_kinds.hpp).
QString menuLabel(const char* keyword) {
  const DatasetKind* k = findDatasetKind(keyword);
  return QString::fromUtf8(k && k->menuLabel ? k->menuLabel : keyword);
}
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
    if (auto* e = qobject_cast<InpEditor*>(w); e && !e->maybeClose())
      return;  // unsaved edits: cancelled
    m_tabs->removeTab(i);
    w->deleteLater();
  });
  auto* welcome = new QLabel;
  welcome->setObjectName("startPage");
  welcome->setAlignment(Qt::AlignCenter);
  welcome->setWordWrap(true);
  welcome->setTextInteractionFlags(Qt::TextSelectableByMouse);
  m_welcome = welcome;
  m_tabs->addTab(welcome, tr("Start"));
  setCentralWidget(m_tabs);

  auto* dock = new QDockWidget(tr("Diagnostics"), this);
  dock->setObjectName("diagnosticsDock");
  m_diagDock = dock;
  m_diagList = new QListWidget(dock);
  m_diagList->setObjectName("diagnostics");
  dock->setWidget(m_diagList);
  addDockWidget(Qt::BottomDockWidgetArea, dock);
  dock->hide();  // shown when there is something to show (refreshDiagnostics)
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
    // A failure says why in the status bar (the run log says it too), and reopens the dock.
    if (!ok) m_diagDock->show();
    statusBar()->showMessage(
        ok ? tr("%1: done").arg(name) : tr("%1: failed: %2").arg(name, m_session->lastFailure()),
        ok ? 8000 : 0);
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
    const QString lastDir = dir;
    if (dir.isEmpty() || !QFileInfo(dir).isDir()) dir = firstStartProject(&firstStartError);
    if (!dir.isEmpty() && openProject(dir)) {  // remembered as project/last
      // The last input and systems files of that folder, when they are still there.
      const QString inp = s.value("project/inp").toString(),
                    qdr = s.value("project/qdr").toString();
      if (m_session->projectDir() == lastDir && !inp.isEmpty() &&
          QFileInfo::exists(QDir(lastDir).filePath(inp)))
        m_session->selectFiles(inp, qdr.isEmpty() ? m_session->pairedQdrName(inp) : qdr);
    } else if (dir.isEmpty()) {
      statusBar()->showMessage(tr("Could not copy the bundled example: %1").arg(firstStartError));
    }
  }
}

MainWindow::~MainWindow() = default;

QAction* MainWindow::action(const QString& objectName) const {
  return findChild<QAction*>(objectName);
}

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
  act(
      util, tr("Select Project Folder..."), "actProject",
      [this] {
        if (auto d = m_prompter->pickFile(tr("Select Project Folder"), FileMode::Directory,
                                          m_session->projectDir()))
          openProject(*d);
      },
      QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_O));
  m_recentMenu = util->addMenu(tr("Recent Files"));
  util->addSeparator();
  {  // The path policy's opt-in (Session::setAllowOutsideProject), kept in QSettings.
    QAction* a = util->addAction(tr("Allow Files Outside the Project Folder"));
    a->setObjectName("actAllowOutsideProject");
    a->setCheckable(true);
    a->setToolTip(
        tr("Let datasets name files outside the project folder ('..' or absolute paths)"));
    a->setChecked(m_useSettings && QSettings().value("paths/allowOutsideProject", false).toBool());
    m_session->setAllowOutsideProject(a->isChecked());
    connect(a, &QAction::toggled, this, [this](bool on) {
      m_session->setAllowOutsideProject(on);
      if (m_useSettings) QSettings().setValue("paths/allowOutsideProject", on);
    });
  }
  util->addSeparator();
  act(
      util, tr("Select Input and System Files..."), "actSelectFiles", [this] { selectFilesFlow(); },
      QKeySequence(Qt::CTRL | Qt::Key_O));
  util->addSeparator();
  // Explicit keys: the standard keys (QKeySequence::Quit, HelpContents) are empty on some
  // platforms (offscreen), so the uniqueness test would not see them.
  act(
      util, tr("Exit"), "actExit", [this] { close(); }, QKeySequence(Qt::CTRL | Qt::Key_Q));

  QMenu* files = menuBar()->addMenu(tr("&File Management"));
  QMenu* inpMenu = files->addMenu(tr("Managing Input Files (.Inp)"));
  act(
      inpMenu, tr("Edit / Process Batch Data Sets"), "actBatch",
      [this] {
        if (InpEditor* e = openInputEditor()) {
          const QStringList b = m_session->datasetTitles(kBatchKeyword);
          if (!b.isEmpty()) {
            if (const Dataset* d = m_session->dataset(kBatchKeyword, b.front()))
              e->editor()->gotoLine(d->where.line);
            if (m_prompter->askYesNo(
                    tr("Batch"),
                    tr("Execute the batch set '%1'?\nExisting systems in %2 are replaced.")
                        .arg(b.front(), QFileInfo(m_session->qdrPath()).fileName())))
              m_session->runDataset(kBatchKeyword, b.front(), true);
          }
        }
      },
      QKeySequence(Qt::CTRL | Qt::Key_B));
  act(
      inpMenu, tr("Edit / Process Input Data Files"), "actEditInp", [this] { openInputEditor(); },
      QKeySequence(Qt::CTRL | Qt::Key_E));
  QMenu* qdrMenu = files->addMenu(tr("Managing System Files (.Qdr)"));
  act(qdrMenu, tr("View Systems File"), "actViewQdr", [this] { openQdrViewer(); });
  act(
      qdrMenu, menuLabel(kConvertKeyword), "actExportMatlab", [this] { exportMatlabFlow(); },
      QKeySequence(Qt::CTRL | Qt::Key_M));

  QMenu* prog = menuBar()->addMenu(tr("&Program Functions"));
  QMenu* veh = prog->addMenu(tr("Flight Vehicle/Spacecraft Modeling Tools"));
  act(
      veh, menuLabel(kFlightVehicleKeyword), "actVehicle",
      [this] { runProgramFlow(kFlightVehicleKeyword, kFlightVehicleKeyword); },
      QKeySequence(Qt::CTRL | Qt::Key_1));
  act(
      veh, menuLabel(kActuatorModelKeyword), "actActuator",
      [this] { runProgramFlow(kActuatorModelKeyword, kActuatorModelKeyword); },
      QKeySequence(Qt::CTRL | Qt::Key_2));
  act(
      veh, menuLabel(kMixingLogicKeyword), "actMixing", [this] { mixingLogicFlow(); },
      QKeySequence(Qt::CTRL | Qt::Key_3));
  act(
      veh, menuLabel(kTrimKeyword), "actTrim", [this] { trimFlow(); },
      QKeySequence(Qt::CTRL | Qt::Key_6));
  act(veh, menuLabel(kFlexModeSelectionKeyword), "actFlexModes",
      [this] { flexModeSelectionFlow(); });
  act(veh, tr("Modal Data Viewer"), "actModalViewer", [this] { modalDataViewerFlow(); });
  QMenu* freq = prog->addMenu(tr("Frequency Control Analysis"));
  act(
      freq, menuLabel(kFrequencyAnalysisKeyword), "actFreqAnalysis",
      [this] { frequencyAnalysisFlow(); }, QKeySequence(Qt::CTRL | Qt::Key_F));
  act(
      freq, tr("Closed-Loop Time Response"), "actSimulation", [this] { simulationFlow(); },
      QKeySequence(Qt::CTRL | Qt::Key_T));
  act(
      freq, menuLabel(kSimulationKeyword), "actTimeSimulation", [this] { timeSimulationFlow(); },
      QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_T));
  act(
      freq, tr("Closed-Loop Singular Values (Sigma)"), "actSigma", [this] { sigmaFlow(); },
      QKeySequence(Qt::CTRL | Qt::Key_G));
  act(freq, menuLabel(kEngineFailureSweepKeyword), "actSweep", [this] { sweepFlow(); });
  QMenu* lin = prog->addMenu(tr("Creating and Modifying Linear Systems"));
  act(
      lin, menuLabel(kInterconnectionKeyword), "actCombine",
      [this] { runProgramFlow(kInterconnectionKeyword, kInterconnectionKeyword); },
      QKeySequence(Qt::CTRL | Qt::Key_4));
  act(
      lin, menuLabel(kTransferFunctionsKeyword), "actTf", [this] { transferFunctionsFlow(); },
      QKeySequence(Qt::CTRL | Qt::Key_5));

  QMenu* view = menuBar()->addMenu(tr("&View Quad"));
  // Ctrl+Q is Exit (QKeySequence::Quit); every shortcut is unique (tests/gui/test_gui_workbench).
  act(
      view, tr("View Systems File (.Qdr)"), "actViewQuad", [this] { openQdrViewer(); },
      QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_V));

  QMenu* help = menuBar()->addMenu(tr("&Help Files"));
  act(
      help, tr("About MaxQ"), "actAbout",
      [this] { m_prompter->showMessage(MessageKind::Info, tr("About MaxQ"), aboutText()); },
      QKeySequence(Qt::Key_F1));
}

QString MainWindow::aboutText() {
  QFile f(":/maxq/about.txt");
  const QString blurb =
      f.open(QIODevice::ReadOnly) ? QString::fromUtf8(f.readAll()).trimmed() : QString("MaxQ");
  return tr("%1\n\nVersion %2\n\nLibraries: Qt %3 (run time %4), Eigen %5.%6.%7, QCustomPlot %8, SUNDIALS %9 "
            "(CVODE).\n\nLicence: GNU General Public License, version 3 (the LICENSE file).")
      .arg(blurb, QString::fromUtf8(kVersion), QString::fromUtf8(QT_VERSION_STR),
           QString::fromUtf8(qVersion()))
      .arg(EIGEN_WORLD_VERSION)
      .arg(EIGEN_MAJOR_VERSION)
      .arg(EIGEN_MINOR_VERSION)
      .arg(QString::fromUtf8(QCUSTOMPLOT_VERSION_STR), QString::fromStdString(sundialsVersion()));
}

void MainWindow::updateTitle() {
  // The Start page names the project folder and the current files.
  QString files;
  if (!m_session->projectDir().isEmpty())
    files = tr("<p>Project folder: <b>%1</b><br>Input file: %2<br>Systems file: %3</p>")
                .arg(QDir::toNativeSeparators(m_session->projectDir()).toHtmlEscaped(),
                     m_session->inpPath().isEmpty()
                         ? tr("(none)")
                         : QFileInfo(m_session->inpPath()).fileName().toHtmlEscaped(),
                     m_session->qdrPath().isEmpty()
                         ? tr("(none)")
                         : QFileInfo(m_session->qdrPath()).fileName().toHtmlEscaped());
  else
    files = tr("<p>No project folder: Utilities &gt; Select Project Folder.</p>");
  m_welcome->setText(tr("<h2>MaxQ</h2><p>Launch-vehicle flight-control analysis.</p>") + files +
                     tr("<p>Program Functions &gt; Flight Vehicle/Spacecraft Modeling Tools &gt; "
                        "Flight Vehicle State-Space to start, or File Management &gt; "
                        "Managing Input Files to edit and run the input datasets.</p>"));
  QString t = "MaxQ";
  if (!m_session->projectDir().isEmpty())
    t += " - " + QFileInfo(m_session->projectDir()).fileName();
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
      m_session->selectFiles(fi.fileName(), pairedQdrName(fi.absolutePath(), fi.fileName()));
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
  s.setValue("project/inp", QFileInfo(m_session->inpPath()).fileName());
  s.setValue("project/qdr", QFileInfo(m_session->qdrPath()).fileName());
  s.setValue("recent/files", m_recent);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  // Exit with unsaved input-file edits: save, discard or cancel, editor by editor.
  for (int i = 0; i < m_tabs->count(); ++i)
    if (auto* e = qobject_cast<InpEditor*>(m_tabs->widget(i)); e && e->isModified()) {
      m_tabs->setCurrentIndex(i);
      if (!e->maybeClose()) {
        event->ignore();
        return;
      }
    }
  saveSettings();
  QMainWindow::closeEvent(event);
}

void MainWindow::refreshDiagnostics() {
  m_diagList->clear();
  const Diagnostics& diag = m_session->diagnostics();
  if (diag.all().empty()) {
    m_diagDock->hide();  // nothing wrong: the dock takes no room
    return;
  }
  const QString source = m_session->diagnosticsSource();
  int warnings = 0;
  for (const Diagnostic& d : diag.all()) warnings += d.severity == Severity::Warning;
  auto* header = new QListWidgetItem(tr("%1: %2 error(s), %3 warning(s)")
                                         .arg(source.isEmpty() ? tr("Diagnostics") : source)
                                         .arg(diag.errorCount())
                                         .arg(warnings),
                                     m_diagList);
  QFont bold = header->font();
  bold.setBold(true);
  header->setFont(bold);
  header->setFlags(Qt::ItemIsEnabled);
  if (diag.hasErrors() || warnings > 0) m_diagDock->show();
  for (const Diagnostic& d : diag.all()) {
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
  dlg.setFiles(m_session->inpFiles(), m_session->qdrFiles(),
               QFileInfo(m_session->inpPath()).fileName(),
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
  DatasetSelectDialog dlg(kindLabel, QFileInfo(m_session->inpPath()).fileName(),
                          m_session->datasetTitles(keyword), this);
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
  DatasetSelectDialog pick(kFlightVehicleKeyword, QFileInfo(m_session->inpPath()).fileName(),
                           m_session->datasetTitles(kFlightVehicleKeyword), this);
  if (execDialog(&pick) != DatasetSelectDialog::Run) return false;
  Diagnostics diag;
  FlexRanking r;
  if (!rankModes(m_session->inp(), pick.title().toStdString(), "", r, diag)) {
    m_prompter->showMessage(MessageKind::Error, title,
                            tr("Cannot rank the modes of '%1'.").arg(pick.title()),
                            QString::fromStdString(diag.toString()));
    return false;
  }
  const QString current = QString::fromStdString(selectionText(r.vehicle.flex.selection));
  m_prompter->showMessage(MessageKind::Info, title,
                          tr("%1 modes, selection '%2' keeps %3.")
                              .arg(r.ranks.size())
                              .arg(current)
                              .arg(r.vehicle.flex.modes.size()),
                          QString::fromStdString(modeRankingTable(r.vehicle, r.ranks)));
  const auto sel = m_prompter->getText(
      title, tr("Mode selection to save (All, List 1 3 5-7, Band 1 8 Hz, Largest N):"), current);
  if (!sel || sel->trimmed().isEmpty() || sel->trimmed() == current) return true;
  InpFile copy = m_session->inp();
  if (!saveModeSelection(copy, m_session->inpPath().toStdString(), r, sel->trimmed().toStdString(),
                         diag)) {
    m_prompter->showMessage(MessageKind::Error, title, tr("The selection was not saved."),
                            QString::fromStdString(diag.toString()));
    return false;
  }
  m_session->reloadInp();
  return true;
}

bool MainWindow::modalDataViewerFlow() {
  if (!selectFilesFlow()) return false;
  const QString title = tr("Modal Data Viewer");
  DatasetSelectDialog pick(kFlightVehicleKeyword, QFileInfo(m_session->inpPath()).fileName(),
                           m_session->datasetTitles(kFlightVehicleKeyword), this);
  if (execDialog(&pick) != DatasetSelectDialog::Run) return false;
  Diagnostics diag;
  FlexRanking r;
  if (!rankModes(m_session->inp(), pick.title().toStdString(), "", r, diag)) {
    m_prompter->showMessage(MessageKind::Error, title,
                            tr("Cannot read the modal data of '%1'.").arg(pick.title()),
                            QString::fromStdString(diag.toString()));
    return false;
  }
  m_prompter->showMessage(
      MessageKind::Info, title,
      tr("%1: %2 modes").arg(QString::fromStdString(r.vehicle.flex.modalFile)).arg(r.ranks.size()),
      QString::fromStdString(modalDataText(r.vehicle)));
  return true;
}

bool MainWindow::mixingLogicFlow() {
  if (!selectFilesFlow()) return false;
  DatasetSelectDialog pick(kFlightVehicleKeyword, QFileInfo(m_session->inpPath()).fileName(),
                           m_session->datasetTitles(kFlightVehicleKeyword), this);
  if (execDialog(&pick) != DatasetSelectDialog::Run) return false;
  const QString vehicle = pick.title();
  MixingLogicDialog dlg(this);
  if (execDialog(&dlg) != QDialog::Accepted) return false;
  const MixingDialogOptions opt = dlg.options();
  if (const std::string err = validationProblem(opt); !err.empty()) {
    m_prompter->showMessage(MessageKind::Error, dlg.windowTitle(), QString::fromStdString(err));
    return false;
  }
  // The dialog's choices become the core's mixing request for the chosen vehicle of the input
  // file (no dataset text is generated); the result is shown (K and its check) and saved only
  // after the user says so.
  MixingRequest request;
  request.title = "Mixing Logic " + opt.matrixName;
  request.vehicleTitle = vehicle.toStdString();
  request.options.matrixName = opt.matrixName;
  request.options.directions.clear();  // (the options' default is roll, pitch, yaw)
  for (const std::string& d : opt.directions())
    if (const auto dir = parseDirection(d)) request.options.directions.push_back(*dir);
  auto result = std::make_shared<std::optional<MixingLogic>>();
  return m_session->runJob(
      QString("Mixing Logic %1").arg(QString::fromStdString(opt.matrixName)),
      [request, result](RunContext& ctx) {
        MixingLogic mix;
        if (!buildMixingLogic(request, *ctx.inp, mix, *ctx.diag)) return false;
        const std::string summary = mixingLogicSummary(mix);
        ctx.logLine(summary.substr(0, summary.find('\n')));
        *result = std::move(mix);
        return true;
      },
      [this, result](bool ok) {
        if (!ok || !*result) return;
        const MixingLogic& m = **result;
        if (m_prompter->askYesNo(tr("Mixing Logic"),
                                 QString::fromStdString(mixingLogicSummary(m)) +
                                     tr("\nSave it in systems file %1 as matrix %2 (%3 x %4)?")
                                         .arg(QFileInfo(m_session->qdrPath()).fileName())
                                         .arg(QString::fromStdString(m.name))
                                         .arg(m.K.rows())
                                         .arg(m.K.cols())))
          m_session->saveMatrix(m.toNamedMatrix());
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
  if (const std::string err = validationProblem(o); !err.empty()) {
    m_prompter->showMessage(MessageKind::Error, dlg.windowTitle(), QString::fromStdString(err));
    return false;
  }
  MatlabExportSpec spec;
  spec.item = o.item == ExportMatlabOptions::Item::Matrix ? MatlabExportSpec::Item::Matrix
                                                          : MatlabExportSpec::Item::System;
  spec.name = o.name;
  const bool mfile = o.format == ExportMatlabOptions::Format::FunctionMFile;
  spec.format = mfile ? MatlabExportSpec::Format::MFile : MatlabExportSpec::Format::Ascii;
  spec.path = o.fileName + (mfile ? ".m" : ".mat");  // relative to the project folder
  {                                                  // Files the export would replace: ask first.
    QStringList existing;
    for (const std::string& t : matlabExportFiles(spec))
      if (QFileInfo::exists(QDir(m_session->projectDir()).filePath(QString::fromStdString(t))))
        existing << QFileInfo(QString::fromStdString(t)).fileName();
    if (!existing.isEmpty() &&
        m_session->askReplace(
            dlg.windowTitle(), existing.size() == 1 ? tr("File") : tr("Files"), existing.join(", "),
            tr("project folder %1").arg(QDir(m_session->projectDir()).dirName()), false) != 0)
      return false;
  }
  return m_session->runJob(
      QString("Export to Matlab: %1").arg(QString::fromStdString(o.fileName)),
      [spec](RunContext& ctx) {
        MatlabExportSpec s = spec;
        s.path = ctx.resolve(spec.path);
        s.source = std::filesystem::path(ctx.qdrPath).filename().string();
        s.nameWhere = {ctx.qdrPath, 0};
        const bool ok = exportToMatlab(*ctx.qdr, s, *ctx.diag);
        if (ok) {
          std::string files;
          for (const std::string& f : matlabExportFiles(spec))
            files += (files.empty() ? "" : ", ") + f;
          ctx.logLine(
              std::string(spec.item == MatlabExportSpec::Item::System ? "System '" : "Matrix '") +
              spec.name + "' exported to " + files);
        }
        return ok;
      });
}

bool MainWindow::transferFunctionsFlow() {
  if (!selectFilesFlow()) return false;
  DatasetSelectDialog pick(kTransferFunctionsKeyword, QFileInfo(m_session->inpPath()).fileName(),
                           m_session->datasetTitles(kTransferFunctionsKeyword), this);
  if (execDialog(&pick) != DatasetSelectDialog::Run) return false;
  const Dataset* ds = m_session->dataset(kTransferFunctionsKeyword, pick.title());
  if (!ds) return false;
  TfInterconnectionDialog dlg(m_session, *ds, this);
  execDialog(&dlg);
  return dlg.ranOk();
}

// Frequency Control Analysis. The configurations offered first are the FREQUENCY CONTROL
// ANALYSIS datasets of the project's input files (the current file's first), each run on the
// systems file of its input file; then "an open-loop system" of the current (or, for an
// overlay, another) systems file, preselecting the first system whose inputs and outputs pair
// up and warning when the chosen one does not. Legends are the configuration names (dataset
// Configuration Name, or system title). The numbers are the core's analyzeConfigurations.
bool MainWindow::frequencyAnalysisFlow() {
  if (m_session->qdrPath().isEmpty() && !selectFilesFlow()) return false;
  const QString what = tr("Frequency Control Analysis");
  struct Candidate {
    QString label;
    LoopAnalysisCase c;
  };
  std::vector<Candidate> candidates;
  {
    QStringList inps{QFileInfo(m_session->inpPath()).fileName()};
    for (const QString& f : m_session->inpFiles())
      if (!inps.contains(f)) inps << f;
    for (const QString& f : inps) {
      if (f.isEmpty()) continue;
      const bool current = f == QFileInfo(m_session->inpPath()).fileName();
      Diagnostics d;
      const InpFile other =
          current ? InpFile{}
                  : readInpFile(QDir(m_session->projectDir()).filePath(f).toStdString(), d);
      const InpFile& inp = current ? m_session->inp() : other;
      for (const Dataset* ds : inp.ofKeyword(kFrequencyAnalysisKeyword)) {
        LoopAnalysisSpec spec;
        Diagnostics pd;
        if (!parseLoopAnalysisSpec(*ds, spec, pd))
          continue;  // a broken dataset is reported when it runs
        const QString qdr =
            current ? QString()
                    : QDir(m_session->projectDir()).filePath(m_session->pairedQdrName(f));
        candidates.push_back({tr("%1: dataset '%2' of %3")
                                  .arg(QString::fromStdString(spec.configuration),
                                       QString::fromStdString(spec.title), f),
                              {spec, qdr.toStdString()}});
      }
    }
  }
  const int loops = 3;
  // An open-loop system of a systems file ("" = the current one): the choice preselects the first
  // system that looks like an open loop; a chosen one that does not is analysed only when confirmed.
  auto pickSystem = [&](const QString& qdrPath, LoopAnalysisCase& out) {
    QdrFile other;
    if (!qdrPath.isEmpty()) {
      Diagnostics d;
      other = QdrFile::load(qdrPath.toStdString(), d);
      if (d.hasErrors()) {
        m_prompter->showMessage(MessageKind::Error, what, tr("Cannot read %1.").arg(qdrPath),
                                QString::fromStdString(d.toString()));
        return false;
      }
    }
    const QdrFile& file = qdrPath.isEmpty() ? m_session->qdr() : other;
    const QString fileName =
        QFileInfo(qdrPath.isEmpty() ? m_session->qdrPath() : qdrPath).fileName();
    QStringList systems;
    int preselect = -1;
    for (const auto& t : file.systemTitles()) {
      if (preselect < 0 && openLoopPairingProblem(*file.findSystem(t), loops).empty())
        preselect = static_cast<int>(systems.size());
      systems << QString::fromStdString(t);
    }
    if (systems.isEmpty()) {
      m_prompter->showMessage(MessageKind::Warning, what,
                              tr("The systems file %1 has no systems").arg(fileName));
      return false;
    }
    const int i =
        m_prompter->choose(tr("Select a State-Space System from Quad File"),
                           tr("Open-loop system (loops: roll, pitch, yaw), from %1:").arg(fileName),
                           systems, std::max(preselect, 0));
    if (i < 0) return false;
    const std::string title = systems[i].toStdString();
    if (const std::string problem = openLoopPairingProblem(*file.findSystem(title), loops);
        !problem.empty())
      if (!m_prompter->askYesNo(what, tr("%1.\nAnalyse '%2' as an open loop anyway?")
                                          .arg(QString::fromStdString(problem), systems[i])))
        return false;
    out = {openLoopSpec(title, title), qdrPath.toStdString()};
    return true;
  };
  auto pickCase = [&](bool overlay, int preselect, LoopAnalysisCase& out) {
    const QString bySystem =
        tr("An open-loop system of %1").arg(QFileInfo(m_session->qdrPath()).fileName());
    const QString byFile = tr("An open-loop system of another systems file");
    if (candidates.empty() && !overlay) return pickSystem({}, out);
    QStringList options;
    for (const Candidate& c : candidates) options << c.label;
    options << bySystem << byFile;
    const int i = m_prompter->choose(
        what, overlay ? tr("Configuration to overlay:") : tr("Configuration to analyse:"), options,
        preselect);
    if (i < 0) return false;
    if (i < static_cast<int>(candidates.size())) {
      out = candidates[static_cast<size_t>(i)].c;
      return true;
    }
    if (options[i] == bySystem) return pickSystem({}, out);
    const auto path =
        m_prompter->pickFile(tr("Systems File of the Overlay"), FileMode::Open,
                             m_session->projectDir(), tr("Systems files (*.Qdr *.qdr)"));
    return path && pickSystem(*path, out);
  };
  std::vector<LoopAnalysisCase> cases(1);
  if (!pickCase(false, 0, cases[0])) return false;
  if (m_prompter->askYesNo(what,
                           tr("Overlay a second configuration (e.g. the engine-out vehicle)?"))) {
    // Preselected: the first dataset not yet chosen (the engine-out one beside the nominal).
    int next = static_cast<int>(candidates.size());
    for (size_t k = 0; k < candidates.size(); ++k)
      if (candidates[k].c.spec.title != cases[0].spec.title ||
          candidates[k].c.qdrPath != cases[0].qdrPath) {
        next = static_cast<int>(k);
        break;
      }
    LoopAnalysisCase overlay;
    if (pickCase(true, next, overlay)) cases.push_back(overlay);
  }
  // Two configurations of one name (the same title in two systems files) get their file names.
  if (cases.size() == 2 && cases[0].spec.configuration == cases[1].spec.configuration)
    for (LoopAnalysisCase& c : cases)
      c.spec.configuration +=
          " (" +
          QFileInfo(c.qdrPath.empty() ? m_session->qdrPath() : QString::fromStdString(c.qdrPath))
              .fileName()
              .toStdString() +
          ")";
  auto result = std::make_shared<std::vector<LoopAnalysisResult>>();
  const QString first = QString::fromStdString(cases[0].spec.configuration);
  return m_session->runJob(
      tr("Frequency Control Analysis: %1").arg(first),
      [cases, result](RunContext& ctx) {
        LoopAnalysisOptions o;
        o.sigmas = false;  // the pane shows loops and margins; singular values have their own flow
        o.progress = ctx.progress;
        *result = analyzeConfigurations(cases, *ctx.qdr, o);
        for (const LoopAnalysisResult& r : *result)
          for (const std::string& line : loopAnalysisLogLines(r)) ctx.logLine(line);
        return true;
      },
      [this, result, first](bool ok) {
        if (!ok) return;
        auto* pane = new FrequencyAnalysisPane(m_prompter, std::move(*result), this);
        m_tabs->setCurrentIndex(m_tabs->addTab(
            pane, resultTabTitle(tr("Analysis: %1").arg(first), m_session->qdrPath())));
        m_lastAnalysis = pane;
      });
}

bool MainWindow::sweepFlow() {
  const QString what = tr("Sweeps");
  QString path = m_session->inpPath();
  auto sweepTitles = [](const InpFile& f) {
    QStringList t;
    for (const Dataset* d : sweepDatasets(f)) t << QString::fromStdString(d->title);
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
                              tr("%1 has no ENGINE FAILURE SWEEP or DISPERSION ANALYSIS dataset")
                                  .arg(QFileInfo(path).fileName()),
                              QString::fromStdString(d.toString()));
      return false;
    }
  }
  const int i =
      m_prompter->choose(what, tr("Sweep dataset of %1:").arg(QFileInfo(path).fileName()), titles);
  if (i < 0) return false;
  const std::string title = titles[i].toStdString();
  // The rows go to the output folder of maxq-cli sweep, one line per finished row, so a
  // cancelled or killed run resumes from there.
  const std::string outDir = defaultSweepOutputDir(path.toStdString(), title);
  long total = 0;
  if (const long done = sweepRowsInDir(outDir, &total); done > 0) {
    const int c = m_prompter->choose(what,
                                     tr("%1 holds %2 of %3 rows of an earlier run of this sweep:")
                                         .arg(QString::fromStdString(outDir))
                                         .arg(done)
                                         .arg(total),
                                     {tr("Resume"), tr("Start over")});
    if (c < 0) return false;
    Diagnostics cd;
    if (c == 1 && !clearSweepDir(outDir, cd)) {
      m_prompter->showMessage(MessageKind::Error, what, QString::fromStdString(cd.toString()));
      return false;
    }
  }
  auto model = std::make_shared<SweepModel>();
  auto table = std::make_shared<SweepTable>();
  auto file = std::make_shared<InpFile>(std::move(inp));
  return m_session->runJob(
      what + ": " + titles[i],
      [model, table, file, title, outDir](RunContext& ctx) {
        const Dataset* ds = requireSweepDataset(*file, title, {}, *ctx.diag);
        if (!ds || !prepareSweep(*ds, *file, *model, *ctx.diag)) return false;
        SweepRunOptions opt;
        opt.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        opt.onRow = [&ctx](const SweepRow&, long done, long total) {
          return !ctx.progress ||
                 ctx.progress(static_cast<double>(done) / static_cast<double>(total),
                              std::to_string(done) + "/" + std::to_string(total) + " rows");
        };
        SweepDirResult res;
        if (!runSweepToDir(*model, outDir, opt, *table, res, *ctx.diag)) return false;
        ctx.logLine("Sweep '" + title + "': " + std::to_string(table->rows.size()) + " of " +
                    std::to_string(model->meta.rows) + " rows in " + outDir + " (" +
                    std::to_string(res.resumed) + " resumed, " + std::to_string(res.ran) +
                    " computed now" +
                    (res.dropped ? ", " + std::to_string(res.dropped) + " cut line(s) dropped"
                                 : std::string()) +
                    ")" + (res.cancelled ? "; cancelled: run the sweep again to resume" : ""));
        return true;
      },
      [this, model, table, t = titles[i]](bool ok) {
        if (!ok) return;
        auto* pane = new SweepPane(m_prompter, model, *table, this);
        m_tabs->setCurrentIndex(
            m_tabs->addTab(pane, resultTabTitle(tr("Sweep: %1").arg(t), m_session->inpPath())));
      });
}

std::vector<SystemSignals> MainWindow::systemSignals() const {
  std::vector<SystemSignals> out;
  for (const auto& t : m_session->qdr().systemTitles()) {
    const StateSpace* s = m_session->qdr().findSystem(t);
    if (!s) continue;
    SystemSignals x;
    x.title = QString::fromStdString(t);
    for (const Signal& g : s->inputs) {
      x.inputs << QString::fromStdString(g.name);
      x.inputLabels << QString::fromStdString(g.label());
    }
    for (const Signal& g : s->outputs) {
      x.outputs << QString::fromStdString(g.name);
      x.outputLabels << QString::fromStdString(g.label());
    }
    out.push_back(std::move(x));
  }
  return out;
}

namespace {
// Indices of `names` in `list`; false (with the message) when one is missing.
bool signalIndices(const std::vector<std::string>& names, const std::vector<Signal>& list,
                   const std::string& kind, const std::string& system, std::vector<int>& idx,
                   std::string& err) {
  for (const std::string& n : names) {
    const int k = findSignal(list, n);
    if (k < 0) {
      err = "'" + system + "' has no " + kind + " named '" + n + "'";
      return false;
    }
    idx.push_back(k);
  }
  return true;
}
std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : " ") + x;
  return s;
}
}  // namespace

bool MainWindow::resolveChannels(const QString& what, std::string err, const std::string& system,
                                 const std::vector<std::string>& inputs,
                                 const std::vector<std::string>& outputs, std::vector<int>& in,
                                 std::vector<int>& out) {
  const StateSpace* sys = m_session->qdr().findSystem(system);
  if (err.empty() && !sys) err = "no system '" + system + "' in the systems file";
  if (err.empty()) signalIndices(inputs, sys->inputs, "input", system, in, err);
  if (err.empty()) signalIndices(outputs, sys->outputs, "output", system, out, err);
  if (err.empty()) return true;
  m_prompter->showMessage(MessageKind::Error, what, QString::fromStdString(err));
  return false;
}

template <class Dialog, class Options>
std::optional<Options> MainWindow::responseDialogFlow(const QString& what, const Options& last,
                                                      std::vector<int>& in, std::vector<int>& out) {
  if (m_session->qdrPath().isEmpty() && !selectFilesFlow()) return std::nullopt;
  auto systems = systemSignals();
  if (systems.empty()) {
    m_prompter->showMessage(MessageKind::Warning, what,
                            tr("The systems file holds no state-space system."));
    return std::nullopt;
  }
  Dialog dlg(std::move(systems), this);
  dlg.setOptions(last);
  if (execDialog(&dlg) != QDialog::Accepted) return std::nullopt;
  std::string err;
  Options o = dlg.options(&err);
  if (!resolveChannels(what, err, o.system, o.inputs, o.outputs, in, out)) return std::nullopt;
  return o;
}

bool MainWindow::sigmaFlow() {
  std::vector<int> in, out;
  const auto chosen =
      responseDialogFlow<SigmaDialog>(tr("Closed-Loop Singular Values"), m_sigmaOptions, in, out);
  if (!chosen) return false;
  const SigmaOptions o = *chosen;
  m_sigmaOptions = o;
  const std::string label = joined(o.inputs) + " -> " + joined(o.outputs);
  auto result = std::make_shared<SigmaData>();
  return m_session->runJob(
      tr("Singular values: %1").arg(QString::fromStdString(o.system)),
      [o, in, out, result, label](RunContext& ctx) {
        const StateSpace* s = ctx.qdr->findSystem(o.system);
        if (!s) return false;
        if (ctx.progress)
          ctx.progress(0.1, "singular values on " + std::to_string(o.grid.points) + " frequencies");
        *result = sigma(selectOutputs(selectInputs(*s, in), out), o.grid.frequencies());
        ctx.logLine("singular values of '" + o.system + "' (" + label + "): peak " +
                    std::to_string(result->peak) + " at " + std::to_string(result->wPeak) +
                    " rad/s");
        return true;
      },
      [this, result, title = o.system, label](bool ok) {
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
  if (m_prompter->askYesNo(
          tr("Time Simulation"),
          tr("Overlay a run from another input file (e.g. the nominal vehicle)?"))) {
    auto path = m_prompter->pickFile(tr("Input File of the Overlay"), FileMode::Open,
                                     m_session->projectDir(), tr("Input files (*.Inp *.inp)"));
    if (path) {
      Diagnostics d;
      const InpFile other = readInpFile(path->toStdString(), d);
      QStringList titles;
      for (const Dataset* ds : other.ofKeyword(kSimulationKeyword))
        titles << QString::fromStdString(ds->title);
      const int j = titles.isEmpty()
                        ? -1
                        : m_prompter->choose(
                              tr("Time Simulation"),
                              tr("Overlay run from %1:").arg(QFileInfo(*path).fileName()), titles);
      if (titles.isEmpty())
        m_prompter->showMessage(
            MessageKind::Warning, tr("Time Simulation"),
            tr("%1 has no SIMULATION dataset; no overlay.").arg(QFileInfo(*path).fileName()));
      if (j >= 0) {
        auto name = m_prompter->getText(tr("Time Simulation"), tr("Legend name of the overlay:"),
                                        "nominal");
        const QFileInfo fi(*path);
        overlay = Overlay{path->toStdString(), defaultQdrPath(fi.absoluteFilePath().toStdString()),
                          titles[j].toStdString(), name ? name->toStdString() : "overlay"};
      }
    }
  }
  const std::string legend = QFileInfo(m_session->inpPath()).completeBaseName().toStdString();
  auto result = std::make_shared<SimResult>();
  auto overlayResult = std::make_shared<SimResult>();
  auto figures = std::make_shared<std::vector<SimFigure>>();
  return m_session->runJob(
      tr("Simulation: %1").arg(dlg.title()),
      [title, projectDir, result, overlay, overlayResult, figures](RunContext& ctx) {
        const Dataset* ds = ctx.inp->require(kSimulationKeyword, title, {}, *ctx.diag);
        if (!ds) return false;
        std::ostringstream log;
        bool ok = runSimulation(*ds, *ctx.qdr, projectDir, "", *ctx.diag, &log, result.get());
        std::istringstream lines(log.str());
        for (std::string l; std::getline(lines, l);) ctx.logLine(l);
        if (!ok) return false;
        Diagnostics quiet;  // the figure lines were checked by runSimulation
        simulationFigures(ds, result->columns, quiet, *figures);
        if (!overlay) return true;
        if (!simulateDatasetOf(overlay->inp, overlay->qdr, overlay->title, *overlayResult,
                               *ctx.diag))
          return false;
        ctx.logLine("overlay '" + overlay->title + "': " + std::to_string(overlayResult->t.size()) +
                    " rows");
        return true;
      },
      [this, result, overlayResult, overlay, title, legend, figures](bool ok) {
        if (!ok) return;
        std::vector<plot::NamedRun> runs{{legend, result.get()}};
        if (overlay) runs.push_back({overlay->legend, overlayResult.get()});
        int opened = 0;
        for (const SimFigure& fig : *figures) {
          const auto groups = plot::presentPanels(fig.panels, runs);
          if (groups.empty()) continue;
          openPlot(
              plot::timeHistorySpec(title, runs, groups),
              tr("Simulation %1: %2")
                  .arg(QString::fromStdString(fig.name).toLower(), QString::fromStdString(title)));
          ++opened;
        }
        if (opened) return;
        std::vector<plot::PanelGroup> groups;
        for (const Signal& c : result->columns)
          groups.push_back({c.name, "", {c.name}, 1.0, false});
        if (groups.size() > 6) groups.resize(6);
        openPlot(plot::timeHistorySpec(title, runs, groups),
                 tr("Simulation: %1").arg(QString::fromStdString(title)));
      });
}

bool MainWindow::trimFlow() {
  if (!selectFilesFlow()) return false;
  DatasetSelectDialog dlg("TRIM / STATIC PERFORMANCE ANALYSIS",
                          QFileInfo(m_session->inpPath()).fileName(),
                          m_session->datasetTitles(kTrimKeyword), this);
  if (execDialog(&dlg) != DatasetSelectDialog::Run) return false;
  const std::string title = dlg.title().toStdString();
  auto run = std::make_shared<TrimRun>();
  return m_session->runJob(
      tr("Trim: %1").arg(dlg.title()),
      [title, run](RunContext& ctx) {
        const Dataset* ds = ctx.inp->find(kTrimKeyword, title);
        if (!ds) {
          ctx.diag->error({}, "no TRIM / STATIC PERFORMANCE ANALYSIS dataset '" + title +
                                  "' in the input file");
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
        m_tabs->setCurrentIndex(
            m_tabs->addTab(pane, resultTabTitle(tr("Trim: %1").arg(QString::fromStdString(title)),
                                                m_session->inpPath())));
        if (run->trajectory.empty()) return;
        // Trim histories along the trajectory: gimbals, throttles, authority ratios.
        auto hist = std::make_shared<SimResult>();
        const auto& eff = run->point.effectors;
        const int n = static_cast<int>(run->trajectory.size()),
                  m = static_cast<int>(eff.size()) + 3;
        hist->t.resize(n);
        hist->y.resize(n, m);
        for (const auto& e : eff)
          hist->columns.push_back({e.name, e.kind == EffectorKind::Throttle ? "dT/T" : "deg"});
        for (const char* a : {"ratio_roll", "ratio_pitch", "ratio_yaw"})
          hist->columns.push_back({a, ""});
        for (int i = 0; i < n; ++i) {
          const TrimResult& r = run->trajectory[static_cast<size_t>(i)].result;
          hist->t(i) = run->trajectory[static_cast<size_t>(i)].time;
          for (size_t j = 0; j < r.effectors.size(); ++j)
            hist->y(i, static_cast<int>(j)) = r.effectors[j].displayValue();
          for (int k = 0; k < 3; ++k)
            hist->y(i, m - 3 + k) = std::isfinite(r.authority[static_cast<size_t>(k)].ratio)
                                        ? r.authority[static_cast<size_t>(k)].ratio
                                        : 0.0;
        }
        std::vector<plot::PanelGroup> groups(3);
        groups[0] = {"Pitch gimbal trim", "(deg)", {}, 1.0, false};
        groups[1] = {"Yaw gimbal and throttle trim", "(deg, dT/T)", {}, 1.0, false};
        groups[2] = {"Authority ratio (> 1: controllable)",
                     "",
                     {"ratio_roll", "ratio_pitch", "ratio_yaw"},
                     1.0,
                     false};
        for (const auto& e : eff)
          (e.kind == EffectorKind::PitchGimbal ? groups[0] : groups[1]).columns.push_back(e.name);
        openPlot(plot::timeHistorySpec(title, {{"trim", hist.get()}}, groups),
                 tr("Trim history: %1").arg(QString::fromStdString(title)));
      });
}

bool MainWindow::simulationFlow() {
  std::vector<int> in, out;
  const auto chosen = responseDialogFlow<StepResponseDialog>(tr("Closed-Loop Time Response"),
                                                             m_stepOptions, in, out);
  if (!chosen) return false;
  const StepResponseOptions o = *chosen;
  m_stepOptions = o;
  auto results = std::make_shared<std::vector<SimResult>>(o.inputs.size());
  return m_session->runJob(
      tr("Simulation: %1").arg(QString::fromStdString(o.system)),
      [o, results](RunContext& ctx) {
        const StateSpace* s = ctx.qdr->findSystem(o.system);
        if (!s) return false;
        try {
          *results = stepResponses(*s, o, ctx.progress);
        } catch (const MaxqError& e) {
          ctx.diag->warning({}, e.message());
          return false;
        }
        for (size_t k = 0; k < o.inputs.size(); ++k)
          ctx.logLine("simulated '" + o.system + "', step in " + o.inputs[k] + ", to t = " +
                      std::to_string(o.tEnd) + " s: " + std::to_string((*results)[k].t.size()) +
                      " rows, " + std::to_string((*results)[k].stats.steps) + " steps");
        return true;
      },
      [this, results, o](bool ok) {
        if (!ok) return;
        std::vector<plot::NamedRun> runs;
        for (size_t k = 0; k < o.inputs.size(); ++k)
          runs.push_back({"step in " + o.inputs[k], &(*results)[k]});
        // Stacked panels, one per output (like the Flixan example's figures 13.1 / 13.3), at most six.
        std::vector<plot::PanelGroup> groups;
        for (const Signal& c : results->front().columns)
          groups.push_back({c.name, c.label(), {c.name}, 1.0, false});
        if (groups.size() > 6) groups.resize(6);
        const std::string title = o.inputs.size() == 1 ? o.system + ": step in " + o.inputs.front()
                                                       : o.system + ": steps";
        openPlot(plot::timeHistorySpec(title, runs, groups),
                 tr("Simulation: %1").arg(QString::fromStdString(o.system)));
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
  // The modified marker: "Name.Inp *" while there are unsaved edits.
  connect(e, &InpEditor::modificationChanged, this, [this, e](bool modified) {
    const int i = m_tabs->indexOf(e);
    if (i >= 0) m_tabs->setTabText(i, QFileInfo(e->path()).fileName() + (modified ? " *" : ""));
  });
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
  m_tabs->setCurrentIndex(
      m_tabs->addTab(v, tr("Systems: %1").arg(QFileInfo(m_session->qdrPath()).fileName())));
  return v;
}

QString MainWindow::resultTabTitle(const QString& base, const QString& file) const {
  // The file the result comes from, then a number when the title is still taken.
  const QString name = QFileInfo(file).fileName();
  const QString withFile =
      name.isEmpty() || base.contains(name) ? base : tr("%1 [%2]").arg(base, name);
  auto taken = [this](const QString& t) {
    for (int i = 0; i < m_tabs->count(); ++i)
      if (m_tabs->tabText(i) == t) return true;
    return false;
  };
  QString title = withFile;
  for (int k = 2; taken(title); ++k) title = tr("%1 (%2)").arg(withFile).arg(k);
  return title;
}

PlotPane* MainWindow::openPlot(const plot::PlotSpec& spec, const QString& tabTitle) {
  auto* pane = new PlotPane(m_prompter, this);
  pane->setSpec(spec);
  m_tabs->setCurrentIndex(m_tabs->addTab(pane, resultTabTitle(tabTitle, m_session->qdrPath())));
  return pane;
}

}  // namespace maxq::gui
