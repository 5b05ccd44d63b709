// The Flixan example end to end: both batch files of data/examples/multi-engine-rlb run into a
// scratch copy of the project, then the story is checked from the numbers:
//  - the nominal and engine-out closed loops are stable (our eigenvalues and Octave's, from the
//    exported m-files);
//  - every axis keeps >= 6 dB and >= 30 deg loop-at-a-time margins in both configurations, and the
//    engine-out margins stay close to the nominal ones;
//  - the mixing matrices: ThVC_eo has (near) zero rows for engine 9; the throttle range stays
//    +-0.45;
//  - Octave reproduces our exported matrices and closes the loop itself from vehicle.m,
//    comb_actuator.m, fcs.m and ThVC.mat (an independent interconnection) with the same poles.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "commands.hpp"
#include "io/qdr_file.hpp"
#include "project/batch.hpp"
#include "project/loop_analysis.hpp"
#include "project/project_analysis.hpp"
#include "project/sim_processor.hpp"
#include "analysis/frequency_response.hpp"
#include "analysis/loops.hpp"
#include "long_double_response.hpp"
#include "test_support.hpp"

#ifdef MAXQ_HAVE_RENDER
#include <QColor>
#include <QImage>
#endif

namespace fs = std::filesystem;
using namespace maxq;

namespace {

struct Project {
  std::string dir;
  QdrFile nominal, engineOut;
  std::vector<LoopAnalysisResult> results;
  // Why building the project failed (each empty when that step succeeded); checked by
  // TestExample::initTestCase.
  std::string batchErrors, loadErrors, specErrors;
};

const Project& project() {
  static Project p = [] {
    Project r;
    const test::ExampleBatch batch = test::runExampleBatch("example_project");
    r.dir = batch.dir;
    r.batchErrors = batch.errors;
    Diagnostics d;
    r.nominal = QdrFile::load(r.dir + "/Multi-Eng-RLB.Qdr", d);
    r.engineOut = QdrFile::load(r.dir + "/Eng-Out-RLB.Qdr", d);
    if (d.hasErrors()) r.loadErrors = d.toString();
    for (auto [file, qdr] :
         {std::pair{"Multi-Eng-RLB.Inp", &r.nominal}, std::pair{"Eng-Out-RLB.Inp", &r.engineOut}}) {
      InpFile inp = readInpFile(r.dir + "/" + file, d);
      for (const Dataset* ds : inp.ofKeyword(kFrequencyAnalysisKeyword)) {
        LoopAnalysisSpec spec;
        if (!parseLoopAnalysisSpec(*ds, spec, d)) r.specErrors += d.toString();
        r.results.push_back(analyzeLoops(*qdr, spec));
      }
    }
    return r;
  }();
  return p;
}

}  // namespace

class TestExample : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void batchWritesTheExampleFiles();
  void bothConfigurationsStableWithMarginsKeptAfterEngine9Fails();
  void engineOutMixingLogicIdlesEngine9();
  void loopResponsesAgreeWithALongDoubleSolve();
  void bothConfigurationsTogetherGiveTheSameResults();
  void octaveReproducesMatricesAndClosesTheLoopIndependently();
  void engineFailsAtEightSecondsAndTheVehicleStaysStable();
  void simulationsAgreeWithTightCvodeAndOctaveLsim();
  void analyzeVerbWritesTheReport();
  void analyzeVerbIsOneCoreCall();
  void plotVerbRendersNominalOverEngineOut();
  void plotVerbDrawsTheSimulationTimeHistories();
  void plotVerbTimeHistoryBadInput();
};

// Both batch files run, their systems files load, and every frequency-analysis dataset parses.
void TestExample::initTestCase() {
  const Project& p = project();
  QVERIFY2(p.batchErrors.empty(), p.batchErrors.c_str());
  QVERIFY2(p.loadErrors.empty(), p.loadErrors.c_str());
  QVERIFY2(p.specErrors.empty(), p.specErrors.c_str());
}

void TestExample::batchWritesTheExampleFiles() {
  const Project& p = project();
  for (const char* f : {"Multi-Eng-RLB.Qdr", "Eng-Out-RLB.Qdr", "vehicle.m", "vehicle_eo.m",
                        "ThVC.mat", "ThVC_eo.mat", "fcs.m", "comb_actuator.m", "openloop.m",
                        "openloop_eo.m", "closedloop.m", "closedloop_eo.m"})
    QVERIFY2(fs::exists(fs::path(p.dir) / f), MAXQ_MSG(f));
  const StateSpace* v =
      p.nominal.findSystem("Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec");
  MAXQ_VERIFY_NE(v, nullptr);
  MAXQ_VERIFY_EQ(v->nstates(), 8 + 6 * 4);  // rigid body + 6 tanks x 2 directions
  MAXQ_VERIFY_EQ(v->ninputs(),
                 9 + 9 + 6 + 9 + 9 + 1);  // deflections, throttles, TWD accelerations, gust
  const NamedMatrix* k = p.nominal.findMatrix("ThVC");
  MAXQ_VERIFY_NE(k, nullptr);
  MAXQ_VERIFY_EQ(k->value.rows(), 24);
  MAXQ_VERIFY_EQ(k->value.cols(), 3);
}

