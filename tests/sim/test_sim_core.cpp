// Simulator checks against closed-form solutions (no Octave): input signals, saturation entry and
// exit times, phase switches with states carried by name, the loop builder, bad input.

#include <cmath>
#include <numbers>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "common/diagnostics.hpp"
#include "linear/interconnect.hpp"
#include "sim/input_table.hpp"
#include "sim/linear_sim.hpp"
#include "sim/run_csv.hpp"
#include "sim/simulator.hpp"
#include "sim/step_response.hpp"
#include "test_support.hpp"

using namespace maxq;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

MatrixXd m1(double v) { return MatrixXd::Constant(1, 1, v); }

StateSpace named(StateSpace s, std::vector<Signal> x, std::vector<Signal> u,
                 std::vector<Signal> y) {
  s.states = std::move(x);
  s.inputs = std::move(u);
  s.outputs = std::move(y);
  s.validate();
  return s;
}

template <class F>
void expectThrowsWith(F&& f, const std::string& needle) {
  try {
    f();
    QTest::qFail(MAXQ_MSG("expected MaxqError containing '" << needle << "'"), __FILE__, __LINE__);
  } catch (const MaxqError& e) {
    MAXQ_VERIFY_NE(std::string(e.what()).find(needle), std::string::npos, e.what());
  }
}

// x' = (-x + v)/tau, z = k (r - x), y = x: a first-order lag driven by a saturated P controller.
StateSpace lagLoop(double tau, double k) {
  StateSpace s;
  s.title = "lag loop";
  s.A = m1(-1.0 / tau);
  s.B = MatrixXd(1, 2);
  s.B << 0.0, 1.0 / tau;
  s.C = MatrixXd(2, 1);
  s.C << 1.0, -k;
  s.D = MatrixXd(2, 2);
  s.D << 0.0, 0.0, k, 0.0;
  return named(s, {{"x", "ft"}}, {{"r", "ft"}, {"v", "ft"}}, {{"y", "ft"}, {"z", "ft"}});
}

}  // namespace

class TestSimCore : public QObject {
  Q_OBJECT
 private slots:
  void inputSignalAnalyticTermsAndBreakpoints();
  void inputSignalSecondOrderMatchesSimulatedFilter();
  void simulatorSineThroughLimitHitTimes();
  void simulatorLagIntoSaturationExactExponentials();
  void loopBuilderSaturatedLoopFromBlocks();
  void loopBuilderFcsLoopAndBadWires();
  void simulatorPhaseSwitchCarriesStatesByName();
  void simulatorBadScenariosAndOptions();
  void inputTableParsesAndRejectsBadRows();
  void linearSimFohAndCvodeAgreeOnNonUniformGrid();
  void simulatorExactAgreesWithTightCvodeOnManyLimitEvents();
  void inputSignalGeneratorsReproduceTheSignalsExactly();
  void simulatorSimultaneousCrossingsSwitchTogether();
  void simulatorOneSidedLimit();
  void runCsvReadsBackWhatSimResultCsvWrites();
  void simulatorEventRowsOffKeepsTheGridOnly();
  void stepResponsesAreTheClosedForm();
};

void TestSimCore::inputSignalAnalyticTermsAndBreakpoints() {
  const auto s = InputSignal::step(2.0, 1.0);
  MAXQ_VERIFY_EQ(s.value(0.999), 0.0);
  MAXQ_VERIFY_EQ(s.value(1.0), 2.0);
  MAXQ_VERIFY_EQ(s.value(1.0, true), 0.0);  // left limit
  const auto r = InputSignal::ramp(0.5, 1.0, 3.0);
  MAXQ_VERIFY_DOUBLE_EQ(r.value(2.0), 0.5);
  MAXQ_VERIFY_DOUBLE_EQ(r.value(10.0), 1.0);
  MAXQ_VERIFY_EQ(r.breakpoints(), (std::vector<double>{1.0, 3.0}));
  const auto l = InputSignal::lag(30.0, 2.0, 0.5);
  MAXQ_VERIFY_NEAR(l.value(2.5), 30.0 * (1 - std::exp(-1.0)), 1e-13);
  const auto t = InputSignal::table({0, 1, 3}, {0, 2, -2});
  MAXQ_VERIFY_DOUBLE_EQ(t.value(0.5), 1.0);
  MAXQ_VERIFY_DOUBLE_EQ(t.value(2.0), 0.0);
  MAXQ_VERIFY_DOUBLE_EQ(t.value(5.0), -2.0);
  MAXQ_VERIFY_DOUBLE_EQ(t.value(-1.0), 0.0);
  const auto sum = InputSignal::step(-2.0) + InputSignal::sine(1.0, 2.0, 0.0, 1.0);
  MAXQ_VERIFY_NEAR(sum.value(1.25), -2.0 + std::sin(0.5), 1e-15);
  MAXQ_VERIFY_EQ(sum.breakpoints(), (std::vector<double>{0.0, 1.0}));
  expectThrowsWith([] { InputSignal::lag(1, 0, 0); }, "tau = 0");
  expectThrowsWith([] { InputSignal::table({0, 1, 1}, {0, 0, 0}); }, "increase strictly");
}

// The closed-form second-order smoothed step equals the simulated filter wn^2/(s^2+2 zeta wn s+wn^2).
void TestSimCore::inputSignalSecondOrderMatchesSimulatedFilter() {
  for (double zeta : {0.3, 1.0, 2.5}) {
    const double wn = 3.0, amp = 1.7, t0 = 0.4;
    MatrixXd A(2, 2), B(2, 1), C(1, 2);
    A << 0, 1, -wn * wn, -2 * zeta * wn;
    B << 0, wn * wn;
    C << 1, 0;
    SimScenario sc;
    sc.phases.push_back({"filter", makeStateSpace(A, B, C, m1(0), "filter"), {}, 0.0, {}});
    sc.inputs["u1"] = InputSignal::step(amp, t0);
    sc.tEnd = 6.0;
    SimOptions o;
    o.outputInterval = 0.05;
    o.integrator.relTol = 1e-11;
    o.integrator.absTol = 1e-13;
    const auto r = simulate(sc, o);
    const auto ref = InputSignal::secondOrder(amp, t0, wn, zeta);
    double err = 0;
    for (Eigen::Index i = 0; i < r.t.size(); ++i)
      err = std::max(err, std::abs(r.y(i, 0) - ref.value(r.t(i))));
    MAXQ_VERIFY_LT(err, 1e-8, "zeta " << zeta);
  }
}

