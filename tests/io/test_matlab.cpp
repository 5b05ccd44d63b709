// Matlab / Octave interchange: every exported m-file, ASCII and MAT v5 file is read back by
// Octave (one Octave run checks them all) and compared with reference data written by the test
// helper (an independent writer); imports round-trip our exports and Octave's own `save -ascii`.

#include <cstring>
#include <filesystem>
#include <map>
#include <random>
#include <sstream>

#include "io/matlab.hpp"
#include "test_support.hpp"

using namespace maxq;
namespace fs = std::filesystem;

namespace {

Eigen::MatrixXd randomMatrix(int r, int c, unsigned seed, double scale = 1.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> e(-12, 12);
  Eigen::MatrixXd m(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = scale * std::ldexp(u(rng), e(rng));
  return m;
}

StateSpace system(const std::string& title, int n, int m, int p, unsigned seed) {
  StateSpace s = makeStateSpace(randomMatrix(n, n, seed), randomMatrix(n, m, seed + 1),
                                randomMatrix(p, n, seed + 2), randomMatrix(p, m, seed + 3), title);
  if (n > 0) s.states[0] = {"Pitch Rate q", "rad/sec"};
  if (m > 0) s.inputs[0] = {"Gimbal (engine 1)", ""};
  return s;
}

bool bitEqual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         (a.size() == 0 ||
          std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0);
}

}  // namespace

class TestMatlab : public QObject {
  Q_OBJECT
 private slots:
  void matlabNamesIdentifierRules();
  void exportToMatlabIsOnePathForEveryItemAndFormat();
  void matlabExportMFileLayout();
  void matlabExportOctaveReadsEveryExportedFile();
  void matlabImportOwnMFileRoundTripIsBitExact();
  void matlabImportSimpleAssignmentForms();
  void matlabImportErrorsNameTheFileAndLine();
};

// exportToMatlab (the path of the CONVERT dataset, `maxq-cli export` and the GUI): each item and
// format writes the files matlabExportFiles names, with the same bytes as the single-purpose
// writers; a missing item lists what the file has; a bad m-file name writes nothing.
void TestMatlab::exportToMatlabIsOnePathForEveryItemAndFormat() {
  const std::string dir = maxq::test::freshTempDir("matlab_one_path");
  QdrFile q;
  const StateSpace s = system("Plant", 3, 2, 1, 7);
  q.putSystem(s, false);
  NamedMatrix k;
  k.name = "Kmix";
  k.value = randomMatrix(2, 3, 9);
  q.putMatrix(k, false);
  using Spec = MatlabExportSpec;
  struct Case {
    Spec::Item item;
    Spec::Format format;
    std::string file;
    std::vector<std::string> written;
  };
  const std::vector<Case> cases = {
      {Spec::Item::System, Spec::Format::MFile, "plant.m", {"plant.m"}},
      {Spec::Item::System,
       Spec::Format::Ascii,
       "abcd.txt",
       {"abcd_A.txt", "abcd_B.txt", "abcd_C.txt", "abcd_D.txt"}},
      {Spec::Item::System, Spec::Format::Mat5, "plant5.mat", {"plant5.mat"}},
      {Spec::Item::Matrix, Spec::Format::MFile, "kmix.m", {"kmix.m"}},
      {Spec::Item::Matrix, Spec::Format::Ascii, "ThVC.mat", {"ThVC.mat"}},
      {Spec::Item::Matrix, Spec::Format::Mat5, "K5.mat", {"K5.mat"}},
  };
  for (const Case& c : cases) {
    Spec spec;
    spec.item = c.item;
    spec.name = c.item == Spec::Item::System ? "Plant" : "Kmix";
    spec.format = c.format;
    spec.path = dir + "/" + c.file;
    spec.source = "P.Qdr";
    std::vector<std::string> expected;
    for (const auto& w : c.written) expected.push_back(dir + "/" + w);
    MAXQ_VERIFY_EQ(matlabExportFiles(spec), expected);
    Diagnostics d;
    QVERIFY2(exportToMatlab(q, spec, d), MAXQ_MSG(d.toString()));
    for (const auto& f : expected) QVERIFY2(fs::exists(f), MAXQ_MSG(f));
  }
  // Same bytes as the writers each front end used to call.
  MAXQ_VERIFY_EQ(maxq::test::readFile(dir + "/plant.m"), systemMFileText(s, "plant", "P.Qdr"));
  MAXQ_VERIFY_EQ(maxq::test::readFile(dir + "/abcd_C.txt"), asciiMatrixText(s.C));
  MAXQ_VERIFY_EQ(maxq::test::readFile(dir + "/plant5.mat"),
                 mat5Bytes({{"A", s.A}, {"B", s.B}, {"C", s.C}, {"D", s.D}}));
  MAXQ_VERIFY_EQ(maxq::test::readFile(dir + "/kmix.m"),
                 matrixMFileText(*q.findMatrix("Kmix"), "kmix", "P.Qdr"));
  MAXQ_VERIFY_EQ(maxq::test::readFile(dir + "/K5.mat"),
                 mat5Bytes({{"K5", q.findMatrix("Kmix")->value}}));
  QCOMPARE(formatFromExtension("x.m"), Spec::Format::MFile);
  QCOMPARE(formatFromExtension("x.mat"), Spec::Format::Ascii);

  Spec missing;
  missing.name = "Nope";
  missing.path = dir + "/nope.m";
  missing.source = "P.Qdr";
  missing.nameWhere = {"P.Inp", 12};
  Diagnostics d;
  QVERIFY(!exportToMatlab(q, missing, d));
  MAXQ_VERIFY_EQ(
      d.all().at(0).format(),
      "P.Inp:12: error: cannot export system 'Nope': no system with this title in P.Qdr (it has: 'Plant')");
  Spec badName;
  badName.name = "Plant";
  badName.path = dir + "/bad-name.m";
  badName.pathWhere = {"P.Inp", 13};
  Diagnostics d2;
  QVERIFY(!exportToMatlab(q, badName, d2));
  MAXQ_VERIFY_EQ(d2.all().at(0).where.line, 13);
  QVERIFY(!fs::exists(dir + "/bad-name.m"));
}

