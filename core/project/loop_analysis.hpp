// Frequency Control Analysis: stability of each control axis with its loop opened at the
// FCS / mixing-logic interface and the other loops closed, and closed-loop singular values.
//
// Input: an "open-loop system" G from the systems file whose first M inputs are the acceleration
// demands entering the mixing logic and whose first M outputs are the FCS demands (M = 3: roll,
// pitch, yaw); further inputs and outputs (commands, gust, sensors) are ignored here. The physical loop closes with u = +y, so the negative-feedback loop transfer is L = -G
// (loopFromOpenLoopSystem). Axis i is analysed on L_i = [feedback(L, E_i)]_ii: loop i opened,
// the others closed by negative unity feedback (loopAtATime). Margins follow the classical
// negative-feedback convention (Matlab allmargin).
//
// The dataset (keyword FREQUENCY CONTROL ANALYSIS):
//
//   FREQUENCY CONTROL ANALYSIS ......
//   Stability Analysis, Nominal Vehicle
//   Configuration Name                        : Nominal (9 engines)
//   Open-Loop System                          : Open-Loop System
//   Loop Closure (Positive: u=+y, Negative)   : Positive
//   Loop Names                                : Roll Pitch Yaw
//   Closed-Loop System                        : Closed-Loop Simulation
//   Singular Values, Gust to Alpha/Beta       : inputs gust outputs alpha beta
//   Singular Values, Attitude Command         : inputs phi_cmd theta_cmd psi_cmd outputs phi theta psi
//   Frequency Range Wmin Wmax (rad/s), Points : 1.0e-4 316.2278 25000
//   ---------------------------------------------------------------
//
// Singular-value lines name signals of the closed-loop system. Everything is computed on the
// same grid; responses are raw (rad/s, complex); dB and degrees only in the report.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "analysis/bode.hpp"
#include "analysis/frequency_grid.hpp"
#include "analysis/loops.hpp"
#include "analysis/margins.hpp"
#include "common/diagnostics.hpp"
#include "io/inp_file.hpp"
#include "io/qdr_file.hpp"
#include "project/run_context.hpp"

namespace maxq {

struct SigmaSpec {
  std::string name;                  // e.g. "Gust to Alpha/Beta"
  std::vector<std::string> inputs;   // closed-loop input names
  std::vector<std::string> outputs;  // closed-loop output names
  SourceLocation where;
};

struct LoopAnalysisSpec {
  std::string title;          // dataset title
  std::string configuration;  // e.g. "Nominal (9 engines)"
  std::string openLoopTitle;
  bool positiveClosure = true;  // true: physical closure u = +y, so L = -G; false: L = G
  std::vector<std::string> loopNames = {"Roll", "Pitch", "Yaw"};
  std::string closedLoopTitle;  // optional
  std::vector<SigmaSpec> sigmas;
  FrequencyGrid grid;  // "Frequency Range": the Flixan example's logspace(-4, 2.5, 25000)
  SourceLocation where, whereOpenLoop, whereClosedLoop, whereGrid;

