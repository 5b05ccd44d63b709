#include "sweep_plots.hpp"

#include <algorithm>
#include <cmath>

namespace maxq::plot {

namespace {
std::string configName(int failed) {
  return failed ? "engine " + std::to_string(failed) + " out" : "all engines";
}

PlotCurve reference(const std::string& name, double lo, double hi, double y) {
  PlotCurve c = PlotCurve::of(name, {lo, hi}, {y, y});
  c.role = CurveRole::Reference;
  c.line = LineStyle::Dashed;
  c.color = "#7f7f7f";
  return c;
}

double axisValue(const SweepAxisResult& a, bool gm) { return gm ? a.gmDb : a.pmDeg; }
}  // namespace

PlotSpec sweepMarginsSpec(const SweepTable& t) {
  PlotSpec s;
  const bool failure = t.meta.cases == 1 && t.meta.parameterNames.empty();
  s.title =
      t.meta.title + (failure ? ": margins against the failed engine" : ": margins of every case");
  for (int panel = 0; panel < 2; ++panel) {
    const bool gm = panel == 0;
    PlotPanel& p =
        s.addPanel(gm ? "Smallest |gain margin| per axis" : "Smallest phase margin per axis");
    p.x.label = failure ? "Failed engine" : "Row";
    p.y.label = gm ? "GM (dB)" : "PM (deg)";
    double lo = INFINITY, hi = -INFINITY;
    const std::vector<int> confs = failure ? std::vector<int>{-1} : t.meta.configurations;
    for (size_t a = 0; a < t.meta.axisNames.size(); ++a)
      for (int conf : confs) {
        PlotCurve c;
        c.name =
            t.meta.axisNames[a] + (failure || confs.size() == 1 ? "" : ", " + configName(conf));
        for (const auto& r : t.rows) {
          if (r.error || (conf >= 0 && r.failedEngine != conf) || a >= r.axes.size()) continue;
          const double v = axisValue(r.axes[a], gm);
          if (!std::isfinite(v)) continue;
          const double x = failure ? r.failedEngine : static_cast<double>(r.index);
          c.x.push_back(x);
          c.y.push_back(v);
          lo = std::min(lo, x);
          hi = std::max(hi, x);
        }
        c.markers = true;
        c.line = failure ? LineStyle::Solid : LineStyle::None;
        c.parametric = !std::is_sorted(c.x.begin(), c.x.end());
        p.curves.push_back(c);
      }
    if (std::isfinite(lo))
      p.curves.push_back(reference(gm ? "requirement" : "requirement", lo, hi,
                                   gm ? t.meta.gmRequirementDb : t.meta.pmRequirementDeg));
  }
  return s;
}

PlotSpec sweepHistogramSpec(const SweepTable& t, int bins) {
  PlotSpec s;
  s.title = t.meta.title + ": distribution of the margins";
  bins = std::max(1, bins);
  for (int panel = 0; panel < 2; ++panel) {
    const bool gm = panel == 0;
    PlotPanel& p = s.addPanel(gm ? "Smallest |gain margin|" : "Smallest phase margin");
    p.x.label = gm ? "GM (dB)" : "PM (deg)";
    p.y.label = "Cases";
    for (size_t a = 0; a < t.meta.axisNames.size(); ++a)
      for (int conf : t.meta.configurations) {
        std::vector<double> v;
        for (const auto& r : t.rows)
          if (!r.error && r.failedEngine == conf && a < r.axes.size() &&
              std::isfinite(axisValue(r.axes[a], gm)))
            v.push_back(axisValue(r.axes[a], gm));
        if (v.empty()) continue;
        const auto [mn, mx] = std::minmax_element(v.begin(), v.end());
        double lo = *mn, hi = *mx;
        if (hi <= lo)
          hi = lo + 1e-9 * std::max(1.0, std::abs(lo)), lo -= 1e-9 * std::max(1.0, std::abs(lo));
        const double width = (hi - lo) / bins;
        std::vector<double> count(static_cast<size_t>(bins), 0.0);
        for (double x : v)
          count[std::min(static_cast<size_t>((x - lo) / width), count.size() - 1)] += 1;
        PlotCurve c;
        c.name =
            t.meta.axisNames[a] + (t.meta.configurations.size() > 1 ? ", " + configName(conf) : "");
        c.parametric = true;
        c.x.push_back(lo);
        c.y.push_back(0);
        for (int b = 0; b < bins; ++b) {  // bar outline
          c.x.push_back(lo + b * width);
          c.y.push_back(count[static_cast<size_t>(b)]);
          c.x.push_back(lo + (b + 1) * width);
          c.y.push_back(count[static_cast<size_t>(b)]);
        }
        c.x.push_back(hi);
        c.y.push_back(0);
        p.curves.push_back(c);
      }
  }
  return s;
}

PlotSpec sweepScatterSpec(const SweepTable& t, size_t parameter) {
  PlotSpec s;
  const std::string name =
      parameter < t.meta.parameterNames.size() ? t.meta.parameterNames[parameter] : "?";
  s.title = t.meta.title + ": margins against " + name;
  for (int panel = 0; panel < 2; ++panel) {
    const bool gm = panel == 0;
    PlotPanel& p = s.addPanel(gm ? "Smallest |gain margin|" : "Smallest phase margin");
    p.x.label = name;
    p.y.label = gm ? "GM (dB)" : "PM (deg)";
    for (size_t a = 0; a < t.meta.axisNames.size(); ++a)
      for (int conf : t.meta.configurations) {
        PlotCurve c;
        c.name =
            t.meta.axisNames[a] + (t.meta.configurations.size() > 1 ? ", " + configName(conf) : "");
        c.parametric = true;
        c.markers = true;
        c.line = LineStyle::None;
        for (const auto& r : t.rows) {
          if (r.error || r.failedEngine != conf || a >= r.axes.size() ||
              parameter >= r.parameters.size())
            continue;
          const double v = axisValue(r.axes[a], gm);
          if (!std::isfinite(v)) continue;
          c.x.push_back(r.parameters[parameter]);
          c.y.push_back(v);
        }
        if (!c.x.empty()) p.curves.push_back(c);
      }
  }
  return s;
}

std::vector<FigureFile> sweepFigures(const SweepTable& table, const SweepCurves& curves) {
  std::vector<FigureFile> figures;
  figures.push_back({"margins.png", sweepMarginsSpec(table), 1000, 800});
  if (!table.meta.parameterNames.empty()) {
    figures.push_back({"histograms.png", sweepHistogramSpec(table), 1000, 800});
    for (size_t p = 0; p < table.meta.parameterNames.size(); ++p)
      figures.push_back(
          {"scatter_" + std::to_string(p + 1) + ".png", sweepScatterSpec(table, p), 1000, 800});
  }
  for (size_t a = 0; a < curves.nominal.axes.size(); ++a) {
    std::vector<NamedNichols> loci;
    loci.push_back({"nominal", nichols(curves.nominal.axes[a].bode)});
    for (size_t k = 0; k < curves.rows.size(); ++k)
      if (a < curves.rows[k].axes.size())
        loci.push_back({curves.names[k], nichols(curves.rows[k].axes[a].bode)});
    const std::string axis = curves.nominal.axes[a].name;
    figures.push_back({"nichols_" + slugify(axis) + ".png",
                       nicholsSpec(axis + " Axis, " + table.meta.title + " (" + axis +
                                       " loop opened, others closed)",
                                   loci),
                       1000, 700});
  }
  return figures;
}

}  // namespace maxq::plot
