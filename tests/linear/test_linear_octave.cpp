// Live comparison with Octave's control package: series, parallel, feedback, append, a general
// interconnection with algebraic loops, TF realisation, and the documented datasets. All systems
// are written once, one Octave run computes every reference (frequency responses and poles),
// and each test compares its case. State order and realisation may differ, so the comparison
// is on transfer behaviour (freqresp at a few frequencies) and on the pole sets.

#include <map>
#include <random>

#include "test_support.hpp"
#include "dataset_fixtures.hpp"
#include "linear/interconnect.hpp"
#include "linear/transfer_function.hpp"
#include "project/linear_processors.hpp"

using namespace maxq;
using Eigen::MatrixXd;
using cd = std::complex<double>;

namespace {

const std::vector<double> kW = {0.07, 0.4, 1.0, 3.3, 12.0};

struct Case {
  StateSpace mine;
  std::string octave;  // Octave code leaving the reference in variable S
};

// The shared Octave run (TestLinearOctave::initTestCase) and the comparison of one case with it.
class OctaveOracle {
 protected:
  static void runOracle() {
    dir() = test::freshTempDir("linear_octave");
    buildCases();
    std::string script = R"(
function S = ld(p)
  d = load('-ascii', [p '_dims.txt']); n = d(1); m = d(2); q = d(3);
  D = reshape(load('-ascii', [p '_D.txt']), q, m);
  if n == 0
    S = ss(D);
  else
    S = ss(reshape(load('-ascii', [p '_A.txt']), n, n), reshape(load('-ascii', [p '_B.txt']), n, m), ...
           reshape(load('-ascii', [p '_C.txt']), q, n), D);
  end
end
function M = ldm(p, r, c)
  M = reshape(load('-ascii', [p '.txt']), r, c);
end
function out(name, S, w)
  H = freqresp(S, w); [p, m, N] = size(H); R = reshape(H, p, m * N);
  Re = real(R); Im = imag(R);
  save('-ascii', '-double', [name '_Hre.txt'], 'Re'); save('-ascii', '-double', [name '_Him.txt'], 'Im');
  [a, b, c, d] = ssdata(ss(S)); e = eig(a); P = [real(e) imag(e)];
  if isempty(P), P = zeros(0, 2); end
  save('-ascii', '-double', [name '_poles.txt'], 'P');
end
)";
    script += "w = [";
    for (double w : kW) script += std::to_string(w) + " ";
    script += "];\n";
    for (auto& [name, c] : cases()) script += c.octave + "\nout('" + name + "', S, w);\n";
    script += "disp('oracle done');\n";
    const test::OctaveRun run = test::runOctave(script, dir());
    output() = run.ok ? run.out : run.message;
  }

  static std::string& dir() {
    static std::string d;
    return d;
  }
  static std::string& output() {
    static std::string o;
    return o;
  }
  static std::map<std::string, Case>& cases() {
    static std::map<std::string, Case> c;
    return c;
  }

  static void writeSystem(const std::string& name, const StateSpace& g) {
    const std::string p = dir() + "/" + name;
    test::writeAsciiMatrix(p + "_dims.txt",
                           Eigen::RowVector3d(g.nstates(), g.ninputs(), g.noutputs()));
    // Column vectors so every size (also 1 x n) reshapes the same way in Octave.
    auto col = [](const MatrixXd& m) {
      return Eigen::Map<const Eigen::VectorXd>(m.data(), m.size()).eval();
    };
    test::writeAsciiMatrix(p + "_A.txt", col(g.A));
    test::writeAsciiMatrix(p + "_B.txt", col(g.B));
    test::writeAsciiMatrix(p + "_C.txt", col(g.C));
    test::writeAsciiMatrix(p + "_D.txt", col(g.D));
  }
  static void writeMatrix(const std::string& name, const MatrixXd& m) {
    test::writeAsciiMatrix(dir() + "/" + name + ".txt",
                           Eigen::Map<const Eigen::VectorXd>(m.data(), m.size()).eval());
  }
  static std::string ldm(const std::string& name, const MatrixXd& m) {
    writeMatrix(name, m);
    return "ldm('" + name + "', " + std::to_string(m.rows()) + ", " + std::to_string(m.cols()) +
           ")";
  }
  static std::string ld(const std::string& name, const StateSpace& g) {
    writeSystem(name, g);
    return "ld('" + name + "')";
  }

  static void buildCases();

