#include "vehicle/vehicle_model.hpp"

#include <cmath>
#include <sstream>

namespace maxq {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kPerDeg = 180.0 / M_PI;  // C[1/rad] = kPerDeg * C[1/deg]

// Every physical quantity is a linear form in the unknowns w = [x; xdot; u] (length N = 2n + m).
// A 3-vector quantity is a 3 x N matrix; an equation "L w = 0" gives one descriptor row:
// E = L(xdot part), F = -L(x part), G = -L(u part).
using Forms = Eigen::MatrixXd;

enum StateIndex { P = 0, Q, R, PHI, THETA, PSI, ALPHA, BETA, kRigidStates };

struct Layout {
  int n = 0, m = 0, N = 0;
  int numTanks = 0;
  int numModes = 0;  // selected bending modes (docs/model.md#flexible-vehicle)
  std::vector<int> dp, dy, thr, ddp, ddy;  // input index per engine (-1 when absent)
  int gust = -1;
  int numEffectors = 0;
  int x(int i) const { return i; }
  int xd(int i) const { return n + i; }
  int u(int k) const { return 2 * n + k; }
  int tank(int j, int k) const { return kRigidStates + 4 * j + k; }  // k: 0 y, 1 ydot, 2 z, 3 zdot
  int mode(int i, int k) const {
    return kRigidStates + 4 * numTanks + 2 * i + k;
  }  // k: 0 eta, 1 etadot
};

Layout makeLayout(const VehicleData& v) {
  Layout L;
  L.numTanks = static_cast<int>(v.tanks.size());
  L.numModes = static_cast<int>(v.flex.modes.size());
  L.n = kRigidStates + 4 * L.numTanks + 2 * L.numModes;
  const int ne = static_cast<int>(v.engines.size());
  L.dp.assign(ne, -1);
  L.dy.assign(ne, -1);
  L.thr.assign(ne, -1);
  L.ddp.assign(ne, -1);
  L.ddy.assign(ne, -1);
  int k = 0;
  for (int i = 0; i < ne; ++i)
    if (v.engines[i].gimbaling) L.dp[i] = k++;
  for (int i = 0; i < ne; ++i)
    if (v.engines[i].gimbaling) L.dy[i] = k++;
  for (int i = 0; i < ne; ++i)
    if (v.engines[i].throttling) L.thr[i] = k++;
  L.numEffectors = k;
  if (v.options.tailWagsDog) {
    for (int i = 0; i < ne; ++i)
      if (v.engines[i].gimbaling) L.ddp[i] = k++;
    for (int i = 0; i < ne; ++i)
      if (v.engines[i].gimbaling) L.ddy[i] = k++;
  }
  L.gust = k++;
  L.m = k;
  L.N = 2 * L.n + L.m;
  return L;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& l) {  // skew(l) * v = l x v
  Eigen::Matrix3d S;
  S << 0, -l.z(), l.y(),  //
      l.z(), 0, -l.x(),   //
      -l.y(), l.x(), 0;
  return S;
}

struct EngineFrame {
  Eigen::Vector3d d, ep, ey;
};

EngineFrame engineFrame(const Engine& e) {
  const double E = e.elevationDeg * kDeg, Az = e.azimuthDeg * kDeg;
  EngineFrame f;
  f.d = Eigen::Vector3d(std::cos(E) * std::cos(Az), std::cos(E) * std::sin(Az), -std::sin(E));
  Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  Eigen::Vector3d ep = y - y.dot(f.d) * f.d;
  if (ep.norm() < 1e-9) ep = Eigen::Vector3d::UnitZ().cross(f.d);  // thrust along y: degenerate
  f.ep = ep.normalized();
  f.ey = f.d.cross(f.ep);
  return f;
}

// Engine force and moment perturbations about the CG (docs/model.md#engines, with the displaced-nozzle-mass term), 3 x N each.
// Flexible vehicle: the follower-thrust force T (sigma(G) eta) x d at each gimbal is included, and
// `perForce` / `perGimbalMoment` (when given) receive each engine's force and its moment about
// its own gimbal point (the nozzle reactions), the loads the modal equations project.
void engineForms(const VehicleData& v, const Layout& L, Forms& F, Forms& M,
                 std::vector<Forms>* perForce = nullptr,
                 std::vector<Forms>* perGimbalMoment = nullptr) {
  F = Forms::Zero(3, L.N);
  M = Forms::Zero(3, L.N);
  if (perForce) perForce->assign(v.engines.size(), Forms::Zero(3, L.N));
  if (perGimbalMoment) perGimbalMoment->assign(v.engines.size(), Forms::Zero(3, L.N));
  const Eigen::Vector3d xhat = Eigen::Vector3d::UnitX();
  const double Ax0 = v.flight.Ax;
  for (size_t i = 0; i < v.engines.size(); ++i) {
    const Engine& e = v.engines[i];
    const EngineFrame f = engineFrame(e);
    const Eigen::Vector3d lg = e.gimbal - v.mass.cg;
    const Eigen::Matrix3d Sg = skew(lg);
    const double T = e.thrustNominal;
    const double mel = e.nozzleMass * e.cgToGimbal;
    const Eigen::Vector3d fp = f.ep.cross(f.d), fy = f.ey.cross(f.d);
    auto addForceAt = [&](int w, const Eigen::Vector3d& force) {  // w: column of [x; xdot; u]
      F.col(w) += force;
      M.col(w) += Sg * force;
      if (perForce) (*perForce)[i].col(w) += force;
    };
    auto addGimbalMoment = [&](int w, const Eigen::Vector3d& moment) {
      M.col(w) += moment;
      if (perGimbalMoment) (*perGimbalMoment)[i].col(w) += moment;
    };
    auto addForce = [&](int col, const Eigen::Vector3d& force) { addForceAt(L.u(col), force); };
    if (L.dp[i] >= 0) {
      addForce(L.dp[i], T * fp);
      addForce(L.dy[i], T * fy);
      if (v.options.nozzleMassMoment) {
        addGimbalMoment(L.u(L.dp[i]), mel * Ax0 * fp.cross(xhat));
        addGimbalMoment(L.u(L.dy[i]), mel * Ax0 * fy.cross(xhat));
      }
    }
    if (L.ddp[i] >= 0) {
      addForce(L.ddp[i], mel * fp);
      addForce(L.ddy[i], mel * fy);
      addGimbalMoment(L.u(L.ddp[i]), -e.nozzleInertia * f.ep);
      addGimbalMoment(L.u(L.ddy[i]), -e.nozzleInertia * f.ey);
    }
    if (L.thr[i] >= 0) addForce(L.thr[i], T * f.d);
    // Follower thrust: the nozzle rides on the local structure, Delta d = (sum sigma_j(G) eta_j) x d.
    for (int j = 0; j < L.numModes; ++j)
      addForceAt(L.x(L.mode(j, 0)), T * v.flex.modes[j].sigmaGimbal[i].cross(f.d));
  }
}

std::string engineLabel(const VehicleData& v, int i) {
  std::string s = "engine " + std::to_string(i + 1);
  if (!v.engines[i].name.empty()) s += " (" + v.engines[i].name + ")";
  return s;
}

}  // namespace

