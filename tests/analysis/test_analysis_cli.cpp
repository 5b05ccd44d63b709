// maxq-cli freq / margins / sigma on a .Qdr written by QdrFile.

#include <cmath>
#include <sstream>

#include "analysis/bode.hpp"
#include "analysis/margins.hpp"
#include "test_systems.hpp"
#include "commands.hpp"
#include "io/qdr_file.hpp"
#include "cli_run.hpp"
#include "test_support.hpp"
#include "tf_helpers.hpp"

using namespace maxq;
using namespace maxq::test;

namespace {
CliRun runVerb(const std::vector<std::string>& args) { return maxq::test::runCli(args); }

// The systems file sys.Qdr in a fresh folder `dir`; a failed save fails the calling test.
void makeQdr(std::string& dir) {
  dir = freshTempDir("analysis_cli");
  QdrFile q;
  StateSpace aero = tfToSs({2000, 4000}, conv(conv({1, 0, -4}, {1, 28, 400}), {0.01, 1}));
  aero.title = "Aero loop";
  q.putSystem(aero, false);
  StateSpace big = oracleModalSystem(20, 3, 2, 4);
  big.title = "Modal 20";
  q.putSystem(big, false);
  StateSpace lag = tfToSs({0.5}, {1, 1});
  lag.title = "Lag";
  q.putSystem(lag, false);
  Diagnostics d;
  QVERIFY2(q.save(dir + "/sys.Qdr", d), MAXQ_MSG(d.toString()));
}

// The numeric rows of a CSV (test::readCsv), and its header line; an unreadable file fails the
// calling test.
std::vector<std::vector<double>> readCsv(const std::string& path, std::string* header) {
  const Csv c = maxq::test::readCsv(path);
  if (!c.error.empty()) QTest::qFail(c.error.c_str(), __FILE__, __LINE__);
  if (header) *header = c.headerLine;
  return c.rows;
}
}  // namespace

class TestAnalysisCli : public QObject {
  Q_OBJECT
 private slots:
  void freqWritesChannelResponse();
  void marginsJson();
  void sigmaCsvAndErrors();
};

void TestAnalysisCli::freqWritesChannelResponse() {
  std::string dir;
  makeQdr(dir);
  if (QTest::currentTestFailed()) return;
  CliRun r =
      runVerb({"freq", dir + "/sys.Qdr", "--system", "Modal 20", "--input", "3", "--output", "2",
               "--wmin", "0.01", "--wmax", "100", "--points", "200", "--csv", dir + "/f.csv"});
  MAXQ_VERIFY_EQ(r.code, 0, r.err);
  std::string header;
  auto rows = readCsv(dir + "/f.csv", &header);
  MAXQ_VERIFY_EQ(header, "w_rad_s,re,im,mag_db,phase_deg");
  MAXQ_VERIFY_EQ(rows.size(), 200u);
  StateSpace g = oracleModalSystem(20, 3, 2, 4);
  std::vector<double> w;
  for (auto& row : rows) w.push_back(row[0]);
  MAXQ_VERIFY_NEAR(w.front(), 0.01, 1e-17);
  BodeData b = bode(g, 1, 2, w);
  for (size_t k = 0; k < rows.size(); ++k) {
    MAXQ_VERIFY_EQ(rows[k][1], b.response[k].real(), "17 significant digits round-trip");
    MAXQ_VERIFY_EQ(rows[k][2], b.response[k].imag());
    MAXQ_VERIFY_EQ(rows[k][3], b.magDb[k]);
    MAXQ_VERIFY_EQ(rows[k][4], b.phaseDeg[k]);
  }
  // default grid
  r = runVerb({"freq", dir + "/sys.Qdr", "--system", "Aero loop", "--input", "1", "--output", "1",
               "--csv", dir + "/g.csv"});
  MAXQ_VERIFY_EQ(r.code, 0, r.err);
  MAXQ_VERIFY_EQ(readCsv(dir + "/g.csv", nullptr).size(), 25000u);
}

