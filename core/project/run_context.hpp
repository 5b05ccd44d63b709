// Running datasets: the context every dataset processor gets (the table of kinds and their
// processors is project/dataset_kinds.hpp).
//
// A processor reads one Dataset of the input file, computes, and saves its result (systems,
// matrices, exported files) through the RunContext, which applies the overwrite policy and
// collects diagnostics. Processors never print and never open dialogs: the CLI and the GUI
// drive them (the GUI supplies askOverwrite and progress callbacks).
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "common/diagnostics.hpp"
#include "common/paths.hpp"
#include "io/inp_file.hpp"
#include "io/qdr_file.hpp"
#include "project/dataset_kinds.hpp"

namespace maxq {

struct RunContext {
  const InpFile* inp = nullptr;      // the input file the dataset came from
  QdrFile* qdr = nullptr;            // the systems file being built (saved by the caller)
  std::string qdrPath;               // where `qdr` lives (for messages)
  std::string projectDir;            // folder of the input file; exports are written here
  std::string inpPath;               // the input file being run ("" when not from a file)
  bool allowOutsideProject = false;  // files named in datasets may leave projectDir (opt-in)
  bool overwrite = false;            // replace same-title entries without asking
  Diagnostics* diag = nullptr;
  std::ostream* log = nullptr;  // progress text ("Flight Vehicle: <title> ... saved"); may be null
  // Asked when a title exists and overwrite is false; true = replace. Null = refuse with an error.
  std::function<bool(const std::string& kind, const std::string& title)> askOverwrite;
  // Progress in [0,1] with a short label; returning false cancels the run.
  std::function<bool(double fraction, const std::string& what)> progress;

  // Save into the systems file honouring the overwrite policy. On refusal reports
  // "<where>: error: system '<title>' already exists in <qdr>; use --overwrite to replace it".
  bool saveSystem(StateSpace system, const SourceLocation& where);
  bool saveMatrix(NamedMatrix matrix, const SourceLocation& where);
  // A path relative to projectDir (absolute paths unchanged). No policy: for names the
  // program makes itself; names read from datasets go through resolveInput/resolveOutput.
  std::string resolve(const std::string& path) const;
  // The path policy of common/paths.hpp for this run: projectDir, allowOutsideProject, and the
  // .Inp and the .Qdr as protected files.
  PathPolicy pathPolicy() const;
  // A file named at `where` in a dataset, resolved under the policy; false (with an error at
  // `where`) when the policy forbids it, or for an input that is missing or not a regular file.
  bool resolveInput(const std::string& name, const SourceLocation& where, std::string& out,
                    const std::string& what = "input file") const;
  bool resolveOutput(const std::string& name, const SourceLocation& where, std::string& out,
                     const std::string& what = "output file") const;
  // Adds the diagnostics of reading a file; for a file outside the project folder (allowed by
  // the opt-in) only where each problem is, never what the file contains.
  void reportFileDiagnostics(const Diagnostics& fileDiag, const std::string& resolvedPath) const;
  void logLine(const std::string& text) const;
};

// Runs one dataset through its processor; an unknown keyword is an error at the header line.
bool runDataset(const Dataset& dataset, RunContext& ctx);

}  // namespace maxq
