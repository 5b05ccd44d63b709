// The table of dataset kinds (project/dataset_kinds.hpp): one row per keyword. To add a kind,
// follow docs/architecture.md section 5: declare its processor below and add its row.
#include <algorithm>
#include <new>

#include "project/batch.hpp"
#include "project/flex_selection.hpp"
#include "project/run_context.hpp"
#include "project/trim_processor.hpp"
#include "project/vehicle_processors.hpp"

namespace maxq {

// Processors (each in its own file of core/project/).
bool processConvertDataset(const Dataset& dataset, RunContext& ctx);  // convert_processor.cpp
bool processFrequencyAnalysisDataset(const Dataset& dataset, RunContext& ctx);  // loop_analysis.cpp
bool processTransferFunctionsDataset(const Dataset& dataset,
                                     RunContext& ctx);  // linear_processors.cpp
bool processInterconnectionDataset(const Dataset& dataset,
                                   RunContext& ctx);                     // linear_processors.cpp
bool processImportDataset(const Dataset& dataset, RunContext& ctx);      // convert_processor.cpp
bool processSimulationDataset(const Dataset& dataset, RunContext& ctx);  // sim_processor.cpp
bool processSweepDataset(const Dataset& dataset, RunContext& ctx);       // sweep.cpp

const std::vector<DatasetKind>& datasetKinds() {
  // keyword, program name, batch label, GUI menu entry, processor
  static const std::vector<DatasetKind> table = {
      {kConvertKeyword, "Convert to Matlab", "Convert to Matlab", "Export Systems to Matlab...",
       processConvertDataset},
      {kImportKeyword, "Import from Matlab", "Import from Matlab", nullptr, processImportDataset},
      {kBatchKeyword, "Batch Mode", nullptr, "Run Batch Mode Instructions", processBatchDataset},
      {kFrequencyAnalysisKeyword, "Frequency Control Analysis", "Frequency Analysis",
       "Open-Loop Stability, Loop at a Time (Nichols, Bode, Margins)",
       processFrequencyAnalysisDataset},
      {kTransferFunctionsKeyword, "Transfer Functions", "Transfer Functions",
       "Combine Transfer Functions to State System", processTransferFunctionsDataset},
      {kInterconnectionKeyword, "System Connection", "System Connection",
       "Combine State-Space Systems and Matrices", processInterconnectionDataset},
      {kFlightVehicleKeyword, "Flight Vehicle State-Space", "Flight Vehicle",
       "Flight Vehicle State-Space", processFlightVehicleDataset},
      {kMixingLogicKeyword, "Mixing Logic", "Mixing Logic", "Create Mixing Logic/ TVC",
       processMixingLogicDataset},
      {kActuatorModelKeyword, "Actuator Model", "Actuator Model", "Actuator State-Space",
       processActuatorModelDataset},
      {kSimulationKeyword, "Simulation", "Simulation", "Time Simulation (Simulation Data Sets)",
       processSimulationDataset},
      {kTrimKeyword, "Trim / Static Performance", "Trim", "Trim/ Static Performance Analysis",
       processTrimDataset},
      {kEngineFailureSweepKeyword, "Engine Failure Sweep", "Engine Failure Sweep",
       "Sweeps: Every Engine Failure, Dispersions", processSweepDataset},
      {kDispersionKeyword, "Dispersion Analysis", "Dispersion Analysis",
       "Sweeps: Every Engine Failure, Dispersions", processSweepDataset},
      {kFlexModeSelectionKeyword, "Flex Mode Selection", "Flex Mode Selection",
       "Flex Mode Selection", processFlexModeSelectionDataset},
  };
  return table;
}

const DatasetKind* findDatasetKind(const std::string& keyword) {
  for (const auto& k : datasetKinds())
    if (keyword == k.keyword) return &k;
  return nullptr;
}

std::vector<const DatasetKind*> kindsForBatchLabel(const std::string& label) {
  std::vector<const DatasetKind*> out;
  for (const auto& k : datasetKinds())
    if (k.batchLabel && equalsIgnoreCase(k.batchLabel, label)) out.push_back(&k);
  if (out.empty() && !label.empty()) {
    for (const auto& k : datasetKinds())
      if (startsWithIgnoreCase(k.programName, label)) out.push_back(&k);
  }
  return out;
}

bool runDataset(const Dataset& dataset, RunContext& ctx) {
  const DatasetKind* p = findDatasetKind(dataset.keyword);
  if (!p) {
    std::string known;
    for (const auto& q : datasetKinds())
      known += std::string(known.empty() ? "" : ", ") + q.keyword;
    ctx.diag->error(dataset.where, "no program processes '" + dataset.keyword +
                                       "' datasets (known: " + known + ")");
    return false;
  }
  const int before = ctx.diag->errorCount();
  bool ok = false;
  try {
    ok = p->run(dataset, ctx);
  } catch (const MaxqError& e) {
    Diagnostic d = e.toDiagnostic();
    if (!d.where.known()) d.where = dataset.where;
    ctx.diag->add(d);
    ok = false;
  } catch (const std::bad_alloc&) {
    ctx.diag->error(dataset.where,
                    std::string(p->programName) + ": out of memory on dataset '" + dataset.title +
                        "': a size in it is too large for this machine (see docs/limits.md)");
    ok = false;
  } catch (const std::exception& e) {
    ctx.diag->error(dataset.where, std::string(p->programName) + " failed: " + e.what());
    ok = false;
  }
  // A processor that reported an error has failed, whatever it returned.
  if (ctx.diag->errorCount() > before) ok = false;
  if (!ok && ctx.diag->errorCount() == before)
    ctx.diag->error(dataset.where,
                    std::string(p->programName) + " failed on dataset '" + dataset.title + "'");
  return ok;
}

}  // namespace maxq
