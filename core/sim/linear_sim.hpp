// Linear simulation of one StateSpace from a given initial state (default: rest) with a
// piecewise-linear input (first-order hold between the samples), outputs at the sample times.
//
//   dx/dt = A x + B u(t),  y = C x + D u,  u linear between (t_k, u_k) and (t_k+1, u_k+1)
//
// | argument | size  |   Methods:
// |----------|-------|   - ExactFoh: for each distinct step h = t_k+1 - t_k, the exact map
// | t        | N     |       x_k+1 = Phi x_k + G1 u_k + G2 (u_k+1 - u_k)
// | u        | N x m |     from expm(h [A B 0; 0 0 I/h; 0 0 0]) = [Phi G1 G2; 0 I I; 0 0 I]
// | x0       | n     |     (Eigen MatrixFunctions, Pade + scaling and squaring). Steps equal to
// | y (out)  | N x p |     1e-10 relative share one exponential. Same model as Octave's lsim
// | x (out)  | N x n |     (c2d 'foh'), which is exact for piecewise-linear input.
//                         - Cvode: the general simulator (simulator.hpp) with the table as input,
//                           restarting at every sample (each is a kink of u).
#pragma once

#include <Eigen/Dense>

#include "linear/state_space.hpp"
#include "sim/integrator_options.hpp"

namespace maxq {

struct LinearSimOptions {
  enum class Method { ExactFoh, Cvode };
  Method method = Method::ExactFoh;
  IntegratorOptions integrator;  // Cvode only
  bool keepStates = false;       // fill LinearSimResult::x
  void validate() const;
};

struct LinearSimResult {
  Eigen::VectorXd t;
  Eigen::MatrixXd y;  // N x p
  Eigen::MatrixXd x;  // N x n when keepStates, else empty
};

// Throws MaxqError when sizes disagree (naming them), t does not increase strictly, or any
// value is not finite.
LinearSimResult simulateLinear(const StateSpace& sys, const Eigen::VectorXd& t,
                               const Eigen::MatrixXd& u, const LinearSimOptions& options = {},
                               const Eigen::VectorXd& x0 = Eigen::VectorXd());

// The FOH matrices for one step h > 0: Phi (n x n), G1 and G2 (n x m).
struct FohStep {
  Eigen::MatrixXd Phi, G1, G2;
};
FohStep fohDiscretize(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double h);

}  // namespace maxq
