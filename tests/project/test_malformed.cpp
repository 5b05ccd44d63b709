// The catalog of malformed input files (tests/io/malformed/*.Inp, one defect each), a data-driven
// test with one row per file: each file is run the way `maxq-cli batch` runs it and must produce
// exactly the expected first error, at the expected line. Files of the "TEST VALUES" keyword exercise the DatasetReader number helpers
// (the numeric datasets themselves belong to other modules).

#include <algorithm>
#include <filesystem>

#include "io/matlab.hpp"
#include "project/batch.hpp"
#include "test_support.hpp"

using namespace maxq;
namespace fs = std::filesystem;

namespace {

struct MalformedCase {
  const char* file;     // in tests/io/malformed/
  const char* dataset;  // run this dataset ("" = the batch dataset)
  int line;             // expected line of the first error (0 = no line)
  const char* message;  // exact text after "error: " ("..." at the end = prefix match)
};

const MalformedCase kCases[] = {
    {"missing_title", "", 3,
     "missing title: expected the title of the 'BATCH MODE INSTRUCTIONS' dataset on the line after its header (found a "
     "blank line)"},
    {"unterminated_dataset", "", 1,
     "dataset 'Run all' is not terminated: expected a line of dashes '-----' before the end of the file"},
    {"unterminated_before_header", "", 4,
     "dataset 'Run all' (header at line 1) is not terminated: expected a line of dashes '-----' before the next header"},
    {"duplicate_title", "", 7,
     "duplicate title 'Export vehicle': a 'CONVERT TO MATLAB FORMAT' dataset with this title is already defined at "
     "line 2"},
    {"batch_unknown_program", "", 3,
     "unknown program 'Flight Vehcle' in batch line: expected one of Convert to Matlab, ..."},
    {"batch_missing_colon", "", 3,
     "missing ':' in batch line 'Convert to Matlab  Export vehicle': expected 'Program : dataset title' (e.g. 'Flight "
     "Vehicle : <title>')"},
    {"batch_missing_dataset", "", 3,
     "batch line refers to a missing dataset: no 'CONVERT TO MATLAB FORMAT' dataset titled 'Export the vehicle' in "
     "{file}"},
    {"batch_wrong_kind", "", 3,
     "batch line refers to 'Export vehicle', which is a 'CONVERT TO MATLAB FORMAT' dataset (line 5), not a 'FLIGHT "
     "VEHICLE INPUT DATA' dataset for 'Flight Vehicle'"},
    {"batch_empty", "", 1,
     "dataset 'Run nothing' ends early: expected 'Program : dataset title' lines (e.g. 'Flight Vehicle : <title>')"},
    {"batch_bad_overwrite_flag", "", 3, "expected the overwrite flag (Yes / No), found 'Maybe'"},
    {"batch_empty_title", "", 3, "expected the title of a dataset after 'Convert to Matlab :'"},
    {"batch_nested", "", 5, "batch dataset 'Inner' cannot be run from another batch dataset"},
    {"no_batch_dataset", "", 0,
     "the input file has no BATCH MODE INSTRUCTIONS dataset; name the datasets to run"},
    {"convert_unknown_system", "Export vehicle", 3,
     "cannot export system 'Vehicle at Max-Q': no system with this title in {qdrName} (it has: 'Vehicle')"},
    {"convert_unknown_matrix", "Export mixing matrix", 3,
     "cannot export matrix 'ThVC': no matrix with this name in {qdrName} (it has none)"},
    {"convert_bad_mfile_name", "Export engine-out vehicle", 4,
     "bad m-file name 'vehicle-eo.m': the function name 'vehicle-eo' is not a Matlab identifier (it contains '-'; "
     "only letters, digits and '_' are allowed)"},
    {"convert_file_before_system", "Export vehicle", 3,
     "'File Name' before any 'System Title' or 'Matrix Name' line"},
    {"convert_missing_file", "Export vehicle", 3,
     "expected a 'File Name : <path>' line after 'System : Vehicle'"},
    {"convert_bad_format", "Export vehicle", 5,
     "expected the Matlab file format (m-file / ascii / mat5), found 'excel'"},
    {"convert_unexpected_line", "Export vehicle", 4,
     "unexpected line 'Colour : ...': expected 'System Title : <title>', 'Matrix Name : <name>', 'File Name : <path>' "
     "or 'Format : m-file / ascii / mat5'"},
    {"convert_missing_colon", "Export vehicle", 3,
     "missing ':' in 'System Title   Vehicle': expected 'System Title : <title>', 'Matrix Name : <name>', 'File Name "
     ": <path>' or 'Format : m-file / ascii / mat5'"},
    {"convert_empty", "Export nothing", 1,
     "dataset 'Export nothing' ends early: expected 'System Title : <title>' or 'Matrix Name : <name>'"},
    {"convert_second_file", "Export vehicle", 5,
     "a second 'File Name' for system 'Vehicle' (first at line 4)"},
    {"values_non_number", "", 3, "expected a number for value 3 of Ixx Iyy Izz, found '2.7E8x'"},
    {"values_wrong_count", "", 3, "expected 3 values (Ixx Iyy Izz) after ':', found 2"},
    {"values_missing_colon", "", 3,
     "missing ':' in 'Inertia Ixx Iyy Izz (slug-ft^2)   3.0E7 2.6E8 2.7E8': expected 'Ixx Iyy Izz : value(s)'"},
    {"values_integer_range", "", 4,
     "expected an integer between 0 and 20 for the number of engines, found '99'"},
    {"values_ends_early", "", 1, "dataset 'Numbers' ends early: expected the number of engines"},
};

// The reader for the test-only "TEST VALUES" dataset: inertias then the number of engines.
Diagnostics readTestValues(const std::string& path) {
  Diagnostics diag;
  InpFile f = readInpFile(path, diag);
  for (const Dataset* d : f.ofKeyword("TEST VALUES")) {
    DatasetReader rd(*d, diag);
    std::vector<double> v;
    int n = 0;
    if (const InpLine* l = rd.next("the inertias")) rd.numbers(*l, 3, v, "Ixx Iyy Izz");
    if (const InpLine* l = rd.next("the number of engines"))
      rd.integer(*l, n, "the number of engines", 0, 20);
  }
  return diag;
}

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

const MalformedCase* findCase(const std::string& file) {
  for (const auto& c : kCases)
    if (file == c.file) return &c;
  return nullptr;
}

std::string catalogDir() { return maxq::test::sourceDir() + "/tests/io/malformed"; }

}  // namespace