void TestAnalysisCli::marginsJson() {
  std::string dir;
  makeQdr(dir);
  if (QTest::currentTestFailed()) return;
  CliRun r = runVerb({"margins", dir + "/sys.Qdr", "--system", "Aero loop", "--json"});
  MAXQ_VERIFY_EQ(r.code, 0, r.err);
  StateSpace aero = tfToSs({2000, 4000}, conv(conv({1, 0, -4}, {1, 28, 400}), {0.01, 1}));
  MarginReport m = margins(aero);
  MAXQ_VERIFY_EQ(m.gainMargins.size(), 2u);
  auto g17 = [](double v) {
    std::ostringstream os;
    os.precision(17);
    os << v;
    return os.str();
  };
  const std::string expected =
      "{\"system\":\"Aero loop\",\"input\":1,\"output\":1,\"gain_margins\":[{\"w\":0,\"db\":" +
      g17(m.gainMargins[0].db) + "},{\"w\":" + g17(m.gainMargins[1].w) +
      ",\"db\":" + g17(m.gainMargins[1].db) +
      "}],\"phase_margins\":[{\"w\":" + g17(m.phaseMargins[0].w) +
      ",\"deg\":" + g17(m.phaseMargins[0].deg) +
      "}],\"delay_margins\":[{\"w\":" + g17(m.delayMargins[0].w) +
      ",\"s\":" + g17(m.delayMargins[0].s) + "}],\"gm_db\":" + g17(m.gm->db) +
      ",\"gm_w\":0,\"pm_deg\":" + g17(m.pm->deg) + ",\"pm_w\":" + g17(m.pm->w) +
      ",\"stable\":true}\n";
  MAXQ_VERIFY_EQ(r.out, expected);
  MAXQ_VERIFY_NEAR(m.gainMargins[0].db, -7.9588, 1e-4);
  // a channel with no crossings: empty lists, null picks
  CliRun s = runVerb({"margins", dir + "/sys.Qdr", "--system", "Lag", "--json"});
  MAXQ_VERIFY_EQ(s.code, 0, s.err);
  MAXQ_VERIFY_NE(
      s.out.find("\"gain_margins\":[],\"phase_margins\":[],\"delay_margins\":[],\"gm_db\":null"),
      std::string::npos, s.out);
  MAXQ_VERIFY_NE(s.out.find("\"pm_deg\":null"), std::string::npos);
  // text form
  CliRun t = runVerb({"margins", dir + "/sys.Qdr", "--system", "Aero loop"});
  MAXQ_VERIFY_EQ(t.code, 0);
  MAXQ_VERIFY_NE(t.out.find("(lower)"), std::string::npos, t.out);
}

void TestAnalysisCli::sigmaCsvAndErrors() {
  std::string dir;
  makeQdr(dir);
  if (QTest::currentTestFailed()) return;
  CliRun r = runVerb({"sigma", dir + "/sys.Qdr", "--system", "Modal 20", "--inputs", "1,3",
                      "--points", "50", "--csv", dir + "/s.csv"});
  MAXQ_VERIFY_EQ(r.code, 0, r.err);
  std::string header;
  auto rows = readCsv(dir + "/s.csv", &header);
  MAXQ_VERIFY_EQ(header, "w_rad_s,sv1,sv2");
  MAXQ_VERIFY_EQ(rows.size(), 50u);
  StateSpace g = oracleModalSystem(20, 3, 2, 4);
  Eigen::MatrixXd B2(g.nstates(), 2);
  B2 << g.B.col(0), g.B.col(2);
  std::vector<double> w;
  for (auto& row : rows) w.push_back(row[0]);
  SigmaData s = sigma(makeStateSpace(g.A, B2, g.C, Eigen::MatrixXd::Zero(2, 2)), w);
  for (size_t k = 0; k < rows.size(); ++k) {
    MAXQ_VERIFY_NEAR(rows[k][1], s.sv(0, k), 1e-12 * s.sv(0, k));
    MAXQ_VERIFY_NEAR(rows[k][2], s.sv(1, k), 1e-12 * s.sv(0, k));
  }
  MAXQ_VERIFY_NE(r.out.find("peak"), std::string::npos);
  // errors: missing system lists titles, bad index, unknown option, missing file
  CliRun e1 = runVerb({"sigma", dir + "/sys.Qdr", "--system", "Nope", "--csv", dir + "/x.csv"});
  MAXQ_VERIFY_EQ(e1.code, 1);
  MAXQ_VERIFY_NE(e1.err.find("no system titled 'Nope'"), std::string::npos);
  MAXQ_VERIFY_NE(e1.err.find("Aero loop"), std::string::npos);
  CliRun e2 = runVerb({"freq", dir + "/sys.Qdr", "--system", "Aero loop", "--input", "2",
                       "--output", "1", "--csv", dir + "/x.csv"});
  MAXQ_VERIFY_EQ(e2.code, 1);
  MAXQ_VERIFY_NE(e2.err.find("--input 2 is out of range"), std::string::npos, e2.err);
  CliRun e3 = runVerb({"margins", dir + "/sys.Qdr", "--system", "Aero loop", "--bogus"});
  MAXQ_VERIFY_EQ(e3.code, 2);
  CliRun e4 = runVerb({"margins", dir + "/missing.Qdr", "--system", "Aero loop"});
  MAXQ_VERIFY_EQ(e4.code, 1);
  MAXQ_VERIFY_NE(e4.err.find("missing.Qdr"), std::string::npos);
  CliRun e5 = runVerb({"sigma", dir + "/sys.Qdr", "--system", "Modal 20", "--outputs", "1,x",
                       "--csv", dir + "/x.csv"});
  MAXQ_VERIFY_EQ(e5.code, 2);
}

QTEST_GUILESS_MAIN(TestAnalysisCli)
#include "test_analysis_cli.moc"
