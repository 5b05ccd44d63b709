// Simulator vs Octave (control 3.4.0) lsim, in ONE Octave run for the whole binary:
//  - random stable systems, piecewise-linear input on a uniform grid (Octave lsim uses FOH and a
//    linspace grid): exact FOH and CVODE paths, <= 1e-6 relative;
//  - a mid-run model switch vs two chained lsim segments with the state carried by name;
//  - final values of step responses vs Octave's dcgain.

#include <random>

#include "sim/linear_sim.hpp"
#include "sim/simulator.hpp"
#include "test_support.hpp"

using namespace maxq;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

StateSpace randomStable(int n, int m, int p, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  MatrixXd Ab = MatrixXd::Zero(n, n);
  int k = 0;
  for (; k + 1 < n; k += 2) {
    const double wn = 0.3 * std::pow(100.0, u01(g)), zeta = 0.05 + 0.75 * u01(g);
    const double s = -zeta * wn, wd = wn * std::sqrt(1 - zeta * zeta);
    Ab(k, k) = s;
    Ab(k, k + 1) = wd;
    Ab(k + 1, k) = -wd;
    Ab(k + 1, k + 1) = s;
  }
  if (k < n) Ab(k, k) = -(0.2 + 4.8 * u01(g));
  MatrixXd T = MatrixXd::Identity(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) T(i, j) += 0.4 * u(g) / std::sqrt(n);
  MatrixXd A = T * Ab * T.inverse();
  MatrixXd B(n, m), C(p, n), D(p, m);
  for (auto* M : {&B, &C, &D})
    for (int i = 0; i < M->rows(); ++i)
      for (int j = 0; j < M->cols(); ++j) (*M)(i, j) = u(g);
  return makeStateSpace(A, B, C, D, "random " + std::to_string(seed));
}

MatrixXd pwlInput(const VectorXd& t, int m, unsigned seed) {
  std::mt19937 g(seed);
  std::normal_distribution<double> nd(0.0, 0.2);
  MatrixXd u(t.size(), m);
  for (int j = 0; j < m; ++j) {
    double w = 0;
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      w += nd(g);
      u(k, j) = w + std::sin((j + 1) * 0.7 * t(k)) + (t(k) >= 2.0 + j ? 1.0 : 0.0);
    }
  }
  return u;
}

VectorXd grid(double t0, double dt, int count) {
  VectorXd t(count);
  for (int k = 0; k < count; ++k) t(k) = t0 + k * dt;
  return t;
}

void save(const std::string& dir, const std::string& name, const MatrixXd& M) {
  test::writeAsciiMatrix(dir + "/" + name + ".txt", M);
}

}  // namespace

class TestSimOctave : public QObject {
  Q_OBJECT
 private slots:
  void lsimSwitchAndDcGain();
};

