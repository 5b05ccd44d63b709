// Vehicle model against analytic values (the analytic checks U1-U9 of docs/model.md#verification-testsvehicle) and hand-written
// pitch-plane equations. Each expected number is derived in the comment beside it.

#include <cmath>
#include <complex>

#include "example_vehicles.hpp"
#include "test_support.hpp"
#include "vehicle/actuators.hpp"
#include "vehicle/slosh_sp106.hpp"
#include "vehicle/vehicle_model.hpp"

using namespace maxq;
using maxq::test::pitchCase;

namespace {

// Signal indices by name; a missing name fails the current test (QTest::qFail) and gives -1.
int in(const StateSpace& s, const std::string& name) {
  int i = findSignal(s.inputs, name);
  if (i < 0) QTest::qFail(MAXQ_MSG("no input named " << name), __FILE__, __LINE__);
  return i;
}
int out(const StateSpace& s, const std::string& name) {
  int i = findSignal(s.outputs, name);
  if (i < 0) QTest::qFail(MAXQ_MSG("no output named " << name), __FILE__, __LINE__);
  return i;
}
int st(const StateSpace& s, const std::string& name) {
  int i = findSignal(s.states, name);
  if (i < 0) QTest::qFail(MAXQ_MSG("no state named " << name), __FILE__, __LINE__);
  return i;
}

Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& A) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues();
}

// Eigenvalue closest to `target`.
std::complex<double> nearest(const Eigen::VectorXcd& ev, std::complex<double> target) {
  std::complex<double> best = ev(0);
  for (int i = 1; i < ev.size(); ++i)
    if (std::abs(ev(i) - target) < std::abs(best - target)) best = ev(i);
  return best;
}

// H(s) = C (sI - A)^-1 B + D for one input/output pair.
std::complex<double> freq(const StateSpace& g, int o, int i, std::complex<double> s) {
  const int n = g.nstates();
  Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(n, n) - g.A.cast<std::complex<double>>();
  Eigen::VectorXcd x = M.partialPivLu().solve(g.B.col(i).cast<std::complex<double>>());
  return (g.C.row(o).cast<std::complex<double>>() * x)(0) + g.D(o, i);
}

// Close every vehicle input that an actuator output of the same name drives, and every actuator
// input that a vehicle output of the same name drives (u = r + K y, sign +1).
StateSpace wireByName(const StateSpace& act, const StateSpace& veh) {
  StateSpace g = append(act, veh);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(g.ninputs(), g.noutputs());
  for (int i = 0; i < g.ninputs(); ++i)
    for (int o = 0; o < g.noutputs(); ++o)
      if (g.inputs[i].name == g.outputs[o].name.substr(0) &&
          ((i < act.ninputs()) != (o < act.noutputs())))
        K(i, o) = 1.0;
  return feedback(g, K, +1.0);
}

}  // namespace

class TestVehicleModel : public QObject {
  Q_OBJECT
 private slots:
  void signalListsAndSizes();
  void u1_TailWagsDogZero();
  void u2_HeavyVehicleSloshPair();
  void u3_UndampedSloshWithoutAero();
  void u4_AeroDivergence();
  void u5_AccelerometerFeedthrough();
  void u6_LoadTorqueFeedthrough();
  void u7_MirrorSymmetry();
  void u8_GravityAndKinematics();
  void u9_MassMatrixSymmetric();
  void throttleColumnsAreNormalized();
  void invalidDataThrowsAtLine();
  void u11_Sp106CylinderHelper();
};

