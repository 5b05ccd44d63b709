#include "linear/interconnect.hpp"

#include <climits>

#include "common/text.hpp"
#include "common/limits.hpp"
#include "common/parse_number.hpp"

#include <algorithm>
#include <cmath>
#include <cctype>
#include <functional>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

namespace maxq {

namespace {

// Reciprocal condition estimate of M after a diagonal similarity balancing S^-1 M S that makes
// the off-diagonal row and column norms of every index comparable (Osborne / LAPACK DGEBAL
// style, factors restricted to powers of 2 so no rounding is introduced).
double balancedRcond(Eigen::MatrixXd M) {
  const Eigen::Index n = M.rows();
  bool changed = true;
  for (int sweep = 0; changed && sweep < 100; ++sweep) {
    changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = 0.0, r = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) continue;
        c += std::abs(M(j, i));
        r += std::abs(M(i, j));
      }
      if (c == 0.0 || r == 0.0) continue;
      double f = 1.0;
      const double total = c + r;
      while (c < r / 2) {
        c *= 2;
        r /= 2;
        f *= 2;
      }
      while (c >= r * 2) {
        c /= 2;
        r *= 2;
        f /= 2;
      }
      if (f != 1.0 && (c + r) < 0.95 * total) {
        M.row(i) /= f;
        M.col(i) *= f;
        changed = true;
      }
    }
  }
  return Eigen::PartialPivLU<Eigen::MatrixXd>(M).rcond();
}

std::string plural(long n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

bool allDigits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// "1-3, 7, 9-12" style compression of 0-based indices, printed 1-based.
std::string rangesText(const std::vector<int>& idx) {
  std::ostringstream os;
  for (size_t i = 0; i < idx.size();) {
    size_t j = i;
    while (j + 1 < idx.size() && idx[j + 1] == idx[j] + 1) ++j;
    if (i) os << ", ";
    os << idx[i] + 1;
    if (j > i) os << "-" << idx[j] + 1;
    i = j + 1;
  }
  return os.str();
}

// Candidate list for an unknown signal name: close matches first (case-insensitive or
// substring), otherwise all names, at most 40.
std::string candidates(const std::vector<Signal>& list, const std::string& want) {
  std::vector<std::string> close;
  const std::string lw = lowerCopy(want);
  for (const auto& s : list) {
    const std::string ls = lowerCopy(s.name);
    if (!lw.empty() &&
        (ls == lw || ls.find(lw) != std::string::npos || lw.find(ls) != std::string::npos))
      close.push_back(s.name);
  }
  std::ostringstream os;
  if (!close.empty()) {
    os << "did you mean ";
    for (size_t i = 0; i < close.size() && i < 10; ++i)
      os << (i ? ", " : "") << quotedName(close[i]);
    os << "?";
    return os.str();
  }
  os << "the names are: ";
  for (size_t i = 0; i < list.size() && i < 40; ++i)
    os << (i ? ", " : "") << quotedName(list[i].name);
  if (list.size() > 40) os << ", ... (" << list.size() - 40 << " more)";
  return os.str();
}

}  // namespace

int Interconnection::addBlock(StateSpace system, std::string name, SourceLocation where) {
  name = trimCopy(name);
  if (name.empty())
    throw MaxqError("addBlock: a block needs a name (system '" + system.title + "')", where);
  if (name.find('.') != std::string::npos)
    throw MaxqError("addBlock: block name " + quotedName(name) +
                        " must not contain '.' (it separates block and signal in 'block.signal')",
                    where);
  if (int k = blockIndex(name); k >= 0)
    throw MaxqError("addBlock: block name " + quotedName(name) + " is already used by block " +
                        std::to_string(k + 1) + " (system '" + m_blocks[k].system.title + "')",
                    where);
  try {
    system.validate();
  } catch (const MaxqError& e) {
    throw MaxqError("addBlock " + quotedName(name) + ": " + e.message(), where);
  }
  Block b;
  b.system = std::move(system);
  b.name = std::move(name);
  b.where = where;
  b.stateOffset = m_nx;
  b.inputOffset = m_nu;
  b.outputOffset = m_ny;
  m_nx += b.system.nstates();
  m_nu += b.system.ninputs();
  m_ny += b.system.noutputs();
  m_blocks.push_back(std::move(b));
  return numBlocks() - 1;
}