void TestMatlab::matlabNamesIdentifierRules() {
  std::string why;
  QVERIFY(isMatlabIdentifier("vehicle"));
  QVERIFY(isMatlabIdentifier("vehicle_eo2"));
  QVERIFY(isMatlabIdentifier(std::string(63, 'a')));
  QVERIFY(!(isMatlabIdentifier(std::string(64, 'a'), &why)));
  MAXQ_VERIFY_EQ(why, "it has 64 characters, at most 63 are allowed");
  QVERIFY(!isMatlabIdentifier("2fast", &why));
  MAXQ_VERIFY_EQ(why, "it must start with a letter");
  QVERIFY(!isMatlabIdentifier("_x", &why));
  QVERIFY(!isMatlabIdentifier("vehicle-eo", &why));
  MAXQ_VERIFY_EQ(why, "it contains '-'; only letters, digits and '_' are allowed");
  QVERIFY(!isMatlabIdentifier("", &why));
  Diagnostics diag;
  std::string fn;
  QVERIFY(!mFileFunctionName("out/vehicle-eo.m", fn, diag, {}));
  QVERIFY(!mFileFunctionName("out/vehicle.txt", fn, diag, {}));
  QVERIFY(mFileFunctionName("out/vehicle.m", fn, diag, {}));
  MAXQ_VERIFY_EQ(fn, "vehicle");
  MAXQ_VERIFY_EQ(diag.errorCount(), 2);
  MAXQ_VERIFY_EQ(
      diag.all()[0].format(),
      "out/vehicle-eo.m: error: bad m-file name 'vehicle-eo.m': the function name 'vehicle-eo' is not a Matlab "
      "identifier (it contains '-'; only letters, digits and '_' are allowed)");
  MAXQ_VERIFY_EQ(diag.all()[1].format(),
                 "out/vehicle.txt: error: m-file name 'vehicle.txt' must end in '.m'");
}

