// Hostile input files (issue 17): each reproducer runs through the maxq-cli process, in a project
// folder inside a scratch folder, and must
//   * exit 1 (input error) or 2 (usage error), never crash (no signal),
//   * print "file:LINE: error: <message>" naming the problem and, for a limit, the limit,
//   * leave the systems file byte-identical and write nothing outside the project folder,
//   * stay bounded: the child's peak memory (wait4 ru_maxrss) below 200 MB (600 MB under ASan); a watchdog kills it
//     after 30 s (the wall times are printed, not asserted: speed belongs to bench/).
// The big reproducers (40 KB lines, 20 MB of newlines, 150,000 bad lines, 2000 blocks) are
// generated here rather than committed.
#include <QtTest/QtTest>

#include <fcntl.h>
#include <sstream>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "common/text.hpp"
#include "io/qdr_file.hpp"
#include "test_support.hpp"

using namespace maxq;
namespace fs = std::filesystem;

namespace {

// The memory bound of every reproducer: 200 MB, and 3x that when the CLI runs under
// AddressSanitizer (its shadow memory and freed-memory quarantine; tools/run-sanitized.sh), which
// builds this test and the CLI alike. Measured: 150,000 bad lines peak at 215 MB under ASan.
#if defined(__SANITIZE_ADDRESS__)
constexpr long kPeakMemoryMb = 600;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr long kPeakMemoryMb = 600;
#else
constexpr long kPeakMemoryMb = 200;
#endif
#else
constexpr long kPeakMemoryMb = 200;
#endif

struct ProcRun {
  int exitCode = -1;
  int signal = 0;
  bool timedOut = false;
  std::string out, err;
  double seconds = 0;
  long maxRssKb = 0;
};

// Runs maxq-cli with `args` in `cwd`; stdout and stderr go to files next to the project.
ProcRun runCli(const std::vector<std::string>& args, const std::string& cwd) {
  ProcRun r;
  const std::string outFile = cwd + "/../cli.stdout", errFile = cwd + "/../cli.stderr";
  std::vector<std::string> argv = {MAXQ_CLI_PATH};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(cwd.c_str()) != 0) _exit(126);
    unsetenv("XDG_RUNTIME_DIR");  // Qt would complain about it: the CLI must not pass that on
    const int o = open(outFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(errFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(o, 1);
    dup2(e, 2);
    execv(cargv[0], cargv.data());
    _exit(127);
  }
  int status = 0;
  struct rusage ru {};
  while (true) {
    const pid_t w = wait4(pid, &status, WNOHANG, &ru);
    if (w == pid) break;
    if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(30)) {
      kill(pid, SIGKILL);
      wait4(pid, &status, 0, &ru);
      r.timedOut = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.maxRssKb = ru.ru_maxrss;
  if (WIFEXITED(status)) r.exitCode = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.out = maxq::test::readFile(outFile);
  r.err = maxq::test::readFile(errFile);
  fs::remove(outFile);
  fs::remove(errFile);
  return r;
}

const std::string kSep(40, '-');

StateSpace plant() {
  StateSpace s;
  s.title = "Plant";
  s.A = Eigen::MatrixXd::Constant(1, 1, -1.0);
  s.B = Eigen::MatrixXd::Constant(1, 1, 1.0);
  s.C = Eigen::MatrixXd::Constant(1, 1, 1.0);
  s.D = Eigen::MatrixXd::Zero(1, 1);
  s.states = {{"x1", ""}};
  s.inputs = {{"u1", ""}};
  s.outputs = {{"y1", ""}};
  return s;
}

// <scratch>/<name>/proj/ with Proj.Qdr (system Plant, matrix K) and Proj.Inp = `inp`.
struct Project {
  std::string outer, dir, inp, qdr, qdrBefore, inpBefore;
  std::set<std::string> outerBefore;
  explicit Project(const std::string& name, const std::string& inpText, bool withQdr = true) {
    outer = maxq::test::freshTempDir("hostile_" + name);
    dir = outer + "/proj";
    fs::create_directories(dir);
    inp = dir + "/Proj.Inp";
    qdr = dir + "/Proj.Qdr";
    if (withQdr) {
      QdrFile q;
      q.putSystem(plant(), false);
      q.putMatrix({"K", "a gain", Eigen::MatrixXd::Constant(1, 1, 2.0), {}, {}}, false);
      Diagnostics d;
      q.save(qdr, d);
      qdrBefore = maxq::test::readFile(qdr);
    }
    maxq::test::writeFile(inp, inpText);
    inpBefore = inpText;
    snapshotOuter();
  }
  void snapshotOuter() {
    outerBefore.clear();
    for (const auto& e : fs::directory_iterator(outer))
      outerBefore.insert(e.path().filename().string());
  }
  std::set<std::string> outerNow() const {
    std::set<std::string> s;
    for (const auto& e : fs::directory_iterator(outer)) s.insert(e.path().filename().string());
    return s;
  }
};

std::string simulation(const std::string& extraLines, const std::string& outputFile = "out.csv") {
  return "SIMULATION ......\nStep\nPhase (start time, system title) : 0 , Plant\n"
         "Input Step (input, amplitude, time) : u1 , 1 , 0\nDuration (sec) : 1\nOutput Interval (sec) : 0.1\n" +
         extraLines + "Output File : " + outputFile + "\n" + kSep + "\n";
}

std::string tfDataset(const std::string& lines) {
  return "SYSTEM OF TRANSFER FUNCTIONS ......\nLag\nContinuous\nTF 1 : G\nNumerator : 1\nDenominator : 1 1\n"
         "Input 1 Name : u\nOutput 1 Name : y\n" +
         lines + kSep + "\n";
}

struct Case {
  const char* name;
  std::function<std::string()> inp;               // the .Inp text
  std::vector<std::string> args;                  // default: batch Proj.Inp --dataset <first title>
  int exitCode;                                   // 1 or 2
  std::string expect;                             // a substring of stderr
  std::function<void(Project&)> setup = nullptr;  // extra files
  std::vector<std::string> mustNotContain = {};   // never in stderr (file contents outside)
};

const std::vector<Case>& cases() {
  static const std::vector<Case> table = {
      // 1. std::regex stack overflow: 40 KB connection and definition lines.
      {"tf_connection_40kb",
       [] { return tfDataset("Input 1 ->" + std::string(40000, ' ') + "TF 1, Gain : 1\n"); },
       {"batch", "Proj.Inp", "--dataset", "Lag"},
       1,
       "Proj.Inp:9: error: line is 40024 characters long; the limit is 10000 characters per line"},
      {"interconnection_definition_40kb",
       [] {
         return "INTERCONNECTION OF SYSTEMS ......\nLoop\nSubsystem P : Plant\nInput" +
                std::string(40000, ' ') +
                "1 Name : r\nOutput 1 Name : y\nInput 1 -> P.1, Gain : 1\nP.1 -> Output 1, Gain : 1\n" +
                kSep + "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Loop"},
       1,
       "Proj.Inp:4: error: line is 40015 characters long; the limit is 10000"},
      // 2. Outputs over the project's own files, outside the project; inputs outside.
      {"simulation_output_is_qdr",
       [] { return simulation("", "Proj.Qdr"); },
       {"batch", "Proj.Inp", "--dataset", "Step"},
       1,
       "Proj.Inp:7: error: the output file 'Proj.Qdr' is the systems file in use, which must not be overwritten"},
      {"convert_ascii_over_inp",
       [] {
         return "CONVERT TO MATLAB FORMAT ......\nExport\nMatrix Name : K\nFile Name : Proj.Inp\nFormat : ascii\n" +
                kSep + "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Export"},
       1,
       "Proj.Inp:4: error: the output file 'Proj.Inp' is the input file being run, which must not be overwritten"},
      {"convert_dotdot",
       [] {
         return "CONVERT TO MATLAB FORMAT ......\nExport\nSystem Title : Plant\nFile Name : ../escaped.m\n" +
                kSep + "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Export"},
       1,
       "Proj.Inp:4: error: the output file '../escaped.m' leaves the project folder through '..'; files named in "
       "datasets must be inside the project folder"},
      {"convert_absolute",
       [] {
         return "CONVERT TO MATLAB FORMAT ......\nExport\nMatrix Name : K\nFile Name : /tmp/maxq_hostile_abs.txt\n" +
                kSep + "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Export"},
       1,
       "Proj.Inp:4: error: the output file '/tmp/maxq_hostile_abs.txt' is an absolute path"},
      {"import_matrix_etc_passwd",
       [] {
         return "IMPORT FROM MATLAB FORMAT ......\nGet\nMatrix Name : X\nMatrix File : /etc/passwd\n" +
                kSep + "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Get"},
       1,
       "Proj.Inp:4: error: the matrix file '/etc/passwd' is an absolute path",
       nullptr,
       {"root:"}},
      {"import_mfile_etc_passwd",
       [] {
         return "IMPORT FROM MATLAB FORMAT ......\nGet\nSystem Title : X\nM-File : /etc/passwd\n" +
                kSep + "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Get"},
       1,
       "Proj.Inp:4: error: the m-file '/etc/passwd' is an absolute path",
       nullptr,
       {"root:"}},
      {"table_etc_passwd",
       [] { return simulation("Input Table (input, csv file) : u1 , /etc/passwd\n"); },
       {"batch", "Proj.Inp", "--dataset", "Step"},
       1,
       "Proj.Inp:7: error: the input table '/etc/passwd' is an absolute path",
       nullptr,
       {"root:"}},
      {"table_outside_allowed_not_echoed",
       [] { return simulation("Input Table (input, csv file) : u1 , ../secret.csv\n"); },
       {"batch", "Proj.Inp", "--dataset", "Step", "--allow-outside-project"},
       1,
       "error: the file is outside the project folder: its contents are not shown in messages",
       [](Project& p) {
         maxq::test::writeFile(p.outer + "/secret.csv", "t,u\nroot:x:0:0,secret-value\n");
         p.snapshotOuter();
       },
       {"root:x", "secret-value"}},
      {"cli_sim_csv_is_qdr",
       [] { return std::string(); },
       {"sim", "Proj.Qdr", "--system", "Plant", "--u", "u.csv", "--csv", "Proj.Qdr"},
       2,
       "maxq-cli sim: --csv 'Proj.Qdr' is the systems file in use",
       [](Project& p) { maxq::test::writeFile(p.dir + "/u.csv", "t,u1\n0,1\n1,1\n"); }},
      {"cli_freq_csv_is_qdr",
       [] { return std::string(); },
       {"freq", "Proj.Qdr", "--system", "Plant", "--input", "1", "--output", "1", "--csv",
        "Proj.Qdr"},
       2,
       "maxq-cli freq: --csv 'Proj.Qdr' is the systems file in use"},
      {"cli_simulate_csv_is_inp",
       [] { return simulation(""); },
       {"simulate", "Proj.Inp", "--dataset", "Step", "--csv", "Proj.Inp"},
       2,
       "maxq-cli simulate: --csv 'Proj.Inp' is the input file being run"},
      // The other output flags of the command line: trim --csv, plot --out, analyze --out,
      // merge --out (the same refusal, exit 2, before anything is read or written).
      {"cli_trim_csv_is_inp",
       [] { return simulation(""); },
       {"trim", "Proj.Inp", "--dataset", "Step", "--csv", "Proj.Inp"},
       2,
       "maxq-cli trim: --csv 'Proj.Inp' is the input file being run; choose another output file"},
      {"cli_plot_out_is_qdr",
       [] { return std::string(); },
       {"plot", "Proj.Qdr", "--system", "Plant", "--kind", "bode", "--out", "Proj.Qdr"},
       2,
       "maxq-cli plot: --out 'Proj.Qdr' is the systems file in use; choose another output file"},
      {"cli_plot_out_is_qdr_by_link",
       [] { return std::string(); },
       {"plot", "Proj.Qdr", "--system", "Plant", "--kind", "nichols", "--out", "link.png"},
       2,
       "maxq-cli plot: --out 'link.png' is the systems file in use",
       [](Project& p) { fs::create_symlink("Proj.Qdr", p.dir + "/link.png"); }},
      {"cli_plot_time_out_is_its_csv",
       [] { return std::string(); },
       {"plot", "--kind", "time", "--csv", "u.csv", "--out", "u.csv"},
       2,
       "maxq-cli plot: --out 'u.csv' is an input of this command",
       [](Project& p) { maxq::test::writeFile(p.dir + "/u.csv", "t,u1\n0,1\n1,1\n"); }},
      {"cli_analyze_out_is_inp",
       [] { return simulation(""); },
       {"analyze", ".", "--out", "Proj.Inp"},
       2,
       "maxq-cli analyze: --out 'Proj.Inp' is the input file being run; choose another output file"},
      {"cli_analyze_out_is_qdr",
       [] { return simulation(""); },
       {"analyze", ".", "--out", "Proj.Qdr"},
       2,
       "maxq-cli analyze: --out 'Proj.Qdr' is the systems file in use; choose another output file"},
      {"cli_merge_out_is_its_input",
       [] { return std::string(); },
       {"merge", "s1", "--out", "s1"},
       2,
       "maxq-cli merge: --out 's1/cases.tsv' is an input of this command",
       [](Project& p) {
         fs::create_directories(p.dir + "/s1");
         maxq::test::writeFile(p.dir + "/s1/cases.tsv", "case\n");
       }},
      // 3. Unbounded memory and time.
      {"tf_order_5000",
       [] {
         std::string den;
         for (int k = 0; k <= 5000; ++k) den += "1 ";
         return "SYSTEM OF TRANSFER FUNCTIONS ......\nBig\nContinuous\nTF 1 : G\nNumerator : 1\nDenominator : " +
                den +
                "\nInput 1 Name : u\nOutput 1 Name : y\nInput 1 -> TF 1, Gain : 1\nTF 1 -> Output 1, Gain : 1\n" +
                kSep + "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Big"},
       1,
       "Proj.Inp:6: error: line is 10016 characters long; the limit is 10000"},
      {"tf_order_300",
       [] {
         std::string den;
         for (int k = 0; k <= 300; ++k) den += "1 ";
         return "SYSTEM OF TRANSFER FUNCTIONS ......\nBig\nContinuous\nTF 1 : G\nNumerator : 1\nDenominator : " +
                den +
                "\nInput 1 Name : u\nOutput 1 Name : y\nInput 1 -> TF 1, Gain : 1\nTF 1 -> Output 1, Gain : 1\n" +
                kSep + "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Big"},
       1,
       "Proj.Inp:6: error: Denominator of TF 'G' has 301 coefficients (order 300); the limit is order 200"},
      {"tf_total_states",
       [] {
         std::string den;
         for (int k = 0; k <= 200; ++k) den += "1 ";
         std::string t = "SYSTEM OF TRANSFER FUNCTIONS ......\nMany\nContinuous\n";
         for (int k = 1; k <= 11; ++k)
           t += "TF " + std::to_string(k) + " : G" + std::to_string(k) +
                "\nNumerator : 1\nDenominator : " + den + "\n";
         return t +
                "Input 1 Name : u\nOutput 1 Name : y\nInput 1 -> TF 1, Gain : 1\nTF 1 -> Output 1, Gain : 1\n" +
                kSep + "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Many"},
       1,
       "Proj.Inp:34: error: TF 11 brings the system to 2200 states; the limit is 2000 states"},
      {"simulation_1e8_rows",
       [] {
         return "SIMULATION ......\nLong\nPhase (start time, system title) : 0 , Plant\nDuration (sec) : 1e5\n"
                "Output Interval (sec) : 1e-3\nOutput File : out.csv\n" +
                kSep + "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Long"},
       1,
       "Proj.Inp:5: error: duration 100000 s / output interval 0.001 s gives 1e+08 output rows; the limit is 2000000 rows"},
      {"simulation_duration_1e308",
       [] {
         return "SIMULATION ......\nLong\nPhase (start time, system title) : 0 , Plant\nDuration (sec) : 1e308\n"
                "Output Interval (sec) : 1e-3\nOutput File : out.csv\n" +
                kSep + "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Long"},
       1,
       "Proj.Inp:5: error: duration 1e+308 s / output interval 0.001 s gives inf output rows"},
      {"cli_points_int_max",
       [] { return std::string(); },
       {"freq", "Proj.Qdr", "--system", "Plant", "--input", "1", "--output", "1", "--points",
        "2147483647", "--csv", "f.csv"},
       2,
       "maxq-cli freq: --points: '2147483647' is out of range: expected an integer from 2 to 10000000"},
      {"cli_points_wraps",
       [] { return std::string(); },
       {"sigma", "Proj.Qdr", "--system", "Plant", "--points", "4294967298", "--csv", "f.csv"},
       2,
       "maxq-cli sigma: --points: '4294967298' is out of range: expected an integer from 2 to 10000000"},
      {"mfile_eye_10000",
       [] {
         return "IMPORT FROM MATLAB FORMAT ......\nGet\nSystem Title : X\nM-File : big.m\n" + kSep +
                "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Get"},
       1,
       "big.m:1: error: eye(10000,10000) has 100000000 elements; the limit for zeros(...) and eye(...) is 4000000 elements",
       [](Project& p) {
         maxq::test::writeFile(
             p.dir + "/big.m",
             "A = eye(10000);\nB = zeros(10000,1);\nC = zeros(1,10000);\nD = 0;\n");
       }},
      {"mfile_zeros_1e300",  // 7. was a double-to-long cast of 1e300 (UBSan float-cast-overflow)
       [] {
         return "IMPORT FROM MATLAB FORMAT ......\nGet\nSystem Title : X\nM-File : big.m\n" + kSep +
                "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Get"},
       1,
       "big.m:1: error: size in zeros(...): '1e300' is out of range: expected an integer from 0 to 10000",
       [](Project& p) {
         maxq::test::writeFile(p.dir + "/big.m", "A = zeros(1e300);\nB = 1;\nC = 1;\nD = 0;\n");
       }},
      {"newlines_20mb",
       [] { return std::string(20'000'000, '\n'); },
       {"list", "Proj.Inp"},
       1,
       "Proj.Inp:200001: error: the file has more than 200000 lines; the limit is 200000 lines"},
      {"interconnection_2000_blocks",
       [] {
         std::string t = "INTERCONNECTION OF SYSTEMS ......\nMany\n";
         for (int k = 1; k <= 2000; ++k) t += "Subsystem B" + std::to_string(k) + " : Plant\n";
         return t +
                "Input 1 Name : r\nOutput 1 Name : y\nInput 1 -> B1.1, Gain : 1\nB1.1 -> Output 1, Gain : 1\n" +
                kSep + "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Many"},
       1,
       "Proj.Inp:503: error: block 'B501': an interconnection has at most 500 blocks"},
      {"dev_zero_as_input",
       [] {
         return "IMPORT FROM MATLAB FORMAT ......\nGet\nMatrix Name : X\nMatrix File : /dev/zero\n" +
                kSep + "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Get", "--allow-outside-project"},
       1,
       "Proj.Inp:4: error: cannot open the matrix file '/dev/zero' for reading: it is a device, not a regular file"},
      {"symlink_to_dev_zero",
       [] {
         return "IMPORT FROM MATLAB FORMAT ......\nGet\nMatrix Name : X\nMatrix File : zero.txt\n" +
                kSep + "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Get"},
       1,
       "Proj.Inp:4: error: the matrix file 'zero.txt' leads outside the project folder through a symbolic link",
       [](Project& p) { fs::create_symlink("/dev/zero", p.dir + "/zero.txt"); }},
      {"fifo_as_input",
       [] {
         return "IMPORT FROM MATLAB FORMAT ......\nGet\nMatrix Name : X\nMatrix File : pipe.txt\n" +
                kSep + "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Get"},
       1,
       "Proj.Inp:4: error: cannot open the matrix file 'pipe.txt' for reading: it is a FIFO (named pipe), not a regular file",
       [](Project& p) { QCOMPARE(mkfifo((p.dir + "/pipe.txt").c_str(), 0644), 0); }},
      {"fifo_listed",
       [] { return std::string(); },
       {"list", "pipe.Inp"},
       1,
       "pipe.Inp: error: cannot open the input file for reading: it is a FIFO (named pipe), not a regular file",
       [](Project& p) { QCOMPARE(mkfifo((p.dir + "/pipe.Inp").c_str(), 0644), 0); }},
      {"folder_listed",
       [] { return std::string(); },
       {"list", "folder.Inp"},
       1,
       "folder.Inp: error: cannot open the input file for reading: it is a folder, not a file",
       [](Project& p) { fs::create_directories(p.dir + "/folder.Inp"); }},
      {"dev_zero_listed",
       [] { return std::string(); },
       {"list", "zero.Qdr"},
       1,
       "zero.Qdr: error: cannot open the systems file for reading: it is a device, not a regular file",
       [](Project& p) { fs::create_symlink("/dev/zero", p.dir + "/zero.Qdr"); }},
      {"150000_bad_lines",
       [] {
         std::string t = "SYSTEM OF TRANSFER FUNCTIONS ......\nBad\nContinuous\n";
         for (int k = 0; k < 150000; ++k) t += "bad\n";
         return t + kSep + "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Bad"},
       1,
       "\nand 149902 more errors (only the first 100 are listed"},
      // 4./5./7. Numbers.
      {"tf_input_4294967297",
       [] { return tfDataset("Input 4294967297 -> TF 1, Gain : 1\nTF 1 -> Output 1, Gain : 1\n"); },
       {"batch", "Proj.Inp", "--dataset", "Lag"},
       1,
       "Proj.Inp:9: error: index in 'Input 4294967297': '4294967297' is out of range: expected an integer from 0 to 10000"},
      {"tf_definition_2147483648",
       [] { return tfDataset("Input 2147483648 Name : v\n"); },
       {"batch", "Proj.Inp", "--dataset", "Lag"},
       1,
       "Proj.Inp:9: error: Input number: '2147483648' is out of range: expected an integer from 0 to 10000"},
      {"interconnection_input_stoi",
       [] {
         return "INTERCONNECTION OF SYSTEMS ......\nLoop\nSubsystem P : Plant\nInput 1 Name : r\nOutput 1 Name : y\n"
                "Input 99999999999 -> P.1, Gain : 1\nP.1 -> Output 1, Gain : 1\n" +
                kSep + "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Loop"},
       1,
       "Proj.Inp:6: error: index in 'Input 99999999999': '99999999999' is out of range"},
      {"table_column_1.9",
       [] { return simulation("Input Table (input, csv file, column) : u1 , u.csv , 1.9\n"); },
       {"batch", "Proj.Inp", "--dataset", "Step"},
       1,
       "Proj.Inp:7: error: column of input table 'u.csv': '1.9' is not an integer: expected an integer from 1 to 1",
       [](Project& p) { maxq::test::writeFile(p.dir + "/u.csv", "t,u1\n0,1\n1,1\n"); }},
      {"table_column_4294967297",
       [] {
         return simulation("Input Table (input, csv file, column) : u1 , u.csv , 4294967297\n");
       },
       {"batch", "Proj.Inp", "--dataset", "Step"},
       1,
       "Proj.Inp:7: error: column of input table 'u.csv': '4294967297' is out of range: expected an integer from 1 to 1",
       [](Project& p) { maxq::test::writeFile(p.dir + "/u.csv", "t,u1\n0,1\n1,1\n"); }},
      {"table_column_1e300",
       [] { return simulation("Input Table (input, csv file, column) : u1 , u.csv , 1e300\n"); },
       {"batch", "Proj.Inp", "--dataset", "Step"},
       1,
       "Proj.Inp:7: error: column of input table 'u.csv': '1e300' is not an integer",
       [](Project& p) { maxq::test::writeFile(p.dir + "/u.csv", "t,u1\n0,1\n1,1\n"); }},
      // 5. Encodings.
      {"utf16_listed",
       [] {
         return std::string(
             "\xFF\xFE"
             "B\0A\0",
             6);
       },
       {"list", "Proj.Inp"},
       1,
       "Proj.Inp:1: error: the file is UTF-16 text (little endian byte order mark); MaxQ reads UTF-8 or ASCII text"},
      {"utf16_no_bom_listed",
       [] { return std::string("B\0A\0T\0", 6); },
       {"list", "Proj.Inp"},
       1,
       "Proj.Inp:1: error: the file contains a NUL byte: it is UTF-16 or binary data"},
      // 5. Matrices and systems.
      {"qdr_0_by_huge_matrix",
       [] { return std::string(); },
       {"list", "Bad.Qdr"},
       1,
       "Bad.Qdr:3: error: matrix 'M': size 0 X 9223372036854775807 is beyond the limit of 10000 rows and columns",
       [](Project& p) {
         maxq::test::writeFile(p.dir + "/Bad.Qdr",
                               "MATRIX ......\nM\nSize = 0 X 9223372036854775807\n" + kSep + "\n");
       }},
      {"sim_foh_nan_system",
       [] { return std::string(); },
       {"sim", "Nan.Qdr", "--system", "N", "--u", "u.csv", "--csv", "y.csv"},
       1,
       "matrix A has a non-finite entry (nan) at row 1, column 1",
       [](Project& p) {
         StateSpace s = plant();
         s.title = "N";
         s.A(0, 0) = std::nan("");
         QdrFile q;
         q.putSystem(s, false);
         Diagnostics d;
         q.save(p.dir + "/Nan.Qdr", d);
         maxq::test::writeFile(p.dir + "/u.csv", "t,u1\n0,1\n1,1\n");
       }},
      // 6. CVODE with input times closer than 1e-12 max(1,|t|).
      {"sim_cvode_close_times",
       [] { return std::string(); },
       {"sim", "Proj.Qdr", "--system", "Plant", "--u", "u.csv", "--csv", "y.csv", "--method",
        "cvode"},
       1,
       "u.csv:3: error: time t = 1.0000000000000999 follows t = 1 by less than 1e-12*max(1,|t|)",
       [](Project& p) {
         maxq::test::writeFile(p.dir + "/u.csv", "t,u1\n1,1\n1.0000000000001,1\n2,1\n");
       }},
      // 4. Usage errors name the flag.
      {"sim_rtol_0",
       [] { return std::string(); },
       {"sim", "Proj.Qdr", "--system", "Plant", "--u", "u.csv", "--csv", "y.csv", "--rtol", "0"},
       2,
       "maxq-cli sim: --rtol 0 must be > 0 and < 1",
       [](Project& p) { maxq::test::writeFile(p.dir + "/u.csv", "t,u1\n0,1\n1,1\n"); }},
      {"batch_qdr_is_folder",
       [] { return simulation(""); },
       {"batch", "Proj.Inp", "--qdr", "out"},
       2,
       "maxq-cli batch: --qdr 'out' is a folder",
       [](Project& p) { fs::create_directories(p.dir + "/out"); }},
      // 4. Messages at the right file and line.
      {"four_file_import_wrong_b",
       [] {
         return "IMPORT FROM MATLAB FORMAT ......\nGet\nSystem Title : X\nA Matrix File : a.txt\nB Matrix File : b.txt\n"
                "C Matrix File : c.txt\nD Matrix File : d.txt\n" +
                kSep + "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Get"},
       1,
       "b.txt:1: error: matrix B is 3x1, expected 2x1",
       [](Project& p) {
         maxq::test::writeFile(p.dir + "/a.txt", "0 1\n-4 -0.5\n");
         maxq::test::writeFile(p.dir + "/b.txt", "0\n1\n2\n");
         maxq::test::writeFile(p.dir + "/c.txt", "1 0\n");
         maxq::test::writeFile(p.dir + "/d.txt", "0\n");
       }},
      {"mfile_size_mismatch_line",
       [] {
         return "IMPORT FROM MATLAB FORMAT ......\nGet\nSystem Title : X\nM-File : s.m\n" + kSep +
                "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Get"},
       1,
       "s.m:3: error: matrix C is 1x3, expected 1x2",
       [](Project& p) {
         maxq::test::writeFile(p.dir + "/s.m",
                               "A = [0 1; -4 -1];\nB = [0; 1];\nC = [1 0 0];\nD = 0;\n");
       }},
      {"missing_file_at_its_line",
       [] {
         return "IMPORT FROM MATLAB FORMAT ......\nGet\nSystem Title : X\nM-File : none.m\n" +
                kSep + "\n";
       },
       {"batch", "Proj.Inp", "--dataset", "Get"},
       1,
       "Proj.Inp:4: error: cannot open the m-file 'none.m' for reading: no such file"},
  };
  return table;
}

}  // namespace

class TestHostileInputs : public QObject {
  Q_OBJECT

