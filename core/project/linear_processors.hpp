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

#include "io/inp_file.hpp"
#include "io/qdr_file.hpp"
#include "linear/state_space.hpp"
#include "project/run_context.hpp"

namespace maxq {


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
