// Dataset processors for linear systems built from pieces:
//
//   SYSTEM OF TRANSFER FUNCTIONS   SISO transfer functions and gain connections -> one system
//   INTERCONNECTION OF SYSTEMS     systems and matrices of the .Qdr and connections -> one system
//
// The layouts are in docs/file-formats/transfer-functions.md and interconnection.md. Both
// processors parse the whole dataset, reporting every problem at its line (file:line), then
// reduce the diagram with maxq::Interconnection (exact algebraic loops) and save the result in
// the systems file under the dataset's title.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "io/inp_file.hpp"
#include "io/qdr_file.hpp"
#include "linear/state_space.hpp"
#include "linear/transfer_function.hpp"
#include "project/run_context.hpp"

namespace maxq {

// ---- SYSTEM OF TRANSFER FUNCTIONS, parsed (before realisation and reduction) ----------------
//
// What the lines of the dataset say, as plain data: the TF blocks (k = 1..n in order) with their
// coefficients as written (highest power of s first, leading zeros kept), the connections, and
// the defined inputs (i = 1..m) and outputs (j = 1..p). buildTransferFunctionSystem reduces this;
// the GUI's "Transfer Functions Interconnection" dialog fills its tables from it.

enum class TfEndKind { Input, Tf, Output };
// One end of a connection, "Input 2 {Pitch Rate}": kind, 0-based index, the text in braces ("" when
// absent).
struct TfEndpoint {
  TfEndKind kind = TfEndKind::Input;
  int index = 0;
  std::string label;
};
// "(input|tf|output) <digits> [{label}]", case-insensitive, as a connection line writes it;
// nullopt when the text is not one (*why, when given, says why an index is bad: "" otherwise).
std::optional<TfEndpoint> parseTfEndpoint(const std::string& text, std::string* why = nullptr);
// "Input 2" / "TF 1" / "Output 1" (1-based, no label).
std::string tfEndpointText(const TfEndpoint& e);

struct TfSystemBlock {
  std::string name;      // "TF k : <name>"
  TransferFunction tf;   // as written (leading zeros kept)
  SourceLocation where;  // the "TF k : name" line
  int numeratorLine =
      0;  // file line numbers of "Numerator : ..." / "Denominator : ..."; 0 when missing
  int denominatorLine = 0;
  bool complete = false;  // both polynomials read without error
};
struct TfSystemLink {
  TfEndpoint from, to;  // from: Input or Tf; to: Tf or Output
  double gain = 1.0;
  SourceLocation where;
};
struct TfSystemSpec {
  std::vector<TfSystemBlock> blocks;    // TF 1..n; a block line with errors is left out
  std::vector<TfSystemLink> links;      // in file order; a line with errors is left out
  std::vector<Signal> inputs, outputs;  // "Input i Name : name (unit)" (parseSignalText)
  std::vector<SourceLocation> inputAt, outputAt;
};
// Reads every line of the dataset into `spec`, reporting each malformed line at file:line (the
// messages of buildTransferFunctionSystem's parsing stage). Indices in connections are not yet
// checked against the definitions, and no TF is realised. True when no error was added.
bool parseTransferFunctionSystem(const Dataset& dataset, TfSystemSpec& spec, Diagnostics& diag);

// Parse and reduce, without saving. Every problem goes to `diag` (errors with file:line; notes
// for unconnected inputs). Returns false (and leaves `out` unspecified) when there were errors.
bool buildTransferFunctionSystem(const Dataset& dataset, StateSpace& out, Diagnostics& diag);
bool buildInterconnectedSystem(const Dataset& dataset, const QdrFile& qdr, StateSpace& out,
                               Diagnostics& diag);

// The processors of the table in core/project/processors.cpp: build, then ctx.saveSystem.
bool processTransferFunctionsDataset(const Dataset& dataset, RunContext& ctx);
bool processInterconnectionDataset(const Dataset& dataset, RunContext& ctx);

// "Theta Error (rad)" -> {"Theta Error", "rad"}; "Nz" -> {"Nz", ""}. The unit is the text in the
// last pair of parentheses at the end of the text.
Signal parseSignalText(const std::string& text);

}  // namespace maxq
