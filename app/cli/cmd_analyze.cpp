// maxq-cli analyze PROJECT_DIR --out DIR [--rerun] [--no-plots]
//
// Frequency Control Analysis of a whole project (the Flixan example's run.m): for every input file of the
// folder, runs its batch dataset when the systems file is missing or older than the input file
// (or always with --rerun), then every FREQUENCY CONTROL ANALYSIS dataset of the file, and
// writes, nominal beside engine-out:
//   DIR/report.json   per configuration and axis: all margins, the picks, stability, sigma peaks
//   DIR/report.md     a readable table
//   DIR/*.csv         every curve (loop responses per axis, singular values)
//   DIR/*.png         Nichols per axis (all configurations overlaid), Bode, sigma (when the
//                     plot library is built: MAXQ_BUILD_GUI)
// Input files that import from Matlab files (IMPORT FROM MATLAB FORMAT) run after the others,
// since they usually read what another file's batch exported.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <list>

#include "cli_files_util.hpp"
#include "cli_project_folder.hpp"
#include "commands.hpp"
#include "io/inp_file.hpp"
#include "io/qdr_file.hpp"
#include "project/batch.hpp"
#include "project/trim_processor.hpp"
#include "project/loop_analysis.hpp"

#ifdef MAXQ_HAVE_RENDER
#include "plot/plot_builders.hpp"
#include "render_client.hpp"
#endif

namespace fs = std::filesystem;

namespace maxq::cli {

namespace {
const char* kUsage = "usage: maxq-cli analyze PROJECT_DIR --out DIR [--rerun] [--no-plots]\n";

bool writeText(const std::string& path, const std::string& text, std::ostream& err) {
  Diagnostics d;
  if (!writeFileAtomically(path, text, d, FileDurability::Regenerable)) {
    d.print(err);
    return false;
  }
  return true;
}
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
  // Input files, those without IMPORT datasets first.
  struct InputFile {
    fs::path path;
    InpFile inp;
    bool imports;
  };
  std::vector<InputFile> inputs;
  Diagnostics diag;
  std::vector<fs::path> paths;
  for (const auto& e : fs::directory_iterator(project)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (e.is_regular_file() && ext == ".inp") paths.push_back(e.path());
  }
  std::sort(paths.begin(), paths.end());
  // The path policy (docs/limits.md): --out may not be an input file being run or a systems file
  // in use (nor be named like one).
  {
    std::vector<std::string> inUse;
    for (const auto& p : paths) {
      inUse.push_back(p.string());
      inUse.push_back(defaultQdrPath(p.string()));
    }
    if (refuseOutput("analyze", "out", outDir, inUse, err)) return 2;
  }
  for (const auto& p : paths) {
    InputFile f{p, readInpFile(p.string(), diag), false};
    f.imports = !f.inp.ofKeyword("IMPORT FROM MATLAB FORMAT").empty();
    inputs.push_back(std::move(f));
  }
  if (diag.hasErrors()) {
    diag.print(err);
    return 1;
  }
  std::stable_sort(inputs.begin(), inputs.end(),
                   [](const InputFile& a, const InputFile& b) { return !a.imports && b.imports; });

  std::list<QdrFile> systemsFiles;    // one per input file with analyses (stable addresses)
  std::vector<LoopAnalysisJob> jobs;  // every analysis, run together below
  std::vector<TrimRun> trims;         // the TRIM datasets of every input file, beside the margins
  for (const auto& f : inputs) {
    for (const Dataset* ds : f.inp.ofKeyword(kTrimKeyword)) {
      TrimRun run;
      if (!runTrimDataset(*ds, f.inp, run, diag)) {
        diag.print(err);
        return 1;
      }
      trims.push_back(std::move(run));
    }
    auto specs = f.inp.ofKeyword(kFrequencyAnalysisKeyword);
    if (specs.empty()) continue;
    const std::string qdrPath = defaultQdrPath(f.path.string());
    const bool stale =
        !fs::exists(qdrPath) || fs::last_write_time(qdrPath) < fs::last_write_time(f.path);
    if ((rerun || stale) && !f.inp.ofKeyword(kBatchKeyword).empty()) {
      out << "analyze: running the batch of " << f.path.filename().string() << '\n';
      BatchOptions bo;
      bo.overwrite = true;
      BatchResult br = runBatch(f.path.string(), bo);
      if (!br.ok) {
        br.diagnostics.print(err);
        err << "analyze: the batch of " << f.path.string() << " failed\n";
        return 1;
      }
    }
    systemsFiles.push_back(QdrFile::load(qdrPath, diag));
    if (diag.hasErrors()) {
      diag.print(err);
      return 1;
    }
    for (const Dataset* ds : specs) {
      LoopAnalysisSpec spec;
      if (!parseLoopAnalysisSpec(*ds, spec, diag)) {
        diag.print(err);
        return 1;
      }
      jobs.push_back({&systemsFiles.back(), std::move(spec)});
    }
  }
  std::vector<LoopAnalysisResult> results;
  try {
    results = analyzeLoopsAll(jobs);
  } catch (const MaxqError& e) {
    err << e.what() << '\n';
    return 1;
  }
  if (results.empty()) {
    err << pos[0]
        << ": error: no FREQUENCY CONTROL ANALYSIS dataset in the project's input files\n";
    return 1;
  }

