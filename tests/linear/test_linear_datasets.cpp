#include "test_support.hpp"
#include "dataset_fixtures.hpp"
#include "linear/transfer_function.hpp"
#include "project/linear_processors.hpp"

using namespace maxq;
using cd = std::complex<double>;

namespace {

std::string tfDoc() { return test::sourceDir() + "/docs/file-formats/transfer-functions.md"; }
std::string icDoc() { return test::sourceDir() + "/docs/file-formats/interconnection.md"; }

// Parses `text` as an .Inp file and builds its first dataset; returns the diagnostics text.
std::string buildTf(const std::string& text, StateSpace* out = nullptr, bool* ok = nullptr) {
  Diagnostics diag;
  InpFile f = parseInpText(text, "fcs.Inp", diag);
  if (f.datasets.size() != 1u)  // fails the calling test; the diagnostics are returned as well
    QTest::qFail(MAXQ_MSG("expected 1 dataset, parsed " << f.datasets.size() << ":\n"
                                                        << diag.toString()),
                 __FILE__, __LINE__);
  if (f.datasets.empty()) return diag.toString();
  StateSpace s;
  const bool r = buildTransferFunctionSystem(f.datasets[0], s, diag);
  if (out) *out = s;
  if (ok) *ok = r;
  return diag.toString();
}

std::string buildIc(const std::string& text, const QdrFile& qdr, StateSpace* out = nullptr,
                    bool* ok = nullptr) {
  Diagnostics diag;
  InpFile f = parseInpText(text, "RLB.Inp", diag);
  if (f.datasets.size() != 1u)  // fails the calling test; the diagnostics are returned as well
    QTest::qFail(MAXQ_MSG("expected 1 dataset, parsed " << f.datasets.size() << ":\n"
                                                        << diag.toString()),
                 __FILE__, __LINE__);
  if (f.datasets.empty()) return diag.toString();
  StateSpace s;
  const bool r = buildInterconnectedSystem(f.datasets[0], qdr, s, diag);
  if (out) *out = s;
  if (ok) *ok = r;
  return diag.toString();
}

const char* kTfHead =
    "SYSTEM OF TRANSFER FUNCTIONS ......\n"
    "Loop\n"
    "Continuous\n";
const char* kEnd = "------------------------------\n";

}  // namespace

class TestLinearDatasets : public QObject {
  Q_OBJECT
 private slots:
  void signalTextNameAndUnit();
  void transferFunctionDatasetDocExamplePitchFcs();
  void transferFunctionDatasetParsedStruct();
  void transferFunctionDatasetDocExampleActuatorWithDirectPath();
  void transferFunctionDatasetSaveThroughRunContext();
  void transferFunctionDatasetMalformedLinesReportFileAndLine();
  void transferFunctionDatasetConnectionChecksAfterParsing();
  void transferFunctionDatasetMissingPiecesAndSingularLoop();
  void interconnectionDatasetDocExamplesBuild();
  void interconnectionDatasetErrorsNameBothEndsWithSizes();
  void interconnectionDatasetNotesForUnconnectedInputs();
  void linearProcessorsRegisteredInTheProcessorTable();
};

void TestLinearDatasets::signalTextNameAndUnit() {
  MAXQ_VERIFY_EQ(parseSignalText(" Theta Error (rad) "), (Signal{"Theta Error", "rad"}));
  MAXQ_VERIFY_EQ(parseSignalText("Nz"), (Signal{"Nz", ""}));
  MAXQ_VERIFY_EQ(parseSignalText("Accel (ft/sec^2) (body (x))"),
                 (Signal{"Accel (ft/sec^2)", "body (x)"}));
  MAXQ_VERIFY_EQ(parseSignalText("(rad)"), (Signal{"(rad)", ""}));
}

