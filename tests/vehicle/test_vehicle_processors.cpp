// The vehicle, mixing-logic and actuator datasets: the complete examples of
// docs/file-formats/vehicle.md parse and run, and bad values are reported at their lines.

#include <algorithm>
#include <regex>
#include <sstream>

#include "example_vehicles.hpp"
#include "project/vehicle_processors.hpp"
#include "test_support.hpp"
#include "vehicle/slosh_sp106.hpp"
#include "vehicle/vehicle_model.hpp"

using namespace maxq;

namespace {

// All ```inp blocks of the format page, in order, as one input file.
std::string docExamples() {
  const std::string doc =
      maxq::test::readFile(maxq::test::sourceDir() + "/docs/file-formats/vehicle.md");
  std::string out;
  std::istringstream in(doc);
  std::string line;
  bool inBlock = false;
  while (std::getline(in, line)) {
    if (!inBlock && line.rfind("```inp", 0) == 0)
      inBlock = true;
    else if (inBlock && line.rfind("```", 0) == 0)
      inBlock = false;
    else if (inBlock)
      out += line + "\n";
  }
  return out;
}

struct DatasetRun {
  Diagnostics diag;
  InpFile inp;
  QdrFile qdr;
  bool ok = true;
};

void runAll(DatasetRun& r, const std::string& text, const std::string& name = "Multi-Eng-RLB.Inp") {
  r.inp = parseInpText(text, name, r.diag);
  RunContext ctx;
  ctx.inp = &r.inp;
  ctx.qdr = &r.qdr;
  ctx.qdrPath = "Multi-Eng-RLB.Qdr";
  ctx.diag = &r.diag;
  for (const auto& ds : r.inp.datasets) r.ok = runDataset(ds, ctx) && r.ok;
}

std::string vehicleText() {
  const std::string all = docExamples();
  return all.substr(0, all.find("MIXING LOGIC MATRIX"));
}

// Replace the values of the first data line whose label starts with `label` (after blanks).
// A missing label fails the current test (QTest::qFail).
std::string withValues(std::string text, const std::string& label, const std::string& values,
                       int occurrence = 1) {
  size_t pos = 0;
  for (int k = 0; k < occurrence && pos != std::string::npos; ++k) {
    const size_t a = text.find("\n" + label, pos + 1), b = text.find("\n  " + label, pos + 1);
    pos = std::min(a, b);
  }
  if (pos == std::string::npos) {  // fails the current test and leaves the text unchanged
    QTest::qFail(MAXQ_MSG("no data line labelled '" << label << "'"), __FILE__, __LINE__);
    return text;
  }
  const size_t colon = text.find(':', pos), eol = text.find('\n', pos + 1);
  return text.substr(0, colon + 1) + " " + values + text.substr(eol);
}

}  // namespace

class TestVehicleProcessors : public QObject {
  Q_OBJECT
 private slots:
  void docExamplesRun();
  void badValuesAllReportedAtTheirLines();
  void noThrustMissingLinesAndCounts();
  void mixingDatasetErrors();
  void actuatorDatasetErrors();
  void sp106TankLine();
};

void TestVehicleProcessors::docExamplesRun() {
  DatasetRun r;
  runAll(r, docExamples());
  QVERIFY2(r.ok, MAXQ_MSG(r.diag.toString()));
  QVERIFY2(!r.diag.hasErrors(), MAXQ_MSG(r.diag.toString()));
  const StateSpace* veh =
      r.qdr.findSystem("Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec");
  MAXQ_VERIFY_NE(veh, nullptr);
  // The parsed vehicle is the test vehicle of example_vehicles.hpp.
  StateSpace ref = buildVehicleModel(maxq::test::exampleVehicle());
  MAXQ_VERIFY_MATRIX_NEAR(veh->A, ref.A, 1e-12);
  MAXQ_VERIFY_MATRIX_NEAR(veh->B, ref.B, 1e-12);
  MAXQ_VERIFY_MATRIX_NEAR(veh->C, ref.C, 1e-12);
  MAXQ_VERIFY_MATRIX_NEAR(veh->D, ref.D, 1e-12);
  MAXQ_VERIFY_EQ(veh->inputs, ref.inputs);
  const NamedMatrix* K = r.qdr.findMatrix("ThVC");
  MAXQ_VERIFY_NE(K, nullptr);
  MAXQ_VERIFY_EQ(K->value.rows(), 24);
  MAXQ_VERIFY_EQ(K->value.cols(), 3);
  MAXQ_VERIFY_EQ(K->rowNames[18], "thrc_4");
  const StateSpace* a2 = r.qdr.findSystem("Actuator 2nd Order");
  MAXQ_VERIFY_NE(a2, nullptr);
  MAXQ_VERIFY_EQ(a2->ninputs(), 4);  // dpc_1 dyc_1 TLp_1 TLy_1
  const StateSpace* th = r.qdr.findSystem("Throttle Actuators");
  MAXQ_VERIFY_NE(th, nullptr);
  MAXQ_VERIFY_EQ(th->outputs[0].name, "thr_4");
  const StateSpace* comb = r.qdr.findSystem("Combined Actuator TVC and Throttle Control");
  MAXQ_VERIFY_NE(comb, nullptr);
  MAXQ_VERIFY_EQ(comb->ninputs(), 42);
  MAXQ_VERIFY_EQ(comb->noutputs(), 42);
}