void TestVehicleModel::signalListsAndSizes() {
  VehicleData v = maxq::test::exampleVehicle();
  v.options.angularAccelerationOutputs = true;
  StateSpace g = buildVehicleModel(v);
  MAXQ_VERIFY_EQ(g.title, v.title);
  MAXQ_VERIFY_EQ(g.nstates(), 8 + 4 * 6);    // E6a: 32 states with 6 tanks
  MAXQ_VERIFY_EQ(g.ninputs(), 24 + 18 + 1);  // 9 dp, 9 dy, 6 thr, 18 gimbal accelerations, gust
  MAXQ_VERIFY_EQ(g.noutputs(), 10 + 3 + 18);
  MAXQ_VERIFY_EQ(g.inputs[0].name, "dp_1");
  MAXQ_VERIFY_EQ(g.inputs[9].name, "dy_1");
  MAXQ_VERIFY_EQ(g.inputs[18].name, "thr_4");
  MAXQ_VERIFY_EQ(g.inputs[23].name, "thr_9");
  MAXQ_VERIFY_EQ(g.inputs[24].name, "ddp_1");
  MAXQ_VERIFY_EQ(g.inputs[33].name, "ddy_1");
  MAXQ_VERIFY_EQ(g.inputs[42].name, "gust");
  const char* outs[] = {"p",    "q",  "r",  "phi",  "theta", "psi",  "alpha",
                        "beta", "Nz", "Ny", "pdot", "qdot",  "rdot", "TLp_1"};
  for (int k = 0; k < 14; ++k) MAXQ_VERIFY_EQ(g.outputs[k].name, outs[k]);
  MAXQ_VERIFY_EQ(g.outputs[30].name, "TLy_9");
  MAXQ_VERIFY_EQ(g.states[8].name, "slosh1_y");
  MAXQ_VERIFY_EQ(g.states[31].name, "slosh6_zdot");
  for (const auto& list : {g.states, g.inputs, g.outputs})
    for (const auto& s : list) {
      QVERIFY(!s.name.empty());
      if (s.name.rfind("thr_", 0) != 0) {  // throttles are dimensionless
        QVERIFY2(!s.unit.empty(), MAXQ_MSG(s.name));
      }
    }
}

// U1: I_yy D(qdot, dp) = -T l_c = -350000*80 = -2.8e7; I_yy D(qdot, ddp) = -(I_e + m_e l_n l_c)
// = -(7600 + 217*5*80) = -94400; TWD zero sqrt(T l_c / J) = sqrt(2.8e7/94400) = 17.2223741.
void TestVehicleModel::u1_TailWagsDogZero() {
  VehicleData v = pitchCase(false, true);
  maxq::test::aeroOff(v);
  StateSpace g = buildVehicleModel(v);
  const int q = st(g, "q"), dp = in(g, "dp_1"), ddp = in(g, "ddp_1");
  MAXQ_VERIFY_NEAR(v.mass.Iyy * g.B(q, dp), -2.8e7, 1e-6 * 2.8e7);
  MAXQ_VERIFY_NEAR(v.mass.Iyy * g.B(q, ddp), -94400.0, 1e-9 * 94400.0);
  const double zero = std::sqrt(g.B(q, dp) / g.B(q, ddp));
  MAXQ_VERIFY_NEAR(zero, 17.2223741, 1e-7);
  // Yaw is the same with Izz: +dy pushes the tail right, ydot... rdot = -T l_c dy / Izz.
  MAXQ_VERIFY_NEAR(v.mass.Izz * g.B(st(g, "r"), in(g, "dy_1")), -2.8e7, 1e-6 * 2.8e7);

  // Displaced-nozzle-mass term: sqrt((T l_c + m_e l_n A_x0 d_x) / J) = 17.2364498.
  v.options.nozzleMassMoment = true;
  StateSpace g4 = buildVehicleModel(v);
  MAXQ_VERIFY_NEAR(std::sqrt(g4.B(q, dp) / g4.B(q, ddp)), 17.2364498, 1e-7);

  // Through the 2nd-order actuator with load-torque feedback: q/dpc keeps the zeros +-j17.2223741.
  v.options.nozzleMassMoment = false;
  StateSpace veh = buildVehicleModel(v);
  StateSpace acts = buildActuatorSystem(v, ActuatorSetOptions{});
  MAXQ_VERIFY_EQ(acts.ninputs(), 4);  // dpc_1 dyc_1 TLp_1 TLy_1
  StateSpace loop = wireByName(acts, veh);
  const int iq = out(loop, "q"), ic = in(loop, "dpc_1");
  const double at = std::abs(freq(loop, iq, ic, {0.0, 17.2223741}));
  const double near1 = std::abs(freq(loop, iq, ic, {0.0, 10.0}));
  const double near2 = std::abs(freq(loop, iq, ic, {0.0, 25.0}));
  MAXQ_VERIFY_LT(at, 1e-6 * std::min(near1, near2), at << " " << near1 << " " << near2);
}