void TestExample::bothConfigurationsStableWithMarginsKeptAfterEngine9Fails() {
  const Project& p = project();
  MAXQ_VERIFY_EQ(p.results.size(), 2u);
  for (const auto& r : p.results) {
    MAXQ_SCOPED_TRACE(r.spec.configuration);
    QVERIFY2(r.closedLoopStable, MAXQ_MSG("max Re(pole) " << r.closedLoopMaxRealPole));
    MAXQ_VERIFY_EQ(r.axes.size(), 3u);
    for (const auto& a : r.axes) {
      MAXQ_SCOPED_TRACE(a.name);
      QVERIFY2(a.margins.stable, MAXQ_MSG());
      QVERIFY2(!a.margins.gainMargins.empty(), MAXQ_MSG());
      QVERIFY2(!a.margins.phaseMargins.empty(), MAXQ_MSG());
      for (const auto& g : a.margins.gainMargins)
        MAXQ_VERIFY_GE(std::abs(g.db), 6.0, "GM at w = " << g.w);
      for (const auto& ph : a.margins.phaseMargins)
        MAXQ_VERIFY_GE(ph.deg, 30.0, "PM at w = " << ph.w);
      // Aerodynamically unstable in pitch and yaw (and slosh-coupled in roll): the loop has a
      // gain-reduction margin as well as an upper one.
      QVERIFY2(a.margins.lowerGm().has_value(), MAXQ_MSG());
      QVERIFY2(a.margins.upperGm().has_value(), MAXQ_MSG());
    }
  }
  // The mixing-logic redesign makes the failure nearly transparent to the FCS.
  for (size_t i = 0; i < 3; ++i) {
    const auto& n = p.results[0].axes[i].margins;
    const auto& e = p.results[1].axes[i].margins;
    MAXQ_SCOPED_TRACE(p.results[0].axes[i].name);
    MAXQ_VERIFY_NEAR(e.pm->deg, n.pm->deg, 6.0);
    MAXQ_VERIFY_NEAR(e.upperGm()->db, n.upperGm()->db, 1.5);
    MAXQ_VERIFY_NEAR(e.lowerGm()->db, n.lowerGm()->db, 1.0);
  }
}

void TestExample::engineOutMixingLogicIdlesEngine9() {
  const Project& p = project();
  const NamedMatrix* k = p.engineOut.findMatrix("ThVC_eo");
  MAXQ_VERIFY_NE(k, nullptr);
  const double kmax = k->value.cwiseAbs().maxCoeff();
  // rows: dpc_1..9, dyc_1..9, thrc_4..9: engine 9 is rows 9, 18 and 24 (1-based).
  for (int row : {8, 17, 23})
    MAXQ_VERIFY_LT(k->value.row(row).cwiseAbs().maxCoeff(), 1e-4 * kmax, "row " << row + 1);
  // The healthy engines work harder: the largest engine-out gains exceed the nominal ones.
  const NamedMatrix* kn = p.nominal.findMatrix("ThVC");
  MAXQ_VERIFY_NE(kn, nullptr);
  MAXQ_VERIFY_GT(kmax, kn->value.cwiseAbs().maxCoeff());
}

// Every loop-at-a-time transfer of both configurations (86 states) on every 50th point of the
// analysis grid: the default engine (Schur modal sum, cancelling points re-solved) and the
// Hessenberg engine against a long-double LU solve of the same matrices. Measured 2026-12-22:
// worst 1.3e-8 relative (yaw, engine 9 out) for both engines, 1e-10 to 8e-9 elsewhere; the default engine's
// cancellation threshold (FreqOptions::cancellationRatio) re-solves no point of these loops.
void TestExample::loopResponsesAgreeWithALongDoubleSolve() {
  const Project& p = project();
  for (const auto& r : p.results) {
    const QdrFile& qdr =
        r.spec.configuration == p.results.front().spec.configuration ? p.nominal : p.engineOut;
    const StateSpace* g = qdr.findSystem(r.spec.openLoopTitle);
    MAXQ_VERIFY_NE(g, nullptr);
    const int M = static_cast<int>(r.spec.loopNames.size());
    std::vector<int> first(M);
    for (int k = 0; k < M; ++k) first[k] = k;
    const StateSpace L = loopFromOpenLoopSystem(selectOutputs(selectInputs(*g, first), first)).L;
    std::vector<double> w;
    for (size_t k = 0; k < r.w.size(); k += 50) w.push_back(r.w[k]);
    for (int i = 0; i < M; ++i) {
      MAXQ_SCOPED_TRACE(r.spec.configuration << ", " << r.spec.loopNames[i]);
      const StateSpace li = loopAtATime(L, i).L;
      FreqOptions hess;
      hess.method = FreqMethod::Hessenberg;
      const FrequencyResponse schur = freqResponse(li, w), hessenberg = freqResponse(li, w, hess);
      double worstSchur = 0.0, worstHess = 0.0;
      for (size_t k = 0; k < w.size(); ++k) {
        const std::complex<long double> ref = test::longDoubleResponse(li, w[k]);
        const auto err = [&](std::complex<double> v) {
          return static_cast<double>(std::abs(std::complex<long double>(v.real(), v.imag()) - ref) /
                                     std::abs(ref));
        };
        worstSchur = std::max(worstSchur, err(schur.value(k, 0, 0)));
        worstHess = std::max(worstHess, err(hessenberg.value(k, 0, 0)));
      }
      qInfo(
          "%s, %s: worst relative error Schur %.3g (%zu of %zu points re-solved), Hessenberg %.3g",
          r.spec.configuration.c_str(), r.spec.loopNames[i].c_str(), worstSchur,
          schur.refinedPoints, w.size(), worstHess);
      MAXQ_VERIFY_LE(worstSchur, 1e-7);
      MAXQ_VERIFY_LE(worstHess, 1e-7);
    }
  }
}

