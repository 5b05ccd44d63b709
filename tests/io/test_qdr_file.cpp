// The systems file (.Qdr): bit-exact round trip, overwrite rules, malformed input, atomic writes.

#include <cstring>
#include <filesystem>
#include <unistd.h>
#include <limits>
#include <random>

#include "io/inp_file.hpp"
#include "io/qdr_file.hpp"
#include "test_support.hpp"

using namespace maxq;
namespace fs = std::filesystem;

namespace {

// Values that stress a decimal round trip: random doubles over many exponents, subnormals,
// negative zero, extremes.
Eigen::MatrixXd awkwardMatrix(int rows, int cols, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> mant(-1.0, 1.0);
  std::uniform_int_distribution<int> expo(-300, 300);
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = std::ldexp(mant(rng), expo(rng) % 200);
  if (m.size() >= 6) {
    m(0, 0) = -0.0;
    m.data()[1] = std::numeric_limits<double>::denorm_min();
    m.data()[2] = std::numeric_limits<double>::max();
    m.data()[3] = -std::numeric_limits<double>::min();
    m.data()[4] = 0.1;
    m.data()[5] = 1.0 / 3.0;
  }
  return m;
}

bool bitEqual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         (a.size() == 0 ||
          std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0);
}

StateSpace sampleSystem(const std::string& title, int n, int m, int p, unsigned seed) {
  StateSpace s;
  s.title = title;
  s.A = awkwardMatrix(n, n, seed);
  s.B = awkwardMatrix(n, m, seed + 1);
  s.C = awkwardMatrix(p, n, seed + 2);
  s.D = awkwardMatrix(p, m, seed + 3);
  for (int k = 0; k < n; ++k)
    s.states.push_back({"state " + std::to_string(k + 1), k % 2 ? "rad/sec" : ""});
  for (int k = 0; k < m; ++k)
    s.inputs.push_back({"Pitch Gimbal Deflection, Engine " + std::to_string(k + 1), "rad"});
  for (int k = 0; k < p; ++k)
    s.outputs.push_back({"Output (" + std::to_string(k) + ")", k == 0 ? "ft/s^2 (sensed)" : ""});
  return s;
}

QdrFile sampleFile() {
  QdrFile q;
  q.putSystem(sampleSystem("Shuttle with RLB, Max-Q", 7, 3, 4, 11), false);
  q.putSystem(sampleSystem("Static gain: K", 0, 2, 3, 21), false);
  q.putSystem(sampleSystem("No inputs", 3, 0, 1, 31), false);
  NamedMatrix k;
  k.name = "ThVC";
  k.description = "mixing logic, roll pitch yaw demands to 24 effectors";
  k.value = awkwardMatrix(24, 3, 41);
  for (int r = 0; r < 24; ++r) k.rowNames.push_back("effector " + std::to_string(r + 1));
  k.colNames = {"roll", "pitch", "yaw"};
  q.putMatrix(k, false);
  NamedMatrix e;
  e.name = "Empty";
  e.value.resize(0, 4);
  q.putMatrix(e, false);
  return q;
}

}  // namespace

class TestQdrFile : public QObject {
  Q_OBJECT
 private slots:
  void qdrFileRoundTripIsBitExact();
  void qdrFileSignalDefinitionsRoundTrip();
  void qdrFileOverwriteRules();
  void qdrFileMissingFileLoadsEmpty();
  void qdrFileMalformedFilesReportFileAndLine();
  void atomicWriteInjectedFailuresLeaveTheOldFileByteIdentical();
  void atomicWriteReadOnlyFolderFailsAndKeepsTheOldFile();
  void regenerableWritesSkipTheFlushOnly();
};

