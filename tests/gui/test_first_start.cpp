// First start of the workbench (issue: the example inside the source tree or the read-only
// installed folder must not be written into): with a scratch HOME and XDG folders, a MainWindow
// that restores its settings copies the bundled example into Documents/MaxQ/multi-engine-rlb and
// opens the copy; later starts reopen the remembered folder, keep the user's edits in the copy,
// follow XDG_DOCUMENTS_DIR, and report a copy that cannot be made; a read-only folder opened
// later is opened as the user's copy (after a yes). QtTest, offscreen.
#include <QDir>
#include <QDirIterator>
#include <QFileInfo>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QtTest/QtTest>

#include "project/project_folder.hpp"
#include "first_start.hpp"
#include "main_window.hpp"
#include "prompter.hpp"
#include "session.hpp"
#include "test_support.hpp"

using namespace maxq::gui;

namespace {

// Relative path -> contents of every file under `dir`.
QMap<QString, QByteArray> snapshot(const QString& dir) {
  QMap<QString, QByteArray> files;
  QDirIterator it(dir, QDir::Files | QDir::Hidden, QDirIterator::Subdirectories);
  while (it.hasNext()) {
    const QString path = it.next();
    QFile f(path);
    if (f.open(QIODevice::ReadOnly)) files.insert(QDir(dir).relativeFilePath(path), f.readAll());
  }
  return files;
}

QString canonical(const QString& p) { return QFileInfo(p).canonicalFilePath(); }

// The part of a snapshot that a copy of the bundled example holds (maxq::isBundledExampleFile):
// a source-tree example folder may also hold the outputs of earlier runs.
QMap<QString, QByteArray> exampleFiles(const QMap<QString, QByteArray>& all) {
  QMap<QString, QByteArray> out;
  for (auto it = all.begin(); it != all.end(); ++it)
    if (maxq::isBundledExampleFile(it.key().toStdString())) out.insert(it.key(), it.value());
  return out;
}

}  // namespace

class TestFirstStart : public QObject {
  Q_OBJECT
  QString m_root, m_home;

