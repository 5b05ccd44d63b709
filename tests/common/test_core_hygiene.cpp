// The core's two promises about its own text, checked on the source tree:
//   - no file under core/ includes Qt (the engine builds and runs without it);
//   - no string literal under core/ names a command-line flag ("--overwrite"): the core speaks
//     of options (Diagnostic::option) and each front end words them (setOptionHints).
// That every C++ source of the tree is formatted by the .clang-format at the top (clang-format-14,
// a package of tools/setup.sh), so the one formatting commit stays the last one.
// And the option-hint mechanism itself, and MAXQ_DEMAND (an internal invariant aborts with its
// file, line and condition; it is never reported as an input error).
#include <QtTest/QtTest>
#include <QProcess>
#include <QStandardPaths>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "common/demand.hpp"
#include "common/diagnostics.hpp"

namespace fs = std::filesystem;
using namespace maxq;

namespace {
std::vector<fs::path> sourcesUnder(const char* folder) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(MAXQ_SOURCE_DIR) / folder)) {
    const auto ext = e.path().extension();
    if (e.is_regular_file() && (ext == ".cpp" || ext == ".hpp" || ext == ".in"))
      files.push_back(e.path());
  }
  return files;
}
std::vector<fs::path> coreSources() { return sourcesUnder("core"); }

std::string hint(const std::string& option) {
  return option == "overwrite" ? "say yes to replace it" : "";
}
}  // namespace

class TestCoreHygiene : public QObject {
  Q_OBJECT
 private slots:
  // The core, and widgets/plot/ (PlotSpec, its builders, the render interface: built without the
  // GUI, used by the command line), include no Qt header.
  void coreIncludesNoQt() {
    const std::regex qtInclude("^\\s*#\\s*include\\s*[<\"](Q[A-Za-z]|Qt)");
    auto files = coreSources();
    QVERIFY2(files.size() > 50, "the core's sources were not found");
    const auto plot = sourcesUnder("widgets/plot");
    QVERIFY2(plot.size() >= 7, "widgets/plot/ was not found");
    files.insert(files.end(), plot.begin(), plot.end());
    std::string found;
    for (const auto& f : files) {
      std::ifstream in(f);
      std::string line;
      for (int n = 1; std::getline(in, line); ++n)
        if (std::regex_search(line, qtInclude))
          found += f.string() + ":" + std::to_string(n) + ": " + line + "\n";
    }
    QVERIFY2(found.empty(), found.c_str());
  }

  void coreMessagesNameNoCommandLineFlag() {
    // A string literal holding "--word" (a flag), outside comment lines.
    const std::regex literal("\"(?:[^\"\\\\]|\\\\.)*\"");
    const std::regex flag("(^|[^-\\w])--[a-z][a-z-]*");
    std::string found;
    for (const auto& f : coreSources()) {
      std::ifstream in(f);
      std::string line;
      for (int n = 1; std::getline(in, line); ++n) {
        const auto first = line.find_first_not_of(" \t");
        if (first == std::string::npos || line.compare(first, 2, "//") == 0) continue;
        const std::string code = line.substr(0, line.find("  //"));
        for (std::sregex_iterator it(code.begin(), code.end(), literal), end; it != end; ++it)
          if (std::regex_search(it->str(), flag))
            found += f.string() + ":" + std::to_string(n) + ": " + it->str() + "\n";
      }
    }
    QVERIFY2(found.empty(), found.c_str());
  }

