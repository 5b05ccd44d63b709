// The simulation CSV that `maxq-cli plot --kind time` reads back: the files written by
// `simulate` (header "t (s),name (unit),...") or `sim` ("t,name (unit),...").
//
//   t (s),phi (rad),theta (rad)      <- header: the time column, then m >= 1 named signals
//   0,0,0                            <- N >= 1 rows of 1 + m finite numbers, time not decreasing
//
// Result: run.columns (m signals, name and unit split at the last " (...)"), run.t (N),
// run.y (N x m). Every problem is "file:line: error: ..."; at most 20 errors, then a note.
// The reader of the files simResultCsv writes (sim/simulator.hpp); fuzzed by
// fuzz/fuzz_run_csv.
#pragma once

#include <string>

#include "common/diagnostics.hpp"
#include "sim/simulator.hpp"

namespace maxq {

// Parses `text`; `path` names the file in messages. False (with diagnostics) on any error.
bool parseRunCsv(const std::string& text, const std::string& path, SimResult& run,
                 Diagnostics& diag);
// Reads the file at `path` and parses it; a file that cannot be opened is an error.
bool readRunCsv(const std::string& path, SimResult& run, Diagnostics& diag);

}  // namespace maxq
