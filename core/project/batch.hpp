// The batch runner: load an input file, open (or create) its systems file, run datasets in
// order, save the systems file atomically. The CLI verb `batch` and the GUI both drive this API.
//
//   BatchOptions opt;                      // defaults: systems file next to the .Inp
//   opt.overwrite = true;                  // replace same-title systems without asking
//   BatchResult r = runBatch("Multi-Eng-RLB.Inp", opt);
//   if (!r.ok) r.diagnostics.print(std::cerr);
//
// What runs: the datasets named in `options.datasets` (by title, in that order), or, when that
// list is empty, the file's BATCH MODE INSTRUCTIONS dataset (`options.batchTitle`, or the only /
// first one). A batch dataset lists "Program : dataset title" lines:
//
//   BATCH MODE INSTRUCTIONS ......
//   Multi-Eng-RLB models
//   Overwrite Existing Systems : Yes            (optional batch-level overwrite flag)
//   Flight Vehicle     : Shuttle with RLB, Max-Q
//   Mixing Logic       : Kmix Shuttle with RLB, Max-Q
//   Convert to Matlab  : Matlab export
//   -----------------------------------------------------------
//
// Lines run in order; the first failure stops the batch with a message naming the batch line.
//
// Saving policy (users must never lose a systems file): by default the systems file is written
// only when every step succeeded (SavePolicy::AllOrNothing); a failed or cancelled run leaves
// the existing .Qdr byte-identical. SavePolicy::KeepSucceeded writes the entries of the steps
// that succeeded before the failure (still atomically). A systems file that does not parse is
// never overwritten: the run stops before any dataset runs. Files exported by CONVERT steps
// are written when their step runs (each atomically) and are not rolled back.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "common/diagnostics.hpp"
#include "project/run_context.hpp"

namespace maxq {

enum class SavePolicy { AllOrNothing, KeepSucceeded };

struct BatchOptions {
  std::string qdrPath;                // "" = same folder and base name as the .Inp, extension .Qdr
  std::vector<std::string> datasets;  // titles to run in order; empty = run the batch dataset
  std::string batchTitle;             // which BATCH MODE INSTRUCTIONS dataset; "" = the first
  bool overwrite = false;             // replace same-title systems/matrices without asking
  SavePolicy savePolicy = SavePolicy::AllOrNothing;
  // Asked when a title exists and overwrite is false; true = replace. Null = refuse (error).
  std::function<bool(const std::string& kind, const std::string& title)> askOverwrite;
  // Progress in [0,1] with the step being run; returning false cancels before the next step.
  std::function<bool(double fraction, const std::string& what)> progress;
  std::ostream* log = nullptr;  // progress text, one line per step; may be null
  // Files named in datasets (exports, imports, tables, simulation outputs) may be outside the
  // folder of the .Inp (absolute paths, '..'); off by default (docs/limits.md, path policy).
  // The CLI's --allow-outside-project; a GUI setting can set it.
  bool allowOutsideProject = false;

  // Checks the fields; reports "BatchOptions.<field> = '<value>': <rule>" and returns false.
  bool validate(Diagnostics& diag) const;
};

struct BatchStep {
  std::string program;   // batch label ("Flight Vehicle") or the processor's program name
  std::string title;     // dataset title
  std::string keyword;   // dataset keyword ("" when not found)
  SourceLocation where;  // the batch line (or the dataset header for --dataset runs)
  bool ok = false;
};

struct BatchResult {
  bool ok = false;               // every step succeeded and the systems file was saved
  bool cancelled = false;        // the progress callback returned false
  bool saved = false;            // the systems file was written
  std::string qdrPath;           // the systems file used
  std::vector<BatchStep> steps;  // the steps that ran, in order (the last one failed if !ok)
  Diagnostics diagnostics;       // everything reported, file:line formatted
};

// The systems file of an input file, the one rule that the batch, the command line and the GUI
// follow: the .Qdr of the same stem in the input file's folder, in any case of the stem and the
// extension ("dir/Name.Inp" -> an existing "dir/name.qdr"), else "dir/Name.Qdr" (what a batch
// then creates). The folder part is kept as given (empty for a bare file name).
std::string defaultQdrPath(const std::string& inpPath);

BatchResult runBatch(const std::string& inpPath, const BatchOptions& options);

// ---- the batch dataset itself (also a row of the processor table) ----

// Batch labels: "Flight Vehicle : <title>" runs the dataset of keyword FLIGHT VEHICLE INPUT DATA
// with that title; the labels are the batchLabel column of datasetKinds()
// (project/dataset_kinds.hpp), see kindsForBatchLabel().

// Runs one BATCH MODE INSTRUCTIONS dataset through ctx (the processor of the batch row).
bool processBatchDataset(const Dataset& dataset, RunContext& ctx);

}  // namespace maxq