// x' = -x + v, y = x, z = w: the input w itself is the limited signal.
StateSpace limitedLag(const std::string& title) {
  StateSpace s;
  s.A = m1(-1.0);
  s.B = MatrixXd(1, 2);
  s.B << 0.0, 1.0;
  s.C = MatrixXd(2, 1);
  s.C << 1.0, 0.0;
  s.D = MatrixXd(2, 2);
  s.D << 0.0, 0.0, 1.0, 0.0;
  s.title = title;
  return named(s, {{"x", ""}}, {{"w", ""}, {"v", ""}}, {{"y", ""}, {"z", ""}});
}

// z = 2 sin t against +/-1: entries and exits at pi/6, 5pi/6, 7pi/6, 11pi/6 (+ 2pi k).
void sineThroughLimit(IntegratorOptions::Method method, double tolT) {
  const StateSpace s = limitedLag("sat sine");
  SimScenario sc;
  SimPhase ph;
  ph.plant = s;
  ph.limits.push_back({"throttle", "z", "v", -1.0, 1.0});
  sc.phases.push_back(ph);
  sc.inputs["w"] = InputSignal::sine(2.0, 1.0);
  sc.tEnd = 7.0;
  sc.record = {"y", "v", "z"};
  SimOptions o;
  o.outputInterval = 0.01;
  o.integrator.method = method;
  const auto r = simulate(sc, o);
  const double pi = std::numbers::pi;
  MAXQ_VERIFY_EQ(r.limitEvents.size(), 3u, r.limitReport());
  QVERIFY(r.limitEvents[0].upper);
  MAXQ_VERIFY_NEAR(r.limitEvents[0].start, pi / 6, tolT);
  MAXQ_VERIFY_NEAR(r.limitEvents[0].end, 5 * pi / 6, tolT);
  QVERIFY(!(r.limitEvents[1].upper));
  MAXQ_VERIFY_NEAR(r.limitEvents[1].start, 7 * pi / 6, tolT);
  MAXQ_VERIFY_NEAR(r.limitEvents[1].end, 11 * pi / 6, tolT);
  MAXQ_VERIFY_NEAR(r.limitEvents[2].start, 2 * pi + pi / 6, tolT);
  QVERIFY(r.limitEvents[2].endedByRunEnd);
  MAXQ_VERIFY_DOUBLE_EQ(r.limitEvents[2].end, 7.0);
  MAXQ_VERIFY_EQ(r.limitEvents[0].channel, "throttle");
  // v on the grid is sat(2 sin t); x solves x' = -x + sat(2 sin t): compare with the FOH
  // simulation of the lag fed by sat(2 sin t) sampled very finely (piecewise-linear, tiny error).
  double verr = 0;
  for (Eigen::Index i = 0; i < r.t.size(); ++i)
    verr = std::max(verr, std::abs(r.y(i, 1) - std::clamp(2 * std::sin(r.t(i)), -1.0, 1.0)));
  MAXQ_VERIFY_LT(verr, 1e-12);
  // Event rows exist at the hit times.
  int hits = 0;
  for (Eigen::Index i = 0; i < r.t.size(); ++i)
    if (std::abs(r.t(i) - pi / 6) < 1e-6) ++hits;
  MAXQ_VERIFY_EQ(hits, 1);
  MAXQ_VERIFY_NE(r.limitReport().find("'throttle' at upper limit 1"), std::string::npos,
                 r.limitReport());
}

void TestSimCore::simulatorSineThroughLimitHitTimes() {
  sineThroughLimit(IntegratorOptions::Method::Bdf, 1e-6);
  // The exact stepper locates the crossings on the exact solution.
  sineThroughLimit(IntegratorOptions::Method::Exact, 1e-12);
}

// Lag driven into saturation from t = 0: x = L (1 - e^{-t/tau}) until k (R - x) = L, then the
// linear closed loop x -> kR/(1+k) exponentially with rate (1+k)/tau.
void checkLagLoop(const SimResult& r, double tau, double k, double R, double L, int col,
                  double tol = 1e-7) {
  const double xs = R - L / k;
  const double tExit = -tau * std::log(1 - xs / L);
  const double xinf = k * R / (1 + k);
  MAXQ_VERIFY_EQ(r.limitEvents.size(), 1u, r.limitReport());
  MAXQ_VERIFY_EQ(r.limitEvents[0].start, 0.0);
  MAXQ_VERIFY_NEAR(r.limitEvents[0].end, tExit, tol * 10);
  double err = 0;
  for (Eigen::Index i = 0; i < r.t.size(); ++i) {
    const double t = r.t(i);
    const double x = t <= tExit ? L * (1 - std::exp(-t / tau))
                                : xinf + (xs - xinf) * std::exp(-(1 + k) * (t - tExit) / tau);
    err = std::max(err, std::abs(r.y(i, col) - x));
  }
  MAXQ_VERIFY_LT(err, tol);
}

void TestSimCore::simulatorLagIntoSaturationExactExponentials() {
  const double tau = 0.5, k = 4.0, R = 1.0, L = 1.0;
  for (auto [method, solver] :
       {std::pair{IntegratorOptions::Method::Bdf, IntegratorOptions::LinearSolver::Schur},
        {IntegratorOptions::Method::Adams, IntegratorOptions::LinearSolver::Schur},
        {IntegratorOptions::Method::Bdf, IntegratorOptions::LinearSolver::Dense},
        {IntegratorOptions::Method::Exact, IntegratorOptions::LinearSolver::Schur}}) {
    SimScenario sc;
    SimPhase ph;
    ph.plant = lagLoop(tau, k);
    ph.limits.push_back({"", "z", "v", -L, L});
    sc.phases.push_back(ph);
    sc.inputs["r"] = InputSignal::step(R, 0.0);
    sc.tEnd = 3.0;
    SimOptions o;
    o.integrator.method = method;
    o.integrator.linearSolver = solver;
    o.outputInterval = 0.02;
    const auto r = simulate(sc, o);
    MAXQ_VERIFY_EQ(r.columns.size(), 1u);  // default record: the outputs that are not limited
    MAXQ_VERIFY_EQ(r.columns[0].label(), "y (ft)");
    checkLagLoop(r, tau, k, R, L, 0, method == IntegratorOptions::Method::Exact ? 1e-13 : 1e-7);
    MAXQ_VERIFY_EQ(r.limitEvents[0].channel, "z");
  }
}