void TestSimOctave::lsimSwitchAndDcGain() {
  const std::string dir = test::freshTempDir("sim_octave");
  struct Case {
    int n, m, p;
    unsigned seed;
  };
  const std::vector<Case> cases{{6, 2, 3, 11}, {11, 1, 2, 12}, {20, 3, 3, 13}};
  const VectorXd t = grid(0.0, 0.01, 1001);
  std::vector<StateSpace> systems;
  std::vector<MatrixXd> inputs;
  for (size_t i = 0; i < cases.size(); ++i) {
    const auto& c = cases[i];
    systems.push_back(randomStable(c.n, c.m, c.p, c.seed));
    inputs.push_back(pwlInput(t, c.m, c.seed + 100));
    const std::string s = std::to_string(i + 1);
    save(dir, "A" + s, systems[i].A);
    save(dir, "B" + s, systems[i].B);
    save(dir, "C" + s, systems[i].C);
    save(dir, "D" + s, systems[i].D);
    save(dir, "U" + s, inputs[i]);
  }
  save(dir, "T", t);

  // Model switch at t = 4: phase 2 drops s1, s2, reorders the rest, adds n1 (given 0.5) and n2 (0).
  StateSpace s1 = randomStable(8, 2, 2, 21), s2 = randomStable(8, 2, 2, 22);
  for (int i = 0; i < 8; ++i) s1.states[i] = {"s" + std::to_string(i + 1), "u"};
  const std::vector<std::string> names2{"s5", "s3", "s8", "s4", "s7", "s6", "n1", "n2"};
  MatrixXd map(6, 2);  // (phase-2 index, phase-1 index), 1-based
  for (int i = 0; i < 8; ++i) {
    s2.states[i] = {names2[i], "u"};
    if (i < 6) map.row(i) << i + 1, std::stoi(names2[i].substr(1));
  }
  const MatrixXd Usw = pwlInput(t, 2, 31);
  for (auto [nm, M] : {std::pair{"SA1", &s1.A},
                       {"SB1", &s1.B},
                       {"SC1", &s1.C},
                       {"SD1", &s1.D},
                       {"SA2", &s2.A},
                       {"SB2", &s2.B},
                       {"SC2", &s2.C},
                       {"SD2", &s2.D}})
    save(dir, nm, *M);
  save(dir, "USW", Usw);
  save(dir, "MAP", map);

  const std::string script = R"(
T = load('T.txt');
for i = 1:3
  s = num2str(i);
  sys = ss(load(['A' s '.txt']), load(['B' s '.txt']), load(['C' s '.txt']), load(['D' s '.txt']));
  y = lsim(sys, load(['U' s '.txt']), T);
  save('-ascii', '-double', ['Y' s '.txt'], 'y');
  g = dcgain(sys);
  save('-ascii', '-double', ['G' s '.txt'], 'g');
end
s1 = ss(load('SA1.txt'), load('SB1.txt'), load('SC1.txt'), load('SD1.txt'));
s2 = ss(load('SA2.txt'), load('SB2.txt'), load('SC2.txt'), load('SD2.txt'));
U = load('USW.txt'); MAP = load('MAP.txt');
[y1, t1, x1] = lsim(s1, U(1:401, :), T(1:401));
x0 = zeros(8, 1); x0(MAP(:, 1)) = x1(end, MAP(:, 2))'; x0(7) = 0.5;
y2 = lsim(s2, U(401:end, :), T(401:end), x0);
save('-ascii', '-double', 'YSW1.txt', 'y1');
save('-ascii', '-double', 'YSW2.txt', 'y2');
disp('done');
)";
  MAXQ_RUN_OCTAVE(octaveRun, script, dir);
  const std::string out = octaveRun.out;
  MAXQ_VERIFY_NE(out.find("done"), std::string::npos, out);

  LinearSimOptions foh, cvode;
  cvode.method = LinearSimOptions::Method::Cvode;
  for (size_t i = 0; i < cases.size(); ++i) {
    const MatrixXd ref = test::readAsciiMatrix(dir + "/Y" + std::to_string(i + 1) + ".txt");
    const auto a = simulateLinear(systems[i], t, inputs[i], foh);
    const auto b = simulateLinear(systems[i], t, inputs[i], cvode);
    const double ea = test::relativeError(a.y, ref), eb = test::relativeError(b.y, ref);
    std::printf("case %zu (n=%d): FOH vs lsim %.2e, CVODE vs lsim %.2e\n", i + 1, cases[i].n, ea,
                eb);
    MAXQ_VERIFY_LE(ea, 1e-9, "exact FOH, case " << i + 1);
    MAXQ_VERIFY_LE(eb, 1e-6, "CVODE, case " << i + 1);
  }

  // The switch: the simulator's rows 0..399 are segment 1, rows 400..1000 segment 2 (the row at
  // t = 4 holds the value just after the switch).
  {
    SimScenario sc;
    sc.phases.push_back({"nominal", s1, {}, 0.0, {}});
    sc.phases.push_back({"switched", s2, {}, 4.0, {{"n1", 0.5}}});
    std::vector<double> tv(t.data(), t.data() + t.size());
    for (int j = 0; j < 2; ++j) {
      std::vector<double> col(Usw.rows());
      for (Eigen::Index k = 0; k < Usw.rows(); ++k) col[k] = Usw(k, j);
      sc.inputs["u" + std::to_string(j + 1)] = InputSignal::table(tv, col);
    }
    sc.tEnd = 10.0;
    for (auto [method, tol] : {std::pair{IntegratorOptions::Method::Bdf, 1e-6},
                               {IntegratorOptions::Method::Exact, 1e-9}}) {
      SimOptions o;
      o.outputInterval = 0.01;
      o.integrator.method = method;
      const auto r = simulate(sc, o);
      MAXQ_VERIFY_EQ(r.t.size(), 1001);
      const MatrixXd y1 = test::readAsciiMatrix(dir + "/YSW1.txt"),
                     y2 = test::readAsciiMatrix(dir + "/YSW2.txt");
      MAXQ_VERIFY_EQ(y1.rows(), 401);
      MAXQ_VERIFY_EQ(y2.rows(), 601);
      const double e1 = test::relativeError(r.y.topRows(400), y1.topRows(400));
      const double e2 = test::relativeError(r.y.bottomRows(601), y2);
      std::printf("switch (%s): segment 1 %.2e, segment 2 %.2e\n", methodName(method).c_str(), e1,
                  e2);
      MAXQ_VERIFY_LE(e1, tol);
      MAXQ_VERIFY_LE(e2, tol);
      MAXQ_VERIFY_EQ(r.switches.size(), 1u);
      MAXQ_VERIFY_EQ(r.switches[0].carried.size(), 6u);
      MAXQ_VERIFY_EQ(r.switches[0].givenInitial, std::vector<std::string>{"n1"});
      MAXQ_VERIFY_EQ(r.switches[0].startedAtZero, std::vector<std::string>{"n2"});
      MAXQ_VERIFY_EQ(r.switches[0].dropped, (std::vector<std::string>{"s1", "s2"}));
    }
  }

  // Final values of step responses vs dcgain (run to 40 slowest time constants).
  for (size_t i = 0; i < cases.size(); ++i) {
    const MatrixXd G = test::readAsciiMatrix(dir + "/G" + std::to_string(i + 1) + ".txt");
    const auto& sys = systems[i];
    const double slow =
        Eigen::EigenSolver<MatrixXd>(sys.A).eigenvalues().real().cwiseAbs().minCoeff();
    SimScenario sc;
    sc.phases.push_back({"", sys, {}, 0.0, {}});
    VectorXd a(sys.ninputs());
    for (int j = 0; j < sys.ninputs(); ++j) {
      a(j) = 1.0 - 0.75 * j;
      sc.inputs[sys.inputs[j].name] = InputSignal::step(a(j), 0.1 * j);
    }
    sc.tEnd = 40.0 / slow;
    for (auto method : {IntegratorOptions::Method::Bdf, IntegratorOptions::Method::Exact}) {
      SimOptions o;
      o.outputInterval = sc.tEnd / 10;
      o.integrator.method = method;
      const auto r = simulate(sc, o);
      const VectorXd yEnd = r.y.bottomRows(1).transpose();
      MAXQ_VERIFY_MATRIX_NEAR(yEnd, G * a, 1e-6,
                              "case " << i + 1 << " " << methodName(method) << "\n"
                                      << yEnd.transpose() << "\nvs\n"
                                      << (G * a).transpose());
    }
  }
}

QTEST_GUILESS_MAIN(TestSimOctave)
#include "test_sim_octave.moc"
