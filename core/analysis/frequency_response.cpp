#include "analysis/frequency_response.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>
#include <thread>

#include "common/diagnostics.hpp"
#include "common/option_check.hpp"
#include "linear/block_diagonal.hpp"

namespace maxq {

namespace {

using cd = std::complex<double>;

std::string numText(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

void FreqOptions::validate() const {
  MAXQ_CHECK_OPTION(threads >= 0, FreqOptions, threads, "must be >= 0 (0 = hardware concurrency)");
  MAXQ_CHECK_OPTION(minPointsPerThread >= 1, FreqOptions, minPointsPerThread, "must be >= 1");
  MAXQ_CHECK_OPTION(blockCouplingBound >= 1.0 && std::isfinite(blockCouplingBound), FreqOptions,
                    blockCouplingBound, "must be finite and >= 1");
  MAXQ_CHECK_OPTION(cancellationRatio > 0.0 && cancellationRatio <= 1.0, FreqOptions,
                    cancellationRatio, "must be in (0, 1]");
  MAXQ_CHECK_OPTION(method == FreqMethod::Schur || method == FreqMethod::Hessenberg, FreqOptions,
                    method, "must be Schur or Hessenberg");
}

Eigen::Map<const Eigen::MatrixXcd> FrequencyResponse::at(size_t k) const {
  return Eigen::Map<const Eigen::MatrixXcd>(
      values.data() + k * static_cast<size_t>(noutputs) * ninputs, noutputs, ninputs);
}

std::vector<std::complex<double>> FrequencyResponse::channel(int out, int in) const {
  if (out < 0 || out >= noutputs || in < 0 || in >= ninputs)
    throw MaxqError("channel (output " + std::to_string(out + 1) + ", input " +
                    std::to_string(in + 1) + ") out of range: response has " +
                    std::to_string(noutputs) + " outputs and " + std::to_string(ninputs) +
                    " inputs");
  std::vector<cd> c(size());
  for (size_t k = 0; k < size(); ++k) c[k] = value(k, out, in);
  return c;
}

std::vector<double> logspace(double decadeLo, double decadeHi, int n) {
  std::vector<double> w;
  if (n <= 0) return w;
  w.resize(n);
  if (n == 1) {
    w[0] = std::pow(10.0, decadeHi);
    return w;
  }
  for (int k = 0; k < n; ++k)
    w[k] = std::pow(10.0, decadeLo + (decadeHi - decadeLo) * k / (n - 1.0));
  return w;
}

// Hessenberg LU with adjacent-row pivoting at s = sre + j sim, real and imaginary parts kept
// in separate arrays (no library complex arithmetic in the inner loops).
namespace {
struct HessWork {
  std::vector<double> wr, wi, xr, xi;
  explicit HessWork(int n, int m)
      : wr(static_cast<size_t>(n) * n),
        wi(static_cast<size_t>(n) * n),
        xr(static_cast<size_t>(n) * m),
        xi(static_cast<size_t>(n) * m) {}
};

void hessSolve(int n, int m, const std::vector<double>& H, const Eigen::MatrixXd& Bt, double sre,
               double sim, HessWork& ws) {
  double* wr = ws.wr.data();
  double* wi = ws.wi.data();
  double* xr = ws.xr.data();  // column-major n x m
  double* xi = ws.xi.data();
  for (int i = 0; i < n; ++i) {
    const size_t r = static_cast<size_t>(i) * n;
    for (int j = std::max(0, i - 1); j < n; ++j) {
      wr[r + j] = -H[r + j];
      wi[r + j] = 0.0;
    }
    wr[r + i] += sre;
    wi[r + i] += sim;
  }
  for (int c = 0; c < m; ++c)
    for (int i = 0; i < n; ++i) {
      xr[static_cast<size_t>(c) * n + i] = Bt(i, c);
      xi[static_cast<size_t>(c) * n + i] = 0.0;
    }
  for (int k = 0; k + 1 < n; ++k) {
    double* r0r = wr + static_cast<size_t>(k) * n;
    double* r0i = wi + static_cast<size_t>(k) * n;
    double* r1r = r0r + n;
    double* r1i = r0i + n;
    if (std::abs(r1r[k]) + std::abs(r1i[k]) > std::abs(r0r[k]) + std::abs(r0i[k])) {
      for (int j = k; j < n; ++j) {
        std::swap(r0r[j], r1r[j]);
        std::swap(r0i[j], r1i[j]);
      }
      for (int c = 0; c < m; ++c) {
        std::swap(xr[static_cast<size_t>(c) * n + k], xr[static_cast<size_t>(c) * n + k + 1]);
        std::swap(xi[static_cast<size_t>(c) * n + k], xi[static_cast<size_t>(c) * n + k + 1]);
      }
    }
    const double pr = r0r[k], pi = r0i[k];
    const double d = pr * pr + pi * pi;
    if (d == 0.0) continue;  // singular pivot: back substitution yields inf/NaN
    // l = r1[k] / p
    const double lr = (r1r[k] * pr + r1i[k] * pi) / d;
    const double li = (r1i[k] * pr - r1r[k] * pi) / d;
    for (int j = k + 1; j < n; ++j) {
      r1r[j] -= lr * r0r[j] - li * r0i[j];
      r1i[j] -= lr * r0i[j] + li * r0r[j];
    }
    for (int c = 0; c < m; ++c) {
      const size_t o = static_cast<size_t>(c) * n;
      const double ar = xr[o + k], ai = xi[o + k];
      xr[o + k + 1] -= lr * ar - li * ai;
      xi[o + k + 1] -= lr * ai + li * ar;
    }
  }
  for (int c = 0; c < m; ++c) {
    double* cr = xr + static_cast<size_t>(c) * n;
    double* ci = xi + static_cast<size_t>(c) * n;
    for (int i = n - 1; i >= 0; --i) {
      const double* rr = wr + static_cast<size_t>(i) * n;
      const double* ri = wi + static_cast<size_t>(i) * n;
      double ar = cr[i], ai = ci[i];
      for (int j = i + 1; j < n; ++j) {
        ar -= rr[j] * cr[j] - ri[j] * ci[j];
        ai -= rr[j] * ci[j] + ri[j] * cr[j];
      }
      const double d = rr[i] * rr[i] + ri[i] * ri[i];
      cr[i] = (ar * rr[i] + ai * ri[i]) / d;
      ci[i] = (ai * rr[i] - ar * ri[i]) / d;
    }
  }
}
}  // namespace

// ------------------------------------------------------------------------------------------
struct FrequencyEvaluator::Impl {
  int n = 0, m = 0, p = 0;
  FreqMethod method = FreqMethod::Schur;
  Eigen::MatrixXd D;  // p x m

  // Hessenberg data (row-major H, Bt n x m, Ct p x n). With the Schur method it serves only the
  // cancellation refinement, so it is built on first use (most systems never need it): the
  // balanced A, B, C are kept until then. Thread-safe (std::call_once).
  std::vector<double> H;
  Eigen::MatrixXd Bt, Ct;
  Eigen::MatrixXd Ab, Bb, Cb;
  mutable std::once_flag hessOnce;
  void ensureHessenberg() const {
    std::call_once(hessOnce, [this] {
      auto* self = const_cast<Impl*>(this);
      self->buildHessenberg(Ab, Bb, Cb);
      self->Ab.resize(0, 0);
      self->Bb.resize(0, 0);
      self->Cb.resize(0, 0);
    });
  }

  // Schur data
  int n1 = 0;                 // number of 1x1 blocks
  Eigen::VectorXd lre, lim;   // their poles
  Eigen::MatrixXd Rre, Rim;   // (p*m) x n1 residues, column k = vec(c_k b_k^T)
  Eigen::MatrixXd Rabs;       // |R_k| entrywise, for the cancellation estimate
  Eigen::RowVectorXd Rmax;    // max_e |R_k(e)|, 1 x n1
  bool refine = true;         // re-solve cancelling points with the Hessenberg engine
  bool normwise = false;      // judge cancellation against max_e |G_e| (FreqOptions)
  double refineRatio = 1e-5;  // |G_e| < refineRatio * sum of |terms| => cancelling
  struct Block {
    Eigen::MatrixXcd T, B, C;  // s x s upper triangular, s x m, p x s
  };
  std::vector<Block> blocks;  // blocks of size >= 2
  std::vector<int> sizes;     // all block sizes in order
  Eigen::VectorXcd eig;
  bool haveEig = false;

  void buildHessenberg(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                       const Eigen::MatrixXd& C);
  void buildSchur(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                  double bound);
  void hessRange(const double* w, size_t count, cd* out) const;
  // G(jw) by the Hessenberg engine into out[0 .. p*m) (column-major).
  void hessPoint(double w, HessWork& ws, cd* out) const;
  size_t schurRange(const double* w, size_t count, cd* out) const;
  Eigen::MatrixXcd hessAt(cd s) const;
  Eigen::MatrixXcd schurAt(cd s) const;
};

void FrequencyEvaluator::Impl::buildHessenberg(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                               const Eigen::MatrixXd& C) {
  Eigen::HessenbergDecomposition<Eigen::MatrixXd> hd(A);
  Eigen::MatrixXd Hm = hd.matrixH();
  Eigen::MatrixXd Q = hd.matrixQ();
  Bt = Q.transpose() * B;
  Ct = C * Q;
  H.assign(static_cast<size_t>(n) * n, 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - 1); j < n; ++j) H[static_cast<size_t>(i) * n + j] = Hm(i, j);
}

// Solves T11 X - X T22 = F for X (k1 x k2); T11, T22 upper triangular. Returns false as soon as
// an entry is non-finite or exceeds `bound` in modulus.
static bool triangularSylvester(const Eigen::MatrixXcd& T, int s0, int k, int n, double bound,
                                Eigen::MatrixXcd& X) {
  const int k1 = k - s0, k2 = n - k;
  X.resize(k1, k2);
  for (int j = 0; j < k2; ++j) {
    for (int i = k1 - 1; i >= 0; --i) {
      cd acc = -T(s0 + i, k + j);  // F = -T12
      for (int l = i + 1; l < k1; ++l) acc -= T(s0 + i, s0 + l) * X(l, j);
      for (int l = 0; l < j; ++l) acc += X(i, l) * T(k + l, k + j);
      cd den = T(s0 + i, s0 + i) - T(k + j, k + j);
      cd x = acc / den;
      if (!std::isfinite(x.real()) || !std::isfinite(x.imag()) || std::abs(x) > bound) return false;
      X(i, j) = x;
    }
  }
  return true;
}

void FrequencyEvaluator::Impl::buildSchur(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                          const Eigen::MatrixXd& C, double bound) {
  // Real Schur form A = Ur Tr Ur^T (4-5x faster than Eigen's ComplexSchur), then each 2x2 block
  // [a b; c d] is triangularised by the unitary G = [v, (-conj v2, conj v1)^T], v the unit
  // eigenvector (mu - d, c) of its eigenvalue mu: rows k, k+1 <- G^* rows, columns <- columns G.
  Eigen::RealSchur<Eigen::MatrixXd> rs(A, true);
  if (rs.info() != Eigen::Success) throw MaxqError("real Schur form did not converge");
  Eigen::MatrixXcd T = rs.matrixT().cast<cd>();
  Eigen::MatrixXcd U = rs.matrixU().cast<cd>();
  for (int k = 0; k + 1 < n; ++k) {
    const double c = T(k + 1, k).real();
    if (c == 0.0) continue;
    const double a = T(k, k).real(), bb = T(k, k + 1).real(), dd = T(k + 1, k + 1).real();
    const double tr = 0.5 * (a + dd), det = a * dd - bb * c;
    const double disc = det - tr * tr;  // > 0 for a complex pair
    const cd mu(tr, std::sqrt(std::max(disc, 0.0)));
    cd v1 = mu - dd, v2 = c;
    const double nv = std::sqrt(std::norm(v1) + std::norm(v2));
    v1 /= nv;
    v2 /= nv;
    Eigen::Matrix2cd G;
    G << v1, -std::conj(v2), v2, std::conj(v1);
    T.middleRows(k, 2) = (G.adjoint() * T.middleRows(k, 2)).eval();
    T.middleCols(k, 2) = (T.middleCols(k, 2) * G).eval();
    U.middleCols(k, 2) = (U.middleCols(k, 2) * G).eval();
    T(k + 1, k) = 0.0;
    ++k;  // the next row starts a new block
  }
  Eigen::MatrixXcd Bc = U.adjoint() * B.cast<cd>();
  Eigen::MatrixXcd Cc = C.cast<cd>() * U;
  eig = T.diagonal();
  haveEig = true;

  // Split off leading blocks: T = [T11 T12; 0 T22] -> S^-1 T S = diag(T11, T22) with
  // S = [I X; 0 I], T11 X - X T22 = -T12. Then B1 -= X B2, C2 += C1 X.
  std::vector<std::pair<int, int>> ranges;
  Eigen::MatrixXcd X;
  int s0 = 0;
  while (s0 < n) {
    int k = s0 + 1;
    for (; k < n; ++k)
      if (triangularSylvester(T, s0, k, n, bound, X)) break;
    if (k < n) {
      Bc.middleRows(s0, k - s0) -= X * Bc.bottomRows(n - k);
      Cc.rightCols(n - k) += Cc.middleCols(s0, k - s0) * X;
      T.block(s0, k, k - s0, n - k).setZero();
    }
    ranges.emplace_back(s0, k - s0);
    s0 = k;
  }
  n1 = 0;
  for (auto& r : ranges)
    if (r.second == 1) ++n1;
  lre.resize(n1);
  lim.resize(n1);
  Rre.resize(static_cast<Eigen::Index>(p) * m, n1);
  Rim.resize(static_cast<Eigen::Index>(p) * m, n1);
  int q = 0;
  for (auto& r : ranges) {
    sizes.push_back(r.second);
    if (r.second == 1) {
      const int i = r.first;
      lre(q) = T(i, i).real();
      lim(q) = T(i, i).imag();
      for (int c = 0; c < m; ++c)
        for (int o = 0; o < p; ++o) {
          cd v = Cc(o, i) * Bc(i, c);
          Rre(o + p * c, q) = v.real();
          Rim(o + p * c, q) = v.imag();
        }
      ++q;
    } else {
      Block b;
      b.T = T.block(r.first, r.first, r.second, r.second).triangularView<Eigen::Upper>();
      b.B = Bc.middleRows(r.first, r.second);
      b.C = Cc.middleCols(r.first, r.second);
      blocks.push_back(std::move(b));
    }
  }
  Rabs = (Rre.array().square() + Rim.array().square()).sqrt().matrix();
  Rmax = n1 > 0 ? Eigen::RowVectorXd(Rabs.colwise().maxCoeff()) : Eigen::RowVectorXd();
}

// (s I - T) X = B with T upper triangular; returns C X.
// With `absOut`, adds sum_i |C(o, i)| |X(i, c)| to (*absOut)(o + p c, col): the magnitude of the
// terms of C X, for the cancellation estimate.
static Eigen::MatrixXcd blockSolve(const Eigen::MatrixXcd& T, const Eigen::MatrixXcd& B,
                                   const Eigen::MatrixXcd& C, cd s,
                                   Eigen::MatrixXd* absOut = nullptr, int col = 0) {
  const Eigen::Index sz = T.rows();
  Eigen::MatrixXcd X = B;
  for (Eigen::Index i = sz - 1; i >= 0; --i) {
    for (Eigen::Index l = i + 1; l < sz; ++l) X.row(i) += T(i, l) * X.row(l);
    X.row(i) /= (s - T(i, i));
  }
  if (absOut) {
    // The magnitudes carried through the back substitution (|X| alone misses a cancellation
    // inside it, e.g. at a zero of a defective cluster's block).
    Eigen::MatrixXd Xa = B.cwiseAbs();
    for (Eigen::Index i = sz - 1; i >= 0; --i) {
      for (Eigen::Index l = i + 1; l < sz; ++l) Xa.row(i) += std::abs(T(i, l)) * Xa.row(l);
      Xa.row(i) /= std::abs(s - T(i, i));
    }
    const Eigen::Index p = C.rows();
    const Eigen::MatrixXd a = C.cwiseAbs() * Xa;
    for (Eigen::Index c = 0; c < X.cols(); ++c)
      for (Eigen::Index o = 0; o < p; ++o) (*absOut)(o + p * c, col) += a(o, c);
  }
  return C * X;
}

size_t FrequencyEvaluator::Impl::schurRange(const double* w, size_t count, cd* out) const {
  size_t refined = 0;
  const int pm = p * m;
  constexpr int kChunk = 64;
  Eigen::MatrixXd invRe(n1, kChunk), invIm(n1, kChunk), gRe(pm, kChunk), gIm(pm, kChunk);
  Eigen::MatrixXd invAbs(n1, kChunk), gAbs(pm, kChunk);
  HessWork* ws = nullptr;
  std::unique_ptr<HessWork> wsOwner;
  for (size_t start = 0; start < count; start += kChunk) {
    const int K = static_cast<int>(std::min<size_t>(kChunk, count - start));
    for (int q = 0; q < K; ++q) {
      const double wq = w[start + q];
      // 1/(jw - l) = (a - j b)/(a^2 + b^2), a = -Re l, b = w - Im l
      auto a = -lre.array();
      auto b = wq - lim.array();
      Eigen::ArrayXd d = a * a + b * b;
      invRe.col(q).array() = a / d;
      invIm.col(q).array() = -b / d;
      if (refine) invAbs.col(q).array() = d.rsqrt();
    }
    auto iRe = invRe.leftCols(K), iIm = invIm.leftCols(K);
    auto oRe = gRe.leftCols(K), oIm = gIm.leftCols(K);
    if (n1 > 0) {
      oRe.noalias() = Rre * iRe;
      oRe.noalias() -= Rim * iIm;
      oIm.noalias() = Rre * iIm;
      oIm.noalias() += Rim * iRe;
    } else {
      oRe.setZero();
      oIm.setZero();
    }
    auto oAbs = gAbs.leftCols(K);  // magnitudes of the block terms (added by blockSolve)
    Eigen::RowVectorXd bound;      // sum_k max_e |R_k(e)| / |jw - l_k|: >= every entry's sum
    if (refine) {
      oAbs.setZero();
      if (n1 > 0)
        bound.noalias() = Rmax * invAbs.leftCols(K);
      else
        bound.setZero(K);
    }
    for (int q = 0; q < K; ++q) {
      cd* o = out + (start + q) * pm;
      for (int e = 0; e < pm; ++e) o[e] = cd(oRe(e, q) + D(e % p, e / p), oIm(e, q));
      if (!blocks.empty()) {
        const cd s(0.0, w[start + q]);
        for (const auto& b : blocks) {
          Eigen::MatrixXcd g = blockSolve(b.T, b.B, b.C, s, refine ? &gAbs : nullptr, q);
          for (int e = 0; e < pm; ++e) o[e] += g(e % p, e / p);
        }
      }
      if (!refine) continue;
      // Cheap test on the bound first; the exact sum of magnitudes only where the bound fails.
      bool cancels = false;
      if (normwise) {
        double gmax = 0.0, termsBound = 0.0;
        for (int e = 0; e < pm; ++e) {
          gmax = std::max(gmax, std::abs(o[e]));
          termsBound = std::max(termsBound, bound(q) + oAbs(e, q) + std::abs(D(e % p, e / p)));
        }
        if (gmax < refineRatio * termsBound) {
          double terms = 0.0;
          for (int e = 0; e < pm; ++e) {
            const double modal = n1 > 0 ? Rabs.row(e).dot(invAbs.col(q)) : 0.0;
            terms = std::max(terms, modal + oAbs(e, q) + std::abs(D(e % p, e / p)));
          }
          cancels = gmax < refineRatio * terms;
        }
      } else {
        bool maybe = false;
        for (int e = 0; e < pm && !maybe; ++e)
          maybe =
              std::abs(o[e]) < refineRatio * (bound(q) + oAbs(e, q) + std::abs(D(e % p, e / p)));
        if (!maybe) continue;
        for (int e = 0; e < pm && !cancels; ++e) {
          const double modal = n1 > 0 ? Rabs.row(e).dot(invAbs.col(q)) : 0.0;
          cancels = std::abs(o[e]) < refineRatio * (modal + oAbs(e, q) + std::abs(D(e % p, e / p)));
        }
      }
      if (!cancels) continue;
      // The modal sum cancels here (|G| far below the sum of the magnitudes of its terms):
      // re-solve this point with the Hessenberg engine, whose error is relative to |G|.
      if (!ws) {
        wsOwner = std::make_unique<HessWork>(n, m);
        ws = wsOwner.get();
      }
      hessPoint(w[start + q], *ws, o);
      ++refined;
    }
  }
  return refined;
}

Eigen::MatrixXcd FrequencyEvaluator::Impl::schurAt(cd s) const {
  Eigen::MatrixXcd G = D.cast<cd>();
  Eigen::MatrixXd mag = D.cwiseAbs();
  for (int q = 0; q < n1; ++q) {
    const cd inv = 1.0 / (s - cd(lre(q), lim(q)));
    const double ia = std::abs(inv);
    for (int c = 0; c < m; ++c)
      for (int o = 0; o < p; ++o) {
        G(o, c) += cd(Rre(o + p * c, q), Rim(o + p * c, q)) * inv;
        mag(o, c) += Rabs(o + p * c, q) * ia;
      }
  }
  Eigen::MatrixXd blockAbs = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(p) * m, 1);
  for (const auto& b : blocks) G += blockSolve(b.T, b.B, b.C, s, refine ? &blockAbs : nullptr, 0);
  if (refine) {
    bool cancels = false;
    double gmax = 0.0, terms = 0.0;
    for (int c = 0; c < m; ++c)
      for (int o = 0; o < p; ++o) {
        const double t = mag(o, c) + blockAbs(o + p * c, 0);
        gmax = std::max(gmax, std::abs(G(o, c)));
        terms = std::max(terms, t);
        cancels = cancels || std::abs(G(o, c)) < refineRatio * t;
      }
    if (normwise) cancels = gmax < refineRatio * terms;
    if (cancels) return hessAt(s);
  }
  return G;
}

void FrequencyEvaluator::Impl::hessPoint(double w, HessWork& ws, cd* o) const {
  ensureHessenberg();
  hessSolve(n, m, H, Bt, 0.0, w, ws);
  for (int c = 0; c < m; ++c) {
    const double* cr = ws.xr.data() + static_cast<size_t>(c) * n;
    const double* ci = ws.xi.data() + static_cast<size_t>(c) * n;
    for (int r = 0; r < p; ++r) {
      double gr = D(r, c), gi = 0.0;
      for (int j = 0; j < n; ++j) {
        gr += Ct(r, j) * cr[j];
        gi += Ct(r, j) * ci[j];
      }
      o[r + p * c] = cd(gr, gi);
    }
  }
}

void FrequencyEvaluator::Impl::hessRange(const double* w, size_t count, cd* out) const {
  HessWork ws(n, m);
  const int pm = p * m;
  for (size_t k = 0; k < count; ++k) hessPoint(w[k], ws, out + k * pm);
}

Eigen::MatrixXcd FrequencyEvaluator::Impl::hessAt(cd s) const {
  ensureHessenberg();
  HessWork ws(n, m);
  hessSolve(n, m, H, Bt, s.real(), s.imag(), ws);
  Eigen::MatrixXcd G(p, m);
  for (int c = 0; c < m; ++c)
    for (int r = 0; r < p; ++r) {
      cd g = D(r, c);
      for (int j = 0; j < n; ++j)
        g += Ct(r, j) *
             cd(ws.xr[static_cast<size_t>(c) * n + j], ws.xi[static_cast<size_t>(c) * n + j]);
      G(r, c) = g;
    }
  return G;
}

FrequencyEvaluator::FrequencyEvaluator(const StateSpace& sysIn, const FreqOptions& options)
    : m_impl(std::make_unique<Impl>()) {
  options.validate();
  StateSpace sys = sysIn;
  sys.validate();
  auto& d = *m_impl;
  d.n = sys.nstates();
  d.m = sys.ninputs();
  d.p = sys.noutputs();
  d.D = sys.D;
  d.method = options.method;
  auto finite = [](const Eigen::MatrixXd& M) { return M.size() == 0 || M.allFinite(); };
  if (!finite(sys.A) || !finite(sys.B) || !finite(sys.C) || !finite(sys.D))
    throw MaxqError("system '" + sys.title + "': A, B, C or D has a non-finite entry");
  if (d.n == 0) {
    d.eig.resize(0);
    d.haveEig = true;
    return;
  }
  Eigen::MatrixXd A = sys.A, B = sys.B, C = sys.C;
  if (options.balance) {
    Eigen::VectorXd s = balanceDiagonal(A);
    B = s.cwiseInverse().asDiagonal() * B;
    C = C * s.asDiagonal();
  }
  d.refine = options.refineCancellation;
  d.refineRatio = options.cancellationRatio;
  d.normwise = options.normwiseCancellation;
  if (d.method == FreqMethod::Hessenberg) {
    d.buildHessenberg(A, B, C);
    std::call_once(d.hessOnce, [] {});
  } else {
    d.buildSchur(A, B, C, options.blockCouplingBound);
    if (d.refine) {  // the Hessenberg engine for the cancellation refinement, built on first use
      d.Ab = std::move(A);
      d.Bb = std::move(B);
      d.Cb = std::move(C);
    }
  }
}

FrequencyEvaluator::~FrequencyEvaluator() = default;
FrequencyEvaluator::FrequencyEvaluator(FrequencyEvaluator&&) noexcept = default;
FrequencyEvaluator& FrequencyEvaluator::operator=(FrequencyEvaluator&&) noexcept = default;

int FrequencyEvaluator::nstates() const { return m_impl->n; }
int FrequencyEvaluator::ninputs() const { return m_impl->m; }
int FrequencyEvaluator::noutputs() const { return m_impl->p; }
FreqMethod FrequencyEvaluator::method() const { return m_impl->method; }
std::vector<int> FrequencyEvaluator::blockSizes() const { return m_impl->sizes; }

Eigen::VectorXcd FrequencyEvaluator::poles() const {
  if (m_impl->haveEig) return m_impl->eig;
  m_impl->ensureHessenberg();
  Eigen::MatrixXd Hm(m_impl->n, m_impl->n);
  for (int i = 0; i < m_impl->n; ++i)
    for (int j = 0; j < m_impl->n; ++j)
      Hm(i, j) = m_impl->H[static_cast<size_t>(i) * m_impl->n + j];
  return Eigen::EigenSolver<Eigen::MatrixXd>(Hm, false).eigenvalues();
}

Eigen::MatrixXcd FrequencyEvaluator::evaluate(std::complex<double> s) const {
  if (m_impl->n == 0) return m_impl->D.cast<cd>();
  return m_impl->method == FreqMethod::Hessenberg ? m_impl->hessAt(s) : m_impl->schurAt(s);
}

size_t FrequencyEvaluator::evaluateRange(const double* w, size_t count,
                                         std::complex<double>* out) const {
  const auto& d = *m_impl;
  if (d.n == 0) {
    for (size_t k = 0; k < count; ++k)
      for (int c = 0; c < d.m; ++c)
        for (int r = 0; r < d.p; ++r) out[k * d.p * d.m + r + d.p * c] = d.D(r, c);
    return 0;
  }
  if (d.method == FreqMethod::Hessenberg) {
    d.hessRange(w, count, out);
    return 0;
  }
  return d.schurRange(w, count, out);
}

FrequencyResponse freqResponse(const FrequencyEvaluator& eval, const std::vector<double>& w,
                               const FreqOptions& options) {
  options.validate();
  for (size_t k = 0; k < w.size(); ++k)
    if (!std::isfinite(w[k]))
      throw MaxqError("frequency " + std::to_string(k + 1) + " of the grid is not finite");
  FrequencyResponse r;
  r.w = w;
  r.noutputs = eval.noutputs();
  r.ninputs = eval.ninputs();
  const size_t pm = static_cast<size_t>(r.noutputs) * r.ninputs;
  r.values.resize(w.size() * pm);
  if (w.empty() || pm == 0) return r;
  unsigned hw = std::thread::hardware_concurrency();
  size_t threads = options.threads > 0 ? static_cast<size_t>(options.threads) : std::max(1u, hw);
  threads = std::min(threads, std::max<size_t>(1, w.size() / options.minPointsPerThread));
  if (threads <= 1) {
    r.refinedPoints = eval.evaluateRange(w.data(), w.size(), r.values.data());
    return r;
  }
  std::vector<std::thread> pool;
  std::vector<size_t> refined(threads, 0);
  // Ranges are multiples of the evaluation chunk, so the result is the same for any thread count.
  size_t per = (w.size() + threads - 1) / threads;
  per = (per + 63) / 64 * 64;
  for (size_t t = 0; t < threads; ++t) {
    const size_t b = t * per, e = std::min(w.size(), b + per);
    if (b >= e) break;
    pool.emplace_back([&, b, e, t] {
      refined[t] = eval.evaluateRange(w.data() + b, e - b, r.values.data() + b * pm);
    });
  }
  for (auto& th : pool) th.join();
  for (size_t c : refined) r.refinedPoints += c;
  return r;
}

FrequencyResponse freqResponse(const StateSpace& sys, const std::vector<double>& w,
                               const FreqOptions& options) {
  FrequencyEvaluator eval(sys, options);
  return freqResponse(eval, w, options);
}

FrequencyResponse freqResponse(const StateSpace& sys, double wmin, double wmax, int points,
                               const FreqOptions& options) {
  if (!(wmin > 0.0) || !(wmax > wmin) || !std::isfinite(wmax) || points < 2)
    throw MaxqError("log frequency grid needs 0 < wmin < wmax and points >= 2 (got wmin " +
                    numText(wmin) + ", wmax " + numText(wmax) + ", points " +
                    std::to_string(points) + ")");
  return freqResponse(sys, logspace(std::log10(wmin), std::log10(wmax), points), options);
}

StateSpace sisoChannel(const StateSpace& sys, int out, int in) {
  if (out < 0 || out >= sys.noutputs() || in < 0 || in >= sys.ninputs())
    throw MaxqError("system '" + sys.title + "' has " + std::to_string(sys.noutputs()) +
                    " outputs and " + std::to_string(sys.ninputs()) + " inputs; channel output " +
                    std::to_string(out + 1) + ", input " + std::to_string(in + 1) +
                    " does not exist");
  StateSpace s;
  s.title = sys.title;
  s.A = sys.A;
  s.B = sys.B.col(in);
  s.C = sys.C.row(out);
  s.D = sys.D.block(out, in, 1, 1);
  s.states = sys.states;
  if (static_cast<int>(sys.inputs.size()) == sys.ninputs()) s.inputs = {sys.inputs[in]};
  if (static_cast<int>(sys.outputs.size()) == sys.noutputs()) s.outputs = {sys.outputs[out]};
  s.validate();
  return s;
}

std::vector<std::complex<double>> sisoResponse(const StateSpace& sys, int out, int in,
                                               const std::vector<double>& w,
                                               const FreqOptions& options) {
  return freqResponse(sisoChannel(sys, out, in), w, options).channel(0, 0);
}

}  // namespace maxq