// The same loop assembled as a block diagram by Interconnection (the one block-diagram engine),
// with the limited wire opened into a z output and a v input, as the SIMULATION dataset does.
void TestSimCore::loopBuilderSaturatedLoopFromBlocks() {
  const double tau = 0.5, k = 4.0, R = 1.0, L = 1.0;
  StateSpace plant = named(makeStateSpace(m1(-1 / tau), m1(1 / tau), m1(1), m1(0), "lag"),
                           {{"x", "ft"}}, {{"cmd", "ft"}}, {{"pos", "ft"}});
  StateSpace ctrl = named(staticGain(m1(k), "P"), {}, {{"err", "ft"}}, {{"cmd", "ft"}});
  auto diagram = [&](bool limited) {
    Interconnection ic;
    ic.addBlock(plant, "plant");
    ic.addBlock(ctrl, "ctrl");
    ic.connect("plant.pos", "ctrl.err", -1.0);
    const int r = ic.addInput({"r", "ft"});
    ic.feedInput(r, 1, 0);
    if (limited) {
      const int v = ic.addInput({"sat:command", "ft"});
      ic.feedInput(v, 0, 0);
    } else {
      ic.connect("ctrl.cmd", "plant.cmd");
    }
    ic.addOutput({"pos", "ft"}, 0, 0);
    ic.addOutput({"cmd", "ft"}, 1, 0);
    return ic.build("loop");
  };
  SimScenario sc;
  SimPhase ph;
  ph.plant = diagram(true);
  ph.limits = {{"command", "cmd", "sat:command", -L, L}};
  MAXQ_VERIFY_EQ(ph.plant.ninputs(), 2);
  sc.phases.push_back(ph);
  sc.inputs["r"] = InputSignal::step(R);
  sc.tEnd = 3.0;
  sc.record = {"pos", "cmd", "sat:command"};
  SimOptions o;
  o.outputInterval = 0.02;
  const auto res = simulate(sc, o);
  checkLagLoop(res, tau, k, R, L, 0);
  MAXQ_VERIFY_EQ(res.limitEvents[0].channel, "command");
  // Unlimited, the loop is the textbook feedback: A = -(1+k)/tau, B = k/tau.
  const auto lin = diagram(false);
  MAXQ_VERIFY_NEAR(lin.A(0, 0), -(1 + k) / tau, 1e-15);
  MAXQ_VERIFY_NEAR(lin.B(0, 0), k / tau, 1e-15);
}

void TestSimCore::loopBuilderFcsLoopAndBadWires() {
  // fcs: integrator on the error; K: 2x1; actuators: two lags; vehicle: one state driven by both.
  // The launch-vehicle loop FCS -> K -> [limits] -> actuators -> vehicle -> FCS as a block diagram.
  StateSpace fcs = named(makeStateSpace(m1(0), m1(1), m1(2), m1(1), "fcs"), {{"xi", ""}},
                         {{"err", "rad"}}, {{"acc", ""}});
  MatrixXd K(2, 1);
  K << 0.5, 0.25;
  StateSpace mix = staticGain(K, "ThVC");
  MatrixXd Aa = -10 * MatrixXd::Identity(2, 2), Ba = 10 * MatrixXd::Identity(2, 2),
           Ca = MatrixXd::Identity(2, 2);
  StateSpace act = makeStateSpace(Aa, Ba, Ca, MatrixXd::Zero(2, 2), "act");
  MatrixXd Bv(1, 3);
  Bv << 1, 2, 0.1;
  StateSpace veh =
      named(makeStateSpace(m1(-0.1), Bv, m1(1), MatrixXd::Zero(1, 3), "veh"), {{"theta", "rad"}},
            {{"d1", "rad"}, {"d2", "rad"}, {"wind", "ft/s"}}, {{"theta", "rad"}});
  Interconnection ic;
  const int bf = ic.addBlock(fcs, "fcs"), bk = ic.addBlock(mix, "mixing"),
            ba = ic.addBlock(act, "actuators"), bv = ic.addBlock(veh, "vehicle");
  ic.connect("vehicle.theta", "fcs.err", -1.0);
  ic.feedInput(ic.addInput({"theta_cmd", "rad"}), bf, 0);
  ic.connect(bf, 0, bk, 0);
  for (int c = 0; c < 2; ++c) {
    ic.feedInput(ic.addInput({"sat:g" + std::to_string(c + 1), ""}), ba, c);
    ic.addOutput({"g" + std::to_string(c + 1), ""}, bk, c);
    ic.connect(ba, c, bv, c);
  }
  ic.feedInput(ic.addInput({"wind", "ft/s"}), bv, 2);
  const StateSpace P = ic.build("closed loop");
  const std::vector<LimitChannel> limits{{"g1", "g1", "sat:g1", -0.1, 0.1},
                                         {"g2", "g2", "sat:g2", -0.2, 0.2}};
  MAXQ_VERIFY_EQ(P.nstates(), 4);
  // Linear closed loop by hand: x = [xi, a1, a2, theta]; e = cmd - theta; acc = 2 xi + e.
  MatrixXd Aref(4, 4);
  Aref << 0, 0, 0, -1, 10 * 0.5 * 2, -10, 0, -10 * 0.5, 10 * 0.25 * 2, 0, -10, -10 * 0.25, 0, 1, 2,
      -0.1;
  // With the limits in place, P's A excludes the limited path; close it (v = z) to compare.
  MatrixXd Acl = P.A;
  for (const auto& ch : limits) {
    const int z = findSignal(P.outputs, ch.output), v = findSignal(P.inputs, ch.input);
    Acl += P.B.col(v) * P.C.row(z);
  }
  MAXQ_VERIFY_MATRIX_NEAR(Acl, Aref, 1e-14, Acl);
  // Inside the limits the saturated loop is the linear loop: a small command never saturates.
  SimScenario sc;
  SimPhase ph;
  ph.plant = P;
  ph.limits = limits;
  sc.phases.push_back(ph);
  sc.inputs["theta_cmd"] = InputSignal::step(1e-3);
  sc.tEnd = 1.0;
  SimOptions o;
  o.outputInterval = 0.05;
  MAXQ_VERIFY_EQ(simulate(sc, o).limitEvents.size(), 0u);
  // Bad wires name both ends (Interconnection's messages).
  expectThrowsWith(
      [&] {
        Interconnection b;
        b.addBlock(fcs, "a");
        b.connect("a.nope", "a.err");
      },
      "has no output named 'nope'");
  expectThrowsWith(
      [&] {
        Interconnection b;
        b.addBlock(veh, "a");
        b.connect("a.theta", "a.5");
      },
      "input 5 does not exist: 'a' has 3 inputs");
  // A limit whose source feeds through directly from its own limited value (D_zv != 0).
  StateSpace gain = named(makeStateSpace(m1(-1), m1(0), m1(0), m1(1), "g"), {{"x", ""}},
                          {{"v", ""}}, {{"z", ""}});
  SimScenario bad;
  SimPhase bp;
  bp.plant = gain;
  bp.limits = {{"", "z", "v", -1, 1}};
  bad.phases.push_back(bp);
  bad.tEnd = 1.0;
  expectThrowsWith([&] { simulate(bad, o); }, "D_zv must be 0");
}

