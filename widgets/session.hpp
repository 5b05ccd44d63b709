// Session: the one Qt-side object that owns the user's state (project folder, current input file
// .Inp and systems file .Qdr, diagnostics) and runs core calls on a worker thread.
//
//   QAction -> Dialog (edits a copy of an options struct) -> Session::runDataset / runJob
//           <- Session emits progress(...), logText(...), runFinished(...), qdrChanged()
//
// A job runs on its own thread with a private copy of the systems file and its own Diagnostics;
// when it ends, the main thread takes the copy back (and saves it when the job changed it), merges
// the diagnostics and emits the signals. While a job runs, the Session refuses a second one.
// Questions a job asks (replace an existing system?) are answered through the Prompter on the
// main thread; the worker waits for the answer. cancel() makes the next progress callback return
// false. Core exceptions (MaxqError) are caught here and become diagnostics: widget code has no
// other try.
#pragma once

#include <QObject>
#include <QString>
#include <QStringList>
#include <atomic>
#include <functional>
#include <memory>

#include "common/diagnostics.hpp"
#include "io/inp_file.hpp"
#include "io/qdr_file.hpp"
#include "project/run_context.hpp"

class QThread;

namespace maxq::gui {

class Prompter;

// The systems file of input file `inpName` (a name in folder `dir`, or an absolute path), by
// the core's rule (project/batch.hpp defaultQdrPath): a file name, or a path when `inpName` is one.
QString pairedQdrName(const QString& dir, const QString& inpName);

class Session : public QObject {
  Q_OBJECT
 public:
  explicit Session(Prompter* prompter, QObject* parent = nullptr);
  ~Session() override;

  Prompter* prompter() const { return m_prompter; }
  void setPrompter(Prompter* p) { m_prompter = p; }

  // ---- project folder and files ----
  // Chooses the folder; the first .Inp and .Qdr found (alphabetically) become current.
  bool openProject(const QString& dir);
  QString projectDir() const { return m_projectDir; }
  QStringList inpFiles() const;  // file names (not paths) in the project folder, sorted
  QStringList qdrFiles() const;
  // The systems file that belongs to input file `inpName` (a name in the project folder or a
  // path): the core's rule, project/batch.hpp defaultQdrPath (the .Qdr of the same stem in its
  // folder, any case, else "<stem>.Qdr", what its batch writes). A file name when `inpName` is one.
  QString pairedQdrName(const QString& inpName) const;
  // Makes `inpName` / `qdrName` (names in the project folder, or absolute paths) current and
  // loads them. A missing .Qdr is fine (it is created on the first save). Diagnostics of the load
  // replace the current ones.
  bool selectFiles(const QString& inpName, const QString& qdrName);
  bool reloadInp();
  bool reloadQdr();
  // The project's modal-data file (a name relative to the project folder, or an absolute path;
  // empty = none): vehicle datasets whose "Modal Data File" is '*' read it (InpFile::
  // selectedModalFile of every run). Remembered with the project in <project>/maxq-project.ini
  // (key files/modal), read back by openProject. Reloads nothing; takes effect on the next run.
  void setModalFile(const QString& name);
  QString modalFile() const { return m_modalFile; }
  QString modalPath() const { return resolvePath(m_modalFile); }
  static QString projectStateFile(const QString& dir);
  QString inpPath() const { return m_inpPath; }
  QString qdrPath() const { return m_qdrPath; }
  const InpFile& inp() const { return m_inp; }
  const QdrFile& qdr() const { return m_qdr; }
  // Titles of the datasets of `keyword` in the current input file (all when keyword is empty).
  QStringList datasetTitles(const QString& keyword = {}) const;
  const Dataset* dataset(const QString& keyword, const QString& title) const;
  // The processor name for a keyword ("Flight Vehicle State-Space"), or "" when none is known.
  static QString programName(const QString& keyword);

  // ---- diagnostics ----
  // The diagnostics of the last run (a run starts with none: they never mix with the previous
  // run's), or of the last file load when no run followed it.
  const Diagnostics& diagnostics() const { return m_diag; }
  // What the diagnostics belong to: "<run name>, <HH:mm:ss>" for a run, "" for a file load.
  QString diagnosticsSource() const { return m_diagSource; }
  // Why the last run failed: its first error (or warning) message, "" when it did not fail.
  QString lastFailure() const { return m_lastFailure; }
  void clearDiagnostics();
  QString logTextSoFar() const { return m_log; }

  // ---- running core calls ----
  bool isBusy() const { return m_busy; }
  // The path policy's opt-in (docs/limits.md; the CLI's --allow-outside-project): files named in
  // datasets may leave the project folder. Off by default; passed to every run's RunContext.
  void setAllowOutsideProject(bool allow) { m_allowOutsideProject = allow; }
  bool allowOutsideProject() const { return m_allowOutsideProject; }
  void cancel() { m_cancel = true; }
  // Waits (processing events) until the running job ends; false on timeout.
  bool waitForIdle(int timeoutMs = 60000);

  // Runs one dataset of the current input file through its processor (core runDataset).
  // overwrite = replace same-title entries without asking; otherwise the Prompter is asked.
  bool runDataset(const QString& keyword, const QString& title, bool overwrite = false);
  // Runs any core call on the worker. `job` gets a RunContext on the worker's copy of the systems
  // file; return false for failure (with diagnostics). `done` (optional) runs on the main thread
  // after the results were merged, with the job's success flag.
  using Job = std::function<bool(RunContext& ctx)>;
  bool runJob(const QString& name, Job job, std::function<void(bool ok)> done = {});

  // Saves a system / matrix produced by a dialog. When the title exists the Prompter offers
  // "Replace", "Save under another name" (asks for the name) or "Cancel". Saves the file.
  bool saveSystem(StateSpace system);
  // The one "already exists" question of the workbench (saving a system or matrix, a processor
  // run replacing an entry, an export replacing a file): "<kind> '<name>' is already in <where>.
  // Replace it?" with the options "Replace", ("Save under another name",) "Cancel". Returns 0 to
  // replace, 1 for another name, -1 to cancel (also without a Prompter).
  int askReplace(const QString& dialogTitle, const QString& kind, const QString& name,
                 const QString& where, bool offerRename) const;
  bool saveMatrix(NamedMatrix matrix);
  bool saveQdr();

 signals:
  void projectChanged();
  void inpChanged();
  void qdrChanged();
  void diagnosticsChanged();
  void busyChanged(bool busy);
  void progress(double fraction, const QString& what);
  void logText(const QString& text);
  void runFinished(bool ok, const QString& name);

 private:
  QString resolvePath(const QString& name) const;
  bool askOverwriteOnMainThread(const std::string& kind, const std::string& title);
  void finishJob(bool ok, const QString& name, bool qdrModified, std::shared_ptr<QdrFile> qdr,
                 std::shared_ptr<Diagnostics> diag, std::function<void(bool)> done);
  QString uniqueName(const QString& base, bool system) const;

  Prompter* m_prompter;
  QString m_projectDir, m_inpPath, m_qdrPath, m_log, m_diagSource, m_lastFailure, m_modalFile;
  InpFile m_inp;
  QdrFile m_qdr;
  Diagnostics m_diag;
  bool m_busy = false;
  bool m_allowOutsideProject = false;
  std::atomic<bool> m_cancel{false};
  QThread* m_thread = nullptr;
};

}  // namespace maxq::gui