 private slots:
  void reproducer_data() {
    QTest::addColumn<int>("index");
    for (size_t k = 0; k < cases().size(); ++k)
      QTest::newRow(cases()[k].name) << static_cast<int>(k);
  }

  void reproducer() {
    QFETCH(int, index);
    const Case& c = cases()[static_cast<size_t>(index)];
    Project p(c.name, c.inp());
    if (c.setup) {
      c.setup(p);
      if (QTest::currentTestFailed()) return;
    }
    const std::string escapedBefore = fs::exists(p.outer + "/escaped.m") ? "yes" : "no";
    const ProcRun r = runCli(c.args, p.dir);
    qInfo("%s: exit %d, %.3f s, peak %ld MB", c.name, r.exitCode, r.seconds, r.maxRssKb / 1024);
    QVERIFY2(!r.timedOut, "killed by the 30 s watchdog");
    QVERIFY2(r.signal == 0,
             ("died of signal " + std::to_string(r.signal) + "; stderr: " + r.err.substr(0, 500))
                 .c_str());
    QVERIFY2(r.exitCode == c.exitCode,
             ("exit " + std::to_string(r.exitCode) + ", expected " + std::to_string(c.exitCode) +
              "; stderr: " + r.err.substr(0, 2000))
                 .c_str());
    QVERIFY2(
        r.err.find(c.expect) != std::string::npos,
        ("expected in stderr: " + c.expect + "\nstderr was: " + r.err.substr(0, 2000)).c_str());
    for (const auto& bad : c.mustNotContain)
      QVERIFY2(r.err.find(bad) == std::string::npos && r.out.find(bad) == std::string::npos,
               ("the output echoes '" + bad + "' of a file outside the project").c_str());
    QVERIFY2(r.maxRssKb < kPeakMemoryMb * 1024,
             ("peak memory " + std::to_string(r.maxRssKb / 1024) +
              " MB >= " + std::to_string(kPeakMemoryMb) + " MB")
                 .c_str());
    if (!p.qdrBefore.empty())
      QVERIFY2(maxq::test::readFile(p.qdr) == p.qdrBefore, "the systems file changed");
    QVERIFY2(maxq::test::readFile(p.inp) == p.inpBefore, "the input file changed");
    QVERIFY2(p.outerNow() == p.outerBefore, "a file was written outside the project folder");
    QCOMPARE(escapedBefore, std::string("no"));
    QVERIFY(!fs::exists("/tmp/maxq_hostile_abs.txt"));
    // At most 100 error lines, whatever the input.
    int errors = 0;
    for (size_t k = r.err.find("error:"); k != std::string::npos; k = r.err.find("error:", k + 1))
      ++errors;
    QVERIFY2(errors <= 103, ("printed " + std::to_string(errors) + " errors").c_str());
  }