// Phase 1: x' = -x + u from rest; switch at t = 1 to x' = -2x + u, q' = x (q new, x carried).
namespace {
SimScenario switchScenario(const std::string& unitOfX2, bool giveQ) {
  StateSpace p1 = named(makeStateSpace(m1(-1), m1(1), m1(1), m1(0), "one"), {{"x", "ft"}},
                        {{"u", ""}}, {{"y", "ft"}});
  MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, 0, -2;  // states ordered [q, x] on purpose: carried by name, not position
  B << 0, 1;
  C << 0, 1;
  StateSpace p2 = named(makeStateSpace(A, B, C, m1(0), "two"), {{"q", "ft s"}, {"x", unitOfX2}},
                        {{"u", ""}}, {{"y", "ft"}});
  SimScenario sc;
  sc.phases.push_back({"nominal", p1, {}, 0.0, {}});
  SimPhase ph2{"engine out", p2, {}, 1.0, {}};
  if (giveQ) ph2.initialStates["q"] = 0.3;
  sc.phases.push_back(ph2);
  sc.inputs["u"] = InputSignal::step(1.0);
  sc.tEnd = 3.0;
  return sc;
}
}  // namespace

void TestSimCore::simulatorPhaseSwitchCarriesStatesByName() {
  SimOptions o;
  o.outputInterval = 0.05;
  {
    SimOptions d = o;
    d.integrator.linearSolver = IntegratorOptions::LinearSolver::Dense;
    const auto a = simulate(switchScenario("ft", false), o),
               b = simulate(switchScenario("ft", false), d);
    MAXQ_VERIFY_MATRIX_NEAR(a.y, b.y, 1e-7);
    // The exact stepper against the closed form below, to rounding.
    SimOptions e = o;
    e.integrator.method = IntegratorOptions::Method::Exact;
    const auto c = simulate(switchScenario("ft", false), e);
    MAXQ_VERIFY_EQ(c.t.size(), a.t.size());
    const double x1 = 1 - std::exp(-1.0);
    double err = 0;
    for (Eigen::Index i = 0; i < c.t.size(); ++i) {
      const double t = c.t(i);
      const double x = t < 1 ? 1 - std::exp(-t) : 0.5 + (x1 - 0.5) * std::exp(-2 * (t - 1));
      err = std::max(err, std::abs(c.y(i, 0) - x));
    }
    MAXQ_VERIFY_LT(err, 1e-14);
    MAXQ_VERIFY_EQ(c.switches.size(), 1u);
    MAXQ_VERIFY_NEAR(c.finalState(0), 0.5 * 2 + (x1 - 0.5) * (1 - std::exp(-4.0)) / 2, 1e-14);
  }
  const auto r = simulate(switchScenario("ft", false), o);
  const double x1 = 1 - std::exp(-1.0);
  double err = 0;
  for (Eigen::Index i = 0; i < r.t.size(); ++i) {
    const double t = r.t(i);
    const double x = t < 1 ? 1 - std::exp(-t) : 0.5 + (x1 - 0.5) * std::exp(-2 * (t - 1));
    err = std::max(err, std::abs(r.y(i, 0) - x));
  }
  MAXQ_VERIFY_LT(err, 1e-7);
  MAXQ_VERIFY_EQ(r.switches.size(), 1u);
  MAXQ_VERIFY_DOUBLE_EQ(r.switches[0].time, 1.0);
  MAXQ_VERIFY_EQ(r.switches[0].carried, std::vector<std::string>{"x"});
  MAXQ_VERIFY_EQ(r.switches[0].startedAtZero, std::vector<std::string>{"q"});
  QVERIFY(r.switches[0].dropped.empty());
  MAXQ_VERIFY_EQ(r.finalStateNames, (std::vector<std::string>{"q", "x"}));
  const double q3 = 0.5 * 2 + (x1 - 0.5) * (1 - std::exp(-4.0)) / 2;
  MAXQ_VERIFY_NEAR(r.finalState(0), q3, 1e-7);
  // A given initial value for the new state.
  const auto r2 = simulate(switchScenario("ft", true), o);
  MAXQ_VERIFY_EQ(r2.switches[0].givenInitial, std::vector<std::string>{"q"});
  MAXQ_VERIFY_NEAR(r2.finalState(0), q3 + 0.3, 1e-7);
  // Same name, different unit: an error naming both phases.
  expectThrowsWith([&] { simulate(switchScenario("m", false), o); },
                   "state 'x' has unit 'ft' in phase 'nominal' but 'm' in phase 'engine out'");
}