// U2: with m and I x 1e6 the vehicle no longer reacts, so the slosh pair is the tank's own
// -zeta w +- j w sqrt(1 - zeta^2), w = 2.07 sqrt(42.2/32.174): -0.0237069 +- 2.3705676j.
void TestVehicleModel::u2_HeavyVehicleSloshPair() {
  const double w = 2.07 * std::sqrt(42.2 / 32.174), z = 0.01;
  const std::complex<double> exact(-z * w, w * std::sqrt(1 - z * z));
  MAXQ_VERIFY_LT(std::abs(exact - std::complex<double>(-0.0237069, 2.3705676)),
                 2e-7);  // reference digits (heavy model, 7 digits)
  auto pairError = [&](double scale) {
    VehicleData v = pitchCase(true, false);
    v.mass.mass *= scale;
    for (double* I : {&v.mass.Ixx, &v.mass.Iyy, &v.mass.Izz}) *I *= scale;
    auto ev = eigenvalues(buildVehicleModel(v).A);
    return std::abs(nearest(ev, exact) - exact);
  };
  const double e6 = pairError(1e6), e4 = pairError(1e4);
  MAXQ_VERIFY_LT(e6, 2e-7);
  MAXQ_VERIFY_NEAR(e4, 9.95e-6, 0.05e-6);  // reference: 9.95e-6 at x1e4
  MAXQ_VERIFY_NEAR(e4 / e6, 100.0, 2.0);   // error ~ 1/scale
}

// U3: no aero, zeta = 0: the slosh modes are undamped. Hand derivation (pitch plane, z row):
// Omega^2 = (w^2 + m_s A l_x / Iyy) / (1 - m_s/m - m_s l_x^2 / Iyy) -> 2.4780894222 (z),
// 2.4762934593 with Izz (y).
void TestVehicleModel::u3_UndampedSloshWithoutAero() {
  VehicleData v = pitchCase(true, false);
  maxq::test::aeroOff(v);
  v.tanks[0].dampingY = v.tanks[0].dampingZ = 0.0;
  auto ev = eigenvalues(buildVehicleModel(v).A);
  double maxAbs = ev.cwiseAbs().maxCoeff();
  for (int i = 0; i < ev.size(); ++i)
    if (std::abs(ev(i).imag()) > 0.1) {
      MAXQ_VERIFY_LT(std::abs(ev(i).real()), 1e-12 * maxAbs, ev(i));
    }
  MAXQ_VERIFY_NEAR(nearest(ev, {0, 2.478}).imag(), 2.4780894222, 1e-9);
  MAXQ_VERIFY_NEAR(nearest(ev, {0, 2.476}).imag(), 2.4762934593, 1e-9);
}

