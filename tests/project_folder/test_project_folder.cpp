// core project/project_folder.hpp and the CLI's use of it: a folder inside an installation's
// share/maxq/examples, or without write permission, is refused before anything is written (with
// a message that says to copy the example first); copyProjectFolder makes a complete, writable
// copy or none; `maxq-cli example DIR` copies the bundled example.
#include <sys/stat.h>

#include <QtTest/QtTest>

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>

#include "commands.hpp"
#include "project/project_folder.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace maxq;

namespace {

// Relative path -> contents of every file under `dir` (folders as "<dir>").
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    out[fs::relative(e.path(), dir).string()] =
        e.is_directory() ? "<dir>" : test::readFile(e.path().string());
  return out;
}

int runMaxqCli(const std::vector<std::string>& args, std::string* err) {
  std::ostringstream o, e;
  const int rc = cli::runCli(args, o, e);
  if (err) *err = e.str();
  return rc;
}

}  // namespace

class TestProjectFolder : public QObject {
  Q_OBJECT
  fs::path m_tmp;

 private slots:
  void init() {
    m_tmp = test::freshTempDir(std::string("project_folder/") + QTest::currentTestFunction());
  }

  void copyIsCompleteAndWritable() {
    const fs::path src = m_tmp / "src";
    fs::create_directories(src / "sub");
    test::writeFile((src / "a.Inp").string(), "A\n");
    test::writeFile((src / "sub" / "b.txt").string(), "B\n");
    fs::permissions(src / "a.Inp",
                    fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
    Diagnostics diag;
    QVERIFY2(copyProjectFolder(src, m_tmp / "dst" / "project", diag), diag.toString().c_str());
    QVERIFY(diag.empty());
    QCOMPARE(snapshot(m_tmp / "dst" / "project"), snapshot(src));
    QVERIFY((fs::status(m_tmp / "dst" / "project" / "a.Inp").permissions() &
             fs::perms::owner_write) != fs::perms::none);
    // the scratch folder is gone: only the copy is left beside it
    QCOMPARE(std::distance(fs::directory_iterator(m_tmp / "dst"), fs::directory_iterator()), 1L);
  }

  // A source-tree example folder also holds the outputs of earlier runs (run-example.sh writes
  // them there); the example copy takes only what the package installs.
  void exampleCopyTakesOnlyTheExampleFiles() {
    const fs::path src = m_tmp / "src";
    fs::create_directories(src / "analysis");
    for (const char* f : {"a.Inp", "m.Mod", "README.md", "a.Qdr", "sim.csv", "analysis/report.md"})
      test::writeFile((src / f).string(), "x\n");
    Diagnostics diag;
    QVERIFY2(copyProjectFolder(src, m_tmp / "dst", diag, true), diag.toString().c_str());
    std::vector<std::string> copied;
    for (const auto& e : fs::recursive_directory_iterator(m_tmp / "dst"))
      copied.push_back(fs::relative(e.path(), m_tmp / "dst").string());
    std::sort(copied.begin(), copied.end());
    QCOMPARE(copied, (std::vector<std::string>{"README.md", "a.Inp", "m.Mod"}));
  }

  void copyNeverReplacesAnExistingFolder() {
    const fs::path src = m_tmp / "src", dst = m_tmp / "dst";
    fs::create_directories(src);
    fs::create_directories(dst);
    test::writeFile((src / "a.Inp").string(), "new\n");
    test::writeFile((dst / "a.Inp").string(), "the user's\n");
    Diagnostics diag;
    QVERIFY(!copyProjectFolder(src, dst, diag));
    QCOMPARE(QString::fromStdString(diag.toString()).trimmed(),
             QString::fromStdString(dst.string() + ": error: already exists; nothing copied"));
    QCOMPARE(test::readFile((dst / "a.Inp").string()), std::string("the user's\n"));
  }

  void failedCopiesLeaveNothing() {
    Diagnostics diag;
    QVERIFY(!copyProjectFolder(m_tmp / "missing", m_tmp / "dst", diag));
    QVERIFY2(diag.toString().find((m_tmp / "missing").string() +
                                  ": error: no such project folder") != std::string::npos,
             diag.toString().c_str());
    QVERIFY(!fs::exists(m_tmp / "dst"));
    // the target's parent cannot be made (a file is in the way)
    fs::create_directories(m_tmp / "src");
    test::writeFile((m_tmp / "src" / "a.Inp").string(), "A\n");
    test::writeFile((m_tmp / "blocker").string(), "");
    Diagnostics d2;
    QVERIFY(!copyProjectFolder(m_tmp / "src", m_tmp / "blocker" / "project", d2));
    QVERIFY2(d2.toString().find((m_tmp / "blocker").string() +
                                ": error: cannot create the folder") != std::string::npos,
             d2.toString().c_str());
    QVERIFY(fs::is_regular_file(m_tmp / "blocker"));
  }

  void installedExampleFolderIsRefused() {
    // an installation tree: PREFIX/bin and PREFIX/share/maxq/examples/multi-engine-rlb
    const fs::path prefix = m_tmp / "prefix",
                   ex = prefix / "share/maxq/examples" / kBundledExampleName;
    fs::create_directories(prefix / "bin");
    fs::create_directories(ex / "analysis");
    fs::create_directories(prefix / "share/maxq/examples2");
    QCOMPARE(installedExamplesDir(prefix / "bin"),
             fs::weakly_canonical(prefix / "share/maxq/examples"));
    QCOMPARE(bundledExamplesDir(prefix / "bin", "/source/data/examples"),
             fs::weakly_canonical(prefix / "share/maxq/examples"));
    QCOMPARE(bundledExamplesDir(m_tmp / "elsewhere", "/source/data/examples"),
             fs::path("/source/data/examples"));
    for (const fs::path& d :
         {ex, ex / "analysis", prefix / "bin/../share/maxq/examples" / kBundledExampleName,
          prefix / "share/maxq/examples"}) {
      const std::string why = projectWriteRefusal(d, prefix / "bin");
      QVERIFY2(why.find("installed example folder, which is read-only; nothing was written") !=
                       std::string::npos &&
                   why.find("maxq-cli example DIR") != std::string::npos &&
                   why.rfind(d.string(), 0) == 0,
               (d.string() + " -> " + why).c_str());
    }
    // neighbours and other executables' folders are not refused
    QCOMPARE(projectWriteRefusal(prefix / "share/maxq/examples2", prefix / "bin"), std::string());
    QCOMPARE(projectWriteRefusal(ex, m_tmp / "other-bin"), std::string());
  }

  void readOnlyFolderIsRefused() {
    const fs::path ro = m_tmp / "ro";
    fs::create_directories(ro);
    test::writeFile((ro / "p.Inp").string(), "x\n");
    QCOMPARE(projectWriteRefusal(ro, {}), std::string());
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                            fs::perms::group_exec | fs::perms::others_read |
                            fs::perms::others_exec);
    const std::string why = projectWriteRefusal(ro, {});
    fs::permissions(ro, fs::perms::owner_write, fs::perm_options::add);
    QCOMPARE(
        why,
        ro.string() +
            ": error: the folder is read-only; nothing was written. Copy the project to a folder "
            "of yours first (the bundled example: 'maxq-cli example DIR')");
    QCOMPARE(projectWriteRefusal(m_tmp / "does-not-exist", {}), std::string());
  }

