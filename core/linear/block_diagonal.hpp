// Real block-diagonal similarity of a square matrix (Bavely & Stewart 1979).
//
//   A = V diag(T_1, ..., T_b) V^-1,   A, V, V^-1: n x n real,  T_k: s_k x s_k real
//
// Steps: diagonal balancing A_b = D^-1 A D (powers of 2, exact), real Schur A_b = Q T Q^T (T upper
// quasi-triangular, 2x2 blocks for complex pairs), then leading diagonal blocks of T are split
// off one at a time: T = [T11 T12; 0 T22] becomes diag(T11, T22) with S = [I X; 0 I] where
// T11 X - X T22 = -T12 (a real quasi-triangular Sylvester equation). A split is accepted only when
// every |X_ij| <= couplingBound; otherwise T11 grows by the next diagonal block and the split is
// tried again. So cond(V) stays bounded by roughly (1 + couplingBound)^2 per split level, and
// clustered or defective eigenvalues (a double pole at 0, a Jordan block) stay together in one
// block instead of producing a huge, ill-conditioned eigenvector matrix.
//
// V = D Q S_1 S_2 ...,  V^-1 = ... S_2^-1 S_1^-1 Q^T D^-1, both formed explicitly (O(n^3)).
// A well-separated spectrum ends with every block of size 1 (real pole) or 2 (complex pair, kept
// in the real Schur standardised form [a b; c a], b c < 0).
//
// Used by the exact (matrix-exponential) simulator: in the coordinates xi = V^-1 x the
// transition matrix expm(A h) = V diag(expm(T_k h)) V^-1 is block diagonal, so one step costs
// O(sum s_k^2) instead of O(n^2).
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace maxq {

struct DiagonalBlock {
  int start = 0;  // first row/column of the block in T
  int size = 0;   // 1 or 2 for a well-separated eigenvalue, larger for a cluster
};

struct BlockDiagonalForm {
  Eigen::MatrixXd V, Vinv;            // n x n
  Eigen::MatrixXd T;                  // n x n, zero outside the diagonal blocks
  std::vector<DiagonalBlock> blocks;  // in order, covering 0..n-1
};

// Throws MaxqError when the real Schur iteration does not converge or A has non-finite entries.
BlockDiagonalForm blockDiagonalize(const Eigen::MatrixXd& A, double couplingBound = 1e3);

// Diagonal balancing with powers of 2 (Parlett-Reinsch, no permutations): A <- D^-1 A D; returns
// the diagonal d of D. Off-diagonal row and column 1-norms are brought close to each other.
Eigen::VectorXd balanceDiagonal(Eigen::MatrixXd& A);

}  // namespace maxq