Eigen::Vector3d thrustDirection(const Engine& engine) { return engineFrame(engine).d; }
EngineAxes engineAxes(const Engine& e) {
  const EngineFrame f = engineFrame(e);
  return {f.d, f.ep, f.ey};
}

double scaledSloshFrequency(double omega1g, double Ax) {
  return omega1g * std::sqrt(std::max(0.0, Ax) / kG0);
}

namespace {

// Throws MaxqError at the first error's input line, listing all errors, when validate(v)
// reports errors.
void throwOnInputErrors(const VehicleData& v) {
  Diagnostics diag = validate(v);
  if (!diag.hasErrors()) return;
  const Diagnostic* first = nullptr;
  std::ostringstream os;
  for (const auto& d : diag.all())
    if (d.severity == Severity::Error) {
      if (!first) first = &d;
    }
  os << "vehicle '" << v.title << "' has " << diag.errorCount()
     << " input error(s): " << first->message;
  if (diag.errorCount() > 1) {
    os << " (also:";
    for (const auto& d : diag.all())
      if (d.severity == Severity::Error && &d != first) os << " [" << d.format() << "]";
    os << ")";
  }
  throw MaxqError(os.str(), first->where);
}

// What every part of the assembly reads: the vehicle, its layout, the trim condition in rad,
// and the unit forms unit(col), X(i) = x_i, XD(i) = xdot_i (1 x N rows over w = [x; xdot; u]).
struct Assembly {
  const VehicleData& v;
  const Layout& L;
  int n = 0, N = 0;
  double m = 0.0, g = 0.0;                      // mass (slug), gravity (ft/s^2)
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();  // inertia tensor about the CG
  double V = 0.0, qbar = 0.0, Ax0 = 0.0;
  double alpha0 = 0.0, beta0 = 0.0, phi0 = 0.0, theta0 = 0.0;
  Eigen::Vector3d w0 = Eigen::Vector3d::Zero();   // nominal body rates (rad/s)
  double sf = 0.0, cf = 0.0, st = 0.0, ct = 0.0;  // sin/cos of phi0 and theta0

  Eigen::RowVectorXd unit(int col) const {
    Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(N);
    r(col) = 1.0;
    return r;
  }
  Eigen::RowVectorXd X(int i) const { return unit(L.x(i)); }
  Eigen::RowVectorXd XD(int i) const { return unit(L.xd(i)); }