// analyzeLoopsAll (how `analyze` runs the two configurations, side by side on fewer threads
// each) gives the results of analyzeLoops one at a time, bit for bit.
void TestExample::bothConfigurationsTogetherGiveTheSameResults() {
  const Project& p = project();
  MAXQ_VERIFY_EQ(p.results.size(), 2u);
  const std::vector<LoopAnalysisResult> together =
      analyzeLoopsAll({{&p.nominal, p.results[0].spec}, {&p.engineOut, p.results[1].spec}});
  MAXQ_VERIFY_EQ(together.size(), 2u);
  for (size_t c = 0; c < 2; ++c) {
    const auto& a = p.results[c];
    const auto& b = together[c];
    MAXQ_SCOPED_TRACE(a.spec.configuration);
    MAXQ_VERIFY_EQ(b.spec.configuration, a.spec.configuration);
    MAXQ_VERIFY_EQ(b.closedLoopMaxRealPole, a.closedLoopMaxRealPole);
    MAXQ_VERIFY_EQ(b.axes.size(), a.axes.size());
    for (size_t i = 0; i < a.axes.size(); ++i) {
      const auto& ma = a.axes[i].margins;
      const auto& mb = b.axes[i].margins;
      MAXQ_VERIFY_EQ(mb.gainMargins.size(), ma.gainMargins.size(), i);
      MAXQ_VERIFY_EQ(mb.phaseMargins.size(), ma.phaseMargins.size(), i);
      for (size_t k = 0; k < ma.gainMargins.size(); ++k)
        MAXQ_VERIFY_EQ(mb.gainMargins[k].db, ma.gainMargins[k].db, i << "," << k);
      for (size_t k = 0; k < ma.phaseMargins.size(); ++k)
        MAXQ_VERIFY_EQ(mb.phaseMargins[k].deg, ma.phaseMargins[k].deg, i << "," << k);
      MAXQ_VERIFY_EQ(b.axes[i].bode.response.size(), a.axes[i].bode.response.size(), i);
      QVERIFY2(b.axes[i].bode.response == a.axes[i].bode.response, MAXQ_MSG("axis " << i));
    }
    MAXQ_VERIFY_EQ(b.sigmas.size(), a.sigmas.size());
    for (size_t k = 0; k < a.sigmas.size(); ++k)
      QVERIFY2(b.sigmas[k].sigma.sv == a.sigmas[k].sigma.sv, MAXQ_MSG("sigma set " << k));
  }
}

void TestExample::octaveReproducesMatricesAndClosesTheLoopIndependently() {
  const Project& p = project();
  const StateSpace* cl = p.nominal.findSystem("Closed-Loop Simulation");
  const StateSpace* cle = p.engineOut.findSystem("Closed-Loop Simulation, Engine-9 Out");
  MAXQ_VERIFY_NE(cl, nullptr);
  MAXQ_VERIFY_NE(cle, nullptr);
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
  MAXQ_RUN_OCTAVE(octaveRun, script, p.dir);
  std::string out = octaveRun.out;
  auto value = [&](const std::string& key) {
    auto pos = out.find(key + " ");
    if (pos == std::string::npos)
      QTest::qFail(MAXQ_MSG(key << " missing in:\n" << out), __FILE__, __LINE__);
    return pos == std::string::npos ? NAN : std::stod(out.substr(pos + key.size() + 1));
  };
  MAXQ_VERIFY_LT(value("cl_rel"), 1e-12);
  MAXQ_VERIFY_LT(value("cle_rel"), 1e-12);
  MAXQ_VERIFY_LT(value("cl_maxre"), 0.0);
  MAXQ_VERIFY_LT(value("cle_maxre"), 0.0);
  MAXQ_VERIFY_LT(value("octave_maxre"), 0.0);
  MAXQ_VERIFY_LT(value("pole_match"), 1e-6);
}

namespace {
// A simulation CSV (test::readCsv) with lookups by column name; a missing column or an unreadable
// file fails the current test (QTest::qFail) and reads column 0.
struct Csv : test::Csv {
  int col(const std::string& name) const {
    const int c = test::Csv::col(name);
    if (c >= 0) return c;
    QTest::qFail(MAXQ_MSG("no column " << name), __FILE__, __LINE__);
    return 0;
  }
  double maxAbs(const std::string& name, double t0, double t1) const {
    const int c = col(name);
    double m = 0;
    for (const auto& r : rows)
      if (r[0] >= t0 && r[0] <= t1) m = std::max(m, std::abs(r[static_cast<size_t>(c)]));
    return m;
  }
  double last(const std::string& name) const { return rows.back()[static_cast<size_t>(col(name))]; }
};
Csv readCsv(const std::string& path) {
  Csv c;
  static_cast<test::Csv&>(c) = test::readCsv(path);
  if (!c.error.empty()) QTest::qFail(c.error.c_str(), __FILE__, __LINE__);
  return c;
}
}  // namespace