void TestLinearDatasets::transferFunctionDatasetDocExamplePitchFcs() {
  const auto blocks = test::inpBlocks(tfDoc());
  MAXQ_VERIFY_EQ(blocks.size(), 2u);
  StateSpace s;
  bool ok = false;
  const std::string msgs = buildTf(blocks[0], &s, &ok);
  QVERIFY2(ok, MAXQ_MSG(msgs));
  MAXQ_VERIFY_EQ(msgs, "");
  MAXQ_VERIFY_EQ(s.title, "Ascent Pitch FCS, High Q_bar");
  MAXQ_VERIFY_EQ(s.nstates(), 5);
  MAXQ_VERIFY_EQ(s.ninputs(), 3);
  MAXQ_VERIFY_EQ(s.noutputs(), 1);
  MAXQ_VERIFY_EQ(s.states[0].name, "MQHP.x1");
  MAXQ_VERIFY_EQ(s.states[3].name, "MRO.x2");
  MAXQ_VERIFY_EQ(s.states[4].name, "Integrator.x1");
  MAXQ_VERIFY_EQ(s.inputs[0], (Signal{"Theta Error", "rad"}));
  MAXQ_VERIFY_EQ(s.inputs[2], (Signal{"Normal Acceleration Nz", "ft/sec^2"}));
  MAXQ_VERIFY_EQ(s.outputs[0], (Signal{"Pitch Accel Demand", "rad/sec^2"}));
  // Poles: MQHP -0.2, MNZ_LAG -2, MRO -14 +- 14.2829j, Integrator 0 (analytic).
  {
    Eigen::VectorXcd ev = s.A.eigenvalues();
    const cd want[5] = {-0.2, -2.0, cd(-14, std::sqrt(204.0)), cd(-14, -std::sqrt(204.0)), 0.0};
    for (cd w : want) {
      double best = 1e9;
      for (int i = 0; i < 5; ++i) best = std::min(best, std::abs(ev[i] - w));
      MAXQ_VERIFY_LE(best, 1e-12, w);
    }
  }
  // y = MRO [ (0.24 + 0.00696/s) u1 + (1 - 0.5 MQHP) u2 + 0.002 MNZ_LAG u3 ], by polynomials.
  const TransferFunction mqhp{{1, 0}, {1, 0.2}}, mnz{{1}, {0.5, 1}}, mro{{400}, {1, 28, 400}};
  for (cd z : {cd(0, 0.05), cd(0, 1), cd(0, 20), cd(0.3, 2)}) {
    const Eigen::MatrixXcd h = evaluate(s, z);
    const cd want[3] = {mro.evaluate(z) * (0.24 + 0.00696 / z),
                        mro.evaluate(z) * (1.0 - 0.5 * mqhp.evaluate(z)),
                        mro.evaluate(z) * 0.002 * mnz.evaluate(z)};
    for (int k = 0; k < 3; ++k)
      MAXQ_VERIFY_LE(std::abs(h(0, k) - want[k]), 1e-12 * std::abs(want[k]), z << " " << k);
  }
}