// U4: aero divergence, no slosh, Cm_q = 0. M_alpha = qbar S c Cm_alpha (180/pi) / Iyy.
void TestVehicleModel::u4_AeroDivergence() {
  auto realRoots = [](const VehicleData& v) {
    auto ev = eigenvalues(buildVehicleModel(v).A);
    std::vector<double> r;
    for (int i = 0; i < ev.size(); ++i)
      if (std::abs(ev(i).imag()) < 1e-9 && std::abs(ev(i).real()) > 1e-6) r.push_back(ev(i).real());
    std::sort(r.begin(), r.end());
    return r;
  };
  VehicleData v = pitchCase(false, false);
  v.mass.gravity = 0.0;
  v.aero.czAlpha = 0.0;
  auto r = realRoots(v);
  MAXQ_VERIFY_EQ(r.size(), 2u);
  MAXQ_VERIFY_NEAR(r[1], 0.44405628, 1e-8);  // sqrt(M_alpha)
  MAXQ_VERIFY_NEAR(r[0], -0.44405628, 1e-8);
  v.aero.czAlpha = -0.040;  // roots of s^2 - (Z_alpha / m V) s - M_alpha
  r = realRoots(v);
  MAXQ_VERIFY_EQ(r.size(), 2u);
  MAXQ_VERIFY_NEAR(r[1], 0.42928364, 1e-8);
  MAXQ_VERIFY_NEAR(r[0], -0.45933729, 1e-8);
  v.mass.gravity = 32.174;  // full case, theta0 = 60 deg
  r = realRoots(v);
  MAXQ_VERIFY_EQ(r.size(), 3u);
  MAXQ_VERIFY_NEAR(r[2], 0.41861, 1e-5);
  MAXQ_VERIFY_NEAR(r[1], 0.020004, 1e-6);
  MAXQ_VERIFY_NEAR(r[0], -0.46866, 1e-5);
  // E6c: with the MRC 10 ft ahead of the CG the stiffness is qbar S (c Cm_a - l_x Cz_a) / Iyy.
  v.mass.gravity = 0.0;
  v.aero.mrc = {10.0, 0.0, 0.0};
  StateSpace g = buildVehicleModel(v);
  const double k = 180.0 / M_PI, qS = 700.0 * 2690.0;
  MAXQ_VERIFY_NEAR(g.A(st(g, "q"), st(g, "alpha")), qS * (39.6 * 0.012 - 10.0 * -0.040) * k / 2.6e8,
                   1e-12);
}

// U5: accelerometer D-terms (TWD off). At the CG without slosh Nz/dp = -T/m = -3.4124036 and
// Ny/dy = +T/m; at x_a = +30: -T/m - qdot x_a = -T/m + T l_c x_a / Iyy = -0.18163437.
void TestVehicleModel::u5_AccelerometerFeedthrough() {
  VehicleData v = pitchCase(false, false);
  StateSpace g = buildVehicleModel(v);
  const double Tm = 350000.0 / 102567.0;
  MAXQ_VERIFY_NEAR(g.D(out(g, "Nz"), in(g, "dp_1")), -Tm, 1e-12);
  MAXQ_VERIFY_NEAR(g.D(out(g, "Nz"), in(g, "dp_1")), -3.4124036, 1e-7);
  MAXQ_VERIFY_NEAR(g.D(out(g, "Ny"), in(g, "dy_1")), 3.4124036,
                   1e-7);  // static lateral accel per rad = T/m
  v.sensors.accelerometer = {30.0, 0.0, 0.0};
  g = buildVehicleModel(v);
  MAXQ_VERIFY_NEAR(g.D(out(g, "Nz"), in(g, "dp_1")), -0.18163437, 1e-8);

  // With the tank: instantaneous pitch-plane equations written by hand (x = 0), unknowns
  // [qdot, a_z, zsddot]:  Iyy qdot - m_s l_s zsddot = -T l_c dp ;  m a_z + m_s zsddot = -T dp ;
  // zsddot + a_z - l_s qdot = 0 (slosh row: zsddot = -(A_Oz - qdot l_s), A_Oz = a_z at x = 0).
  // Nz at the CG = (F_z - m_s zsddot)/m = a_z.
  v = pitchCase(true, false);
  g = buildVehicleModel(v);
  const double m = 102567, Iyy = 2.6e8, ms = 5000, ls = 40, T = 350000, lc = 80;
  Eigen::Matrix3d M;
  M << Iyy, 0, -ms * ls,  //
      0, m, ms,           //
      -ls, 1, 1;
  Eigen::Vector3d rhs(-T * lc, -T, 0);
  Eigen::Vector3d sol = M.partialPivLu().solve(rhs);
  MAXQ_VERIFY_NEAR(g.D(out(g, "Nz"), in(g, "dp_1")), sol(1), 1e-12);
  MAXQ_VERIFY_NEAR(g.D(out(g, "Nz"), in(g, "dp_1")), -3.3649892, 1e-7);
}

