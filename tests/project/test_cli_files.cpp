// maxq-cli file verbs through runCli: batch, list, show, export, import; exit codes 0 / 1 / 2,
// outputs, and the systems file never partially written.

#include <filesystem>
#include <sstream>

#include "commands.hpp"
#include "io/matlab.hpp"
#include "io/qdr_file.hpp"
#include "cli_run.hpp"
#include "test_support.hpp"

using namespace maxq;
namespace fs = std::filesystem;

namespace {

using maxq::test::CliRun;
CliRun runVerb(const std::vector<std::string>& args) { return maxq::test::runCli(args); }

const std::string kSep(50, '-');

// A folder with an .Inp that imports a system from ASCII files and a matrix, then exports.
std::string makeProject(const std::string& name) {
  const std::string dir = maxq::test::freshTempDir(name);
  maxq::test::writeFile(dir + "/a.txt", " 0 1\n -4 -0.5\n");
  maxq::test::writeFile(dir + "/b.txt", " 0\n 1\n");
  maxq::test::writeFile(dir + "/c.txt", " 1 0\n");
  maxq::test::writeFile(dir + "/d.txt", " 0\n");
  maxq::test::writeFile(dir + "/k.txt", " 1 2 3\n 4 5 6\n");
  maxq::test::writeFile(dir + "/Proj.Inp",
                        "BATCH MODE INSTRUCTIONS ......\n"
                        "Everything\n"
                        "Import from Matlab : Plant\n"
                        "Import from Matlab : Gain\n"
                        "Convert to Matlab  : Export\n" +
                            kSep +
                            "\n"
                            "IMPORT FROM MATLAB FORMAT ......\n"
                            "Plant\n"
                            "System Title  : Short period \"pitch\" plant\n"
                            "A Matrix File : a.txt\n"
                            "B Matrix File : b.txt\n"
                            "C Matrix File : c.txt\n"
                            "D Matrix File : d.txt\n" +
                            kSep +
                            "\n"
                            "IMPORT FROM MATLAB FORMAT ......\n"
                            "Gain\n"
                            "Matrix Name : ThVC\n"
                            "Matrix File : k.txt\n" +
                            kSep +
                            "\n"
                            "CONVERT TO MATLAB FORMAT ......\n"
                            "Export\n"
                            "System Title : Short period \"pitch\" plant\n"
                            "File Name    : plant.m\n"
                            "Matrix Name  : ThVC\n"
                            "File Name    : ThVC.mat\n" +
                            kSep + "\n");
  return dir;
}

}  // namespace

class TestCliFiles : public QObject {
  Q_OBJECT
 private slots:
  void batchListShowExportImport();
  void inputErrorsExitOneUsageErrorsExitTwo();
};