// parseTransferFunctionSystem: what the lines say, as data (blocks with coefficients as written and
// their lines, links with kinds, indices, labels and gains, the definitions), before any check
// against the definitions; malformed lines are reported and left out, the rest is kept.
void TestLinearDatasets::transferFunctionDatasetParsedStruct() {
  const auto blocks = test::inpBlocks(tfDoc());
  MAXQ_VERIFY_EQ(blocks.size(), 2u);
  Diagnostics diag;
  InpFile f = parseInpText(blocks[0], "fcs.Inp", diag);
  QCOMPARE(f.datasets.size(), size_t(1));
  TfSystemSpec spec;
  QVERIFY2(parseTransferFunctionSystem(f.datasets[0], spec, diag), MAXQ_MSG(diag.toString()));
  MAXQ_VERIFY_EQ(diag.toString(), "");
  // Line numbers: header 1, title 2, comment 3, Continuous 4, TF 1 at 5.
  MAXQ_VERIFY_EQ(spec.blocks.size(), 4u);
  const char* names[] = {"MQHP", "MNZ_LAG", "MRO", "Integrator"};
  const std::vector<double> nums[] = {{1.0, 0.0}, {1.0}, {400.0}, {1.0}};
  const std::vector<double> dens[] = {{1.0, 0.2}, {0.5, 1.0}, {1.0, 28.0, 400.0}, {1.0, 0.0}};
  for (int k = 0; k < 4; ++k) {
    const TfSystemBlock& b = spec.blocks[size_t(k)];
    MAXQ_VERIFY_EQ(b.name, names[k]);
    QCOMPARE(b.tf.num, nums[k]);
    QCOMPARE(b.tf.den, dens[k]);
    MAXQ_VERIFY_EQ(b.where.line, 5 + 3 * k);
    MAXQ_VERIFY_EQ(b.where.file, "fcs.Inp");
    MAXQ_VERIFY_EQ(b.numeratorLine, 6 + 3 * k);
    MAXQ_VERIFY_EQ(b.denominatorLine, 7 + 3 * k);
    QVERIFY(b.complete);
  }
  MAXQ_VERIFY_EQ(spec.links.size(), 9u);
  const TfSystemLink& first = spec.links[0];  // Input 2 {Pitch Rate} -> TF 1 {MQHP}, Gain : 1.0
  QVERIFY(first.from.kind == TfEndKind::Input && first.from.index == 1 &&
          first.from.label == "Pitch Rate");
  QVERIFY(first.to.kind == TfEndKind::Tf && first.to.index == 0 && first.to.label == "MQHP");
  MAXQ_VERIFY_EQ(first.gain, 1.0);
  MAXQ_VERIFY_EQ(first.where.line, 17);
  const TfSystemLink& fb = spec.links[5];  // TF 1 {MQHP} -> TF 3 {MRO}, Gain : -0.5
  QVERIFY(fb.from.kind == TfEndKind::Tf && fb.from.index == 0 && fb.to.kind == TfEndKind::Tf &&
          fb.to.index == 2);
  MAXQ_VERIFY_EQ(fb.gain, -0.5);
  const TfSystemLink& out =
      spec.links[8];  // TF 3 {MRO} -> Output 1 {Pitch Accel Demand}, Gain : 1.0
  QVERIFY(out.from.kind == TfEndKind::Tf && out.from.index == 2 &&
          out.to.kind == TfEndKind::Output && out.to.index == 0);
  MAXQ_VERIFY_EQ(out.to.label, "Pitch Accel Demand");
  MAXQ_VERIFY_EQ(spec.inputs.size(), 3u);
  MAXQ_VERIFY_EQ(spec.inputs[1], (Signal{"Pitch Rate", "rad/sec"}));
  MAXQ_VERIFY_EQ(spec.inputAt[1].line, 27);
  MAXQ_VERIFY_EQ(spec.outputs.size(), 1u);
  MAXQ_VERIFY_EQ(spec.outputs[0], (Signal{"Pitch Accel Demand", "rad/sec^2"}));
  MAXQ_VERIFY_EQ(spec.outputAt[0].line, 29);

  // Malformed lines: reported with the builder's messages, left out; the good ones are kept.
  const std::string bad = std::string(kTfHead) +
                          "TF 1 : A\n"                       // 4
                          "  Numerator : 1\n"                // 5
                          "  Denominator : 1 x\n"            // 6
                          "Input 1 -> TF 1, Gain : 2\n"      // 7
                          "Output 1 -> TF 1, Gain : 1\n"     // 8
                          "Input 1 -> TF 5 {Z}, Gain : 3\n"  // 9: index checks come later
                          "Input 1 Name : u (rad)\n" +       // 10
                          kEnd;
  Diagnostics d2;
  InpFile g = parseInpText(bad, "fcs.Inp", d2);
  TfSystemSpec s2;
  QVERIFY(!parseTransferFunctionSystem(g.datasets.at(0), s2, d2));
  MAXQ_VERIFY_EQ(
      d2.toString(),
      "fcs.Inp:6: error: expected a number for value 2 of Denominator coefficients of TF 'A', highest power of s first, found 'x'\n"
      "fcs.Inp:8: error: the source 'Output 1' must be 'Input i' or 'TF k' (optionally followed by {label})\n");
  MAXQ_VERIFY_EQ(s2.blocks.size(), 1u);
  QVERIFY(!s2.blocks[0].complete);
  MAXQ_VERIFY_EQ(s2.blocks[0].denominatorLine, 6);
  MAXQ_VERIFY_EQ(s2.links.size(), 2u);
  MAXQ_VERIFY_EQ(s2.links[1].to.index, 4);
  MAXQ_VERIFY_EQ(s2.links[1].to.label, "Z");
  MAXQ_VERIFY_EQ(s2.links[1].gain, 3.0);
  MAXQ_VERIFY_EQ(s2.inputs.size(), 1u);
  MAXQ_VERIFY_EQ(s2.outputs.size(), 0u);

  // parseTfEndpoint / tfEndpointText.
  auto e = parseTfEndpoint("output 3 {Gimbal Cmd}");
  QVERIFY(e && e->kind == TfEndKind::Output && e->index == 2 && e->label == "Gimbal Cmd");
  MAXQ_VERIFY_EQ(tfEndpointText(*e), "Output 3");
  QVERIFY(!parseTfEndpoint("TF x"));
  QVERIFY(!parseTfEndpoint("Input 2 {open"));
  QVERIFY(!parseTfEndpoint("Plant 1"));
  std::string why;
  QVERIFY(!parseTfEndpoint("Input 99999999999999999999", &why));
  QVERIFY(!why.empty());
}

