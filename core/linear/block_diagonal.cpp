#include "linear/block_diagonal.hpp"

#include <cmath>
#include <string>

#include "common/diagnostics.hpp"

namespace maxq {

Eigen::VectorXd balanceDiagonal(Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  const double radix = 2.0, radix2 = 4.0;
  for (int sweep = 0; sweep < 100; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = A.col(i).cwiseAbs().sum() - std::abs(A(i, i));
      double r = A.row(i).cwiseAbs().sum() - std::abs(A(i, i));
      if (c == 0.0 || r == 0.0 || !std::isfinite(c) || !std::isfinite(r)) continue;
      const double s = c + r;
      double f = 1.0;
      double g = r / radix;
      while (c < g && f < 1e150) {
        f *= radix;
        c *= radix2;
      }
      g = r * radix;
      while (c >= g && f > 1e-150) {
        f /= radix;
        c /= radix2;
      }
      if ((c + r) / f < 0.95 * s) {
        changed = true;
        A.row(i) /= f;
        A.col(i) *= f;
        d(i) *= f;
      }
    }
    if (!changed) break;
  }
  return d;
}

namespace {

// The diagonal blocks of a real quasi-triangular T: sizes 1 or 2 (a nonzero subdiagonal entry).
std::vector<DiagonalBlock> schurBlocks(const Eigen::MatrixXd& T) {
  std::vector<DiagonalBlock> b;
  const int n = static_cast<int>(T.rows());
  for (int i = 0; i < n;) {
    const int s = (i + 1 < n && T(i + 1, i) != 0.0) ? 2 : 1;
    b.push_back({i, s});
    i += s;
  }
  return b;
}

bool finiteBounded(const Eigen::MatrixXd& X, double bound) {
  for (Eigen::Index j = 0; j < X.cols(); ++j)
    for (Eigen::Index i = 0; i < X.rows(); ++i)
      if (!std::isfinite(X(i, j)) || std::abs(X(i, j)) > bound) return false;
  return true;
}

// Solves T11 X - X T22 = -T12 with T11 = T(s0:k, s0:k), T22 = T(k:n, k:n), T12 = T(s0:k, k:n),
// column block by column block of the quasi-triangular T22 (blocks `tail`). Returns false as soon
// as a column block is non-finite or exceeds `bound`.
bool quasiTriangularSylvester(const Eigen::MatrixXd& T, int s0, int k,
                              const std::vector<DiagonalBlock>& tail, double bound,
                              Eigen::MatrixXd& X) {
  const int n = static_cast<int>(T.rows());
  const int k1 = k - s0, k2 = n - k;
  X.setZero(k1, k2);
  const Eigen::MatrixXd T11 = T.block(s0, s0, k1, k1);
  for (const auto& blk : tail) {
    const int j = blk.start - k;  // column of X
    // R = -T12(:, j..) + X(:, 0..j) T22(0..j, j..)
    Eigen::MatrixXd R = -T.block(s0, blk.start, k1, blk.size);
    if (j > 0) R.noalias() += X.leftCols(j) * T.block(k, blk.start, j, blk.size);
    Eigen::MatrixXd Xj;
    if (blk.size == 1) {
      Eigen::MatrixXd M = T11;
      M.diagonal().array() -= T(blk.start, blk.start);
      Xj = M.partialPivLu().solve(R);
    } else {
      // (I2 kron T11 - T22jj^T kron I) vec(Xj) = vec(R)
      const Eigen::Matrix2d S = T.block(blk.start, blk.start, 2, 2);
      Eigen::MatrixXd M = Eigen::MatrixXd::Zero(2 * k1, 2 * k1);
      for (int c = 0; c < 2; ++c) {
        M.block(c * k1, c * k1, k1, k1) = T11;
        for (int r = 0; r < 2; ++r) M.block(c * k1, r * k1, k1, k1).diagonal().array() -= S(r, c);
      }
      Eigen::VectorXd rhs(2 * k1);
      rhs << R.col(0), R.col(1);
      const Eigen::VectorXd v = M.partialPivLu().solve(rhs);
      Xj.resize(k1, 2);
      Xj.col(0) = v.head(k1);
      Xj.col(1) = v.tail(k1);
    }
    if (!finiteBounded(Xj, bound)) return false;
    X.middleCols(j, blk.size) = Xj;
  }
  return true;
}

}  // namespace

BlockDiagonalForm blockDiagonalize(const Eigen::MatrixXd& Ain, double couplingBound) {
  const int n = static_cast<int>(Ain.rows());
  if (Ain.cols() != n)
    throw MaxqError("blockDiagonalize: the matrix is " + std::to_string(Ain.rows()) + " x " +
                    std::to_string(Ain.cols()) + ", not square");
  if (!Ain.allFinite()) throw MaxqError("blockDiagonalize: the matrix has non-finite entries");
  BlockDiagonalForm f;
  if (n == 0) return f;
  Eigen::MatrixXd A = Ain;
  const Eigen::VectorXd d = balanceDiagonal(A);
  Eigen::RealSchur<Eigen::MatrixXd> rs(A, true);
  if (rs.info() != Eigen::Success)
    throw MaxqError("blockDiagonalize: the real Schur form of the " + std::to_string(n) + " x " +
                    std::to_string(n) + " matrix did not converge");
  Eigen::MatrixXd T = rs.matrixT();
  const Eigen::MatrixXd& Q = rs.matrixU();
  f.V = d.asDiagonal() * Q;
  f.Vinv = Q.transpose() * d.cwiseInverse().asDiagonal();
  const std::vector<DiagonalBlock> sb = schurBlocks(T);
  Eigen::MatrixXd X;
  size_t first = 0;  // index in sb of the first Schur block of the current leading block
  while (first < sb.size()) {
    const int s0 = sb[first].start;
    size_t last = first;  // the leading block is sb[first..last]
    bool split = false;
    for (; last + 1 < sb.size(); ++last) {
      const int k = sb[last + 1].start;
      const std::vector<DiagonalBlock> tail(sb.begin() + static_cast<std::ptrdiff_t>(last + 1),
                                            sb.end());
      if (quasiTriangularSylvester(T, s0, k, tail, couplingBound, X)) {
        // V <- V S, V^-1 <- S^-1 V^-1 with S = [I X; 0 I] on rows/cols s0..n.
        f.V.rightCols(n - k).noalias() += f.V.middleCols(s0, k - s0) * X;
        f.Vinv.middleRows(s0, k - s0).noalias() -= X * f.Vinv.bottomRows(n - k);
        T.block(s0, k, k - s0, n - k).setZero();
        split = true;
        break;
      }
    }
    const int end = split ? sb[last + 1].start : n;
    f.blocks.push_back({s0, end - s0});
    first = last + 1;
  }
  f.T = Eigen::MatrixXd::Zero(n, n);
  for (const auto& b : f.blocks)
    f.T.block(b.start, b.start, b.size, b.size) = T.block(b.start, b.start, b.size, b.size);
  return f;
}

}  // namespace maxq