  // The tokenizer that replaced std::regex: a connection of 9,000 blanks (under the line limit)
  // runs, and the transfer function system is built.
  void longConnectionBelowTheLimitRuns() {
    Project p("tf_long_ok",
              tfDataset("Input 1" + std::string(9000, ' ') + "-> TF 1 {G}" +
                        std::string(500, '\t') + ", Gain : 1\nTF 1 -> Output 1, Gain : 2\n"));
    const ProcRun r = runCli({"batch", "Proj.Inp", "--dataset", "Lag"}, p.dir);
    QVERIFY2(r.exitCode == 0, r.err.c_str());
    Diagnostics d;
    const QdrFile q = QdrFile::load(p.qdr, d);
    QVERIFY(!d.hasErrors());
    const StateSpace* s = q.findSystem("Lag");
    QVERIFY(s != nullptr);
    QCOMPARE(s->nstates(), 1);
    // 2 / (s + 1): D = 0 and C B = 2.
    QCOMPARE((s->C * s->B)(0, 0), 2.0);
  }

  // A UTF-8 byte order mark is stripped: the first dataset is listed; a CR-only file lists its
  // datasets.
  void byteOrderMarkAndCrOnlyFiles() {
    const std::string body =
        "CONVERT TO MATLAB FORMAT ......\nExport\nMatrix Name : K\nFile Name : k.txt\n" + kSep +
        "\n";
    Project p("bom", "\xEF\xBB\xBF" + body);
    ProcRun r = runCli({"list", "Proj.Inp"}, p.dir);
    QCOMPARE(r.exitCode, 0);
    QCOMPARE(r.out, std::string("CONVERT TO MATLAB FORMAT\tExport\n"));
    std::string cr = body;
    for (auto& ch : cr)
      if (ch == '\n') ch = '\r';
    maxq::test::writeFile(p.inp, cr);
    r = runCli({"list", "Proj.Inp"}, p.dir);
    QCOMPARE(r.exitCode, 0);
    QCOMPARE(r.out, std::string("CONVERT TO MATLAB FORMAT\tExport\n"));
    r = runCli({"batch", "Proj.Inp", "--dataset", "Export"}, p.dir);
    QVERIFY2(r.exitCode == 0, r.err.c_str());
    QVERIFY(fs::exists(p.dir + "/k.txt"));
  }