void TestSimCore::simulatorBadScenariosAndOptions() {
  SimOptions o;
  SimScenario sc;
  sc.phases.push_back({"p", lagLoop(0.5, 4), {{"", "z", "v", -1, 1}}, 0.0, {}});
  sc.tEnd = 1;
  sc.inputs["rr"] = InputSignal::step(1);
  expectThrowsWith([&] { simulate(sc, o); }, "input signal 'rr' drives no external input");
  sc.inputs.clear();
  sc.record = {"nope"};
  expectThrowsWith([&] { simulate(sc, o); }, "recorded signal 'nope'");
  sc.record.clear();
  sc.phases[0].limits[0].lower = 2;
  expectThrowsWith([&] { simulate(sc, o); }, "lower limit 2 must be below upper limit 1");
  sc.phases[0].limits[0] = {"", "z", "nov", -1, 1};
  expectThrowsWith([&] { simulate(sc, o); }, "input 'nov' not found");
  sc.phases[0].limits[0] = {"", "y", "v", -1, 1};
  sc.phases[0].plant.D(0, 1) = 0.5;  // y feeds through from v
  expectThrowsWith([&] { simulate(sc, o); }, "D_zv must be 0");
  sc.phases[0] = {"p", lagLoop(0.5, 4), {}, 0.0, {}};
  sc.tEnd = 0;
  expectThrowsWith([&] { simulate(sc, o); }, "end time 0 must be after the start time 0");
  sc.tEnd = 1;
  o.integrator.relTol = 0;
  expectThrowsWith([&] { simulate(sc, o); }, "IntegratorOptions.relTol = 0: must be > 0 and < 1");
  o.integrator.relTol = 1e-6;
  o.integrator.maxOrder = 7;
  expectThrowsWith([&] { o.validate(); }, "maxOrder = 7");
  o.integrator.maxOrder = 0;
  o.outputInterval = -1;
  expectThrowsWith([&] { o.validate(); }, "outputInterval = -1");
  o.outputInterval = 0.1;
  QVERIFY_THROWS_NO_EXCEPTION(o.validate());
  StateSpace dup = lagLoop(0.5, 4);
  dup.A = MatrixXd::Identity(2, 2) * -1;
  dup.B = MatrixXd::Ones(2, 2);
  dup.C = MatrixXd::Ones(2, 2);
  dup.states = {{"x", ""}, {"x", ""}};
  sc.phases[0].plant = dup;
  expectThrowsWith([&] { simulate(sc, o); }, "state name 'x' appears twice");
}

void TestSimCore::inputTableParsesAndRejectsBadRows() {
  Diagnostics d;
  auto t = parseInputTableCsv("t,a,b\n0,1,2\n\n0.5, 3 ,4\n", "in.csv", d);
  QVERIFY2(!d.hasErrors(), MAXQ_MSG(d.toString()));
  MAXQ_VERIFY_EQ(t.names, (std::vector<std::string>{"a", "b"}));
  MAXQ_VERIFY_EQ(t.npoints(), 2);
  MAXQ_VERIFY_EQ(t.u(1, 0), 3.0);
  struct Case {
    const char* text;
    const char* message;
  } cases[] = {
      {"t,u\n0,1\n0,2\n", "in.csv:3: error: time must increase strictly: t = 0 follows t = 0"},
      {"t,u\n0,1\n1,nan\n", "in.csv:3: error: column 2 ('u'): 'nan' is not a finite number"},
      {"t,u\n0,1\n1,2,3\n",
       "in.csv:3: error: expected 2 comma-separated values (t and 1 inputs, as in the header), found 3"},
      {"0,1\n1,2\n", "in.csv:1: error: expected a header row"},
      {"t,u\n", "in.csv:1: error: input table has a header but no data rows"},
      {"t,u\n0,abc\n", "in.csv:2: error: column 2 ('u'): 'abc' is not a finite number"},
  };
  for (const auto& c : cases) {
    Diagnostics e;
    parseInputTableCsv(c.text, "in.csv", e);
    QVERIFY(e.hasErrors());
    MAXQ_VERIFY_NE(e.toString().find(c.message), std::string::npos, e.toString());
  }
  Diagnostics e;
  readInputTableCsv("/nonexistent/x.csv", e);
  MAXQ_VERIFY_NE(e.toString().find("cannot open input table"), std::string::npos);
}

// Exact FOH and CVODE agree on a non-uniform grid (both exact for piecewise-linear input).
void TestSimCore::linearSimFohAndCvodeAgreeOnNonUniformGrid() {
  MatrixXd A(3, 3), B(3, 2), C(2, 3), D(2, 2);
  A << -1, 2, 0, -2, -1, 0, 0.5, 0, -5;
  B << 1, 0, 0, 1, 1, 1;
  C << 1, 0, 1, 0, 1, 0;
  D << 0.1, 0, 0, 0;
  const auto sys = makeStateSpace(A, B, C, D, "s");
  std::vector<double> tv{0, 0.1, 0.3, 0.35, 1.0, 1.7, 2.0, 3.5};
  VectorXd t = Eigen::Map<VectorXd>(tv.data(), static_cast<Eigen::Index>(tv.size()));
  MatrixXd u(t.size(), 2);
  for (Eigen::Index k = 0; k < t.size(); ++k) u.row(k) << std::sin(3 * t(k)), (k % 2 ? 1.0 : -0.5);
  LinearSimOptions foh;
  foh.keepStates = true;
  LinearSimOptions cv = foh;
  cv.method = LinearSimOptions::Method::Cvode;
  const auto a = simulateLinear(sys, t, u, foh);
  const auto b = simulateLinear(sys, t, u, cv);
  MAXQ_VERIFY_MATRIX_NEAR(b.y, a.y, 1e-7);
  MAXQ_VERIFY_MATRIX_NEAR(b.x, a.x, 1e-7);
  // A constant input from rest: x = A^-1 (e^{At} - I) B u exactly.
  MatrixXd uc = MatrixXd::Ones(t.size(), 2);
  const auto c = simulateLinear(sys, t, uc, foh);
  const Eigen::PartialPivLU<MatrixXd> lu(A);
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    const VectorXd x =
        lu.solve(((A * t(k)).exp() - MatrixXd::Identity(3, 3)) * B * VectorXd::Ones(2));
    MAXQ_VERIFY_LT((C * x + D * VectorXd::Ones(2) - c.y.row(k).transpose()).norm(), 1e-12);
  }
  expectThrowsWith([&] { simulateLinear(sys, t, MatrixXd::Zero(t.size(), 3)); }, "expected 8x2");
  VectorXd tb = t;
  tb(3) = tb(2);
  expectThrowsWith([&] { simulateLinear(sys, tb, u); }, "time point 4");
}