void TestExample::engineFailsAtEightSecondsAndTheVehicleStaysStable() {
  const Project& p = project();
  const Csv nom = readCsv(p.dir + "/sim_nominal.csv");
  const Csv eo = readCsv(p.dir + "/sim_engine_out.csv");
  MAXQ_VERIFY_EQ(nom.rows.size(), 8001u);  // 40 s every 5 ms
  MAXQ_VERIFY_EQ(eo.rows.size(), 8001u);
  const double d2r = M_PI / 180;
  for (const Csv* c : {&nom, &eo}) {
    // The attitudes follow the (-2, 2, 2) deg command and settle (stable, no divergence).
    MAXQ_VERIFY_NEAR(c->last("theta"), 2 * d2r, 0.3 * d2r);
    MAXQ_VERIFY_NEAR(c->last("psi"), 2 * d2r, 0.3 * d2r);
    MAXQ_VERIFY_LT(c->last("phi"), -1.0 * d2r);
    MAXQ_VERIFY_LT(c->maxAbs("phi", 30, 40), 2.5 * d2r);
    // Throttles stay well inside +-0.45.
    for (int k = 4; k <= 9; ++k)
      MAXQ_VERIFY_LT(c->maxAbs("thr_" + std::to_string(k), 0, 40), 0.45, k);
  }
  // Before the failure both runs are the same simulation.
  MAXQ_VERIFY_NEAR(nom.maxAbs("dp_4", 0, 7.99), eo.maxAbs("dp_4", 0, 7.99), 1e-9);
  // After it, engine 9 idles and the remaining engines work harder (the Flixan example's figure 13.3).
  MAXQ_VERIFY_LT(eo.maxAbs("thr_9", 30, 40), 1e-3 * eo.maxAbs("thr_4", 30, 40) + 1e-9);
  MAXQ_VERIFY_GT(eo.maxAbs("dp_8", 8, 40),
                 1.3 * nom.maxAbs("dp_8", 8, 40));  // engine 9's right-side neighbour
  MAXQ_VERIFY_GT(eo.maxAbs("thr_4", 8, 40), 1.3 * nom.maxAbs("thr_4", 8, 40));
  // Continuity at the switch: carrying every state by name keeps the attitude continuous.
  const int c = eo.col("theta");
  double jump = 0;
  for (size_t i = 1; i < eo.rows.size(); ++i)
    if (eo.rows[i - 1][0] >= 7.9 && eo.rows[i][0] <= 8.1)
      jump = std::max(jump, std::abs(eo.rows[i][c] - eo.rows[i - 1][c]));
  MAXQ_VERIFY_LT(jump, 1e-4);
}

// The simulations of the batch (the exact stepper, the default) against two independent
// references: CVODE at tight tolerances on the engine-9 failure run (model switch at 8 s), and
// Octave's lsim of the exported closedloop.m on the nominal run (no limit is reached, so the
// limited closed loop is linear there). lsim holds the lagged gust first-order between the 5 ms
// samples, an O(dt^2 u'') input error of about 1e-6 of the response; hence 2e-6 for that check.
void TestExample::simulationsAgreeWithTightCvodeAndOctaveLsim() {
  const Project& p = project();
  Diagnostics d;
  InpFile eoInp = readInpFile(p.dir + "/Eng-Out-RLB.Inp", d);
  const Dataset* ds =
      eoInp.find(kSimulationKeyword,
                 "Engine 9 Failure at 8 sec, 30 ft/s Wind Shear, Attitude Command (-2, 2, 2) deg");
  MAXQ_VERIFY_NE(ds, nullptr);
  SimulationSpec spec;
  QVERIFY2(parseSimulationDataset(*ds, p.engineOut, p.dir, d, spec), MAXQ_MSG(d.toString()));
  MAXQ_VERIFY_EQ(spec.options.integrator.method, IntegratorOptions::Method::Exact);
  const SimResult ex = simulate(spec.scenario, spec.options);
  SimOptions tight = spec.options;
  tight.integrator.method = IntegratorOptions::Method::Bdf;
  tight.integrator.relTol = 1e-11;
  tight.integrator.absTol = 1e-13;
  const SimResult cv = simulate(spec.scenario, tight);
  MAXQ_VERIFY_EQ(ex.t.size(), cv.t.size());
  double worst = 0;
  for (Eigen::Index j = 0; j < ex.y.cols(); ++j) {
    const double s = cv.y.col(j).cwiseAbs().maxCoeff();
    if (s > 0) worst = std::max(worst, (ex.y.col(j) - cv.y.col(j)).cwiseAbs().maxCoeff() / s);
  }
  std::printf("engine-9 failure run: exact vs CVODE (1e-11) max column-relative difference %.2e\n",
              worst);
  MAXQ_VERIFY_LT(worst, 1e-7);
  MAXQ_VERIFY_EQ(ex.switches.size(), 1u);
  MAXQ_VERIFY_EQ(ex.switches[0].carried.size(), cv.switches[0].carried.size());

  // Octave lsim of closedloop.m with the dataset's inputs sampled on the output grid.
  const Csv nom = readCsv(p.dir + "/sim_nominal.csv");
  const StateSpace* cl = p.nominal.findSystem("Closed-Loop Simulation");
  MAXQ_VERIFY_NE(cl, nullptr);
  InpFile nomInp = readInpFile(p.dir + "/Multi-Eng-RLB.Inp", d);
  const Dataset* dn = nomInp.find(
      kSimulationKeyword, "Nominal 40 sec, 30 ft/s Wind Shear, Attitude Command (-2, 2, 2) deg");
  MAXQ_VERIFY_NE(dn, nullptr);
  SimulationSpec ns;
  QVERIFY2(parseSimulationDataset(*dn, p.nominal, p.dir, d, ns), MAXQ_MSG(d.toString()));
  const auto N = static_cast<Eigen::Index>(nom.rows.size());
  Eigen::MatrixXd t(N, 1), u(N, cl->ninputs());
  for (Eigen::Index k = 0; k < N; ++k) {
    t(k, 0) = nom.rows[static_cast<size_t>(k)][0];
    for (int j = 0; j < cl->ninputs(); ++j) {
      auto it = ns.scenario.inputs.find(cl->inputs[static_cast<size_t>(j)].name);
      u(k, j) = it == ns.scenario.inputs.end() ? 0.0 : it->second.value(t(k, 0));
    }
  }
  test::writeAsciiMatrix(p.dir + "/lsim_T.txt", t);
  test::writeAsciiMatrix(p.dir + "/lsim_U.txt", u);
  MAXQ_RUN_OCTAVE(octaveRun, R"(
[A,B,C,D] = closedloop;
y = lsim(ss(A,B,C,D), load('lsim_U.txt'), load('lsim_T.txt'));
save('-ascii', '-double', 'lsim_Y.txt', 'y');
disp('done');
)",
                  p.dir);
  const std::string out = octaveRun.out;
  MAXQ_VERIFY_NE(out.find("done"), std::string::npos, out);
  const Eigen::MatrixXd yo = test::readAsciiMatrix(p.dir + "/lsim_Y.txt");
  MAXQ_VERIFY_EQ(yo.rows(), N);
  MAXQ_VERIFY_EQ(yo.cols(), cl->noutputs());
  double worstO = 0;
  for (int j = 0; j < cl->noutputs(); ++j) {
    const int c = nom.col(cl->outputs[static_cast<size_t>(j)].name);
    const double s = yo.col(j).cwiseAbs().maxCoeff();
    double e = 0;
    for (Eigen::Index k = 0; k < N; ++k)
      e = std::max(e,
                   std::abs(nom.rows[static_cast<size_t>(k)][static_cast<size_t>(c)] - yo(k, j)));
    if (s > 0) worstO = std::max(worstO, e / s);
  }
  std::printf("nominal run vs Octave lsim of closedloop.m: max column-relative difference %.2e\n",
              worstO);
  MAXQ_VERIFY_LT(worstO, 2e-6);
}

