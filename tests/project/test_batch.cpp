// The batch runner: batch datasets and named datasets, save policies, overwrite rules
// (flag, batch line, callback), cancel, a malformed systems file, logs.

#include <filesystem>
#include <sstream>

#include "io/matlab.hpp"
#include "project/batch.hpp"
#include "test_support.hpp"

using namespace maxq;
namespace fs = std::filesystem;

namespace {

const std::string kSep(60, '-');

StateSpace plant(const std::string& title, double pole) {
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2), D(1, 1);
  A << 0, 1, -pole * pole, -0.2 * pole;
  B << 0, 1;
  C << 1, 0;
  D << 0;
  StateSpace s = makeStateSpace(A, B, C, D, title);
  s.states = {{"theta", "rad"}, {"q", "rad/s"}};
  s.inputs = {{"delta", "rad"}};
  s.outputs = {{"theta", "rad"}};
  return s;
}

// A project folder with two m-files, a matrix file and an .Inp with a batch dataset that
// imports both plants and the matrix, then exports them. A failed m-file export fails the
// current test (the constructor stops there).
struct Project {
  std::string dir, inp, qdr;
  explicit Project(const std::string& name, const std::string& batchExtra = "",
                   const std::string& secondMFile = "p2.m") {
    dir = maxq::test::freshTempDir(name);
    Diagnostics d;
    QVERIFY(exportSystemMFile(plant("P1", 2.0), dir + "/p1.m", d));
    QVERIFY(exportSystemMFile(plant("P2", 3.0), dir + "/p2.m", d));
    maxq::test::writeFile(dir + "/kmix.txt", " 1 2 3\n 4 5 6\n");
    inp = dir + "/Proj.Inp";
    qdr = dir + "/Proj.Qdr";
    maxq::test::writeFile(inp,
                          "BATCH MODE INSTRUCTIONS ......\n"
                          "Build all\n" +
                              batchExtra +
                              "Import from Matlab : Plant one\n"
                              "Import from Matlab : Plant two\n"
                              "Import from Matlab : Mixing matrix\n"
                              "Convert to Matlab  : Export all\n" +
                              kSep +
                              "\n"
                              "IMPORT FROM MATLAB FORMAT ......\n"
                              "Plant one\n"
                              "System Title : Plant one, nominal\n"
                              "M-File       : p1.m\n" +
                              kSep +
                              "\n"
                              "IMPORT FROM MATLAB FORMAT ......\n"
                              "Plant two\n"
                              "System Title : Plant two\n"
                              "M-File       : " +
                              secondMFile + "\n" + kSep +
                              "\n"
                              "IMPORT FROM MATLAB FORMAT ......\n"
                              "Mixing matrix\n"
                              "Matrix Name  : Kmix\n"
                              "Matrix File  : kmix.txt\n" +
                              kSep +
                              "\n"
                              "CONVERT TO MATLAB FORMAT ......\n"
                              "Export all\n"
                              "System Title : Plant one, nominal\n"
                              "File Name    : plant_one.m\n"
                              "System Title : Plant two\n"
                              "File Name    : plant_two.mat\n"
                              "Format       : mat5\n"
                              "Matrix Name  : Kmix\n"
                              "File Name    : ThVC.mat\n" +
                              kSep + "\n");
  }
};

}  // namespace

class TestBatch : public QObject {
  Q_OBJECT
 private slots:
  void runsTheBatchDatasetAndSavesTheSystemsFile();
  void rerunNeedsOverwriteFlagBatchLineOrConsent();
  void failureKeepsTheOldSystemsFileByDefault();
  void namedDatasetsRunInTheGivenOrder();
  void cancelStopsBeforeTheNextStepAndSavesNothing();
  void malformedSystemsFileIsNeverOverwritten();
  void optionsValidateQuotesFieldValueAndRule();
  void systemsFileOfAnInputFileIsFoundInAnyCase();
};