  // Compares one case with the Octave reference.
  // `nonMinimalReference`: Octave's realisation has extra (repeated) states, e.g. a MIMO tf -> ss;
  // then every pole of ours must be among Octave's, instead of the sets being equal.
  static void compare(const std::string& name, double tol = 1e-9,
                      bool nonMinimalReference = false) {
    MAXQ_VERIFY_NE(output().find("oracle done"), std::string::npos,
                   "Octave did not finish: " << output());
    const Case& c = cases().at(name);
    const std::string p = dir() + "/" + name;
    const MatrixXd re = test::readAsciiMatrix(p + "_Hre.txt"),
                   im = test::readAsciiMatrix(p + "_Him.txt");
    const int ny = c.mine.noutputs(), nu = c.mine.ninputs();
    MAXQ_VERIFY_EQ(re.rows(), ny, name);
    MAXQ_VERIFY_EQ(re.cols(), nu * static_cast<int>(kW.size()), name);
    for (size_t k = 0; k < kW.size(); ++k) {
      const Eigen::MatrixXcd mine = evaluate(c.mine, cd(0, kW[k]));
      Eigen::MatrixXcd ref(ny, nu);
      ref.real() = re.middleCols(static_cast<long>(k) * nu, nu);
      ref.imag() = im.middleCols(static_cast<long>(k) * nu, nu);
      const double scale = std::max(1.0, ref.cwiseAbs().maxCoeff());
      MAXQ_VERIFY_LE((mine - ref).cwiseAbs().maxCoeff() / scale, tol, name << " at w = " << kW[k]);
    }
    // Poles: greedy nearest matching.
    const MatrixXd P = test::readAsciiMatrix(p + "_poles.txt");
    const int n = c.mine.nstates();
    if (nonMinimalReference)
      MAXQ_VERIFY_GE(P.rows(), n, name);
    else
      MAXQ_VERIFY_EQ(P.rows(), n, name);
    if (n == 0) return;
    Eigen::VectorXcd mine = c.mine.A.eigenvalues();
    std::vector<cd> ref;
    for (int i = 0; i < P.rows(); ++i) ref.emplace_back(P(i, 0), P(i, 1));
    double worst = 0;
    for (int i = 0; i < n; ++i) {
      size_t best = 0;
      for (size_t j = 1; j < ref.size(); ++j)
        if (std::abs(ref[j] - mine[i]) < std::abs(ref[best] - mine[i])) best = j;
      worst = std::max(worst, std::abs(ref[best] - mine[i]) / std::max(1.0, std::abs(mine[i])));
      ref.erase(ref.begin() + static_cast<long>(best));
    }
    // Repeated eigenvalues of a non-minimal reference are perturbed by ~sqrt(eps) in Octave's eig.
    MAXQ_VERIFY_LE(worst, nonMinimalReference ? 1e-4 : 1e-7, name << " poles");
  }
};