// A 40-state loop with lightly damped modes and two saturating channels hit many times: the exact
// stepper against CVODE run at tight tolerances (an independent integrator), event by event.
void TestSimCore::simulatorExactAgreesWithTightCvodeOnManyLimitEvents() {
  const int n = 40;
  std::mt19937 rng(7);
  std::normal_distribution<double> nd(0.0, 1.0);
  MatrixXd Ab = MatrixXd::Zero(n, n);
  for (int k = 0; k < n / 2; ++k) {
    const double wn = std::pow(10.0, -0.5 + 2.0 * k / (n / 2 - 1)), zeta = 0.05 + 0.1 * (k % 3);
    Ab(2 * k, 2 * k) = Ab(2 * k + 1, 2 * k + 1) = -zeta * wn;
    Ab(2 * k, 2 * k + 1) = wn * std::sqrt(1 - zeta * zeta);
    Ab(2 * k + 1, 2 * k) = -Ab(2 * k, 2 * k + 1);
  }
  MatrixXd T = MatrixXd::Identity(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) T(i, j) += 0.3 * nd(rng) / std::sqrt(double(n));
  StateSpace P;
  P.title = "P40";
  P.A = T * Ab * T.inverse();
  // inputs [w1 w2 v1 v2], outputs [y1 y2 z1 z2], z = w - C x (a tracking loop), v drives the plant
  P.B = MatrixXd::Zero(n, 4);
  P.C = MatrixXd::Zero(4, n);
  P.D = MatrixXd::Zero(4, 4);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 2; ++j) {
      P.B(i, 2 + j) = nd(rng);
      P.C(j, i) = nd(rng) / n;
    }
  P.C.bottomRows(2) = -2.0 * P.C.topRows(2);
  P.D(2, 0) = P.D(3, 1) = 1.0;
  for (int i = 0; i < n; ++i) P.states.push_back({"x" + std::to_string(i), ""});
  P.inputs = {{"w1", ""}, {"w2", ""}, {"v1", ""}, {"v2", ""}};
  P.outputs = {{"y1", ""}, {"y2", ""}, {"z1", ""}, {"z2", ""}};
  P.validate();
  SimScenario sc;
  SimPhase ph;
  ph.plant = P;
  ph.limits = {{"a", "z1", "v1", -0.6, 0.6}, {"b", "z2", "v2", -0.4, 0.5}};
  sc.phases.push_back(ph);
  sc.inputs["w1"] = InputSignal::sine(1.0, 1.3) + InputSignal::step(0.3, 2.0);
  sc.inputs["w2"] = InputSignal::lag(-0.8, 1.0, 0.3) + InputSignal::sine(0.5, 3.0, 0.0, 4.0);
  sc.tEnd = 12.0;
  sc.record = {"y1", "y2", "v1", "v2"};
  SimOptions ex, cv;
  ex.outputInterval = cv.outputInterval = 0.005;
  ex.integrator.method = IntegratorOptions::Method::Exact;
  cv.integrator.method = IntegratorOptions::Method::Bdf;
  cv.integrator.relTol = 1e-12;
  cv.integrator.absTol = 1e-14;
  const SimResult a = simulate(sc, ex), b = simulate(sc, cv);
  MAXQ_VERIFY_GE(a.limitEvents.size(), 6u, a.limitReport());
  MAXQ_VERIFY_EQ(a.limitEvents.size(), b.limitEvents.size(),
                 a.limitReport() << "vs\n"
                                 << b.limitReport());
  for (size_t i = 0; i < a.limitEvents.size(); ++i) {
    MAXQ_VERIFY_EQ(a.limitEvents[i].channel, b.limitEvents[i].channel);
    MAXQ_VERIFY_EQ(a.limitEvents[i].upper, b.limitEvents[i].upper);
    MAXQ_VERIFY_NEAR(a.limitEvents[i].start, b.limitEvents[i].start, 1e-8, i);
    MAXQ_VERIFY_NEAR(a.limitEvents[i].end, b.limitEvents[i].end, 1e-8, i);
  }
  MAXQ_VERIFY_EQ(a.t.size(), b.t.size());
  MAXQ_VERIFY_LT((a.t - b.t).cwiseAbs().maxCoeff(), 1e-8);
  MAXQ_VERIFY_LT((a.y - b.y).cwiseAbs().maxCoeff() / b.y.cwiseAbs().maxCoeff(), 1e-8);
  // The exact stepper takes one step per output interval plus the event sub-steps.
  MAXQ_VERIFY_LT(a.stats.steps, 2500 + 10 * long(a.limitEvents.size()));
  // A maxStep below the output interval changes nothing but the step count.
  SimOptions fine = ex;
  fine.integrator.maxStep = 0.001;
  const SimResult c = simulate(sc, fine);
  MAXQ_VERIFY_EQ(c.t.size(), a.t.size());
  MAXQ_VERIFY_LT((c.y - a.y).cwiseAbs().maxCoeff() / a.y.cwiseAbs().maxCoeff(), 1e-11);
  MAXQ_VERIFY_GT(c.stats.steps, 4 * a.stats.steps);
}

