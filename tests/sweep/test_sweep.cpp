// Engine-failure sweeps and dispersions (core/project/sweep) on the bundled example:
// the engine-9 row against the hand-written Eng-Out-RLB.Inp, mirror-image engines, zero-width
// dispersions, the exact gain-margin shift of a scaled FCS gain, reproducibility over threads
// and shards, kill -9 and resume, and bad input.
#include <QProcess>
#include <QtTest/QtTest>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "io/inp_file.hpp"
#include "project/batch.hpp"
#include "project/loop_analysis.hpp"
#include "project/sim_processor.hpp"
#include "project/sweep.hpp"
#include "project/trim_processor.hpp"
#include "project/vehicle_processors.hpp"
#include "test_support.hpp"
#include "vehicle/vehicle_data.hpp"

namespace fs = std::filesystem;
using namespace maxq;

namespace {

const char* kVehicle = "Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec";

std::string exampleDir() { return test::sourceDir() + "/data/examples/multi-engine-rlb"; }

// A scratch project: the example's input files plus `sweeps` as Sweeps.Inp. `extraAnalysis`
// appends a coarse FREQUENCY CONTROL ANALYSIS (2000 points) to the model for the quick tests.
std::string makeProject(const std::string& name, const std::string& sweeps, bool coarse = false) {
  const std::string dir = test::freshTempDir(name);
  for (const char* f : {"Multi-Eng-RLB.Inp", "Eng-Out-RLB.Inp"})
    fs::copy_file(exampleDir() + "/" + f, dir + "/" + f);
  if (coarse) {
    std::string text = test::readFile(dir + "/Multi-Eng-RLB.Inp");
    text +=
        "FREQUENCY CONTROL ANALYSIS ......\n"
        "Coarse Stability Analysis\n"
        "Configuration Name                        : Nominal, coarse grid\n"
        "Open-Loop System                          : Open-Loop System\n"
        "Loop Closure (Positive: u=+y, Negative)   : Positive\n"
        "Loop Names                                : Roll Pitch Yaw\n"
        "Closed-Loop System                        : Closed-Loop Simulation\n"
        "Frequency Range Wmin Wmax (rad/s), Points : 1.0E-3  100.0  2000\n"
        "--------------------------------------------------------------------------------\n";
    test::writeFile(dir + "/Multi-Eng-RLB.Inp", text);
  }
  test::writeFile(dir + "/Sweeps.Inp", sweeps);
  return dir;
}

std::string header(const char* keyword, const std::string& title,
                   const std::string& analysis = "Stability Analysis") {
  return std::string(keyword) + " ......\n" + title +
         "\nModel Input File   : Multi-Eng-RLB.Inp\n"
         "Frequency Analysis : " +
         analysis +
         "\n"
         "Interconnection    : Combined Flight Control System (Roll, Pitch, Yaw)\n"
         "Interconnection    : Open-Loop System\n"
         "Interconnection    : Closed-Loop Simulation\n";
}

const char* kEnd =
    "--------------------------------------------------------------------------------\n";

bool prepare(const std::string& dir, const std::string& title, SweepModel& sm, Diagnostics& diag) {
  InpFile inp = readInpFile(dir + "/Sweeps.Inp", diag);
  if (diag.hasErrors()) return false;
  for (const auto& d : inp.datasets)
    if (d.title == title) return prepareSweep(d, inp, sm, diag);
  diag.error({}, "no dataset " + title);
  return false;
}

// Every crossing of two margin reports agrees to `tol` (dB, deg, and rad/s relative).
std::optional<std::string> sameMargins(const MarginReport& a, const MarginReport& b, double tol,
                                       double dbShift = 0.0) {
  std::ostringstream os;
  os.precision(17);
  // With a gain shift only the phase crossings (gain margins) must match.
  if (a.gainMargins.size() != b.gainMargins.size() ||
      (dbShift == 0.0 && a.phaseMargins.size() != b.phaseMargins.size())) {
    os << "crossing counts differ: GM " << a.gainMargins.size() << " vs " << b.gainMargins.size()
       << ", PM " << a.phaseMargins.size() << " vs " << b.phaseMargins.size();
    return os.str();
  }
  for (size_t i = 0; i < a.gainMargins.size(); ++i) {
    if (std::abs(a.gainMargins[i].db - (b.gainMargins[i].db + dbShift)) > tol ||
        std::abs(a.gainMargins[i].w - b.gainMargins[i].w) >
            tol * std::max(1.0, b.gainMargins[i].w)) {
      os << "gain margin " << i << ": " << a.gainMargins[i].db << " dB @ " << a.gainMargins[i].w
         << " vs " << b.gainMargins[i].db + dbShift << " dB @ " << b.gainMargins[i].w;
      return os.str();
    }
  }
  if (dbShift == 0.0)
    for (size_t i = 0; i < a.phaseMargins.size(); ++i)
      if (std::abs(a.phaseMargins[i].deg - b.phaseMargins[i].deg) > tol ||
          std::abs(a.phaseMargins[i].w - b.phaseMargins[i].w) >
              tol * std::max(1.0, b.phaseMargins[i].w)) {
        os << "phase margin " << i << ": " << a.phaseMargins[i].deg << " deg vs "
           << b.phaseMargins[i].deg;
        return os.str();
      }
  return std::nullopt;
}

std::string sweepText(const SweepTable& t) { return caseFileText(t); }

int runVerb(const std::vector<std::string>& args, std::string* outText = nullptr,
            std::string* errText = nullptr) {
  std::ostringstream out, err;
  const int rc = cli::runCli(args, out, err);
  if (outText) *outText = out.str();
  if (errText) *errText = err.str();
  return rc;
}

}  // namespace

class TestSweep : public QObject {
  Q_OBJECT