void OctaveOracle::buildCases() {
  std::mt19937 rng(20240611);
  auto& cs = cases();
  // Block-diagram operations on random systems with feedthrough.
  {
    StateSpace g1 = test::randomSystem(rng, 4, 2, 3, "g1"),
               g2 = test::randomSystem(rng, 3, 3, 2, "g2");
    cs["series"] = {series(g1, g2),
                    "S = series(" + ld("series_g1", g1) + ", " + ld("series_g2", g2) + ");"};
  }
  {
    StateSpace g1 = test::randomSystem(rng, 3, 2, 2, "g1"),
               g2 = test::randomSystem(rng, 5, 2, 2, "g2");
    cs["parallel"] = {parallel(g1, g2),
                      "S = parallel(" + ld("par_g1", g1) + ", " + ld("par_g2", g2) + ");"};
  }
  {
    StateSpace g = test::randomSystem(rng, 5, 3, 2, "g"), h = test::randomSystem(rng, 3, 2, 3, "h");
    cs["feedback_neg"] = {feedback(g, h),
                          "S = feedback(" + ld("fbn_g", g) + ", " + ld("fbn_h", h) + ");"};
    cs["feedback_pos"] = {feedback(g, h, +1.0),
                          "S = feedback(" + ld("fbp_g", g) + ", " + ld("fbp_h", h) + ", +1);"};
    MatrixXd K = test::randomMatrix(rng, 3, 2, 0.5);
    cs["feedback_K"] = {feedback(g, K, -1.0),
                        "S = feedback(" + ld("fbk_g", g) + ", " + ldm("fbk_K", K) + ");"};
  }
  {
    StateSpace a = test::randomSystem(rng, 2, 1, 2, "a"), b = test::randomSystem(rng, 3, 2, 1, "b"),
               c = staticGain(test::randomMatrix(rng, 2, 2), "c");
    cs["append"] = {append({a, b, c}), "S = append(" + ld("app_a", a) + ", " + ld("app_b", b) +
                                           ", " + ld("app_c", c) + ");"};
    cs["select"] = {selectOutputs(selectInputs(append({a, b, c}), {4, 0, 2}), {1, 4}),
                    "S = append(ld('app_a'), ld('app_b'), ld('app_c')); S = S([2 5], [5 1 3]);"};
  }
  // General interconnection: 3 blocks with feedthrough, loops through all of them, a matrix
  // link, direct input -> output paths; reference u_b = G y_b + H r, y = Hy y_b + Hr r built
  // as feedback(append(...), G, +1) in Octave.
  {
    StateSpace b1 = test::randomSystem(rng, 4, 3, 2, "b1"),
               b2 = test::randomSystem(rng, 3, 2, 3, "b2"),
               b3 = staticGain(test::randomMatrix(rng, 2, 2, 0.6), "b3");
    Interconnection ic;
    ic.addBlock(b1, "B1");
    ic.addBlock(b2, "B2");
    ic.addBlock(b3, "B3");
    const int mb = 7, pb = 7, m = 2, p = 3;
    MatrixXd G = MatrixXd::Zero(mb, pb), H = MatrixXd::Zero(mb, m), Hy = MatrixXd::Zero(p, pb),
             Hr = MatrixXd::Zero(p, m);
    std::uniform_real_distribution<double> u(-0.8, 0.8);
    const int inOff[3] = {0, 3, 5}, outOff[3] = {0, 2, 5};
    auto link = [&](int fb, int fo, int tb, int ti) {
      const double g = u(rng);
      ic.connect(fb, fo, tb, ti, g);
      G(inOff[tb] + ti, outOff[fb] + fo) += g;
    };
    link(0, 0, 1, 0);
    link(0, 1, 1, 1);
    link(1, 2, 0, 2);
    link(1, 0, 2, 1);
    link(2, 0, 0, 0);
    link(0, 0, 0, 1);  // self loop
    link(1, 2, 0, 2);  // summed onto the same input
    // B2 outputs -> B1 inputs 0..1 through a 2x3 matrix
    MatrixXd M = test::randomMatrix(rng, 2, 3, 0.4);
    ic.connectMatrix(1, {0, 1, 2}, 0, {0, 1}, M);
    G.block(0, 2, 2, 3) += M;
    for (int k = 0; k < m; ++k) ic.addInput({});
    ic.feedInput(0, 0, 0, 1.5);
    H(0, 0) += 1.5;
    ic.feedInput(1, 2, 0, -0.7);
    H(5, 1) += -0.7;
    ic.feedInputMatrix({0, 1}, 1, {1, 0}, MatrixXd{{0.3, 0.2}, {-0.1, 0.5}});
    H(4, 0) += 0.3;
    H(4, 1) += 0.2;
    H(3, 0) += -0.1;
    H(3, 1) += 0.5;
    ic.addOutput({}, 0, 1, 2.0);
    Hy(0, 1) += 2.0;
    ic.addOutput({}, 2, 1);
    Hy(1, 6) += 1.0;
    ic.addOutputFromInput({}, 1, 0.25);
    Hr(2, 1) += 0.25;
    ic.feedOutput(2, 1, 1, -1.0);
    Hy(2, 3) += -1.0;
    ic.feedOutputFromInput(0, 0, 0.1);
    Hr(0, 0) += 0.1;
    cs["interconnect"] = {ic.build("random diagram"),
                          "Sb = append(" + ld("ic_b1", b1) + ", " + ld("ic_b2", b2) + ", " +
                              ld("ic_b3", b3) + ");\n" + "CL = feedback(Sb, " + ldm("ic_G", G) +
                              ", +1);\n" + "S = ss(" + ldm("ic_Hy", Hy) + ") * CL * ss(" +
                              ldm("ic_H", H) + ") + ss(" + ldm("ic_Hr", Hr) + ");"};
  }
  // TF realisation against Octave's tf -> ss.
  {
    TransferFunction t{{0.0, 2.0, -1.0, 3.0, 0.5}, {2.0, 3.0, 7.0, 4.0, 1.5}};
    cs["tf_biproper"] = {realize(t, "T"), "S = tf([2 -1 3 0.5], [2 3 7 4 1.5]);"};
    TransferFunction l{{400.0}, {1.0, 28.0, 400.0}};
    cs["tf_rolloff"] = {realize(l, "MRO"), "S = tf(400, [1 28 400]);"};
  }
  // The documented TF dataset.
  {
    Diagnostics diag;
    InpFile f = parseInpText(
        test::inpBlocks(test::sourceDir() + "/docs/file-formats/transfer-functions.md")[0],
        "doc.Inp", diag);
    StateSpace s;
    if (!f.datasets.empty()) buildTransferFunctionSystem(f.datasets[0], s, diag);
    cs["tf_dataset"] = {
        s,
        "MQHP = tf([1 0], [1 0.2]); MNZ = tf(1, [0.5 1]); MRO = tf(400, [1 28 400]); I = tf(1, [1 0]);\n"
        "S = ss(MRO * [0.24 + 0.00696 * I, 1 - 0.5 * MQHP, 0.002 * MNZ]);"};
  }
  // The documented closed-loop interconnection, referenced with explicit G, H, Hy matrices.
  {
    const QdrFile qdr = test::exampleSystems();
    Diagnostics diag;
    InpFile f = parseInpText(
        test::inpBlocks(test::sourceDir() + "/docs/file-formats/interconnection.md")[0], "doc.Inp",
        diag);
    StateSpace s;
    if (!f.datasets.empty()) buildInterconnectedSystem(f.datasets[0], qdr, s, diag);
    const StateSpace& veh = *qdr.findSystem(test::kVehicleTitle);
    const StateSpace& act = *qdr.findSystem(test::kActuatorTitle);
    const StateSpace& fcs = *qdr.findSystem(test::kFcsTitle);
    const MatrixXd& K = qdr.findMatrix("ThVC")->value;
    // Octave indices are 1-based; veh in 1-43, act in 44-85, fcs in 86-93; veh out 1-28,
    // act out 29-70, fcs out 71-73.
    std::string o =
        "Sb = append(" + ld("cl_veh", veh) + ", " + ld("cl_act", act) + ", " + ld("cl_fcs", fcs) +
        ");\n" + "K = " + ldm("cl_K", K) + ";\n" +
        "G = zeros(93, 73); H = zeros(93, 4); Hy = zeros(16, 73);\n"
        "G(44:67, 71:73) = K;\n"
        "G(1:18, 29:46) = eye(18); G(19:24, 65:70) = eye(6); G(25:42, 47:64) = eye(18);\n"
        "G(68:85, 11:28) = eye(18);\n"
        "G(86:88, 4:6) = -eye(3); G(89:91, 1:3) = eye(3); G(92:93, 9:10) = eye(2);\n"
        "H(86:88, 1:3) = eye(3); H(43, 4) = 1;\n"
        "Hy(1:3, 4:6) = eye(3); Hy(4:6, 1:3) = eye(3); Hy(7:10, 7:10) = eye(4);\n"
        "Hy(11, 29) = 1; Hy(12, 37) = 1; Hy(13, 38) = 1; Hy(14, 46) = 1; Hy(15, 65) = 1; Hy(16, 70) = 1;\n"
        "S = ss(Hy) * feedback(Sb, G, +1) * ss(H);";
    cs["closed_loop_dataset"] = {s, o};
  }
}

}  // namespace

