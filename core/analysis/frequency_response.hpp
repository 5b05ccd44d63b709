// Frequency response of a continuous state-space system at many frequencies.
//
//   G(jw) = C (jw I - A)^-1 B + D,      w in rad/s, G complex, p x m   (p outputs, m inputs)
//
// A is reduced once (O(n^3)); every frequency then costs O(n^2) or less, never a dense LU:
//
// * FreqMethod::Hessenberg (Laub 1981, the TB05AD scheme): optional balancing D^-1 A D, then
//   A = Q H Q^T with H upper Hessenberg. Per frequency (jw I - H) X = Q^T B is solved by an LU
//   with adjacent-row pivoting (O(n^2)) and back substitution (O(n^2 m)); G = C Q X + D.
// * FreqMethod::Schur (default): optional balancing, complex Schur A = U T U^*, then T is split
//   into diagonal blocks T = S diag(T_1..T_b) S^-1 by solving triangular Sylvester equations,
//   accepting a split only when the coupling solution X satisfies max|X_ij| <= blockCouplingBound
//   (so cond(S) stays bounded; clustered or defective eigenvalues such as a double pole at zero
//   stay together in one block). Per frequency every 1x1 block (pole l_k, residue R_k = c_k b_k^T,
//   p x m) costs p m complex multiply-adds, every larger block a triangular solve:
//       G(jw) = D + sum_k R_k / (jw - l_k) + sum_blocks C_b (jw I - T_b)^-1 B_b.
//   Frequencies are processed in chunks so the 1x1 part is two real matrix products.
//
// Low magnitudes (Schur): the modal sum has an absolute error of about eps times the sum of the
// magnitudes of its terms, so where an entry cancels (|G_e| < 1e-5 of that sum: far below the
// largest gain, e.g. -280 dB on s/(s^2+2s+2)^4, or near a defective cluster) the whole point is
// re-solved with the Hessenberg engine (O(n^2) per point), whose error is relative to |G|
// (the threshold is FreqOptions::cancellationRatio, default 1e-5: estimated error <= 2.2e-11).
// FreqOptions::refineCancellation = false keeps the raw modal sum.
//
// At a frequency exactly on a pole (jw an eigenvalue of A) the entries are inf or NaN; nothing
// throws. Responses are raw (complex, rad/s); dB and degrees are for display only.
// Frequencies are split over std::threads (FreqOptions::threads, 0 = hardware concurrency).
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "linear/state_space.hpp"

namespace maxq {

enum class FreqMethod { Schur, Hessenberg };

struct FreqOptions {
  int threads = 0;               // worker threads; 0 = std::thread::hardware_concurrency()
  int minPointsPerThread = 512;  // fewer points than this per thread => fewer threads
  bool balance = true;           // diagonal (power-of-2) balancing of A before the reduction
  FreqMethod method = FreqMethod::Schur;
  double blockCouplingBound = 1e3;  // Schur block split accepted when max|X_ij| <= this (>= 1)
  // Schur: a point where an entry cancels, |G_e| < cancellationRatio * sum_k |terms of G_e|, is
  // re-solved with the Hessenberg engine. The modal sum's rounding error is about eps times the
  // sum of its terms, so the default 1e-5 accepts an estimated relative error up to about
  // 2.2e-11: below what the problem's own conditioning gives either engine on the example's
  // loops (about 1e-10 to 1e-8 relative against a long-double solve; docs/performance.md).
  bool refineCancellation = true;
  double cancellationRatio = 1e-5;  // in (0, 1]
  // Normwise test: a point is re-solved only when the LARGEST |G_e| is below cancellationRatio
  // times the largest sum of terms, i.e. the error is judged relative to ||G||, not to each
  // entry. For singular values: any backward-stable method gives them to about eps sigma_max, so
  // entrywise accuracy of a weak channel buys nothing (a MIMO G nearly always has one).
  bool normwiseCancellation = false;
  // Throws MaxqError quoting the field, its value and the rule.
  void validate() const;
};

// w.size() frequency points; at point k the p x m matrix G(jw_k) is stored column-major at
// values[k*p*m ...]. Entry (out, in) is 0-based.
struct FrequencyResponse {
  std::vector<double> w;  // rad/s
  int noutputs = 0;
  int ninputs = 0;
  std::vector<std::complex<double>> values;
  size_t refinedPoints = 0;  // points re-solved because the modal sum cancelled (Schur engine)

  size_t size() const { return w.size(); }
  Eigen::Map<const Eigen::MatrixXcd> at(size_t k) const;
  std::complex<double> value(size_t k, int out, int in) const {
    return values[k * static_cast<size_t>(noutputs) * ninputs + static_cast<size_t>(in) * noutputs +
                  out];
  }
  // One SISO channel over all frequencies (0-based indices; throws MaxqError when out of range).
  std::vector<std::complex<double>> channel(int out, int in) const;
};

// n points logarithmically spaced from 10^decadeLo to 10^decadeHi (Matlab logspace).
std::vector<double> logspace(double decadeLo, double decadeHi, int n);

// The reduced system, ready to evaluate G(s) at any s. Immutable after construction, so one
// evaluator may be shared by threads.
class FrequencyEvaluator {
 public:
  explicit FrequencyEvaluator(const StateSpace& sys, const FreqOptions& options = {});
  ~FrequencyEvaluator();
  FrequencyEvaluator(FrequencyEvaluator&&) noexcept;
  FrequencyEvaluator& operator=(FrequencyEvaluator&&) noexcept;

  int nstates() const;
  int ninputs() const;
  int noutputs() const;
  FreqMethod method() const;
  // Schur method: the sizes of the diagonal blocks (all 1 for a well-conditioned diagonalizable
  // A). Hessenberg method: empty.
  std::vector<int> blockSizes() const;
  // Eigenvalues of A (from the Schur form, or computed on first call for Hessenberg).
  Eigen::VectorXcd poles() const;

  // G(s), p x m, for any complex s (s = jw on the imaginary axis).
  Eigen::MatrixXcd evaluate(std::complex<double> s) const;
  Eigen::MatrixXcd atFrequency(double w) const { return evaluate({0.0, w}); }
  // Writes G(jw_k) for k < count to out[k*p*m ...] (column-major p x m); single thread.
  // Returns the number of points re-solved by the Hessenberg engine (cancellation refinement).
  size_t evaluateRange(const double* w, size_t count, std::complex<double>* out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

// G(jw) on the given grid (finite frequencies, any order). Throws MaxqError on an inconsistent
// system, non-finite frequencies or bad options.
FrequencyResponse freqResponse(const StateSpace& sys, const std::vector<double>& w,
                               const FreqOptions& options = {});
// Same on logspace(log10 wmin, log10 wmax, points); needs 0 < wmin < wmax, points >= 2.
FrequencyResponse freqResponse(const StateSpace& sys, double wmin, double wmax, int points,
                               const FreqOptions& options = {});
// Evaluates an existing evaluator over a grid with threads.
FrequencyResponse freqResponse(const FrequencyEvaluator& eval, const std::vector<double>& w,
                               const FreqOptions& options = {});

// One channel (0-based output, input) of sys: the SISO response over w.
std::vector<std::complex<double>> sisoResponse(const StateSpace& sys, int out, int in,
                                               const std::vector<double>& w,
                                               const FreqOptions& options = {});
// Keeps only input `in` and output `out` (0-based) of sys: a SISO StateSpace with all states.
StateSpace sisoChannel(const StateSpace& sys, int out, int in);

}  // namespace maxq