  void cliWritesNothingIntoAReadOnlyFolder() {
    const fs::path ro = m_tmp / "ro";
    fs::create_directories(ro);
    fs::copy_file(test::sourceDir() + "/data/examples/multi-engine-rlb/Multi-Eng-RLB.Inp",
                  ro / "Multi-Eng-RLB.Inp");
    fs::permissions(ro, fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write,
                    fs::perm_options::remove);
    const auto before = snapshot(ro);
    const std::string inp = (ro / "Multi-Eng-RLB.Inp").string();
    const std::vector<std::vector<std::string>> runs = {
        {"batch", inp, "--overwrite"},
        {"simulate", inp, "--dataset", "X", "--csv", (ro / "x.csv").string()},
        {"analyze", ro.string(), "--out", (ro / "analysis").string()},
        {"import", (ro / "x.Qdr").string(), "--matrix", "K", "--ascii", inp},
        {"freq", (ro / "x.Qdr").string(), "--system", "S", "--input", "1", "--output", "1", "--csv",
         (ro / "f.csv").string()},
        {"example", ro.string()}};
    for (const auto& args : runs) {
      std::string err;
      const int rc = runMaxqCli(args, &err);
      QVERIFY2(
          rc == 1 && err.find("the folder is read-only; nothing was written") != std::string::npos,
          (args[0] + ": exit " + std::to_string(rc) + ": " + err).c_str());
    }
    fs::permissions(ro, fs::perms::owner_write, fs::perm_options::add);
    QCOMPARE(snapshot(ro), before);
  }

  void cliExampleCopiesTheBundledExample() {
    std::string err;
    QCOMPARE(runMaxqCli({"example", m_tmp.string()}, &err), 0);
    const fs::path copy = m_tmp / kBundledExampleName;
    const fs::path bundled = fs::path(test::sourceDir()) / "data/examples" / kBundledExampleName;
    auto expected = snapshot(bundled);  // a source-tree folder may also hold earlier runs' outputs
    std::erase_if(expected, [](const auto& kv) { return !isBundledExampleFile(kv.first); });
    QCOMPARE(snapshot(copy), expected);
    // a second copy is refused and leaves the first alone
    test::writeFile((copy / "mine.txt").string(), "keep\n");
    QCOMPARE(runMaxqCli({"example", m_tmp.string()}, &err), 1);
    QVERIFY2(err.find("already exists; nothing copied") != std::string::npos, err.c_str());
    QCOMPARE(test::readFile((copy / "mine.txt").string()), std::string("keep\n"));
    QCOMPARE(runMaxqCli({"example"}, &err), 2);
  }
};

QTEST_GUILESS_MAIN(TestProjectFolder)
#include "test_project_folder.moc"
