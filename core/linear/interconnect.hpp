// Interconnection: a general block diagram of linear systems, reduced to one StateSpace.
//
// Blocks are StateSpace systems (a constant matrix K enters as the static system y = K u, see
// staticGain). With all blocks stacked block-diagonally,
//
//   dx/dt = Ab x + Bb u_b          x   = [x_1; ...; x_N]   (nb = sum of the blocks' states)
//     y_b = Cb x + Db u_b          u_b = [u_1; ...; u_N]   (mb = sum of the blocks' inputs)
//                                  y_b = [y_1; ...; y_N]   (pb = sum of the blocks' outputs)
//
// the connections define four gain matrices (every connect() adds into one entry; several
// connections into the same input are summed):
//
//   u_b = G y_b + H r        G: mb x pb (block output -> block input), H: mb x m (system input)
//   y   = Hy y_b + Hr r      Hy: p x pb (block output -> system output), Hr: p x m (direct)
//
// where r (m) are the system inputs and y (p) the system outputs. Algebraic loops are solved
// exactly: with M = (I - Db G)^-1 (pb x pb),
//
//   y_b = M Cb x + M Db H r
//   A = Ab + Bb G M Cb            B = Bb (H + G M Db H)
//   C = Hy M Cb                   D = Hy M Db H + Hr
//
// | Matrix | Rows | Columns |
// |--------|------|---------|
// | A      | nb   | nb      |
// | B      | nb   | m       |
// | C      | p    | nb      |
// | D      | p    | m       |
//
// A singular I - Db G throws MaxqError naming the blocks whose feedthrough forms the loop.
// The states of the result are the blocks' states in block order; a state name that occurs in
// more than one block (or twice in one) is prefixed with its block name ("Vehicle.q").
// All indices in this API are 0-based; messages count from 1, as users do.
// Every check that can fail throws MaxqError at the SourceLocation given with the call, naming
// both ends of the connection and their sizes.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "common/diagnostics.hpp"
#include "linear/state_space.hpp"

namespace maxq {

class Interconnection {
 public:
  // A block input or output (0-based block and signal indices).
  struct Port {
    int block = -1;
    int index = -1;
  };

  // Adds a block; `name` is short, unique, non-empty and has no '.' (it prefixes signal
  // references "name.signal"). Validates the system. Returns the block's index.
  int addBlock(StateSpace system, std::string name, SourceLocation where = {});
  int blockIndex(const std::string& name) const;  // -1 when unknown
  int numBlocks() const { return static_cast<int>(m_blocks.size()); }
  const StateSpace& block(int i) const { return m_blocks.at(i).system; }
  const std::string& blockName(int i) const { return m_blocks.at(i).name; }

  // u[toBlock][toInput] += gain * y[fromBlock][fromOutput]
  void connect(int fromBlock, int fromOutput, int toBlock, int toInput, double gain = 1.0,
               SourceLocation where = {});
  // By reference "block.signal" (exact signal name) or "block.3" (1-based index),
  // e.g. connect("Vehicle.q", "FCS.q"). Unknown names list the candidates.
  void connect(const std::string& from, const std::string& to, double gain = 1.0,
               SourceLocation where = {});
  // Whole vector through a matrix: u[toBlock][toInputs] += M * y[fromBlock][fromOutputs],
  // M is toInputs.size() x fromOutputs.size().
  void connectMatrix(int fromBlock, std::vector<int> fromOutputs, int toBlock,
                     std::vector<int> toInputs, const Eigen::MatrixXd& M,
                     SourceLocation where = {});

  // A new system input r[k] (returned k); an empty name becomes "u<k+1>".
  int addInput(Signal s);
  int numInputs() const { return static_cast<int>(m_inputs.size()); }
  const std::vector<Signal>& inputs() const { return m_inputs; }
  // u[toBlock][toInput] += gain * r[systemInput]
  void feedInput(int systemInput, int toBlock, int toInput, double gain = 1.0,
                 SourceLocation where = {});
  // u[toBlock][toInputs] += M * r[systemInputs]
  void feedInputMatrix(std::vector<int> systemInputs, int toBlock, std::vector<int> toInputs,
                       const Eigen::MatrixXd& M, SourceLocation where = {});

  // A new system output y[k] (returned k) with no source yet; an empty name becomes "y<k+1>".
  int addOutput(Signal s);
  int numOutputs() const { return static_cast<int>(m_outputs.size()); }
  const std::vector<Signal>& outputs() const { return m_outputs; }
  // A new system output y[k] = gain * y[fromBlock][fromOutput]; returns k.
  int addOutput(Signal s, int fromBlock, int fromOutput, double gain = 1.0,
                SourceLocation where = {});
  // A new system output y[k] = gain * r[systemInput]; returns k.
  int addOutputFromInput(Signal s, int systemInput, double gain = 1.0, SourceLocation where = {});
  // y[systemOutput] += gain * y[fromBlock][fromOutput]
  void feedOutput(int systemOutput, int fromBlock, int fromOutput, double gain = 1.0,
                  SourceLocation where = {});
  // y[systemOutputs] += M * y[fromBlock][fromOutputs]
  void feedOutputMatrix(std::vector<int> systemOutputs, int fromBlock, std::vector<int> fromOutputs,
                        const Eigen::MatrixXd& M, SourceLocation where = {});
  // y[systemOutput] += gain * r[systemInput]
  void feedOutputFromInput(int systemOutput, int systemInput, double gain = 1.0,
                           SourceLocation where = {});

  // Resolves "block.signal" / "block.3" to a block output or input; throws MaxqError at `where`
  // ("'Vehicle' has no output named 'qq'; its outputs are: p, q, r").
  Port findOutput(const std::string& ref, const SourceLocation& where = {}) const;
  Port findInput(const std::string& ref, const SourceLocation& where = {}) const;

  // Reduces the diagram (formulas above). Unconnected block inputs are zero; they and system
  // inputs that drive nothing are reported as notes to `notes` when given. Throws MaxqError
  // (at `where`, e.g. the dataset's title line) when the algebraic loop is singular.
  StateSpace build(std::string title, Diagnostics* notes = nullptr,
                   SourceLocation where = {}) const;

 private:
  struct Block {
    StateSpace system;
    std::string name;
    SourceLocation where;
    int inputOffset = 0, outputOffset = 0, stateOffset = 0;
  };
  // One gain entry of G, H, Hy or Hr (global 0-based indices).
  struct Entry {
    int row = 0, col = 0;
    double gain = 0.0;
  };

  void checkBlock(const char* op, const char* what, int block, const SourceLocation& where) const;
  void checkPort(const char* op, int block, int index, bool output, const std::string& context,
                 const SourceLocation& where) const;
  void checkSystemInput(const char* op, int k, const std::string& context,
                        const SourceLocation& where) const;
  void checkSystemOutput(const char* op, int k, const std::string& context,
                         const SourceLocation& where) const;
  std::string portText(int block, int index, bool output) const;
  Port findPort(const std::string& ref, bool output, const SourceLocation& where) const;

  std::vector<Block> m_blocks;
  std::vector<Signal> m_inputs, m_outputs;
  std::vector<Entry> m_G, m_H, m_Hy, m_Hr;
  int m_nx = 0, m_nu = 0, m_ny = 0;  // totals over the blocks
};

}  // namespace maxq