  // show --json writes valid UTF-8 whatever bytes a title holds.
  void showJsonIsUtf8() {
    Project p("json_utf8", "");
    StateSpace s = plant();
    s.title = "Plant \xFF\xFE end";
    QdrFile q;
    q.putSystem(s, false);
    Diagnostics d;
    QVERIFY(q.save(p.dir + "/Latin.Qdr", d));
    const ProcRun r = runCli({"show", "Latin.Qdr", "--system", s.title, "--json"}, p.dir);
    QVERIFY2(r.exitCode == 0, r.err.c_str());
    QVERIFY(isValidUtf8(r.out));
    QVERIFY(r.out.find("\"title\":\"Plant \xEF\xBF\xBD\xEF\xBF\xBD end\"") != std::string::npos);
  }

  // With --allow-outside-project the user opts in: an export outside the project is written.
  void allowOutsideProjectOptsIn() {
    Project p(
        "allow_outside",
        "CONVERT TO MATLAB FORMAT ......\nExport\nSystem Title : Plant\nFile Name : ../escaped.m\n" +
            kSep + "\n");
    const ProcRun r =
        runCli({"batch", "Proj.Inp", "--dataset", "Export", "--allow-outside-project"}, p.dir);
    QVERIFY2(r.exitCode == 0, r.err.c_str());
    QVERIFY(fs::exists(p.outer + "/escaped.m"));
  }

