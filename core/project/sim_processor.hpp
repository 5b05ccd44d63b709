// The SIMULATION dataset: a time-domain run of systems from the systems file (docs/file-formats/
// simulation.md). Each phase names an already interconnected closed-loop system of the .Qdr whose
// inputs and outputs include the limit channels; limits, inputs, events and outputs are lines:
//
//   SIMULATION ......
//   Engine-9 out at 8 s
//   Phase (start time, system title)           : 0.0 , Closed Loop Nominal
//   Phase (start time, system title)           : 8.0 , Closed Loop Engine-9 Out
//   Limit (z output, v input, lower, upper)    : dy9 cmd , dy9 lim , -0.0873 , 0.0873
//   Input Step (input, amplitude, time)        : phi_cmd , -0.0349 , 0
//   Input Lag (input, amplitude, time, tau)    : wind , 30 , 0 , 1.0
//   Duration (sec)                             : 40
//   Output Interval (sec)                      : 0.005
//   Record (signals)                           : phi , theta , psi
//   Output File                                : eng_out.csv
//   Figure                                     : Attitudes
//   Plot Panel                                 : Pitch and yaw | | theta, psi | deg
//   -----
//
// Values are comma separated (names may contain blanks). Every problem is reported at its line.
// Figure and Plot Panel lines (project/sim_figures.hpp) name the figures the front ends draw; a
// figure column that is not an output of the run is an error of runSimulation at its line.
#pragma once

#include <ostream>
#include <string>

#include "common/diagnostics.hpp"
#include "common/paths.hpp"
#include "io/inp_file.hpp"
#include "io/qdr_file.hpp"
#include "project/run_context.hpp"
#include "project/sim_figures.hpp"
#include "sim/simulator.hpp"

namespace maxq {

struct SimulationSpec {
  SimScenario scenario;
  SimOptions options;
  std::string outputFile;          // as written in the dataset (relative to the project folder)
  SourceLocation outputWhere;      // its line
  std::vector<SimFigure> figures;  // its Figure / Plot Panel lines (project/sim_figures.hpp)
};

// Parses the dataset against the systems in `qdr`; tables named by "Input Table" lines are read
// relative to `projectDir`. Returns false (with diagnostics) on any error.
bool parseSimulationDataset(const Dataset& dataset, const QdrFile& qdr,
                            const std::string& projectDir, Diagnostics& diag, SimulationSpec& spec);

// The same under a path policy (common/paths.hpp): the files the dataset names (input tables,
// the output file) must be inside policy.projectDir unless policy.allowOutsideProject, and the
// output must not be one of policy.protectedFiles. The overloads above use a policy of
// `projectDir` alone.
bool parseSimulationDataset(const Dataset& dataset, const QdrFile& qdr, const PathPolicy& policy,
                            Diagnostics& diag, SimulationSpec& spec);
bool runSimulation(const Dataset& dataset, const QdrFile& qdr, const PathPolicy& policy,
                   const std::string& csvPath, Diagnostics& diag, std::ostream* log,
                   SimResult* result = nullptr);

// Parses, simulates and writes the CSV (to `csvPath` when not empty, else the dataset's Output
// File relative to projectDir). Logs a summary and the limit report to `log` when given.
bool runSimulation(const Dataset& dataset, const QdrFile& qdr, const std::string& projectDir,
                   const std::string& csvPath, Diagnostics& diag, std::ostream* log,
                   SimResult* result = nullptr);

// Runs the SIMULATION dataset titled `title` of the input file `inpPath` against the systems
// file `qdrPath`, writing nothing (an overlay: e.g. the nominal run drawn under an engine
// failure). Tables it names are read relative to the input file's folder. False, with the
// errors in `diag` (an unreadable file, no such dataset, a bad dataset), when it cannot run.
bool simulateDatasetOf(const std::string& inpPath, const std::string& qdrPath,
                       const std::string& title, SimResult& result, Diagnostics& diag);

// The dataset processor (registered under kSimulationKeyword).
bool processSimulationDataset(const Dataset& dataset, RunContext& ctx);

}  // namespace maxq
