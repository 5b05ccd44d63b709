#include "session.hpp"

#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QSettings>
#include <QThread>
#include <QTime>
#include <sstream>
#include <streambuf>

#include "project/batch.hpp"
#include "prompter.hpp"

namespace maxq::gui {

namespace {

// An ostream buffer that hands every complete line to a callback (the worker's log -> signal).
class LineBuf : public std::streambuf {
 public:
  explicit LineBuf(std::function<void(const std::string&)> sink) : m_sink(std::move(sink)) {}
  ~LineBuf() override { flushLine(); }
  void flushLine() {
    if (!m_line.empty()) m_sink(m_line);
    m_line.clear();
  }

 protected:
  int overflow(int ch) override {
    if (ch == traits_type::eof()) return 0;
    if (ch == '\n')
      flushLine();
    else
      m_line += static_cast<char>(ch);
    return ch;
  }

 private:
  std::function<void(const std::string&)> m_sink;
  std::string m_line;
};

QStringList filesWithSuffix(const QString& dir, const QString& suffix) {
  QStringList out;
  if (dir.isEmpty()) return out;
  for (const QFileInfo& fi : QDir(dir).entryInfoList(QDir::Files, QDir::Name | QDir::IgnoreCase))
    if (fi.suffix().compare(suffix, Qt::CaseInsensitive) == 0) out << fi.fileName();
  return out;
}

}  // namespace

Session::Session(Prompter* prompter, QObject* parent) : QObject(parent), m_prompter(prompter) {}

Session::~Session() {
  if (m_thread) {
    m_cancel = true;
    m_thread->wait();
  }
}

bool Session::openProject(const QString& dir) {
  QFileInfo fi(dir);
  if (!fi.isDir()) {
    if (m_prompter)
      m_prompter->showMessage(MessageKind::Error, tr("Project Folder"),
                              tr("'%1' is not a folder").arg(dir));
    return false;
  }
  m_projectDir = fi.absoluteFilePath();
  m_modalFile = QSettings(projectStateFile(m_projectDir), QSettings::IniFormat)
                    .value("files/modal")
                    .toString();
  m_inpPath.clear();
  m_qdrPath.clear();
  m_inp = InpFile{};
  m_qdr = QdrFile{};
  const QStringList inps = inpFiles(), qdrs = qdrFiles();
  emit projectChanged();
  QString inpName = inps.isEmpty() ? QString() : inps.front();
  QString qdrName;
  if (!inpName.isEmpty()) {
    // The systems file of the same stem when present (Multi-Eng-RLB.Inp -> Multi-Eng-RLB.Qdr).
    qdrName = pairedQdrName(inpName);
  } else if (!qdrs.isEmpty()) {
    qdrName = qdrs.front();
  }
  if (!inpName.isEmpty() || !qdrName.isEmpty()) return selectFiles(inpName, qdrName);
  return true;
}

QStringList Session::inpFiles() const { return filesWithSuffix(m_projectDir, "inp"); }
QStringList Session::qdrFiles() const { return filesWithSuffix(m_projectDir, "qdr"); }

QString pairedQdrName(const QString& dir, const QString& inpName) {
  const bool absolute = QFileInfo(inpName).isAbsolute();
  const QString inp = absolute ? inpName : QDir(dir).filePath(inpName);
  const QString qdr = QString::fromStdString(defaultQdrPath(inp.toStdString()));
  return absolute ? qdr : QFileInfo(qdr).fileName();
}

QString Session::pairedQdrName(const QString& inpName) const {
  return maxq::gui::pairedQdrName(m_projectDir, inpName);
}

QString Session::resolvePath(const QString& name) const {
  if (name.isEmpty()) return {};
  if (QFileInfo(name).isAbsolute()) return name;
  return QDir(m_projectDir).filePath(name);
}

bool Session::selectFiles(const QString& inpName, const QString& qdrName) {
  if (m_busy) return false;
  m_inpPath = resolvePath(inpName);
  m_qdrPath = resolvePath(qdrName);
  m_diag.clear();
  m_diagSource =
      tr("Reading %1, %2")
          .arg(QFileInfo(m_inpPath).fileName(), QTime::currentTime().toString("HH:mm:ss"));
  const bool a = reloadInp();
  const bool b = reloadQdr();
  return a && b;
}

bool Session::reloadInp() {
  if (m_busy) return false;
  m_inp = InpFile{};
  bool ok = true;
  if (!m_inpPath.isEmpty()) {
    Diagnostics d;
    m_inp = readInpFile(m_inpPath.toStdString(), d);
    ok = !d.hasErrors();
    m_diag.append(d);
    emit diagnosticsChanged();
  }
  m_inp.selectedModalFile = modalPath().toStdString();
  emit inpChanged();
  return ok;
}

QString Session::projectStateFile(const QString& dir) {
  return QDir(dir).filePath("maxq-project.ini");
}

void Session::setModalFile(const QString& name) {
  m_modalFile = name.trimmed();
  m_inp.selectedModalFile = modalPath().toStdString();
  if (m_projectDir.isEmpty()) return;
  QSettings s(projectStateFile(m_projectDir), QSettings::IniFormat);
  if (m_modalFile.isEmpty())
    s.remove("files/modal");
  else
    s.setValue("files/modal", m_modalFile);
  s.sync();  // a read-only project folder (the installed example) keeps it for this session only
}

bool Session::reloadQdr() {
  if (m_busy) return false;
  m_qdr = QdrFile{};
  bool ok = true;
  if (!m_qdrPath.isEmpty()) {
    Diagnostics d;
    m_qdr = QdrFile::load(m_qdrPath.toStdString(), d);
    ok = !d.hasErrors();
    m_diag.append(d);
    emit diagnosticsChanged();
  }
  emit qdrChanged();
  return ok;
}

QStringList Session::datasetTitles(const QString& keyword) const {
  QStringList out;
  const std::string kw = keyword.toUpper().toStdString();
  for (const Dataset& d : m_inp.datasets)
    if (kw.empty() || d.keyword == kw) out << QString::fromStdString(d.title);
  return out;
}

const Dataset* Session::dataset(const QString& keyword, const QString& title) const {
  if (keyword.isEmpty()) return m_inp.findByTitle(title.toStdString());
  return m_inp.find(keyword.toUpper().toStdString(), title.toStdString());
}

QString Session::programName(const QString& keyword) {
  if (const DatasetKind* p = findDatasetKind(keyword.toUpper().toStdString()))
    return QString::fromUtf8(p->programName);
  return {};
}

void Session::clearDiagnostics() {
  m_diag.clear();
  m_diagSource.clear();
  emit diagnosticsChanged();
}

bool Session::waitForIdle(int timeoutMs) {
  QElapsedTimer timer;
  timer.start();
  while (m_busy) {
    if (timer.elapsed() > timeoutMs) return false;
    QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    QThread::msleep(1);
  }
  return true;
}

int Session::askReplace(const QString& dialogTitle, const QString& kind, const QString& name,
                        const QString& where, bool offerRename) const {
  if (!m_prompter) return -1;
  QStringList options{tr("Replace")};
  if (offerRename) options << tr("Save under another name");
  options << tr("Cancel");
  const int c = m_prompter->choose(
      dialogTitle,
      tr("%1 '%2' is already in %3.\nReplace it%4?")
          .arg(kind, name, where, offerRename ? tr(", or save it under another name") : QString()),
      options, 0);
  if (c == 0) return 0;
  if (offerRename && c == 1) return 1;
  return -1;
}

bool Session::askOverwriteOnMainThread(const std::string& kind, const std::string& title) {
  bool answer = false;
  auto ask = [&] {
    QString k = QString::fromStdString(kind);
    if (!k.isEmpty()) k[0] = k[0].toUpper();
    answer = askReplace(tr("Replace?"), k, QString::fromStdString(title),
                        tr("systems file %1").arg(QFileInfo(m_qdrPath).fileName()), false) == 0;
  };
  if (QThread::currentThread() == thread())
    ask();
  else
    QMetaObject::invokeMethod(this, ask, Qt::BlockingQueuedConnection);
  return answer;
}

bool Session::runDataset(const QString& keyword, const QString& title, bool overwrite) {
  const Dataset* ds = dataset(keyword, title);
  if (!ds) {
    Diagnostic d;
    d.where = {m_inpPath.toStdString(), 0};
    d.message = "no dataset '" + title.toStdString() + "'" +
                (keyword.isEmpty() ? std::string() : " of kind '" + keyword.toStdString() + "'") +
                " in the input file";
    m_diag.add(d);
    emit diagnosticsChanged();
    if (m_prompter)
      m_prompter->showMessage(MessageKind::Error, tr("Run Input Set"),
                              QString::fromStdString(d.format()));
    return false;
  }
  const std::string kw = ds->keyword, t = ds->title;
  return runJob(QString::fromStdString(t), [kw, t, overwrite](RunContext& ctx) {
    const Dataset* d = ctx.inp->find(kw, t);
    ctx.overwrite = overwrite;
    return d && maxq::runDataset(*d, ctx);
  });
}

bool Session::runJob(const QString& name, Job job, std::function<void(bool)> done) {
  if (m_busy) {
    if (m_prompter)
      m_prompter->showMessage(MessageKind::Warning, tr("Busy"),
                              tr("'%1' cannot start: another run is in progress").arg(name));
    return false;
  }
  m_busy = true;
  m_cancel = false;
  // A run's diagnostics are its own: the previous run's are cleared, and the pane's header names
  // this run and its start time.
  m_diag.clear();
  m_lastFailure.clear();
  m_diagSource = QString("%1, %2").arg(name, QTime::currentTime().toString("HH:mm:ss"));
  emit diagnosticsChanged();
  emit busyChanged(true);
  auto inp = std::make_shared<InpFile>(m_inp);
  auto qdr = std::make_shared<QdrFile>(m_qdr);
  auto diag = std::make_shared<Diagnostics>();
  const std::string qdrPath = m_qdrPath.toStdString();
  const std::string projectDir = m_projectDir.toStdString();
  const std::string before = m_qdr.toText();
  const bool allowOutside = m_allowOutsideProject;
  m_log += QString("---- %1\n").arg(name);
  emit logText(QString("---- %1").arg(name));

  m_thread = QThread::create([this, name, job = std::move(job), done = std::move(done), inp, qdr,
                              diag, qdrPath, projectDir, before, allowOutside]() mutable {
    LineBuf buf([this](const std::string& line) {
      const QString text = QString::fromStdString(line);
      QMetaObject::invokeMethod(
          this,
          [this, text] {
            m_log += text + "\n";
            emit logText(text);
          },
          Qt::QueuedConnection);
    });
    std::ostream log(&buf);
    RunContext ctx;
    ctx.inp = inp.get();
    ctx.qdr = qdr.get();
    ctx.qdrPath = qdrPath;
    ctx.projectDir = projectDir;
    ctx.allowOutsideProject = allowOutside;
    ctx.diag = diag.get();
    ctx.log = &log;
    ctx.askOverwrite = [this](const std::string& kind, const std::string& title) {
      return askOverwriteOnMainThread(kind, title);
    };
    ctx.progress = [this](double fraction, const std::string& what) {
      const QString w = QString::fromStdString(what);
      QMetaObject::invokeMethod(
          this, [this, fraction, w] { emit progress(fraction, w); }, Qt::QueuedConnection);
      return !m_cancel.load();
    };
    bool ok = false;
    try {
      ok = job(ctx);
      if (m_cancel.load()) {
        diag->warning({}, "run '" + name.toStdString() + "' cancelled");
        ok = false;
      }
    } catch (const MaxqError& e) {
      diag->add(e.toDiagnostic());
    } catch (const std::exception& e) {
      diag->error({}, std::string("internal error in '") + name.toStdString() + "': " + e.what());
    }
    if (!ok && !diag->hasErrors() && !m_cancel.load())
      diag->error({}, "run '" + name.toStdString() + "' failed");
    buf.flushLine();
    const bool modified = qdr->toText() != before;
    QMetaObject::invokeMethod(
        this, [=, this] { finishJob(ok, name, modified, qdr, diag, done); }, Qt::QueuedConnection);
  });
  connect(m_thread, &QThread::finished, m_thread, &QObject::deleteLater);
  m_thread->start();
  return true;
}

void Session::finishJob(bool ok, const QString& name, bool qdrModified,
                        std::shared_ptr<QdrFile> qdr, std::shared_ptr<Diagnostics> diag,
                        std::function<void(bool)> done) {
  if (m_thread) {
    m_thread->wait();
    m_thread = nullptr;
  }
  m_diag.append(*diag);
  if (qdrModified) {
    m_qdr = *qdr;
    if (!m_qdrPath.isEmpty()) {
      Diagnostics d;
      if (!m_qdr.save(m_qdrPath.toStdString(), d)) ok = false;
      m_diag.append(d);
    }
  }
  m_busy = false;
  emit diagnosticsChanged();
  if (qdrModified) emit qdrChanged();
  emit busyChanged(false);
  if (!ok) {
    // The reason, for the status bar and the run log (the dock may be closed).
    for (Severity sev : {Severity::Error, Severity::Warning})
      for (const Diagnostic& d : m_diag.all())
        if (m_lastFailure.isEmpty() && d.severity == sev)
          m_lastFailure = QString::fromStdString(d.format());
    if (m_lastFailure.isEmpty()) m_lastFailure = tr("no reason was reported");
  }
  const QString summary =
      ok ? tr("%1: done").arg(name) : tr("%1: failed: %2").arg(name, m_lastFailure);
  m_log += summary + "\n";
  emit logText(summary);
  if (done) done(ok);
  emit runFinished(ok, name);
}

QString Session::uniqueName(const QString& base, bool system) const {
  for (int i = 2;; ++i) {
    const QString candidate = QString("%1 (%2)").arg(base).arg(i);
    const bool taken = system ? m_qdr.findSystem(candidate.toStdString()) != nullptr
                              : m_qdr.findMatrix(candidate.toStdString()) != nullptr;
    if (!taken) return candidate;
  }
}

bool Session::saveSystem(StateSpace system) {
  if (m_busy) return false;
  QString title = QString::fromStdString(system.title);
  while (m_qdr.findSystem(title.toStdString())) {
    const int c = askReplace(tr("Save System"), tr("System"), title,
                             tr("systems file %1").arg(QFileInfo(m_qdrPath).fileName()), true);
    if (c == 0) break;
    if (c != 1) return false;
    auto name =
        m_prompter->getText(tr("Save System"), tr("New system title:"), uniqueName(title, true));
    if (!name || name->trimmed().isEmpty()) return false;
    title = name->trimmed();
  }
  system.title = title.toStdString();
  m_qdr.putSystem(std::move(system), true);
  return saveQdr();
}

bool Session::saveMatrix(NamedMatrix matrix) {
  if (m_busy) return false;
  QString name = QString::fromStdString(matrix.name);
  while (m_qdr.findMatrix(name.toStdString())) {
    const int c = askReplace(tr("Save Matrix"), tr("Matrix"), name,
                             tr("systems file %1").arg(QFileInfo(m_qdrPath).fileName()), true);
    if (c == 0) break;
    if (c != 1) return false;
    auto n = m_prompter->getText(tr("Save Matrix"), tr("New matrix name:"), name + "_2");
    if (!n || n->trimmed().isEmpty()) return false;
    name = n->trimmed();
  }
  matrix.name = name.toStdString();
  m_qdr.putMatrix(std::move(matrix), true);
  return saveQdr();
}

bool Session::saveQdr() {
  if (m_qdrPath.isEmpty()) {
    if (m_prompter)
      m_prompter->showMessage(MessageKind::Error, tr("Save"),
                              tr("No systems file (.Qdr) is selected"));
    return false;
  }
  Diagnostics d;
  const bool ok = m_qdr.save(m_qdrPath.toStdString(), d);
  m_diag.append(d);
  emit diagnosticsChanged();
  emit qdrChanged();
  return ok;
}

}  // namespace maxq::gui
