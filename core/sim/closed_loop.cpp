#include "sim/closed_loop.hpp"

#include <map>
#include <sstream>

#include "common/diagnostics.hpp"

namespace maxq {

namespace {

struct Ref {
  int block = -1;
  int index = -1;  // within the block's inputs or outputs
};

std::string listNames(const std::vector<Signal>& s) {
  std::string out;
  for (size_t i = 0; i < s.size() && i < 12; ++i) out += (i ? ", " : "") + s[i].name;
  if (s.size() > 12) out += ", ... (" + std::to_string(s.size()) + " in all)";
  return out;
}

class Resolver {
 public:
  explicit Resolver(const std::vector<LoopBlock>& b) : m_blocks(b) {}

  // kind: "output" or "input"
  Ref resolve(const std::string& ref, bool output, const std::string& context) const {
    const char* kind = output ? "output" : "input";
    auto sigs = [&](int b) -> const std::vector<Signal>& {
      return output ? m_blocks[static_cast<size_t>(b)].system.outputs
                    : m_blocks[static_cast<size_t>(b)].system.inputs;
    };
    const auto hash = ref.find('#');
    const auto dot = ref.find('.');
    if (hash != std::string::npos && (dot == std::string::npos || hash < dot)) {
      const int b = blockIndex(ref.substr(0, hash));
      if (b >= 0) {
        int k = 0;
        try {
          k = std::stoi(ref.substr(hash + 1));
        } catch (...) {
          k = 0;
        }
        const int count = static_cast<int>(sigs(b).size());
        if (k < 1 || k > count)
          throw MaxqError(context + ": '" + ref + "': block '" + m_blocks[static_cast<size_t>(b)].label +
                          "' has " + std::to_string(count) + " " + kind + "s (index must be 1.." +
                          std::to_string(count) + ")");
        return {b, k - 1};
      }
    }
    if (dot != std::string::npos) {
      const int b = blockIndex(ref.substr(0, dot));
      if (b >= 0) {
        const int k = findSignal(sigs(b), ref.substr(dot + 1));
        if (k >= 0) return {b, k};
      }
    }
    Ref found;
    int hits = 0;
    std::string where;
    for (int b = 0; b < static_cast<int>(m_blocks.size()); ++b) {
      const int k = findSignal(sigs(b), ref);
      if (k >= 0) {
        found = {b, k};
        ++hits;
        where += (where.empty() ? "" : ", ") + m_blocks[static_cast<size_t>(b)].label + "." + ref;
      }
    }
    if (hits == 1) return found;
    if (hits > 1)
      throw MaxqError(context + ": " + kind + " '" + ref + "' is ambiguous (" + where +
                      "); write label.name");
    std::string blocks;
    for (const auto& b : m_blocks)
      blocks += "\n  " + b.label + " " + kind + "s: " + listNames(output ? b.system.outputs : b.system.inputs);
    throw MaxqError(context + ": no block " + kind + " '" + ref + "'; the blocks have:" + blocks);
  }

  int blockIndex(const std::string& label) const {
    for (size_t i = 0; i < m_blocks.size(); ++i)
      if (m_blocks[i].label == label) return static_cast<int>(i);
    return -1;
  }