void TestExample::analyzeVerbWritesTheReport() {
  const Project& p = project();
  std::ostringstream out, err;
  const std::string outDir = p.dir + "/analysis";
  int rc = cli::runCli({"analyze", p.dir, "--out", outDir}, out, err);
  MAXQ_VERIFY_EQ(rc, 0, err.str());
  const std::string json = test::readFile(outDir + "/report.json");
  MAXQ_VERIFY_NE(json.find("\"name\": \"Nominal (9 engines)\""), std::string::npos);
  MAXQ_VERIFY_NE(json.find("\"name\": \"Engine 9 out (8 engines)\""), std::string::npos);
  MAXQ_VERIFY_EQ(json.find("\"closed_loop_stable\": false"), std::string::npos);
  QVERIFY2(fs::exists(outDir + "/report.md"), MAXQ_MSG());
  QVERIFY2(fs::exists(outDir + "/nominal_9_engines_pitch_loop.csv"), MAXQ_MSG());
}

// `analyze` only arranges: analyzeProject + writeProjectReport give the verb's report byte for
// byte, with the margins of analyzeLoops on each configuration; the batch runs only when a
// systems file is older than its input file (or with rerun). Bad options and a folder without
// analyses are errors naming the option or the folder.
void TestExample::analyzeVerbIsOneCoreCall() {
  const Project& p = project();
  ProjectAnalysisOptions options;
  options.projectDir = p.dir;
  ProjectAnalysis a;
  Diagnostics diag;
  QVERIFY2(analyzeProject(options, a, diag), qPrintable(QString::fromStdString(diag.toString())));
  MAXQ_VERIFY_EQ(a.inputFiles.size(), 2u);
  QVERIFY2(a.batchesRun.empty(), "the systems files are newer than the input files");
  MAXQ_VERIFY_EQ(a.results.size(), p.results.size());
  for (size_t c = 0; c < a.results.size(); ++c)
    for (size_t i = 0; i < a.results[c].axes.size(); ++i) {
      const auto& got = a.results[c].axes[i].margins;
      const auto& want = p.results[c].axes[i].margins;
      QVERIFY(got.pm && want.pm);
      MAXQ_VERIFY_LT(std::abs(got.pm->deg - want.pm->deg), 1e-9);
      MAXQ_VERIFY_LT(std::abs(got.lowerGm()->db - want.lowerGm()->db), 1e-9);
    }
  const std::string outDir = test::freshTempDir("project_report");
  const auto files = writeProjectReport(a, outDir, diag);
  QVERIFY2(!diag.hasErrors(), qPrintable(QString::fromStdString(diag.toString())));
  MAXQ_VERIFY_GT(files.size(), 2u);
  MAXQ_VERIFY_EQ(test::readFile(outDir + "/report.json"),
                 test::readFile(p.dir + "/analysis/report.json"));
  MAXQ_VERIFY_EQ(test::readFile(outDir + "/report.md"),
                 test::readFile(p.dir + "/analysis/report.md"));
  const std::string summary = projectAnalysisSummary(a);
  MAXQ_VERIFY_NE(summary.find("Nominal (9 engines): closed loop stable"), std::string::npos,
                 summary);

  // An input file newer than its systems file: its batch runs (and only its).
  const fs::path inp = fs::path(p.dir) / "Eng-Out-RLB.Inp";
  fs::last_write_time(
      inp, fs::last_write_time(fs::path(p.dir) / "Eng-Out-RLB.Qdr") + std::chrono::seconds(2));
  std::ostringstream log;
  options.log = &log;
  QVERIFY2(analyzeProject(options, a, diag), qPrintable(QString::fromStdString(diag.toString())));
  MAXQ_VERIFY_EQ(a.batchesRun.size(), 1u);
  MAXQ_VERIFY_EQ(fs::path(a.batchesRun[0]).filename().string(), std::string("Eng-Out-RLB.Inp"));
  MAXQ_VERIFY_NE(log.str().find("running the batch of Eng-Out-RLB.Inp"), std::string::npos);

  Diagnostics bad;
  QVERIFY(!analyzeProject(ProjectAnalysisOptions{}, a, bad));
  MAXQ_VERIFY_NE(bad.toString().find("ProjectAnalysisOptions.projectDir = '': must name the "
                                     "project folder"),
                 std::string::npos, bad.toString());
  const std::string empty = test::freshTempDir("project_without_analyses");
  test::writeFile(empty + "/Only.Inp", "");
  options.projectDir = empty;
  Diagnostics none;
  QVERIFY(!analyzeProject(options, a, none));
  MAXQ_VERIFY_NE(none.toString().find(empty + ": error: no FREQUENCY CONTROL ANALYSIS dataset"),
                 std::string::npos, none.toString());
}

