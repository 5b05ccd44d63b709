// maxq-cli plot FILE.Qdr --system TITLE --kind nichols|bode|sigma --out PATH
//                [--input I --output O] [--overlay FILE2.Qdr --overlay-system TITLE2]
//                [--wmin W --wmax W --points N] [--width PX --height PX]
//
// Renders one plot offscreen (no display needed) with the same adapter the workbench draws with.
// The format follows the extension of PATH: .png, .pdf, .svg, or .csv (the plotted data).
//   nichols, bode: channel I -> O (1-based) of the system; with --negate the channel is treated
//                  as an open loop closed by u = +y (L = -G, as Frequency Control Analysis does)
//   sigma:         singular values of the whole system
// --overlay adds the same channel of a second system (e.g. engine-out over nominal).
// Exit 0 ok, 1 input errors, 2 usage errors (also when MaxQ was built without the GUI).
#include "analysis_verbs.hpp"
#include "commands.hpp"

#ifdef MAXQ_HAVE_RENDER
#include "analysis/bode.hpp"
#include "plot_builders.hpp"
#include "render_plot.hpp"
#endif

namespace maxq::cli {

using namespace analysis_verbs;

namespace {
const char* kPlotUsage =
    "usage: maxq-cli plot FILE.Qdr --system TITLE --kind nichols|bode|sigma --out PATH "
    "[--input I --output O] [--negate] [--overlay FILE2.Qdr --overlay-system TITLE2] "
    "[--wmin W --wmax W --points N] [--width PX --height PX]\n";
}

int cmdPlot(const Args& args, std::ostream& out, std::ostream& err) {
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
      (kind != "nichols" && kind != "bode" && kind != "sigma") || (overlayFile.empty() != overlayTitle.empty())) {
    if (!ap.unused().empty()) err << "maxq-cli plot: unknown option " << ap.unused().front() << '\n';
    err << kPlotUsage;
    return 2;
  }
  int width = 0, height = 0;
  try {
    width = std::stoi(widthText);
    height = std::stoi(heightText);
  } catch (...) {
    width = height = 0;
  }
  if (width < 100 || height < 100 || width > 10000 || height > 10000) {
    err << "maxq-cli plot: --width and --height must be integers between 100 and 10000\n";
    return 2;
  }
#ifndef MAXQ_HAVE_RENDER
  (void)out;
  (void)negate;
  err << "maxq-cli plot: this maxq-cli was built without the plot library (MAXQ_BUILD_GUI=OFF)\n";
  return 2;
#else
  struct Item { std::string name; StateSpace sys; };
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
      if (int rc = parseIndex(channel, "plot", "input", it.sys.ninputs(), 1, it.name, in, err)) return rc;
      if (int rc = parseIndex(channel, "plot", "output", it.sys.noutputs(), 1, it.name, o, err)) return rc;
      if (negate) {
        it.sys.C = -it.sys.C;
        it.sys.D = -it.sys.D;
      }
      BodeData b = bode(it.sys, o, in, w);
      loci.push_back({it.name, nichols(b)});
      curves.push_back({it.name, std::move(b)});
    }
    const std::string what = title + " (input " + inText + " -> output " + outText + (negate ? ", L = -G" : "") + ")";
    spec = kind == "nichols" ? plot::nicholsSpec("Nichols: " + what, loci) : plot::bodeSpec("Bode: " + what, curves);
  }
  std::string error;
  if (!plot::renderPlot(spec, path, width, height, &error)) {
    err << "maxq-cli plot: " << error << '\n';
    return 1;
  }
  out << "plot: " << kind << " written to " << path << '\n';
  return 0;
#endif
}

}  // namespace maxq::cli