class TestMalformed : public QObject {
  Q_OBJECT
 private slots:
  void catalogHasARowForEveryFile();
  void everyFileGivesItsExactMessageAndLine_data();
  void everyFileGivesItsExactMessageAndLine();
};

void TestMalformed::catalogHasARowForEveryFile() {
  int files = 0;
  for (const auto& e : fs::directory_iterator(catalogDir()))
    if (e.path().extension() == ".Inp") ++files;
  MAXQ_VERIFY_EQ(files, static_cast<int>(std::size(kCases)),
                 "every file in the catalog has a row, and vice versa");
  MAXQ_VERIFY_GE(files, 20);
}

// One row per catalog file (tests/io/malformed/*.Inp), and one per table row whose file is
// missing, so that a file without its expected message, or a row without its file, fails.
void TestMalformed::everyFileGivesItsExactMessageAndLine_data() {
  QTest::addColumn<QString>("file");
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(catalogDir()))
    if (e.path().extension() == ".Inp") names.push_back(e.path().stem().string());
  for (const auto& c : kCases)
    if (std::find(names.begin(), names.end(), c.file) == names.end()) names.push_back(c.file);
  std::sort(names.begin(), names.end());
  for (const auto& n : names) QTest::newRow(n.c_str()) << QString::fromStdString(n);
}

void TestMalformed::everyFileGivesItsExactMessageAndLine() {
  QFETCH(QString, file);
  const std::string name = file.toStdString();
  const MalformedCase* cp = findCase(name);
  QVERIFY2(cp != nullptr,
           MAXQ_MSG(name << ".Inp has no row (expected message and line) in kCases"));
  const MalformedCase& c = *cp;
  const std::string src = catalogDir();
  const std::string dir = maxq::test::freshTempDir(std::string("malformed_") + c.file);
  const std::string path = dir + "/" + c.file + ".Inp";
  QVERIFY2(fs::exists(src + "/" + c.file + ".Inp"),
           MAXQ_MSG(src << "/" << c.file << ".Inp is missing"));
  fs::copy_file(src + "/" + c.file + ".Inp", path);
  // A systems file with one system called "Vehicle", for the conversions.
  QdrFile q;
  q.putSystem(makeStateSpace(Eigen::MatrixXd::Identity(1, 1), Eigen::MatrixXd::Ones(1, 1),
                             Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1), "Vehicle"),
              false);
  const std::string qdr = dir + "/" + c.file + ".Qdr";
  Diagnostics d0;
  QVERIFY2(q.save(qdr, d0), MAXQ_MSG(d0.toString()));
  const std::string before = maxq::test::readFile(qdr);

  Diagnostics diag;
  if (std::string(c.file).rfind("values_", 0) == 0) {
    diag = readTestValues(path);
  } else {
    BatchOptions opt;
    if (*c.dataset) opt.datasets = {c.dataset};
    BatchResult r = runBatch(path, opt);
    QVERIFY(!r.ok);
    QVERIFY(!r.saved);
    diag = r.diagnostics;
  }
  QVERIFY(diag.hasErrors());
  const Diagnostic& first = diag.all()[0];
  MAXQ_VERIFY_EQ(first.where.file, path);
  MAXQ_VERIFY_EQ(first.where.line, c.line);
  std::string expected = replaceAll(replaceAll(replaceAll(c.message, "{file}", path), "{qdrName}",
                                               std::filesystem::path(qdr).filename().string()),
                                    "{qdr}", qdr);
  if (expected.size() > 3 && expected.compare(expected.size() - 3, 3, "...") == 0) {
    expected.resize(expected.size() - 3);
    MAXQ_VERIFY_EQ(first.message.substr(0, expected.size()), expected);
  } else {
    MAXQ_VERIFY_EQ(first.message, expected);
  }
  MAXQ_VERIFY_EQ(first.format(), first.where.line ? path + ":" + std::to_string(c.line) +
                                                        ": error: " + first.message
                                                  : path + ": error: " + first.message);
  // Never a partial or changed systems file, never an export from a failed conversion.
  MAXQ_VERIFY_EQ(maxq::test::readFile(qdr), before);
  QVERIFY(!fs::exists(dir + "/vehicle.m"));
  QVERIFY(!fs::exists(dir + "/vehicle-eo.m"));
}

// Run by test_batch_main.cpp (one program for the project tests).
int runTestMalformed(int argc, char** argv) {
  TestMalformed t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_malformed.moc"
