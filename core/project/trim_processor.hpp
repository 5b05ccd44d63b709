// The TRIM / STATIC PERFORMANCE ANALYSIS dataset (docs/file-formats/trim.md): the trim of a
// FLIGHT VEHICLE dataset of the same input file at its flight condition, its control authority,
// and optionally the trim along a trajectory table (one flight condition per row):
//
//   TRIM / STATIC PERFORMANCE ANALYSIS ......
//   Trim at Max-Q, nominal
//   Vehicle Title                              : Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec
//   Trim Forces Ay Az Too (Yes/No)             : No
//   Failed Engines (none = 0)                  : 0
//   Dispersions Delta alpha Delta beta (deg)   : 1.31  1.31
//   Output File (CSV)                          : trim_nominal.csv          (optional)
//   Trajectory Columns                         : time qbar alpha beta T4   (optional; then rows)
//   Trajectory Row                             : 60  600  -1.0  0.0  9.6e5
//
// Trajectory columns: time (s, first, increasing), mass (slug), Xcg Ycg Zcg (ft), V (ft/s),
// qbar (psf), alpha beta (deg), Ax Ay Az (ft/s^2), T<i> (nominal thrust of engine i, lb). A row
// overrides those values of the vehicle; without an Ax column the axial aero force of the
// dataset's condition is scaled by qbar and Ax follows from thrust, that force and the mass.
// Every problem is reported at its line; nothing is written when there are errors.
#pragma once

#include <string>
#include <vector>

#include "common/diagnostics.hpp"
#include "io/inp_file.hpp"
#include "project/run_context.hpp"
#include "vehicle/trim.hpp"
#include "vehicle/vehicle_data.hpp"

namespace maxq {

struct TrimRequest {
  std::string title;
  std::string vehicleTitle;
  TrimOptions options;
  std::string outputFile;                 // relative to the project folder; empty = none
  std::vector<std::string> columns;       // trajectory columns (empty = no trajectory)
  std::vector<std::vector<double>> rows;  // one per trajectory row
  std::vector<SourceLocation> rowWhere;
  SourceLocation whereVehicle, whereFailed, whereColumns, whereOutput;
};

struct TrimTrajectoryPoint {
  double time = 0.0;
  TrimResult result;
};

struct TrimRun {
  TrimRequest request;
  VehicleData vehicle;
  TrimResult point;                             // at the vehicle dataset's flight condition
  std::vector<TrimTrajectoryPoint> trajectory;  // one per row
};

bool parseTrimDataset(const Dataset& dataset, TrimRequest& out, Diagnostics& diag);

// The vehicle of one trajectory row: `base` with the row's overrides (see the header).
VehicleData trajectoryVehicle(const VehicleData& base, const std::vector<std::string>& columns,
                              const std::vector<double>& row);

// Parses, resolves the vehicle by title in `inp` and trims (point and trajectory). False with
// diagnostics on input errors; an infeasible trim is a result (true).
bool runTrimDataset(const Dataset& dataset, const InpFile& inp, TrimRun& out, Diagnostics& diag);

// Text summary (the batch log and `maxq-cli trim`): table per effector, residual, binding
// limits, authority per axis.
std::string trimReportText(const TrimResult& r);
// The JSON of `maxq-cli trim --json` (docs/cli.md).
std::string trimResultJson(const TrimRun& run);
// Trajectory CSV: "t (s)", then per effector its value (deg or dT/T), then the residual moment
// (ft-lb), feasibility (1/0) and the authority ratio per axis (a large finite value 1e9 stands
// for "no disturbance").
std::string trimTrajectoryCsv(const TrimRun& run);

// A report.md section: the trims side by side (one column per run): feasibility, the largest
// fraction of a limit, the untrimmed and residual moments, binding limits, authority per axis.
std::string trimMarkdown(const std::vector<TrimRun>& runs);

bool processTrimDataset(const Dataset& dataset, RunContext& ctx);

}  // namespace maxq
