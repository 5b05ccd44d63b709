// maxq-cli analyze PROJECT_DIR --out DIR [--rerun] [--no-plots]
//
// Frequency Control Analysis of a whole project (the Flixan example's run.m). The work is one
// core call, analyzeProject (core/project/project_analysis.hpp: every input file of the folder,
// its batch run when the systems file is missing or older than the input file, or always with
// --rerun, then every FREQUENCY CONTROL ANALYSIS dataset, overlays aligned). This verb checks the
// folders against the path policy, calls it, and writes, nominal beside engine-out:
//   DIR/report.json   per configuration and axis: all margins, the picks, stability, sigma peaks
//   DIR/report.md     a readable table (and the TRIM datasets' table)
//   DIR/*.csv         every curve (loop responses per axis, singular values)
//   DIR/*.png         Nichols per axis (all configurations overlaid), Bode, sigma
//                     (plot::loopAnalysisFigures; when the plot library is built: MAXQ_BUILD_GUI)
#include <filesystem>

#include "cli_files_util.hpp"
#include "cli_project_folder.hpp"
#include "commands.hpp"
#include "project/batch.hpp"
#include "project/project_analysis.hpp"

#ifdef MAXQ_HAVE_RENDER
#include "plot/plot_builders.hpp"
#include "render_client.hpp"
#endif

namespace fs = std::filesystem;

namespace maxq::cli {

namespace {
const char* kUsage = "usage: maxq-cli analyze PROJECT_DIR --out DIR [--rerun] [--no-plots]\n";
}  // namespace

int cmdAnalyze(const Args& args, std::ostream& out, std::ostream& err) {
  ArgParser ap(args);
  const std::string outDir = ap.value("out");
  const bool rerun = ap.flag("rerun");
  const bool noPlots = ap.flag("no-plots");
  auto pos = ap.positional();
  if (!ap.unused().empty() || pos.size() != 1 || outDir.empty()) {
    if (!ap.unused().empty())
      err << "maxq-cli analyze: unknown option " << ap.unused().front() << '\n';
    err << kUsage;
    return 2;
  }
  const fs::path project(pos[0]);
  if (!fs::is_directory(project)) {
    err << pos[0] << ": error: not a project folder\n";
    return 1;
  }
  // The batch runs write into the project folder, the report into --out.
  if (!mayWriteFolder(project, err) || !mayWriteFolder(fs::path(outDir).parent_path(), err) ||
      (fs::is_directory(outDir) && !mayWriteFolder(outDir, err)))
    return 1;
  // The path policy (docs/limits.md): --out may not be an input file being run or a systems file
  // in use (nor be named like one).
  std::vector<std::string> inUse;
  for (const auto& p : projectInputFiles(project)) {
    inUse.push_back(p.string());
    inUse.push_back(defaultQdrPath(p.string()));
  }
  if (refuseOutput("analyze", "out", outDir, inUse, err)) return 2;

  ProjectAnalysisOptions options;
  options.projectDir = project.string();
  options.rerun = rerun;
  options.log = &out;
  ProjectAnalysis analysis;
  Diagnostics diag;
  if (!analyzeProject(options, analysis, diag)) {
    diag.print(err);
    return 1;
  }
  size_t files = writeProjectReport(analysis, outDir, diag).size();
  if (diag.hasErrors()) {
    diag.print(err);
    return 1;
  }
#ifdef MAXQ_HAVE_RENDER
  if (!noPlots) {
    std::string error;
    for (const plot::FigureFile& f : plot::loopAnalysisFigures(analysis.results)) {
      if (!renderPlot(f.spec, (fs::path(outDir) / f.fileName).string(), f.width, f.height,
                      &error)) {
        err << "analyze: " << error << '\n';
        return 1;
      }
      ++files;
    }
  }
#else
  (void)noPlots;
#endif
  out << "analyze: " << analysis.results.size() << " configuration(s), " << files
      << " files written to " << outDir << '\n'
      << projectAnalysisSummary(analysis);
  return 0;
}

}  // namespace maxq::cli