  // Local structural motion (docs/model.md#flexible-vehicle), 3 x N, zero when rigid:
  // sum_i shapeOf(mode i) q_i with q = eta (kind 0), etadot (kind 1) or etaddot (kind 2).
  template <class ShapeOf>
  Forms modalSum(ShapeOf shapeOf, int kind) const {
    const auto& modes = v.flex.modes;
    Forms f = Forms::Zero(3, N);
    for (int i = 0; i < L.numModes; ++i) {
      const Eigen::Vector3d s = shapeOf(modes[i]);
      const int col = kind == 0   ? L.x(L.mode(i, 0))
                      : kind == 1 ? L.x(L.mode(i, 1))
                                  : L.xd(L.mode(i, 1));
      f.col(col) += s;
    }
    return f;
  }
};

// The trim condition of `v` in rad (and the sizes of L), for the assembly.
Assembly makeAssembly(const VehicleData& v, const Layout& L) {
  Assembly c{v, L};
  c.n = L.n;
  c.N = L.N;
  c.m = v.mass.mass;
  c.g = v.mass.gravity;
  c.I = v.mass.inertiaTensor();
  c.V = v.flight.velocity;
  c.qbar = v.flight.dynamicPressure;
  c.Ax0 = v.flight.Ax;
  c.alpha0 = v.flight.alphaDeg * kDeg;
  c.beta0 = v.flight.betaDeg * kDeg;
  c.phi0 = v.flight.phiDeg * kDeg;
  c.theta0 = v.flight.thetaDeg * kDeg;
  c.w0 = Eigen::Vector3d(v.flight.pDeg * kDeg, v.flight.qDeg * kDeg, v.flight.rDeg * kDeg);
  c.sf = std::sin(c.phi0);
  c.cf = std::cos(c.phi0);
  c.st = std::sin(c.theta0);
  c.ct = std::cos(c.theta0);
  return c;
}

// The 3 x N forms of the physical quantities the equations and outputs combine (docs/model.md);
// alphaA, betaA are 1 x N.
struct BodyForms {
  Forms omega, omegaDot;                         // body rate w and its derivative wdot
  Eigen::RowVectorXd alphaA, betaA;              // aero incidences, incl. gust
  Forms Faero, Maero;                            // aero force, and its moment about the CG
  Forms Feng, Meng;                              // engine force, and its moment about the CG
  std::vector<Forms> engForce, engGimbalMoment;  // per engine: force, moment about its gimbal
  Forms dg;                                      // gravity perturbation per unit mass
  Forms aO;                                      // kinematic acceleration of the CG
  Forms sloshForce;                              // sum m_s sddot_j
  Forms sloshMoment;                             // sum m_s (l_j x sddot_j + s_j x A_x0 xhat)
};

// Aero incidences incl. gust (docs/model.md#aerodynamics), 1 x N each:
// alpha_A = alpha - n_g,z u_gust / V, beta_A = beta - n_g,y u_gust / V.
void aeroIncidences(const Assembly& c, Eigen::RowVectorXd& alphaA, Eigen::RowVectorXd& betaA) {
  const VehicleData& v = c.v;
  const double gE = v.flight.gustElevationDeg * kDeg, gA = v.flight.gustAzimuthDeg * kDeg;
  const Eigen::Vector3d ng(std::sin(gE), std::cos(gE) * std::sin(gA), std::cos(gE) * std::cos(gA));
  alphaA = c.X(ALPHA);
  betaA = c.X(BETA);
  alphaA(c.L.u(c.L.gust)) = -ng.z() / c.V;
  betaA(c.L.u(c.L.gust)) = -ng.y() / c.V;
}

// Aerodynamic force and moment about the CG (docs/model.md#aerodynamics), 3 x N each; the
// moment about the moment reference center is shifted to the CG: M = M_mrc + (mrc - cg) x F.
void aeroForms(const Assembly& c, const Eigen::RowVectorXd& alphaA, const Eigen::RowVectorXd& betaA,
               Forms& Faero, Forms& Maero) {
  auto X = [&](int i) { return c.X(i); };
  auto XD = [&](int i) { return c.XD(i); };
  const AeroData& a = c.v.aero;
  const double qS = c.qbar * a.S, hb = a.b / (2.0 * c.V), hc = a.c / (2.0 * c.V);
  Faero = Forms::Zero(3, c.N);
  Forms Mmrc = Forms::Zero(3, c.N);
  Faero.row(1) = qS * (kPerDeg * a.cyBeta * betaA + kPerDeg * a.cyAlpha * alphaA +
                       a.cyP * hb * X(P) + a.cyR * hb * X(R) + a.cyBetaDot * hb * XD(BETA));
  Faero.row(2) = qS * (kPerDeg * a.czAlpha * alphaA + kPerDeg * a.czBeta * betaA +
                       a.czQ * hc * X(Q) + a.czAlphaDot * hc * XD(ALPHA));
  Mmrc.row(0) = qS * a.b *
                (kPerDeg * a.clBeta * betaA + kPerDeg * a.clAlpha * alphaA + a.clP * hb * X(P) +
                 a.clR * hb * X(R) + a.clBetaDot * hb * XD(BETA));
  Mmrc.row(1) = qS * a.c *
                (kPerDeg * a.cmAlpha * alphaA + kPerDeg * a.cmBeta * betaA + a.cmQ * hc * X(Q) +
                 a.cmAlphaDot * hc * XD(ALPHA));
  Mmrc.row(2) = qS * a.b *
                (kPerDeg * a.cnBeta * betaA + kPerDeg * a.cnAlpha * alphaA + a.cnP * hb * X(P) +
                 a.cnR * hb * X(R) + a.cnBetaDot * hb * XD(BETA));
  Maero = Mmrc + skew(a.mrc - c.v.mass.cg) * Faero;
}

// Gravity perturbation per unit mass, 3 x N, g_B = g[-sin th, sin ph cos th, cos ph cos th].
// Euler attitude: the partials of g_B with respect to phi and theta (psi does not enter).
// Body attitude: [phi theta psi] is a small rotation eps of the body frame from the nominal
// one, so a vector fixed in the local frame reads g_B0 + g_B0 x eps in the new body axes:
// dg = g_B0 x eps (docs/model.md, "Gravity perturbation"). Both are the same physics in two
// coordinates (eps = T^-1 dEuler with T the Euler-rate map), so the two models are similar.
Forms gravityPerturbation(const Assembly& c) {
  auto X = [&](int i) { return c.X(i); };
  const double g = c.g, sf = c.sf, cf = c.cf, st = c.st, ct = c.ct;
  Forms dg = Forms::Zero(3, c.N);
  if (c.v.options.attitude == AttitudeKind::Euler) {
    dg.row(0) = -g * ct * X(THETA);
    dg.row(1) = g * (cf * ct * X(PHI) - sf * st * X(THETA));
    dg.row(2) = g * (-sf * ct * X(PHI) - cf * st * X(THETA));
  } else {
    const Eigen::Vector3d gB0(-g * st, g * sf * ct, g * cf * ct);
    Forms eps = Forms::Zero(3, c.N);
    eps(0, c.L.x(PHI)) = 1.0;
    eps(1, c.L.x(THETA)) = 1.0;
    eps(2, c.L.x(PSI)) = 1.0;
    dg = skew(gB0) * eps;  // skew(a) b = a x b
  }
  return dg;
}

// Kinematic acceleration of the CG a_O (docs/model.md#kinematic-acceleration), 3 x N, V
// constant, with nominal rates.
Forms cgAcceleration(const Assembly& c) {
  auto X = [&](int i) { return c.X(i); };
  auto XD = [&](int i) { return c.XD(i); };
  const double V = c.V;
  Forms aO = Forms::Zero(3, c.N);
  aO.row(1) = V * (XD(BETA) + X(R) - c.alpha0 * X(P)) - c.w0.x() * V * X(ALPHA);
  aO.row(2) = V * (XD(ALPHA) - X(Q) + c.beta0 * X(P)) + c.w0.x() * V * X(BETA);
  return aO;
}

// Slosh reactions on the vehicle (docs/model.md#equations-of-motion), 3 x N each:
// force sum m_s sddot_j, moment sum m_s (l_j x sddot_j + s_j x A_x0 xhat).
void sloshForms(const Assembly& c, Forms& sloshForce, Forms& sloshMoment) {
  const VehicleData& v = c.v;
  const Layout& L = c.L;
  sloshForce = Forms::Zero(3, c.N);
  sloshMoment = Forms::Zero(3, c.N);
  for (int j = 0; j < L.numTanks; ++j) {
    const SloshTank& t = v.tanks[j];
    Forms s = Forms::Zero(3, c.N), sdd = Forms::Zero(3, c.N);
    s(1, L.x(L.tank(j, 0))) = 1.0;
    s(2, L.x(L.tank(j, 2))) = 1.0;
    sdd(1, L.xd(L.tank(j, 1))) = 1.0;
    sdd(2, L.xd(L.tank(j, 3))) = 1.0;
    sloshForce += t.mass * sdd;
    sloshMoment +=
        t.mass * (skew(t.location - v.mass.cg) * sdd + skew(Eigen::Vector3d(-c.Ax0, 0, 0)) * s);
    // s x (A xhat) = -(A xhat) x s = skew(-A xhat) s
  }
}

// All the body forms at the trim condition: rates, aero, engines, gravity, CG acceleration, slosh.
BodyForms bodyForms(const Assembly& c) {
  BodyForms b;
  b.omega = Forms::Zero(3, c.N);
  b.omegaDot = Forms::Zero(3, c.N);
  for (int k = 0; k < 3; ++k) {
    b.omega(k, c.L.x(P + k)) = 1.0;
    b.omegaDot(k, c.L.xd(P + k)) = 1.0;
  }
  aeroIncidences(c, b.alphaA, b.betaA);
  aeroForms(c, b.alphaA, b.betaA, b.Faero, b.Maero);
  engineForms(c.v, c.L, b.Feng, b.Meng, &b.engForce, &b.engGimbalMoment);  // docs/model.md#engines
  b.dg = gravityPerturbation(c);
  b.aO = cgAcceleration(c);
  sloshForms(c, b.sloshForce, b.sloshMoment);
  return b;
}

// Sets descriptor row `row` from the equation "lhs w = 0" (lhs 1 x N):
// E = lhs(xdot part), F = -lhs(x part), G = -lhs(u part).
void setRow(VehicleDescriptor& D, const Layout& L, int row, const Eigen::RowVectorXd& lhs) {
  const int n = L.n;
  D.E.row(row) = lhs.segment(n, n);
  D.F.row(row) = -lhs.segment(0, n);
  D.G.row(row) = -lhs.segment(2 * n, L.m);
}

// The rigid-body rows of E, F, G: rotation (p q r), kinematics (phi theta psi), translation
// (alpha beta).
void rigidBodyEquations(const Assembly& c, const BodyForms& b, VehicleDescriptor& D) {
  auto X = [&](int i) { return c.X(i); };
  auto XD = [&](int i) { return c.XD(i); };
  auto set = [&](int row, const Eigen::RowVectorXd& lhs) { setRow(D, c.L, row, lhs); };
  const double sf = c.sf, cf = c.cf, ct = c.ct;

  // Rotation about the CG: I wdot + slosh terms = dM - (w0 x I w + w x I w0).
  const Forms gyro = skew(c.w0) * c.I * b.omega - skew(c.I * c.w0) * b.omega;
  const Forms rot = c.I * b.omegaDot + b.sloshMoment - (b.Maero + b.Meng) + gyro;
  for (int k = 0; k < 3; ++k) set(P + k, rot.row(k));

  // Kinematics (docs/model.md#equations-of-motion).
  if (c.v.options.attitude == AttitudeKind::Euler) {
    set(PHI, XD(PHI) - (X(P) + std::tan(c.theta0) * (sf * X(Q) + cf * X(R))));
    set(THETA, XD(THETA) - (cf * X(Q) - sf * X(R)));
    set(PSI, XD(PSI) - (sf * X(Q) + cf * X(R)) / ct);
  } else {
    set(PHI, XD(PHI) - X(P));
    set(THETA, XD(THETA) - X(Q));
    set(PSI, XD(PSI) - X(R));
  }

  // Translation: m a_O + sum m_s sddot = dF_aero + dF_eng + m dg (rows alpha <- z, beta <- y).
  const Forms trans = c.m * b.aO + b.sloshForce - (b.Faero + b.Feng + c.m * b.dg);
  set(ALPHA, trans.row(2));
  set(BETA, trans.row(1));
}

// The slosh rows of E, F, G, four per tank:
// sddot + 2 zeta w sdot + w^2 s = -[A_O + wdot x l_s], A_O = a_O - dg.
void sloshEquations(const Assembly& c, const BodyForms& b, VehicleDescriptor& D) {
  auto X = [&](int i) { return c.X(i); };
  auto XD = [&](int i) { return c.XD(i); };
  auto set = [&](int row, const Eigen::RowVectorXd& lhs) { setRow(D, c.L, row, lhs); };
  const VehicleData& v = c.v;
  const Layout& L = c.L;
  for (int j = 0; j < L.numTanks; ++j) {
    const SloshTank& t = v.tanks[j];
    Forms drive = b.aO - b.dg - skew(t.location - v.mass.cg) * b.omegaDot;  // wdot x l = -l x wdot
    if (L.numModes > 0) drive += c.modalSum([j](const FlexMode& fm) { return fm.phiTank[j]; }, 2);
    const double wy = scaledSloshFrequency(t.freqY1g, c.Ax0),
                 wz = scaledSloshFrequency(t.freqZ1g, c.Ax0);
    const int y = L.tank(j, 0), yd = L.tank(j, 1), z = L.tank(j, 2), zd = L.tank(j, 3);
    set(y, XD(y) - X(yd));
    set(yd, XD(yd) + 2.0 * t.dampingY * wy * X(yd) + wy * wy * X(y) + drive.row(1));
    set(z, XD(z) - X(zd));
    set(zd, XD(zd) + 2.0 * t.dampingZ * wz * X(zd) + wz * wz * X(z) + drive.row(2));
  }
}

// The bending-mode rows of E, F, G, two per selected mode:
// M (etaddot + 2 zeta w etadot + w^2 eta) = sum_k [phi(G_k).F_k + sigma(G_k).T_k]
//                                          - sum_s phi(S_s).m_s sddot_s
void bendingEquations(const Assembly& c, const BodyForms& b, VehicleDescriptor& D) {
  auto X = [&](int i) { return c.X(i); };
  auto XD = [&](int i) { return c.XD(i); };
  auto set = [&](int row, const Eigen::RowVectorXd& lhs) { setRow(D, c.L, row, lhs); };
  const VehicleData& v = c.v;
  const Layout& L = c.L;
  for (int i = 0; i < L.numModes; ++i) {
    const FlexMode& fm = v.flex.modes[i];
    Eigen::RowVectorXd Qi = Eigen::RowVectorXd::Zero(c.N);
    for (size_t k = 0; k < v.engines.size(); ++k)
      Qi += fm.phiGimbal[k].transpose() * b.engForce[k] +
            fm.sigmaGimbal[k].transpose() * b.engGimbalMoment[k];
    for (int j = 0; j < L.numTanks; ++j) {
      Qi(L.xd(L.tank(j, 1))) -= v.tanks[j].mass * fm.phiTank[j].y();
      Qi(L.xd(L.tank(j, 3))) -= v.tanks[j].mass * fm.phiTank[j].z();
    }
    const int e = L.mode(i, 0), ed = L.mode(i, 1);
    set(e, XD(e) - X(ed));
    set(ed,
        fm.genMass * (XD(ed) + 2.0 * fm.damping * fm.omega * X(ed) + fm.omega * fm.omega * X(e)) -
            Qi);
  }
}

// The outputs as they are added: their forms (1 x N each) in `rows`, their signals and
// descriptions in D.
struct OutputList {
  VehicleDescriptor& D;
  std::vector<Eigen::RowVectorXd> rows;
  void add(const Eigen::RowVectorXd& form, std::string name, std::string unitText,
           std::string text) {
    rows.push_back(form);
    D.outputs.push_back({std::move(name), std::move(unitText)});
    D.outputText.push_back(std::move(text));
  }
};

// The sensor outputs: gyros p q r, attitude phi theta psi, alpha and beta incl. gust,
// accelerometers Nz Ny at their location, and [pdot qdot rdot]. AO is the CG specific force.
// Flexible vehicle: the gyro sees the local rotation rate, the attitude sensor the local rotation
// (through the linearized Euler-rate matrix with Euler attitude).
void sensorOutputs(const Assembly& c, const BodyForms& b, const Forms& AO, OutputList& out) {
  auto X = [&](int i) { return c.X(i); };
  auto XD = [&](int i) { return c.XD(i); };
  const VehicleData& v = c.v;
  const double sf = c.sf, cf = c.cf, st = c.st, ct = c.ct;
  const bool euler = v.options.attitude == AttitudeKind::Euler;
  const Forms gyroFlex = c.modalSum([](const FlexMode& fm) { return fm.sigmaGyro; }, 1);
  Forms attFlex = c.modalSum([](const FlexMode& fm) { return fm.sigmaAttitude; }, 0);
  if (euler) {
    Eigen::Matrix3d Te;
    Te << 1.0, sf * st / ct, cf * st / ct, 0.0, cf, -sf, 0.0, sf / ct, cf / ct;
    attFlex = Te * attFlex;
  }
  out.add(X(P) + gyroFlex.row(0), "p", "rad/s", "Roll rate gyro p");
  out.add(X(Q) + gyroFlex.row(1), "q", "rad/s", "Pitch rate gyro q");
  out.add(X(R) + gyroFlex.row(2), "r", "rad/s", "Yaw rate gyro r");
  out.add(X(PHI) + attFlex.row(0), "phi", "rad",
          euler ? "Roll Euler angle phi" : "Roll attitude w.r.t. nominal body frame");
  out.add(X(THETA) + attFlex.row(1), "theta", "rad",
          euler ? "Pitch Euler angle theta" : "Pitch attitude w.r.t. nominal body frame");
  out.add(X(PSI) + attFlex.row(2), "psi", "rad",
          euler ? "Yaw Euler angle psi" : "Yaw attitude w.r.t. nominal body frame");
  out.add(b.alphaA, "alpha", "rad", "Angle of attack, incl. gust (alpha + alpha_gust)");
  out.add(b.betaA, "beta", "rad", "Sideslip angle, incl. gust (beta + beta_gust)");
  Forms Aa = AO - skew(v.sensors.accelerometer - v.mass.cg) * b.omegaDot;
  if (c.L.numModes >
      0) {  // local modal acceleration, and the sensor axes tilted by the local slope
    const Forms tilt = c.modalSum([](const FlexMode& fm) { return fm.sigmaAccel; }, 0);
    Aa += c.modalSum([](const FlexMode& fm) { return fm.phiAccel; }, 2) +
          skew(Eigen::Vector3d(c.Ax0, 0.0, 0.0)) * tilt;
    // -(sigma eta) x (A_x0 xhat) = (A_x0 xhat) x (sigma eta)
  }
  out.add(Aa.row(2), "Nz", "ft/s^2", "Normal accelerometer Nz (specific force along +z, down)");
  out.add(Aa.row(1), "Ny", "ft/s^2", "Lateral accelerometer Ny (specific force along +y, right)");
  if (v.options.angularAccelerationOutputs) {
    out.add(XD(P), "pdot", "rad/s^2", "Roll acceleration pdot");
    out.add(XD(Q), "qdot", "rad/s^2", "Pitch acceleration qdot");
    out.add(XD(R), "rdot", "rad/s^2", "Yaw acceleration rdot");
  }
}

// The gimbal load torque on the nozzle of gimbaling engine i about its pitch (axis 0) or yaw
// (axis 1) gimbal axis e_k, 1 x N (docs/model.md#outputs-and-load-torque):
// TL = -I_e e.wdot - m_e l_n [ -(e x d).A_G + A_x0 d_x delta ],  A_G = A_O + wdot x l_g.
Eigen::RowVectorXd loadTorqueForm(const Assembly& c, const BodyForms& b, const Forms& AO, size_t i,
                                  int axis) {
  const VehicleData& v = c.v;
  const Layout& L = c.L;
  const Engine& e = v.engines[i];
  const EngineFrame f = engineFrame(e);
  const Eigen::Vector3d ek = axis == 0 ? f.ep : f.ey;
  Forms AGv = AO - skew(e.gimbal - v.mass.cg) * b.omegaDot;  // 3 x N
  Forms wdotG = b.omegaDot;  // flexible: + sum phi(G) etaddot, + sum sigma(G) etaddot
  if (L.numModes > 0) {
    AGv += c.modalSum([i](const FlexMode& fm) { return fm.phiGimbal[i]; }, 2);
    wdotG += c.modalSum([i](const FlexMode& fm) { return fm.sigmaGimbal[i]; }, 2);
  }
  const Eigen::Vector3d ekd = ek.cross(f.d);
  const int col = axis == 0 ? L.dp[i] : L.dy[i];
  Eigen::RowVectorXd tl =
      -e.nozzleInertia * (ek.transpose() * wdotG) -
      e.nozzleMass * e.cgToGimbal * (-(ekd.transpose() * AGv) + c.Ax0 * f.d.x() * c.unit(L.u(col)));
  return tl;
}

// TWD outputs: TLp_<i> for each gimbaling engine, then TLy_<i> (ft-lb).
void loadTorqueOutputs(const Assembly& c, const BodyForms& b, const Forms& AO, OutputList& out) {
  const VehicleData& v = c.v;
  for (int axis = 0; axis < 2; ++axis)
    for (size_t i = 0; i < v.engines.size(); ++i) {
      if (!v.engines[i].gimbaling) continue;
      const Eigen::RowVectorXd tl = loadTorqueForm(c, b, AO, i, axis);
      const std::string num = std::to_string(i + 1);
      out.add(tl, (axis == 0 ? "TLp_" : "TLy_") + num, "ft-lb",
              std::string(axis == 0 ? "Pitch" : "Yaw") + " gimbal load torque on the nozzle, " +
                  engineLabel(v, static_cast<int>(i)));
    }
}

// Hx, Hxd, Hu (p x n, p x n, p x m) from the output forms (p rows over [x; xdot; u]).
void setOutputMatrices(const Layout& L, const std::vector<Eigen::RowVectorXd>& rows,
                       VehicleDescriptor& D) {
  const int n = L.n;
  const int p = static_cast<int>(rows.size());
  D.Hx.resize(p, n);
  D.Hxd.resize(p, n);
  D.Hu.resize(p, L.m);
  for (int k = 0; k < p; ++k) {
    D.Hx.row(k) = rows[k].segment(0, n);
    D.Hxd.row(k) = rows[k].segment(n, n);
    D.Hu.row(k) = rows[k].segment(2 * n, L.m);
  }
}

// The state signals and descriptions: rigid body, slosh (per tank), bending modes (per mode).
void stateSignals(const Assembly& c, VehicleDescriptor& D) {
  const VehicleData& v = c.v;
  const Layout& L = c.L;
  const auto& modes = v.flex.modes;
  const bool euler = v.options.attitude == AttitudeKind::Euler;
  auto addState = [&](std::string name, std::string unitText, std::string text) {
    D.states.push_back({std::move(name), std::move(unitText)});
    D.stateText.push_back(std::move(text));
  };
  addState("p", "rad/s", "Roll rate p");
  addState("q", "rad/s", "Pitch rate q");
  addState("r", "rad/s", "Yaw rate r");
  addState("phi", "rad", euler ? "Roll Euler angle phi" : "Roll attitude (body)");
  addState("theta", "rad", euler ? "Pitch Euler angle theta" : "Pitch attitude (body)");
  addState("psi", "rad", euler ? "Yaw Euler angle psi" : "Yaw attitude (body)");
  addState("alpha", "rad", "Angle of attack alpha (inertial, without gust)");
  addState("beta", "rad", "Sideslip angle beta (inertial, without gust)");
  for (int j = 0; j < L.numTanks; ++j) {
    const std::string s = "slosh" + std::to_string(j + 1);
    const std::string who = "tank " + std::to_string(j + 1) +
                            (v.tanks[j].name.empty() ? "" : " (" + v.tanks[j].name + ")");
    addState(s + "_y", "ft", "Slosh mass lateral displacement y, " + who);
    addState(s + "_ydot", "ft/s", "Slosh mass lateral velocity ydot, " + who);
    addState(s + "_z", "ft", "Slosh mass normal displacement z, " + who);
    addState(s + "_zdot", "ft/s", "Slosh mass normal velocity zdot, " + who);
  }
  for (int i = 0; i < L.numModes; ++i) {
    const std::string k = std::to_string(modes[i].number);
    std::ostringstream f;
    f.precision(4);
    f << modes[i].omega / (2.0 * M_PI) << " Hz";
    addState("eta_" + k, "", "Bending mode " + k + " (" + f.str() + ") modal coordinate eta");
    addState("etadot_" + k, "1/s", "Bending mode " + k + " (" + f.str() + ") modal rate etadot");
  }
}

// The input signals and descriptions (m): dp, dy, thr [, ddp, ddy] per engine, and the gust.
void inputSignals(const VehicleData& v, const Layout& L, VehicleDescriptor& D) {
  D.inputs.resize(L.m);
  D.inputText.resize(L.m);
  for (size_t i = 0; i < v.engines.size(); ++i) {
    const std::string num = std::to_string(i + 1), who = engineLabel(v, static_cast<int>(i));
    if (L.dp[i] >= 0) {
      D.inputs[L.dp[i]] = {"dp_" + num, "rad"};
      D.inputText[L.dp[i]] = "Pitch gimbal deflection, " + who;
      D.inputs[L.dy[i]] = {"dy_" + num, "rad"};
      D.inputText[L.dy[i]] = "Yaw gimbal deflection, " + who;
    }
    if (L.thr[i] >= 0) {
      D.inputs[L.thr[i]] = {"thr_" + num, ""};
      D.inputText[L.thr[i]] = "Throttle dT/T_nom (dimensionless), " + who;
    }
    if (L.ddp[i] >= 0) {
      D.inputs[L.ddp[i]] = {"ddp_" + num, "rad/s^2"};
      D.inputText[L.ddp[i]] = "Pitch gimbal acceleration, " + who;
      D.inputs[L.ddy[i]] = {"ddy_" + num, "rad/s^2"};
      D.inputText[L.ddy[i]] = "Yaw gimbal acceleration, " + who;
    }
  }
  D.inputs[L.gust] = {"gust", "ft/s"};
  D.inputText[L.gust] = "Wind-gust velocity along the gust direction (air moving along n_g)";
}

}  // namespace

