// maxq-cli sweep FILE.Inp --dataset TITLE [--out DIR] [--shard K/N] [--threads N]
// maxq-cli merge DIR1 DIR2 ... --out DIR
//
// sweep runs an ENGINE FAILURE SWEEP or DISPERSION ANALYSIS dataset (core/project/sweep.hpp):
// every row of this shard not already in DIR/cases.tsv, on N threads, then writes DIR/sweep.json
// and DIR/sweep.csv from every row in DIR. A killed run is resumed by running the same command
// again. merge combines the case files of shard folders of one campaign into one report.
// Exit status: 0 ok (also for an incomplete shard), 1 input errors, 2 usage errors.
#include <algorithm>
#include <climits>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cli_files_util.hpp"
#include "common/parse_number.hpp"
#include "commands.hpp"
#include "io/inp_file.hpp"
#include "project/loop_analysis.hpp"
#include "project/sweep.hpp"

#ifdef MAXQ_HAVE_RENDER
#include "render_client.hpp"
#include "plot/sweep_plots.hpp"
#endif

namespace fs = std::filesystem;

namespace maxq::cli {

namespace {
const char* kSweepUsage =
    "usage: maxq-cli sweep FILE.Inp --dataset TITLE [--out DIR] [--shard K/N] [--threads N] [--no-plots]\n"
    "       maxq-cli sweep FILE.Inp --dataset TITLE --export-row R [--out DIR]   (writes DIR/row_R.Inp)\n";
const char* kMergeUsage = "usage: maxq-cli merge DIR1 DIR2 ... --out DIR\n";

}  // namespace

int cmdSweep(const Args& args, std::ostream& out, std::ostream& err) {
  ArgParser ap(args);
  const std::string title = ap.value("dataset");
  std::string outDir = ap.value("out");
  const std::string shard = ap.value("shard", "1/1");
  const std::string threadsText = ap.value("threads");
  const bool noPlots = ap.flag("no-plots");
  const std::string exportRow = ap.value("export-row");
  auto pos = ap.positional();
  if (!ap.unused().empty() || pos.size() != 1 || title.empty()) {
    if (!ap.unused().empty())
      err << "maxq-cli sweep: unknown option " << ap.unused().front() << '\n';
    if (title.empty()) err << "maxq-cli sweep: --dataset TITLE is required\n";
    err << kSweepUsage;
    return 2;
  }
  if (refuseOutput("sweep", "out", outDir, {pos[0]}, err))
    return 2;  // the path policy (docs/limits.md)
  SweepRunOptions opt;
  {
    auto slash = shard.find('/');
    int k = 0, n = 0;
    if (slash == std::string::npos || !parseInteger(shard.substr(0, slash), 1, 1000000, k) ||
        !parseInteger(shard.substr(slash + 1), 1, 1000000, n) || k > n) {
      err << "maxq-cli sweep: --shard '" << shard
          << "': expected K/N with 1 <= K <= N (e.g. --shard 2/4)\n"
          << kSweepUsage;
      return 2;
    }
    opt.shardIndex = k;
    opt.shardCount = n;
  }
  opt.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (!threadsText.empty()) {
    int t = 0;
    if (!parseInteger(threadsText, 1, 256, t)) {
      err << "maxq-cli sweep: --threads '" << threadsText
          << "': expected an integer between 1 and 256\n"
          << kSweepUsage;
      return 2;
    }
    opt.threads = t;
  }
  Diagnostics diag;
  InpFile inp = readInpFile(pos[0], diag);
  if (diag.hasErrors()) {
    diag.print(err);
    return 1;
  }
  const Dataset* ds = requireSweepDataset(inp, title, {pos[0], 0}, diag);
  if (!ds) {
    diag.print(err);
    return 1;
  }
  if (outDir.empty()) outDir = defaultSweepOutputDir(pos[0], ds->title);
  SweepModel model;
  out << "sweep: building the model of '" << ds->title << "'\n";
  if (!prepareSweep(*ds, inp, model, diag)) {
    diag.print(err);
    return 1;
  }
  if (!exportRow.empty()) {
    int r = -1;
    if (!parseInteger(exportRow, 0,
                      static_cast<int>(std::min<long>(model.spec.rows() - 1, INT_MAX)), r)) {
      err << "maxq-cli sweep: --export-row '" << exportRow
          << "': expected a row number between 0 and " << model.spec.rows() - 1 << '\n';
      return 2;
    }
    std::error_code ec;
    fs::create_directories(outDir, ec);
    const std::string path = (fs::path(outDir) / ("row_" + std::to_string(r) + ".Inp")).string();
    if (sameFile(path, pos[0])) {  // the path policy: never over the input file being run
      err << "maxq-cli sweep: --export-row " << r << " would write " << quoteForMessage(path, 200)
          << ", the input file being run; choose another --out folder\n";
      return 2;
    }
    try {
      if (!writeFileAtomically(path, rowInputText(model, r), diag)) {
        diag.print(err);
        return 1;
      }
    } catch (const MaxqError& e) {
      err << e.what() << '\n';
      return 1;
    }
    out << "sweep: row " << r << " written to " << path << '\n';
    return 0;
  }
  const long total =
      static_cast<long>(shardRows(model.spec.rows(), opt.shardIndex, opt.shardCount).size());
  out << "sweep: " << model.meta.kind << ", campaign " << model.meta.campaign << ", "
      << model.spec.rows() << " rows (" << total << " in shard " << opt.shardIndex << "/"
      << opt.shardCount << "), " << opt.threads << " thread(s)\n";
  long lastPct = -1;
  opt.onRow = [&](const SweepRow&, long done, long todo) {
    const long pct = todo ? 100 * done / todo : 100;
    if (pct / 10 != lastPct / 10 || done == todo) {
      out << "sweep: " << done << "/" << todo << " rows (" << pct << "%)\n" << std::flush;
      lastPct = pct;
    }
    return true;
  };
  SweepTable table;
  SweepDirResult res;
  if (!runSweepToDir(model, outDir, opt, table, res, diag)) {
    diag.print(err);
    return 1;
  }
  diag.print(err);
  if (res.resumed)
    out << "sweep: resumed, " << res.resumed << " row(s) already in " << outDir << "\n";
  if (res.dropped) out << "sweep: dropped " << res.dropped << " cut line(s) of the case file\n";
  out << "sweep: " << res.ran << " row(s) computed; " << table.rows.size() << " of "
      << table.meta.rows << " rows in " << outDir << " (sweep.json, sweep.csv, cases.tsv)\n";
#ifdef MAXQ_HAVE_RENDER
  if (!noPlots && !table.rows.empty()) {
    std::string error;
    int files = 0;
    for (const plot::FigureFile& f : plot::sweepFigures(table, worstRowCurves(model, table))) {
      if (!renderPlot(f.spec, (fs::path(outDir) / f.fileName).string(), f.width, f.height,
                      &error)) {
        err << "sweep: " << error << '\n';
        return 1;
      }
      ++files;
    }
    out << "sweep: " << files << " plot(s) written\n";
  }
#else
  (void)noPlots;
#endif
  out << '\n' << sweepMarkdownTable(table, 20);
  return 0;
}

int cmdMerge(const Args& args, std::ostream& out, std::ostream& err) {
  ArgParser ap(args);
  const std::string outDir = ap.value("out");
  auto pos = ap.positional();
  if (!ap.unused().empty() || pos.empty() || outDir.empty()) {
    if (!ap.unused().empty())
      err << "maxq-cli merge: unknown option " << ap.unused().front() << '\n';
    err << kMergeUsage;
    return 2;
  }
  {  // the path policy (docs/limits.md): the merged cases.tsv never replaces one it reads
    std::vector<std::string> inUse;
    for (const auto& d : pos) inUse.push_back((fs::path(d) / "cases.tsv").string());
    if (refuseOutput("merge", "out", (fs::path(outDir) / "cases.tsv").string(), inUse, err))
      return 2;
  }
  Diagnostics diag;
  std::vector<SweepTable> parts;
  std::vector<std::string> names;
  for (const auto& d : pos) {
    const std::string p = (fs::path(d) / "cases.tsv").string();
    if (!fs::exists(p)) {
      err << d << ": error: not a sweep output folder (no cases.tsv)\n";
      return 1;
    }
    SweepTable t;
    int dropped = 0;
    if (!readCaseFile(p, t, diag, &dropped)) {
      diag.print(err);
      return 1;
    }
    if (dropped) err << p << ": warning: " << dropped << " cut line(s) dropped\n";
    parts.push_back(std::move(t));
    names.push_back(d);
  }
  SweepTable merged;
  if (!mergeTables(parts, names, merged, diag)) {
    diag.print(err);
    return 1;
  }
  std::error_code ec;
  fs::create_directories(outDir, ec);
  if (!writeFileAtomically((fs::path(outDir) / "cases.tsv").string(), caseFileText(merged), diag) ||
      !writeSweepReports(merged, outDir, diag)) {
    diag.print(err);
    return 1;
  }
  out << "merge: " << merged.rows.size() << " of " << merged.meta.rows << " rows of campaign "
      << merged.meta.campaign << " from " << pos.size() << " folder(s) into " << outDir
      << (static_cast<long>(merged.rows.size()) == merged.meta.rows ? " (complete)"
                                                                    : " (INCOMPLETE: rows missing)")
      << '\n';
  return 0;
}

}  // namespace maxq::cli
