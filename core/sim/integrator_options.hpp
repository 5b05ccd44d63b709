// Options of the time-domain simulations: the exact matrix-exponential stepper (default) or the
// CVODE integrator (SUNDIALS 6.4), which serves as its independent cross-check.
//
// Exact (simulator.hpp, "Exact method"): steps of at most the output interval (or maxStep when
// set) with the exact transition matrices; relTol, absTol, initialStep, maxOrder,
// maxStepsPerOutput, stabilityLimitDetection and linearSolver are not used.
//
// CVODE:
// The systems are linear between events, so the Jacobian is the constant closed-loop A of the
// current phase and saturation mode, and it is always used exactly (never finite-differenced):
//  - LinearSolver::Schur (default): each mode configuration's A is reduced once to real Schur
//    form A = Q T Q^T (Q orthogonal, T upper quasi-triangular, cached per configuration); CVODE
//    integrates xi = Q^T x, and every Newton system (I - gamma T) d = r is solved by
//    quasi-triangular back substitution in O(n^2) with no factorisation (a SUNDIALS
//    matrix-embedded linear solver). The error test then acts on xi; Q is orthogonal, so the
//    2-norm of the local error is the same as in x.
//  - LinearSolver::Dense: SUNDIALS' dense LU on I - gamma A with A supplied as the Jacobian;
//    error control per state |e_i| <= relTol |x_i| + absTol.
#pragma once

#include <string>

namespace maxq {

// The SUNDIALS (CVODE) version the core was built with, e.g. "6.4.1" (for the About box).
std::string sundialsVersion();

struct IntegratorOptions {
  // Exact: no CVODE; the matrix-exponential stepper of simulator.hpp ("Exact method"), exact for
  // the linear dynamics between events up to rounding; tolerances and step options are unused.
  enum class Method { Bdf, Adams, Exact };
  // BDF (orders 1..5, Newton with the exact Jacobian) suits stiff systems (fast actuators beside
  // slow attitude modes); Adams (orders 1..12, also Newton) is cheaper for non-stiff ones.
  Method method = Method::Exact;
  enum class LinearSolver { Schur, Dense };
  LinearSolver linearSolver = LinearSolver::Schur;
  double relTol = 1e-8;                 // > 0 and < 1
  double absTol = 1e-10;                // > 0; in the units of the states
  double maxStep = 0.0;                 // 0 = no limit; else > 0 (seconds)
  double initialStep = 0.0;             // 0 = CVODE's estimate; else > 0
  int maxOrder = 0;                     // 0 = method maximum (5 BDF, 12 Adams); else 1..max
  long maxStepsPerOutput = 500000;      // CVODE mxstep between two output times; >= 1
  bool stabilityLimitDetection = true;  // BDF only: guard orders 3..5 near the imaginary axis
  int maxEvents = 100000;  // saturation entries/exits per run before giving up (chatter); >= 1

  // Throws MaxqError "IntegratorOptions.<field> = <value>: <rule>" on the first bad field
  // (common/option_check.hpp).
  void validate() const;
};

std::string methodName(IntegratorOptions::Method m);

}  // namespace maxq