void TestCliFiles::batchListShowExportImport() {
  const std::string dir = makeProject("cli_files");
  const std::string inp = dir + "/Proj.Inp", qdr = dir + "/Proj.Qdr";

  CliRun r = runVerb({"batch", inp});
  MAXQ_VERIFY_EQ(r.code, 0, r.err);
  MAXQ_VERIFY_NE(r.out.find("Saved " + qdr), std::string::npos, r.out);
  QVERIFY(fs::exists(dir + "/plant.m"));
  QVERIFY(fs::exists(dir + "/ThVC.mat"));

  // Rerun without --overwrite: exit 1, the file unchanged; with --overwrite: 0.
  const std::string before = maxq::test::readFile(qdr);
  r = runVerb({"batch", inp});
  MAXQ_VERIFY_EQ(r.code, 1);
  MAXQ_VERIFY_NE(
      r.err.find(inp + ":9: error: system 'Short period \"pitch\" plant' already exists in " + qdr +
                 "; use --overwrite to replace it"),
      std::string::npos, r.err);
  MAXQ_VERIFY_NE(r.err.find("was not changed"), std::string::npos);
  MAXQ_VERIFY_EQ(maxq::test::readFile(qdr), before);
  r = runVerb({"batch", inp, "--overwrite", "--quiet"});
  MAXQ_VERIFY_EQ(r.code, 0, r.err);
  MAXQ_VERIFY_EQ(r.out, "");
  r = runVerb({"batch", inp, "--dataset", "Gain", "--overwrite"});
  MAXQ_VERIFY_EQ(r.code, 0, r.err);

  r = runVerb({"list", inp});
  MAXQ_VERIFY_EQ(r.code, 0);
  MAXQ_VERIFY_EQ(
      r.out,
      "BATCH MODE INSTRUCTIONS\tEverything\nIMPORT FROM MATLAB FORMAT\tPlant\nIMPORT FROM MATLAB FORMAT\tGain\n"
      "CONVERT TO MATLAB FORMAT\tExport\n");
  r = runVerb({"list", qdr});
  MAXQ_VERIFY_EQ(r.code, 0);
  MAXQ_VERIFY_EQ(r.out, "system\tShort period \"pitch\" plant\nmatrix\tThVC\n");

  r = runVerb({"show", qdr, "--system", "Short period \"pitch\" plant", "--json"});
  MAXQ_VERIFY_EQ(r.code, 0, r.err);
  MAXQ_VERIFY_EQ(
      r.out,
      "{\"kind\":\"system\",\"title\":\"Short period \\\"pitch\\\" plant\",\"nstates\":2,\"ninputs\":1,"
      "\"noutputs\":1,\"states\":[{\"name\":\"x1\",\"unit\":\"\"},{\"name\":\"x2\",\"unit\":\"\"}],"
      "\"inputs\":[{\"name\":\"u1\",\"unit\":\"\"}],\"outputs\":[{\"name\":\"y1\",\"unit\":\"\"}],"
      "\"A\":[[0.0000000000000000e+00,1.0000000000000000e+00],[-4.0000000000000000e+00,-5.0000000000000000e-01]],"
      "\"B\":[[0.0000000000000000e+00],[1.0000000000000000e+00]],"
      "\"C\":[[1.0000000000000000e+00,0.0000000000000000e+00]],\"D\":[[0.0000000000000000e+00]]}\n");
  r = runVerb({"show", qdr, "--matrix", "ThVC", "--json"});
  MAXQ_VERIFY_EQ(r.code, 0);
  MAXQ_VERIFY_NE(r.out.find("\"rows\":2,\"cols\":3"), std::string::npos, r.out);
  MAXQ_VERIFY_NE(
      r.out.find("[4.0000000000000000e+00,5.0000000000000000e+00,6.0000000000000000e+00]"),
      std::string::npos);
  r = runVerb({"show", qdr, "--matrix", "ThVC"});
  MAXQ_VERIFY_EQ(r.code, 0);
  MAXQ_VERIFY_EQ(r.out.rfind("Matrix: ThVC\n", 0), 0u, r.out);

  r = runVerb(
      {"export", qdr, "--system", "Short period \"pitch\" plant", "--mfile", dir + "/sp.m"});
  MAXQ_VERIFY_EQ(r.code, 0, r.err);
  r = runVerb({"export", qdr, "--matrix", "ThVC", "--mat", dir + "/K5.mat", "--mat5"});
  MAXQ_VERIFY_EQ(r.code, 0, r.err);
  MAXQ_VERIFY_EQ(maxq::test::readFile(dir + "/K5.mat").substr(0, 10), "MATLAB 5.0");
  r = runVerb({"export", qdr, "--matrix", "ThVC", "--mat", dir + "/K.mat"});
  MAXQ_VERIFY_EQ(r.code, 0, r.err);
  MAXQ_VERIFY_MATRIX_NEAR(maxq::test::readAsciiMatrix(dir + "/K.mat"),
                          (Eigen::MatrixXd(2, 3) << 1, 2, 3, 4, 5, 6).finished(), 0);

  // Import the exported m-file under a new title, then the ASCII pieces.
  r = runVerb({"import", qdr, "--mfile", dir + "/sp.m", "--title", "Copy"});
  MAXQ_VERIFY_EQ(r.code, 0, r.err);
  MAXQ_VERIFY_EQ(r.out, "added system 'Copy' in " + qdr + "\n");
  r = runVerb({"import", qdr, "--mfile", dir + "/sp.m", "--title", "Copy"});
  MAXQ_VERIFY_EQ(r.code, 1);
  MAXQ_VERIFY_EQ(r.err,
                 qdr + ": error: system 'Copy' already exists; use --overwrite to replace it\n");
  r = runVerb({"import", qdr, "--mfile", dir + "/sp.m", "--title", "Copy", "--overwrite"});
  MAXQ_VERIFY_EQ(r.code, 0);
  MAXQ_VERIFY_EQ(r.out, "replaced system 'Copy' in " + qdr + "\n");
  r = runVerb({"import", qdr, "--title", "Pieces", "--A", dir + "/a.txt", "--B", dir + "/b.txt",
               "--C", dir + "/c.txt", "--D", dir + "/d.txt"});
  MAXQ_VERIFY_EQ(r.code, 0, r.err);
  r = runVerb({"import", qdr, "--matrix", "K2", "--ascii", dir + "/k.txt"});
  MAXQ_VERIFY_EQ(r.code, 0, r.err);
  r = runVerb({"list", qdr});
  MAXQ_VERIFY_EQ(
      r.out,
      "system\tShort period \"pitch\" plant\nmatrix\tThVC\nsystem\tCopy\nsystem\tPieces\nmatrix\tK2\n");
  Diagnostics d;
  QdrFile q = QdrFile::load(qdr, d);
  MAXQ_VERIFY_MATRIX_NEAR(q.findSystem("Copy")->A, q.findSystem("Pieces")->A, 0);
}

