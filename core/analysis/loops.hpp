// Loop transfers for margin analysis, with the sign convention spelled out.
//
// MaxQ's margins assume the classical NEGATIVE-feedback loop transfer L: the loop is closed by
// u = -y (u = r - y with reference r), and the closed loop is stable when the Nyquist plot of L
// encircles -1 correctly. Matlab allmargin/margin and Octave margin use the same convention.
//
// * loopAtATime(L, i): L is M x M (M inputs, M outputs, n states). Loop i is opened while all
//   other loops stay closed by negative unity feedback:
//       L_i = [feedback(L, E_i)]_ii,   E_i = I_M with a 0 at (i, i),
//   i.e. with F = (I + E_i D)^-1:
//       A_i = A - B F E_i C   (n x n)    B_i = (B F)(:, i)   (n x 1)
//       C_i = (C - D F E_i C)(i, :) (1 x n)   D_i = (D F)(i, i).
//   The result keeps the n states of L (no minimal realization).
// * loopFromOpenLoopSystem(G): G is an "open-loop system" whose physical closure is u = +y (for
//   example the flight-control outputs wired straight into the mixing-logic inputs). Its negative
//   feedback loop transfer is L = -G (C and D negated), so margins of the returned L are those of
//   the physical loop.
#pragma once

#include <string>
#include <vector>

#include "linear/state_space.hpp"

namespace maxq {

struct LoopTransfer {
  StateSpace L;             // the negative-feedback loop transfer
  int openLoop = -1;        // 0-based loop opened (-1 when all loops are open, e.g. L = -G)
  std::vector<int> closed;  // 0-based loops closed by negative unity feedback
  std::string
      description;  // e.g. "loop 1 (u1 -> y1) opened; loops 2, 3 closed (negative feedback)"
};

// Throws MaxqError when L is not square, i is out of range or (I + E_i D) is singular.
LoopTransfer loopAtATime(const StateSpace& L, int i);
// L = -G, described as such. G may be MIMO.
LoopTransfer loopFromOpenLoopSystem(const StateSpace& G);

}  // namespace maxq