class TestLinearOctave : public QObject, private OctaveOracle {
  Q_OBJECT
 private slots:
  void initTestCase() { runOracle(); }
  void series();
  void parallel();
  void feedbackNegativeWithAlgebraicLoop();
  void feedbackPositive();
  void feedbackStaticGain();
  void append();
  void selectInputsOutputs();
  void generalInterconnection();
  void transferFunctionBiproper();
  void transferFunctionRollOff();
  void transferFunctionDatasetPitchFcs();
  void closedLoopDataset();
};

void TestLinearOctave::series() { compare("series"); }
void TestLinearOctave::parallel() { compare("parallel"); }
void TestLinearOctave::feedbackNegativeWithAlgebraicLoop() { compare("feedback_neg"); }
void TestLinearOctave::feedbackPositive() { compare("feedback_pos"); }
void TestLinearOctave::feedbackStaticGain() { compare("feedback_K"); }
void TestLinearOctave::append() { compare("append"); }
void TestLinearOctave::selectInputsOutputs() { compare("select"); }
void TestLinearOctave::generalInterconnection() { compare("interconnect"); }
void TestLinearOctave::transferFunctionBiproper() { compare("tf_biproper"); }
void TestLinearOctave::transferFunctionRollOff() { compare("tf_rolloff"); }
void TestLinearOctave::transferFunctionDatasetPitchFcs() {
  MAXQ_VERIFY_EQ(cases().at("tf_dataset").mine.nstates(), 5);
  compare("tf_dataset", 1e-9, true);  // Octave's 3-column tf -> ss has 13 states
}
void TestLinearOctave::closedLoopDataset() {
  MAXQ_VERIFY_EQ(cases().at("closed_loop_dataset").mine.nstates(), 38);
  compare("closed_loop_dataset", 1e-8);
}

QTEST_GUILESS_MAIN(TestLinearOctave)
#include "test_linear_octave.moc"