void TestMatlab::matlabExportMFileLayout() {
  StateSpace s = makeStateSpace(Eigen::MatrixXd::Identity(2, 2) * 0.1, Eigen::MatrixXd::Ones(2, 1),
                                Eigen::MatrixXd(0, 2), Eigen::MatrixXd(0, 1), "Tiny");
  s.states = {{"p", "rad/s"}, {"q", ""}};
  const std::string t = systemMFileText(s, "tiny", "x.Qdr");
  MAXQ_VERIFY_EQ(
      t.rfind("function [A,B,C,D] = tiny\n% System: Tiny\n% Exported by MaxQ from x.Qdr\n", 0), 0u,
      t);
  MAXQ_VERIFY_NE(t.find("% States (2):\n%     1  p (rad/s)\n%     2  q\n"), std::string::npos, t);
  MAXQ_VERIFY_NE(t.find("% Outputs (0):\n"), std::string::npos);
  MAXQ_VERIFY_NE(t.find("A = [\n  0.10000000000000001 0\n  0 0.10000000000000001\n];\n"),
                 std::string::npos, t);
  MAXQ_VERIFY_NE(t.find("C = zeros(0,2);\nD = zeros(0,1);\n"), std::string::npos, t);
}

void TestMatlab::matlabExportOctaveReadsEveryExportedFile() {
  const std::string dir = maxq::test::freshTempDir("matlab_octave");
  std::vector<StateSpace> systems = {
      system("Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec", 12, 5, 7, 1),
      system("Static gain", 0, 3, 24, 2),
      system("No inputs", 4, 0, 2, 3),
      system("Wide rows", 3, 30, 2, 4),
      system("Scalar", 1, 1, 1, 5),
  };
  const std::vector<std::string> names = {"vehicle", "kgain", "free_sys", "wide", "scalar"};
  Diagnostics diag;
  std::ostringstream script;
  script
      << "function check(name, a, r)\n"
         "  if isempty(r); e = 0; else; e = max(abs(a(:) - r(:))) / max(1, max(abs(r(:)))); end\n"
         "  printf('%s %d %d %.6e\\n', name, rows(a), columns(a), e);\n"
         "end\n";
  std::map<std::string, Eigen::MatrixXd> expected;
  for (size_t k = 0; k < systems.size(); ++k) {
    const auto& s = systems[k];
    QVERIFY2(exportSystemMFile(s, dir + "/" + names[k] + ".m", diag, {}, "test.Qdr"),
             MAXQ_MSG(diag.toString()));
    script << "[A,B,C,D] = " << names[k] << ";\n";
    const std::pair<const char*, const Eigen::MatrixXd*> parts[] = {
        {"A", &s.A}, {"B", &s.B}, {"C", &s.C}, {"D", &s.D}};
    for (const auto& [p, m] : parts) {
      const std::string key = names[k] + "_" + p;
      expected[key] = *m;
      if (m->size() > 0) {
        maxq::test::writeAsciiMatrix(dir + "/ref_" + key + ".txt", *m);
        script << "check('" << key << "', " << p << ", load('-ascii', 'ref_" << key << ".txt'));\n";
      } else {
        script << "check('" << key << "', " << p << ", []);\n";
      }
    }
  }
  // A matrix as an ASCII file read the way the Flixan example's run.m does, as an m-file, and as MAT v5.
  NamedMatrix thvc{"ThVC", "mixing logic", randomMatrix(24, 3, 7, 1e-7), {}, {}};
  expected["ThVC_ascii"] = thvc.value;
  expected["ThVC_mfile"] = thvc.value;
  expected["ThVC_mat5"] = thvc.value;
  expected["sys_mat5_A"] = systems[0].A;
  expected["sys_mat5_D"] = systems[0].D;
  expected["sys_mat5_C"] = systems[0].C;
  QVERIFY(exportMatrixAscii(thvc.value, dir + "/ThVC.mat", diag));
  QVERIFY(exportMatrixMFile(thvc, dir + "/thvc_fn.m", diag));
  fs::create_directories(dir + "/bin");
  QVERIFY(exportMat5({{"ThVC", thvc.value}}, dir + "/bin/ThVC.mat", diag));
  QVERIFY(exportMat5(
      {{"A", systems[0].A}, {"B", systems[0].B}, {"C", systems[0].C}, {"D", systems[0].D}},
      dir + "/bin/sys.mat", diag));
  maxq::test::writeAsciiMatrix(dir + "/ref_ThVC.txt", thvc.value);
  maxq::test::writeAsciiMatrix(dir + "/ref_sysA.txt", systems[0].A);
  maxq::test::writeAsciiMatrix(dir + "/ref_sysD.txt", systems[0].D);
  maxq::test::writeAsciiMatrix(dir + "/ref_sysC.txt", systems[0].C);
  script
      << "ref = load('-ascii', 'ref_ThVC.txt');\n"
         "load ThVC.mat -ascii\n"
         "check('ThVC_ascii', ThVC, ref);\n"
         "check('ThVC_mfile', thvc_fn, ref);\n"
         "clear ThVC; S = load('bin/ThVC.mat'); check('ThVC_mat5', S.ThVC, ref);\n"
         "T = load('bin/sys.mat');\n"
         "check('sys_mat5_A', T.A, load('-ascii','ref_sysA.txt'));\n"
         "check('sys_mat5_D', T.D, load('-ascii','ref_sysD.txt'));\n"
         "check('sys_mat5_C', T.C, load('-ascii','ref_sysC.txt'));\n"
         "printf('mat5_B_size %d %d\\n', rows(T.B), columns(T.B));\n"
         // Octave's own ASCII layout, for the import test below.
         "[A,B,C,D] = vehicle; A = A * 3; D = D - 1;\n"
         "save('-ascii', '-double', 'octA.txt', 'A'); save('-ascii', '-double', 'octB.txt', 'B');\n"
         "save('-ascii', '-double', 'octC.txt', 'C'); save('-ascii', '-double', 'octD.txt', 'D');\n";
  MAXQ_RUN_OCTAVE(octaveRun, script.str(), dir);
  const std::string out = octaveRun.out;
  std::map<std::string, std::string> lines;
  std::istringstream is(out);
  std::string name, rest;
  int checked = 0;
  while (is >> name) {
    std::getline(is, rest);
    if (name == "mat5_B_size") {
      MAXQ_VERIFY_EQ(rest, " 12 5");
      continue;
    }
    QVERIFY2(expected.count(name), MAXQ_MSG("unexpected Octave output: " << name << rest));
    std::istringstream rs(rest);
    long r = -1, c = -1;
    double e = 1;
    rs >> r >> c >> e;
    MAXQ_VERIFY_EQ(r, expected[name].rows(), name);
    MAXQ_VERIFY_EQ(c, expected[name].cols(), name);
    MAXQ_VERIFY_LE(e, 1e-12, name);
    ++checked;
  }
  MAXQ_VERIFY_EQ(checked, static_cast<int>(expected.size()), out);

  // Import Octave's save -ascii files: exact (17 significant digits).
  Diagnostics d2;
  auto imported = importSystemAscii(dir + "/octA.txt", dir + "/octB.txt", dir + "/octC.txt",
                                    dir + "/octD.txt", "From Octave", d2);
  QVERIFY2(imported, MAXQ_MSG(d2.toString()));
  MAXQ_VERIFY_MATRIX_NEAR(imported->A, systems[0].A * 3, 1e-15);
  MAXQ_VERIFY_MATRIX_NEAR(imported->B, systems[0].B, 1e-15);
  MAXQ_VERIFY_MATRIX_NEAR(imported->D, systems[0].D.array() - 1.0, 1e-15);
  MAXQ_VERIFY_EQ(imported->title, "From Octave");
  MAXQ_VERIFY_EQ(imported->states.size(), 12u);
}

