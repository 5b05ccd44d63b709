// blockDiagonalize: A = V diag(T_k) V^-1 with bounded coupling, on random, badly scaled and
// defective matrices, and the exact transition matrix it gives.

#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "test_support.hpp"
#include "common/diagnostics.hpp"
#include "linear/block_diagonal.hpp"
#include "random_systems.hpp"

using namespace maxq;
using Eigen::MatrixXd;

namespace {

double relResidual(const MatrixXd& A, const BlockDiagonalForm& f) {
  return (f.V * f.T * f.Vinv - A).norm() / std::max(1.0, A.norm());
}

void expectBlockDiagonal(const BlockDiagonalForm& f) {
  const auto n = f.T.rows();
  int covered = 0;
  for (const auto& b : f.blocks) {
    MAXQ_VERIFY_EQ(b.start, covered);
    covered += b.size;
  }
  MAXQ_VERIFY_EQ(covered, n);
  // T is zero outside its blocks, V^-1 is the inverse of V.
  MatrixXd outside = f.T;
  for (const auto& b : f.blocks) outside.block(b.start, b.start, b.size, b.size).setZero();
  MAXQ_VERIFY_EQ(outside.norm(), 0.0);
  MAXQ_VERIFY_LT((f.Vinv * f.V - MatrixXd::Identity(n, n)).norm(), 1e-10 * n);
}

}  // namespace

class TestBlockDiagonal : public QObject {
  Q_OBJECT
 private slots:
  void randomMatricesSplitIntoOneByOneAndTwoByTwoBlocks();
  void jordanBlockAndRepeatedPolesStayTogether();
  void badlyScaledMatrixAndExactTransition();
  void rejectsNonSquareAndNonFinite();
};

void TestBlockDiagonal::randomMatricesSplitIntoOneByOneAndTwoByTwoBlocks() {
  std::mt19937 rng(11);
  for (int n : {1, 2, 7, 40, 100}) {
    const MatrixXd A = test::randomMatrix(rng, n, n);
    const BlockDiagonalForm f = blockDiagonalize(A);
    expectBlockDiagonal(f);
    MAXQ_VERIFY_LT(relResidual(A, f), 1e-12, "n " << n);
    int real = 0, pairs = 0;
    for (const auto& b : f.blocks) {
      MAXQ_VERIFY_LE(b.size, 2, "a random matrix has distinct eigenvalues");
      (b.size == 1 ? real : pairs)++;
    }
    MAXQ_VERIFY_EQ(real + 2 * pairs, n);
    // Eigenvalues of the blocks are those of A.
    Eigen::VectorXcd ev = A.eigenvalues(), eb = f.T.eigenvalues();
    std::vector<double> a, b;
    for (int i = 0; i < n; ++i) a.push_back(std::abs(ev(i))), b.push_back(std::abs(eb(i)));
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    for (int i = 0; i < n; ++i) MAXQ_VERIFY_NEAR(a[i], b[i], 1e-9 * (1 + a[i]));
  }
}

void TestBlockDiagonal::jordanBlockAndRepeatedPolesStayTogether() {
  // A rigid-body double pole at 0 (Jordan block) hidden by a similarity, beside a stable pole.
  MatrixXd J = MatrixXd::Zero(3, 3);
  J(0, 1) = 1.0;
  J(2, 2) = -2.0;
  std::mt19937 rng(5);
  const MatrixXd S = test::randomMatrix(rng, 3, 3) + 3 * MatrixXd::Identity(3, 3);
  const MatrixXd A = S * J * S.inverse();
  const BlockDiagonalForm f = blockDiagonalize(A);
  expectBlockDiagonal(f);
  MAXQ_VERIFY_LT(relResidual(A, f), 1e-12);
  MAXQ_VERIFY_EQ(f.blocks.size(), 2u);
  std::vector<int> sizes{f.blocks[0].size, f.blocks[1].size};
  std::sort(sizes.begin(), sizes.end());
  MAXQ_VERIFY_EQ(sizes, (std::vector<int>{1, 2}));
  // The coupling bound keeps V well conditioned.
  Eigen::JacobiSVD<MatrixXd> svd(f.V);
  MAXQ_VERIFY_LT(svd.singularValues()(0) / svd.singularValues()(2), 1e7);
}

void TestBlockDiagonal::badlyScaledMatrixAndExactTransition() {
  // Units spread over 10 decades (ft, rad, lbf), as in a vehicle model.
  std::mt19937 rng(3);
  MatrixXd A = test::randomMatrix(rng, 30, 30);
  Eigen::VectorXd d(30);
  for (int i = 0; i < 30; ++i) d(i) = std::pow(10.0, (i % 11) - 5);
  A = d.asDiagonal() * A * d.cwiseInverse().asDiagonal();
  const BlockDiagonalForm f = blockDiagonalize(A);
  expectBlockDiagonal(f);
  // expm(A h) from the blocks, against Eigen's Pade exponential of the balanced matrix.
  const double h = 0.05;
  MatrixXd Eb = MatrixXd::Zero(30, 30);
  for (const auto& b : f.blocks)
    Eb.block(b.start, b.start, b.size, b.size) =
        (f.T.block(b.start, b.start, b.size, b.size) * h).exp();
  const MatrixXd E1 = f.V * Eb * f.Vinv;
  MatrixXd Ab = A;
  const Eigen::VectorXd s = balanceDiagonal(Ab);
  const MatrixXd E2 = s.asDiagonal() * MatrixXd((Ab * h).exp()) * s.cwiseInverse().asDiagonal();
  // Compare in the balanced scaling (entries of E span the same decades as A).
  const MatrixXd diff = s.cwiseInverse().asDiagonal() * (E1 - E2) * s.asDiagonal();
  MAXQ_VERIFY_LT(
      diff.norm() / std::max(1.0, (s.cwiseInverse().asDiagonal() * E2 * s.asDiagonal()).norm()),
      1e-11);
}

void TestBlockDiagonal::rejectsNonSquareAndNonFinite() {
  QVERIFY_THROWS_EXCEPTION(MaxqError, blockDiagonalize(MatrixXd::Zero(2, 3)));
  MatrixXd A = MatrixXd::Identity(2, 2);
  A(0, 1) = NAN;
  QVERIFY_THROWS_EXCEPTION(MaxqError, blockDiagonalize(A));
  MAXQ_VERIFY_EQ(blockDiagonalize(MatrixXd(0, 0)).blocks.size(), 0u);
}

QTEST_GUILESS_MAIN(TestBlockDiagonal)
#include "test_block_diagonal.moc"
