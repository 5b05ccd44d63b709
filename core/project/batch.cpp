#include "project/batch.hpp"

#include <algorithm>
#include <filesystem>

#include "common/paths.hpp"
#include "common/text.hpp"

namespace fs = std::filesystem;

namespace maxq {

namespace {

// The keywords a batch label runs, or empty when the label is unknown.
std::vector<std::string> keywordsForLabel(const std::string& label) {
  std::vector<std::string> out;
  for (const DatasetKind* k : kindsForBatchLabel(label)) out.push_back(k->keyword);
  return out;
}

std::string knownLabels() {
  std::string out;
  for (const auto& k : datasetKinds())
    if (k.batchLabel) out += (out.empty() ? "" : ", ") + std::string(k.batchLabel);
  return out;
}

struct PlannedStep {
  BatchStep info;
  const Dataset* dataset = nullptr;
};

struct Runner {
  RunContext& ctx;
  std::vector<BatchStep>* steps = nullptr;  // where to record steps (may be null)
  SavePolicy policy = SavePolicy::AllOrNothing;
  bool* cancelled = nullptr;

  // Runs one dataset; on failure restores the systems file to what it was before the step (so
  // KeepSucceeded keeps exactly the steps that succeeded).
  bool runStep(PlannedStep& s, double fraction, int depth);
  bool runBatchLines(const Dataset& batch, int depth);
};

bool Runner::runStep(PlannedStep& s, double fraction, int depth) {
  if (ctx.progress && !ctx.progress(fraction, s.info.program + " : " + s.info.title)) {
    if (cancelled) *cancelled = true;
    ctx.diag->error(s.info.where,
                    "run cancelled before '" + s.info.program + " : " + s.info.title + "'");
    return false;
  }
  ctx.logLine(s.info.program + " : " + s.info.title);
  const QdrFile before = *ctx.qdr;
  bool ok;
  if (s.dataset->keyword == kBatchKeyword)
    ok = runBatchLines(*s.dataset, depth + 1);
  else
    ok = runDataset(*s.dataset, ctx);
  s.info.ok = ok;
  if (steps && s.dataset->keyword != kBatchKeyword) steps->push_back(s.info);
  if (!ok) *ctx.qdr = before;
  return ok;
}

bool Runner::runBatchLines(const Dataset& batch, int depth) {
  Diagnostics& diag = *ctx.diag;
  if (depth > 0) {
    diag.error(batch.where,
               "batch dataset '" + batch.title + "' cannot be run from another batch dataset");
    return false;
  }
  DatasetReader rd(batch, diag);
  std::vector<PlannedStep> plan;
  bool ok = true;
  bool overwriteFlag = false;
  if (rd.atEnd()) {
    rd.next("'Program : dataset title' lines (e.g. 'Flight Vehicle : <title>')");
    return false;
  }
  // First check every line, so that a reference to a missing dataset is reported before
  // anything runs.
  while (!rd.atEnd()) {
    const InpLine* l = rd.next("a batch line");
    const SourceLocation at = rd.at(*l);
    if (!l->hasColon) {
      diag.error(at, "missing ':' in batch line '" + trimCopy(l->text) +
                         "': expected 'Program : dataset title' (e.g. 'Flight Vehicle : <title>')");
      ok = false;
      continue;
    }
    if (startsWithIgnoreCase(l->label, "overwrite")) {
      std::string w;
      if (rd.word(*l, 0, {"Yes", "No"}, w, "the overwrite flag"))
        overwriteFlag = w == "Yes";
      else
        ok = false;
      continue;
    }
    const std::vector<std::string> kws = keywordsForLabel(l->label);
    if (kws.empty()) {
      diag.error(
          at, "unknown program '" + l->label + "' in batch line: expected one of " + knownLabels());
      ok = false;
      continue;
    }
    if (l->valueText.empty()) {
      diag.error(at, "expected the title of a dataset after '" + l->label + " :'");
      ok = false;
      continue;
    }
    PlannedStep s;
    s.info.program = l->label;
    s.info.title = l->valueText;
    s.info.where = at;
    for (const Dataset* d : ctx.inp->allByTitle(l->valueText))
      if (std::find(kws.begin(), kws.end(), d->keyword) != kws.end()) {
        s.dataset = d;
        break;
      }
    if (!s.dataset) {
      const Dataset* other = ctx.inp->findByTitle(l->valueText);
      if (other)
        diag.error(at, "batch line refers to '" + l->valueText + "', which is a '" +
                           other->keyword + "' dataset (line " + std::to_string(other->where.line) +
                           "), not a '" + kws[0] + "' dataset for '" + l->label + "'");
      else
        diag.error(at, "batch line refers to a missing dataset: no '" + kws[0] +
                           "' dataset titled '" + l->valueText + "' in " + batch.where.file);
      ok = false;
      continue;
    }
    s.info.keyword = s.dataset->keyword;
    plan.push_back(s);
  }
  if (!ok) return false;
  const bool savedOverwrite = ctx.overwrite;
  if (overwriteFlag) ctx.overwrite = true;
  bool allOk = true;
  for (size_t k = 0; k < plan.size(); ++k) {
    if (!runStep(plan[k], static_cast<double>(k) / static_cast<double>(plan.size()), depth)) {
      const size_t rest = plan.size() - k - 1;
      diag.error(
          plan[k].info.where,
          "batch '" + batch.title + "' stopped at '" + plan[k].info.program + " : " +
              plan[k].info.title + "'" +
              (rest ? "; " + std::to_string(rest) + " later line(s) not run" : std::string()));
      allOk = false;
      break;
    }
  }
  ctx.overwrite = savedOverwrite;
  return allOk;
}

}  // namespace

bool BatchOptions::validate(Diagnostics& diag) const {
  bool ok = true;
  for (size_t k = 0; k < datasets.size(); ++k) {
    if (trimCopy(datasets[k]).empty()) {
      diag.error({}, "BatchOptions.datasets[" + std::to_string(k) + "] = '" + datasets[k] +
                         "': a dataset title must not be empty");
      ok = false;
    }
  }
  if (!qdrPath.empty() && fs::is_directory(qdrPath)) {
    diag.error({}, "BatchOptions.qdrPath = '" + qdrPath + "': must name a file, not a folder");
    ok = false;
  }
  if (!batchTitle.empty() && !datasets.empty()) {
    diag.error({}, "BatchOptions.batchTitle = '" + batchTitle +
                       "': give either a batch title or a list of datasets, not both");
    ok = false;
  }
  return ok;
}

std::string defaultQdrPath(const std::string& inpPath) {
  fs::path p(inpPath);
  const std::string stem = p.stem().string();
  p.replace_extension(".Qdr");
  std::error_code ec;
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (fs::exists(p, ec)) return p.string();
  // One pass over the folder, bounded (a folder of a million files is not searched); of several
  // matches ("x.qdr", "X.QDR") the first in byte order, so the choice does not depend on the
  // directory's order.
  std::string best;
  std::size_t seen = 0;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end && seen < 100000;
       it.increment(ec), ++seen) {
    const fs::path& f = it->path();
    const std::string name = f.filename().string();
    if (equalsIgnoreCase(f.extension().string(), ".qdr") &&
        equalsIgnoreCase(f.stem().string(), stem) && (best.empty() || name < best) &&
        it->is_regular_file(ec))
      best = name;
  }
  return best.empty() ? p.string() : (p.parent_path() / best).string();
}