  alignConfigurations(results);  // overlays on one phase branch (CSV files and plots agree)
  std::error_code ec;
  fs::create_directories(outDir, ec);
  if (!writeText((fs::path(outDir) / "report.json").string(), loopAnalysisJson(results), err))
    return 1;
  if (!writeText((fs::path(outDir) / "report.md").string(),
                 loopAnalysisMarkdown(results) +
                     (trims.empty() ? std::string() : "\n" + trimMarkdown(trims)),
                 err))
    return 1;
  size_t files = 2;
  for (const auto& r : results) files += writeLoopAnalysisCsv(r, outDir, diag).size();
  if (diag.hasErrors()) {
    diag.print(err);
    return 1;
  }
#ifdef MAXQ_HAVE_RENDER
  if (!noPlots) {
    std::string error;
    const size_t M = results.front().axes.size();
    for (size_t i = 0; i < M; ++i) {
      std::vector<plot::NamedNichols> loci;
      std::vector<plot::NamedBode> curves;
      for (const auto& r : results) {
        if (i >= r.axes.size()) continue;
        loci.push_back({r.spec.configuration, nichols(r.axes[i].bode)});
        curves.push_back({r.spec.configuration, r.axes[i].bode, &r.axes[i].margins});
      }
      const std::string axis = results.front().axes[i].name;
      const std::string slug = slugify(axis);
      if (!renderPlot(plot::nicholsSpec(axis + " Axis Open-Loop Stability (" + axis +
                                            " loop opened, others closed)",
                                        loci),
                      (fs::path(outDir) / ("nichols_" + slug + ".png")).string(), 1000, 700,
                      &error) ||
          !renderPlot(plot::bodeSpec(axis + " Axis Loop Transfer", curves),
                      (fs::path(outDir) / ("bode_" + slug + ".png")).string(), 1000, 800, &error)) {
        err << "analyze: " << error << '\n';
        return 1;
      }
      files += 2;
    }
    for (const auto& r : results)
      for (const auto& s : r.sigmas) {
        if (!renderPlot(plot::sigmaSpec(s.name + ", " + r.spec.configuration, s.sigma),
                        (fs::path(outDir) / ("sigma_" + slugify(r.spec.configuration) + "_" +
                                             slugify(s.name) + ".png"))
                            .string(),
                        1000, 600, &error)) {
          err << "analyze: " << error << '\n';
          return 1;
        }
        ++files;
      }
  }
#else
  (void)noPlots;
#endif
  out << "analyze: " << results.size() << " configuration(s), " << files << " files written to "
      << outDir << '\n';
  for (const auto& r : results) {
    out << "  " << r.spec.configuration << ": closed loop "
        << (r.closedLoopStable ? "stable" : "UNSTABLE") << '\n';
    for (const auto& a : r.axes) {
      auto lo = a.margins.lowerGm(), up = a.margins.upperGm();
      out << "    " << a.name << ": GM " << (lo ? std::to_string(lo->db) : "-") << " / "
          << (up ? std::to_string(up->db) : "-") << " dB, PM "
          << (a.margins.pm ? std::to_string(a.margins.pm->deg) : "-") << " deg\n";
    }
  }
  return 0;
}

}  // namespace maxq::cli