void TestBatch::runsTheBatchDatasetAndSavesTheSystemsFile() {
  Project p("batch_ok");
  if (QTest::currentTestFailed()) return;  // the project could not be written
  std::ostringstream log;
  BatchOptions opt;
  opt.log = &log;
  std::vector<double> fractions;
  opt.progress = [&](double f, const std::string&) {
    fractions.push_back(f);
    return true;
  };
  BatchResult r = runBatch(p.inp, opt);
  QVERIFY2(r.ok, MAXQ_MSG(r.diagnostics.toString()));
  QVERIFY(r.saved);
  MAXQ_VERIFY_EQ(r.qdrPath, p.qdr);
  MAXQ_VERIFY_EQ(r.steps.size(), 4u);
  MAXQ_VERIFY_EQ(r.steps[0].program, "Import from Matlab");
  MAXQ_VERIFY_EQ(r.steps[0].title, "Plant one");
  MAXQ_VERIFY_EQ(r.steps[0].where.line, 3);
  MAXQ_VERIFY_EQ(r.steps[3].keyword, "CONVERT TO MATLAB FORMAT");
  MAXQ_VERIFY_EQ(fractions, (std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0}));
  Diagnostics d;
  QdrFile q = QdrFile::load(p.qdr, d);
  QVERIFY(!d.hasErrors());
  MAXQ_VERIFY_EQ(q.systemTitles(), (std::vector<std::string>{"Plant one, nominal", "Plant two"}));
  MAXQ_VERIFY_NE(q.findMatrix("Kmix"), nullptr);
  MAXQ_VERIFY_EQ(q.findMatrix("Kmix")->value(1, 2), 6.0);
  MAXQ_VERIFY_EQ(q.findSystem("Plant two")->A(1, 0), -9.0);
  MAXQ_VERIFY_EQ(q.findSystem("Plant two")->states[1], (Signal{"q", "rad/s"}));
  QVERIFY(fs::exists(p.dir + "/plant_one.m"));
  QVERIFY(fs::exists(p.dir + "/plant_two.mat"));
  MAXQ_VERIFY_EQ(maxq::test::readFile(p.dir + "/ThVC.mat"),
                 " 1.0000000000000000e+00 2.0000000000000000e+00 3.0000000000000000e+00\n"
                 " 4.0000000000000000e+00 5.0000000000000000e+00 6.0000000000000000e+00\n");
  const std::string l = log.str();
  MAXQ_VERIFY_NE(l.find("Batch: Build all"), std::string::npos, l);
  MAXQ_VERIFY_NE(l.find("Import from Matlab : Plant one"), std::string::npos, l);
  MAXQ_VERIFY_NE(l.find("system 'Plant two' saved in"), std::string::npos, l);
  MAXQ_VERIFY_NE(l.find("Saved " + p.qdr), std::string::npos, l);
}

void TestBatch::rerunNeedsOverwriteFlagBatchLineOrConsent() {
  Project p("batch_overwrite");
  if (QTest::currentTestFailed()) return;  // the project could not be written
  QVERIFY(runBatch(p.inp, {}).ok);
  const std::string before = maxq::test::readFile(p.qdr);

  BatchResult r = runBatch(p.inp, {});
  QVERIFY(!r.ok);
  QVERIFY(!r.saved);
  QVERIFY(r.diagnostics.hasErrors());
  MAXQ_VERIFY_EQ(r.diagnostics.all()[0].format(),
                 p.inp + ":10: error: system 'Plant one, nominal' already exists in " + p.qdr);
  MAXQ_VERIFY_EQ(r.diagnostics.all()[0].option, "overwrite");
  MAXQ_VERIFY_EQ(
      r.diagnostics.all()[1].format(),
      p.inp +
          ":3: error: batch 'Build all' stopped at 'Import from Matlab : Plant one'; 3 later line(s) not run");
  MAXQ_VERIFY_EQ(maxq::test::readFile(p.qdr), before);

  BatchOptions opt;
  opt.overwrite = true;
  r = runBatch(p.inp, opt);
  QVERIFY2(r.ok, MAXQ_MSG(r.diagnostics.toString()));

  std::vector<std::string> asked;
  opt = {};
  opt.askOverwrite = [&](const std::string& kind, const std::string& title) {
    asked.push_back(kind + ":" + title);
    return true;
  };
  r = runBatch(p.inp, opt);
  QVERIFY2(r.ok, MAXQ_MSG(r.diagnostics.toString()));
  MAXQ_VERIFY_EQ(asked, (std::vector<std::string>{"system:Plant one, nominal", "system:Plant two",
                                                  "matrix:Kmix"}));

  Project q("batch_overwrite_flag", "Overwrite Existing Systems : Yes\n");
  if (QTest::currentTestFailed()) return;  // the project could not be written
  QVERIFY(runBatch(q.inp, {}).ok);
  r = runBatch(q.inp, {});
  QVERIFY2(r.ok, MAXQ_MSG(r.diagnostics.toString()));
  QVERIFY(!r.saved);  // identical content: the file is not rewritten
  MAXQ_VERIFY_EQ(maxq::test::readFile(q.qdr), maxq::test::readFile(p.qdr));
}