 private:
  const std::vector<LoopBlock>& m_blocks;
};

}  // namespace

std::vector<LoopWire> chainWires(const std::string& fromLabel, const std::string& toLabel, int count,
                                 int fromFirst, int toFirst, double gain) {
  std::vector<LoopWire> w;
  for (int k = 0; k < count; ++k)
    w.push_back({fromLabel + "#" + std::to_string(fromFirst + k), toLabel + "#" + std::to_string(toFirst + k),
                 gain});
  return w;
}

LoopPlant buildLoopPlant(const std::vector<LoopBlock>& blocksIn, const std::vector<LoopWire>& wires,
                         const std::vector<LoopLimit>& limits, const std::string& title) {
  std::vector<LoopBlock> blocks = blocksIn;
  if (blocks.empty()) throw MaxqError("closed loop '" + title + "': no blocks");
  std::vector<int> x0, u0, y0;  // offsets
  int n = 0, m = 0, p = 0;
  for (size_t i = 0; i < blocks.size(); ++i) {
    auto& b = blocks[i];
    if (b.label.empty() || b.label.find_first_of(".#") != std::string::npos || b.label.rfind("ext:", 0) == 0)
      throw MaxqError("closed loop '" + title + "': block label '" + b.label +
                      "' must be non-empty without '.' or '#'");
    for (size_t j = 0; j < i; ++j)
      if (blocks[j].label == b.label)
        throw MaxqError("closed loop '" + title + "': block label '" + b.label + "' is used twice");
    if (!b.system.consistent()) b.system.validate();
    x0.push_back(n);
    u0.push_back(m);
    y0.push_back(p);
    n += b.system.nstates();
    m += b.system.ninputs();
    p += b.system.noutputs();
  }
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n), B = Eigen::MatrixXd::Zero(n, m),
                  C = Eigen::MatrixXd::Zero(p, n), D = Eigen::MatrixXd::Zero(p, m);
  for (size_t i = 0; i < blocks.size(); ++i) {
    const auto& s = blocks[i].system;
    A.block(x0[i], x0[i], s.nstates(), s.nstates()) = s.A;
    B.block(x0[i], u0[i], s.nstates(), s.ninputs()) = s.B;
    C.block(y0[i], x0[i], s.noutputs(), s.nstates()) = s.C;
    D.block(y0[i], u0[i], s.noutputs(), s.ninputs()) = s.D;
  }
  Resolver res(blocks);
  auto gOut = [&](const Ref& r) { return y0[static_cast<size_t>(r.block)] + r.index; };
  auto gIn = [&](const Ref& r) { return u0[static_cast<size_t>(r.block)] + r.index; };
  auto outName = [&](const Ref& r) {
    return blocks[static_cast<size_t>(r.block)].label + "." +
           blocks[static_cast<size_t>(r.block)].system.outputs[static_cast<size_t>(r.index)].name;
  };
  auto inName = [&](const Ref& r) {
    return blocks[static_cast<size_t>(r.block)].label + "." +
           blocks[static_cast<size_t>(r.block)].system.inputs[static_cast<size_t>(r.index)].name;
  };

  // Limits: which global outputs are limited.
  const int nl = static_cast<int>(limits.size());
  std::map<int, int> limitOfOutput;  // global output -> channel
  LoopPlant lp;
  for (int k = 0; k < nl; ++k) {
    const auto& L = limits[static_cast<size_t>(k)];
    const Ref r = res.resolve(L.signal, true, "closed loop '" + title + "', limit " + std::to_string(k + 1));
    if (limitOfOutput.count(gOut(r)))
      throw MaxqError("closed loop '" + title + "': output " + outName(r) + " has two limits");
    limitOfOutput[gOut(r)] = k;
    LimitChannel ch;
    ch.name = L.name.empty() ? L.signal : L.name;
    ch.output = outName(r);
    ch.input = "sat:" + ch.name;
    ch.lower = L.lower;
    ch.upper = L.upper;
    lp.limits.push_back(ch);
  }

