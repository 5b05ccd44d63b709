// The seed's example end to end: both batch files of data/examples/multi-engine-rlb run into a
// scratch copy of the project, then the story is checked from the numbers:
//  - the nominal and engine-out closed loops are stable (our eigenvalues and Octave's, from the
//    exported m-files);
//  - every axis keeps >= 6 dB and >= 30 deg loop-at-a-time margins in both configurations, and the
//    engine-out margins stay close to the nominal ones;
//  - the mixing matrices: ThVC_eo has (near) zero rows for engine 9; the throttle range stays
//    +-0.45;
//  - Octave reproduces our exported matrices and closes the loop itself from vehicle.m,
//    comb_actuator.m, fcs.m and ThVC.mat (an independent interconnection) with the same poles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "commands.hpp"
#include "io/qdr_file.hpp"
#include "project/batch.hpp"
#include "project/loop_analysis.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using namespace maxq;

namespace {

struct Project {
  std::string dir;
  QdrFile nominal, engineOut;
  std::vector<LoopAnalysisResult> results;
};

const Project& project() {
  static Project p = [] {
    Project r;
    r.dir = test::freshTempDir("example_project");
    const fs::path src = fs::path(test::sourceDir()) / "data/examples/multi-engine-rlb";
    for (const char* f : {"Multi-Eng-RLB.Inp", "Eng-Out-RLB.Inp"}) fs::copy_file(src / f, fs::path(r.dir) / f);
    for (const char* f : {"Multi-Eng-RLB.Inp", "Eng-Out-RLB.Inp"}) {
      BatchOptions o;
      o.overwrite = true;
      BatchResult b = runBatch((fs::path(r.dir) / f).string(), o);
      EXPECT_TRUE(b.ok) << f << ":\n" << b.diagnostics.toString();
    }
    Diagnostics d;
    r.nominal = QdrFile::load(r.dir + "/Multi-Eng-RLB.Qdr", d);
    r.engineOut = QdrFile::load(r.dir + "/Eng-Out-RLB.Qdr", d);
    EXPECT_FALSE(d.hasErrors()) << d.toString();
    for (auto [file, qdr] : {std::pair{"Multi-Eng-RLB.Inp", &r.nominal}, std::pair{"Eng-Out-RLB.Inp", &r.engineOut}}) {
      InpFile inp = readInpFile(r.dir + "/" + file, d);
      for (const Dataset* ds : inp.ofKeyword(kFrequencyAnalysisKeyword)) {
        LoopAnalysisSpec spec;
        EXPECT_TRUE(parseLoopAnalysisSpec(*ds, spec, d)) << d.toString();
        r.results.push_back(analyzeLoops(*qdr, spec));
      }
    }
    return r;
  }();
  return p;
}

}  // namespace

TEST(Example, BatchWritesTheSeedsFiles) {
  const Project& p = project();
  for (const char* f : {"Multi-Eng-RLB.Qdr", "Eng-Out-RLB.Qdr", "vehicle.m", "vehicle_eo.m", "ThVC.mat", "ThVC_eo.mat",
                        "fcs.m", "comb_actuator.m", "openloop.m", "openloop_eo.m", "closedloop.m", "closedloop_eo.m"})
    EXPECT_TRUE(fs::exists(fs::path(p.dir) / f)) << f;
  const StateSpace* v = p.nominal.findSystem("Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec");
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->nstates(), 8 + 6 * 4);               // rigid body + 6 tanks x 2 directions
  EXPECT_EQ(v->ninputs(), 9 + 9 + 6 + 9 + 9 + 1);   // deflections, throttles, TWD accelerations, gust
  const NamedMatrix* k = p.nominal.findMatrix("ThVC");
  ASSERT_NE(k, nullptr);
  EXPECT_EQ(k->value.rows(), 24);
  EXPECT_EQ(k->value.cols(), 3);
}

