// The limits on input files (docs/limits.md). A file, line or value beyond one of them is an
// error at its line whose message states the limit, so that a few bytes of input can never
// make MaxQ use unbounded memory or time. The limits are far above what real projects use
// (the Flixan Multi-Engine First-Stage Liquid Booster example has 542 lines of at most 129
// characters, systems of at most 86 states and transfer functions of order 4).
#pragma once

#include <cstddef>
#include <cstdint>

namespace maxq::limits {

// ---- text files (.Inp, .Qdr, m-files, ASCII matrices, CSV tables) ----
// Size of any text file read as input. A systems file must hold what kMaxStates allows: one
// 2000-state system is about 100 MB of text at 17 digits (a 400-mode flexible vehicle's .Qdr is
// 82 MB), so the bound is 1 GiB (read whole, then parsed: about twice that in memory at most).
inline constexpr std::uintmax_t kMaxFileBytes = 1024u * 1024u * 1024u;
// Lines of any text file (counted before the file is split, so 20 MB of newlines costs nothing).
inline constexpr std::size_t kMaxFileLines = 2'000'000;
// Characters per line of an input file (.Inp).
inline constexpr std::size_t kMaxInpLineLength = 10'000;
// Characters per line of the other text files (an ASCII matrix row of 1000 columns is 25,000).
inline constexpr std::size_t kMaxDataLineLength = 1'000'000;
// Lines of an input file (.Inp).
inline constexpr std::size_t kMaxInpLines = 200'000;

// ---- systems and matrices ----
// Order (denominator degree) of one transfer function.
inline constexpr int kMaxTransferFunctionOrder = 200;
// States of any system built, loaded or imported.
inline constexpr long kMaxStates = 2000;
// Inputs, outputs of any system; rows and columns of any matrix.
inline constexpr long kMaxSignals = 10'000;
// Blocks of one interconnection, and their inputs and outputs summed over the blocks.
inline constexpr int kMaxBlocks = 500;
inline constexpr long kMaxBlockSignals = 5000;
// Elements of a matrix that is not written out value by value (m-file zeros(r,c), eye(n)).
// Matrices whose values are in the file need at least 2 bytes per value, so their element
// count is also checked against the file's size.
inline constexpr long kMaxGeneratedElements = 4'000'000;

// ---- runs ----
// Rows of one simulation's output (duration / output interval + 1).
inline constexpr long kMaxSimulationRows = 2'000'000;
// Frequency points of one analysis (dataset "Wmin Wmax Points" and the CLI's --points).
inline constexpr long kMaxFrequencyPoints = 10'000'000;

// ---- messages ----
// Errors listed per run; the rest are counted ("... and N more errors").
inline constexpr int kMaxErrorsShown = 100;

}  // namespace maxq::limits