void TestCliFiles::inputErrorsExitOneUsageErrorsExitTwo() {
  const std::string dir = makeProject("cli_errors");
  const std::string inp = dir + "/Proj.Inp", qdr = dir + "/Proj.Qdr";
  MAXQ_VERIFY_EQ(runVerb({"batch", inp}).code, 0);
  const std::string before = maxq::test::readFile(qdr);

  // Usage errors.
  MAXQ_VERIFY_EQ(runVerb({"batch"}).code, 2);
  MAXQ_VERIFY_EQ(runVerb({"batch", inp, "--bogus"}).code, 2);
  CliRun r = runVerb({"batch", inp, "--dataset"});
  MAXQ_VERIFY_EQ(r.code, 2);
  MAXQ_VERIFY_NE(r.err.find("unknown option or missing value '--dataset'"), std::string::npos,
                 r.err);
  MAXQ_VERIFY_EQ(runVerb({"list"}).code, 2);
  MAXQ_VERIFY_EQ(runVerb({"list", dir + "/a.txt"}).code, 2);
  MAXQ_VERIFY_EQ(runVerb({"show", qdr}).code, 2);
  MAXQ_VERIFY_EQ(runVerb({"show", qdr, "--system", "x", "--matrix", "y"}).code, 2);
  MAXQ_VERIFY_EQ(runVerb({"export", qdr, "--system", "x"}).code, 2);
  MAXQ_VERIFY_EQ(runVerb({"export", qdr, "--matrix", "ThVC", "--mfile", "a.m", "--mat5"}).code, 2);
  MAXQ_VERIFY_EQ(runVerb({"import", qdr, "--A", "a.txt"}).code, 2);
  MAXQ_VERIFY_EQ(runVerb({"import", qdr, "--title", "T", "--A", "a", "--B", "b", "--C", "c"}).code,
                 2);

  // Input errors.
  r = runVerb({"batch", dir + "/none.Inp"});
  MAXQ_VERIFY_EQ(r.code, 1);
  MAXQ_VERIFY_NE(r.err.find(dir + "/none.Inp: error: cannot open the input file for reading"),
                 std::string::npos);
  r = runVerb({"batch", inp, "--dataset", "Nope"});
  MAXQ_VERIFY_EQ(r.code, 1);
  MAXQ_VERIFY_NE(r.err.find("no dataset titled 'Nope'"), std::string::npos);
  r = runVerb({"show", qdr, "--system", "Nope"});
  MAXQ_VERIFY_EQ(r.code, 1);
  MAXQ_VERIFY_EQ(
      r.err, qdr + ": error: no system titled 'Nope' (it has: 'Short period \"pitch\" plant')\n");
  r = runVerb({"show", dir + "/none.Qdr", "--system", "x"});
  MAXQ_VERIFY_EQ(r.code, 1);
  MAXQ_VERIFY_EQ(runVerb({"list", dir + "/none.Qdr"}).code, 1);
  r = runVerb(
      {"export", qdr, "--system", "Short period \"pitch\" plant", "--mfile", dir + "/bad-name.m"});
  MAXQ_VERIFY_EQ(r.code, 1);
  MAXQ_VERIFY_NE(r.err.find("bad m-file name 'bad-name.m'"), std::string::npos, r.err);
  QVERIFY(!fs::exists(dir + "/bad-name.m"));
  maxq::test::writeFile(dir + "/bad.txt", "1 2\n3\n");
  r = runVerb({"import", qdr, "--matrix", "Bad", "--ascii", dir + "/bad.txt"});
  MAXQ_VERIFY_EQ(r.code, 1);
  MAXQ_VERIFY_EQ(
      r.err, dir + "/bad.txt:2: error: row 2 has 1 values, expected 2 (as in row 1 at line 1)\n");
  maxq::test::writeFile(dir + "/b3.txt", "0\n1\n2\n");
  r = runVerb({"import", qdr, "--title", "T", "--A", dir + "/a.txt", "--B", dir + "/b3.txt", "--C",
               dir + "/c.txt", "--D", dir + "/d.txt"});
  MAXQ_VERIFY_EQ(r.code, 1);
  MAXQ_VERIFY_NE(r.err.find("matrix B is 3x1, expected 2x1"), std::string::npos, r.err);
  // None of the failures touched the systems file.
  MAXQ_VERIFY_EQ(maxq::test::readFile(qdr), before);

  // A malformed .Qdr: list, show, import and batch refuse it and leave it as it is.
  maxq::test::writeFile(qdr, before + "MATRIX ......\nBroken\nSize = 2 X 2\n1 2 3\n");
  const std::string broken = maxq::test::readFile(qdr);
  MAXQ_VERIFY_EQ(runVerb({"list", qdr}).code, 1);
  MAXQ_VERIFY_EQ(runVerb({"show", qdr, "--matrix", "ThVC"}).code, 1);
  r = runVerb({"import", qdr, "--matrix", "K3", "--ascii", dir + "/k.txt"});
  MAXQ_VERIFY_EQ(r.code, 1);
  MAXQ_VERIFY_NE(r.err.find("the systems file has errors and was not changed"), std::string::npos);
  MAXQ_VERIFY_EQ(runVerb({"batch", inp, "--overwrite"}).code, 1);
  MAXQ_VERIFY_EQ(maxq::test::readFile(qdr), broken);
}

QTEST_GUILESS_MAIN(TestCliFiles)
#include "test_cli_files.moc"