void TestExample::plotVerbRendersNominalOverEngineOut() {
  const Project& p = project();
  std::ostringstream out, err;
  const std::string csv = p.dir + "/pitch_open.csv";
  const cli::Args args = {"plot",
                          p.dir + "/Multi-Eng-RLB.Qdr",
                          "--system",
                          "Open-Loop System",
                          "--kind",
                          "nichols",
                          "--input",
                          "2",
                          "--output",
                          "2",
                          "--negate",
                          "--points",
                          "500",
                          "--overlay",
                          p.dir + "/Eng-Out-RLB.Qdr",
                          "--overlay-system",
                          "Open-Loop System, Engine-9 Out",
                          "--out",
                          csv};
  int rc = cli::runCli(args, out, err);
#ifdef MAXQ_HAVE_RENDER
  MAXQ_VERIFY_EQ(rc, 0, err.str());
  const std::string text = test::readFile(csv);
  // Two loci of 500 points each (nominal and engine out) plus the grid and critical point.
  MAXQ_VERIFY_NE(text.find("Open-Loop System, Engine-9 Out"), std::string::npos);
  MAXQ_VERIFY_GT(std::count(text.begin(), text.end(), '\n'), 1000);
  std::ostringstream out2, err2;
  cli::Args png = args;
  png.back() = p.dir + "/pitch_open.png";
  MAXQ_VERIFY_EQ(cli::runCli(png, out2, err2), 0, err2.str());
  MAXQ_VERIFY_GT(fs::file_size(p.dir + "/pitch_open.png"), 10000u);
#else
  MAXQ_VERIFY_EQ(rc, 2);
  MAXQ_VERIFY_NE(err.str().find("built without the plot library"), std::string::npos);
#endif
}

namespace {
// The CSV that `plot --out X.csv` writes: per curve "# panel,curve,x,y", then
// "panel,curve,x label,y label" (fields quoted when they hold a comma), x,y rows, a blank line.
struct PlottedCurve {
  std::string panel, yLabel;
  std::vector<double> x, y;
};
std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> f(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted && ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      f.back() += '"';
      ++i;
    } else if (ch == '"') {
      quoted = !quoted;
    } else if (ch == ',' && !quoted) {
      f.emplace_back();
    } else {
      f.back() += ch;
    }
  }
  return f;
}
// The curves of a plot CSV into `curves`; a malformed curve header fails the calling test.
void readPlotCsv(const std::string& path, std::map<std::string, PlottedCurve>& curves) {
  curves.clear();
  std::istringstream in(test::readFile(path));
  std::string line;
  PlottedCurve* cur = nullptr;
  while (std::getline(in, line)) {
    if (line.empty()) {
      cur = nullptr;
    } else if (line.rfind("# ", 0) == 0) {
      std::getline(in, line);
      const auto f = csvFields(line);
      MAXQ_VERIFY_EQ(f.size(), 4u, line);
      if (f.size() != 4) return;
      MAXQ_VERIFY_EQ(curves.count(f[1]), 0u, "curve " << f[1] << " twice");
      cur = &curves[f[1]];
      cur->panel = f[0];
      cur->yLabel = f[3];
      MAXQ_VERIFY_EQ(f[2], "Time (s)");
    } else if (cur) {
      const auto f = csvFields(line);
      cur->x.push_back(std::stod(f.at(0)));
      cur->y.push_back(std::stod(f.at(1)));
    }
  }
}
// The unit of a simulate CSV column, from its header "name (unit)".
std::string unitOf(const Csv& c, const std::string& name) {
  const std::string& h = c.header[static_cast<size_t>(c.col(name))];
  return h.size() > name.size() + 3 ? h.substr(name.size() + 2, h.size() - name.size() - 3) : "";
}
std::string inParens(const std::string& text) {
  std::string s = "(";
  s += text;
  s += ')';
  return s;
}
}  // namespace

