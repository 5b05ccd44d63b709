// maxq-cli plot FILE.Qdr --system TITLE --kind nichols|bode|sigma --out PATH
//                [--input I --output O] [--overlay FILE2.Qdr --overlay-system TITLE2]
//                [--wmin W --wmax W --points N] [--width PX --height PX]
// maxq-cli plot --kind time --csv RUN.csv [--legend NAME] [--overlay-csv RUN2.csv [--overlay-legend NAME2]]...
//                [--inp FILE.Inp [--dataset TITLE]] [--preset FIGURE|all]
//                [--panel "TITLE|Y LABEL|COL1,COL2,...[|SCALE]"]...
//                [--title TEXT] --out PATH [--width PX --height PX]
//
// Renders one plot offscreen (no display needed) with the same adapter the workbench draws with.
// The format follows the extension of PATH: .png, .pdf, .svg, or .csv (the plotted data).
//   nichols, bode: channel I -> O (1-based) of the system; with --negate the channel is treated
//                  as an open loop closed by u = +y (L = -G, as Frequency Control Analysis does)
//   sigma:         singular values of the whole system
//   time:          stacked time-history panels of the CSVs written by `simulate` (or `sim`), the
//                  overlaid runs dashed; the figures are the Figure / Plot Panel lines of the
//                  SIMULATION dataset (--inp/--dataset, else the dataset beside the CSV whose
//                  Output File it is), else the default figures (project/sim_figures.hpp)
// --overlay adds the same channel of a second system (e.g. engine-out over nominal).
// Exit 0 ok, 1 input errors, 2 usage errors (also when MaxQ was built without the GUI).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "cli_files_util.hpp"
#include "cli_project_folder.hpp"
#include "analysis_verbs.hpp"
#include "commands.hpp"
#include "common/diagnostics.hpp"
#include "common/text.hpp"
#include "io/inp_file.hpp"
#include "project/dataset_kinds.hpp"
#include "project/project_folder.hpp"
#include "project/sim_figures.hpp"
#include "sim/run_csv.hpp"
#include "sim/simulator.hpp"

#ifdef MAXQ_HAVE_RENDER
#include "analysis/bode.hpp"
#include "plot/plot_builders.hpp"
#include "render_client.hpp"
#endif