  // Wires.
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(m, p);
  std::vector<std::string> extNames;
  std::map<std::string, int> extIndex;
  std::vector<std::tuple<int, int, double>> nEntries;  // (global input, external, gain)
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(m, nl);
  std::vector<bool> driven(static_cast<size_t>(m), false);
  auto ext = [&](const std::string& name) {
    auto it = extIndex.find(name);
    if (it != extIndex.end()) return it->second;
    extIndex[name] = static_cast<int>(extNames.size());
    extNames.push_back(name);
    return static_cast<int>(extNames.size()) - 1;
  };
  std::vector<Signal> extSignals;
  for (size_t w = 0; w < wires.size(); ++w) {
    const auto& wire = wires[w];
    const std::string ctx = "closed loop '" + title + "', wire " + std::to_string(w + 1) + " (" + wire.from +
                            " -> " + wire.to + ")";
    const Ref to = res.resolve(wire.to, false, ctx);
    driven[static_cast<size_t>(gIn(to))] = true;
    if (wire.from.rfind("ext:", 0) == 0) {
      const std::string name = wire.from.substr(4);
      if (name.empty()) throw MaxqError(ctx + ": empty external input name");
      const int e = ext(name);
      if (static_cast<int>(extSignals.size()) <= e)
        extSignals.push_back({name, blocks[static_cast<size_t>(to.block)].system.inputs[static_cast<size_t>(to.index)].unit});
      nEntries.emplace_back(gIn(to), e, wire.gain);
      continue;
    }
    const Ref from = res.resolve(wire.from, true, ctx);
    const auto& fu = blocks[static_cast<size_t>(from.block)].system.outputs[static_cast<size_t>(from.index)].unit;
    const auto& tu = blocks[static_cast<size_t>(to.block)].system.inputs[static_cast<size_t>(to.index)].unit;
    if (!fu.empty() && !tu.empty() && fu != tu)
      throw MaxqError(ctx + ": unit mismatch: output " + outName(from) + " is in '" + fu + "' but input " +
                      inName(to) + " expects '" + tu + "'");
    auto lim = limitOfOutput.find(gOut(from));
    if (lim != limitOfOutput.end())
      L(gIn(to), lim->second) += wire.gain;
    else
      M(gIn(to), gOut(from)) += wire.gain;
  }
  // Undriven inputs become external (shared by name).
  for (size_t i = 0; i < blocks.size(); ++i) {
    const auto& s = blocks[i].system;
    for (int j = 0; j < s.ninputs(); ++j) {
      const int g = u0[i] + j;
      if (driven[static_cast<size_t>(g)]) continue;
      const std::string& name = s.inputs[static_cast<size_t>(j)].name;
      const bool isNew = !extIndex.count(name);
      const int e = ext(name);
      if (isNew) extSignals.push_back(s.inputs[static_cast<size_t>(j)]);
      nEntries.emplace_back(g, e, 1.0);
    }
  }
  const int nw = static_cast<int>(extNames.size());
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(m, nw);
  for (const auto& [g, e, gain] : nEntries) N(g, e) += gain;

  // Solve the algebraic loop.
  const Eigen::MatrixXd IDM = Eigen::MatrixXd::Identity(p, p) - D * M;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(IDM);
  if (p > 0 && !lu.isInvertible())
    throw MaxqError("closed loop '" + title + "': the algebraic loop through the feedthrough (D) terms is "
                    "singular (I - D M has rank " + std::to_string(lu.rank()) + " of " + std::to_string(p) + ")");
  // Solves only with a non-empty right-hand side (Eigen's solve on p x 0 is pointer arithmetic on
  // null, UBSan); an empty one is its own solution.
  const Eigen::MatrixXd FC = p && C.cols() ? Eigen::MatrixXd(lu.solve(C)) : C;
  const Eigen::MatrixXd FDN = p && nw ? Eigen::MatrixXd(lu.solve(D * N)) : Eigen::MatrixXd(p, nw);
  const Eigen::MatrixXd FDL = p && nl ? Eigen::MatrixXd(lu.solve(D * L)) : Eigen::MatrixXd(p, nl);

  StateSpace P;
  P.title = title;
  P.A = A + B * M * FC;
  P.B.resize(n, nw + nl);
  P.B.leftCols(nw) = B * (M * FDN + N);
  P.B.rightCols(nl) = B * (M * FDL + L);
  P.C = FC;
  P.D.resize(p, nw + nl);
  P.D.leftCols(nw) = FDN;
  P.D.rightCols(nl) = FDL;
  for (size_t i = 0; i < blocks.size(); ++i) {
    for (const auto& s : blocks[i].system.states) P.states.push_back({blocks[i].label + "." + s.name, s.unit});
    for (const auto& s : blocks[i].system.outputs) P.outputs.push_back({blocks[i].label + "." + s.name, s.unit});
  }
  P.inputs = extSignals;
  for (const auto& ch : lp.limits) {
    const int z = findSignal(P.outputs, ch.output);
    P.inputs.push_back({ch.input, P.outputs[static_cast<size_t>(z)].unit});
  }
  for (int k = 0; k < nl; ++k) {
    const int z = findSignal(P.outputs, lp.limits[static_cast<size_t>(k)].output);
    for (int j = 0; j < nl; ++j)
      if (P.D(z, nw + j) != 0.0)
        throw MaxqError("closed loop '" + title + "': limited output " + lp.limits[static_cast<size_t>(k)].output +
                        " depends directly (through feedthrough) on the limited signal of channel '" +
                        lp.limits[static_cast<size_t>(j)].name +
                        "'; a strictly proper block (e.g. the actuators) must sit between a limit and its source");
  }
  P.validate();
  lp.plant = std::move(P);
  lp.externalInputs = extNames;
  return lp;
}