void TestVehicleProcessors::badValuesAllReportedAtTheirLines() {
  std::string t = vehicleText();
  t = withValues(t, "Vehicle Mass", "-130000.  32.05");                    // line 6
  t = withValues(t, "Moments and Products", "4.0E7 4.2E8 4.4E8 0 2.0E6");  // line 7: 5 values
  t = withValues(t, "Nominal Thrust", "471000. abc", 2);                   // engine 2: not a number
  t = withValues(t, "Max Deflection", "-1.0  10.0", 1);                    // engine 1 gimbal limit
  DatasetRun r;
  runAll(r, t);
  QVERIFY(!r.ok);
  const std::string s = r.diag.toString();
  MAXQ_VERIFY_NE(
      s.find(
          "Multi-Eng-RLB.Inp:7: error: expected 6 values (Ixx Iyy Izz Ixy Ixz Iyz) after ':', found 5"),
      std::string::npos, s);
  MAXQ_VERIFY_NE(
      s.find(
          "Multi-Eng-RLB.Inp:29: error: expected a number for value 2 of engine 2 nominal and max thrust, found 'abc'"),
      std::string::npos, s);
  MAXQ_VERIFY_EQ(r.qdr.findSystem("Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec"),
                 nullptr);

  // Syntax fine, physics wrong: every validation error at its line.
  t = vehicleText();
  t = withValues(t, "Vehicle Mass", "-130000.  32.05");
  t = withValues(t, "Moments and Products",
                 "4.0E7 4.2E8 4.4E8 0 5.0E8 0");  // Ixz too large: not PD
  t = withValues(t, "Max Deflection", "-1.0  10.0", 1);
  DatasetRun r2;
  runAll(r2, t);
  const std::string s2 = r2.diag.toString();
  MAXQ_VERIFY_NE(
      s2.find("Multi-Eng-RLB.Inp:6: error: vehicle mass must be > 0 slug, found -130000"),
      std::string::npos, s2);
  MAXQ_VERIFY_NE(s2.find("Multi-Eng-RLB.Inp:7: error: inertia tensor"), std::string::npos, s2);
  MAXQ_VERIFY_NE(s2.find("not positive definite"), std::string::npos, s2);
  MAXQ_VERIFY_NE(
      s2.find(
          "Multi-Eng-RLB.Inp:27: error: engine 1 (SSME-1): a gimbaling engine needs max deflections >= 0 deg"),
      std::string::npos, s2);
}

void TestVehicleProcessors::noThrustMissingLinesAndCounts() {
  std::string t = vehicleText();
  for (int k = 1; k <= 9; ++k) t = withValues(t, "Nominal Thrust", "0.0  1.4E6", k);
  DatasetRun r;
  runAll(r, t);
  MAXQ_VERIFY_NE(r.diag.toString().find("Multi-Eng-RLB.Inp:21: error: no thrust at all"),
                 std::string::npos, r.diag.toString());

  // Dataset cut after the slosh-tank count: the missing lines are named at the header line.
  t = vehicleText();
  t = t.substr(0, t.find("Tank No 1")) + "----------\n";
  DatasetRun r2;
  runAll(r2, t);
  MAXQ_VERIFY_NE(
      r2.diag.toString().find(
          "Multi-Eng-RLB.Inp:1: error: dataset 'Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec' ends early: expected slosh tank 1 name"),
      std::string::npos, r2.diag.toString());
  MAXQ_VERIFY_EQ(r2.diag.errorCount(), 1, r2.diag.toString());

  // Engine count out of range.
  t = withValues(vehicleText(), "Number of Engines", "150");
  DatasetRun r3;
  runAll(r3, t);
  MAXQ_VERIFY_NE(
      r3.diag.toString().find(
          "Multi-Eng-RLB.Inp:21: error: expected an integer between 0 and 100 for the number of engines, found '150'"),
      std::string::npos, r3.diag.toString());
  MAXQ_VERIFY_EQ(r3.diag.errorCount(), 1, r3.diag.toString());

  // Unknown option word.
  t = withValues(vehicleText(), "Options", "Attitude=Euler TWD=Maybe Flex=On");
  DatasetRun r4;
  runAll(r4, t);
  MAXQ_VERIFY_NE(r4.diag.toString().find(
                     "Multi-Eng-RLB.Inp:5: error: option TWD must be On or Off, found 'Maybe'"),
                 std::string::npos);
  MAXQ_VERIFY_NE(r4.diag.toString().find("Multi-Eng-RLB.Inp:5: error: unknown option 'Flex=On'"),
                 std::string::npos);
}

