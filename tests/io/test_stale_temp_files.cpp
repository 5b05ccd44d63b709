// Temporary files of atomic saves left by killed writers (issue: a SIGKILL during a save leaves
// ".NAME.Qdr.tmp-XXXXXX" behind): later saves of the same file remove them, and only them.
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <utime.h>

#include <QtTest/QtTest>
#include <algorithm>
#include <ctime>
#include <filesystem>
#include <set>

#include "io/qdr_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace maxq;

namespace {
// A pid that existed and is gone: a child that exits at once, reaped.
long deadPid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

void makeOld(const std::string& path, int ageSeconds) {
  struct utimbuf t {};
  t.actime = t.modtime = std::time(nullptr) - ageSeconds;
  QCOMPARE(::utime(path.c_str(), &t), 0);
}

std::set<std::string> names(const std::string& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

std::set<std::string> temporaries(const std::string& dir, const std::string& target) {
  std::set<std::string> out;
  const std::string prefix = "." + target + ".tmp-";
  for (const auto& n : names(dir))
    if (n.compare(0, prefix.size(), prefix) == 0) out.insert(n);
  return out;
}
}  // namespace

class TestStaleTempFiles : public QObject {
  Q_OBJECT

 private slots:
  // The reproducer: a writer killed by SIGKILL after writing its temporary file (before the
  // rename) leaves ".P.Qdr.tmp-<pid>-XXXXXX"; the next save removes it and writes the file.
  void sigkillDuringSaveLeavesNothingAfterTheNextSave() {
    const std::string dir = test::freshTempDir("stale_temp_sigkill");
    const std::string path = dir + "/P.Qdr";
    test::writeFile(path, "old contents\n");
    const pid_t child = ::fork();
    QVERIFY(child >= 0);
    if (child == 0) {
      setWriteFaultHookForTesting([](const std::string& step) {
        if (step == "rename") ::kill(::getpid(), SIGKILL);
        return false;
      });
      Diagnostics d;
      writeFileAtomically(path, std::string(1 << 20, 'x'), d);
      ::_exit(3);  // not reached
    }
    int status = 0;
    QCOMPARE(::waitpid(child, &status, 0), child);
    QVERIFY(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
    const auto left = temporaries(dir, "P.Qdr");
    QCOMPARE(left.size(), size_t(1));
    const std::string expectedPrefix = ".P.Qdr.tmp-" + std::to_string(child) + "-";
    QVERIFY2(left.begin()->rfind(expectedPrefix, 0) == 0, left.begin()->c_str());
    QCOMPARE(fs::file_size(dir + "/" + *left.begin()), uintmax_t(1) << 20);
    QCOMPARE(test::readFile(path), std::string("old contents\n"));  // the old file survived

    Diagnostics d;
    QVERIFY(writeFileAtomically(path, "new contents\n", d));
    QVERIFY2(!d.hasErrors(), d.toString().c_str());
    QCOMPARE(test::readFile(path), std::string("new contents\n"));
    QVERIFY(temporaries(dir, "P.Qdr").empty());
    QCOMPARE(names(dir), (std::set<std::string>{"P.Qdr"}));
  }

  // What is removed and what is kept, file by file.
  void onlyStaleFilesOfTheExactPatternAreRemoved() {
    const std::string dir = test::freshTempDir("stale_temp_pattern");
    const std::string path = dir + "/P.Qdr";
    const long dead = deadPid();
    const std::string self = std::to_string(::getpid());
    const std::string gone = std::to_string(dead);
    auto file = [&](const std::string& name, int age = 0) {
      test::writeFile(dir + "/" + name, "partial");
      if (age) makeOld(dir + "/" + name, age);
    };
    // Removed: writer gone (fresh or old), or the pattern and older than 5 minutes.
    file(".P.Qdr.tmp-" + gone + "-a1B2c3");
    file(".P.Qdr.tmp-" + self + "-OLDone", 3600);  // a live pid, but an hour old
    file(".P.Qdr.tmp-Zz09aB", 3600);               // the pattern without a pid, an hour old
    // Kept.
    file(".P.Qdr.tmp-" + self + "-FRESH1");     // a live writer (this process), fresh
    file(".P.Qdr.tmp-q1w2e3");                  // no pid, fresh
    file(".P.Qdr.tmp-" + gone + "-abc", 3600);  // 3 characters, not mkstemp's 6
    file(".P.Qdr.tmp-" + gone + "-abcdef.bak", 3600);
    file(".P.Qdr.tmp-x" + gone + "-abcdef", 3600);  // not a pid
    file(".P.Qdr.tmp-" + gone + "-abc_ef", 3600);   // '_' is not a mkstemp character
    file(".Q.Qdr.tmp-" + gone + "-abcdef", 3600);   // another file's temporary
    file("P.Qdr.tmp-" + gone + "-abcdef", 3600);    // no leading dot
    file(".P.Inp.tmp-" + gone + "-abcdef", 3600);
    file("keep.txt", 3600);
    // A symlink and a folder that match the pattern are not regular files: kept, target intact.
    file("victim.txt", 3600);
    fs::create_symlink("victim.txt", dir + "/.P.Qdr.tmp-" + gone + "-Symlk1");
    fs::create_directory(dir + "/.P.Qdr.tmp-" + gone + "-Folder");

    QCOMPARE(removeStaleTemporaryFiles(path), 3);
    const std::set<std::string> expected = {".P.Qdr.tmp-" + self + "-FRESH1",
                                            ".P.Qdr.tmp-q1w2e3",
                                            ".P.Qdr.tmp-" + gone + "-abc",
                                            ".P.Qdr.tmp-" + gone + "-abcdef.bak",
                                            ".P.Qdr.tmp-x" + gone + "-abcdef",
                                            ".P.Qdr.tmp-" + gone + "-abc_ef",
                                            ".Q.Qdr.tmp-" + gone + "-abcdef",
                                            "P.Qdr.tmp-" + gone + "-abcdef",
                                            ".P.Inp.tmp-" + gone + "-abcdef",
                                            "keep.txt",
                                            "victim.txt",
                                            ".P.Qdr.tmp-" + gone + "-Symlk1",
                                            ".P.Qdr.tmp-" + gone + "-Folder"};
    QCOMPARE(names(dir), expected);
    QCOMPARE(test::readFile(dir + "/victim.txt"), std::string("partial"));
    QCOMPARE(removeStaleTemporaryFiles(path), 0);  // nothing more to do

    // A save cleans up the same way and leaves no temporary of its own.
    file(".P.Qdr.tmp-" + gone + "-again1");
    Diagnostics d;
    QVERIFY(writeFileAtomically(path, "saved\n", d));
    QVERIFY2(!d.hasErrors(), d.toString().c_str());
    auto after = expected;
    after.insert("P.Qdr");
    QCOMPARE(names(dir), after);
  }

  // A failed save (injected write error) removes its own temporary file, as before.
  void aFailedSaveLeavesNoTemporary() {
    const std::string dir = test::freshTempDir("stale_temp_failed");
    const std::string path = dir + "/P.Qdr";
    setWriteFaultHookForTesting([](const std::string& step) { return step == "write"; });
    Diagnostics d;
    QVERIFY(!writeFileAtomically(path, "text", d));
    setWriteFaultHookForTesting(nullptr);
    QVERIFY(d.hasErrors());
    QVERIFY(names(dir).empty());
  }
};

QTEST_GUILESS_MAIN(TestStaleTempFiles)
#include "test_stale_temp_files.moc"