void TestLinearDatasets::transferFunctionDatasetDocExampleActuatorWithDirectPath() {
  const auto blocks = test::inpBlocks(tfDoc());
  MAXQ_VERIFY_EQ(blocks.size(), 2u);
  StateSpace s;
  bool ok = false;
  const std::string msgs = buildTf(blocks[1], &s, &ok);
  QVERIFY2(ok, MAXQ_MSG(msgs));
  MAXQ_VERIFY_EQ(s.nstates(), 4);
  MAXQ_VERIFY_EQ(s.noutputs(), 3);
  MAXQ_VERIFY_DOUBLE_EQ(s.D(1, 0), 483.6);
  MAXQ_VERIFY_DOUBLE_EQ(s.D(2, 0), 1.0);
  const TransferFunction pos{{483.6}, {1, 30.8, 483.6}};
  const cd z(0, 10);
  MAXQ_VERIFY_LE(std::abs(evaluate(s, z)(0, 0) - pos.evaluate(z)), 1e-13);
  MAXQ_VERIFY_LE(std::abs(evaluate(s, z)(1, 0) - z * z * pos.evaluate(z)), 1e-10);
}

void TestLinearDatasets::transferFunctionDatasetSaveThroughRunContext() {
  Diagnostics diag;
  InpFile f = parseInpText(test::inpBlocks(tfDoc())[0], "fcs.Inp", diag);
  QdrFile qdr;
  RunContext ctx;
  ctx.inp = &f;
  ctx.qdr = &qdr;
  ctx.qdrPath = "fcs.Qdr";
  ctx.diag = &diag;
  QVERIFY2(processTransferFunctionsDataset(f.datasets[0], ctx), MAXQ_MSG(diag.toString()));
  MAXQ_VERIFY_NE(qdr.findSystem("Ascent Pitch FCS, High Q_bar"), nullptr);
  MAXQ_VERIFY_EQ(qdr.findSystem("Ascent Pitch FCS, High Q_bar")->nstates(), 5);
  // A second run refuses to overwrite.
  QVERIFY(!processTransferFunctionsDataset(f.datasets[0], ctx));
  MAXQ_VERIFY_NE(
      diag.toString().find(
          "fcs.Inp:2: error: system 'Ascent Pitch FCS, High Q_bar' already exists in fcs.Qdr"),
      std::string::npos, diag.toString());
}