 private slots:
  // The sweep's engine-9 row with the hand-written file's thrusts and Ax (Set After Failure
  // lines, rebalance None) equals Eng-Out-RLB.Inp's analysis crossing by crossing to 1e-9, its
  // trim equals that file's TRIM dataset (the function of `maxq-cli trim`) to 1e-9, and its
  // simulation (engine 9 failing at 8 s) gives the peaks of the file's own simulation CSV; the
  // Side rule, which computes the thrusts without the file's rounding, is compared to it
  // (documented difference), and its recomputed Ax is the axial force balance of the canted engines.
  void engine9MatchesHandWrittenEngineOutFile() {
    const std::string sweeps =
        header("ENGINE FAILURE SWEEP", "Engine 9 as Eng-Out-RLB") +
        "Interconnection : Closed-Loop Simulation Model\n"
        "Engines : 9\nRebalance : None\n"
        "Set After Failure : " +
        std::string(kVehicle) +
        " | Nominal Thrust #4 [1] | 8.00000E+05\n"
        "Set After Failure : " +
        kVehicle +
        " | Nominal Thrust #5 [1] | 8.00000E+05\n"
        "Set After Failure : " +
        kVehicle +
        " | Nominal Thrust #6 [1] | 8.00000E+05\n"
        "Set After Failure : " +
        kVehicle +
        " | Nominal Thrust #7 [1] | 1.20000E+06\n"
        "Set After Failure : " +
        kVehicle +
        " | Nominal Thrust #8 [1] | 1.20000E+06\n"
        "Set After Failure : " +
        kVehicle +
        " | Sensed Body Axes Accelerations [1] | 36.8\n"
        "Set After Failure : " +
        kVehicle +
        " | Sensed Body Axes Accelerations [3] | -8.2\n"
        "Trim Analysis : Trim at Max-Q, 9 Engines\n"
        "Simulation : Nominal 40 sec, 30 ft/s Wind Shear, Attitude Command (-2, 2, 2) deg\n"
        "Failure Time (sec) : 8.0\n" +
        kEnd + header("ENGINE FAILURE SWEEP", "Engine 9 by rule Side") +
        "Engines : 9\nRebalance : Side\nRecompute Ax : Yes\n" + kEnd;
    const std::string dir = makeProject("sweep_engine9", sweeps);
    // The hand-written engine-out project: nominal batch (exports fcs.m), then Eng-Out-RLB.
    for (const char* f : {"Multi-Eng-RLB.Inp", "Eng-Out-RLB.Inp"}) {
      BatchOptions bo;
      bo.overwrite = true;
      BatchResult br = runBatch(dir + "/" + f, bo);
      QVERIFY2(br.ok, br.diagnostics.toString().c_str());
    }
    Diagnostics diag;
    InpFile eo = readInpFile(dir + "/Eng-Out-RLB.Inp", diag);
    QdrFile eoQdr = QdrFile::load(dir + "/Eng-Out-RLB.Qdr", diag);
    LoopAnalysisSpec eoSpec;
    QVERIFY(parseLoopAnalysisSpec(
        *eo.find(kFrequencyAnalysisKeyword, "Stability Analysis, Engine-9 Out"), eoSpec, diag));
    const LoopAnalysisResult ref = analyzeLoops(eoQdr, eoSpec);

    SweepModel sm;
    QVERIFY2(prepare(dir, "Engine 9 as Eng-Out-RLB", sm, diag), diag.toString().c_str());
    LoopAnalysisResult got;
    InpFile caseModel;
    const SweepRow row = runSweepRow(sm, 0, false, &got, &caseModel);
    QVERIFY2(!row.error, row.note.c_str());
    QCOMPARE(row.failedEngine, 9);
    QCOMPARE(got.axes.size(), ref.axes.size());
    for (size_t a = 0; a < ref.axes.size(); ++a)
      MAXQ_VERIFY_NO_MISMATCH(sameMargins(got.axes[a].margins, ref.axes[a].margins, 1e-9));
    MAXQ_VERIFY_NEAR(row.maxRealPole, ref.closedLoopMaxRealPole, 1e-9);
    QCOMPARE(row.stable, ref.closedLoopStable);
    // The row's summary numbers are those of the analysis.
    for (size_t a = 0; a < ref.axes.size(); ++a)
      MAXQ_VERIFY_NEAR(row.axes[a].pmDeg, ref.axes[a].margins.pm->deg, 1e-9);

    // Rule Side: thrusts T_rem/2 per side, equal per engine, Ax lowered by the lost thrust.
    SweepModel side;
    QVERIFY2(prepare(dir, "Engine 9 by rule Side", side, diag), diag.toString().c_str());
    LoopAnalysisResult bySide;
    InpFile sideModel;
    const SweepRow srow = runSweepRow(side, 0, false, &bySide, &sideModel);
    QVERIFY2(!srow.error, srow.note.c_str());
    VehicleData v;
    QVERIFY(parseVehicleDataset(*sideModel.find(kFlightVehicleKeyword, kVehicle), v, diag));
    const double tRem = 5 * 9.60970e5;
    for (int e : {4, 5, 6})
      MAXQ_VERIFY_REL_NEAR(v.engines[e - 1].thrustNominal, tRem / 2 / 3, 1e-15);
    for (int e : {7, 8}) MAXQ_VERIFY_REL_NEAR(v.engines[e - 1].thrustNominal, tRem / 2 / 2, 1e-15);
    QCOMPARE(v.engines[8].thrustNominal, 1.0);
    // Recompute Ax: the axial force balance of the nominal vehicle gives the drag, the
    // engine-out vehicle keeps it: Ax = (sum_i T_i cos E_i cos Az_i - D) / m (mounting angles
    // read from the dataset here, not through the model's thrust directions).
    {
      VehicleData v0;
      QVERIFY(parseVehicleDataset(*sm.model.find(kFlightVehicleKeyword, kVehicle), v0, diag));
      const double deg = M_PI / 180.0;
      auto axialThrust = [&](const VehicleData& x) {
        double f = 0;
        for (const auto& e : x.engines)
          f += e.thrustNominal * std::cos(e.elevationDeg * deg) * std::cos(e.azimuthDeg * deg);
        return f;
      };
      QCOMPARE(v0.flight.Ax, 43.6);
      QCOMPARE(v0.engines[3].elevationDeg, 21.5);  // the boosters are canted
      const double drag = axialThrust(v0) - v0.mass.mass * v0.flight.Ax;
      MAXQ_VERIFY_REL_NEAR(v.flight.Ax, (axialThrust(v) - drag) / v.mass.mass, 1e-13);
      // ... and the normal force balance likewise (thrust component -T sin E along z).
      auto normalThrust = [&](const VehicleData& x) {
        double f = 0;
        for (const auto& e : x.engines) f -= e.thrustNominal * std::sin(e.elevationDeg * deg);
        return f;
      };
      const double aeroZ = v0.mass.mass * v0.flight.Az - normalThrust(v0);
      MAXQ_VERIFY_REL_NEAR(v.flight.Az, (normalThrust(v) + aeroZ) / v.mass.mass, 1e-13);
      MAXQ_VERIFY_NEAR(v.flight.Az, -8.2, 0.1);  // the Flixan example's engine-out Az
      MAXQ_VERIFY_NEAR(v.flight.Ay, 0.0, 1e-12);
      qInfo("rule Side, engine 9 out: Az = %.6f ft/s^2 (nominal -10.8)", v.flight.Az);
      // (the canted thrust lines make the loss smaller than the uncanted (sum T - sum T0) / m)
      const double lostAlongX = 6 * 9.60970e5 + 3 * 471000. - (3 * 471000. + tRem + 1.0);
      QVERIFY(v.flight.Ax > 43.6 - lostAlongX / 133650. + 0.3);
      qInfo("rule Side, engine 9 out: Ax = %.6f ft/s^2 (nominal 43.6)", v.flight.Ax);
    }
    // The row exported as a standalone input file builds the same loops through its own batch.
    std::string out, err;
    QCOMPARE(runVerb({"sweep", dir + "/Sweeps.Inp", "--dataset", "Engine 9 as Eng-Out-RLB",
                      "--export-row", "0", "--out", dir + "/export"},
                     &out, &err),
             0);
    {
      BatchOptions bo;
      bo.overwrite = true;
      BatchResult br = runBatch(dir + "/export/row_0.Inp", bo);
      QVERIFY2(br.ok, br.diagnostics.toString().c_str());
      QdrFile rq = QdrFile::load(dir + "/export/row_0.Qdr", diag);
      const LoopAnalysisResult exported = analyzeLoops(rq, sm.analysis);
      for (size_t a = 0; a < ref.axes.size(); ++a)
        MAXQ_VERIFY_NO_MISMATCH(sameMargins(exported.axes[a].margins, ref.axes[a].margins, 1e-9));
      const std::string text = test::readFile(dir + "/export/row_0.Inp");
      QVERIFY(text.find("! Row 0 of the sweep 'Engine 9 as Eng-Out-RLB'") == 0);
      QVERIFY2(
          text.find("Failed Engines (none = 0)                       : 9\n") != std::string::npos,
          text.c_str());
    }
    // Trim: the row's trim is Eng-Out-RLB.Inp's TRIM dataset (runTrimDataset, as maxq-cli trim).
    {
      TrimRun eoTrim;
      QVERIFY2(
          runTrimDataset(*eo.find(kTrimKeyword, "Trim at Max-Q, Engine-9 Out"), eo, eoTrim, diag),
          diag.toString().c_str());
      const TrimResult& t = eoTrim.point;
      QVERIFY(row.trim.computed);
      QCOMPARE(row.trim.feasible, t.feasible);
      QCOMPARE(row.trim.values.size(), t.effectors.size());
      QCOMPARE(sm.meta.trimEffectors.size(), t.effectors.size());
      double maxFraction = 0;
      for (size_t e = 0; e < t.effectors.size(); ++e) {
        QCOMPARE(sm.meta.trimEffectors[e], t.effectors[e].name);
        MAXQ_VERIFY_NEAR(row.trim.values[e], t.effectors[e].displayValue(), 1e-9,
                         t.effectors[e].name.c_str());
        maxFraction = std::max(maxFraction, std::abs(t.effectors[e].fraction));
      }
      MAXQ_VERIFY_NEAR(row.trim.maxFraction, maxFraction, 1e-9);
      QVERIFY(maxFraction > 0.01);  // (the trim is not trivially zero)
      for (int k = 0; k < 3; ++k) {
        MAXQ_VERIFY_NEAR(row.trim.residualMoment[static_cast<size_t>(k)], t.residualMoment(k),
                         1e-9);
        MAXQ_VERIFY_REL_NEAR(row.trim.authorityRatio[static_cast<size_t>(k)],
                             t.authority[static_cast<size_t>(k)].ratio, 1e-9);
      }
      QCOMPARE(row.trim.binding, t.binding);
      qInfo("engine 9 out trim: feasible %d, %.4f of a limit (%s), authority %.4f %.4f %.4f",
            row.trim.feasible, row.trim.maxFraction, row.trim.maxFractionEffector.c_str(),
            row.trim.authorityRatio[0], row.trim.authorityRatio[1], row.trim.authorityRatio[2]);
    }
    // Simulation: the peaks of the example's own engine-9 run (sim_engine_out.csv written by the
    // batch of Eng-Out-RLB.Inp; its limit episodes from the same dataset run again).
    {
      QVERIFY(row.sim.computed);
      const test::Csv csv = test::readCsv(dir + "/sim_engine_out.csv");
      QVERIFY2(csv.error.empty(), csv.error.c_str());
      const double deg = 180.0 / M_PI;
      const double cmd[3] = {-0.03490658504, 0.03490658504,
                             0.03490658504};  // the dataset's steps at t = 0
      const char* att[3] = {"phi", "theta", "psi"};
      QCOMPARE(sm.meta.attitudeNames, (std::vector<std::string>{"phi", "theta", "psi"}));
      const int tc = 0;
      for (int a = 0; a < 3; ++a) {
        const int c = csv.col(att[a]);
        QVERIFY(c > 0);
        double peak = 0, after = 0;
        for (const auto& r : csv.rows) {
          const double e = std::abs(r[static_cast<size_t>(c)] - cmd[a]) * deg;
          peak = std::max(peak, e);
          if (r[tc] >= 8.0) after = std::max(after, e);
        }
        MAXQ_VERIFY_NEAR(row.sim.peakAttitudeErrorDeg[static_cast<size_t>(a)], peak, 1e-9, att[a]);
        MAXQ_VERIFY_NEAR(row.sim.peakAttitudeErrorAfterFailureDeg[static_cast<size_t>(a)], after,
                         1e-9, att[a]);
      }
      double pg = 0, yg = 0, th = 0;
      for (size_t c = 1; c < csv.header.size(); ++c) {
        const std::string& h = csv.header[c];
        double peak = 0;
        for (const auto& r : csv.rows) peak = std::max(peak, std::abs(r[c]));
        if (h.rfind("dp_", 0) == 0) pg = std::max(pg, peak * deg);
        if (h.rfind("dy_", 0) == 0) yg = std::max(yg, peak * deg);
        if (h.rfind("thr_", 0) == 0) th = std::max(th, peak);
      }
      MAXQ_VERIFY_NEAR(row.sim.peakPitchGimbalDeg, pg, 1e-9);
      MAXQ_VERIFY_NEAR(row.sim.peakYawGimbalDeg, yg, 1e-9);
      MAXQ_VERIFY_NEAR(row.sim.peakThrottle, th, 1e-9);
      QVERIFY(pg > 0.05 && th > 1e-4);
      SimResult eoSim;
      QVERIFY2(
          runSimulation(
              *eo.find(
                  kSimulationKeyword,
                  "Engine 9 Failure at 8 sec, 30 ft/s Wind Shear, Attitude Command (-2, 2, 2) deg"),
              eoQdr, dir, dir + "/sim_check.csv", diag, nullptr, &eoSim),
          diag.toString().c_str());
      double total = 0, longest = 0;
      for (const auto& e : eoSim.limitEvents)
        total += e.duration(), longest = std::max(longest, e.duration());
      QCOMPARE(row.sim.limitEpisodes, static_cast<int>(eoSim.limitEvents.size()));
      MAXQ_VERIFY_NEAR(row.sim.limitDuration, total, 1e-9);
      MAXQ_VERIFY_NEAR(row.sim.longestEpisode, longest, 1e-9);
      qInfo(
          "engine 9 out at 8 s: peak errors after the failure %.4f %.4f %.4f deg, gimbal %.4f / %.4f deg, throttle %.4f, "
          "%d limit episodes (%.3f s)",
          row.sim.peakAttitudeErrorAfterFailureDeg[0], row.sim.peakAttitudeErrorAfterFailureDeg[1],
          row.sim.peakAttitudeErrorAfterFailureDeg[2], row.sim.peakPitchGimbalDeg,
          row.sim.peakYawGimbalDeg, row.sim.peakThrottle, row.sim.limitEpisodes,
          row.sim.limitDuration);
    }
    // The case-file line of the row reads back to the same line (trim and simulation included).
    {
      const std::string caseDir = test::freshTempDir("sweep_engine9_case");
      SweepTable t1;
      t1.meta = sm.meta;
      t1.rows = {row};
      QVERIFY(writeFileAtomically(caseDir + "/cases.tsv", caseFileText(t1), diag));
      SweepTable back;
      QVERIFY2(readCaseFile(caseDir + "/cases.tsv", back, diag), diag.toString().c_str());
      QCOMPARE(back.rows.size(), size_t(1));
      QCOMPARE(caseFileText(back), caseFileText(t1));
      QCOMPARE(sweepJson(back), sweepJson(t1));
      const std::string json = sweepJson(t1);
      for (const char* key :
           {"\"trim\": {", "\"max_fraction_of_limit\"", "\"authority_ratio\"",
            "\"residual_moment_ftlb\"", "\"binding\"", "\"min_authority_ratio\"", "\"worst_trim\"",
            "\"simulation\": {", "\"peak_attitude_error_after_failure_deg\"", "\"limit_episodes\"",
            "\"worst_simulation\""})
        QVERIFY2(json.find(key) != std::string::npos, key);
      const std::string csvText = sweepCsv(t1);
      for (const char* key : {",trim_feasible,", ",authority_min,", ",trim_dp_9,",
                              ",sim_peak_theta_err_after_failure_deg,", ",sim_limit_episodes,"})
        QVERIFY2(csvText.find(key) != std::string::npos, key);
    }
    // The documented comparison: within 0.05 dB and 0.5 deg of the hand-written file.
    for (size_t a = 0; a < ref.axes.size(); ++a)
      qInfo("%s: rule Side %.4f dB / %.4f deg, as Eng-Out-RLB.Inp %.4f dB / %.4f deg",
            ref.axes[a].name.c_str(), srow.axes[a].gmDb, srow.axes[a].pmDeg, row.axes[a].gmDb,
            row.axes[a].pmDeg);
    qInfo("max Re(pole): rule Side %.6f, as Eng-Out-RLB.Inp %.6f", srow.maxRealPole,
          row.maxRealPole);
    for (size_t a = 0; a < ref.axes.size(); ++a) {
      MAXQ_VERIFY_NEAR(srow.axes[a].gmDb, row.axes[a].gmDb, 0.05);
      MAXQ_VERIFY_NEAR(srow.axes[a].pmDeg, row.axes[a].pmDeg, 0.5);
    }
  }