VehicleDescriptor buildVehicleDescriptor(const VehicleData& v) {
  throwOnInputErrors(v);
  const Layout L = makeLayout(v);
  const int n = L.n;

  // ---- trim condition, in rad, and the body forms (rates, aero, engines, gravity, slosh) ----
  const Assembly c = makeAssembly(v, L);
  const BodyForms b = bodyForms(c);

  // ---- equations ----
  VehicleDescriptor D;
  D.E = Eigen::MatrixXd::Zero(n, n);
  D.F = Eigen::MatrixXd::Zero(n, n);
  D.G = Eigen::MatrixXd::Zero(n, L.m);
  rigidBodyEquations(c, b, D);
  sloshEquations(c, b, D);
  bendingEquations(c, b, D);

  // ---- outputs ----
  // Specific force at the CG, from forces (docs/model.md#outputs-and-load-torque).
  const Forms AO = (b.Faero + b.Feng - b.sloshForce) / c.m;
  D.Sx = AO.leftCols(n);
  D.Sxd = AO.middleCols(n, n);
  D.Su = AO.rightCols(L.m);
  OutputList out{D, {}};
  sensorOutputs(c, b, AO, out);
  if (v.options.tailWagsDog) loadTorqueOutputs(c, b, AO, out);
  setOutputMatrices(L, out.rows, D);

  // ---- signal names ----
  stateSignals(c, D);
  inputSignals(v, L, D);
  D.numEffectors = L.numEffectors;
  return D;
}