LoopPlant buildFcsLoop(const FcsLoopSpec& s, const std::string& title) {
  std::vector<LoopBlock> blocks{{"fcs", s.fcs}, {"mixing", s.mixing}, {"actuators", s.actuators}, {"vehicle", s.vehicle}};
  for (auto& b : blocks)
    if (!b.system.consistent()) b.system.validate();
  const auto& fcs = blocks[0].system;
  const auto& K = blocks[1].system;
  const auto& act = blocks[2].system;
  const auto& veh = blocks[3].system;
  if (fcs.noutputs() != K.ninputs())
    throw MaxqError("closed loop '" + title + "': FCS '" + fcs.title + "' has " + std::to_string(fcs.noutputs()) +
                    " outputs but mixing matrix '" + K.title + "' has " + std::to_string(K.ninputs()) + " inputs");
  if (K.noutputs() > act.ninputs())
    throw MaxqError("closed loop '" + title + "': mixing matrix '" + K.title + "' has " +
                    std::to_string(K.noutputs()) + " outputs but actuators '" + act.title + "' have " +
                    std::to_string(act.ninputs()) + " inputs");
  const int na = s.actuatorOutputs > 0 ? s.actuatorOutputs : act.noutputs();
  if (na > act.noutputs())
    throw MaxqError("closed loop '" + title + "': actuatorOutputs = " + std::to_string(na) + " but actuators '" +
                    act.title + "' have " + std::to_string(act.noutputs()) + " outputs");
  if (!s.vehicleControlInputs.empty() && static_cast<int>(s.vehicleControlInputs.size()) != na)
    throw MaxqError("closed loop '" + title + "': " + std::to_string(s.vehicleControlInputs.size()) +
                    " vehicle control inputs named for " + std::to_string(na) + " actuator outputs");
  if (s.vehicleControlInputs.empty() && na > veh.ninputs())
    throw MaxqError("closed loop '" + title + "': actuators '" + act.title + "' drive " + std::to_string(na) +
                    " inputs but vehicle '" + veh.title + "' has " + std::to_string(veh.ninputs()));
  if (!s.limits.empty() && static_cast<int>(s.limits.size()) != K.noutputs())
    throw MaxqError("closed loop '" + title + "': " + std::to_string(s.limits.size()) + " limits for " +
                    std::to_string(K.noutputs()) + " mixing-matrix outputs");
  std::vector<LoopWire> wires = chainWires("fcs", "mixing", fcs.noutputs());
  auto more = chainWires("mixing", "actuators", K.noutputs());
  wires.insert(wires.end(), more.begin(), more.end());
  for (int k = 0; k < na; ++k)
    wires.push_back({"actuators#" + std::to_string(k + 1),
                     s.vehicleControlInputs.empty() ? "vehicle#" + std::to_string(k + 1)
                                                    : s.vehicleControlInputs[static_cast<size_t>(k)],
                     1.0});
  wires.insert(wires.end(), s.feedback.begin(), s.feedback.end());
  wires.insert(wires.end(), s.commands.begin(), s.commands.end());
  std::vector<LoopLimit> limits;
  for (int k = 0; k < static_cast<int>(s.limits.size()); ++k) {
    const auto& l = s.limits[static_cast<size_t>(k)];
    limits.push_back({l.name.empty() ? K.outputs[static_cast<size_t>(k)].name : l.name,
                      "mixing#" + std::to_string(k + 1), l.lower, l.upper});
  }
  return buildLoopPlant(blocks, wires, limits, title);
}

}  // namespace maxq