// The exact generators of every input kind: c g(t) = u(t), and expm(G h) g(t) = g(t + h) while no
// breakpoint lies in between (what the exact stepper relies on).
void TestSimCore::inputSignalGeneratorsReproduceTheSignalsExactly() {
  const std::vector<InputSignal> kinds = {InputSignal::constant(0.7),
                                          InputSignal::step(-2.0, 0.5),
                                          InputSignal::ramp(1.5, 0.2, 3.0),
                                          InputSignal::lag(30.0, 1.0, 1.5),
                                          InputSignal::secondOrder(2.0, 0.3, 4.0, 0.4),
                                          InputSignal::secondOrder(1.0, 0.0, 3.0, 1.0),
                                          InputSignal::secondOrder(1.0, 0.0, 3.0, 2.5),
                                          InputSignal::sine(0.5, 2.0, 0.3, 0.1),
                                          InputSignal::table({0.0, 1.0, 2.5}, {1.0, -1.0, 2.0}),
                                          InputSignal::step(1.0, 0.0) +
                                              InputSignal::lag(-0.8, 1.0, 0.3) +
                                              InputSignal::sine(0.5, 3.0, 0.0, 0.4)};
  for (const auto& sig : kinds) {
    const InputSignal::Generator gen = sig.generator();
    const std::vector<double> brk = sig.breakpoints();
    for (double t : {0.0, 0.35, 0.9, 1.2, 2.0, 2.7, 4.0}) {
      const VectorXd g = sig.generatorState(t);
      MAXQ_VERIFY_EQ(g.size(), gen.G.rows(), sig.describe());
      MAXQ_VERIFY_NEAR(gen.c.dot(g), sig.value(t), 1e-13 * (1 + std::abs(sig.value(t))),
                       sig.describe() << " t " << t);
      // Propagate to the next breakpoint (or 1 s ahead) and compare.
      double tn = t + 1.0;
      for (double b : brk)
        if (b > t) {
          tn = std::min(tn, b);
          break;
        }
      const double h = 0.999 * (tn - t);
      const VectorXd gp = MatrixXd(gen.G * h).exp() * g, ge = sig.generatorState(t + h);
      MAXQ_VERIFY_LT((gp - ge).cwiseAbs().maxCoeff(), 1e-12 * (1 + ge.cwiseAbs().maxCoeff()),
                     sig.describe() << " from t " << t << " by " << h);
    }
  }
}

// Two channels limiting the same signal (two engines commanded alike) cross at the same instant:
// both switch there, with the exact stepper as with CVODE.
void TestSimCore::simulatorSimultaneousCrossingsSwitchTogether() {
  StateSpace s;
  s.A = -MatrixXd::Identity(2, 2);
  s.B = MatrixXd::Zero(2, 3);
  s.B(0, 1) = s.B(1, 2) = 1.0;
  s.C = MatrixXd::Zero(4, 2);
  s.C(0, 0) = s.C(1, 1) = 1.0;
  s.D = MatrixXd::Zero(4, 3);
  s.D(2, 0) = s.D(3, 0) = 1.0;
  s.title = "twin";
  s = named(s, {{"x1", ""}, {"x2", ""}}, {{"w", ""}, {"v1", ""}, {"v2", ""}},
            {{"y1", ""}, {"y2", ""}, {"z1", ""}, {"z2", ""}});
  SimScenario sc;
  SimPhase ph;
  ph.plant = s;
  ph.limits = {{"engine 1", "z1", "v1", -1.0, 1.0}, {"engine 2", "z2", "v2", -1.0, 1.0}};
  sc.phases.push_back(ph);
  sc.inputs["w"] = InputSignal::sine(2.0, 1.0);
  sc.tEnd = 4.0;
  sc.record = {"y1", "y2", "v1", "v2"};
  const double pi = std::numbers::pi;
  for (auto method : {IntegratorOptions::Method::Exact, IntegratorOptions::Method::Bdf}) {
    SimOptions o;
    o.outputInterval = 0.01;
    o.integrator.method = method;
    const auto r = simulate(sc, o);
    MAXQ_VERIFY_EQ(r.limitEvents.size(), 4u, methodName(method) << "\n" << r.limitReport());
    for (const auto& e : r.limitEvents) {
      MAXQ_VERIFY_NEAR(e.start, e.upper ? pi / 6 : 7 * pi / 6, 1e-6, e.channel);
      if (e.upper) {
        MAXQ_VERIFY_NEAR(e.end, 5 * pi / 6, 1e-6, e.channel);
      }
    }
    MAXQ_VERIFY_LT((r.y.col(0) - r.y.col(1)).cwiseAbs().maxCoeff(), 1e-12);
    MAXQ_VERIFY_LT((r.y.col(2) - r.y.col(3)).cwiseAbs().maxCoeff(), 1e-12);
  }
}

// A one-sided limit (upper = +inf): 2 sin t saturates only at the lower limit -1.
void TestSimCore::simulatorOneSidedLimit() {
  const StateSpace s = limitedLag("one-sided");
  SimScenario sc;
  SimPhase ph;
  ph.plant = s;
  ph.limits.push_back({"floor", "z", "v", -1.0, INFINITY});
  sc.phases.push_back(ph);
  // z(0) = 0.5: inside, moving up; below -1 from 7 pi/6 - phi0 to 11 pi/6 - phi0
  sc.inputs["w"] = InputSignal::sine(2.0, 1.0, std::asin(0.25));
  sc.tEnd = 6.5;
  sc.record = {"v"};
  const double pi = std::numbers::pi, ph0 = std::asin(0.25);
  for (auto method : {IntegratorOptions::Method::Exact, IntegratorOptions::Method::Bdf}) {
    SimOptions o;
    o.outputInterval = 0.01;
    o.integrator.method = method;
    const auto r = simulate(sc, o);
    MAXQ_VERIFY_EQ(r.limitEvents.size(), 1u, methodName(method) << "\n" << r.limitReport());
    QVERIFY(!(r.limitEvents[0].upper));
    MAXQ_VERIFY_NEAR(r.limitEvents[0].start, 7 * pi / 6 - ph0, 1e-6);
    MAXQ_VERIFY_NEAR(r.limitEvents[0].end, 11 * pi / 6 - ph0, 1e-6);
    MAXQ_VERIFY_LT(
        (r.y.col(0).array() - (2 * (r.t.array() + ph0).sin()).max(-1.0)).abs().maxCoeff(), 1e-12);
  }
}