void TestQdrFile::qdrFileRoundTripIsBitExact() {
  QdrFile q = sampleFile();
  const std::string text = q.toText();
  Diagnostics diag;
  QdrFile r = QdrFile::parseText(text, "s.Qdr", diag);
  QVERIFY2(!diag.hasErrors(), MAXQ_MSG(diag.toString()));
  MAXQ_VERIFY_EQ(r.entries().size(), q.entries().size());
  MAXQ_VERIFY_EQ(r.systemTitles(), q.systemTitles());
  MAXQ_VERIFY_EQ(r.matrixNames(), q.matrixNames());
  for (const auto& title : q.systemTitles()) {
    const StateSpace* a = q.findSystem(title);
    const StateSpace* b = r.findSystem(title);
    MAXQ_VERIFY_NE(b, nullptr, title);
    QVERIFY2(bitEqual(a->A, b->A), MAXQ_MSG(title));
    QVERIFY2(bitEqual(a->B, b->B), MAXQ_MSG(title));
    QVERIFY2(bitEqual(a->C, b->C), MAXQ_MSG(title));
    QVERIFY2(bitEqual(a->D, b->D), MAXQ_MSG(title));
    MAXQ_VERIFY_EQ(a->states, b->states, title);
    MAXQ_VERIFY_EQ(a->inputs, b->inputs, title);
    MAXQ_VERIFY_EQ(a->outputs, b->outputs, title);
  }
  const NamedMatrix* k = r.findMatrix("ThVC");
  MAXQ_VERIFY_NE(k, nullptr);
  QVERIFY(bitEqual(k->value, q.findMatrix("ThVC")->value));
  MAXQ_VERIFY_EQ(k->description, q.findMatrix("ThVC")->description);
  MAXQ_VERIFY_EQ(k->rowNames, q.findMatrix("ThVC")->rowNames);
  MAXQ_VERIFY_EQ(k->colNames, q.findMatrix("ThVC")->colNames);
  MAXQ_VERIFY_EQ(r.findMatrix("Empty")->value.cols(), 4);
  MAXQ_VERIFY_EQ(r.findMatrix("Empty")->value.rows(), 0);
  // Negative zero survives.
  QVERIFY(std::signbit(r.findSystem("Shuttle with RLB, Max-Q")->A(0, 0)));
  // Second generation text is identical.
  MAXQ_VERIFY_EQ(r.toText(), text);
  // Through the disk as well.
  std::string dir = maxq::test::freshTempDir("qdr_roundtrip");
  QVERIFY(q.save(dir + "/s.Qdr", diag));
  QdrFile d = QdrFile::load(dir + "/s.Qdr", diag);
  QVERIFY(!diag.hasErrors());
  MAXQ_VERIFY_EQ(d.toText(), text);
}

void TestQdrFile::qdrFileSignalDefinitionsRoundTrip() {
  for (const Signal& s : {Signal{"p", "rad/s"}, Signal{"q (pitch)", ""}, Signal{"plain", ""},
                          Signal{"Nz at (x=30)", "ft/s^2 (g)"}, Signal{"", "rad"}}) {
    MAXQ_VERIFY_EQ(parseSignalDefinition(formatSignalDefinition(s)), s, formatSignalDefinition(s));
  }
  MAXQ_VERIFY_EQ(formatSignalDefinition({"q (pitch)", ""}), "q (pitch) ()");
}

void TestQdrFile::qdrFileOverwriteRules() {
  QdrFile q;
  StateSpace a = sampleSystem("Sys", 2, 1, 1, 1);
  StateSpace b = sampleSystem("Sys", 3, 1, 1, 2);
  MAXQ_VERIFY_EQ(q.putSystem(a, false), QdrFile::PutResult::Added);
  MAXQ_VERIFY_EQ(q.putSystem(b, false), QdrFile::PutResult::Exists);
  MAXQ_VERIFY_EQ(q.findSystem("Sys")->nstates(), 2);  // unchanged
  q.putSystem(sampleSystem("Other", 1, 1, 1, 3), false);
  MAXQ_VERIFY_EQ(q.putSystem(b, true), QdrFile::PutResult::Replaced);
  MAXQ_VERIFY_EQ(q.findSystem("Sys")->nstates(), 3);
  MAXQ_VERIFY_EQ(q.systemTitles(),
                 (std::vector<std::string>{"Sys", "Other"}));  // replaced in place
  NamedMatrix m{"K", "", Eigen::MatrixXd::Ones(2, 2), {}, {}};
  MAXQ_VERIFY_EQ(q.putMatrix(m, false), QdrFile::PutResult::Added);
  m.value *= 2;
  MAXQ_VERIFY_EQ(q.putMatrix(m, false), QdrFile::PutResult::Exists);
  MAXQ_VERIFY_EQ(q.findMatrix("K")->value(0, 0), 1.0);
  MAXQ_VERIFY_EQ(q.putMatrix(m, true), QdrFile::PutResult::Replaced);
  MAXQ_VERIFY_EQ(q.findMatrix("K")->value(0, 0), 2.0);
  // A system and a matrix may share a name: they are different kinds.
  NamedMatrix same{"Sys", "", Eigen::MatrixXd::Ones(1, 1), {}, {}};
  MAXQ_VERIFY_EQ(q.putMatrix(same, false), QdrFile::PutResult::Added);
  QVERIFY(q.removeSystem("Other"));
  QVERIFY(!q.removeSystem("Other"));
  QVERIFY(q.removeMatrix("K"));
  MAXQ_VERIFY_EQ(q.systemTitles().size(), 1u);
}