void TestLinearDatasets::transferFunctionDatasetMalformedLinesReportFileAndLine() {
  const std::string text = std::string(kTfHead) +
                           "TF 1 : A\n"                       // 4
                           "  Numerator : 1 0 0 0\n"          // 5
                           "  Denominator : 1 2 3\n"          // 6
                           "TF 3 : B\n"                       // 7
                           "  Numerator : 1\n"                // 8
                           "  Denominator : 1 x\n"            // 9
                           "Input 1 -> TF 1 {B}, Gain : 1\n"  // 10
                           "Input 1 -> TF 1, Gain : 1 2\n"    // 11
                           "Input 1 -> TF 1 : 1\n"            // 12
                           "TF 1 -> Input 1, Gain : 1\n"      // 13
                           "Output 1 -> TF 1, Gain : 1\n"     // 14
                           "something else\n"                 // 15
                           "Input 2 Name : late\n"            // 16
                           "Input 1 Name : u (rad)\n"         // 17
                           "Output 1 Name : y\n" +            // 18
                           kEnd;
  bool ok = true;
  MAXQ_VERIFY_EQ(
      buildTf(text, nullptr, &ok),
      "fcs.Inp:7: error: TF 3 defined out of order: expected TF 2 next (numbered 1, 2, 3, ... in order)\n"
      "fcs.Inp:9: error: expected a number for value 2 of Denominator coefficients of TF 'B', highest power of s first, found 'x'\n"
      "fcs.Inp:11: error: expected 1 value (the gain) after ':', found 2\n"
      "fcs.Inp:12: error: connection 'Input 1 -> TF 1 : 1' must end with ', Gain : <value>'\n"
      "fcs.Inp:13: error: the destination 'Input 1' must be 'TF k' or 'Output j' (optionally followed by {label})\n"
      "fcs.Inp:14: error: the source 'Output 1' must be 'Input i' or 'TF k' (optionally followed by {label})\n"
      "fcs.Inp:15: error: unrecognised line 'something else': expected 'TF k : name', 'Numerator : ...', "
      "'Denominator : ...', a connection 'Input i -> TF k, Gain : g', or 'Input i Name : name (unit)'\n"
      "fcs.Inp:16: error: Input 2 defined out of order: expected Input 1 next (definitions are numbered 1, 2, 3, ... in order)\n"
      "fcs.Inp:4: error: transfer function 'A' is improper: numerator degree 3 > denominator degree 2 "
      "(numerator [1 0 0 0], denominator [1 2 3])\n");
  QVERIFY(!ok);
}

void TestLinearDatasets::transferFunctionDatasetConnectionChecksAfterParsing() {
  const std::string text = std::string(kTfHead) +
                           "TF 1 : A\n"  // 4
                           "  Numerator : 1\n"
                           "  Denominator : 1 1\n"
                           "Input 1 -> TF 1 {B}, Gain : 1\n"  // 7
                           "Input 2 -> TF 1, Gain : 1\n"      // 8
                           "TF 1 -> Output 2, Gain : 1\n"     // 9
                           "TF 2 -> Output 1, Gain : 1\n"     // 10
                           "Input 1 Name : u (rad)\n"
                           "Output 1 Name : y\n" +
                           kEnd;
  MAXQ_VERIFY_EQ(buildTf(text),
                 "fcs.Inp:7: error: TF 1 is 'A', not 'B'\n"
                 "fcs.Inp:8: error: Input 2 does not exist: the system has 1 input\n"
                 "fcs.Inp:9: error: Output 2 does not exist: the system has 1 output\n"
                 "fcs.Inp:10: error: TF 2 does not exist: the system has 1 transfer function\n");
}