void TestMatlab::matlabImportOwnMFileRoundTripIsBitExact() {
  const std::string dir = maxq::test::freshTempDir("matlab_import");
  for (const auto& s : {system("Round trip, with (parens)", 9, 4, 3, 11),
                        system("Gain only", 0, 2, 2, 12), system("Autonomous", 3, 0, 0, 13)}) {
    Diagnostics diag;
    QVERIFY(exportSystemMFile(s, dir + "/rt.m", diag));
    auto r = importSystemMFile(dir + "/rt.m", "", diag);
    QVERIFY2(r, MAXQ_MSG(diag.toString()));
    MAXQ_VERIFY_EQ(r->title, s.title);
    QVERIFY(bitEqual(r->A, s.A));
    QVERIFY(bitEqual(r->B, s.B));
    QVERIFY(bitEqual(r->C, s.C));
    QVERIFY(bitEqual(r->D, s.D));
    MAXQ_VERIFY_EQ(r->states, s.states);
    MAXQ_VERIFY_EQ(r->inputs, s.inputs);
    MAXQ_VERIFY_EQ(r->outputs, s.outputs);
  }
}

void TestMatlab::matlabImportSimpleAssignmentForms() {
  const char* text =
      "% a hand-written system\n"
      "A = [0 1; -4, -0.4];   % comment after code\n"
      "B = [0\n"
      "     1];\n"
      "C = [1 0 ...\n"
      "     ];\n"
      "D = 0;\n";
  Diagnostics diag;
  auto s = parseSystemMFile(text, "hand.m", "Hand", diag);
  QVERIFY2(s, MAXQ_MSG(diag.toString()));
  Eigen::MatrixXd A(2, 2);
  A << 0, 1, -4, -0.4;
  QVERIFY(bitEqual(s->A, A));
  MAXQ_VERIFY_EQ(s->B(1, 0), 1.0);
  MAXQ_VERIFY_EQ(s->C.cols(), 2);
  MAXQ_VERIFY_EQ(s->D(0, 0), 0.0);
  MAXQ_VERIFY_EQ(s->states[1].name, "x2");
  // Empty pieces take their size from the others.
  auto g =
      parseSystemMFile("A = []; B = zeros(0,3); C = zeros(2,0); D = eye(2,3);", "g.m", "G", diag);
  QVERIFY2(g, MAXQ_MSG(diag.toString()));
  MAXQ_VERIFY_EQ(g->D.rows(), 2);
  MAXQ_VERIFY_EQ(g->B.cols(), 3);
  MAXQ_VERIFY_EQ(g->nstates(), 0);
}