StateSpace descriptorToStateSpace(const VehicleDescriptor& D, const std::string& title) {
  // Equilibrate the rows (moment, force and slosh rows differ by many orders of magnitude), then
  // LU with partial pivoting. PartialPivLU does not report singularity: check its rcond estimate.
  const Eigen::VectorXd rowMax = D.E.cwiseAbs().rowwise().maxCoeff();
  const Eigen::VectorXd rs = rowMax.unaryExpr([](double x) { return x > 0.0 ? 1.0 / x : 1.0; });
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(rs.asDiagonal() * D.E);
  const double rc = lu.rcond();
  if (!(rc > 1e-14)) {
    std::ostringstream os;
    os << "vehicle '" << title << "': the descriptor matrix E is singular (rcond " << rc
       << "); check the slosh masses and the aero alphadot/betadot derivatives";
    throw MaxqError(os.str());
  }
  StateSpace s;
  s.title = title;
  s.A = lu.solve(rs.asDiagonal() * D.F);
  s.B = lu.solve(rs.asDiagonal() * D.G);
  s.C = D.Hx + D.Hxd * s.A;
  s.D = D.Hu + D.Hxd * s.B;
  s.states = D.states;
  s.inputs = D.inputs;
  s.outputs = D.outputs;
  s.validate();
  return s;
}

StateSpace buildVehicleModel(const VehicleData& vehicle) {
  return descriptorToStateSpace(buildVehicleDescriptor(vehicle), vehicle.title);
}

Eigen::MatrixXd rigidEffectiveness(const VehicleData& v) {
  const Layout L = makeLayout(v);
  Forms F, M;
  engineForms(v, L, F, M);
  const Eigen::Matrix3d I = v.mass.inertiaTensor();
  Eigen::MatrixXd Bc(6, L.numEffectors);
  const Eigen::MatrixXd Mu = M.middleCols(2 * L.n, L.numEffectors);
  Bc.topRows(3) = I.ldlt().solve(Mu);
  Bc.bottomRows(3) = F.middleCols(2 * L.n, L.numEffectors) / v.mass.mass;
  return Bc;
}

Eigen::MatrixXd modelEffectiveness(const VehicleDescriptor& desc, const StateSpace& model) {
  const int ne = desc.numEffectors;
  Eigen::MatrixXd out(6, ne);
  out.topRows(3) = model.B.topRows(3).leftCols(ne);
  out.bottomRows(3) = (desc.Sxd * model.B + desc.Su).leftCols(ne);
  return out;
}

}  // namespace maxq