void TestLinearDatasets::transferFunctionDatasetMissingPiecesAndSingularLoop() {
  MAXQ_VERIFY_EQ(
      buildTf(
          "SYSTEM OF TRANSFER FUNCTIONS ......\nEmpty\nDiscrete, dT = 0.01\nTF 1 : A\n  Numerator : 1\n" +
          std::string(kEnd)),
      "fcs.Inp:3: error: discrete transfer-function systems are not supported: expected 'Continuous'\n"
      "fcs.Inp:4: error: expected 'Denominator : <Denominator coefficients of TF 'A', highest power of s first>' "
      "after the line of TF 'A', found the end of the dataset\n"
      "fcs.Inp:2: error: transfer-function system 'Empty' defines no inputs: add 'Input 1 Name : <name (unit)>'\n"
      "fcs.Inp:2: error: transfer-function system 'Empty' defines no outputs: add 'Output 1 Name : <name (unit)>'\n");
  // Two constant TFs in a positive loop of gain 1: singular.
  const std::string loop =
      std::string(kTfHead) +
      "TF 1 : K1\n  Numerator : 2\n  Denominator : 1\n"
      "TF 2 : K2\n  Numerator : 1\n  Denominator : 2\n"
      "Input 1 -> TF 1, Gain : 1\nTF 1 -> TF 2, Gain : 1\nTF 2 -> TF 1, Gain : 1\n"
      "TF 1 -> Output 1, Gain : 1\nInput 1 Name : r\nOutput 1 Name : y\n" +
      kEnd;
  MAXQ_VERIFY_EQ(
      buildTf(loop),
      "fcs.Inp:2: error: interconnection 'Loop': algebraic loop is singular (I - D*G is not invertible, "
      "rcond=0); the loop passes through block 'K1' (outputs 1), block 'K2' (outputs 1)\n");
  // With gain 0.5 in the loop it is solvable: y = 2 r / (1 - 2*0.5*0.5) = 2.6667 r.
  std::string ok = loop;
  ok.replace(ok.find("TF 2 -> TF 1, Gain : 1"), 22, "TF 2 -> TF 1, Gain : 0.5");
  StateSpace s;
  MAXQ_VERIFY_EQ(buildTf(ok, &s), "");
  MAXQ_VERIFY_NEAR(s.D(0, 0), 2.0 / 0.5, 1e-14);
}

void TestLinearDatasets::interconnectionDatasetDocExamplesBuild() {
  const auto blocks = test::inpBlocks(icDoc());
  MAXQ_VERIFY_EQ(blocks.size(), 2u);
  const QdrFile qdr = test::exampleSystems();
  StateSpace cl, ol;
  bool ok = false;
  std::string msgs = buildIc(blocks[0], qdr, &cl, &ok);
  QVERIFY2(ok, MAXQ_MSG(msgs));
  MAXQ_VERIFY_EQ(msgs, "");
  MAXQ_VERIFY_EQ(cl.title, "Closed-Loop System, Max-Q");
  MAXQ_VERIFY_EQ(cl.nstates(), 38);
  MAXQ_VERIFY_EQ(cl.ninputs(), 4);
  MAXQ_VERIFY_EQ(cl.noutputs(), 16);
  MAXQ_VERIFY_EQ(cl.outputs[1], (Signal{"Pitch Attitude theta", "rad"}));
  msgs = buildIc(blocks[1], qdr, &ol, &ok);
  QVERIFY2(ok, MAXQ_MSG(msgs));
  MAXQ_VERIFY_EQ(ol.ninputs(), 7);
  MAXQ_VERIFY_EQ(ol.noutputs(), 6);

  // Closing the open loop (FCS outputs 1-3 back into the demand inputs 1-3) must give the closed
  // loop: commands (inputs 4-6) and gust (7) to theta, alpha, beta.
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(7, 6);
  K.topLeftCorner(3, 3).setIdentity();
  const StateSpace closed = feedback(ol, K, +1.0);
  for (cd z : {cd(0, 0.1), cd(0, 1.0), cd(0, 7.0)}) {
    const Eigen::MatrixXcd a = evaluate(closed, z), b = evaluate(cl, z);
    const int outs[3][2] = {{3, 1}, {4, 6}, {5, 7}};  // (open-loop output, closed-loop output)
    for (const auto& o : outs)
      for (int k = 0; k < 4; ++k) {
        const cd x = a(o[0], 3 + k), y = b(o[1], k);
        MAXQ_VERIFY_LE(std::abs(x - y), 1e-9 * std::max(1.0, std::abs(y)),
                       z << " out " << o[1] << " in " << k);
      }
  }
}