void TestQdrFile::qdrFileMissingFileLoadsEmpty() {
  Diagnostics diag;
  QdrFile q = QdrFile::load(maxq::test::freshTempDir("qdr_missing") + "/none.Qdr", diag);
  QVERIFY(q.empty());
  QVERIFY(diag.empty());
}

void TestQdrFile::qdrFileMalformedFilesReportFileAndLine() {
  struct Case {
    std::string text;
    std::string expected;  // first diagnostic
  };
  const std::string sep = "-----\n";
  const std::vector<Case> cases = {
      {"STATE-SPACE SYSTEM ......\n\n",
       "b.Qdr:2: error: missing system title on the line after the header"},
      {"STATE-SPACE SYSTEM ......\nT\nNumber of Inputs, Outputs = 1 1\n",
       "b.Qdr:3: error: expected 'Number of Inputs, Outputs, States = ...', found 'Number of Inputs, Outputs = 1 1'"},
      {"STATE-SPACE SYSTEM ......\nT\nNumber of Inputs, Outputs, States = 1 1\n",
       "b.Qdr:3: error: expected 3 integers after 'Number of Inputs, Outputs, States =', found 2"},
      {"STATE-SPACE SYSTEM ......\nT\nNumber of Inputs, Outputs, States = 1 1 1\nMatrix A   Size = 1 X 2\n",
       "b.Qdr:4: error: matrix A has size '1 X 2', expected 1 X 1 (from 'Number of Inputs, Outputs, States')"},
      {"STATE-SPACE SYSTEM ......\nT\nNumber of Inputs, Outputs, States = 1 1 1\nMatrix A   Size = 1 X 1\n1.0\n"
       "Matrix B   Size = 1 X 1\nabc\n",
       "b.Qdr:7: error: matrix B: expected 1 values, found 0 before 'abc'"},
      {"STATE-SPACE SYSTEM ......\nT\nNumber of Inputs, Outputs, States = 0 0 2\nMatrix A   Size = 2 X 2\n1 2\n3\n"
       "Matrix B   Size = 2 X 0\n",
       "b.Qdr:7: error: matrix A: expected 4 values, found 3 before 'Matrix B   Size = 2 X 0'"},
      {"STATE-SPACE SYSTEM ......\nT\nNumber of Inputs, Outputs, States = 0 0 1\nMatrix A   Size = 1 X 1\n1\n"
       "Matrix B   Size = 1 X 0\nMatrix C   Size = 0 X 1\nMatrix D   Size = 0 X 0\nDefinitions of States = 1\n"
       "    2  x\n",
       "b.Qdr:10: error: expected definition of States 1 ('1  name (unit)'), found '2  x'"},
      {"MATRIX ......\nK\nSize = 1 X 1\n5\nbogus\n",
       "b.Qdr:5: error: expected a line of dashes ending the matrix 'K', found 'bogus'"},
      {"MATRIX ......\nHuge\nSize = 4000000000 X 4000000000\n1\n",
       "b.Qdr:3: error: matrix 'Huge': size 4000000000 X 4000000000 is larger than the file could hold"},
      {"GARBAGE HERE\n",
       "b.Qdr:1: error: expected an entry header 'STATE-SPACE SYSTEM ......' or 'MATRIX ......', found 'GARBAGE HERE'"},
      {"MATRIX ......\nK\nSize = 1 X 1\n5\n" + sep + "MATRIX ......\nK\nSize = 1 X 1\n6\n" + sep,
       "b.Qdr:7: error: duplicate matrix name 'K': already defined at line 2; this entry is ignored"},
  };
  for (const auto& c : cases) {
    Diagnostics diag;
    QdrFile::parseText(c.text, "b.Qdr", diag);
    QVERIFY2(diag.hasErrors(), MAXQ_MSG(c.text));
    MAXQ_VERIFY_EQ(diag.all()[0].format(), c.expected, c.text);
  }
  // Recovery: a bad entry does not hide the good ones after it.
  Diagnostics diag;
  QdrFile q = QdrFile::parseText("MATRIX ......\nBad\nSize = 1 X 1\nx\n" + sep +
                                     "MATRIX ......\nGood\nSize = 1 X 1\n7\n" + sep,
                                 "b.Qdr", diag);
  MAXQ_VERIFY_EQ(diag.errorCount(), 1);
  MAXQ_VERIFY_NE(q.findMatrix("Good"), nullptr);
  MAXQ_VERIFY_EQ(q.findMatrix("Good")->value(0, 0), 7.0);
}

