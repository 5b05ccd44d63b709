// Dataset processors for the flight vehicle, its mixing logic and its actuators:
//
//   FLIGHT VEHICLE INPUT DATA   vehicle data -> state-space vehicle model (title = dataset title)
//   MIXING LOGIC MATRIX         vehicle title + directions -> named matrix K (n_effectors x n_dirs)
//   ACTUATOR MODEL              gimbal / throttle actuator banks, or the combined set of a vehicle
//
// The layouts, with complete examples, are in docs/file-formats/vehicle.md. Every parser reads
// the whole dataset and reports every problem at its line ("file.Inp:LINE: error: ..."), then
// validate() checks the physics (also at the lines). Nothing is saved when there are errors.
#pragma once

#include "io/inp_file.hpp"
#include "linear/state_space.hpp"
#include "project/run_context.hpp"
#include "vehicle/actuators.hpp"
#include "vehicle/mixing_logic.hpp"
#include "vehicle/vehicle_data.hpp"

namespace maxq {

// Parse a vehicle dataset (syntax and value checks, including validate()). Returns false when
// any error was reported; `out` then holds what could be read. `selectedModalFile` is the
// project's selected modal-data file (InpFile::selectedModalFile), read when the dataset's
// "Modal Data File" is '*'; '*' without one is an error at that line.
bool parseVehicleDataset(const Dataset& dataset, VehicleData& out, Diagnostics& diag,
                         const std::string& selectedModalFile = {});

struct MixingRequest {
  std::string title;         // dataset title
  std::string vehicleTitle;  // FLIGHT VEHICLE INPUT DATA title in the same input file
  MixingOptions options;     // directions, matrix name, extra failed engines
  SourceLocation whereVehicle, whereDirections, whereFailed, whereName;
};
bool parseMixingDataset(const Dataset& dataset, MixingRequest& out, Diagnostics& diag);
// Resolves the vehicle by title in `inp`, parses it and computes K. Errors go to `diag`.
bool buildMixingLogic(const Dataset& dataset, const InpFile& inp, MixingLogic& out,
                      Diagnostics& diag);
// The same from a request built by a front end (the GUI's mixing dialog) instead of a dataset:
// the vehicle `request.vehicleTitle` of `inp`, the options of `request`. Errors at the request's
// locations when known, else at the vehicle dataset.
bool buildMixingLogic(const MixingRequest& request, const InpFile& inp, MixingLogic& out,
                      Diagnostics& diag);
// What the mixing logic is, for a person deciding whether to keep it: K (rows = actuator
// commands, columns = demanded directions) and its check (the full model's effectiveness times K,
// ideally the identity) to 4 significant digits, max |check - I| and the condition number.
std::string mixingLogicSummary(const MixingLogic& mix);

// Parse an ACTUATOR MODEL dataset and build its system (the combined kind resolves the vehicle
// by title in `inp`).
bool buildActuatorModel(const Dataset& dataset, const InpFile* inp, StateSpace& out,
                        Diagnostics& diag);

// A mode selection ("All", "List 1 3 5-7", "Band 1 8 Hz", "Largest 6") from text; errors at `where`.
bool parseModeSelectionText(const std::string& text, const SourceLocation& where,
                            ModeSelection& out, Diagnostics& diag);

// The processors of the table in core/project/processors.cpp.
bool processFlightVehicleDataset(const Dataset& dataset, RunContext& ctx);
bool processMixingLogicDataset(const Dataset& dataset, RunContext& ctx);
bool processActuatorModelDataset(const Dataset& dataset, RunContext& ctx);

}  // namespace maxq