// `maxq-cli plot --kind time` on the example's two simulations (engine 9 failing at 8 s, the
// nominal run overlaid): the plotted data are the simulate CSV columns times the panel scale,
// the presets draw the Flixan example's figures 13.1 and 13.3, and the PNG has the requested size and curves.
void TestExample::plotVerbDrawsTheSimulationTimeHistories() {
  const Project& p = project();
  const std::string eoPath = p.dir + "/sim_engine_out.csv", nomPath = p.dir + "/sim_nominal.csv";
  const cli::Args base = {"plot",  "--kind",           "time",         "--csv",
                          eoPath,  "--legend",         "engine 9 out", "--overlay-csv",
                          nomPath, "--overlay-legend", "nominal"};
  cli::Args explicitPanels = base;
  for (const char* a :
       {"--panel", "Pitch|(deg)|theta,dp_9|deg", "--panel", "Throttle x 2.5||thr_4|2.5"})
    explicitPanels.push_back(a);
  explicitPanels.insert(explicitPanels.end(), {"--out", p.dir + "/time_explicit.csv"});
  std::ostringstream out, err;
  const int rc = cli::runCli(explicitPanels, out, err);
#ifdef MAXQ_HAVE_RENDER
  MAXQ_VERIFY_EQ(rc, 0, err.str());
  const Csv eo = readCsv(eoPath), nom = readCsv(nomPath);
  std::map<std::string, PlottedCurve> curves;
  readPlotCsv(p.dir + "/time_explicit.csv", curves);
  if (QTest::currentTestFailed()) return;
  MAXQ_VERIFY_EQ(curves.size(), 6u);
  const double deg = 180.0 / M_PI;
  struct Expect {
    const char* column;
    const char* panel;
    double scale;
  };
  for (const Expect& e : {Expect{"theta", "Pitch", deg}, Expect{"dp_9", "Pitch", deg},
                          Expect{"thr_4", "Throttle x 2.5", 2.5}})
    for (auto [legend, run] : {std::pair{"engine 9 out", &eo}, std::pair{"nominal", &nom}}) {
      const std::string name = std::string(e.column) + " (" + legend + ")";
      MAXQ_SCOPED_TRACE(name);
      MAXQ_VERIFY_EQ(curves.count(name), 1u);
      const PlottedCurve& c = curves.at(name);
      MAXQ_VERIFY_EQ(c.panel, e.panel);
      MAXQ_VERIFY_EQ(c.x.size(), run->rows.size());
      const int j = run->col(e.column);
      double worst = 0;
      for (size_t i = 0; i < c.x.size(); ++i) {
        MAXQ_VERIFY_EQ(c.x[i], run->rows[i][0]);
        worst = std::max(
            worst, std::abs(c.y[i] - e.scale * run->rows[i][static_cast<size_t>(j)]) /
                       std::max(1e-300, std::abs(e.scale * run->rows[i][static_cast<size_t>(j)])));
      }
      MAXQ_VERIFY_LT(worst, 1e-14);
    }
  MAXQ_VERIFY_EQ(curves.at("theta (nominal)").yLabel, "(deg)");
  // An empty y label comes from the column's unit and the scale.
  MAXQ_VERIFY_EQ(curves.at("thr_4 (nominal)").yLabel, inParens(unitOf(eo, "thr_4")) + " x 2.5");
  // The failure shows: engine 9's pitch gimbal differs from the nominal run only after 8 s.
  auto differs = [&](double t0, double t1) {
    const PlottedCurve &a = curves.at("dp_9 (engine 9 out)"), &b = curves.at("dp_9 (nominal)");
    double d = 0;
    for (size_t i = 0; i < a.x.size(); ++i)
      if (a.x[i] >= t0 && a.x[i] <= t1) d = std::max(d, std::abs(a.y[i] - b.y[i]));
    return d;
  };
  MAXQ_VERIFY_LT(differs(0, 7.99), 1e-9);
  MAXQ_VERIFY_GT(differs(8.5, 40), 1e-3);

  // The default panels (no --panel): the Flixan example's vehicle response and controls, every curve of
  // both runs, y labels from the CSV units (rad shown in deg).
  cli::Args defaults = base;
  defaults.insert(defaults.end(), {"--out", p.dir + "/time_default.csv"});
  std::ostringstream out2, err2;
  MAXQ_VERIFY_EQ(cli::runCli(defaults, out2, err2), 0, err2.str());
  std::map<std::string, PlottedCurve> all;
  readPlotCsv(p.dir + "/time_default.csv", all);
  if (QTest::currentTestFailed()) return;
  const std::vector<std::string> columns = {"phi",   "theta", "psi",   "p",    "q",    "r",
                                            "alpha", "beta",  "Nz",    "Ny",   "dp_9", "dy_9",
                                            "dp_4",  "dy_4",  "thr_4", "thr_9"};
  MAXQ_VERIFY_EQ(all.size(), 2 * columns.size());
  for (const auto& c : columns)
    for (const char* legend : {"engine 9 out", "nominal"}) {
      const std::string name = c + " (" + legend + ")";
      MAXQ_VERIFY_EQ(all.count(name), 1u, name);
      MAXQ_VERIFY_EQ(all.at(name).x.size(),
                     (std::string(legend) == "nominal" ? nom : eo).rows.size(), name);
    }
  std::string rateUnit = unitOf(eo, "q");
  rateUnit.replace(rateUnit.find("rad"), 3, "deg");
  MAXQ_VERIFY_EQ(all.at("q (nominal)").yLabel, inParens(rateUnit));
  MAXQ_VERIFY_EQ(all.at("Nz (nominal)").yLabel, inParens(unitOf(eo, "Nz")));
  MAXQ_VERIFY_DOUBLE_EQ(all.at("dp_4 (engine 9 out)").y.back(), deg * eo.last("dp_4"));
  MAXQ_VERIFY_NE(all.at("phi (nominal)").panel, all.at("q (nominal)").panel);
  MAXQ_VERIFY_EQ(all.at("dp_9 (nominal)").panel, all.at("dy_9 (nominal)").panel);

  // Figures 13.1 and 13.3 as PNG, at the requested size, with coloured curves drawn.
  for (const char* preset : {"vehicle", "controls"}) {
    MAXQ_SCOPED_TRACE(preset);
    const std::string png = p.dir + "/sim_" + preset + ".png";
    cli::Args a = base;
    a.insert(a.end(), {"--preset", preset, "--width", "900", "--height", "1000", "--out", png});
    std::ostringstream o, e;
    MAXQ_VERIFY_EQ(cli::runCli(a, o, e), 0, e.str());
    QImage image(QString::fromStdString(png));
    QVERIFY2(!image.isNull(), MAXQ_MSG());
    MAXQ_VERIFY_EQ(image.width(), 900);
    MAXQ_VERIFY_EQ(image.height(), 1000);
    long nonWhite = 0, coloured = 0;
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x) {
        const QColor c = image.pixelColor(x, y);
        if (c.lightness() < 245) ++nonWhite;
        if (c.hsvSaturation() > 120 && c.value() > 60) ++coloured;
      }
    const double total = 900.0 * 1000.0;
    MAXQ_VERIFY_GT(nonWhite / total, 0.01);
    MAXQ_VERIFY_LT(nonWhite / total, 0.6);
    MAXQ_VERIFY_GT(coloured,
                   5000);  // the curves (about 14,000 px at 900 x 1000), not only axes and grid
  }