void TestMatlab::matlabImportErrorsNameTheFileAndLine() {
  struct Case {
    const char* text;
    const char* expected;
  };
  const Case cases[] = {
      {"A = [1 2; 3];\nB=1;C=1;D=1;", "bad.m:1: error: matrix row 2 has 1 values, expected 2"},
      {"A = 1;\nB = [1 x];\nC=1;D=1;",
       "bad.m:2: error: expected a number in the matrix, found 'x'"},
      {"A = 1;\nB = 1;\nC = 1;\n",
       "bad.m: error: matrix 'D' is not assigned in the m-file (expected A, B, C and D)"},
      {"A = [1 2\n3 4\n",
       "bad.m:1: error: unterminated matrix: expected ']' before the end of the file"},
      {"A = [1 2; 3 4];\nB = [1; 1; 1];\nC = [1 0];\nD = 0;",
       "bad.m:2: error: matrix B is 3x1, expected 2x1 (states 2, inputs 1, outputs 1)"},
      {"A = zeros(1000000,1000000);\nB=1;C=1;D=1;",
       "bad.m:1: error: size in zeros(...): '1000000' is out of range: expected an integer from 0 to 10000"},
      // Sizes that were cast from double to long (undefined for 1e300 and inf: UBSan's
      // float-cast-overflow) before the one number parser.
      {"A = zeros(1e300);\nB=1;C=1;D=1;",
       "bad.m:1: error: size in zeros(...): '1e300' is out of range: expected an integer from 0 to 10000"},
      {"A = eye(2, -1e300);\nB=1;C=1;D=1;",
       "bad.m:1: error: size in eye(...): '-1e300' is out of range: expected an integer from 0 to 10000"},
      {"A = eye(Inf);\nB=1;C=1;D=1;",
       "bad.m:1: error: size in eye(...): 'Inf' is not an integer: expected an integer from 0 to 10000"},
      {"A = rand(3);\nB=1;C=1;D=1;",
       "bad.m:1: error: unsupported expression 'rand(3)': expected [ ... ], zeros(r,c), eye(n) or a number"},
  };
  for (const auto& c : cases) {
    Diagnostics diag;
    QVERIFY2(!parseSystemMFile(c.text, "bad.m", "", diag), MAXQ_MSG(c.text));
    QVERIFY2(diag.hasErrors(), MAXQ_MSG(c.text));
    MAXQ_VERIFY_EQ(diag.all()[0].format(), c.expected, c.text);
  }
  Diagnostics diag;
  QVERIFY(!parseAsciiMatrix("1 2\n3\n", "m.txt", diag));
  MAXQ_VERIFY_EQ(diag.all()[0].format(),
                 "m.txt:2: error: row 2 has 1 values, expected 2 (as in row 1 at line 1)");
}

QTEST_GUILESS_MAIN(TestMatlab)
#include "test_matlab.moc"
