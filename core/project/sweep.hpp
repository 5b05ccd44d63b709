// Sweep analyses: every engine failure, and Monte Carlo dispersions, of one project.
//
// A sweep dataset names a model input file (default: its own file), a FREQUENCY CONTROL ANALYSIS
// dataset of that file, and what changes from case to case. The model is built once (the model
// file's batch dataset, without its Convert / Simulation / Frequency Analysis steps, into a
// systems file kept in memory; nothing is written to the project's .Qdr). Then every row of the
// sweep
//
//   1. copies the parsed model file and changes numbers of its datasets IN MEMORY (the values
//      of the InpLine items; no input text is generated), in this order: the Set lines, the
//      parameter draws of the case, the engine failure with its rebalance rule;
//   2. re-runs, on a copy of the base systems file, every FLIGHT VEHICLE, MIXING LOGIC, ACTUATOR
//      MODEL and SYSTEM OF TRANSFER FUNCTIONS step of the batch and then the interconnections
//      named by the sweep's "Interconnection" lines (default: every interconnection of the batch),
//      in batch order; IMPORT steps are not re-run (their systems come from the base);
//   3. runs analyzeLoops() (core/project/loop_analysis) on the result, margins only: the
//      loop-at-a-time margins of every axis and the closed-loop stability (max Re(eig A)).
//
// Rows: row r = c * nConfigurations + j for case c (parameter draw c; c = 0 .. Cases-1) and
// configuration j (failed engine F_j, 0 = none). An engine-failure sweep has one case (no
// parameters) and one configuration per failed engine; a dispersion has Cases cases and, by
// default, one configuration (no failure).
//
// Engine failure k (1-based): engine k's nominal thrust becomes "Failed Thrust" (default 1 lb,
// as the example's Eng-Out-RLB.Inp does: the engine keeps its place in every vector) and k is
// added to the "Failed Engines" line of every MIXING LOGIC dataset of the vehicle. Rebalance:
//   None  the other engines keep their thrusts.
//   Side  the throttling engines still running are set, per side of the CG (sign of y_g - y_cg),
//         to equal thrusts that give both sides the same total: T_side = T_rem / 2 with T_rem
//         the remaining throttling engines' nominal total (or, with "Keep Total Thrust : Yes",
//         the nominal total of all throttling engines), each engine T = T_side / n_side; an
//         engine at y = y_cg keeps its thrust. A value above T_max is clipped to T_max (noted in
//         the row). This is the example's rule (engines 4-6 0.8e6 lb, 7-8 1.2e6 lb) without the
//         example's rounding: it gives 0.80081e6 and 1.20121e6 lb.
//   Moments  the throttling engines still running (i in R) change by the smallest relative
//         change (min sum_i (dT_i / T0_i)^2) that restores the nominal thrust moments about the
//         CG in pitch and yaw, M = sum_i (r_i - r_cg) x (T_i d_i) (components y and z; r_i the
//         gimbal, d_i the mounted thrust direction), and the axial thrust sum_i T_i d_i,x: kept at
//         the running engines' value (the lost thrust is not made up), or with "Keep Total
//         Thrust : Yes" at the nominal value. Three linear equations in dT_R with the bounds
//         0 <= T_i <= T_max: Dykstra's alternating projections between their solution set
//         (pseudo-inverse, relative rank threshold 1e-10) and the box give the bounded
//         minimum-norm change; when no change within the bounds meets them, the nearest balance
//         the bounds allow (projected gradient on the scaled residual), and the row's note names
//         each quantity not restored with its residual and each engine at a bound. Unlike Side it
//         also acts when a non-throttling engine fails. docs/sweeps.md has the example's cases.
//   "Recompute Ax : Yes" changes the sensed specific force by the change of the thrust force,
//         each engine along its own mounted thrust direction d_i (thrustDirection(),
//         d_i = [cos E cos Az, cos E sin Az, -sin E]; ungimbaled, aero forces unchanged):
//         [Ax Ay Az] = [Ax0 Ay0 Az0] + sum_i (T_i - T0_i) d_i / m  (Ax: the axial force balance).
//   "Set After Failure" lines (same form as Set) are applied last, to rows with a failed engine
//         only: the engineer's own engine-out numbers (e.g. the hand-written thrusts of a file).
//
// Trim per row ("Trim Analysis : <title>" names a TRIM / STATIC PERFORMANCE ANALYSIS dataset of
// the model file): computeTrim() (core/vehicle/trim.hpp) on the row's version of that dataset's
// vehicle, with the dataset's options (forces, dispersions, failed engines) plus the row's failed
// engine. Kept per row: feasible, the largest |value / limit| and its effector, the residual
// moment, the binding limits, the authority ratio per axis and every effector's trim value.
//
// Simulation per row ("Simulation : <title>" names a SIMULATION dataset of the model file with
// one phase; "Failure Time (sec) : t_f", default 0): the dataset's scenario with its phase-0
// system taken from the row's model without the failure (the base model when the sweep has no
// parameters and no Set lines) until t_f, and the same system of the row's model (with the
// failure) from t_f on; a row without a failed engine runs the row's model throughout. Kept:
// per attitude output (phi, theta, psi or the "Attitude Error" lines) the peak |y - command|
// over the run and from t_f on (deg), the peak |dp_i|, |dy_i| (deg) and |thr_k| (dT/T) of the
// recorded deflections and throttles with their names, and the limit episodes (count, summed
// and longest duration).
//
// Parameters (dispersions) and Set lines name a number of a dataset by dataset title and field:
//   Parameter : <dataset title> | <field> | <mode> <distribution>
//   Set       : <dataset title> | <field> | <value>
// <field> = <label> [#occurrence] [[value index]], e.g. "Sensed Body Axes Accelerations [1]",
// "Nominal Thrust #4 [1]" (engine 4), "TF 3 {MRO} -> Output 1 {Pitch Accel Demand}, Gain". The
// label may be abbreviated to a unique case-insensitive prefix; "#n" picks the n-th line of a
// repeated label (required when it repeats); "[k]" the k-th value (required when the line has
// several numbers). Unknown names are errors listing the valid names.
// <mode>: Offset (value = nominal + x), Scale (value = nominal * x) or Value (value = x).
// <distribution>: Uniform a b (a <= b), Normal mean sigma k (sigma >= 0, truncated at
// mean +- k sigma, 0.5 <= k <= 10, by rejection), List v1 v2 ... (one of them, equally likely).
//
// Random numbers: case c draws from its own generator seeded by splitmix64(seed, c), in parameter
// order, so a case is the same whatever thread or shard runs it. Uniform x = a + (b - a) u with
// u = (next >> 11) 2^-53; Normal by Box-Muller (u1 in (0, 1]).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/diagnostics.hpp"
#include "io/inp_file.hpp"
#include "io/qdr_file.hpp"
#include "project/loop_analysis.hpp"
#include "project/sim_processor.hpp"
#include "vehicle/trim.hpp"