// U6: load-torque D-terms (aero, slosh off): D(TLp, ddp) = J^2/Iyy + (m_e l_n)^2/m = 45.752081,
// D(TLp, dp) = T J l_c / Iyy + m_e l_n (T/m - A_x0) = -31918.388; yaw the same with Izz.
void TestVehicleModel::u6_LoadTorqueFeedthrough() {
  VehicleData v = pitchCase(false, true);
  maxq::test::aeroOff(v);
  StateSpace g = buildVehicleModel(v);
  const double J = 94400, mel = 217.0 * 5.0, T = 350000, lc = 80, m = 102567;
  MAXQ_VERIFY_NEAR(g.D(out(g, "TLp_1"), in(g, "ddp_1")), J * J / 2.6e8 + mel * mel / m, 1e-9);
  MAXQ_VERIFY_NEAR(g.D(out(g, "TLp_1"), in(g, "ddp_1")), 45.752081, 1e-6);
  MAXQ_VERIFY_NEAR(g.D(out(g, "TLp_1"), in(g, "dp_1")), -31918.388, 1e-3);
  MAXQ_VERIFY_NEAR(g.D(out(g, "TLy_1"), in(g, "ddy_1")), J * J / 2.7e8 + mel * mel / m, 1e-9);
  MAXQ_VERIFY_NEAR(g.D(out(g, "TLy_1"), in(g, "dy_1")), T * J * lc / 2.7e8 + mel * (T / m - 42.2),
                   1e-6);
  MAXQ_VERIFY_NEAR(g.D(out(g, "TLp_1"), in(g, "dy_1")), 0.0, 1e-9);
}

// U7: mirror symmetry (b = c, Izz = Iyy, Cy_beta = Cz_alpha, Cn_beta = -Cm_alpha, Cn_r = Cm_q,
// g = 0): q/dp == r/dy, identical pitch and yaw eigenvalues, no pitch<->lateral coupling in A.
void TestVehicleModel::u7_MirrorSymmetry() {
  VehicleData v = pitchCase(true, false);
  v.mass.gravity = 0.0;
  v.mass.Izz = v.mass.Iyy;
  v.aero.cmQ = -0.6;
  v.aero.czQ = -0.2;
  v.aero.cyBeta = v.aero.czAlpha;
  v.aero.cnBeta = -v.aero.cmAlpha;
  v.aero.cnR = v.aero.cmQ;
  v.aero.cyR = -v.aero.czQ;  // side force from r mirrors -Cz_q (r <-> q, y <-> -z)
  v.sensors.accelerometer = {20.0, 0.0, 0.0};
  StateSpace g = buildVehicleModel(v);
  const std::vector<std::string> pitch = {"q", "theta", "alpha", "slosh1_z", "slosh1_zdot"};
  const std::vector<std::string> lat = {"p", "r", "phi", "psi", "beta", "slosh1_y", "slosh1_ydot"};
  for (const auto& a : pitch)
    for (const auto& b : lat) {
      MAXQ_VERIFY_EQ(g.A(st(g, a), st(g, b)), 0.0, a << " " << b);
      MAXQ_VERIFY_EQ(g.A(st(g, b), st(g, a)), 0.0, b << " " << a);
    }
  for (double w : {0.05, 0.7, 2.3, 9.0}) {
    auto hq = freq(g, out(g, "q"), in(g, "dp_1"), {0, w});
    auto hr = freq(g, out(g, "r"), in(g, "dy_1"), {0, w});
    MAXQ_VERIFY_LT(std::abs(hq - hr), 1e-13 * std::abs(hq), w);
  }
  // Pitch block [q theta alpha z zdot] vs yaw block [r psi beta y ydot]: same eigenvalues.
  auto block = [&](const std::vector<std::string>& names) {
    Eigen::MatrixXd B(names.size(), names.size());
    for (size_t i = 0; i < names.size(); ++i)
      for (size_t j = 0; j < names.size(); ++j) B(i, j) = g.A(st(g, names[i]), st(g, names[j]));
    Eigen::VectorXcd ev = eigenvalues(B);
    std::vector<std::complex<double>> s(ev.data(), ev.data() + ev.size());
    std::sort(s.begin(), s.end(), [](auto a, auto b) {
      return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
    });
    return s;
  };
  auto ep = block({"q", "theta", "alpha", "slosh1_z", "slosh1_zdot"});
  auto ey = block({"r", "psi", "beta", "slosh1_y", "slosh1_ydot"});
  for (size_t i = 0; i < ep.size(); ++i)
    MAXQ_VERIFY_LT(std::abs(ep[i] - ey[i]), 1e-10, ep[i] << " " << ey[i]);
}