#else
  MAXQ_VERIFY_EQ(rc, 2);
  MAXQ_VERIFY_NE(err.str().find("built without the plot library"), std::string::npos);
#endif
}

void TestExample::plotVerbTimeHistoryBadInput() {
  const Project& p = project();
  const std::string eoPath = p.dir + "/sim_engine_out.csv", nomPath = p.dir + "/sim_nominal.csv";
  auto run = [](const cli::Args& a, std::string& errText) {
    std::ostringstream out, err;
    const int rc = cli::runCli(a, out, err);
    errText = err.str();
    return rc;
  };
  std::string e;
  // A --panel syntax error is a usage error.
  MAXQ_VERIFY_EQ(run({"plot", "--kind", "time", "--csv", eoPath, "--panel", "Pitch|theta", "--out",
                      p.dir + "/x.png"},
                     e),
                 2);
  MAXQ_VERIFY_NE(e.find("--panel 'Pitch|theta'"), std::string::npos, e);
#ifdef MAXQ_HAVE_RENDER
  // A column that no run has: exit 1, the message names it, nothing is written.
  const std::string missingOut = p.dir + "/missing.png";
  MAXQ_VERIFY_EQ(run({"plot", "--kind", "time", "--csv", eoPath, "--overlay-csv", nomPath,
                      "--panel", "Pitch|(deg)|theta,theta_dot|deg", "--out", missingOut},
                     e),
                 1);
  MAXQ_VERIFY_NE(e.find(eoPath + ":1: error: no column 'theta_dot'"), std::string::npos, e);
  QVERIFY2(!fs::exists(missingOut), MAXQ_MSG());
  // A malformed row: file:line error, exit 1.
  std::istringstream in(test::readFile(nomPath));
  std::string text, line;
  for (int k = 1; std::getline(in, line) && k <= 10; ++k)
    text += (k == 5 ? line.substr(0, line.rfind(',')) + ",abc" : line) + "\n";
  test::writeFile(p.dir + "/bad.csv", text);
  MAXQ_VERIFY_EQ(
      run({"plot", "--kind", "time", "--csv", p.dir + "/bad.csv", "--out", p.dir + "/bad.png"}, e),
      1);
  MAXQ_VERIFY_NE(e.find(p.dir + "/bad.csv:5: error: column"), std::string::npos, e);
  MAXQ_VERIFY_NE(e.find("'abc' is not a finite number"), std::string::npos, e);
  QVERIFY2(!fs::exists(p.dir + "/bad.png"), MAXQ_MSG());
#endif
}

#ifdef MAXQ_HAVE_RENDER
// The plots are drawn with QCustomPlot widgets, which need a QApplication (offscreen in ctest).
QTEST_MAIN(TestExample)
#else
QTEST_GUILESS_MAIN(TestExample)
#endif
#include "test_example.moc"