namespace maxq {

enum class SweepKind { EngineFailure, Dispersion };
enum class RebalanceRule { None, Side, Moments };
enum class ApplyMode { Offset, Scale, Value };
enum class Distribution { Uniform, Normal, List };

// One number of one dataset of the model file.
struct FieldRef {
  std::string datasetTitle;
  std::string field;      // as written
  std::string canonical;  // "<label> #n [k]"
  int datasetIndex = -1;  // into InpFile::datasets
  int lineIndex = -1;     // into Dataset::lines
  int valueIndex = -1;    // into InpLine::values
  double nominal = 0.0;
  SourceLocation where;  // the sweep line naming it
};

struct UncertainParameter {
  FieldRef ref;
  ApplyMode mode = ApplyMode::Offset;
  Distribution dist = Distribution::Uniform;
  double a = 0.0, b = 0.0, k = 3.0;  // Uniform a b; Normal mean a, sigma b, truncation k
  std::vector<double> list;
  std::string name;  // "<dataset title> | <canonical>" (column name in the reports)
};

struct FixedSetting {
  FieldRef ref;
  double value = 0.0;
};

struct SweepSpec {
  SweepKind kind = SweepKind::EngineFailure;
  std::string title;
  SourceLocation where;
  std::string modelFile;      // path of the model input file (resolved)
  std::string analysisTitle;  // FREQUENCY CONTROL ANALYSIS dataset of the model file
  std::string vehicleTitle;   // "" = the model file's only FLIGHT VEHICLE dataset
  std::vector<std::string> interconnections;  // empty = every interconnection of the batch
  std::vector<int> configurations = {0};      // failed engine per configuration, 0 = none
  double failedThrust = 1.0;                  // lb
  RebalanceRule rebalance = RebalanceRule::None;
  bool keepTotalThrust = false;
  bool recomputeAx = false;
  std::vector<FixedSetting> settings;
  std::vector<FixedSetting> afterFailure;  // "Set After Failure" lines
  std::string
      trimTitle;  // TRIM / STATIC PERFORMANCE ANALYSIS dataset of the model file ("" = no trim)
  std::string simulationTitle;  // SIMULATION dataset of the model file ("" = no simulation)
  double failureTime = 0.0;     // s, the failure in the simulation
  // Attitude outputs and their command inputs of the simulation ("Attitude Error" lines;
  // default phi/phi_cmd, theta/theta_cmd, psi/psi_cmd when the system has them).
  std::vector<std::pair<std::string, std::string>> attitudeErrors;
  double authorityRequirement = 0.0;  // every trim authority ratio >= this (0 = none)
  SourceLocation whereTrim, whereSimulation;
  std::vector<UncertainParameter> parameters;
  int cases = 1;
  std::uint64_t seed = 0;
  double gmRequirementDb = 6.0;    // every |GM| >= this
  double pmRequirementDeg = 30.0;  // every PM >= this
  SourceLocation whereCases, whereEngines, whereAnalysis;