void TestQdrFile::atomicWriteInjectedFailuresLeaveTheOldFileByteIdentical() {
  std::string dir = maxq::test::freshTempDir("qdr_atomic");
  const std::string path = dir + "/keep.Qdr";
  QdrFile q = sampleFile();
  Diagnostics diag;
  QVERIFY(q.save(path, diag));
  const std::string before = maxq::test::readFile(path);
  QdrFile bigger = q;
  bigger.putSystem(sampleSystem("Added later", 30, 5, 5, 99), false);
  for (const char* step : {"create", "write", "fsync", "rename"}) {
    setWriteFaultHookForTesting([&](const std::string& s) { return s == step; });
    Diagnostics d;
    QVERIFY2(!bigger.save(path, d), MAXQ_MSG(step));
    setWriteFaultHookForTesting(nullptr);
    QVERIFY2(d.hasErrors(), MAXQ_MSG(step));
    MAXQ_VERIFY_NE(d.all()[0].format().find("any existing file was left unchanged"),
                   std::string::npos);
    MAXQ_VERIFY_EQ(maxq::test::readFile(path), before, step);
    // No temporary file is left behind.
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
      (void)e;
      ++files;
    }
    MAXQ_VERIFY_EQ(files, 1, step);
  }
  // A write into a folder that does not exist fails cleanly too.
  Diagnostics d;
  QVERIFY(!bigger.save(dir + "/no/such/folder/x.Qdr", d));
  QVERIFY(d.hasErrors());
  // And an unhindered save does replace the file.
  QVERIFY(bigger.save(path, diag));
  MAXQ_VERIFY_NE(maxq::test::readFile(path), before);
  Diagnostics d2;
  MAXQ_VERIFY_NE(QdrFile::load(path, d2).findSystem("Added later"), nullptr);
}

// FileDurability::Regenerable: the same atomic replacement (other steps' failures still leave the
// old file byte-identical and no temporary), without the flush (an injected fsync failure does
// not reach it, where it fails a Durable write).
void TestQdrFile::regenerableWritesSkipTheFlushOnly() {
  const std::string dir = maxq::test::freshTempDir("qdr_regenerable");
  const std::string path = dir + "/result.csv";
  Diagnostics diag;
  QVERIFY(writeFileAtomically(path, "old\n", diag, FileDurability::Regenerable));
  for (const char* step : {"create", "write", "rename"}) {
    setWriteFaultHookForTesting([&](const std::string& s) { return s == step; });
    Diagnostics d;
    QVERIFY2(!writeFileAtomically(path, "new\n", d, FileDurability::Regenerable), MAXQ_MSG(step));
    setWriteFaultHookForTesting(nullptr);
    MAXQ_VERIFY_EQ(maxq::test::readFile(path), std::string("old\n"), step);
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
      (void)e;
      ++files;
    }
    MAXQ_VERIFY_EQ(files, 1, step);
  }
  setWriteFaultHookForTesting([](const std::string& s) { return s == "fsync"; });
  Diagnostics durable, regenerable;
  const bool durableOk = writeFileAtomically(path, "durable\n", durable);
  const bool regenerableOk =
      writeFileAtomically(path, "new\n", regenerable, FileDurability::Regenerable);
  setWriteFaultHookForTesting(nullptr);
  QVERIFY(!durableOk);
  QVERIFY2(regenerableOk, regenerable.toString().c_str());
  MAXQ_VERIFY_EQ(maxq::test::readFile(path), std::string("new\n"));
}

void TestQdrFile::atomicWriteReadOnlyFolderFailsAndKeepsTheOldFile() {
  std::string dir = maxq::test::freshTempDir("qdr_readonly");
  const std::string path = dir + "/keep.Qdr";
  Diagnostics diag;
  QVERIFY(sampleFile().save(path, diag));
  const std::string before = maxq::test::readFile(path);
  fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
  QdrFile q;
  Diagnostics d;
  const bool saved = q.save(path, d);
  fs::permissions(dir, fs::perms::owner_all);
  if (geteuid() == 0) {
    // root ignores folder permissions; the injected failures above cover this path.
    QVERIFY(saved);
  } else {
    QVERIFY(!saved);
    QVERIFY(d.hasErrors());
    MAXQ_VERIFY_EQ(maxq::test::readFile(path), before);
  }
}

QTEST_GUILESS_MAIN(TestQdrFile)
#include "test_qdr_file.moc"