namespace maxq::cli {

using namespace analysis_verbs;

namespace {
const char* kPlotUsage =
    "usage: maxq-cli plot FILE.Qdr --system TITLE --kind nichols|bode|sigma --out PATH "
    "[--input I --output O] [--negate] [--overlay FILE2.Qdr --overlay-system TITLE2] "
    "[--wmin W --wmax W --points N] [--width PX --height PX]\n"
    "       maxq-cli plot --kind time --csv RUN.csv [--legend NAME] "
    "[--overlay-csv RUN2.csv [--overlay-legend NAME2]]... [--inp FILE.Inp [--dataset TITLE]] "
    "[--preset FIGURE|all] "
    "[--panel \"TITLE|Y LABEL|COL1,COL2,...[|SCALE]\"]... [--title TEXT] --out PATH "
    "[--width PX --height PX]\n";

// --width/--height: integers in [100, 10000]; returns false (message on err) otherwise.
bool parseSize(const std::string& widthText, const std::string& heightText, int& width, int& height,
               std::ostream& err) {
  if (!parseInt(widthText, width) || !parseInt(heightText, height) || width < 100 || height < 100 ||
      width > 10000 || height > 10000) {
    err << "maxq-cli plot: --width and --height must be integers between 100 and 10000\n";
    return false;
  }
  return true;
}

// ---- --kind time ----

// One stacked panel (core PanelGroup); preset columns that no run has are skipped, --panel ones
// are errors.
struct TimePanel {
  PanelGroup group;
  bool fromPreset = false;
};

#ifdef MAXQ_HAVE_RENDER
struct TimeRun {
  std::string path, legend;
  SimResult result;
};

// The SIMULATION dataset whose figures the plot draws: --inp FILE [--dataset TITLE], else the
// dataset of an input file beside the CSV whose Output File is the CSV. Sets `ds` to nullptr when
// no dataset names the CSV (the default figures are drawn then). False (diagnostics) on errors.
bool figureDataset(const std::string& inpPath, const std::string& title, const std::string& csvPath,
                   InpFile& inp, const Dataset*& ds, Diagnostics& diag) {
  namespace fs = std::filesystem;
  ds = nullptr;
  if (!inpPath.empty()) {
    inp = readInpFile(inpPath, diag);
    if (diag.hasErrors()) return false;
    const auto sims = inp.ofKeyword(kSimulationKeyword);
    if (!title.empty()) {
      ds = inp.find(kSimulationKeyword, title);
    } else {
      ds = simulationDatasetWriting(inp, fs::path(inpPath).parent_path().string(), csvPath);
      if (!ds && sims.size() == 1) ds = sims.front();
    }
    if (ds) return true;
    std::string titles;
    for (const Dataset* d : sims)
      titles += (titles.empty() ? "" : ", ") + quoteForMessage(d->title);
    diag.error(
        {inpPath, 1},
        (title.empty() ? std::string("no SIMULATION dataset writes ") + quoteForMessage(csvPath)
                       : "no SIMULATION dataset " + quoteForMessage(title)) +
            (titles.empty() ? "; the file has none" : "; give --dataset, one of: " + titles));
    return false;
  }
  // The input files beside the CSV (at most 50, in name order), the first dataset writing it.
  std::error_code ec;
  const fs::path dir = fs::absolute(csvPath, ec).parent_path();
  for (const fs::path& f : projectInputFiles(dir, 50)) {
    Diagnostics quiet;  // an unrelated broken input file beside the CSV is not this plot's error
    InpFile candidate = readInpFile(f.string(), quiet);
    if (quiet.hasErrors()) continue;
    if (simulationDatasetWriting(candidate, dir.string(), csvPath)) {
      inp = std::move(candidate);
      ds = simulationDatasetWriting(inp, dir.string(), csvPath);
      return true;
    }
  }
  return true;
}
#endif  // MAXQ_HAVE_RENDER

int plotTimeHistories(const Args& args, std::ostream& out, std::ostream& err) {
  ArgParser ap(args);
  ap.value("kind");
  const std::string csvPath = ap.value("csv");
  const std::string path = ap.value("out");
  const std::string title = ap.value("title");
  const bool presetGiven = ap.has("preset");
  const std::string preset = ap.value("preset", "all");
  const std::string inpPath = ap.value("inp");
  const std::string datasetTitle = ap.value("dataset");
  const auto legends = ap.values("legend");
  const auto overlays = ap.values("overlay-csv");
  const auto overlayLegends = ap.values("overlay-legend");
  const auto panelTexts = ap.values("panel");
  const std::string widthText = ap.value("width", "1000"), heightText = ap.value("height");
  const auto pos = ap.positional();
  auto usage = [&](const std::string& why) {
    err << "maxq-cli plot: " << why << '\n' << kPlotUsage;
    return 2;
  };
  if (!ap.unused().empty())
    return usage("unknown option " + ap.unused().front() + " for --kind time");
  if (!pos.empty())
    return usage("--kind time reads --csv files, not a positional argument ('" + pos[0] + "')");
  if (csvPath.empty() || path.empty())
    return usage("--kind time needs --csv RUN.csv and --out PATH");
  if (!datasetTitle.empty() && inpPath.empty()) return usage("--dataset needs --inp FILE.Inp");
  if (!mayWriteBeside(path, err)) return 1;
  {
    std::vector<std::string> inUse{csvPath, inpPath};
    inUse.insert(inUse.end(), overlays.begin(), overlays.end());
    if (refuseOutput("plot", "out", path, inUse, err)) return 2;
  }
  if (legends.size() > 1) return usage("--legend is given more than once");
  if (!overlayLegends.empty() && overlayLegends.size() != overlays.size())
    return usage("give one --overlay-legend per --overlay-csv (" + std::to_string(overlays.size()) +
                 " overlays, " + std::to_string(overlayLegends.size()) + " legends)");
  if (preset.empty()) return usage("--preset needs a figure name or 'all'");
  std::vector<TimePanel> explicitPanels;
  for (const auto& text : panelTexts) {
    TimePanel p;
    std::string why;
    if (!parsePanelText(text, p.group, why))
      return usage("--panel '" + text + "': " + why +
                   "; expected \"TITLE|Y LABEL|COL1,COL2,...[|SCALE]\"");
    explicitPanels.push_back(std::move(p));
  }
#ifndef MAXQ_HAVE_RENDER
  (void)out;
  (void)title;
  (void)presetGiven;
  (void)widthText;
  (void)heightText;
  err << "maxq-cli plot: this maxq-cli was built without the plot library (MAXQ_BUILD_GUI=OFF)\n";
  return 2;
#else
  namespace fs = std::filesystem;
  std::vector<TimeRun> runs;
  Diagnostics diag;
  std::vector<std::string> files{csvPath};
  files.insert(files.end(), overlays.begin(), overlays.end());
  for (size_t i = 0; i < files.size(); ++i) {
    TimeRun r;
    r.path = files[i];
    r.legend = i == 0 ? (legends.empty() ? fs::path(files[i]).stem().string() : legends[0])
                      : (overlayLegends.empty() ? fs::path(files[i]).stem().string()
                                                : overlayLegends[i - 1]);
    readRunCsv(files[i], r.result, diag);
    runs.push_back(std::move(r));
  }
  if (diag.hasErrors()) {
    diag.print(err);
    return 1;
  }
  // The figures: the SIMULATION dataset's Figure / Plot Panel lines, else the default figures
  // from the runs' columns (no engine numbers); --preset NAME picks one, all of them by default.
  std::vector<TimePanel> panels;
  if (presetGiven || panelTexts.empty()) {
    InpFile inp;
    const Dataset* ds = nullptr;
    std::vector<SimFigure> figures;
    std::vector<Signal> all;  // the columns of every run
    for (const auto& r : runs)
      for (const Signal& s : r.result.columns)
        if (findSignal(all, s.name) < 0) all.push_back(s);
    if (!figureDataset(inpPath, datasetTitle, csvPath, inp, ds, diag) ||
        !simulationFigures(ds, all, diag, figures)) {
      diag.print(err);
      return 1;
    }
    std::vector<const SimFigure*> chosen;
    if (preset == "all") {
      for (const SimFigure& f : figures) chosen.push_back(&f);
    } else {
      std::string why;
      const SimFigure* f = findFigure(figures, preset, &why);
      if (!f)
        return usage("--preset: " + why +
                     (ds ? " (SIMULATION dataset " + quoteForMessage(ds->title) + ")"
                         : std::string(" (default figures)")));
      chosen.push_back(f);
    }
    for (const SimFigure* f : chosen)
      for (const PanelGroup& g : f->panels) panels.push_back({g, true});
  }
  panels.insert(panels.end(), explicitPanels.begin(), explicitPanels.end());
  int width = 0, height = 0;
  // Default height: 200 px per panel and 100 for the title, at least 700.
  const std::string autoHeight = std::to_string(std::max<size_t>(700, 100 + 200 * panels.size()));
  if (!parseSize(widthText, heightText.empty() ? autoHeight : heightText, width, height, err))
    return 2;
  // Columns: a --panel column that no run has is an error; preset columns are skipped, and a
  // preset panel with none of its columns is left out.
  auto inAnyRun = [&](const std::string& c) {
    return std::any_of(runs.begin(), runs.end(),
                       [&](const TimeRun& r) { return findSignal(r.result.columns, c) >= 0; });
  };
  std::vector<PanelGroup> drawn;
  std::vector<std::string> leftOut;  // preset panels without any of their columns
  for (const auto& p : panels) {
    PanelGroup kept = p.group;
    kept.columns.clear();
    for (const auto& c : p.group.columns) {
      if (inAnyRun(c)) {
        kept.columns.push_back(c);
        for (const auto& r : runs)
          if (!p.fromPreset && findSignal(r.result.columns, c) < 0)
            diag.note({r.path, 1}, "column '" + c + "' of panel '" + p.group.title +
                                       "' is not in this file; drawn for the other runs");
        continue;
      }
      if (p.fromPreset) continue;
      std::string have;
      for (const auto& s : runs[0].result.columns) have += (have.empty() ? "" : ", ") + s.name;
      std::string also;
      for (size_t i = 1; i < runs.size(); ++i)
        also += (also.empty() ? " (nor in " : ", ") + runs[i].path;
      if (!also.empty()) also += ")";
      diag.error({runs[0].path, 1}, "no column '" + c + "' for panel '" + p.group.title + "'" +
                                        also + "; the columns are: " + have);
    }
    if (kept.columns.empty()) {
      if (p.fromPreset) leftOut.push_back(p.group.title);
      continue;
    }
    drawn.push_back(std::move(kept));
  }
  if (!diag.hasErrors() && drawn.empty())
    diag.error({runs[0].path, 1},
               "none of the columns of the '" + preset +
                   "' figure panels is in the CSV files; name columns with --panel");
  else
    for (const auto& t : leftOut)
      diag.note({}, "panel '" + t + "' left out: none of its columns is in the CSV files");
  diag.print(err);
  if (diag.hasErrors()) return 1;

  std::vector<plot::NamedRun> named;
  for (const auto& r : runs) named.push_back({r.legend, &r.result});
  std::string figureTitle = title;
  if (figureTitle.empty()) {
    figureTitle = "Time histories: " + runs[0].legend;
    for (size_t i = 1; i < runs.size(); ++i)
      figureTitle += (i == 1 ? " vs " : ", ") + runs[i].legend;
  }
  plot::PlotSpec spec = plot::timeHistorySpec(figureTitle, named, drawn);
  int curves = 0;
  for (const auto& panel : spec.panels) curves += static_cast<int>(panel.curves.size());
  std::string error;
  if (!renderPlot(spec, path, width, height, &error)) {
    err << "maxq-cli plot: " << error << '\n';
    return 1;
  }
  out << "plot: time histories (" << spec.panels.size() << " panel"
      << (spec.panels.size() == 1 ? "" : "s") << ", " << curves << " curve"
      << (curves == 1 ? "" : "s") << ", " << runs.size() << " run" << (runs.size() == 1 ? "" : "s")
      << ") written to " << path << '\n';
  return 0;
#endif
}
}  // namespace

int cmdPlot(const Args& args, std::ostream& out, std::ostream& err) {
  if (ArgParser(args).value("kind") == "time") return plotTimeHistories(args, out, err);
  ArgParser ap(args);
  const std::string title = ap.value("system");
  const std::string kind = ap.value("kind");
  const std::string path = ap.value("out");
  const std::string overlayFile = ap.value("overlay");
  const std::string overlayTitle = ap.value("overlay-system");
  const bool negate = ap.flag("negate");
  const std::string widthText = ap.value("width", "1000"), heightText = ap.value("height", "700");
  std::vector<double> w;
  if (parseGrid(ap, "plot", w, err, nullptr) != 0) return 2;
  // --input/--output are read after the system is known (their range depends on it).
  const std::string inText = ap.value("input", "1"), outText = ap.value("output", "1");
  auto pos = ap.positional();
  if (!ap.unused().empty() || pos.size() != 1 || title.empty() || path.empty() ||
      (kind != "nichols" && kind != "bode" && kind != "sigma") ||
      (overlayFile.empty() != overlayTitle.empty())) {
    if (!ap.unused().empty())
      err << "maxq-cli plot: unknown option " << ap.unused().front() << '\n';
    err << kPlotUsage;
    return 2;
  }
  int width = 0, height = 0;
  if (!parseSize(widthText, heightText, width, height, err)) return 2;
  if (!mayWriteBeside(path, err)) return 1;
  if (refuseOutput("plot", "out", path, {pos[0], overlayFile}, err)) return 2;
#ifndef MAXQ_HAVE_RENDER
  (void)out;
  (void)negate;
  err << "maxq-cli plot: this maxq-cli was built without the plot library (MAXQ_BUILD_GUI=OFF)\n";
  return 2;
#else
  struct Item {
    std::string name;
    StateSpace sys;
  };
  std::vector<Item> items;
  StateSpace s;
  if (!loadSystem("plot", pos[0], title, s, err)) return 1;
  items.push_back({title, s});
  if (!overlayFile.empty()) {
    if (!loadSystem("plot", overlayFile, overlayTitle, s, err)) return 1;
    items.push_back({overlayTitle, s});
  }
  plot::PlotSpec spec;
  if (kind == "sigma") {
    spec = plot::sigmaSpec("Singular values: " + title, sigma(items[0].sys, w), title);
  } else {
    std::vector<plot::NamedNichols> loci;
    std::vector<plot::NamedBode> curves;
    for (auto& it : items) {
      ArgParser channel({"--input", inText, "--output", outText});
      int in = 0, o = 0;
      if (int rc = parseIndex(channel, "plot", "input", it.sys.ninputs(), 1, it.name, in, err))
        return rc;
      if (int rc = parseIndex(channel, "plot", "output", it.sys.noutputs(), 1, it.name, o, err))
        return rc;
      if (negate) {
        it.sys.C = -it.sys.C;
        it.sys.D = -it.sys.D;
      }
      curves.push_back({it.name, bode(it.sys, o, in, w)});
    }
    std::vector<BodeData*> branch;
    for (auto& c : curves) branch.push_back(&c.data);
    alignPhaseBranches(branch);  // the overlay on the first curve's phase branch
    for (const auto& c : curves) loci.push_back({c.name, nichols(c.data)});
    const std::string what =
        title + " (input " + inText + " -> output " + outText + (negate ? ", L = -G" : "") + ")";
    spec = kind == "nichols" ? plot::nicholsSpec("Nichols: " + what, loci)
                             : plot::bodeSpec("Bode: " + what, curves);
  }
  std::string error;
  if (!renderPlot(spec, path, width, height, &error)) {
    err << "maxq-cli plot: " << error << '\n';
    return 1;
  }
  out << "plot: " << kind << " written to " << path << '\n';
  return 0;
#endif
}

}  // namespace maxq::cli
