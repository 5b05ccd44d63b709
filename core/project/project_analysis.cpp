// Project analysis (see the header): the orchestration of `maxq-cli analyze` as a library call.
#include "project/project_analysis.hpp"

#include <algorithm>
#include <list>

#include "common/option_check.hpp"
#include "common/text.hpp"
#include "io/inp_file.hpp"
#include "io/qdr_file.hpp"
#include "project/batch.hpp"
#include "project/dataset_kinds.hpp"

namespace fs = std::filesystem;

namespace maxq {

void ProjectAnalysisOptions::validate() const {
  MAXQ_CHECK_OPTION(!projectDir.empty(), ProjectAnalysisOptions, projectDir,
                    "must name the project folder");
}

namespace {

struct InputFile {
  fs::path path;
  InpFile inp;
  bool imports = false;
};

// Step 1: every input file, those that import from Matlab files last.
bool readInputFiles(const fs::path& dir, std::vector<InputFile>& inputs, Diagnostics& diag) {
  for (const fs::path& p : projectInputFiles(dir)) {
    InputFile f{p, readInpFile(p.string(), diag)};
    f.imports = !f.inp.ofKeyword(kImportKeyword).empty();
    inputs.push_back(std::move(f));
  }
  if (diag.hasErrors()) return false;
  std::stable_sort(inputs.begin(), inputs.end(),
                   [](const InputFile& a, const InputFile& b) { return !a.imports && b.imports; });
  return true;
}

// Step 3: the systems file of `f`, brought up to date by its batch when needed.
bool runBatchIfStale(const InputFile& f, const ProjectAnalysisOptions& options,
                     ProjectAnalysis& out, Diagnostics& diag) {
  const std::string qdrPath = defaultQdrPath(f.path.string());
  std::error_code ec;
  const bool stale = !fs::exists(qdrPath, ec) ||
                     fs::last_write_time(qdrPath, ec) < fs::last_write_time(f.path, ec);
  if (!(options.rerun || stale) || f.inp.ofKeyword(kBatchKeyword).empty()) return true;
  if (options.log)
    *options.log << "analyze: running the batch of " << f.path.filename().string() << '\n';
  BatchOptions bo;
  bo.overwrite = true;
  bo.allowOutsideProject = options.allowOutsideProject;
  BatchResult br = runBatch(f.path.string(), bo);
  diag.append(br.diagnostics);
  if (!br.ok) {
    diag.error({f.path.string(), 0},
               "the batch of this input file failed; its systems file is needed for the "
               "analysis");
    return false;
  }
  out.batchesRun.push_back(f.path.string());
  return true;
}

}  // namespace

bool analyzeProject(const ProjectAnalysisOptions& options, ProjectAnalysis& out,
                    Diagnostics& diag) {
  try {
    options.validate();
  } catch (const MaxqError& e) {
    diag.add(e.toDiagnostic());
    return false;
  }
  out = {};
  std::error_code ec;
  if (!fs::is_directory(options.projectDir, ec)) {
    diag.error({options.projectDir, 0}, "not a project folder");
    return false;
  }
  std::vector<InputFile> inputs;
  if (!readInputFiles(options.projectDir, inputs, diag)) return false;

  std::list<QdrFile> systemsFiles;    // one per input file with analyses (stable addresses)
  std::vector<LoopAnalysisJob> jobs;  // every analysis, run together below
  for (const InputFile& f : inputs) {
    out.inputFiles.push_back(f.path.string());
    for (const Dataset* ds : f.inp.ofKeyword(kTrimKeyword)) {  // step 2
      TrimRun run;
      if (!runTrimDataset(*ds, f.inp, run, diag)) return false;
      out.trims.push_back(std::move(run));
    }
    const auto specs = f.inp.ofKeyword(kFrequencyAnalysisKeyword);
    if (specs.empty()) continue;
    if (!runBatchIfStale(f, options, out, diag)) return false;
    systemsFiles.push_back(QdrFile::load(defaultQdrPath(f.path.string()), diag));
    if (diag.hasErrors()) return false;
    for (const Dataset* ds : specs) {
      LoopAnalysisSpec spec;
      if (!parseLoopAnalysisSpec(*ds, spec, diag)) return false;
      jobs.push_back({&systemsFiles.back(), std::move(spec)});
    }
  }
  if (jobs.empty()) {
    diag.error({options.projectDir, 0}, std::string("no ") + kFrequencyAnalysisKeyword +
                                            " dataset in the project's input files");
    return false;
  }
  try {  // step 4
    out.results = analyzeLoopsAll(jobs);
  } catch (const MaxqError& e) {
    diag.add(e.toDiagnostic());
    return false;
  }
  alignConfigurations(out.results);
  return true;
}

std::vector<std::string> writeProjectReport(const ProjectAnalysis& analysis,
                                            const std::string& outDir, Diagnostics& diag) {
  std::vector<std::string> written;
  std::error_code ec;
  fs::create_directories(outDir, ec);
  const auto write = [&](const char* name, const std::string& text) {
    const std::string path = (fs::path(outDir) / name).string();
    if (!writeFileAtomically(path, text, diag, FileDurability::Regenerable)) return false;
    written.push_back(path);
    return true;
  };
  if (!write("report.json", loopAnalysisJson(analysis.results))) return written;
  if (!write("report.md",
             loopAnalysisMarkdown(analysis.results) +
                 (analysis.trims.empty() ? std::string() : "\n" + trimMarkdown(analysis.trims))))
    return written;
  for (const auto& r : analysis.results) {
    auto csv = writeLoopAnalysisCsv(r, outDir, diag);
    written.insert(written.end(), csv.begin(), csv.end());
    if (diag.hasErrors()) break;
  }
  return written;
}

std::string projectAnalysisSummary(const ProjectAnalysis& analysis) {
  std::string s;
  const auto value = [](const auto& v, auto field) {
    return v ? std::to_string((*v).*field) : std::string("-");
  };
  for (const auto& r : analysis.results) {
    s += "  " + r.spec.configuration + ": closed loop " +
         (r.closedLoopStable ? "stable" : "UNSTABLE") + '\n';
    for (const auto& a : r.axes) {
      s += "    " + a.name + ": GM " + value(a.margins.lowerGm(), &GainMargin::db) + " / " +
           value(a.margins.upperGm(), &GainMargin::db) + " dB, PM " +
           value(a.margins.pm, &PhaseMargin::deg) + " deg\n";
    }
  }
  return s;
}

}  // namespace maxq