bool processBatchDataset(const Dataset& dataset, RunContext& ctx) {
  Runner r{ctx};
  return r.runBatchLines(dataset, 0);
}

BatchResult runBatch(const std::string& inpPath, const BatchOptions& options) {
  BatchResult result;
  Diagnostics& diag = result.diagnostics;
  if (!options.validate(diag)) return result;

  InpFile inp = readInpFile(inpPath, diag);
  if (diag.hasErrors()) {
    diag.error({inpPath, 0}, "the input file has errors; nothing was run");
    return result;
  }
  result.qdrPath = options.qdrPath.empty() ? defaultQdrPath(inpPath) : options.qdrPath;
  if (sameFile(result.qdrPath, inpPath)) {
    diag.error({result.qdrPath, 0},
               "the systems file is the input file being run; nothing was run");
    return result;
  }
  QdrFile qdr = QdrFile::load(result.qdrPath, diag);
  if (diag.hasErrors()) {
    diag.error({result.qdrPath, 0},
               "the systems file has errors and is left as it is; nothing was run");
    return result;
  }
  const std::string originalText = qdr.toText();

  RunContext ctx;
  ctx.inp = &inp;
  ctx.qdr = &qdr;
  ctx.qdrPath = result.qdrPath;
  ctx.projectDir = fs::path(inpPath).parent_path().string();
  ctx.inpPath = inpPath;
  ctx.allowOutsideProject = options.allowOutsideProject;
  ctx.overwrite = options.overwrite;
  ctx.diag = &diag;
  ctx.log = options.log;
  ctx.askOverwrite = options.askOverwrite;
  ctx.progress = options.progress;

  Runner runner{ctx, &result.steps, options.savePolicy, &result.cancelled};
  bool ok = true;
  if (!options.datasets.empty()) {
    std::vector<PlannedStep> plan;
    for (const auto& title : options.datasets) {
      auto found = inp.allByTitle(title);
      if (found.empty()) {
        diag.error({inpPath, 0}, "no dataset titled '" + trimCopy(title) + "' in the input file");
        ok = false;
        continue;
      }
      if (found.size() > 1) {
        std::string kws;
        for (const Dataset* d : found)
          kws += (kws.empty() ? "" : ", ") + d->keyword + " (line " +
                 std::to_string(d->where.line) + ")";
        diag.error({inpPath, 0}, "dataset title '" + trimCopy(title) + "' is ambiguous: " + kws);
        ok = false;
        continue;
      }
      PlannedStep s;
      s.dataset = found[0];
      const DatasetKind* p = findDatasetKind(found[0]->keyword);
      s.info.program = p ? p->programName : found[0]->keyword;
      s.info.title = found[0]->title;
      s.info.keyword = found[0]->keyword;
      s.info.where = found[0]->where;
      plan.push_back(s);
    }
    if (ok) {
      for (size_t k = 0; k < plan.size(); ++k) {
        if (!runner.runStep(plan[k], static_cast<double>(k) / static_cast<double>(plan.size()),
                            -1)) {
          ok = false;
          break;
        }
      }
    }
  } else {
    auto batches = inp.ofKeyword(kBatchKeyword);
    const Dataset* batch = nullptr;
    if (!options.batchTitle.empty()) {
      batch = inp.find(kBatchKeyword, options.batchTitle);
      if (!batch)
        diag.error({inpPath, 0},
                   "no BATCH MODE INSTRUCTIONS dataset titled '" + options.batchTitle + "'");
    } else if (batches.empty()) {
      diag.error({inpPath, 0},
                 "the input file has no BATCH MODE INSTRUCTIONS dataset; name the datasets to run",
                 "datasets");
    } else {
      batch = batches.front();
    }
    if (!batch) {
      ok = false;
    } else {
      ctx.logLine("Batch: " + batch->title);
      ok = runner.runBatchLines(*batch, 0);
    }
  }
  if (ok && ctx.progress) ctx.progress(1.0, "done");

  const bool changed = qdr.toText() != originalText;
  if (changed && (ok || options.savePolicy == SavePolicy::KeepSucceeded)) {
    if (qdr.save(result.qdrPath, diag)) {
      result.saved = true;
      ctx.logLine("Saved " + result.qdrPath);
    } else {
      ok = false;
    }
  }
  // A failed run that saved nothing is reported once, by the caller (BatchResult::saved).

  result.ok = ok && !diag.hasErrors();
  return result;
}

}  // namespace maxq
