// libFuzzer harness for one dataset kind (maxqFuzzKeyword: fuzz/CMakeLists.txt compiles this file
// once and gives each executable a one-line TU that defines the keyword; a build by hand may
// define MAXQ_FUZZ_KEYWORD instead). The input is a whole .Inp text: it is split by the .Inp reader and every
// dataset of that keyword goes through its processor, as `maxq-cli batch` runs it (runDataset:
// parse, build, save into an in-memory systems file), in a context whose project folder is the
// harness's scratch folder. Processors that need systems get a copy of the example's systems.
//
// Bounds kept by the harness (the limits of the datasets are the project's, not the harness's):
//   - inputs naming a file with '/' or ".." in it skip processors that open or write the files
//     they name (convert, import, simulation, trim): nothing outside the scratch folder is
//     touched;
//   - FREQUENCY CONTROL ANALYSIS runs its analysis (analyzeLoops, then the report) on at most
//     500 frequency points and for systems of at most 40 states, and SIMULATION runs through its
//     processor only for at most 2000 output rows; a longer run is cut to its first 2000 output
//     intervals and simulated directly (after the parsers accepted the dataset): larger grids
//     and longer runs are legal input whose cost is linear in their size, not a finding.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "fuzz_common.hpp"
#include "project/loop_analysis.hpp"
#include "project/sim_processor.hpp"
#include "sim/simulator.hpp"

#ifdef MAXQ_FUZZ_KEYWORD
extern const char* const maxqFuzzKeyword;
const char* const maxqFuzzKeyword = MAXQ_FUZZ_KEYWORD;
#else
extern const char* const maxqFuzzKeyword;  // the dataset keyword of this executable
#endif

using namespace maxq;

namespace {
const std::string kKeyword = maxqFuzzKeyword;
// SIMULATION: output rows simulated per input (longer runs are cut, see runOne).
constexpr size_t kMaxSimRows = 2000;
// MAXQ_FUZZ_VERBOSE=1: print what each input did (replaying a reproducer or a seed).
const bool kVerbose = std::getenv("MAXQ_FUZZ_VERBOSE") != nullptr;
void say(const std::string& what) {
  if (kVerbose) std::fprintf(stderr, "%s\n", what.c_str());
}

bool needsExampleSystems() {
  return kKeyword == "INTERCONNECTION OF SYSTEMS" || kKeyword == "FREQUENCY CONTROL ANALYSIS" ||
         kKeyword == "SIMULATION" || kKeyword == "CONVERT TO MATLAB FORMAT";
}
bool opensNamedFiles() {
  return kKeyword == "CONVERT TO MATLAB FORMAT" || kKeyword == "IMPORT FROM MATLAB FORMAT" ||
         kKeyword == "SIMULATION" || kKeyword == "TRIM / STATIC PERFORMANCE ANALYSIS";
}

void runOne(const Dataset& ds, const InpFile& inp) {
  QdrFile qdr = needsExampleSystems() ? fuzz::exampleQdr() : QdrFile{};
  Diagnostics diag;
  // Imports read the example's exported m-files and ASCII matrices; the others work in scratch.
  const std::string dir =
      kKeyword == "IMPORT FROM MATLAB FORMAT" ? fuzz::exampleDir() : fuzz::scratchDir();
  RunContext ctx = fuzz::makeContext(inp, qdr, diag, dir);
  if (kKeyword == "FREQUENCY CONTROL ANALYSIS") {
    LoopAnalysisSpec spec;
    Diagnostics pd;
    if (!parseLoopAnalysisSpec(ds, spec, pd)) return say("not analysed:\n" + pd.toString());
    // The processor's analysis on a grid of at most 500 points (the example asks for 25000),
    // for open loops of at most 40 states: under ASan the example's 86-state loop takes more
    // than libFuzzer's 10 s per input on a loaded machine (its analysis is tested elsewhere).
    spec.grid.points = std::min(spec.grid.points, 500);
    const StateSpace* open = qdr.findSystem(spec.openLoopTitle);
    const StateSpace* closed =
        spec.closedLoopTitle.empty() ? nullptr : qdr.findSystem(spec.closedLoopTitle);
    if ((open && open->nstates() > 40) || (closed && closed->nstates() > 40))
      return say("'" + ds.title + "': parsed; not analysed (more than 40 states)");
    try {
      const LoopAnalysisResult r = analyzeLoops(qdr, spec);
      (void)loopAnalysisMarkdown({r});
      say("'" + ds.title + "': analysed on " + std::to_string(spec.grid.points) + " points");
    } catch (const std::exception& e) {
      say("'" + ds.title + "': " + e.what());  // reported at the dataset by runDataset
    }
    return;
  }
  if (kKeyword == kSimulationKeyword) {
    SimulationSpec spec;
    Diagnostics pd;
    if (!parseSimulationDataset(ds, qdr, dir, pd, spec))
      return say("not simulated:\n" + pd.toString());
    const double t0 = spec.scenario.phases.empty() ? 0.0 : spec.scenario.phases.front().startTime;
    const double rows = (spec.scenario.tEnd - t0) / spec.options.outputInterval;
    if (spec.options.outputTimes.size() > kMaxSimRows) return say("not simulated: too many rows");
    if (spec.options.outputTimes.empty() && !(rows <= kMaxSimRows)) {
      // A longer run is cut to its first kMaxSimRows output intervals and simulated here (the
      // processor's own path, with its CSV, runs for the shorter ones): the example's 40 s run
      // with seven limit episodes takes 60 ms in a Release build and 6-25 s under ASan + UBSan
      // on a loaded machine, beyond libFuzzer's 10 s per input.
      if (!(rows < 1e9)) return say("not simulated: too many rows");
      SimScenario cut = spec.scenario;
      cut.tEnd = t0 + kMaxSimRows * spec.options.outputInterval;
      while (cut.phases.size() > 1 && cut.phases.back().startTime >= cut.tEnd)
        cut.phases.pop_back();
      try {
        const SimResult r = simulate(cut, spec.options);
        say("'" + ds.title + "': simulated to " + std::to_string(cut.tEnd) + " s, " +
            std::to_string(r.t.size()) + " rows");
      } catch (const std::exception& e) {
        say("'" + ds.title + "': " + e.what());
      }
      return;
    }
  }
  const bool ok = runDataset(ds, ctx);
  const std::string messages = diag.toString();  // every message must format
  say("'" + ds.title + "': " + (ok ? "ok" : "failed") + "\n" + messages);
  if (kKeyword != "IMPORT FROM MATLAB FORMAT") fuzz::clearScratch();
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (needsExampleSystems() || kKeyword == "IMPORT FROM MATLAB FORMAT") fuzz::exampleQdr();
  fuzz::scratchDir();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = fuzz::asText(data, size);
  Diagnostics diag;
  const InpFile inp = parseInpText(text, "fuzz.Inp", diag);
  if (opensNamedFiles() && fuzz::namesPathOutside(inp)) return 0;
  for (const Dataset& ds : inp.datasets)
    if (ds.keyword == kKeyword) runOne(ds, inp);
  return 0;
}