void TestVehicleProcessors::mixingDatasetErrors() {
  const std::string all = docExamples();
  const std::string veh = all.substr(0, all.find("MIXING LOGIC MATRIX"));
  auto mixing = [&](const std::string& vehicleTitle, const std::string& dirs,
                    const std::string& failed) {
    return veh + "MIXING LOGIC MATRIX ......\nK test\nVehicle Title : " + vehicleTitle +
           "\nControlled Directions : " + dirs + "\nFailed Engines : " + failed +
           "\nOutput Matrix Name : Ktest\n-----\n";
  };
  const std::string title = "Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec";
  const int mixLine =
      97 + 3;  // vehicle dataset is 97 lines; "Vehicle Title" is the 3rd line after it
  {
    DatasetRun r;
    runAll(r, mixing(title, "Roll Pitch Yaw", "12"));
    MAXQ_VERIFY_NE(r.diag.toString().find(":" + std::to_string(mixLine + 2) +
                                          ": error: failed engine 12 is out of range: vehicle"),
                   std::string::npos, r.diag.toString());
  }
  {
    DatasetRun r;
    runAll(r, mixing("No such vehicle", "Roll Sideways", "0"));
    const std::string s = r.diag.toString();
    MAXQ_VERIFY_NE(
        s.find(":" + std::to_string(mixLine + 1) + ": error: unknown direction 'Sideways'"),
        std::string::npos, s);
  }
  {
    DatasetRun r;
    runAll(r, mixing("No such vehicle", "Roll", "0"));
    MAXQ_VERIFY_NE(r.diag.toString().find(
                       ":" + std::to_string(mixLine) +
                       ": error: no FLIGHT VEHICLE INPUT DATA dataset titled 'No such vehicle'"),
                   std::string::npos, r.diag.toString());
  }
  {
    // Engine-out via the failed-engine list: rows of engine 9 are zero.
    DatasetRun r;
    runAll(r, mixing(title, "Roll Pitch Yaw", "9"));
    QVERIFY2(!r.diag.hasErrors(), MAXQ_MSG(r.diag.toString()));
    const NamedMatrix* K = r.qdr.findMatrix("Ktest");
    MAXQ_VERIFY_NE(K, nullptr);
    MAXQ_VERIFY_EQ(K->value.row(8).cwiseAbs().maxCoeff(), 0.0);
    MAXQ_VERIFY_EQ(K->value.row(23).cwiseAbs().maxCoeff(), 0.0);
    // The request form (the GUI's mixing dialog) gives the dataset's matrix bit for bit, and its
    // summary shows K and the check with their row and column names.
    MixingRequest req;
    req.vehicleTitle = title;
    req.options.matrixName = "Ktest";
    req.options.failedEngines = {9};
    MixingLogic mix;
    Diagnostics d;
    QVERIFY2(buildMixingLogic(req, r.inp, mix, d), d.toString().c_str());
    QVERIFY(mix.K == K->value);
    const std::string summary = mixingLogicSummary(mix);
    for (const char* part :
         {"Mixing logic 'Ktest' for 'Throttable",
          "24 x 3, max |check - I| = ", "K (rows: actuator commands; columns: demands)",
          "Check = effectiveness x K (ideally the identity)", "dpc_1", "thrc_9", "pdot_cmd"})
      MAXQ_VERIFY_NE(summary.find(part), std::string::npos, part << "\n" << summary);
    req.vehicleTitle = "No such vehicle";
    Diagnostics bad;
    QVERIFY(!buildMixingLogic(req, r.inp, mix, bad));
    MAXQ_VERIFY_NE(
        bad.toString().find("no FLIGHT VEHICLE INPUT DATA dataset titled 'No such vehicle'"),
        std::string::npos, bad.toString());
  }
}