// U8: gravity and kinematics at phi0 = 20, theta0 = 60 deg (no slosh, aero off).
void TestVehicleModel::u8_GravityAndKinematics() {
  VehicleData v = pitchCase(false, false);
  maxq::test::aeroOff(v);
  v.flight.phiDeg = 20.0;
  StateSpace g = buildVehicleModel(v);
  MAXQ_VERIFY_NEAR(g.A(st(g, "alpha"), st(g, "phi")), -0.0039300557, 1e-10);
  MAXQ_VERIFY_NEAR(g.A(st(g, "alpha"), st(g, "theta")), -0.0187022333, 1e-10);
  MAXQ_VERIFY_NEAR(g.A(st(g, "beta"), st(g, "phi")), 0.0107977394, 1e-10);
  MAXQ_VERIFY_NEAR(g.A(st(g, "beta"), st(g, "theta")), -0.0068070562, 1e-10);
  MAXQ_VERIFY_NEAR(g.A(st(g, "phi"), st(g, "r")), 1.6275954, 1e-7);
  MAXQ_VERIFY_NEAR(g.A(st(g, "psi"), st(g, "q")), 0.6840403, 1e-7);
  MAXQ_VERIFY_NEAR(g.A(st(g, "alpha"), st(g, "q")), 1.0, 1e-15);
  MAXQ_VERIFY_NEAR(g.A(st(g, "beta"), st(g, "r")), -1.0, 1e-15);
  // Body attitude option: phidot = p, thetadot = q, psidot = r.
  v.options.attitude = AttitudeKind::Body;
  v.flight.thetaDeg = 90.0;
  g = buildVehicleModel(v);
  MAXQ_VERIFY_EQ(g.A(st(g, "theta"), st(g, "q")), 1.0);
  MAXQ_VERIFY_EQ(g.A(st(g, "phi"), st(g, "r")), 0.0);
}

// U9: the mass matrix in generalized accelerations [wdot, V alphadot, V betadot, slosh sddot]
// (E with alphadot/betadot columns x 1/V, slosh rows x m_s) is symmetric positive definite.
void TestVehicleModel::u9_MassMatrixSymmetric() {
  VehicleData v = pitchCase(true, true);
  v.mass.Ixz = 1.5e6;
  v.mass.Ixy = 2.0e5;
  v.mass.cg = {-3.0, 0.5, 1.0};
  SloshTank t2 = v.tanks[0];
  t2.mass = 2000;
  t2.location = {-30.0, 6.0, -4.0};
  v.tanks.push_back(t2);
  VehicleDescriptor d = buildVehicleDescriptor(v);
  // Acceleration coordinates: p q r, alpha, beta, slosh ydot/zdot rows.
  std::vector<int> idx = {0, 1, 2, 6, 7};
  std::vector<double> rowScale = {1, 1, 1, 1, 1}, colScale = {1, 1, 1, 1.0 / 1400, 1.0 / 1400};
  for (int j = 0; j < 2; ++j) {
    idx.push_back(8 + 4 * j + 1);
    idx.push_back(8 + 4 * j + 3);
    for (int k = 0; k < 2; ++k) {
      rowScale.push_back(v.tanks[j].mass);
      colScale.push_back(1.0);
    }
  }
  const int k = static_cast<int>(idx.size());
  Eigen::MatrixXd M(k, k);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) M(i, j) = rowScale[i] * d.E(idx[i], idx[j]) * colScale[j];
  MAXQ_VERIFY_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-15 * M.cwiseAbs().maxCoeff());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (M + M.transpose()));
  MAXQ_VERIFY_GT(es.eigenvalues().minCoeff(), 0.0);
}