TEST(Example, BothConfigurationsStableWithMarginsKeptAfterEngine9Fails) {
  const Project& p = project();
  ASSERT_EQ(p.results.size(), 2u);
  for (const auto& r : p.results) {
    SCOPED_TRACE(r.spec.configuration);
    EXPECT_TRUE(r.closedLoopStable) << "max Re(pole) " << r.closedLoopMaxRealPole;
    ASSERT_EQ(r.axes.size(), 3u);
    for (const auto& a : r.axes) {
      SCOPED_TRACE(a.name);
      EXPECT_TRUE(a.margins.stable);
      ASSERT_FALSE(a.margins.gainMargins.empty());
      ASSERT_FALSE(a.margins.phaseMargins.empty());
      for (const auto& g : a.margins.gainMargins) EXPECT_GE(std::abs(g.db), 6.0) << "GM at w = " << g.w;
      for (const auto& ph : a.margins.phaseMargins) EXPECT_GE(ph.deg, 30.0) << "PM at w = " << ph.w;
      // Aerodynamically unstable in pitch and yaw (and slosh-coupled in roll): the loop has a
      // gain-reduction margin as well as an upper one.
      EXPECT_TRUE(a.margins.lowerGm().has_value());
      EXPECT_TRUE(a.margins.upperGm().has_value());
    }
  }
  // The mixing-logic redesign makes the failure nearly transparent to the FCS.
  for (size_t i = 0; i < 3; ++i) {
    const auto& n = p.results[0].axes[i].margins;
    const auto& e = p.results[1].axes[i].margins;
    SCOPED_TRACE(p.results[0].axes[i].name);
    EXPECT_NEAR(e.pm->deg, n.pm->deg, 6.0);
    EXPECT_NEAR(e.upperGm()->db, n.upperGm()->db, 1.5);
    EXPECT_NEAR(e.lowerGm()->db, n.lowerGm()->db, 1.0);
  }
}

TEST(Example, EngineOutMixingLogicIdlesEngine9) {
  const Project& p = project();
  const NamedMatrix* k = p.engineOut.findMatrix("ThVC_eo");
  ASSERT_NE(k, nullptr);
  const double kmax = k->value.cwiseAbs().maxCoeff();
  // rows: dpc_1..9, dyc_1..9, thrc_4..9: engine 9 is rows 9, 18 and 24 (1-based).
  for (int row : {8, 17, 23}) EXPECT_LT(k->value.row(row).cwiseAbs().maxCoeff(), 1e-4 * kmax) << "row " << row + 1;
  // The healthy engines work harder: the largest engine-out gains exceed the nominal ones.
  const NamedMatrix* kn = p.nominal.findMatrix("ThVC");
  ASSERT_NE(kn, nullptr);
  EXPECT_GT(kmax, kn->value.cwiseAbs().maxCoeff());
}