  // The example is mirror-symmetric about its x-z plane (engines 2/3, 4/8, 5/9, 6/7, tanks and
  // sensors in pairs or on y = 0, Ixy = Iyz = 0, CG on y = 0): mirror failures give the same margins.
  void mirrorImageEnginesGiveIdenticalMargins() {
    const std::string dir =
        makeProject("sweep_mirror", header("ENGINE FAILURE SWEEP", "All") +
                                        "Engines : 1-9\nRebalance : Side\nRecompute Ax : Yes\n"
                                        "Trim Analysis : Trim at Max-Q, 9 Engines\n" +
                                        kEnd);
    Diagnostics diag;
    SweepModel sm;
    QVERIFY2(prepare(dir, "All", sm, diag), diag.toString().c_str());
    SweepRunOptions opt;
    opt.threads = 2;
    const auto rows = runSweep(sm, opt);
    QCOMPARE(rows.size(), size_t(9));
    for (auto [a, b] : {std::pair{2, 3}, {4, 8}, {5, 9}, {6, 7}}) {
      const SweepRow& ra = rows[static_cast<size_t>(a - 1)];
      const SweepRow& rb = rows[static_cast<size_t>(b - 1)];
      QVERIFY(!ra.error && !rb.error);
      for (size_t k = 0; k < ra.axes.size(); ++k) {
        MAXQ_VERIFY_NEAR(ra.axes[k].gmDb, rb.axes[k].gmDb, 1e-9);
        MAXQ_VERIFY_NEAR(ra.axes[k].lowerGmDb, rb.axes[k].lowerGmDb, 1e-9);
        MAXQ_VERIFY_NEAR(ra.axes[k].upperGmDb, rb.axes[k].upperGmDb, 1e-9);
        MAXQ_VERIFY_NEAR(ra.axes[k].pmDeg, rb.axes[k].pmDeg, 1e-9);
      }
      MAXQ_VERIFY_NEAR(ra.maxRealPole, rb.maxRealPole, 1e-9);
      // Mirror trims: pitch gimbals and throttles of mirror engines swap, yaw gimbals swap and
      // change sign; the residual roll and yaw moments change sign; the authority ratios agree.
      QVERIFY(ra.trim.computed && rb.trim.computed);
      QCOMPARE(ra.trim.feasible, rb.trim.feasible);
      MAXQ_VERIFY_NEAR(ra.trim.maxFraction, rb.trim.maxFraction, 1e-9);
      const auto& names = sm.meta.trimEffectors;
      auto valueOf = [&](const SweepRow& r, const std::string& n) {
        const auto it = std::find(names.begin(), names.end(), n);
        if (it == names.end()) return std::nan("");
        return r.trim.values[static_cast<size_t>(it - names.begin())];
      };
      const int mirror[10] = {0, 1, 3, 2, 8, 9, 7, 6, 4, 5};
      int compared = 0;
      for (const auto& n : names) {
        const auto us = n.find('_');
        const std::string kind = n.substr(0, us);
        const int e = std::stoi(n.substr(us + 1));
        const std::string mn = kind + "_" + std::to_string(mirror[e]);
        const double sign = kind == "dy" ? -1.0 : 1.0;
        MAXQ_VERIFY_NEAR(valueOf(ra, n), sign * valueOf(rb, mn), 1e-9, (n + " vs " + mn).c_str());
        ++compared;
      }
      QCOMPARE(compared, 24);
      MAXQ_VERIFY_NEAR(ra.trim.residualMoment[0], -rb.trim.residualMoment[0], 1e-6);
      MAXQ_VERIFY_NEAR(ra.trim.residualMoment[1], rb.trim.residualMoment[1], 1e-6);
      MAXQ_VERIFY_NEAR(ra.trim.residualMoment[2], -rb.trim.residualMoment[2], 1e-6);
      for (int k = 0; k < 3; ++k)
        MAXQ_VERIFY_REL_NEAR(ra.trim.authorityRatio[static_cast<size_t>(k)],
                             rb.trim.authorityRatio[static_cast<size_t>(k)], 1e-9);
    }
    // ... a booster failure needs yaw trim on the mirror side (the check is not trivially 0 = 0).
    QVERIFY(std::abs(rows[3].trim.values[static_cast<size_t>(
                std::find(sm.meta.trimEffectors.begin(), sm.meta.trimEffectors.end(), "dy_4") -
                sm.meta.trimEffectors.begin())]) > 1e-6 ||
            rows[3].trim.maxFraction > 1e-3);
    // ... and a non-mirror pair differs (the check can fail).
    QVERIFY(std::abs(rows[0].axes[2].pmDeg - rows[3].axes[2].pmDeg) > 1e-3);
    // The dataset also runs as a batch step (processor table): it logs the table, worst first.
    std::ostringstream log;
    BatchOptions bo;
    bo.datasets = {"All"};
    bo.log = &log;
    BatchResult br = runBatch(dir + "/Sweeps.Inp", bo);
    QVERIFY2(br.ok, br.diagnostics.toString().c_str());
    QVERIFY2(log.str().find("Engine Failure Sweep: All (9 rows, worst first)") != std::string::npos,
             log.str().c_str());
    QVERIFY2(log.str().find("| 6 | 7 | ") != std::string::npos,
             log.str().c_str());  // engine 7 out is the worst
  }

