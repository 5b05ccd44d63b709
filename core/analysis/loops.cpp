#include "analysis/loops.hpp"

#include "common/diagnostics.hpp"

namespace maxq {

namespace {
std::string signalName(const std::vector<Signal>& list, int i, const char* prefix) {
  if (i < static_cast<int>(list.size()) && !list[i].name.empty()) return list[i].name;
  return prefix + std::to_string(i + 1);
}
}  // namespace

LoopTransfer loopAtATime(const StateSpace& Lin, int i) {
  StateSpace L = Lin;
  L.validate();
  const int M = L.ninputs();
  if (L.noutputs() != M)
    throw MaxqError("loopAtATime: loop transfer '" + L.title + "' must be square, it has " +
                    std::to_string(L.noutputs()) + " outputs and " + std::to_string(M) + " inputs");
  if (i < 0 || i >= M)
    throw MaxqError("loopAtATime: loop " + std::to_string(i + 1) + " does not exist in '" +
                    L.title + "' (" + std::to_string(M) + " loops)");
  Eigen::MatrixXd E = Eigen::MatrixXd::Identity(M, M);
  E(i, i) = 0.0;
  Eigen::MatrixXd IED = Eigen::MatrixXd::Identity(M, M) + E * L.D;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(IED);
  if (!lu.isInvertible() || lu.rcond() < 1e-14)
    throw MaxqError("loopAtATime: closing the other loops of '" + L.title +
                    "' gives a singular algebraic loop (I + E D not invertible)");
  Eigen::MatrixXd F = lu.inverse();
  LoopTransfer r;
  r.openLoop = i;
  StateSpace& Li = r.L;
  Li.title = L.title + " [loop " + std::to_string(i + 1) + " open]";
  Li.A = L.A - L.B * F * E * L.C;
  Li.B = (L.B * F).col(i);
  Li.C = (L.C - L.D * F * E * L.C).row(i);
  Li.D = (L.D * F).block(i, i, 1, 1);
  Li.states = L.states;
  Li.inputs = {L.inputs[i]};
  Li.outputs = {L.outputs[i]};
  Li.validate();
  std::string closedText;
  for (int k = 0; k < M; ++k) {
    if (k == i) continue;
    r.closed.push_back(k);
    closedText += (closedText.empty() ? "" : ", ") + std::to_string(k + 1);
  }
  r.description = "loop " + std::to_string(i + 1) + " (" + signalName(L.inputs, i, "u") + " -> " +
                  signalName(L.outputs, i, "y") + ") opened; ";
  r.description += r.closed.empty() ? std::string("no other loops")
                                    : (r.closed.size() == 1 ? "loop " : "loops ") + closedText +
                                          " closed (negative feedback)";
  return r;
}

LoopTransfer loopFromOpenLoopSystem(const StateSpace& G) {
  LoopTransfer r;
  r.L = G;
  r.L.validate();
  r.L.C = -r.L.C;
  r.L.D = -r.L.D;
  r.L.title = "-(" + G.title + ")";
  r.description = "L = -G for open-loop system '" + G.title +
                  "' whose physical closure is u = +y; margins of L are those of that loop";
  return r;
}

}  // namespace maxq