  // A fresh scratch HOME (with XDG config/data folders under it) and empty settings.
  void freshHome(const QString& name) {
    m_root = QString::fromStdString(maxq::test::freshTempDir("first_start/" + name.toStdString()));
    m_home = m_root + "/home";
    QDir().mkpath(m_home + "/.config");
    qputenv("HOME", m_home.toUtf8());
    qputenv("XDG_CONFIG_HOME", (m_home + "/.config").toUtf8());
    qputenv("XDG_DATA_HOME", (m_home + "/.local/share").toUtf8());
    QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, m_home + "/.config");
    QSettings().clear();
    QSettings().sync();
  }

 private slots:
  void initTestCase() {
    QCoreApplication::setOrganizationName("MaxQTest");
    QCoreApplication::setApplicationName("MaxQFirstStart");
    QVERIFY2(QFileInfo(bundledExampleDir() + "/Multi-Eng-RLB.Inp").isFile(),
             qPrintable(bundledExampleDir()));
  }

  void firstStartCopiesTheExampleAndOpensTheCopy() {
    freshHome("copy");
    const QString bundled = bundledExampleDir();
    const auto before = snapshot(bundled);
    QVERIFY(before.contains("Multi-Eng-RLB.Inp") && before.contains("Eng-Out-RLB.Inp"));

    ScriptedPrompter prompter;
    MainWindow w(nullptr, &prompter, true);
    const QString expected = m_home + "/Documents/MaxQ/multi-engine-rlb";
    QCOMPARE(userExampleDir(), expected);
    QVERIFY2(QFileInfo(expected).isDir(), qPrintable(expected));
    QCOMPARE(canonical(w.session()->projectDir()), canonical(expected));
    // the current files are the copy's, and the copy holds the bundled files byte for byte
    QCOMPARE(canonical(QFileInfo(w.session()->inpPath()).absolutePath()), canonical(expected));
    QCOMPARE(snapshot(expected), exampleFiles(before));
    QVERIFY(QFileInfo(expected + "/Multi-Eng-RLB.Inp").isWritable());
    // the bundled folder is untouched, and the copy is what the next start opens
    QCOMPARE(snapshot(bundled), before);
    QCOMPARE(canonical(QSettings().value("project/last").toString()), canonical(expected));
    // no scratch folder of the copy is left beside it
    QCOMPARE(QDir(m_home + "/Documents/MaxQ")
                 .entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot),
             QStringList{"multi-engine-rlb"});
    QVERIFY2(prompter.failures().isEmpty() && prompter.errors().isEmpty(),
             qPrintable(prompter.errors().join(QChar(10))));
  }

  void laterStartsKeepTheUsersCopy() {
    freshHome("later");
    const QString copy = m_home + "/Documents/MaxQ/multi-engine-rlb";
    {
      ScriptedPrompter prompter;
      MainWindow w(nullptr, &prompter, true);
      QCOMPARE(canonical(w.session()->projectDir()), canonical(copy));
    }
    // the user edits the copy and adds a file: a later start opens it as it is
    QFile inp(copy + "/Multi-Eng-RLB.Inp");
    QVERIFY(inp.open(QIODevice::Append));
    inp.write("! edited by the user\n");
    inp.close();
    const auto edited = snapshot(copy);
    {
      ScriptedPrompter prompter;
      MainWindow w(nullptr, &prompter, true);
      QCOMPARE(canonical(w.session()->projectDir()), canonical(copy));
      QCOMPARE(snapshot(copy), edited);
    }
    // the first start's copy is also used when the remembered folder is gone, and kept as it is
    QSettings().setValue("project/last", m_root + "/gone");
    {
      ScriptedPrompter prompter;
      MainWindow w(nullptr, &prompter, true);
      QCOMPARE(canonical(w.session()->projectDir()), canonical(copy));
      QCOMPARE(snapshot(copy), edited);
    }
    // another remembered project folder is opened, and nothing is copied
    const QString other = m_root + "/other";
    QVERIFY(QDir().mkpath(other));
    QSettings().setValue("project/last", other);
    QVERIFY(QDir(copy).removeRecursively());
    {
      ScriptedPrompter prompter;
      MainWindow w(nullptr, &prompter, true);
      QCOMPARE(canonical(w.session()->projectDir()), canonical(other));
      QVERIFY(!QFileInfo::exists(copy));
    }
  }

  void documentsFolderFollowsXdgUserDirs() {
    freshHome("xdg");
    QFile dirs(m_home + "/.config/user-dirs.dirs");
    QVERIFY(dirs.open(QIODevice::WriteOnly));
    dirs.write("XDG_DOCUMENTS_DIR=\"$HOME/Dokumente\"\n");
    dirs.close();
    QDir().mkpath(m_home + "/Dokumente");
    ScriptedPrompter prompter;
    MainWindow w(nullptr, &prompter, true);
    const QString expected = m_home + "/Dokumente/MaxQ/multi-engine-rlb";
    QCOMPARE(canonical(w.session()->projectDir()), canonical(expected));
    QVERIFY(QFileInfo(expected + "/Eng-Out-RLB.Inp").isFile());
    QVERIFY(!QFileInfo::exists(m_home + "/Documents/MaxQ"));
  }

  void aReadOnlyFolderIsOpenedAsTheUsersCopy() {
    freshHome("readonly");
    const QString ro = m_root + "/ro-project";
    QVERIFY(QDir().mkpath(ro));
    QVERIFY(QFile::copy(bundledExampleDir() + "/Multi-Eng-RLB.Inp", ro + "/Multi-Eng-RLB.Inp"));
    QFile(ro).setPermissions(QFileDevice::ReadOwner | QFileDevice::ExeOwner |
                             QFileDevice::ReadGroup | QFileDevice::ExeGroup |
                             QFileDevice::ReadOther | QFileDevice::ExeOther);
    const auto before = snapshot(ro);
    ScriptedPrompter prompter;
    MainWindow w(nullptr, &prompter, false);
    // "no": nothing is opened
    prompter.expectYesNo(false, "read-only");
    QVERIFY(!w.openProject(ro));
    QVERIFY(w.session()->projectDir().isEmpty());
    // "yes": the copy in Documents/MaxQ is made and opened, the read-only folder stays as it was
    prompter.expectYesNo(true, "Copy it to " + m_home + "/Documents/MaxQ/ro-project");
    QVERIFY(w.openProject(ro));
    const QString copy = m_home + "/Documents/MaxQ/ro-project";
    QCOMPARE(canonical(w.session()->projectDir()), canonical(copy));
    QCOMPARE(snapshot(copy), before);
    // again: the existing copy is offered and opened as it is
    QFile inp(copy + "/Multi-Eng-RLB.Inp");
    QVERIFY(inp.open(QIODevice::Append));
    inp.write("! edited\n");
    inp.close();
    const auto edited = snapshot(copy);
    prompter.expectYesNo(true, "Open your copy " + copy);
    QVERIFY(w.openProject(ro));
    QCOMPARE(snapshot(copy), edited);
    QFile(ro).setPermissions(QFile(ro).permissions() | QFileDevice::WriteOwner);
    QCOMPARE(snapshot(ro), before);
    QCOMPARE(prompter.pending(), 0);
    QVERIFY2(prompter.failures().isEmpty(), qPrintable(prompter.failures().join(QChar(10))));
  }

  void aCopyThatCannotBeMadeIsReported() {
    freshHome("blocked");
    // Documents/MaxQ is a file, so the copy's folder cannot be created (whoever runs the test)
    QDir().mkpath(m_home + "/Documents");
    QFile blocker(m_home + "/Documents/MaxQ");
    QVERIFY(blocker.open(QIODevice::WriteOnly));
    blocker.close();
    ScriptedPrompter prompter;
    MainWindow w(nullptr, &prompter, true);
    QVERIFY(w.session()->projectDir().isEmpty());  // the bundled folder is not opened instead
    const QString msg = w.statusBar()->currentMessage();
    QVERIFY2(msg.contains("Could not copy the bundled example") &&
                 msg.contains(m_home + "/Documents/MaxQ"),
             qPrintable(msg));
    QVERIFY(!QSettings().contains("project/last"));
    QVERIFY(QFileInfo(blocker.fileName()).isFile());
  }
};

QTEST_MAIN(TestFirstStart)
#include "test_first_start.moc"
