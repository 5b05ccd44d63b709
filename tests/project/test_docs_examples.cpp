// The examples of docs/file-formats.md are real: every ```inp and ```qdr block parses without
// a diagnostic, and the .Inp blocks together (with the ```matlab m-file) run as a batch.

#include <filesystem>
#include <sstream>

#include "io/matlab.hpp"
#include "project/batch.hpp"
#include "test_support.hpp"

using namespace maxq;
namespace fs = std::filesystem;

namespace {
std::vector<std::string> blocks(const std::string& text, const std::string& lang) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line, cur;
  bool inside = false;
  while (std::getline(in, line)) {
    if (!inside && line == "```" + lang) {
      inside = true;
      cur.clear();
    } else if (inside && line == "```") {
      inside = false;
      out.push_back(cur);
    } else if (inside) {
      cur += line + "\n";
    }
  }
  return out;
}
}  // namespace

class TestDocsExamples : public QObject {
  Q_OBJECT
 private slots:
  void fileFormatsExamplesParseAndRun();
};

void TestDocsExamples::fileFormatsExamplesParseAndRun() {
  const std::string doc = maxq::test::readFile(maxq::test::sourceDir() + "/docs/file-formats.md");
  const auto inp = blocks(doc, "inp");
  const auto qdr = blocks(doc, "qdr");
  const auto mfiles = blocks(doc, "matlab");
  MAXQ_VERIFY_EQ(inp.size(), 3u);
  MAXQ_VERIFY_EQ(qdr.size(), 1u);
  MAXQ_VERIFY_EQ(mfiles.size(), 1u);

  Diagnostics diag;
  QdrFile q = QdrFile::parseText(qdr[0], "doc.Qdr", diag);
  QVERIFY2(diag.empty(), MAXQ_MSG(diag.toString()));
  MAXQ_VERIFY_NE(q.findSystem("Pitch plant"), nullptr);
  MAXQ_VERIFY_EQ(q.findSystem("Pitch plant")->inputs[0],
                 (Signal{"Pitch Gimbal Deflection, Engine 1", "rad"}));
  MAXQ_VERIFY_EQ(q.findMatrix("Kmix")->colNames,
                 (std::vector<std::string>{"roll", "pitch", "yaw"}));

  std::string all;
  for (const auto& b : inp) {
    Diagnostics d;
    parseInpText(b, "doc.Inp", d);
    QVERIFY2(d.empty(), MAXQ_MSG(d.toString()));
    all += b;
  }
  // The complete example: batch first, as users write it.
  const std::string dir = maxq::test::freshTempDir("docs_example");
  maxq::test::writeFile(dir + "/Example.Inp", inp[2] + inp[1] + inp[0]);
  maxq::test::writeFile(dir + "/pitch_plant.m", mfiles[0]);
  maxq::test::writeFile(dir + "/kmix.txt", " 1 2 3\n 4 5 6\n");
  BatchResult r = runBatch(dir + "/Example.Inp", {});
  QVERIFY2(r.ok, MAXQ_MSG(r.diagnostics.toString()));
  MAXQ_VERIFY_EQ(r.steps.size(), 3u);
  QdrFile built = QdrFile::load(dir + "/Example.Qdr", diag);
  MAXQ_VERIFY_NE(built.findSystem("Pitch plant"), nullptr);
  MAXQ_VERIFY_MATRIX_NEAR(built.findSystem("Pitch plant")->A, q.findSystem("Pitch plant")->A, 0);
  MAXQ_VERIFY_EQ(built.findSystem("Pitch plant")->states, q.findSystem("Pitch plant")->states);
  QVERIFY(fs::exists(dir + "/vehicle.m"));
  QVERIFY(fs::exists(dir + "/plant_abcd.mat"));
  QVERIFY(fs::exists(dir + "/ThVC.mat"));
  // The batch sets the overwrite flag: a second run succeeds and changes nothing.
  BatchResult again = runBatch(dir + "/Example.Inp", {});
  QVERIFY2(again.ok, MAXQ_MSG(again.diagnostics.toString()));
  QVERIFY(!again.saved);
}

// Run by test_batch_main.cpp (one program for the project tests).
int runTestDocsExamples(int argc, char** argv) {
  TestDocsExamples t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_docs_examples.moc"
