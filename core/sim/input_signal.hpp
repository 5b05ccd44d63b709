// InputSignal: an external input u(t) of a simulation, the sum of analytic terms and tables.
//
// | kind            | u(t) for t >= t0 (0 before t0 unless noted)                                  |
// |-----------------|-------------------------------------------------------------------------------|
// | constant(c)     | c for all t                                                                   |
// | step(A, t0)     | A                                                                             |
// | ramp(s, t0, t1) | s (t - t0) up to t1, then held at s (t1 - t0) (t1 = +inf: no end)            |
// | lag(A, t0, tau) | A (1 - exp(-(t - t0)/tau)): a step through 1/(tau s + 1)                      |
// | secondOrder(A, t0, wn, zeta) | A times the unit-step response of wn^2/(s^2 + 2 zeta wn s + wn^2) |
// | sine(A, w, phi, t0) | A sin(w (t - t0) + phi), w in rad/s, phi in rad                          |
// | table(t_k, u_k) | piecewise linear through (t_k, u_k); u_0 before t_0, u_last after t_last       |
//
// Signals add: step(-2, 0) + lag(30, 1, 0.5) is one signal. All terms are exact (closed form),
// so the integrator sees no interpolation error except in tables (which are exact as tables).
//
// Breakpoints are the times where u or one of its derivatives is discontinuous (t0 of a step,
// the start of a lag or sine, both ends of a ramp, every table point). The simulator stops and
// restarts the integrator at each of them. value(t) is right-continuous; value(t, true) is the
// left limit (the value just before t), used at the end of an integration segment.
//
// Generator (used by the exact simulator): on every open interval between breakpoints the
// signal is the output of a small linear system with no input,
//   u(t) = c g(t),  dg/dt = G g,   g(t) = generatorState(t) (right-continuous at breakpoints)
// one block per term: constant/step 1 state (G = 0); ramp and table 2 states (value, slope;
// G = [0 1; 0 0]); lag 2 states (A, -A exp(-(t - t0)/tau); G = diag(0, -1/tau)); second-order
// filter 3 states (A, y - A, dy/dt); sine 2 states (value, derivative; G = [0 1; -w^2 0]).
// So expm(G h) g(t) = g(t + h) exactly while no breakpoint lies inside (t, t + h).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace maxq {

class InputSignal {
 public:
  InputSignal() = default;  // u(t) = 0

  static InputSignal constant(double value);
  static InputSignal step(double amplitude, double t0 = 0.0);
  static InputSignal ramp(double slope, double t0 = 0.0, double tEnd = INFINITY_TIME);
  // A step of `amplitude` at t0 smoothed by a first-order lag with time constant tau > 0.
  static InputSignal lag(double amplitude, double t0, double tau);
  // A step of `amplitude` at t0 through wn^2/(s^2 + 2 zeta wn s + wn^2); wn > 0, zeta > 0.
  static InputSignal secondOrder(double amplitude, double t0, double wn, double zeta);
  static InputSignal sine(double amplitude, double omega, double phase = 0.0, double t0 = 0.0);
  // Piecewise linear; times strictly increasing, same length as values, at least 1 point.
  static InputSignal table(std::vector<double> times, std::vector<double> values);

  InputSignal& operator+=(const InputSignal& other);
  friend InputSignal operator+(InputSignal a, const InputSignal& b) { return a += b; }

  double value(double t, bool leftLimit = false) const;
  // Sorted, unique breakpoints (see above).
  std::vector<double> breakpoints() const;
  bool isZero() const { return m_terms.empty(); }

  struct Generator {
    Eigen::MatrixXd G;     // k x k
    Eigen::RowVectorXd c;  // 1 x k
  };
  Generator generator() const;
  Eigen::VectorXd generatorState(double t) const;  // k entries; u(t) = c g
  // One line, e.g. "step(-0.0349 at 0) + lag(30 at 1, tau 0.5)".
  std::string describe() const;

  static constexpr double INFINITY_TIME = 1e300;

 private:
  enum class Kind { Constant, Step, Ramp, Lag, SecondOrder, Sine, Table };
  struct Term {
    Kind kind = Kind::Constant;
    double a = 0, t0 = 0, p1 = 0, p2 = 0;  // amplitude/slope, start, kind-specific
    std::vector<double> times, values;     // Table only
  };
  static double termValue(const Term& term, double t, bool leftLimit);
  static int termGeneratorSize(const Term& term);
  std::vector<Term> m_terms;
};

}  // namespace maxq