// Throttle column: B(wdot, thr_k) = T_nom I^-1 (l_g x d) , and A_O = T_nom d / m.
void TestVehicleModel::throttleColumnsAreNormalized() {
  VehicleData v = maxq::test::exampleVehicle(false, 0);
  v.options.tailWagsDog = false;
  maxq::test::aeroOff(v);
  StateSpace g = buildVehicleModel(v);
  const Engine& e = v.engines[6];
  const double E = e.elevationDeg * M_PI / 180, Az = e.azimuthDeg * M_PI / 180;
  Eigen::Vector3d d(std::cos(E) * std::cos(Az), std::cos(E) * std::sin(Az), -std::sin(E));
  Eigen::Vector3d expect =
      e.thrustNominal * v.mass.inertiaTensor().inverse() * (e.gimbal - v.mass.cg).cross(d);
  const int c = in(g, "thr_7");
  for (int k = 0; k < 3; ++k) MAXQ_VERIFY_NEAR(g.B(k, c), expect(k), 1e-12 * expect.norm());
  const Eigen::MatrixXd eff = modelEffectiveness(buildVehicleDescriptor(v), g);
  for (int k = 0; k < 3; ++k)
    MAXQ_VERIFY_NEAR(eff(3 + k, c), e.thrustNominal * d(k) / v.mass.mass, 1e-12);
}

void TestVehicleModel::invalidDataThrowsAtLine() {
  VehicleData v = pitchCase();
  v.mass.mass = -5;
  v.mass.whereMass = {"veh.Inp", 12};
  try {
    buildVehicleModel(v);
    QFAIL("expected MaxqError");
  } catch (const MaxqError& e) {
    MAXQ_VERIFY_EQ(e.where().line, 12);
    MAXQ_VERIFY_NE(std::string(e.what()).find("veh.Inp:12: error:"), std::string::npos, e.what());
    MAXQ_VERIFY_NE(std::string(e.what()).find("mass must be > 0"), std::string::npos, e.what());
  }
}

// U11 (docs/model.md#verification-testsvehicle) (NASA SP-106 cylindrical tank, first mode): h/R = 1 and 2.
void TestVehicleModel::u11_Sp106CylinderHelper() {
  const Sp106Mode a = sp106FirstMode(1.0), b = sp106FirstMode(2.0);
  MAXQ_VERIFY_NEAR(a.omega2RoverA, 1.750798, 5e-7);
  MAXQ_VERIFY_NEAR(b.omega2RoverA, 1.838854, 5e-7);
  MAXQ_VERIFY_NEAR(a.massFraction, 0.432197, 5e-7);
  MAXQ_VERIFY_NEAR(b.massFraction, 0.226967, 5e-7);
  MAXQ_VERIFY_NEAR(a.depthOverR, 0.788816, 5e-7);
  MAXQ_VERIFY_NEAR(b.depthOverR, 1.032932, 5e-7);
  // Dimensional: R = 10 ft, h = 20 ft, 3000 slug of liquid, at 1 g.
  const Sp106Slosh s = sp106CylinderSlosh(10.0, 20.0, 3000.0);
  MAXQ_VERIFY_NEAR(s.mass, 0.226967 * 3000.0, 3000.0 * 5e-7);
  MAXQ_VERIFY_NEAR(s.freq1g, std::sqrt(1.838854 * kG0 / 10.0), 1e-6);
  MAXQ_VERIFY_NEAR(s.depth, 10.32932, 5e-6);
  // A deep tank approaches the infinite-depth limit omega^2 R / a -> xi1, m1/m -> 0.
  MAXQ_VERIFY_NEAR(sp106FirstMode(20.0).omega2RoverA, kSp106Xi1, 1e-12);
}

QTEST_GUILESS_MAIN(TestVehicleModel)
#include "test_vehicle_model.moc"