  // The offscreen renderer does not pass Qt's start-up chatter on to stderr.
  void plotPrintsNoQtNoise() {
#ifdef MAXQ_HAVE_RENDER
    Project p("plot_quiet", "");
    const ProcRun r = runCli({"plot", "Proj.Qdr", "--system", "Plant", "--kind", "bode", "--points",
                              "50", "--out", "b.png"},
                             p.dir);
    QVERIFY2(r.exitCode == 0, r.err.c_str());
    QVERIFY2(r.err.find("QStandardPaths") == std::string::npos, r.err.c_str());
    QVERIFY(fs::exists(p.dir + "/b.png"));
#else
    // Without the GUI the verb is a usage error (docs/cli.md), still without Qt's chatter.
    Project p("plot_quiet", "");
    const ProcRun r = runCli(
        {"plot", "Proj.Qdr", "--system", "Plant", "--kind", "bode", "--out", "b.png"}, p.dir);
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.find("QStandardPaths") == std::string::npos, r.err.c_str());
#endif
  }

  // --wmin 4.9e-324 (a subnormal number) is a number.
  void subnormalWminIsANumber() {
    Project p("wmin_subnormal", "");
    const ProcRun r = runCli({"freq", "Proj.Qdr", "--system", "Plant", "--input", "1", "--output",
                              "1", "--wmin", "4.9e-324", "--points", "5", "--csv", "f.csv"},
                             p.dir);
    QVERIFY2(r.exitCode == 0, r.err.c_str());
    QVERIFY(r.err.find("not a number") == std::string::npos);
    // ... and the response starts there: the phase walk from a reference frequency below the
    // grid cannot go lower than the smallest normal number (it was a cast of inf to int, found
    // by clang's float-cast-overflow check in tools/run-sanitized.sh).
    const std::string csv = maxq::test::readFile(p.dir + "/f.csv");
    std::istringstream in(csv);
    std::string line;
    int rows = 0;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      ++rows;
      QVERIFY2(line.find("nan") == std::string::npos && line.find("inf") == std::string::npos,
               line.c_str());
    }
    QCOMPARE(rows, 5);
  }
};

QTEST_GUILESS_MAIN(TestHostileInputs)
#include "test_hostile_inputs.moc"