  long rows() const { return static_cast<long>(cases) * static_cast<long>(configurations.size()); }
  // Throws MaxqError quoting the field, its value and the rule.
  void validate() const;
};

// Reads a sweep dataset (either keyword) of `file`; the model file is read into `model` and
// every field reference is resolved against it. All problems are reported at their lines.
bool parseSweepSpec(const Dataset& dataset, const InpFile& file, SweepSpec& spec, InpFile& model,
                    Diagnostics& diag);

// The valid field names of one dataset (for messages and the GUI).
std::vector<std::string> fieldNames(const Dataset& dataset);

struct SweepAxisResult {
  double gmDb = INFINITY;        // smallest |GM| over every phase crossing (inf: none)
  double lowerGmDb = -INFINITY;  // the lower margin closest to 0 dB (-inf: none)
  double upperGmDb = INFINITY;   // the upper margin closest to 0 dB (inf: none)
  double pmDeg = INFINITY;       // smallest PM over every gain crossing (inf: none)
  double pmW = 0.0;              // its frequency, rad/s
  bool loopStable = false;       // the axis loop closed alone (margins' closed-loop check)
};

// Trim of one row (see the header).
struct SweepTrimSummary {
  bool computed = false;
  bool feasible = false;
  double maxFraction = 0.0;         // largest |value / limit| over the effectors
  std::string maxFractionEffector;  // its name (dp_<i>, dy_<i>, thr_<k>)
  std::array<double, 3> residualMoment{0.0, 0.0, 0.0};  // ft-lb after trim, roll pitch yaw
  std::array<double, 3> authorityRatio{INFINITY, INFINITY,
                                       INFINITY};  // roll pitch yaw (inf: no disturbance)
  std::vector<std::string> binding;                // effectors at their limits
  std::vector<double> values;  // per effector (SweepMeta::trimEffectors): deg or dT/T
  double minAuthorityRatio() const;
};

// Simulation of one row (see the header).
struct SweepSimSummary {
  bool computed = false;
  std::vector<double> peakAttitudeErrorDeg;              // per attitude output, whole run
  std::vector<double> peakAttitudeErrorAfterFailureDeg;  // per attitude output, t >= t_f
  double peakPitchGimbalDeg = 0.0, peakYawGimbalDeg = 0.0, peakThrottle = 0.0;
  std::string peakPitchGimbal, peakYawGimbal, peakThrottleName;  // recorded signal names
  int limitEpisodes = 0;
  double limitDuration = 0.0;   // s, summed over the episodes
  double longestEpisode = 0.0;  // s
};

struct SweepRow {
  long index = 0;  // row number
  int caseIndex = 0;
  int failedEngine = 0;            // 0 = none
  std::vector<double> parameters;  // one value per spec parameter
  std::vector<SweepAxisResult> axes;
  bool stable = false;  // closed-loop system stable (every Re(pole) < 0) and no error
  double maxRealPole = 0.0;
  std::string note;  // rebalance notes ("engine 8 clipped at T_max") or the error
  bool error = false;
  SweepTrimSummary trim;  // computed when the sweep has a Trim Analysis line
  SweepSimSummary sim;    // computed when the sweep has a Simulation line
};

// Everything a report needs, without the input file (merge works from files alone).
struct SweepMeta {
  std::string campaign;  // 16 hex digits: hash of the sweep dataset and the model file
  std::uint64_t seed = 0;
  std::string kind;  // "engine failure sweep" / "dispersion"
  std::string title;
  long rows = 0;
  int cases = 0;
  std::vector<int> configurations;
  std::vector<std::string> parameterNames;
  std::vector<std::string> axisNames;
  double gmRequirementDb = 6.0, pmRequirementDeg = 30.0;
  double authorityRequirement = 0.0;       // 0 = none
  bool trim = false;                       // rows carry a trim
  std::vector<std::string> trimEffectors;  // names of SweepTrimSummary::values
  bool simulation = false;                 // rows carry a simulation
  std::vector<std::string> attitudeNames;  // the attitude outputs of SweepSimSummary
  double failureTime = 0.0;
};

struct SweepTable {
  SweepMeta meta;
  std::vector<SweepRow> rows;  // sorted by index, no duplicates
};

// The model built once, shared (read-only) by every row.
struct SweepModel {
  SweepSpec spec;
  InpFile model;
  QdrFile base;
  LoopAnalysisSpec analysis;
  TrimOptions trimOptions;       // of the Trim Analysis dataset
  std::string trimVehicleTitle;  // its vehicle
  SimulationSpec simulation;     // parsed against the base (phase 0 = the nominal system)
  std::string simulationSystem;  // title of its phase-0 system
  struct Step {
    int datasetIndex;
    SourceLocation where;
  };
  std::vector<Step> rebuild;  // re-run per row, in order
  std::string projectDir;
  SweepMeta meta;
};

// The sweep datasets of an input file (ENGINE FAILURE SWEEP and DISPERSION ANALYSIS), in file
// order, and the one titled `title` (titles compared trimmed): nullptr after the error "no ENGINE
// FAILURE SWEEP or DISPERSION ANALYSIS dataset titled 'T' in FILE (it has: ...)" at `where`.
std::vector<const Dataset*> sweepDatasets(const InpFile& file);
const Dataset* requireSweepDataset(const InpFile& file, const std::string& title,
                                   const SourceLocation& where, Diagnostics& diag);

// Builds the base model (runs the model file's batch in memory). Diagnostics at file:line.
bool prepareSweep(const Dataset& dataset, const InpFile& file, SweepModel& model,
                  Diagnostics& diag);

// The parameter values of case c (deterministic in (seed, c)).
std::vector<double> drawCase(const SweepSpec& spec, int caseIndex);

// Per-row extension point, see runSweepRow (called after the margins, trim and simulation).
using SweepRowHook =
    std::function<void(const InpFile& caseModel, const QdrFile& caseSystems, SweepRow& row)>;

struct SweepRunOptions {
  int threads = 1;          // worker threads (>= 1); results do not depend on it
  int shardIndex = 1;       // K of --shard K/N (1-based)
  int shardCount = 1;       // N
  std::vector<long> skip;   // rows already done (resume), sorted
  bool keepCurves = false;  // keep each axis' loop response (Nichols plots); memory ~ rows
  SweepRowHook hook;
  // Called (from the worker threads, serialized) after each row; false cancels.
  std::function<bool(const SweepRow& row, long done, long total)> onRow;
  void validate() const;  // throws MaxqError quoting field, value and rule
};

// The rows of this shard not in `skip`, in index order.
std::vector<long> shardRows(long rows, int shardIndex, int shardCount);

// Per-row extension point: called last with the row's model and built systems.
// One row, evaluated alone (the engine-9 check, the GUI's "open this case"). `curves` gets the
// loop analysis (with loop responses when keepCurves), `caseModelOut` the changed model file.
SweepRow runSweepRow(const SweepModel& model, long rowIndex, bool keepCurves = false,
                     LoopAnalysisResult* curves = nullptr, InpFile* caseModelOut = nullptr,
                     const SweepRowHook* hook = nullptr);

// The input text of one row: the model file with the row's numbers written into its lines (each
// changed line becomes "<its text up to the last ':'> <values>", every other line verbatim) and
// a comment naming the sweep, the row and the campaign before the first dataset. It stands
// alone: its batch builds the row's model. Throws MaxqError when the row does not build.
std::string rowInputText(const SweepModel& model, long rowIndex);

// The processor of ENGINE FAILURE SWEEP and DISPERSION ANALYSIS datasets in a batch: runs every
// row on all cores and logs the table (worst first). Files are written by `maxq-cli sweep`.
bool processSweepDataset(const Dataset& dataset, RunContext& ctx);

// Runs the shard's rows on `threads` workers; returns the rows it ran, sorted by index.
std::vector<SweepRow> runSweep(const SweepModel& model, const SweepRunOptions& options);

// ---- reports ----
struct AxisStatistics {
  std::string axis;
  int configuration = 0;  // failed engine, 0 = none
  long count = 0;
  double gmMin = 0, gmP1 = 0, gmP5 = 0, gmP50 = 0;
  double pmMin = 0, pmP1 = 0, pmP5 = 0, pmP50 = 0;
  double fractionMeeting = 0;  // |GM| >= req and PM >= req and closed loop stable
};
// Percentile p in [0, 100] by linear interpolation between order statistics (Octave's
// prctile method 5 is not used; this is the "type 7" rule: h = (n - 1) p / 100).
double percentile(std::vector<double> values, double p);
// Spearman rank correlation (average ranks for ties); NaN when a side has no spread.
double rankCorrelation(const std::vector<double>& x, const std::vector<double>& y);

std::vector<AxisStatistics> sweepStatistics(const SweepTable& table);
// The worst-case measure of a row: min over axes of min(gm / gmReq, pm / pmReq) and, with an
// authority requirement, of the trim authority ratio / requirement (below 1: a requirement is
// missed); an infeasible trim gives at most 0, errors and unstable closed loops give -inf.
// Sets the axis and the margin ("GM", "PM", "trim" or "authority").
double rowWorstMeasure(const SweepMeta& meta, const SweepRow& row, int* axis = nullptr,
                       std::string* margin = nullptr);
bool rowMeetsRequirements(const SweepMeta& meta, const SweepRow& row);

// The loop analyses behind a sweep's Nichols figures: the nominal model's, and those of the
// `maxRows` worst rows of `table` (rowWorstMeasure, ascending; ties keep the table order)
// recomputed with their loop responses (runSweepRow with keepCurves), in row-index order, each
// named "row N" or "row N, engine K out". Rows that no longer evaluate are left out.
struct SweepCurves {
  LoopAnalysisResult nominal;
  std::vector<LoopAnalysisResult> rows;
  std::vector<std::string> names;  // one per rows entry
};
SweepCurves worstRowCurves(const SweepModel& model, const SweepTable& table, size_t maxRows = 20);

std::string sweepJson(const SweepTable& table);
std::string sweepCsv(const SweepTable& table);
std::string sweepMarkdownTable(const SweepTable& table, size_t maxRows = 20);

// ---- the resumable case file DIR/cases.tsv ----
// Header lines "#maxq-sweep ..." (campaign, seed, rows, names) then one line per finished row,
// each ending with its own checksum: a line cut by a kill is recognized and dropped.
std::string caseFileHeader(const SweepMeta& meta);
std::string caseFileLine(const SweepRow& row);
// Reads a case file: false (and an error at file:line) when it cannot be read or its header is
// malformed; torn or corrupt trailing lines are dropped (counted in *dropped).
bool readCaseFile(const std::string& path, SweepTable& table, Diagnostics& diag,
                  int* dropped = nullptr);
// Merges tables of one campaign (same campaign id, seed and rows); duplicates must agree.
bool mergeTables(const std::vector<SweepTable>& parts, const std::vector<std::string>& names,
                 SweepTable& out, Diagnostics& diag);

// The whole case file of a table (header + one line per row, in index order).
std::string caseFileText(const SweepTable& table);
// DIR/sweep.json and DIR/sweep.csv, each written atomically; DIR is created.
bool writeSweepReports(const SweepTable& table, const std::string& dir, Diagnostics& diag);

// Runs (or resumes) a sweep into DIR: DIR/cases.tsv keeps every finished row (appended and
// flushed one line at a time, so a killed run loses at most the rows in progress); on start,
// rows already in DIR/cases.tsv are skipped (a cut last line is dropped); a DIR holding another
// campaign (campaign id, seed or row count differ) is an error and is left untouched. At the
// end DIR/sweep.json and DIR/sweep.csv are written from every row in DIR (this shard's and any
// earlier ones). `table` gets those rows. Returns false with diagnostics on errors.
// The default output folder of a sweep: <folder of the input file holding the dataset>/
// sweep_<slugify(title)> (maxq-cli sweep and the GUI use it, so either resumes the other's run).
std::string defaultSweepOutputDir(const std::string& inputFile, const std::string& title);
// The finished rows in DIR/cases.tsv (0 when there is none or it cannot be read); *total gets
// the campaign's row count and *campaign its id.
long sweepRowsInDir(const std::string& dir, long* total = nullptr, std::string* campaign = nullptr);
// Removes DIR/cases.tsv, DIR/sweep.json and DIR/sweep.csv (nothing else), to start a run over.
bool clearSweepDir(const std::string& dir, Diagnostics& diag);

struct SweepDirResult {
  long resumed = 0;  // rows found in DIR at the start
  long ran = 0;      // rows computed now
  int dropped = 0;   // cut or corrupt lines dropped from DIR/cases.tsv
  bool cancelled = false;
};
bool runSweepToDir(const SweepModel& model, const std::string& dir, SweepRunOptions options,
                   SweepTable& table, SweepDirResult& result, Diagnostics& diag);

}  // namespace maxq