void TestBatch::failureKeepsTheOldSystemsFileByDefault() {
  Project p("batch_fail", "", "missing.m");
  if (QTest::currentTestFailed()) return;  // the project could not be written
  // An existing systems file with an unrelated entry.
  QdrFile old;
  old.putSystem(plant("Old system", 1.0), false);
  Diagnostics d;
  QVERIFY(old.save(p.qdr, d));
  const std::string before = maxq::test::readFile(p.qdr);

  BatchResult r = runBatch(p.inp, {});
  QVERIFY(!r.ok);
  QVERIFY(!r.saved);
  MAXQ_VERIFY_EQ(r.steps.size(), 2u);
  QVERIFY(r.steps[0].ok);
  QVERIFY(!(r.steps[1].ok));
  MAXQ_VERIFY_GE(r.diagnostics.all().size(), 2u);
  MAXQ_VERIFY_EQ(
      r.diagnostics.all()[0].format(),
      p.inp + ":16: error: cannot open the m-file 'missing.m' for reading: no such file");
  MAXQ_VERIFY_EQ(
      r.diagnostics.all()[1].format(),
      p.inp +
          ":4: error: batch 'Build all' stopped at 'Import from Matlab : Plant two'; 2 later line(s) not run");
  MAXQ_VERIFY_EQ(maxq::test::readFile(p.qdr), before);

  BatchOptions keep;
  keep.savePolicy = SavePolicy::KeepSucceeded;
  r = runBatch(p.inp, keep);
  QVERIFY(!r.ok);
  QVERIFY(r.saved);
  QdrFile now = QdrFile::load(p.qdr, d);
  MAXQ_VERIFY_EQ(now.systemTitles(),
                 (std::vector<std::string>{"Old system", "Plant one, nominal"}));
}

void TestBatch::namedDatasetsRunInTheGivenOrder() {
  Project p("batch_named");
  if (QTest::currentTestFailed()) return;  // the project could not be written
  BatchOptions opt;
  opt.datasets = {"Mixing matrix", "Plant two"};
  BatchResult r = runBatch(p.inp, opt);
  QVERIFY2(r.ok, MAXQ_MSG(r.diagnostics.toString()));
  MAXQ_VERIFY_EQ(r.steps.size(), 2u);
  MAXQ_VERIFY_EQ(r.steps[0].program, "Import from Matlab");
  MAXQ_VERIFY_EQ(r.steps[0].where.line, 18);  // the dataset header
  Diagnostics d;
  QdrFile q = QdrFile::load(p.qdr, d);
  MAXQ_VERIFY_EQ(q.matrixNames(), (std::vector<std::string>{"Kmix"}));
  MAXQ_VERIFY_EQ(q.systemTitles(), (std::vector<std::string>{"Plant two"}));
  QVERIFY(!fs::exists(p.dir + "/plant_one.m"));

  opt.datasets = {"No such dataset"};
  r = runBatch(p.inp, opt);
  QVERIFY(!r.ok);
  MAXQ_VERIFY_EQ(r.diagnostics.all()[0].format(),
                 p.inp + ": error: no dataset titled 'No such dataset' in the input file");
  // Running the batch dataset by name records its steps.
  opt.datasets = {"Build all"};
  opt.overwrite = true;
  r = runBatch(p.inp, opt);
  QVERIFY2(r.ok, MAXQ_MSG(r.diagnostics.toString()));
  MAXQ_VERIFY_EQ(r.steps.size(), 4u);
}

void TestBatch::cancelStopsBeforeTheNextStepAndSavesNothing() {
  Project p("batch_cancel");
  if (QTest::currentTestFailed()) return;  // the project could not be written
  BatchOptions opt;
  int calls = 0;
  opt.progress = [&](double, const std::string&) { return ++calls < 3; };
  BatchResult r = runBatch(p.inp, opt);
  QVERIFY(!r.ok);
  QVERIFY(r.cancelled);
  QVERIFY(!r.saved);
  QVERIFY(!fs::exists(p.qdr));
  MAXQ_VERIFY_EQ(r.diagnostics.all()[0].format(),
                 p.inp + ":5: error: run cancelled before 'Import from Matlab : Mixing matrix'");
}