  // Rule Moments: after the failure of inner booster 6 the running throttling engines restore
  // the nominal pitch and yaw thrust moments about the CG and, with Keep Total Thrust, the
  // nominal axial thrust, within T_max; after outer booster 4 the yaw balance is out of reach
  // within T_max, after SSME 1 (not throttling) pitch and axial thrust conflict: both noted. Recomputed here from the dataset's mounting
  // angles and gimbal points, not through the model's thrust directions.
  void momentsRuleRestoresThrustMoments() {
    const std::string dir =
        makeProject("sweep_moments",
                    header("ENGINE FAILURE SWEEP", "Moments", "Coarse Stability Analysis") +
                        "Engines : 1 4 6\nRebalance : Moments\nKeep Total Thrust : Yes\n"
                        "Recompute Ax : Yes\n" +
                        kEnd,
                    true);
    Diagnostics diag;
    SweepModel sm;
    QVERIFY2(prepare(dir, "Moments", sm, diag), diag.toString().c_str());
    VehicleData v0;
    QVERIFY(parseVehicleDataset(*sm.model.find(kFlightVehicleKeyword, kVehicle), v0, diag));
    const double deg = M_PI / 180.0;
    // [axial thrust, pitch moment, yaw moment] of a vehicle's thrusts, and the sum of magnitudes
    auto effects = [&](const VehicleData& x, Eigen::Vector3d& scale) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      scale.setZero();
      for (const auto& e : x.engines) {
        const double E = e.elevationDeg * deg, A = e.azimuthDeg * deg;
        const Eigen::Vector3d d(std::cos(E) * std::cos(A), std::cos(E) * std::sin(A), -std::sin(E));
        const Eigen::Vector3d r = e.gimbal - x.mass.cg;
        const Eigen::Vector3d f(d.x(), r.z() * d.x() - r.x() * d.z(),
                                r.x() * d.y() - r.y() * d.x());
        sum += e.thrustNominal * f;
        scale += e.thrustNominal * f.cwiseAbs();
      }
      return sum;
    };
    Eigen::Vector3d scale0;
    const Eigen::Vector3d nominal = effects(v0, scale0);
    const int engines[3] = {1, 4, 6};
    for (long r = 0; r < 3; ++r) {
      MAXQ_SCOPED_TRACE("engine " << engines[r] << " out");
      LoopAnalysisResult lr;
      InpFile caseModel;
      const SweepRow row = runSweepRow(sm, r, false, &lr, &caseModel);
      QVERIFY2(!row.error, row.note.c_str());
      QCOMPARE(row.failedEngine, engines[r]);
      VehicleData v;
      QVERIFY(parseVehicleDataset(*caseModel.find(kFlightVehicleKeyword, kVehicle), v, diag));
      Eigen::Vector3d scale;
      const Eigen::Vector3d after = effects(v, scale);
      qInfo(
          "engine %d out: axial %.6e -> %.6e lb, pitch %.6e -> %.6e, yaw %.6e -> %.6e lb-ft; note '%s'",
          engines[r], nominal(0), after(0), nominal(1), after(1), nominal(2), after(2),
          row.note.c_str());
      if (engines[r] == 1) {
        // The boosters' thrust lines pass within 0.02 ft of the CG in pitch (canted 21.5 deg), so
        // their axial and pitch effects are parallel: after an SSME failure the two cannot both
        // be restored (least-squares compromise, noted); the yaw moment is.
        MAXQ_VERIFY_NEAR(after(2), nominal(2), 1e-9 * scale0(2));
        QVERIFY2(row.note.find("rebalance Moments: axial thrust not restored") != std::string::npos,
                 row.note.c_str());
        QVERIFY2(row.note.find("rebalance Moments: pitch moment not restored") != std::string::npos,
                 row.note.c_str());
      } else if (engines[r] == 4) {
        // The outer left booster: the yaw moment cannot be balanced within T_max (engines 5
        // and 6, the left side's only levers, at 1.4e6 lb cannot match the right side's
        // 2.97e6 lb at 8-24 ft), so the row says so and the bounds hold.
        QVERIFY2(row.note.find("rebalance Moments: yaw moment not restored") != std::string::npos,
                 row.note.c_str());
        QVERIFY2(row.note.find("engine 5 at T_max") != std::string::npos, row.note.c_str());
      } else {
        for (int k = 0; k < 3; ++k) MAXQ_VERIFY_NEAR(after(k), nominal(k), 1e-9 * scale0(k), k);
        QVERIFY2(row.note.find("not restored") == std::string::npos, row.note.c_str());
      }
      QCOMPARE(v.engines[static_cast<size_t>(engines[r] - 1)].thrustNominal, 1.0);
      int changed = 0;
      for (size_t i = 0; i < v.engines.size(); ++i) {
        if (static_cast<int>(i) == engines[r] - 1) continue;
        if (!v0.engines[i].throttling)
          MAXQ_VERIFY_EQ(v.engines[i].thrustNominal, v0.engines[i].thrustNominal, i + 1);
        MAXQ_VERIFY_LE(v.engines[i].thrustNominal, v.engines[i].thrustMax, i + 1);
        MAXQ_VERIFY_GE(v.engines[i].thrustNominal, 0.0, i + 1);
        if (v.engines[i].thrustNominal != v0.engines[i].thrustNominal) ++changed;
      }
      MAXQ_VERIFY_GE(changed, 3);  // the rule did act
      QVERIFY2(row.stable, row.note.c_str());
    }
  }

  // Zero-width dispersions: N cases equal to each other and to the nominal analysis.
  void zeroWidthDispersionsGiveTheNominal() {
    const std::string sweeps =
        header("DISPERSION ANALYSIS", "Zero width") +
        "Number of Cases : 4\nSeed : 7\n"
        "Parameter : " +
        std::string(kVehicle) +
        " | Normal Force [1] | Scale Uniform 1 1\n"
        "Parameter : " +
        kVehicle +
        " | CG Location [1] | Offset Normal 0 0 3\n"
        "Parameter : " +
        kVehicle +
        " | Nominal Thrust #4 [1] | Value List 9.60970E+05\n"
        "Parameter : Ascent Pitch FCS, High Q_bar | TF 3 {MRO} -> Output 1 | Offset Uniform 0 0\n" +
        kEnd;
    const std::string dir = makeProject("sweep_zero", sweeps);
    Diagnostics diag;
    SweepModel sm;
    QVERIFY2(prepare(dir, "Zero width", sm, diag), diag.toString().c_str());
    LoopAnalysisSpec nominalSpec = sm.analysis;
    const LoopAnalysisResult nominal = analyzeLoops(sm.base, nominalSpec);
    SweepRunOptions opt;
    opt.threads = 2;
    const auto rows = runSweep(sm, opt);
    QCOMPARE(rows.size(), size_t(4));
    for (const auto& r : rows) {
      QVERIFY(!r.error);
      QCOMPARE(r.parameters[0], -0.045);
      QCOMPARE(r.parameters[1], -105.0);
      QCOMPARE(r.parameters[2], 9.60970e5);
      QCOMPARE(r.parameters[3], -1.8);  // the example's pitch FCS output gain
      for (size_t a = 0; a < r.axes.size(); ++a) {
        // identical cases (bit for bit) ...
        QCOMPARE(r.axes[a].gmDb, rows[0].axes[a].gmDb);
        QCOMPARE(r.axes[a].pmDeg, rows[0].axes[a].pmDeg);
        // ... equal to the nominal analysis of the model as built by its batch
        double gm = INFINITY, pm = INFINITY;
        for (const auto& g : nominal.axes[a].margins.gainMargins) gm = std::min(gm, std::abs(g.db));
        for (const auto& p : nominal.axes[a].margins.phaseMargins) pm = std::min(pm, p.deg);
        MAXQ_VERIFY_NEAR(r.axes[a].gmDb, gm, 1e-12);
        MAXQ_VERIFY_NEAR(r.axes[a].pmDeg, pm, 1e-12);
      }
      MAXQ_VERIFY_NEAR(r.maxRealPole, nominal.closedLoopMaxRealPole, 1e-12);
    }
  }

  // Scaling the pitch FCS output gain by (1 + eps) scales the pitch loop (opened at that output,
  // the other loops closed) by (1 + eps): every pitch gain margin moves by -20 log10(1 + eps) dB
  // at unchanged phase-crossing frequencies.
  void scaledFcsGainShiftsGainMargins_data() {
    QTest::addColumn<double>("eps");
    QTest::newRow("+10%") << 0.1;
    QTest::newRow("-20%") << -0.2;
    QTest::newRow("+50%") << 0.5;
  }
  void scaledFcsGainShiftsGainMargins() {
    QFETCH(double, eps);
    std::ostringstream scale;
    scale.precision(17);
    scale << 1.0 + eps;
    const std::string sweeps =
        header("DISPERSION ANALYSIS", "Gain") + "Number of Cases : 1\nSeed : 1\n" +
        "Parameter : Ascent Pitch FCS, High Q_bar | TF 3 {MRO} -> Output 1 | Scale List " +
        scale.str() + "\n" + kEnd;
    const std::string dir = makeProject("sweep_gain", sweeps);
    Diagnostics diag;
    SweepModel sm;
    QVERIFY2(prepare(dir, "Gain", sm, diag), diag.toString().c_str());
    const LoopAnalysisResult nominal = analyzeLoops(sm.base, sm.analysis);
    LoopAnalysisResult scaled;
    const SweepRow row = runSweepRow(sm, 0, false, &scaled);
    QVERIFY(!row.error);
    MAXQ_VERIFY_REL_NEAR(row.parameters[0], -1.8 * (1.0 + eps), 1e-15);
    QVERIFY(!nominal.axes[1].margins.gainMargins.empty());
    MAXQ_VERIFY_NO_MISMATCH(sameMargins(scaled.axes[1].margins, nominal.axes[1].margins, 1e-9,
                                        -20.0 * std::log10(1.0 + eps)));
  }

  // Same seed, same cases: 1 thread vs 2 threads, and 1 run vs 4 shards merged, bit for bit.
  void reproducibleOverThreadsAndShards() {
    const std::string sweeps =
        header("DISPERSION ANALYSIS", "Repro", "Coarse Stability Analysis") +
        "Configurations : 0 9\nRebalance : Side\nRecompute Ax : Yes\nNumber of Cases : 5\nSeed : 42\n"
        "Parameter : " +
        std::string(kVehicle) +
        " | Normal Force [1] | Scale Uniform 0.8 1.2\n"
        "Parameter : " +
        kVehicle +
        " | Moments and Products of Inertia [2] | Scale Normal 1 0.05 3\n"
        "Parameter : Combined Actuator TVC and Throttle Control Actuators | Gimbal Actuators [2] | Value List 3.2 3.5 3.8\n" +
        kEnd;
    const std::string dir = makeProject("sweep_repro", sweeps, true);
    Diagnostics diag;
    SweepModel sm;
    QVERIFY2(prepare(dir, "Repro", sm, diag), diag.toString().c_str());
    SweepTable one, two;
    one.meta = two.meta = sm.meta;
    SweepRunOptions o1;
    o1.threads = 1;
    one.rows = runSweep(sm, o1);
    SweepRunOptions o2;
    o2.threads = 2;
    two.rows = runSweep(sm, o2);
    QCOMPARE(one.rows.size(), size_t(10));
    QCOMPARE(sweepText(two), sweepText(one));
    // Cases differ from each other (the draws do something) and configurations 0 / 9 share the draws.
    QVERIFY(one.rows[0].parameters != one.rows[2].parameters);
    QCOMPARE(one.rows[0].parameters, one.rows[1].parameters);

    SweepTable full;
    SweepDirResult res;
    QVERIFY2(runSweepToDir(sm, dir + "/full", o2, full, res, diag), diag.toString().c_str());
    std::vector<SweepTable> parts;
    std::vector<std::string> names;
    for (int k = 1; k <= 4; ++k) {
      SweepRunOptions o;
      o.threads = 1 + (k % 2);
      o.shardIndex = k;
      o.shardCount = 4;
      SweepTable part;
      const std::string d = dir + "/shard" + std::to_string(k);
      QVERIFY2(runSweepToDir(sm, d, o, part, res, diag), diag.toString().c_str());
      QCOMPARE(static_cast<long>(part.rows.size()), static_cast<long>(shardRows(10, k, 4).size()));
      SweepTable back;
      QVERIFY(readCaseFile(d + "/cases.tsv", back, diag));
      parts.push_back(back);
      names.push_back(d);
    }
    SweepTable merged;
    QVERIFY2(mergeTables(parts, names, merged, diag), diag.toString().c_str());
    QCOMPARE(sweepJson(merged), sweepJson(full));
    QCOMPARE(sweepJson(full), test::readFile(dir + "/full/sweep.json"));
    // Through the CLI: merge writes the same report files.
    std::vector<std::string> args = {"merge"};
    for (const auto& n : names) args.push_back(n);
    args.push_back("--out");
    args.push_back(dir + "/merged");
    std::string out, err;
    QCOMPARE(runVerb(args, &out, &err), 0);
    QCOMPARE(test::readFile(dir + "/merged/sweep.json"), test::readFile(dir + "/full/sweep.json"));
    QCOMPARE(test::readFile(dir + "/merged/sweep.csv"), test::readFile(dir + "/full/sweep.csv"));
    // Statistics are those of the rows.
    const auto stats = sweepStatistics(full);
    QCOMPARE(stats.size(), size_t(6));
    std::vector<double> pitchGm;
    for (const auto& r : full.rows)
      if (r.failedEngine == 0) pitchGm.push_back(r.axes[1].gmDb);
    QCOMPARE(stats[1].gmMin, *std::min_element(pitchGm.begin(), pitchGm.end()));
    QCOMPARE(stats[1].count, 5L);
  }

  // kill -9 in the middle of a run, a cut last line, then the same command again: every row once.
  void killAndResumeGivesTheCompleteReport() {
    const std::string sweeps = header("DISPERSION ANALYSIS", "Kill", "Coarse Stability Analysis") +
                               "Number of Cases : 40\nSeed : 9\n"
                               "Parameter : " +
                               std::string(kVehicle) +
                               " | Pitch Moment [1] | Scale Uniform 0.8 1.2\n" + kEnd;
    const std::string dir = makeProject("sweep_kill", sweeps, true);
    const QStringList args = {
        "sweep", QString::fromStdString(dir + "/Sweeps.Inp"), "--dataset", "Kill",
        "--out", QString::fromStdString(dir + "/run"),        "--threads", "1"};
    QProcess p;
    p.start(MAXQ_CLI_PATH, args);
    QVERIFY(p.waitForStarted());
    const std::string cases = dir + "/run/cases.tsv";
    auto rowsOnDisk = [&]() {
      std::ifstream in(cases);
      int n = 0;
      for (std::string l; std::getline(in, l);) n += !l.empty() && l[0] == 'R';
      return n;
    };
    QElapsedTimer t;
    t.start();
    while (rowsOnDisk() < 3 && p.state() != QProcess::NotRunning && t.elapsed() < 120000)
      QTest::qWait(5);
    QVERIFY2(p.state() != QProcess::NotRunning, "the run ended before it could be killed");
    p.kill();  // SIGKILL
    QVERIFY(p.waitForFinished());
    QCOMPARE(p.exitStatus(), QProcess::CrashExit);
    const int atKill = rowsOnDisk();
    QVERIFY2(atKill >= 3 && atKill < 40, std::to_string(atKill).c_str());
    {  // a write cut by the kill
      std::ofstream app(cases, std::ios::app);
      app << "R\t39\t39\t0\t1\t0\t-0.02";
    }
    std::string out, err;
    std::vector<std::string> cmd;
    for (const auto& a : args) cmd.push_back(a.toStdString());
    QCOMPARE(runVerb(cmd, &out, &err), 0);
    QVERIFY2(out.find("resumed, " + std::to_string(atKill) + " row(s)") != std::string::npos,
             out.c_str());
    QVERIFY2(out.find("dropped 1 cut line") != std::string::npos, out.c_str());
    Diagnostics diag;
    SweepTable t2;
    int dropped = -1;
    QVERIFY(readCaseFile(cases, t2, diag, &dropped));
    QCOMPARE(dropped, 0);
    QCOMPARE(t2.rows.size(), size_t(40));
    QCOMPARE(rowsOnDisk(), 40);  // no duplicate line
    for (size_t i = 0; i < t2.rows.size(); ++i) QCOMPARE(t2.rows[i].index, static_cast<long>(i));
    // The same report as an uninterrupted run.
    cmd[5] = dir + "/clean";
    QCOMPARE(runVerb(cmd, &out, &err), 0);
    QCOMPARE(test::readFile(dir + "/run/sweep.json"), test::readFile(dir + "/clean/sweep.json"));
  }

  // Bad input: a file:line error or a CLI usage error, never a crash.
  void badInputIsReportedAtItsLine_data() {
    QTest::addColumn<QString>("line");
    QTest::addColumn<QString>("expected");
    QTest::newRow("unknown field")
        << QString("Parameter : %1 | Normal Farce [1] | Scale Uniform 0.9 1.1").arg(kVehicle)
        << "Sweeps.Inp:10: error: field 'Normal Farce [1]'";
    QTest::newRow("valid names listed")
        << QString("Parameter : %1 | Normal Farce [1] | Scale Uniform 0.9 1.1").arg(kVehicle)
        << "valid names: Vehicle Mass (slug), Gravity Acceleration g (ft/sec^2) [1,2]";
    QTest::newRow("unknown dataset")
        << "Parameter : No Such Vehicle | Normal Force [1] | Scale Uniform 0.9 1.1"
        << "Sweeps.Inp:10: error: no vehicle, actuator";
    QTest::newRow("negative width")
        << QString("Parameter : %1 | Normal Force [1] | Scale Uniform 1.1 0.9").arg(kVehicle)
        << "Sweeps.Inp:10: error: Uniform 1.1 0.9 has a negative width";
    QTest::newRow("negative sigma")
        << QString("Parameter : %1 | Normal Force [1] | Scale Normal 1 -0.1 3").arg(kVehicle)
        << "Sweeps.Inp:10: error: Normal sigma = -0.1 is a negative width";
    QTest::newRow("repeated label")
        << QString("Parameter : %1 | Nominal Thrust [1] | Scale Uniform 0.9 1.1").arg(kVehicle)
        << "the label occurs 9 times; add #1 .. #9";
    QTest::newRow("zero cases")
        << "Number of Cases : 0"
        << "Sweeps.Inp:10: error: the number of cases must be an integer between 1 and 1e7";
    QTest::newRow("unknown trim")
        << "Trim Analysis : No Such Trim"
        << "Sweeps.Inp:10: error: no TRIM / STATIC PERFORMANCE ANALYSIS dataset titled 'No Such Trim'";
    QTest::newRow("unknown simulation")
        << "Simulation : No Such Run"
        << "Sweeps.Inp:10: error: no SIMULATION dataset titled 'No Such Run'";
    QTest::newRow("simulation system not rebuilt")
        << "Simulation : Nominal 40 sec, 30 ft/s Wind Shear, Attitude Command (-2, 2, 2) deg"
        << "Sweeps.Inp:10: error: the simulation's system 'Closed-Loop Simulation Model' is not rebuilt per row";
    QTest::newRow("unknown rebalance rule") << "Rebalance : Moment"
                                            << "Sweeps.Inp:10: error: ";
    QTest::newRow("negative failure time")
        << "Failure Time (sec) : -1"
        << "Sweeps.Inp:10: error: the failure time must be >= 0 s";
  }
  void badInputIsReportedAtItsLine() {
    QFETCH(QString, line);
    QFETCH(QString, expected);
    // Line 10 of Sweeps.Inp is the line under test.
    const std::string sweeps =
        header("DISPERSION ANALYSIS", "Bad") + "Seed : 1\nNumber of Cases : 3\n" +
        line.toStdString() + "\n" +
        (!line.startsWith("Parameter") ? "Parameter : " + std::string(kVehicle) +
                                             " | Normal Force [1] | Scale Uniform 0.9 1.1\n"
                                       : "") +
        kEnd;
    const std::string dir = makeProject("sweep_bad", sweeps);
    std::string out, err;
    const int rc = runVerb(
        {"sweep", dir + "/Sweeps.Inp", "--dataset", "Bad", "--out", dir + "/out"}, &out, &err);
    QCOMPARE(rc, 1);
    QVERIFY2(err.find(expected.toStdString()) != std::string::npos, err.c_str());
    QVERIFY(!fs::exists(dir + "/out/sweep.json"));
  }

  void badCommandLinesAndCampaigns() {
    const std::string sweeps =
        header("DISPERSION ANALYSIS", "A", "Coarse Stability Analysis") +
        "Number of Cases : 2\nSeed : 1\n" + "Parameter : " + std::string(kVehicle) +
        " | Pitch Moment [1] | Scale Uniform 0.8 1.2\n" + kEnd +
        header("DISPERSION ANALYSIS", "B", "Coarse Stability Analysis") +
        "Number of Cases : 2\nSeed : 2\n" + "Parameter : " + std::string(kVehicle) +
        " | Pitch Moment [1] | Scale Uniform 0.8 1.2\n" + kEnd;
    const std::string dir = makeProject("sweep_badcli", sweeps, true);
    const std::string inp = dir + "/Sweeps.Inp";
    std::string out, err;
    for (const char* shard : {"0/4", "5/4", "2/0", "x/4", "3"}) {
      QCOMPARE(runVerb({"sweep", inp, "--dataset", "A", "--shard", shard, "--out", dir + "/a"},
                       &out, &err),
               2);
      QVERIFY2(err.find("--shard") != std::string::npos, err.c_str());
    }
    QCOMPARE(runVerb({"sweep", inp, "--dataset", "A", "--threads", "0"}, &out, &err), 2);
    QCOMPARE(runVerb({"sweep", inp, "--dataset", "Nope"}, &out, &err), 1);
    QVERIFY2(err.find("(it has: 'A', 'B')") != std::string::npos, err.c_str());
    QVERIFY2(runVerb({"sweep", inp, "--dataset", "A", "--out", dir + "/a"}, &out, &err) == 0,
             err.c_str());
    // Reports and (offscreen) plots of a dispersion.
    QVERIFY2(out.find("2 row(s) computed; 2 of 2 rows") != std::string::npos, out.c_str());
    {
      const std::string csv = test::readFile(dir + "/a/sweep.csv");
      QCOMPARE(std::count(csv.begin(), csv.end(), '\n'), 3L);  // header + 2 rows
      QVERIFY(csv.rfind("row,case,failed_engine,", 0) == 0);
    }
#ifdef MAXQ_HAVE_RENDER
    for (const char* png : {"margins.png", "histograms.png", "scatter_1.png", "nichols_roll.png",
                            "nichols_pitch.png", "nichols_yaw.png"}) {
      const std::string f = dir + "/a/" + png;
      QVERIFY2(fs::exists(f) && fs::file_size(f) > 10000, f.c_str());
      QCOMPARE(test::readFile(f).substr(1, 3), std::string("PNG"));
    }
#endif
    QCOMPARE(runVerb({"sweep", inp, "--dataset", "B", "--out", dir + "/b"}, &out, &err), 0);
    // B into A's folder: another campaign, refused, A's rows untouched.
    const std::string before = test::readFile(dir + "/a/cases.tsv");
    QCOMPARE(runVerb({"sweep", inp, "--dataset", "B", "--out", dir + "/a"}, &out, &err), 1);
    QVERIFY2(err.find("holds another campaign") != std::string::npos, err.c_str());
    QCOMPARE(test::readFile(dir + "/a/cases.tsv"), before);
    // Merging different campaigns.
    QCOMPARE(runVerb({"merge", dir + "/a", dir + "/b", "--out", dir + "/m"}, &out, &err), 1);
    QVERIFY2(err.find("belongs to another campaign") != std::string::npos, err.c_str());
    QVERIFY(!fs::exists(dir + "/m/sweep.json"));
    QCOMPARE(runVerb({"merge", "--out", dir + "/m"}, &out, &err), 2);
    QCOMPARE(runVerb({"merge", dir + "/nothing", "--out", dir + "/m"}, &out, &err), 1);
  }

  // Percentiles and rank correlation on known data.
  // Trim in the requirements and the worst measure: an infeasible trim fails a row (measure at
  // most 0, margin "trim"); an authority requirement adds ratio / requirement per axis.
  void trimEntersTheRequirements() {
    SweepMeta m;
    m.axisNames = {"Roll", "Pitch", "Yaw"};
    m.trim = true;
    SweepRow r;
    r.stable = true;
    r.axes.assign(3, SweepAxisResult{});
    for (auto& a : r.axes) a.gmDb = 12.0, a.pmDeg = 45.0;  // measures 2 and 1.5
    r.trim.computed = true;
    r.trim.feasible = true;
    r.trim.authorityRatio = {50.0, 0.6, 20.0};
    int axis = -1;
    std::string margin;
    QVERIFY(rowMeetsRequirements(m, r));
    QCOMPARE(rowWorstMeasure(m, r, &axis, &margin), 1.5);
    QCOMPARE(margin, std::string("PM"));
    m.authorityRequirement = 1.0;  // "Requirement : Authority >= 1"
    QVERIFY(!rowMeetsRequirements(m, r));
    QCOMPARE(rowWorstMeasure(m, r, &axis, &margin), 0.6);
    QCOMPARE(margin, std::string("authority"));
    QCOMPARE(axis, 1);
    r.trim.feasible = false;
    QVERIFY(!rowMeetsRequirements(m, r));
    QCOMPARE(rowWorstMeasure(m, r, &axis, &margin), 0.0);
    QCOMPARE(margin, std::string("trim"));
    r.stable = false;  // an unstable loop is still worse
    QCOMPARE(rowWorstMeasure(m, r, &axis, &margin), -INFINITY);
    // A sweep without trim ignores the (absent) trim.
    m.trim = false;
    r.stable = true;
    QVERIFY(rowMeetsRequirements(m, r));
  }

  void statisticsHelpers() {
    QCOMPARE(percentile({1, 2, 3, 4, 5}, 50), 3.0);
    QCOMPARE(percentile({1, 2, 3, 4, 5}, 0), 1.0);
    MAXQ_VERIFY_NEAR(percentile({1, 2, 3, 4, 5}, 5), 1.2, 1e-15);
    MAXQ_VERIFY_NEAR(percentile({10, 0}, 1), 0.1, 1e-15);
    QCOMPARE(rankCorrelation({1, 2, 3, 4}, {10, 20, 35, 100}), 1.0);
    QCOMPARE(rankCorrelation({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0);
    // ties: ranks (1, 2.5, 2.5, 4) against (1, 2, 3, 4): rho = 0.9486832980505138
    MAXQ_VERIFY_NEAR(rankCorrelation({1, 2, 2, 4}, {1, 2, 3, 4}), 0.9486832980505138, 1e-15);
    QVERIFY(std::isnan(rankCorrelation({1, 1, 1}, {1, 2, 3})));
  }
};

// QTEST_MAIN (a QApplication, offscreen): the in-process `maxq-cli sweep` runs render their plots.
QTEST_MAIN(TestSweep)
#include "test_sweep.moc"
