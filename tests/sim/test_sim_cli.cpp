// maxq-cli sim: output layout, numbers (vs the core's exact FOH and CVODE paths) and bad input.

#include <sstream>

#include "commands.hpp"
#include "io/qdr_file.hpp"
#include "sim/input_table.hpp"
#include "sim/linear_sim.hpp"
#include "cli_run.hpp"
#include "test_support.hpp"

using namespace maxq;
using Eigen::MatrixXd;

namespace {

test::CliRun runSim(const cli::Args& a) { return test::runCli(a); }

StateSpace testSystem() {
  MatrixXd A(2, 2), B(2, 1), C(2, 2), D(2, 1);
  A << 0, 1, -4, -0.8;
  B << 0, 4;
  C << 1, 0, 0, 1;
  D << 0, 0.5;
  auto s = makeStateSpace(A, B, C, D, "Second Order Lag");
  s.outputs = {{"theta", "rad"}, {"q", "rad/s"}};
  s.inputs = {{"delta", "rad"}};
  return s;
}

}  // namespace

class TestSimCli : public QObject {
  Q_OBJECT
 private slots:
  void writesOutputsAtInputTimes();
  void badInputIsAClearErrorWithExitOne();
};

void TestSimCli::writesOutputsAtInputTimes() {
  const std::string dir = test::freshTempDir("sim_cli");
  QdrFile q;
  q.putSystem(testSystem(), false);
  Diagnostics d;
  QVERIFY2(q.save(dir + "/sys.Qdr", d), MAXQ_MSG(d.toString()));
  test::writeFile(dir + "/u.csv", "t,delta\n0,0\n0.5,1\n1.25,1\n2,-0.5\n3,0\n");
  for (const char* method : {"foh", "cvode"}) {
    const auto r = runSim({"sim", dir + "/sys.Qdr", "--system", "Second Order Lag", "--u",
                           dir + "/u.csv", "--csv", dir + "/y.csv", "--method", method});
    MAXQ_VERIFY_EQ(r.code, 0, r.err);
    const std::string text = test::readFile(dir + "/y.csv");
    MAXQ_VERIFY_EQ(text.substr(0, text.find('\n')), "t,theta (rad),q (rad/s)");
    Diagnostics e;
    const auto got = parseInputTableCsv(text, "y.csv", e);  // same layout: header, t, columns
    QVERIFY2(!e.hasErrors(), MAXQ_MSG(e.toString()));
    MAXQ_VERIFY_EQ(got.npoints(), 5);
    const auto tab = parseInputTableCsv(test::readFile(dir + "/u.csv"), "u.csv", e);
    const auto ref = simulateLinear(testSystem(), tab.t, tab.u);
    MAXQ_VERIFY_MATRIX_NEAR(got.u, ref.y, std::string(method) == "foh" ? 1e-15 : 1e-7, method);
    MAXQ_VERIFY_EQ(got.t, tab.t);
  }
  // 17 significant digits: a value round-trips exactly.
  const std::string text = test::readFile(dir + "/y.csv");
  MAXQ_VERIFY_NE(text.find("\n0.5,"), std::string::npos);
}

void TestSimCli::badInputIsAClearErrorWithExitOne() {
  const std::string dir = test::freshTempDir("sim_cli_bad");
  QdrFile q;
  q.putSystem(testSystem(), false);
  Diagnostics d;
  QVERIFY(q.save(dir + "/sys.Qdr", d));
  struct Case {
    std::string csv, message;
  } cases[] = {
      {"t,delta\n0,0\n1,1\n1,2\n", "u.csv:4: error: time must increase strictly"},
      {"t,delta\n0,0\n1,NaN\n", "u.csv:3: error: column 2 ('delta'): 'NaN' is not a finite number"},
      {"t,delta\n0,0,1\n", "u.csv:2: error: expected 2 comma-separated values"},
      {"t,a,b\n0,0,1\n",
       "u.csv:1: error: the table has 2 input columns but system 'Second Order Lag' has 1 input"},
  };
  for (const auto& c : cases) {
    test::writeFile(dir + "/u.csv", c.csv);
    const auto r = runSim({"sim", dir + "/sys.Qdr", "--system", "Second Order Lag", "--u",
                           dir + "/u.csv", "--csv", dir + "/y.csv"});
    MAXQ_VERIFY_EQ(r.code, 1, c.csv);
    MAXQ_VERIFY_NE(r.err.find(c.message), std::string::npos, r.err);
  }
  test::writeFile(dir + "/u.csv", "t,delta\n0,0\n1,1\n");
  auto r = runSim({"sim", dir + "/sys.Qdr", "--system", "Nope", "--u", dir + "/u.csv", "--csv",
                   dir + "/y.csv"});
  MAXQ_VERIFY_EQ(r.code, 1);
  MAXQ_VERIFY_NE(r.err.find("no system titled 'Nope'; the file has:\n  Second Order Lag"),
                 std::string::npos, r.err);
  r = runSim({"sim", dir + "/sys.Qdr", "--system", "Second Order Lag", "--csv", dir + "/y.csv"});
  MAXQ_VERIFY_EQ(r.code, 2);
  r = runSim({"sim", dir + "/sys.Qdr", "--system", "Second Order Lag", "--u", dir + "/u.csv",
              "--csv", dir + "/y.csv", "--method", "rk4"});
  MAXQ_VERIFY_EQ(r.code, 2);
  r = runSim({"sim", dir + "/sys.Qdr", "--system", "Second Order Lag", "--u", dir + "/u.csv",
              "--csv", dir + "/y.csv", "--method", "cvode", "--rtol", "0"});
  MAXQ_VERIFY_EQ(r.code, 2);  // a usage error naming the flag (issue 17)
  MAXQ_VERIFY_NE(r.err.find("--rtol 0 must be > 0 and < 1"), std::string::npos, r.err);
}

QTEST_GUILESS_MAIN(TestSimCli)
#include "test_sim_cli.moc"