void TestBatch::malformedSystemsFileIsNeverOverwritten() {
  Project p("batch_bad_qdr");
  if (QTest::currentTestFailed()) return;  // the project could not be written
  maxq::test::writeFile(p.qdr, "MATRIX ......\nK\nSize = 1 X 1\nnot-a-number\n-----\n");
  const std::string before = maxq::test::readFile(p.qdr);
  BatchResult r = runBatch(p.inp, {});
  QVERIFY(!r.ok);
  QVERIFY(r.steps.empty());
  MAXQ_VERIFY_EQ(r.diagnostics.all()[0].format(),
                 p.qdr + ":4: error: matrix 'K': expected 1 values, found 0 before 'not-a-number'");
  MAXQ_VERIFY_EQ(
      r.diagnostics.all()[1].format(),
      p.qdr + ": error: the systems file has errors and is left as it is; nothing was run");
  MAXQ_VERIFY_EQ(maxq::test::readFile(p.qdr), before);
}

void TestBatch::optionsValidateQuotesFieldValueAndRule() {
  BatchOptions opt;
  opt.datasets = {"ok", "  "};
  opt.batchTitle = "B";
  Diagnostics d;
  QVERIFY(!opt.validate(d));
  MAXQ_VERIFY_EQ(d.errorCount(), 2);
  MAXQ_VERIFY_EQ(d.all()[0].format(),
                 "error: BatchOptions.datasets[1] = '  ': a dataset title must not be empty");
  MAXQ_VERIFY_EQ(
      d.all()[1].format(),
      "error: BatchOptions.batchTitle = 'B': give either a batch title or a list of datasets, not both");
  QVERIFY(BatchOptions{}.validate(d));
  MAXQ_VERIFY_EQ(defaultQdrPath("/a/b/Multi-Eng-RLB.Inp"), "/a/b/Multi-Eng-RLB.Qdr");
}

// defaultQdrPath is the one rule (batch, CLI, GUI): an existing same-stem .Qdr in any case,
// the first in byte order of several; else <stem>.Qdr; the folder part as given.
void TestBatch::systemsFileOfAnInputFileIsFoundInAnyCase() {
  const std::string dir = maxq::test::freshTempDir("qdr_pairing");
  MAXQ_VERIFY_EQ(defaultQdrPath(dir + "/Vehicle.Inp"),
                 dir + "/Vehicle.Qdr");  // none yet: what a batch creates
  maxq::test::writeFile(dir + "/vehicle.qdr", "");
  MAXQ_VERIFY_EQ(defaultQdrPath(dir + "/Vehicle.Inp"), dir + "/vehicle.qdr");
  maxq::test::writeFile(dir + "/VEHICLE.QDR", "");
  MAXQ_VERIFY_EQ(defaultQdrPath(dir + "/Vehicle.Inp"), dir + "/VEHICLE.QDR");  // 'V' < 'v'
  maxq::test::writeFile(dir + "/Vehicle.Qdr", "");
  MAXQ_VERIFY_EQ(defaultQdrPath(dir + "/Vehicle.Inp"),
                 dir + "/Vehicle.Qdr");      // the exact name wins
  fs::create_directory(dir + "/Other.qdr");  // a folder is not a systems file
  MAXQ_VERIFY_EQ(defaultQdrPath(dir + "/Other.Inp"), dir + "/Other.Qdr");
  MAXQ_VERIFY_EQ(defaultQdrPath("Rel.Inp"), "Rel.Qdr");
  // The batch writes into the file found.
  Project p("qdr_pairing_batch");
  if (QTest::currentTestFailed()) return;
  const std::string lower = p.dir + "/proj.qdr";
  BatchOptions opt;
  QVERIFY(runBatch(p.inp, opt).ok);
  fs::rename(p.qdr, lower);
  opt.overwrite = true;
  const BatchResult r = runBatch(p.inp, opt);
  QVERIFY2(r.ok, MAXQ_MSG(r.diagnostics.toString()));
  MAXQ_VERIFY_EQ(r.qdrPath, lower);
  QVERIFY(!fs::exists(p.qdr));
}

// Run by test_batch_main.cpp (one program for the project tests).
int runTestBatch(int argc, char** argv) {
  TestBatch t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_batch.moc"