TEST(Example, OctaveReproducesMatricesAndClosesTheLoopIndependently) {
  const Project& p = project();
  const StateSpace* cl = p.nominal.findSystem("Closed-Loop Simulation");
  const StateSpace* cle = p.engineOut.findSystem("Closed-Loop Simulation, Engine-9 Out");
  ASSERT_NE(cl, nullptr);
  ASSERT_NE(cle, nullptr);
  test::writeAsciiMatrix(p.dir + "/ref_cl_A.txt", cl->A);
  test::writeAsciiMatrix(p.dir + "/ref_cle_A.txt", cle->A);
  // Octave: (1) the exported closed loops match ours and are stable; (2) an independent closed
  // loop from the exported pieces with Octave's own algebra: actuators and vehicle with the
  // load-torque and TWD feedback (an algebraic loop), the mixing matrix and the FCS, by the
  // documented signal orders; its poles must match ours.
  const std::string script = R"(
[A,B,C,D] = closedloop;  Aref = load('ref_cl_A.txt');
printf('cl_rel %.3e\n', max(abs(A(:)-Aref(:)))/max(1,max(abs(Aref(:)))));
printf('cl_maxre %.6e\n', max(real(eig(A))));
[A,B,C,D] = closedloop_eo;  Aref = load('ref_cle_A.txt');
printf('cle_rel %.3e\n', max(abs(A(:)-Aref(:)))/max(1,max(abs(Aref(:)))));
printf('cle_maxre %.6e\n', max(real(eig(A))));
[Av,Bv,Cv,Dv] = vehicle; [Aa,Ba,Ca,Da] = comb_actuator; [Af,Bf,Cf,Df] = fcs;
load ThVC.mat -ascii
veh = ss(Av,Bv,Cv,Dv); act = ss(Aa,Ba,Ca,Da); fc = ss(Af,Bf,Cf,Df);
% plant P = [act; veh] with inputs [act 42; veh 43] and outputs [act 42; veh 28]
P = append(act, veh);
% internal feedback u_int = K_int y: act outputs -> vehicle inputs, vehicle TL -> act TL inputs
na_u = 42; nv_u = 43; na_y = 42; nv_y = 28;
K = zeros(na_u+nv_u, na_y+nv_y);
K(na_u+(1:18),  1:18)  = eye(18);          % deflections
K(na_u+(19:24), 37:42) = eye(6);           % throttles
K(na_u+(25:42), 19:36) = eye(18);          % gimbal accelerations (TWD)
K(25:42, na_y+(11:28)) = eye(18);          % load torques back to the actuators
% FCS: inputs [phi-cmd theta-cmd psi-cmd p q r Nz Ny]; outputs -> ThVC -> act commands 1..24
Pf = append(P, fc);
nf_u = 8; nf_y = 3;
Kf = zeros(na_u+nv_u+nf_u, na_y+nv_y+nf_y);
Kf(1:na_u+nv_u, 1:na_y+nv_y) = K;
Kf(1:24, na_y+nv_y+(1:3)) = ThVC;
Kf(na_u+nv_u+(1:3), na_y+(4:6)) = eye(3);  % attitudes
Kf(na_u+nv_u+(4:6), na_y+(1:3)) = eye(3);  % rates
Kf(na_u+nv_u+(7:8), na_y+(9:10)) = eye(2); % Nz Ny
T = feedback(Pf, Kf, +1);
e1 = sort(eig(T.a)); e2 = sort(eig(closedloop));
printf('octave_maxre %.6e\n', max(real(e1)));
printf('pole_match %.3e\n', max(abs(sort(abs(e1)) - sort(abs(e2))))/max(abs(e2)));
)";
  std::string out = test::runOctave(script, p.dir);
  auto value = [&](const std::string& key) {
    auto pos = out.find(key + " ");
    EXPECT_NE(pos, std::string::npos) << key << " missing in:\n" << out;
    return pos == std::string::npos ? NAN : std::stod(out.substr(pos + key.size() + 1));
  };
  EXPECT_LT(value("cl_rel"), 1e-12);
  EXPECT_LT(value("cle_rel"), 1e-12);
  EXPECT_LT(value("cl_maxre"), 0.0);
  EXPECT_LT(value("cle_maxre"), 0.0);
  EXPECT_LT(value("octave_maxre"), 0.0);
  EXPECT_LT(value("pole_match"), 1e-6);
}

namespace {
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int col(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i].rfind(name + " (", 0) == 0 || header[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double maxAbs(const std::string& name, double t0, double t1) const {
    const int c = col(name);
    double m = 0;
    for (const auto& r : rows)
      if (r[0] >= t0 && r[0] <= t1) m = std::max(m, std::abs(r[c]));
    return m;
  }
  double last(const std::string& name) const { return rows.back()[col(name)]; }
};
Csv readCsv(const std::string& path) {
  Csv c;
  std::istringstream in(test::readFile(path));
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) c.header.push_back(h);
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::stringstream ls(line);
    for (std::string v; std::getline(ls, v, ',');) r.push_back(std::stod(v));
    c.rows.push_back(r);
  }
  return c;
}
}  // namespace

