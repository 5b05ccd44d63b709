// Every dataset kind MaxQ knows, in one table: its keyword (the header line of a dataset in an
// .Inp file), the program that processes it, the label that BATCH MODE INSTRUCTIONS lines use
// for it, the GUI menu entry that runs it, and its processor. One row per kind in
// datasetKinds() (core/project/processors.cpp); the command line, the batch runner and the GUI
// all read this table. docs/architecture.md section 5 is the checklist for adding a kind.
#pragma once

#include <string>
#include <vector>

namespace maxq {

struct Dataset;
struct RunContext;

// The keywords (as written on a dataset's header line).
inline constexpr const char* kBatchKeyword = "BATCH MODE INSTRUCTIONS";
inline constexpr const char* kConvertKeyword = "CONVERT TO MATLAB FORMAT";
inline constexpr const char* kImportKeyword = "IMPORT FROM MATLAB FORMAT";
inline constexpr const char* kFlightVehicleKeyword = "FLIGHT VEHICLE INPUT DATA";
inline constexpr const char* kMixingLogicKeyword = "MIXING LOGIC MATRIX";
inline constexpr const char* kActuatorModelKeyword = "ACTUATOR MODEL";
inline constexpr const char* kTransferFunctionsKeyword = "SYSTEM OF TRANSFER FUNCTIONS";
inline constexpr const char* kInterconnectionKeyword = "INTERCONNECTION OF SYSTEMS";
inline constexpr const char* kFrequencyAnalysisKeyword = "FREQUENCY CONTROL ANALYSIS";
inline constexpr const char* kSimulationKeyword = "SIMULATION";
inline constexpr const char* kTrimKeyword = "TRIM / STATIC PERFORMANCE ANALYSIS";
inline constexpr const char* kEngineFailureSweepKeyword = "ENGINE FAILURE SWEEP";
inline constexpr const char* kDispersionKeyword = "DISPERSION ANALYSIS";
inline constexpr const char* kFlexModeSelectionKeyword = "FLEX MODE SELECTION";

using DatasetProcessor = bool (*)(const Dataset& dataset, RunContext& ctx);

struct DatasetKind {
  const char* keyword;      // e.g. "FLIGHT VEHICLE INPUT DATA"
  const char* programName;  // the program that processes it, e.g. "Flight Vehicle State-Space"
  const char* batchLabel;   // the label of batch lines ("Flight Vehicle : TITLE"); nullptr: none
  const char* menuLabel;    // the GUI menu entry that runs it; nullptr: none
  DatasetProcessor run;
};

// The table, in the order the command line lists the kinds.
const std::vector<DatasetKind>& datasetKinds();
// The row of a keyword (exact), or nullptr.
const DatasetKind* findDatasetKind(const std::string& keyword);
// The kinds a batch line's label runs: the row whose batchLabel equals it (case-insensitive),
// else the rows whose program name starts with it; empty when none.
std::vector<const DatasetKind*> kindsForBatchLabel(const std::string& label);

}  // namespace maxq