  // One validate() convention (common/option_check.hpp): `void validate() const` that throws
  // "Type.field = value: rule"; no struct of the core, the widgets or the front ends returns its
  // message (std::optional / std::string) or words it another way ("Violated constraint",
  // "Type::field"). A dialog shows validationProblem(options).
  void oneValidateConvention() {
    const std::regex returning(
        "(std::optional<std::string>|std::string)\\s+(\\w+::)?validate\\(\\)\\s*const");
    const std::regex otherWording("Violated constraint|\"[A-Z]\\w*(Options|Spec)::\\w+ = ");
    std::string found;
    int validators = 0;
    auto files = coreSources();
    for (const char* dir : {"widgets", "app"}) {
      const auto more = sourcesUnder(dir);
      files.insert(files.end(), more.begin(), more.end());
    }
    for (const auto& f : files) {
      std::ifstream in(f);
      std::string line;
      for (int n = 1; std::getline(in, line); ++n) {
        if (line.find("validate() const") != std::string::npos) ++validators;
        if (std::regex_search(line, returning) || std::regex_search(line, otherWording))
          found += f.string() + ":" + std::to_string(n) + ": " + line + "\n";
      }
    }
    QVERIFY2(validators >= 20, "the core's validate() declarations were not found");
    QVERIFY2(found.empty(), found.c_str());
  }

  void optionHintsAreTheFrontEndsWording() {
    Diagnostics d;
    d.error({"P.Inp", 4}, "system 'S' already exists in P.Qdr", "overwrite");
    d.error({"P.Inp", 5}, "no hint for this one", "somethingElse");
    QCOMPARE(d.all()[0].option, std::string("overwrite"));
    QCOMPARE(d.all()[0].format(),
             std::string("P.Inp:4: error: system 'S' already exists in P.Qdr"));
    setOptionHints(&hint);
    QCOMPARE(
        d.all()[0].format(),
        std::string("P.Inp:4: error: system 'S' already exists in P.Qdr; say yes to replace it"));
    QCOMPARE(d.all()[1].format(), std::string("P.Inp:5: error: no hint for this one"));
    setOptionHints(nullptr);
    QCOMPARE(d.all()[0].format(),
             std::string("P.Inp:4: error: system 'S' already exists in P.Qdr"));
  }

  void everySourceIsClangFormatted() {
    const QString tool = !QStandardPaths::findExecutable("clang-format-14").isEmpty()
                             ? QStringLiteral("clang-format-14")
                             : QStandardPaths::findExecutable("clang-format");
    QVERIFY2(!tool.isEmpty(), "clang-format-14 is not installed (tools/setup.sh installs it)");
    std::vector<fs::path> files;
    for (const char* dir : {"core", "widgets", "app", "tests", "bench", "fuzz"})
      for (const fs::path& f : sourcesUnder(dir))
        if (f.extension() != ".in") files.push_back(f);
    QVERIFY2(files.size() > 200, "the sources were not found");
    QString found;
    for (size_t i = 0; i < files.size(); i += 50) {
      QStringList args{
          "--dry-run", "--Werror",
          "--style=file:" +
              QString::fromStdString((fs::path(MAXQ_SOURCE_DIR) / ".clang-format").string())};
      for (size_t k = i; k < std::min(files.size(), i + 50); ++k)
        args << QString::fromStdString(files[k].string());
      QProcess p;
      p.start(tool, args);
      QVERIFY2(p.waitForFinished(120000), "clang-format did not finish");
      if (p.exitCode() != 0) found += QString::fromUtf8(p.readAllStandardError()).left(4000);
    }
    QVERIFY2(found.isEmpty(),
             qPrintable("not formatted (run clang-format -i on these files):\n" + found));
  }

  // The test program runs itself with --demand-child, which breaks an invariant (main below).
  void brokenInvariantAbortsWithFileLineAndCondition() {
    QProcess child;
    child.start(QCoreApplication::applicationFilePath(), {"--demand-child"});
    QVERIFY2(child.waitForFinished(30000), "the child did not finish");
    const QString err = QString::fromUtf8(child.readAllStandardError());
    QCOMPARE(child.exitStatus(), QProcess::CrashExit);  // abort(), not an exit code
    QVERIFY2(
        err.contains(QRegularExpression(
            "maxq: internal error: tests/common/test_core_hygiene\\.cpp:[0-9]+: MAXQ_DEMAND\\(lanes == 3\\) failed")),
        qPrintable(err));
  }
};

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--demand-child") {
    const int lanes = argc;  // 2 here
    MAXQ_DEMAND(lanes == 3);
    return 0;
  }
  QCoreApplication app(argc, argv);
  TestCoreHygiene t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_core_hygiene.moc"