void TestLinearDatasets::interconnectionDatasetErrorsNameBothEndsWithSizes() {
  const QdrFile qdr = test::exampleSystems();
  const std::string text =
      "INTERCONNECTION OF SYSTEMS ......\n"
      "Bad\n"
      "Subsystem Vehicle : Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec\n"  // 3
      "Subsystem Act : Combined Actuator TVC and Throttle Control Actuators\n"           // 4
      "Subsystem FCS : Combined Flight Control System (Roll, Pitch, Yaw)\n"              // 5
      "Subsystem Missing : Vehicel\n"                                                    // 6
      "Matrix K : ThVC_eo\n"                                                             // 7
      "Subsystem FCS : Combined Flight Control System (Roll, Pitch, Yaw)\n"              // 8
      "Input 1 Name : cmd (rad)\n"                                                       // 9
      "Output 1 Name : theta (rad)\n"                                                    // 10
      "FCS.4 -> Act.1, Gain : 1\n"                                                       // 11
      "FCS.1-2 -> Act.1-24 via ThVC, Gain : 1\n"                                         // 12
      "Act.1-18 -> Vehicle.1-17, Gain : 1\n"                                             // 13
      "Vehicle.Theta -> FCS.2, Gain : -1\n"                                              // 14
      "Input 2 -> FCS.2, Gain : 1\n"                                                     // 15
      "Output 1 -> FCS.2, Gain : 1\n"                                                    // 16
      "Vehicle.theta -> Output 1, Gain\n"                                                // 17
      "Vehicle.theta -> Output 1 via Nope, Gain : 1\n"                                   // 18
      "Vehicle.44 -> Output 1, Gain : 1\n"                                               // 19
      "Vehicle.theta -> Act.50-51, Gain : 1\n"                                           // 20
      "------------------------------\n";
  const std::string head =
      "it has: 'Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec', "
      "'Combined Actuator TVC and Throttle Control Actuators', "
      "'Combined Flight Control System (Roll, Pitch, Yaw)'";
  MAXQ_VERIFY_EQ(
      buildIc(text, qdr),
      "RLB.Inp:6: error: system 'Vehicel' (block 'Missing') is not in the systems file; " + head +
          "\n"
          "RLB.Inp:7: error: matrix 'ThVC_eo' (block 'K') is not in the systems file; it has: 'ThVC'\n"
          "RLB.Inp:8: error: addBlock: block name 'FCS' is already used by block 3 (system "
          "'Combined Flight Control System (Roll, Pitch, Yaw)')\n"
          "RLB.Inp:11: error: connect: 'FCS' output 4 does not exist: 'FCS' has 3 outputs (connecting "
          "'FCS' output 4 of 3 to 'Act' input 1 of 42)\n"
          "RLB.Inp:12: error: matrix 'ThVC' is 24x3 but the link goes from 'FCS.1-2' (2 signals of 'FCS', "
          "which has 8 inputs and 3 outputs) to 'Act.1-24' (24 signals of 'Act', which has 42 inputs and 42 "
          "outputs) (it needs 24x2)\n"
          "RLB.Inp:13: error: the ends have different sizes: 'Act.1-18' (18 signals of 'Act', which has 42 "
          "inputs and 42 outputs) -> 'Vehicle.1-17' (17 signals of 'Vehicle', which has 43 inputs and 28 "
          "outputs); link them one to one with equal ranges or through a matrix ('... via <matrix>, Gain : 1')\n"
          "RLB.Inp:14: error: 'Vehicle' has no output named 'Theta'; did you mean 'theta'?\n"
          "RLB.Inp:15: error: Input 2 is not defined: the dataset defines 1 input (add 'Input 2 Name : <name (unit)>')\n"
          "RLB.Inp:16: error: a system output ('Output 1') cannot be the source of a connection\n"
          "RLB.Inp:17: error: connection 'Vehicle.theta -> Output 1, Gain' must end with ', Gain : <value>'\n"
          "RLB.Inp:18: error: matrix 'Nope' is not in the systems file; it has: 'ThVC'\n"
          "RLB.Inp:19: error: feedOutput: 'Vehicle' output 44 does not exist: 'Vehicle' has 28 outputs "
          "(feeding 'Vehicle' output 44 of 28 to system output 1 of 1)\n"
          "RLB.Inp:20: error: 'Act' inputs 50-51 do not exist: 'Act' has 42 inputs (in 'Act.50-51')\n");
}