void TestVehicleProcessors::actuatorDatasetErrors() {
  DatasetRun r;
  runAll(
      r,
      "ACTUATOR MODEL ......\nBad\nKind : Gimbal-3rd-Order\n-----\n"
      "ACTUATOR MODEL ......\nBad2\nKind : Gimbal-2nd-Order\nBandwidth : 3.5 kHz 0.7\nInertia : -1\nEngines : 0 3-2\n-----\n",
      "act.Inp");
  const std::string s = r.diag.toString();
  MAXQ_VERIFY_NE(
      s.find(
          "act.Inp:3: error: expected the actuator kind (Gimbal-2nd-Order / Gimbal-1st-Order / Throttle-1st-Order / Combined), found 'Gimbal-3rd-Order'"),
      std::string::npos, s);
  MAXQ_VERIFY_NE(s.find("act.Inp:8: error: bandwidth unit must be Hz or rad/s, found 'kHz'"),
                 std::string::npos, s);
  MAXQ_VERIFY_NE(s.find("act.Inp:9: error: nozzle inertia must be >= 0"), std::string::npos, s);
  MAXQ_VERIFY_NE(s.find("act.Inp:10: error: engine number '0' is out of range 1..100"),
                 std::string::npos, s);
  MAXQ_VERIFY_NE(
      s.find(
          "act.Inp:10: error: expected engine numbers or ranges like 4-9 in the engine numbers, found '3-2'"),
      std::string::npos, s);
}

// A tank given by its geometry (the SP-106 line): the parsed slosh parameters are the helper's,
// the mass sits below the free surface (aft), a note reports them, and bad geometry is an error
// at its line.
void TestVehicleProcessors::sp106TankLine() {
  std::string t = vehicleText();
  const std::string oldLine =
      "  Slosh Mass (slug), Freq y z at 1g (rad/sec), Damping y z              : 600.0  1.6  1.616  0.005  0.006";
  const size_t at = t.find(oldLine);
  MAXQ_VERIFY_NE(at, std::string::npos);
  const std::string sp106 =
      "  Slosh SP-106 Cylinder Radius, Liquid Depth (ft), Liquid Mass (slug), Damping y z : 10.0 20.0 3000.0 0.005 0.006";
  std::string good = t;
  good.replace(at, oldLine.size(), sp106);
  Diagnostics d;
  InpFile f = parseInpText(good, "Multi-Eng-RLB.Inp", d);
  VehicleData v;
  QVERIFY2(parseVehicleDataset(f.datasets.front(), v, d), MAXQ_MSG(d.toString()));
  const Sp106Slosh s = sp106CylinderSlosh(10.0, 20.0, 3000.0);
  MAXQ_VERIFY_EQ(v.tanks.size(), 6u);
  MAXQ_VERIFY_DOUBLE_EQ(v.tanks[0].mass, s.mass);
  MAXQ_VERIFY_DOUBLE_EQ(v.tanks[0].freqY1g, s.freq1g);
  MAXQ_VERIFY_DOUBLE_EQ(v.tanks[0].freqZ1g, s.freq1g);
  MAXQ_VERIFY_DOUBLE_EQ(v.tanks[0].dampingZ, 0.006);
  MAXQ_VERIFY_NEAR(v.tanks[0].location.x(), -60.0 - 10.32932,
                   5e-5);  // free surface at X = -60, mass aft of it
  MAXQ_VERIFY_DOUBLE_EQ(v.tanks[0].location.y(), -12.0);
  MAXQ_VERIFY_DOUBLE_EQ(v.tanks[1].mass, 650.0);  // the other tanks as given
  const int line = static_cast<int>(std::count(
                       good.begin(), good.begin() + static_cast<std::ptrdiff_t>(at), '\n')) +
                   1;
  MAXQ_VERIFY_NE(d.toString().find("Multi-Eng-RLB.Inp:" + std::to_string(line) +
                                   ": note: slosh tank 1 (SP-106, h/R = 2)"),
                 std::string::npos, d.toString());
  QVERIFY_THROWS_NO_EXCEPTION(buildVehicleModel(v));
  // A negative radius: one error at the SP-106 line.
  std::string bad = t;
  bad.replace(
      at, oldLine.size(),
      "  Slosh SP-106 Cylinder Radius, Liquid Depth (ft), Liquid Mass (slug), Damping y z : -10.0 20.0 3000.0 0.005 0.006");
  Diagnostics d2;
  InpFile f2 = parseInpText(bad, "Multi-Eng-RLB.Inp", d2);
  VehicleData v2;
  QVERIFY(!(parseVehicleDataset(f2.datasets.front(), v2, d2)));
  MAXQ_VERIFY_EQ(d2.errorCount(), 1, d2.toString());
  MAXQ_VERIFY_NE(
      d2.toString().find(
          "Multi-Eng-RLB.Inp:" + std::to_string(line) +
          ": error: slosh tank 1: SP-106 tank radius, liquid depth and liquid mass must be > 0, found -10 20 3000"),
      std::string::npos, d2.toString());
}

QTEST_GUILESS_MAIN(TestVehicleProcessors)
#include "test_vehicle_processors.moc"