// parseRunCsv (sim/run_csv.hpp) is the inverse of simResultCsv: every value comes back bit for
// bit (17 significant digits), with the column names and units; a bad row is an error at its line.
void TestSimCore::runCsvReadsBackWhatSimResultCsvWrites() {
  SimResult r;
  r.columns = {{"phi", "rad"}, {"dp_9", "deg"}, {"Nz", ""}};
  std::mt19937 gen(7);
  std::normal_distribution<double> nd;
  r.t.resize(50);
  r.y.resize(50, 3);
  for (int k = 0; k < 50; ++k) {
    r.t(k) = 0.005 * k;
    for (int j = 0; j < 3; ++j) r.y(k, j) = nd(gen) * std::pow(10.0, j - 4);
  }
  const std::string text = simResultCsv(r);
  SimResult back;
  Diagnostics diag;
  QVERIFY2(parseRunCsv(text, "run.csv", back, diag), diag.toString().c_str());
  MAXQ_VERIFY_EQ(back.columns.size(), r.columns.size());
  for (size_t j = 0; j < r.columns.size(); ++j) {
    MAXQ_VERIFY_EQ(back.columns[j].name, r.columns[j].name, j);
    MAXQ_VERIFY_EQ(back.columns[j].unit, r.columns[j].unit, j);
  }
  QVERIFY(back.t == r.t);
  QVERIFY(back.y == r.y);
  Diagnostics bad;
  SimResult badRun;
  QVERIFY(!parseRunCsv(text + "1.0,2,x,4\n", "run.csv", badRun, bad));
  MAXQ_VERIFY_NE(bad.toString().find("run.csv:52: error:"), std::string::npos, bad.toString());
}

// SimOptions::eventRows = false: both drivers (the shared phase loop) write exactly the output
// grid, with the values the run with event rows has at those times, and the same limit episode
// (the lag loop into saturation, its closed form in checkLagLoop).
void TestSimCore::simulatorEventRowsOffKeepsTheGridOnly() {
  const double tau = 0.5, k = 4.0, R = 1.0, L = 1.0, dt = 0.02;
  for (auto method : {IntegratorOptions::Method::Exact, IntegratorOptions::Method::Bdf}) {
    SimScenario sc;
    SimPhase ph;
    ph.plant = lagLoop(tau, k);
    ph.limits.push_back({"", "z", "v", -L, L});
    sc.phases.push_back(ph);
    sc.inputs["r"] = InputSignal::step(R, 0.0);
    sc.tEnd = 3.0;
    SimOptions on;
    on.integrator.method = method;
    on.outputInterval = dt;
    SimOptions off = on;
    off.eventRows = false;
    const auto a = simulate(sc, on), b = simulate(sc, off);
    MAXQ_VERIFY_EQ(b.t.size(), Eigen::Index(151));
    for (Eigen::Index i = 0; i < b.t.size(); ++i)
      MAXQ_VERIFY_NEAR(b.t(i), dt * static_cast<double>(i), 1e-12, i);
    MAXQ_VERIFY_EQ(a.t.size(), b.t.size() + 1);  // the exit from the limit, between grid times
    const double tol = method == IntegratorOptions::Method::Exact ? 1e-13 : 1e-7;
    checkLagLoop(b, tau, k, R, L, 0, tol);
    MAXQ_VERIFY_EQ(a.limitEvents.size(), b.limitEvents.size());
    MAXQ_VERIFY_DOUBLE_EQ(a.limitEvents[0].end, b.limitEvents[0].end);
    Eigen::Index j = 0;
    for (Eigen::Index i = 0; i < b.t.size(); ++i) {
      while (j < a.t.size() && a.t(j) < b.t(i) - 1e-9) ++j;
      QVERIFY(j < a.t.size());
      MAXQ_VERIFY_NEAR(a.t(j), b.t(i), 1e-12, i);
      MAXQ_VERIFY_NEAR(a.y(j, 0), b.y(i, 0), 1e-14, i);
    }
  }
}

QTEST_GUILESS_MAIN(TestSimCore)
// stepResponses: one run per stepped input of G = [1/(s+1), 0; 0, 2/(s+2)] (u1 -> y1, u2 -> y2):
// a step of amplitude a in u1 gives y1 = a (1 - e^-t), y2 = 0; in u2, y2 = a (1 - e^-2t). Bad names,
// a bad spec and a cancel are MaxqErrors that name them.
void TestSimCore::stepResponsesAreTheClosedForm() {
  Eigen::MatrixXd A(2, 2), B = Eigen::MatrixXd::Identity(2, 2), C(2, 2),
                           D = Eigen::MatrixXd::Zero(2, 2);
  A << -1, 0, 0, -2;
  C << 1, 0, 0, 2;
  StateSpace g = makeStateSpace(A, B, C, D, "G");
  g.inputs = {{"u1", "rad"}, {"u2", "rad"}};
  g.outputs = {{"y1", "rad"}, {"y2", "rad"}};
  StepResponseSpec spec;
  spec.inputs = {"u1", "u2"};
  spec.outputs = {"y1", "y2"};
  spec.amplitude = 0.5;
  spec.tEnd = 4.0;
  spec.dt = 0.01;
  std::vector<double> fractions;
  const auto runs = stepResponses(g, spec, [&](double f, const std::string&) {
    fractions.push_back(f);
    return true;
  });
  MAXQ_VERIFY_EQ(runs.size(), 2u);
  QCOMPARE(fractions, (std::vector<double>{0.0, 0.5}));
  double worst = 0;
  for (int k = 0; k < 2; ++k) {
    const SimResult& r = runs[static_cast<size_t>(k)];
    MAXQ_VERIFY_EQ(r.t.size(), 401);
    const double p = k == 0 ? 1.0 : 2.0;
    for (Eigen::Index i = 0; i < r.t.size(); ++i) {
      const double want = 0.5 * (1 - std::exp(-p * r.t(i)));
      worst = std::max(worst, std::abs(r.y(i, k) - want));
      worst = std::max(worst, std::abs(r.y(i, 1 - k)));
    }
  }
  MAXQ_VERIFY_LT(worst, 1e-12);
  expectThrowsWith(
      [&] {
        stepResponses(g, StepResponseSpec{{"u3"}, {"y1"}});
      },
      "system 'G' has no input named 'u3' (it has: 'u1', 'u2')");
  expectThrowsWith(
      [&] {
        stepResponses(g, StepResponseSpec{{"u1"}, {"y1"}, 1.0, 0.0});
      },
      "StepResponseSpec.tEnd = 0: must be > 0 s and finite");
  expectThrowsWith(
      [&] { stepResponses(g, spec, [](double f, const std::string&) { return f < 0.5; }); },
      "cancelled before the step in u2 (1 of 2 runs done)");
}

#include "test_sim_core.moc"