void TestLinearDatasets::interconnectionDatasetNotesForUnconnectedInputs() {
  const QdrFile qdr = test::exampleSystems();
  const std::string text =
      "INTERCONNECTION OF SYSTEMS ......\n"
      "FCS only\n"
      "Subsystem FCS : Combined Flight Control System (Roll, Pitch, Yaw)\n"
      "Input 1 Name : theta error (rad)\n"
      "Input 2 Name : spare\n"
      "Output 1 Name : pitch demand\n"
      "Input 1 -> FCS.theta error, Gain : 1\n"
      "FCS.2 -> Output 1, Gain : 1\n"
      "------------------------------\n";
  StateSpace s;
  bool ok = false;
  MAXQ_VERIFY_EQ(
      buildIc(text, qdr, &s, &ok),
      "RLB.Inp:3: note: block 'FCS': inputs 1, 3-8 of 8 are not connected and stay zero\n"
      "RLB.Inp:2: note: interconnection 'FCS only': system input 2 drives nothing\n");
  QVERIFY(ok);
  const StateSpace& fcs = *qdr.findSystem(test::kFcsTitle);
  MAXQ_VERIFY_MATRIX_NEAR(s.D, (Eigen::MatrixXd{{fcs.D(1, 1), 0.0}}), 0);
}

void TestLinearDatasets::linearProcessorsRegisteredInTheProcessorTable() {
  const DatasetKind* tf = findDatasetKind(kTransferFunctionsKeyword);
  const DatasetKind* ic = findDatasetKind(kInterconnectionKeyword);
  MAXQ_VERIFY_NE(tf, nullptr);
  MAXQ_VERIFY_NE(ic, nullptr);
  MAXQ_VERIFY_EQ(tf->run, &processTransferFunctionsDataset);
  MAXQ_VERIFY_EQ(ic->run, &processInterconnectionDataset);
  // Through runDataset, with the systems file holding the example systems.
  Diagnostics diag;
  InpFile f = parseInpText(test::inpBlocks(icDoc())[1], "RLB.Inp", diag);
  QdrFile qdr = test::exampleSystems();
  RunContext ctx;
  ctx.inp = &f;
  ctx.qdr = &qdr;
  ctx.qdrPath = "RLB.Qdr";
  ctx.diag = &diag;
  QVERIFY2(runDataset(f.datasets[0], ctx), MAXQ_MSG(diag.toString()));
  const StateSpace* ol = qdr.findSystem("Open-Loop System, Max-Q");
  MAXQ_VERIFY_NE(ol, nullptr);
  MAXQ_VERIFY_EQ(ol->ninputs(), 7);
  MAXQ_VERIFY_EQ(ol->outputs[0], (Signal{"FCS Roll Accel Demand", "rad/sec^2"}));
}

QTEST_GUILESS_MAIN(TestLinearDatasets)
#include "test_linear_datasets.moc"
