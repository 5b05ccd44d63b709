// TransferFunction: a SISO rational function of s and its state-space realisation.
//
//            num[0] s^m + num[1] s^(m-1) + ... + num[m]
//   G(s) = ---------------------------------------------      (highest power first)
//            den[0] s^n + den[1] s^(n-1) + ... + den[n]
//
// Leading zero coefficients are ignored ("0 0 1 2" is s + 2). A transfer function must be
// proper (m <= n after trimming) and its denominator must not be identically zero; otherwise
// realisation throws MaxqError. Realisation (controllable canonical form, normalised by the
// leading denominator coefficient d0, a_k = den[k]/d0, b_k = num padded to n+1 terms / d0):
//
//        | -a1 -a2 ... -an |        | 1 |
//   A =  |  1   0  ...  0  |   B =  | 0 |   C = [b1 - b0 a1, ..., bn - b0 an]   D = b0
//        |  0   1  ...  0  |        | : |
//
// | Matrix | Size |
// |--------|------|
// | A      | n x n |
// | B      | n x 1 |
// | C      | 1 x n |
// | D      | 1 x 1 |
//
// A pure gain (n = 0 after trimming) has 0 states. Poles and zeros are not cancelled: the
// realisation has exactly n states (controllable, not necessarily observable).
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "linear/state_space.hpp"

namespace maxq {

struct TransferFunction {
  std::vector<double> num;  // numerator coefficients, highest power of s first
  std::vector<double> den;  // denominator coefficients, highest power of s first

  // Degrees after dropping leading zeros; -1 for an all-zero (or empty) polynomial.
  int numDegree() const;
  int denDegree() const;
  // True when the denominator is nonzero and deg num <= deg den.
  bool proper() const;
  // G(s) by Horner's rule on the raw coefficients (no normalisation).
  std::complex<double> evaluate(std::complex<double> s) const;
};

// Coefficients without leading zeros ({} when all are zero).
std::vector<double> trimLeadingZeros(const std::vector<double>& p);

// Controllable canonical realisation (see the top of this file). `name` becomes the title; the
// states are named "<name>.x1".."<name>.xn" ("x1".. when name is empty), the input "<name>.u" and
// the output "<name>.y". Throws MaxqError "transfer function '<name>': ..." when the denominator
// is zero or the function is improper (quoting both degrees).
StateSpace realize(const TransferFunction& tf, const std::string& name = {});
// The message realize() would throw for `tf` ("transfer function '<name>' is improper: ..."), or
// "" when it can be realised. Lets a caller check an edit without catching.
std::string realizationProblem(const TransferFunction& tf, const std::string& name = {});

// Evaluates C (sI - A)^-1 B + D of any state-space system at one complex frequency
// (p x m complex matrix). Direct dense solve; meant for tests and small systems.
Eigen::MatrixXcd evaluate(const StateSpace& g, std::complex<double> s);

}  // namespace maxq