  // Throws MaxqError quoting the field, its value and the rule.
  void validate() const;
};

// Parses the dataset; every problem is reported at its line. Returns false on errors.
bool parseLoopAnalysisSpec(const Dataset& dataset, LoopAnalysisSpec& spec, Diagnostics& diag);

// A bending mode of an open-loop system (flexible vehicle, docs/model.md#flexible-vehicle): for
// each state pair eta_<k>, etadot_<k>, the eigenvalue of A whose unit eigenvector has the largest
// etadot_<k> component (the pole most concentrated on that mode): w = |lambda|, zeta = -Re/|lambda|.
struct FlexModePole {
  std::string mode;  // "eta_3"
  double w = 0.0, zeta = 0.0;
};
std::vector<FlexModePole> flexModePoles(const StateSpace& openLoop);

// A bending-mode peak of a loop: the local maximum of |L_i(jw)| on the grid nearest to the
// mode's pole frequency within [0.9 w, 1.1 w] (or, without a local maximum there, the grid point
// nearest w: `resonant` false). Gain-stabilized: below -6 dB; otherwise the phase at the peak
// (its distance to the nearest -180 + 360 n) decides.
struct FlexPeak {
  std::string mode;    // "eta_3"
  double modeW = 0.0;  // pole frequency, rad/s
  double modeZeta = 0.0;
  double w = 0.0;  // peak frequency, rad/s
  double magDb = 0.0;
  double phaseDeg = 0.0;      // wrapped to (-360, 0]
  double phaseFrom180 = 0.0;  // phase - (-180 + 360 n), in (-180, 180]
  bool resonant = true;
  bool gainStabilized = false;
};

struct AxisAnalysis {
  std::string name;         // "Roll"
  std::string description;  // which loops are open / closed
  BodeData bode;            // L_i(jw) with dB and continuous phase
  MarginReport margins;
  std::vector<FlexPeak> flexPeaks;  // empty for a rigid vehicle
};

// The flex peaks of one loop response (see FlexPeak).
std::vector<FlexPeak> findFlexPeaks(const std::vector<FlexModePole>& modes, const BodeData& loop);

struct SigmaAnalysis {
  std::string name;
  std::vector<std::string> inputs, outputs;
  SigmaData sigma;
};

struct LoopAnalysisResult {
  LoopAnalysisSpec spec;
  std::vector<double> w;
  std::vector<AxisAnalysis> axes;
  std::vector<SigmaAnalysis> sigmas;
  bool closedLoopStable = false;       // all eigenvalues of the closed-loop system's A in Re < 0
  double closedLoopMaxRealPole = 0.0;  // max Re(eig(A_closed)), 1/s
  int openLoopStates = 0, closedLoopStates = 0;
};

// Runs the analysis on systems of `qdr`. Unknown titles or signal names are errors at the
// dataset line (spec.where*), thrown as MaxqError.
LoopAnalysisResult analyzeLoops(const QdrFile& qdr, const LoopAnalysisSpec& spec);

// The same with options: `freq` for the margin grid pass (e.g. threads = 1 when the caller runs
// many analyses in parallel), `bode = false` skips the stored loop responses (AxisAnalysis::bode
// stays empty; margins are unchanged: they evaluate L(jw) themselves), `sigmas = false` skips
// the singular values. Sweeps use this (core/project/sweep).
// `progress` (optional) is called before each loop with the fraction done in [0, 1) and a label
// ("Pitch loop of Nominal (9 engines)"); returning false cancels: analyzeLoops throws a MaxqError
// naming the loop it stopped before. With `progress` set the loops run one after the other on
// the per-piece path below.
// `shareReductions = false` runs the per-piece path instead of the shared one (every loop's Bode
// data and margins with their own reduction, every closure's eigenvalues, one reduction per
// singular-value set, one after the other): the same numbers to rounding (tests/example/
// test_flex_example), kept for the before/after measurement of bench/bench_flex.
struct LoopAnalysisOptions {
  FreqOptions freq;
  bool bode = true;
  bool sigmas = true;
  std::function<bool(double fraction, const std::string& what)> progress;
  bool shareReductions = true;
};
LoopAnalysisResult analyzeLoops(const QdrFile& qdr, const LoopAnalysisSpec& spec,
                                const LoopAnalysisOptions& options);

// Several analyses at once (e.g. the nominal and the engine-out configuration of `analyze`):
// the same results as analyzeLoops on each, in the order given, whatever the thread count. The
// analyses run side by side, each on max(1, threads / jobs) threads (threads = options.freq.threads,
// 0 = hardware concurrency), so one analysis's serial tail does not leave a core idle. With
// options.progress set they run one after the other (progress as for analyzeLoops, the fraction
// over all jobs). The first error, in job order, is rethrown.
struct LoopAnalysisJob {
  const QdrFile* qdr = nullptr;
  LoopAnalysisSpec spec;
};
std::vector<LoopAnalysisResult> analyzeLoopsAll(const std::vector<LoopAnalysisJob>& jobs,
                                                const LoopAnalysisOptions& options = {});

// One configuration of an analysis with overlays (nominal, engine out, ...): its spec and the
// systems file holding its systems ("" = the caller's current systems file).
struct LoopAnalysisCase {
  LoopAnalysisSpec spec;
  std::string qdrPath;
};
// Runs every case (analyzeLoops on its own systems file, each file loaded once) and puts the
// overlays on the first case's phase branch (alignConfigurations): the data of the GUI's
// Frequency Control Analysis pane, the same numbers as `maxq-cli analyze` for the same datasets.
// options.progress sees the fraction over all cases and loops. Throws MaxqError (an unreadable
// systems file, an unknown title, a cancelled run).
std::vector<LoopAnalysisResult> analyzeConfigurations(const std::vector<LoopAnalysisCase>& cases,
                                                      const QdrFile& current,
                                                      const LoopAnalysisOptions& options = {});

// A spec for an open-loop system chosen by title rather than by a dataset: the dataset defaults
// (Roll Pitch Yaw, positive closure, the Flixan example's grid) with `configuration` as its name.
LoopAnalysisSpec openLoopSpec(const std::string& openLoopTitle, const std::string& configuration);

// Whether `g` looks like an open-loop system of `loops` loops broken at one interface: it has at
// least `loops` inputs and outputs, and input k pairs with output k for k < loops (the signal cut
// open enters as input k and leaves as output k, so both carry the same units when both name
// units). Returns "" when it does, else a sentence naming the first pair that does not (e.g. a
// flight-control system: sensor inputs in rad, acceleration outputs in rad/s^2).
std::string openLoopPairingProblem(const StateSpace& g, int loops);
// Puts every configuration's loop of each axis on the phase branch of the first configuration's
// (alignPhaseBranches), so the reports, CSV files and plots of overlays agree. Call before
// writing them.
void alignConfigurations(std::vector<LoopAnalysisResult>& results);

// Reports over several configurations (e.g. nominal and engine-out), side by side.
std::string loopAnalysisJson(const std::vector<LoopAnalysisResult>& results);
std::string loopAnalysisMarkdown(const std::vector<LoopAnalysisResult>& results);
// CSV files of every curve into `dir` (created): <slug>_<axis>_loop.csv (w, re, im, mag_db,
// phase_deg) and <slug>_sigma_<k>.csv (w, sv1..). Returns the paths written.
std::vector<std::string> writeLoopAnalysisCsv(const LoopAnalysisResult& result,
                                              const std::string& dir, Diagnostics& diag);
// "Nominal (9 engines)" -> "nominal_9_engines"
std::string slugify(const std::string& text);

// The run-log summary of one configuration: "Frequency Control Analysis: <configuration>", then
// per axis its lower and upper GM, PM and stability (and flex peaks), then the closed loop.
std::vector<std::string> loopAnalysisLogLines(const LoopAnalysisResult& result);

// The processor of FREQUENCY CONTROL ANALYSIS datasets: analyses and logs a margin table.
bool processFrequencyAnalysisDataset(const Dataset& dataset, RunContext& ctx);

}  // namespace maxq