int Interconnection::blockIndex(const std::string& name) const {
  for (size_t i = 0; i < m_blocks.size(); ++i)
    if (m_blocks[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string Interconnection::portText(int block, int index, bool output) const {
  std::ostringstream os;
  os << quotedName(m_blocks[block].name) << (output ? " output " : " input ") << index + 1;
  const auto& list = output ? m_blocks[block].system.outputs : m_blocks[block].system.inputs;
  if (index >= 0 && index < static_cast<int>(list.size())) os << " (" << list[index].name << ")";
  return os.str();
}

void Interconnection::checkBlock(const char* op, const char* what, int block,
                                 const SourceLocation& where) const {
  if (block < 0 || block >= numBlocks()) {
    std::ostringstream os;
    os << op << ": " << what << " block " << block + 1 << " does not exist: the diagram has "
       << plural(numBlocks(), "block");
    throw MaxqError(os.str(), where);
  }
}

void Interconnection::checkPort(const char* op, int block, int index, bool output,
                                const std::string& context, const SourceLocation& where) const {
  const StateSpace& g = m_blocks[block].system;
  const int count = output ? g.noutputs() : g.ninputs();
  if (index < 0 || index >= count) {
    std::ostringstream os;
    os << op << ": " << quotedName(m_blocks[block].name) << (output ? " output " : " input ")
       << index + 1 << " does not exist: " << quotedName(m_blocks[block].name) << " has "
       << plural(count, output ? "output" : "input");
    if (!context.empty()) os << " (" << context << ")";
    throw MaxqError(os.str(), where);
  }
}

void Interconnection::checkSystemInput(const char* op, int k, const std::string& context,
                                       const SourceLocation& where) const {
  if (k < 0 || k >= numInputs()) {
    std::ostringstream os;
    os << op << ": system input " << k + 1 << " does not exist: the system has "
       << plural(numInputs(), "input");
    if (!context.empty()) os << " (" << context << ")";
    throw MaxqError(os.str(), where);
  }
}

void Interconnection::checkSystemOutput(const char* op, int k, const std::string& context,
                                        const SourceLocation& where) const {
  if (k < 0 || k >= numOutputs()) {
    std::ostringstream os;
    os << op << ": system output " << k + 1 << " does not exist: the system has "
       << plural(numOutputs(), "output");
    if (!context.empty()) os << " (" << context << ")";
    throw MaxqError(os.str(), where);
  }
}

void Interconnection::connect(int fromBlock, int fromOutput, int toBlock, int toInput, double gain,
                              SourceLocation where) {
  checkBlock("connect", "source", fromBlock, where);
  checkBlock("connect", "destination", toBlock, where);
  const StateSpace& gf = m_blocks[fromBlock].system;
  const StateSpace& gt = m_blocks[toBlock].system;
  std::ostringstream ctx;
  ctx << "connecting " << quotedName(m_blocks[fromBlock].name) << " output " << fromOutput + 1
      << " of " << gf.noutputs() << " to " << quotedName(m_blocks[toBlock].name) << " input "
      << toInput + 1 << " of " << gt.ninputs();
  checkPort("connect", fromBlock, fromOutput, true, ctx.str(), where);
  checkPort("connect", toBlock, toInput, false, ctx.str(), where);
  m_G.push_back({m_blocks[toBlock].inputOffset + toInput,
                 m_blocks[fromBlock].outputOffset + fromOutput, gain});
}

void Interconnection::connect(const std::string& from, const std::string& to, double gain,
                              SourceLocation where) {
  const Port a = findOutput(from, where);
  const Port b = findInput(to, where);
  connect(a.block, a.index, b.block, b.index, gain, where);
}

namespace {
std::string vectorSizes(const char* op, const std::string& fromText, size_t nFrom,
                        const std::string& toText, size_t nTo, const Eigen::MatrixXd& M) {
  std::ostringstream os;
  os << op << ": the matrix is " << M.rows() << "x" << M.cols() << " but the link goes from "
     << plural(static_cast<long>(nFrom), "signal") << " of " << fromText << " to "
     << plural(static_cast<long>(nTo), "signal") << " of " << toText << " (it needs " << nTo << "x"
     << nFrom << ")";
  return os.str();
}
}  // namespace

void Interconnection::connectMatrix(int fromBlock, std::vector<int> fromOutputs, int toBlock,
                                    std::vector<int> toInputs, const Eigen::MatrixXd& M,
                                    SourceLocation where) {
  checkBlock("connectMatrix", "source", fromBlock, where);
  checkBlock("connectMatrix", "destination", toBlock, where);
  const std::string fromName = quotedName(m_blocks[fromBlock].name),
                    toName = quotedName(m_blocks[toBlock].name);
  if (M.rows() != static_cast<long>(toInputs.size()) ||
      M.cols() != static_cast<long>(fromOutputs.size()))
    throw MaxqError(
        vectorSizes("connectMatrix", fromName, fromOutputs.size(), toName, toInputs.size(), M),
        where);
  const std::string ctx = "linking " + plural(static_cast<long>(fromOutputs.size()), "output") +
                          " of " + fromName + " (" +
                          plural(m_blocks[fromBlock].system.noutputs(), "output") + ") to " +
                          plural(static_cast<long>(toInputs.size()), "input") + " of " + toName +
                          " (" + plural(m_blocks[toBlock].system.ninputs(), "input") + ")";
  for (int o : fromOutputs) checkPort("connectMatrix", fromBlock, o, true, ctx, where);
  for (int i : toInputs) checkPort("connectMatrix", toBlock, i, false, ctx, where);
  for (size_t i = 0; i < toInputs.size(); ++i)
    for (size_t j = 0; j < fromOutputs.size(); ++j)
      m_G.push_back({m_blocks[toBlock].inputOffset + toInputs[i],
                     m_blocks[fromBlock].outputOffset + fromOutputs[j],
                     M(static_cast<long>(i), static_cast<long>(j))});
}

int Interconnection::addInput(Signal s) {
  if (s.name.empty()) {
    s.name = "u";  // (two statements: GCC 12 warns falsely on "u" + std::to_string)
    s.name += std::to_string(m_inputs.size() + 1);
  }
  m_inputs.push_back(std::move(s));
  return numInputs() - 1;
}

void Interconnection::feedInput(int systemInput, int toBlock, int toInput, double gain,
                                SourceLocation where) {
  checkBlock("feedInput", "destination", toBlock, where);
  std::ostringstream ctx;
  ctx << "feeding system input " << systemInput + 1 << " of " << numInputs() << " to "
      << quotedName(m_blocks[toBlock].name) << " input " << toInput + 1 << " of "
      << m_blocks[toBlock].system.ninputs();
  checkSystemInput("feedInput", systemInput, ctx.str(), where);
  checkPort("feedInput", toBlock, toInput, false, ctx.str(), where);
  m_H.push_back({m_blocks[toBlock].inputOffset + toInput, systemInput, gain});
}

void Interconnection::feedInputMatrix(std::vector<int> systemInputs, int toBlock,
                                      std::vector<int> toInputs, const Eigen::MatrixXd& M,
                                      SourceLocation where) {
  checkBlock("feedInputMatrix", "destination", toBlock, where);
  const std::string toName = quotedName(m_blocks[toBlock].name);
  if (M.rows() != static_cast<long>(toInputs.size()) ||
      M.cols() != static_cast<long>(systemInputs.size()))
    throw MaxqError(vectorSizes("feedInputMatrix", "the system inputs", systemInputs.size(), toName,
                                toInputs.size(), M),
                    where);
  const std::string ctx =
      "linking " + plural(static_cast<long>(systemInputs.size()), "system input") + " (of " +
      std::to_string(numInputs()) + ") to " + plural(static_cast<long>(toInputs.size()), "input") +
      " of " + toName + " (" + plural(m_blocks[toBlock].system.ninputs(), "input") + ")";
  for (int k : systemInputs) checkSystemInput("feedInputMatrix", k, ctx, where);
  for (int i : toInputs) checkPort("feedInputMatrix", toBlock, i, false, ctx, where);
  for (size_t i = 0; i < toInputs.size(); ++i)
    for (size_t j = 0; j < systemInputs.size(); ++j)
      m_H.push_back({m_blocks[toBlock].inputOffset + toInputs[i], systemInputs[j],
                     M(static_cast<long>(i), static_cast<long>(j))});
}

int Interconnection::addOutput(Signal s) {
  if (s.name.empty()) {
    s.name = "y";
    s.name += std::to_string(m_outputs.size() + 1);
  }
  m_outputs.push_back(std::move(s));
  return numOutputs() - 1;
}

int Interconnection::addOutput(Signal s, int fromBlock, int fromOutput, double gain,
                               SourceLocation where) {
  checkBlock("addOutput", "source", fromBlock, where);
  checkPort("addOutput", fromBlock, fromOutput, true,
            "defining system output " + std::to_string(numOutputs() + 1), where);
  const int k = addOutput(std::move(s));
  feedOutput(k, fromBlock, fromOutput, gain, where);
  return k;
}

int Interconnection::addOutputFromInput(Signal s, int systemInput, double gain,
                                        SourceLocation where) {
  checkSystemInput("addOutputFromInput", systemInput,
                   "defining system output " + std::to_string(numOutputs() + 1), where);
  const int k = addOutput(std::move(s));
  feedOutputFromInput(k, systemInput, gain, where);
  return k;
}

void Interconnection::feedOutput(int systemOutput, int fromBlock, int fromOutput, double gain,
                                 SourceLocation where) {
  checkBlock("feedOutput", "source", fromBlock, where);
  std::ostringstream ctx;
  ctx << "feeding " << quotedName(m_blocks[fromBlock].name) << " output " << fromOutput + 1
      << " of " << m_blocks[fromBlock].system.noutputs() << " to system output " << systemOutput + 1
      << " of " << numOutputs();
  checkPort("feedOutput", fromBlock, fromOutput, true, ctx.str(), where);
  checkSystemOutput("feedOutput", systemOutput, ctx.str(), where);
  m_Hy.push_back({systemOutput, m_blocks[fromBlock].outputOffset + fromOutput, gain});
}

void Interconnection::feedOutputMatrix(std::vector<int> systemOutputs, int fromBlock,
                                       std::vector<int> fromOutputs, const Eigen::MatrixXd& M,
                                       SourceLocation where) {
  checkBlock("feedOutputMatrix", "source", fromBlock, where);
  const std::string fromName = quotedName(m_blocks[fromBlock].name);
  if (M.rows() != static_cast<long>(systemOutputs.size()) ||
      M.cols() != static_cast<long>(fromOutputs.size()))
    throw MaxqError(vectorSizes("feedOutputMatrix", fromName, fromOutputs.size(),
                                "the system outputs", systemOutputs.size(), M),
                    where);
  const std::string ctx = "linking " + plural(static_cast<long>(fromOutputs.size()), "output") +
                          " of " + fromName + " (" +
                          plural(m_blocks[fromBlock].system.noutputs(), "output") + ") to " +
                          plural(static_cast<long>(systemOutputs.size()), "system output") +
                          " (of " + std::to_string(numOutputs()) + ")";
  for (int o : fromOutputs) checkPort("feedOutputMatrix", fromBlock, o, true, ctx, where);
  for (int k : systemOutputs) checkSystemOutput("feedOutputMatrix", k, ctx, where);
  for (size_t i = 0; i < systemOutputs.size(); ++i)
    for (size_t j = 0; j < fromOutputs.size(); ++j)
      m_Hy.push_back({systemOutputs[i], m_blocks[fromBlock].outputOffset + fromOutputs[j],
                      M(static_cast<long>(i), static_cast<long>(j))});
}

void Interconnection::feedOutputFromInput(int systemOutput, int systemInput, double gain,
                                          SourceLocation where) {
  std::ostringstream ctx;
  ctx << "feeding system input " << systemInput + 1 << " of " << numInputs()
      << " directly to system output " << systemOutput + 1 << " of " << numOutputs();
  checkSystemInput("feedOutputFromInput", systemInput, ctx.str(), where);
  checkSystemOutput("feedOutputFromInput", systemOutput, ctx.str(), where);
  m_Hr.push_back({systemOutput, systemInput, gain});
}

Interconnection::Port Interconnection::findPort(const std::string& refIn, bool output,
                                                const SourceLocation& where) const {
  const std::string ref = trimCopy(refIn);
  const char* kind = output ? "output" : "input";
  const size_t dot = ref.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 >= ref.size())
    throw MaxqError("signal reference " + quotedName(ref) +
                        " must be 'block.name' or 'block.number' (e.g. 'Vehicle.q' or 'Vehicle.3')",
                    where);
  const std::string blockName = trimCopy(ref.substr(0, dot));
  const std::string sig = trimCopy(ref.substr(dot + 1));
  const int b = blockIndex(blockName);
  if (b < 0) {
    std::ostringstream os;
    os << "unknown block " << quotedName(blockName) << " in " << quotedName(ref)
       << "; the blocks are: ";
    for (int i = 0; i < numBlocks(); ++i) os << (i ? ", " : "") << quotedName(m_blocks[i].name);
    if (numBlocks() == 0) os << "(none)";
    throw MaxqError(os.str(), where);
  }
  const StateSpace& g = m_blocks[b].system;
  const auto& list = output ? g.outputs : g.inputs;
  if (allDigits(sig)) {
    long long k = 0;
    if (!parseInteger(sig, 0LL, LLONG_MAX, k)) k = LLONG_MAX;  // beyond any size: reported below
    if (k < 1 || k > static_cast<long>(list.size())) {
      std::ostringstream os;
      os << quotedName(blockName) << " " << kind << " " << sig
         << " does not exist: " << quotedName(blockName) << " has "
         << plural(static_cast<long>(list.size()), kind) << " (in " << quotedName(ref) << ")";
      throw MaxqError(os.str(), where);
    }
    return {b, static_cast<int>(k - 1)};  // 1 <= k <= list.size()
  }
  const int k = findSignal(list, sig);
  if (k < 0)
    throw MaxqError(quotedName(blockName) + " has no " + kind + " named " + quotedName(sig) + "; " +
                        candidates(list, sig),
                    where);
  return {b, k};
}

Interconnection::Port Interconnection::findOutput(const std::string& ref,
                                                  const SourceLocation& where) const {
  return findPort(ref, true, where);
}
Interconnection::Port Interconnection::findInput(const std::string& ref,
                                                 const SourceLocation& where) const {
  return findPort(ref, false, where);
}

StateSpace Interconnection::build(std::string title, Diagnostics* notes,
                                  SourceLocation where) const {
  using Eigen::MatrixXd;
  const int nx = m_nx, nu = m_nu, ny = m_ny, m = numInputs(), p = numOutputs();
  // The limits of docs/limits.md: the dense matrices below are (nx + nu + ny)^2 at most.
  if (nx > limits::kMaxStates || nu > limits::kMaxBlockSignals || ny > limits::kMaxBlockSignals ||
      m > limits::kMaxSignals || p > limits::kMaxSignals)
    throw MaxqError("system '" + title + "' would have " + std::to_string(nx) + " states, " +
                        std::to_string(nu) + " block inputs and " + std::to_string(ny) +
                        " block outputs; the limits are " + std::to_string(limits::kMaxStates) +
                        " states and " + std::to_string(limits::kMaxBlockSignals) +
                        " block inputs and outputs (docs/limits.md)",
                    where);
  MatrixXd Ab = MatrixXd::Zero(nx, nx), Bb = MatrixXd::Zero(nx, nu), Cb = MatrixXd::Zero(ny, nx),
           Db = MatrixXd::Zero(ny, nu);
  // Empty pieces are skipped: a block at an offset into a matrix without data (e.g. B of a
  // diagram without states) is pointer arithmetic on null inside Eigen (UBSan).
  auto put = [](MatrixXd& to, Eigen::Index r, Eigen::Index c, const MatrixXd& v) {
    if (v.size() > 0) to.block(r, c, v.rows(), v.cols()) = v;
  };
  for (const auto& b : m_blocks) {
    const StateSpace& g = b.system;
    put(Ab, b.stateOffset, b.stateOffset, g.A);
    put(Bb, b.stateOffset, b.inputOffset, g.B);
    put(Cb, b.outputOffset, b.stateOffset, g.C);
    put(Db, b.outputOffset, b.inputOffset, g.D);
  }
  MatrixXd G = MatrixXd::Zero(nu, ny), H = MatrixXd::Zero(nu, m), Hy = MatrixXd::Zero(p, ny),
           Hr = MatrixXd::Zero(p, m);
  for (const auto& e : m_G) G(e.row, e.col) += e.gain;
  for (const auto& e : m_H) H(e.row, e.col) += e.gain;
  for (const auto& e : m_Hy) Hy(e.row, e.col) += e.gain;
  for (const auto& e : m_Hr) Hr(e.row, e.col) += e.gain;

  // Algebraic loop: (I - Db G) y_b = Cb x + Db H r.
  const MatrixXd DG = Db * G;
  MatrixXd MC, MDH;
  if (DG.isZero(0.0)) {
    MC = Cb;
    MDH = Db * H;
  } else {
    Eigen::PartialPivLU<MatrixXd> lu(MatrixXd::Identity(ny, ny) - DG);
    // Singularity is judged on a diagonally balanced copy S^-1 (I - DG) S (Osborne's iteration,
    // powers of 2): feedthrough chains with large gains (e.g. load torque per gimbal angle times
    // actuator gain times mixing gains) make I - DG badly scaled, and an unscaled rcond would
    // call such a well-posed, exactly solvable loop singular. Balancing does not change whether
    // the matrix is invertible.
    const double rc = balancedRcond(MatrixXd::Identity(ny, ny) - DG);
    if (!(rc > 1e3 * std::numeric_limits<double>::epsilon())) {
      // Output-level graph: y_i depends instantaneously on y_j when DG(i,j) != 0. The outputs in
      // cyclic strongly connected components (Tarjan) form the loop.
      std::vector<int> index(ny, -1), low(ny, 0), stack;
      std::vector<bool> onStack(ny, false), inLoop(ny, false);
      int counter = 0;
      std::function<void(int)> visit = [&](int v) {
        index[v] = low[v] = counter++;
        stack.push_back(v);
        onStack[v] = true;
        for (int w = 0; w < ny; ++w) {
          if (DG(w, v) == 0.0) continue;  // edge v -> w
          if (index[w] < 0) {
            visit(w);
            low[v] = std::min(low[v], low[w]);
          } else if (onStack[w]) {
            low[v] = std::min(low[v], index[w]);
          }
        }
        if (low[v] == index[v]) {
          std::vector<int> comp;
          int w;
          do {
            w = stack.back();
            stack.pop_back();
            onStack[w] = false;
            comp.push_back(w);
          } while (w != v);
          if (comp.size() > 1 || DG(v, v) != 0.0)
            for (int c : comp) inLoop[c] = true;
        }
      };
      for (int v = 0; v < ny; ++v)
        if (index[v] < 0) visit(v);
      std::ostringstream os;
      os << "interconnection " << quotedName(title)
         << ": algebraic loop is singular (I - D*G is not invertible, rcond="
         << std::setprecision(3) << rc << "); the loop passes through ";
      bool first = true;
      for (const auto& b : m_blocks) {
        std::vector<int> outs;
        for (int i = 0; i < b.system.noutputs(); ++i)
          if (inLoop[b.outputOffset + i]) outs.push_back(i);
        if (outs.empty()) continue;
        os << (first ? "" : ", ") << "block " << quotedName(b.name) << " (outputs "
           << rangesText(outs) << ")";
        first = false;
      }
      if (first) os << "the direct feedthrough of the blocks";
      throw MaxqError(os.str(), where);
    }
    // Solve only non-empty right-hand sides (Eigen's solve on ny x 0 binds a reference to null).
    MC = Cb.cols() ? MatrixXd(lu.solve(Cb)) : Cb;
    const MatrixXd DH = Db * H;
    MDH = DH.cols() ? MatrixXd(lu.solve(DH)) : DH;
  }
  StateSpace r;
  r.title = std::move(title);
  r.A = Ab + Bb * (G * MC);
  r.B = Bb * (H + G * MDH);
  r.C = Hy * MC;
  r.D = Hy * MDH + Hr;

  // State names, prefixed with the block name when they collide.
  std::map<std::string, int> count;
  for (const auto& b : m_blocks)
    for (const auto& s : b.system.states) ++count[s.name];
  for (const auto& b : m_blocks)
    for (const auto& s : b.system.states)
      r.states.push_back({count[s.name] > 1 ? b.name + "." + s.name : s.name, s.unit});
  r.inputs = m_inputs;
  r.outputs = m_outputs;

  if (notes) {
    std::vector<bool> fed(nu, false), used(m, false);
    for (const auto& e : m_G) fed[e.row] = true;
    for (const auto& e : m_H) {
      fed[e.row] = true;
      used[e.col] = true;
    }
    for (const auto& e : m_Hr) used[e.col] = true;
    for (const auto& b : m_blocks) {
      std::vector<int> open;
      for (int i = 0; i < b.system.ninputs(); ++i)
        if (!fed[b.inputOffset + i]) open.push_back(i);
      if (!open.empty())
        notes->note(b.where, "block " + quotedName(b.name) + ": " +
                                 (open.size() == 1 ? "input " : "inputs ") + rangesText(open) +
                                 " of " + std::to_string(b.system.ninputs()) +
                                 (open.size() == 1 ? " is not connected and stays zero"
                                                   : " are not connected and stay zero"));
    }
    std::vector<int> unused;
    for (int k = 0; k < m; ++k)
      if (!used[k]) unused.push_back(k);
    if (!unused.empty())
      notes->note(where, "interconnection " + quotedName(r.title) + ": system " +
                             (unused.size() == 1 ? "input " : "inputs ") + rangesText(unused) +
                             (unused.size() == 1 ? " drives nothing" : " drive nothing"));
  }
  r.validate();
  return r;
}

}  // namespace maxq
