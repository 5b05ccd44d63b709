// The dataset-processor table: one row per dataset keyword. To add a dataset kind, declare its
// processor below, add a row to datasetProcessors() and, when batch files name it, a row to
// batchPrograms().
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
bool processTransferFunctionsDataset(const Dataset& dataset, RunContext& ctx);  // linear_processors.cpp
bool processInterconnectionDataset(const Dataset& dataset, RunContext& ctx);    // linear_processors.cpp
bool processImportDataset(const Dataset& dataset, RunContext& ctx);   // convert_processor.cpp
bool processSimulationDataset(const Dataset& dataset, RunContext& ctx);  // sim_processor.cpp
bool processSweepDataset(const Dataset& dataset, RunContext& ctx);  // sweep.cpp

const std::vector<ProcessorInfo>& datasetProcessors() {
  static const std::vector<ProcessorInfo> table = {
      {"CONVERT TO MATLAB FORMAT", "Convert to Matlab", processConvertDataset},
      {"IMPORT FROM MATLAB FORMAT", "Import from Matlab", processImportDataset},
      {kBatchKeyword, "Batch Mode", processBatchDataset},
      {"FREQUENCY CONTROL ANALYSIS", "Frequency Control Analysis", processFrequencyAnalysisDataset},
      {"SYSTEM OF TRANSFER FUNCTIONS", "Transfer Functions", processTransferFunctionsDataset},
      {"INTERCONNECTION OF SYSTEMS", "System Connection", processInterconnectionDataset},
      {kFlightVehicleKeyword, "Flight Vehicle State-Space", processFlightVehicleDataset},
      {kMixingLogicKeyword, "Mixing Logic", processMixingLogicDataset},
      {kActuatorModelKeyword, "Actuator Model", processActuatorModelDataset},
      {"SIMULATION", "Simulation", processSimulationDataset},
      {kTrimKeyword, "Trim / Static Performance", processTrimDataset},
      {"ENGINE FAILURE SWEEP", "Engine Failure Sweep", processSweepDataset},
      {"DISPERSION ANALYSIS", "Dispersion Analysis", processSweepDataset},
      {kFlexModeSelectionKeyword, "Flex Mode Selection", processFlexModeSelectionDataset},
  };
  return table;
}

const std::vector<BatchProgram>& batchPrograms() {
  static const std::vector<BatchProgram> table = {
      {"Convert to Matlab", "CONVERT TO MATLAB FORMAT"},
      {"Import from Matlab", "IMPORT FROM MATLAB FORMAT"},
      {"Flight Vehicle", "FLIGHT VEHICLE INPUT DATA"},
      {"Mixing Logic", "MIXING LOGIC MATRIX"},
      {"Actuator Model", "ACTUATOR MODEL"},
      {"Transfer Functions", "SYSTEM OF TRANSFER FUNCTIONS"},
      {"System Connection", "INTERCONNECTION OF SYSTEMS"},
      {"Frequency Analysis", "FREQUENCY CONTROL ANALYSIS"},
      {"Simulation", "SIMULATION"},
      {"Trim", "TRIM / STATIC PERFORMANCE ANALYSIS"},
      {"Engine Failure Sweep", "ENGINE FAILURE SWEEP"},
      {"Dispersion Analysis", "DISPERSION ANALYSIS"},
      {"Flex Mode Selection", "FLEX MODE SELECTION"},
  };
  return table;
}

const ProcessorInfo* findProcessor(const std::string& keyword) {
  for (const auto& p : datasetProcessors())
    if (keyword == p.keyword) return &p;
  return nullptr;
}

bool runDataset(const Dataset& dataset, RunContext& ctx) {
  const ProcessorInfo* p = findProcessor(dataset.keyword);
  if (!p) {
    std::string known;
    for (const auto& q : datasetProcessors()) known += std::string(known.empty() ? "" : ", ") + q.keyword;
    ctx.diag->error(dataset.where, "no program processes '" + dataset.keyword + "' datasets (known: " + known + ")");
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
    ctx.diag->error(dataset.where, std::string(p->programName) + ": out of memory on dataset '" + dataset.title +
                                       "': a size in it is too large for this machine (see docs/limits.md)");
    ok = false;
  } catch (const std::exception& e) {
    ctx.diag->error(dataset.where, std::string(p->programName) + " failed: " + e.what());
    ok = false;
  }
  // A processor that reported an error has failed, whatever it returned.
  if (ctx.diag->errorCount() > before) ok = false;
  if (!ok && ctx.diag->errorCount() == before)
    ctx.diag->error(dataset.where, std::string(p->programName) + " failed on dataset '" + dataset.title + "'");
  return ok;
}

}  // namespace maxq
