// Project analysis: the Frequency Control Analysis of a whole project folder (the Flixan
// example's run.m), one call that `maxq-cli analyze` and any other front end only arrange.
//
//   ProjectAnalysisOptions opt;
//   opt.projectDir = "data/examples/multi-engine-rlb";
//   ProjectAnalysis a;
//   Diagnostics diag;
//   if (!analyzeProject(opt, a, diag)) diag.print(std::cerr);
//   writeProjectReport(a, "analysis", diag);   // report.json, report.md, every curve as CSV
//
// What it does, in order:
//   1. reads every input file (.Inp, any case) of the folder, in byte order of the names, those
//      with IMPORT FROM MATLAB FORMAT datasets last (they usually read what another file's batch
//      exported);
//   2. for each file, runs its TRIM datasets (the trims are reported beside the margins);
//   3. for each file with FREQUENCY CONTROL ANALYSIS datasets, runs its batch when its systems
//      file (defaultQdrPath) is missing or older than the input file, or always with `rerun`;
//   4. runs every analysis of every file together (analyzeLoopsAll) and puts the overlays on one
//      phase branch (alignConfigurations), so that reports, CSV files and plots agree.
// The first error stops the run; errors are diagnostics at their file and line.
// Plots are not made here (the core draws nothing): a front end draws them from the results
// (the CLI: plot::projectAnalysisFigures).
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "common/diagnostics.hpp"
#include "project/loop_analysis.hpp"
#include "project/project_folder.hpp"
#include "project/trim_processor.hpp"

namespace maxq {

struct ProjectAnalysisOptions {
  std::string projectDir;            // the folder of the input files; must exist
  bool rerun = false;                // run every batch, even when its systems file is up to date
  bool allowOutsideProject = false;  // for the batch runs (BatchOptions::allowOutsideProject)
  std::ostream* log =
      nullptr;  // one line per batch run ("running the batch of X.Inp"); may be null

  // Throws MaxqError "ProjectAnalysisOptions.<field> = <value>: <rule>" (common/option_check).
  void validate() const;
};

struct ProjectAnalysis {
  std::vector<std::string> inputFiles;      // every input file read, in run order
  std::vector<std::string> batchesRun;      // the input files whose batch ran
  std::vector<LoopAnalysisResult> results;  // one per FREQUENCY CONTROL ANALYSIS dataset, aligned
  std::vector<TrimRun> trims;               // one per TRIM dataset
};

// Runs steps 1-4 above. False, with the reason in `diag`, on the first error; a folder with no
// FREQUENCY CONTROL ANALYSIS dataset is an error at the folder.
bool analyzeProject(const ProjectAnalysisOptions& options, ProjectAnalysis& out, Diagnostics& diag);

// Writes into `outDir` (created): report.json and report.md (the loop-analysis reports of
// loop_analysis.hpp, the trim table appended to report.md when there are trims) and every
// curve as CSV (writeLoopAnalysisCsv). Each file is written atomically. Returns the paths
// written; on an error, what was written before it, with the error in `diag`.
std::vector<std::string> writeProjectReport(const ProjectAnalysis& analysis,
                                            const std::string& outDir, Diagnostics& diag);

// A few lines per configuration: closed-loop stability, and per axis the lower / upper gain
// margin (dB) and the phase margin (deg), "-" where there is none.
std::string projectAnalysisSummary(const ProjectAnalysis& analysis);

}  // namespace maxq