TEST(Example, EngineFailsAtEightSecondsAndTheVehicleStaysStable) {
  const Project& p = project();
  const Csv nom = readCsv(p.dir + "/sim_nominal.csv");
  const Csv eo = readCsv(p.dir + "/sim_engine_out.csv");
  ASSERT_EQ(nom.rows.size(), 8001u);  // 40 s every 5 ms
  ASSERT_EQ(eo.rows.size(), 8001u);
  const double d2r = M_PI / 180;
  for (const Csv* c : {&nom, &eo}) {
    // The attitudes follow the (-2, 2, 2) deg command and settle (stable, no divergence).
    EXPECT_NEAR(c->last("theta"), 2 * d2r, 0.3 * d2r);
    EXPECT_NEAR(c->last("psi"), 2 * d2r, 0.3 * d2r);
    EXPECT_LT(c->last("phi"), -1.0 * d2r);
    EXPECT_LT(c->maxAbs("phi", 30, 40), 2.5 * d2r);
    // Throttles stay well inside +-0.45.
    for (int k = 4; k <= 9; ++k) EXPECT_LT(c->maxAbs("thr_" + std::to_string(k), 0, 40), 0.45) << k;
  }
  // Before the failure both runs are the same simulation.
  EXPECT_NEAR(nom.maxAbs("dp_4", 0, 7.99), eo.maxAbs("dp_4", 0, 7.99), 1e-9);
  // After it, engine 9 idles and the remaining engines work harder (the seed's figure 13.3).
  EXPECT_LT(eo.maxAbs("thr_9", 30, 40), 1e-3 * eo.maxAbs("thr_4", 30, 40) + 1e-9);
  EXPECT_GT(eo.maxAbs("dp_4", 8, 40), 1.3 * nom.maxAbs("dp_4", 8, 40));
  EXPECT_GT(eo.maxAbs("thr_4", 8, 40), 1.3 * nom.maxAbs("thr_4", 8, 40));
  // Continuity at the switch: carrying every state by name keeps the attitude continuous.
  const int c = eo.col("theta");
  double jump = 0;
  for (size_t i = 1; i < eo.rows.size(); ++i)
    if (eo.rows[i - 1][0] >= 7.9 && eo.rows[i][0] <= 8.1) jump = std::max(jump, std::abs(eo.rows[i][c] - eo.rows[i - 1][c]));
  EXPECT_LT(jump, 1e-4);
}

TEST(Example, AnalyzeVerbWritesTheReport) {
  const Project& p = project();
  std::ostringstream out, err;
  const std::string outDir = p.dir + "/analysis";
  int rc = cli::runCli({"analyze", p.dir, "--out", outDir}, out, err);
  ASSERT_EQ(rc, 0) << err.str();
  const std::string json = test::readFile(outDir + "/report.json");
  EXPECT_NE(json.find("\"name\": \"Nominal (9 engines)\""), std::string::npos);
  EXPECT_NE(json.find("\"name\": \"Engine 9 out (8 engines)\""), std::string::npos);
  EXPECT_EQ(json.find("\"closed_loop_stable\": false"), std::string::npos);
  EXPECT_TRUE(fs::exists(outDir + "/report.md"));
  EXPECT_TRUE(fs::exists(outDir + "/nominal_9_engines_pitch_loop.csv"));
}

TEST(Example, PlotVerbRendersNominalOverEngineOut) {
  const Project& p = project();
  std::ostringstream out, err;
  const std::string csv = p.dir + "/pitch_open.csv";
  const cli::Args args = {"plot", p.dir + "/Multi-Eng-RLB.Qdr", "--system", "Open-Loop System", "--kind", "nichols",
                          "--input", "2", "--output", "2", "--negate", "--points", "500",
                          "--overlay", p.dir + "/Eng-Out-RLB.Qdr", "--overlay-system", "Open-Loop System, Engine-9 Out",
                          "--out", csv};
  int rc = cli::runCli(args, out, err);
#ifdef MAXQ_HAVE_RENDER
  ASSERT_EQ(rc, 0) << err.str();
  const std::string text = test::readFile(csv);
  // Two loci of 500 points each (nominal and engine out) plus the grid and critical point.
  EXPECT_NE(text.find("Open-Loop System, Engine-9 Out"), std::string::npos);
  EXPECT_GT(std::count(text.begin(), text.end(), '\n'), 1000);
  std::ostringstream out2, err2;
  cli::Args png = args;
  png.back() = p.dir + "/pitch_open.png";
  ASSERT_EQ(cli::runCli(png, out2, err2), 0) << err2.str();
  EXPECT_GT(fs::file_size(p.dir + "/pitch_open.png"), 10000u);
#else
  EXPECT_EQ(rc, 2);
  EXPECT_NE(err.str().find("built without the plot library"), std::string::npos);
#endif
}
