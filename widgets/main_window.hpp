// The MaxQ main window: the original program's menu bar (Utilities, File Management, Program
// Functions, View Quad, Help Files) on top of one Session; a tab area for editors, the systems
// file viewer and plot panes; a diagnostics pane (double-click opens the input-file editor at the
// line); settings (last project folder, geometry, dock state, recent files) in QSettings.
//
// Every modal dialog is shown through execDialog(); tests install a dialog hook that fills the
// dialog and closes it instead of exec(), and answer the message boxes with a ScriptedPrompter.
#pragma once

#include <QMainWindow>
#include <functional>
#include <memory>

#include "plot/plot_spec.hpp"
#include "response_dialogs.hpp"

class QDialog;
class QDockWidget;
class QLabel;
class QListWidget;
class QMenu;
class QProgressBar;
class QTabWidget;

namespace maxq::gui {

class FrequencyAnalysisPane;
class InpEditor;
class PlotPane;
class Prompter;
class QdrViewer;
class Session;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  // `prompter` null = message boxes (WidgetPrompter). `restoreSettings` false skips QSettings
  // (tests), and no project is opened until openProject().
  explicit MainWindow(QWidget* parent = nullptr, Prompter* prompter = nullptr,
                      bool restoreSettings = true);
  ~MainWindow() override;

  Session* session() const { return m_session; }
  QTabWidget* tabs() const { return m_tabs; }
  // The Diagnostics dock: the last run's messages under a header row naming the run and its time
  // (row 0); hidden while there is nothing to show, reopened when a run fails.
  QListWidget* diagnosticsList() const { return m_diagList; }
  QDockWidget* diagnosticsDock() const { return m_diagDock; }
  QAction* action(const QString& objectName) const;  // menu actions by objectName

  using DialogHook = std::function<int(QDialog*)>;  // returns the dialog result
  void setDialogHook(DialogHook hook) { m_dialogHook = std::move(hook); }
  int execDialog(QDialog* dialog);

  bool openProject(const QString& dir);
  QStringList recentFiles() const { return m_recent; }

  // ---- the flows of the menus (public so tests drive them) ----
  // "Select Input and System Filenames"; true when files were chosen ("Process Files").
  bool selectFilesFlow();
  // Files, then "Select a Set of Data from Input File" for `keyword`, then run it.
  bool runProgramFlow(const QString& keyword, const QString& kindLabel);
  bool mixingLogicFlow();
  // Flight Vehicle/Spacecraft Modeling Tools > Flex Mode Selection: picks a flexible vehicle
  // dataset, shows the core's mode ranking (project/flex_selection.hpp) and, when the user types a
  // new selection, saves it into the vehicle's Mode Selection line and reloads the input file.
  bool flexModeSelectionFlow();
  // ... > Modal Data Viewer: the modal data of a flexible vehicle dataset as the vehicle sees them
  // (mode table; shapes at the gimbals, tanks and sensors), from the core's modalDataText().
  bool modalDataViewerFlow();
  bool exportMatlabFlow();
  bool transferFunctionsFlow();
  bool frequencyAnalysisFlow();
  // Program Functions > Frequency Control Analysis > Closed-Loop Time Response: one dialog
  // (StepResponseDialog: system, inputs to step, outputs, amplitude, tEnd, dt), then one core
  // simulate() run per chosen input on the worker; a plot pane of the chosen outputs (at most six
  // panels), one curve per run. The dialog starts from the last options.
  bool simulationFlow();
  // Program Functions > Frequency Control Analysis > Time Simulation (Simulation Data Sets): picks
  // a SIMULATION dataset of the current input file, runs it on the worker (writing its Output
  // File like the batch does) and opens the Flixan example's figures 13.1 and 13.3 as two plot panes (or,
  // when the run records none of their signals, one pane of up to six recorded signals).
  bool timeSimulationFlow();
  // Singular values of a closed-loop system from chosen inputs to chosen outputs (e.g. gust to
  // alpha and beta, attitude command to attitude): one dialog (SigmaDialog: system, inputs,
  // outputs, wmin, wmax, points; default logspace(-4, 2.5, 25000)), then the core's sigma() on
  // the worker. The dialog starts from the last options.
  bool sigmaFlow();
  // The system list handed to the two dialogs above.
  std::vector<SystemSignals> systemSignals() const;
  // The chosen system's input and output positions for a response dialog's choice; `err` is the
  // dialog's own complaint ("" when none). Shows the error (titled `what`) and returns false.
  bool resolveChannels(const QString& what, std::string err, const std::string& system,
                       const std::vector<std::string>& inputs,
                       const std::vector<std::string>& outputs, std::vector<int>& in,
                       std::vector<int>& out);
  // The shared start of the two response flows: a systems file (asked for when none is open), a
  // system with signals, the dialog (`Dialog`, started from `last`), the chosen channels
  // resolved into `in` / `out`. The accepted options, or nothing when the user cancelled or a
  // message (titled `what`) said what is missing.
  template <class Dialog, class Options>
  std::optional<Options> responseDialogFlow(const QString& what, const Options& last,
                                            std::vector<int>& in, std::vector<int>& out);
  // Program Functions > Flight Vehicle/Spacecraft Modeling Tools > Trim/ Static Performance
  // Analysis: picks a TRIM dataset of the current input file, trims on the worker and opens the
  // results pane (TrimPane), plus the trim histories when the dataset has a trajectory table.
  bool trimFlow();
  // Program Functions > Frequency Control Analysis > Sweeps: picks an ENGINE FAILURE SWEEP or
  // DISPERSION ANALYSIS dataset of the current input file (or of a chosen .Inp when it has
  // none), runs every row on the worker (all cores; progress, cancel) and opens a SweepPane.
  bool sweepFlow();
  class FrequencyAnalysisPane* lastAnalysis() const {
    return m_lastAnalysis;
  }
  InpEditor* openInputEditor(const QString& path = {}, int line = 0);
  QdrViewer* openQdrViewer();
  PlotPane* openPlot(const plot::PlotSpec& spec, const QString& tabTitle);
  void openDiagnostic(int row);
  // A result tab's title: `base` with the name of the file it comes from ("Analysis: X
  // [Multi-Eng-RLB.Qdr]"), numbered "(2)", "(3)" when a tab already has it.
  QString resultTabTitle(const QString& base, const QString& file) const;
  // Help > About: the version, the libraries with their versions, the licence.
  static QString aboutText();

 protected:
  void closeEvent(class QCloseEvent* event) override;

 private:
  void buildMenus();
  void refreshDiagnostics();
  void addRecent(const QString& path);
  void updateRecentMenu();
  void saveSettings();
  void updateTitle();

  std::unique_ptr<Prompter> m_ownPrompter;
  Prompter* m_prompter;
  Session* m_session;
  QTabWidget* m_tabs;
  QListWidget* m_diagList;
  QLabel* m_welcome = nullptr;
  QDockWidget* m_diagDock = nullptr;
  QProgressBar* m_progress;
  QMenu* m_recentMenu = nullptr;
  QStringList m_recent;
  bool m_useSettings;
  DialogHook m_dialogHook;
  SigmaOptions m_sigmaOptions;
  StepResponseOptions m_stepOptions;
  class FrequencyAnalysisPane* m_lastAnalysis = nullptr;
};

}  // namespace maxq::gui
