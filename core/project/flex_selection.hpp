// Flex Mode Selection: rank the bending modes of a flexible vehicle dataset by their modal gain
// from the engines to the gyro and accelerometer (vehicle/flex_modes.hpp), report the ranking,
// and save a selection back into the vehicle dataset's Mode Selection line.
//
//   FLEX MODE SELECTION ......
//   Mode Ranking, Max-Q
//   Vehicle Title                                     : Flexible Multi-Engine Launch Vehicle ...
//   Selection (All, List .., Band f1 f2 Hz, Largest N) : Largest 6          (optional)
//   ---------------------------------------------------------------
//
// The dataset logs the ranking table (the vehicle's own selection, or the given one, marks the
// selected modes); it writes nothing. `maxq-cli modes FILE.Inp --dataset TITLE [--select TEXT]
// [--save] [--json]` runs the same on a vehicle or FLEX MODE SELECTION dataset and, with
// --save, rewrites the vehicle's Mode Selection line in the input file (atomically).
#pragma once

#include <string>
#include <vector>

#include "io/inp_file.hpp"
#include "project/run_context.hpp"
#include "vehicle/flex_modes.hpp"

namespace maxq {

struct FlexRanking {
  VehicleData vehicle;          // with flex.candidates and flex.modes (the applied selection)
  std::vector<ModeRank> ranks;  // one per candidate, file order; `selected` set
  const Dataset* vehicleDataset = nullptr;
};

// `title` names a FLIGHT VEHICLE INPUT DATA dataset with flex lines or a FLEX MODE SELECTION
// dataset. `selection` (e.g. "Largest 6"; empty = the dataset's) overrides the selection.
bool rankModes(const InpFile& inp, const std::string& title, const std::string& selection,
               FlexRanking& out, Diagnostics& diag);

// Replaces the Mode Selection line of the ranked vehicle dataset by `selection` (checked first:
// it must pick at least one mode) and saves the input file to `path` atomically.
bool saveModeSelection(InpFile& inp, const std::string& path, const FlexRanking& ranking,
                       const std::string& selection, Diagnostics& diag);

bool processFlexModeSelectionDataset(const Dataset& dataset, RunContext& ctx);

}  // namespace maxq
