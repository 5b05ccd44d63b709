#include "plot_builders.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <sstream>

namespace maxq::plot {

PlotSpec nicholsSpec(const std::string& title, const std::vector<NamedNichols>& loci,
                     const NicholsGridOptions& gridIn) {
  // The phase window moves (and widens) by whole turns to hold the part of every locus inside
  // the magnitude window: a continuous phase may live on any branch, e.g. 0..360 deg for a loop
  // that is open-loop unstable (critical point at +180 deg).
  NicholsGridOptions grid = gridIn;
  double pLo = std::numeric_limits<double>::infinity(), pHi = -pLo;
  for (const NamedNichols& l : loci)
    for (size_t k = 0; k < l.data.phaseDeg.size() && k < l.data.magDb.size(); ++k)
      if (l.data.magDb[k] >= grid.dbMin && l.data.magDb[k] <= grid.dbMax &&
          std::isfinite(l.data.phaseDeg[k])) {
        pLo = std::min(pLo, l.data.phaseDeg[k]);
        pHi = std::max(pHi, l.data.phaseDeg[k]);
      }
  if (pLo <= pHi && (pLo < grid.phaseMin || pHi > grid.phaseMax)) {
    const double width = grid.phaseMax - grid.phaseMin;
    const double turns = std::floor((pLo - grid.phaseMin) / 360.0);
    grid.phaseMin += 360.0 * turns;
    grid.phaseMax = grid.phaseMin + width;
    while (grid.phaseMax < pHi) grid.phaseMax += 360.0;
  }
  PlotSpec spec;
  spec.title = title;
  spec.kind = PlotKind::Nichols;
  PlotPanel& p = spec.addPanel();
  p.x.label = "Open-loop phase (deg)";
  p.y.label = "Open-loop magnitude (dB)";
  for (const NicholsGridLine& g : nicholsGrid(grid)) {
    PlotCurve c;
    char label[48];
    std::snprintf(label, sizeof label,
                  g.kind == NicholsGridLine::Kind::ClosedLoopMagnitude ? "%g dB" : "%g deg",
                  g.value);
    c.name = label;
    c.role = CurveRole::Grid;
    c.parametric = true;
    c.x = g.phaseDeg;
    c.y = g.magDb;
    c.color = "#b8b8b8";
    c.width = 0.7;
    c.line = LineStyle::Dotted;
    p.curves.push_back(std::move(c));
  }
  // M-contours labelled in dB (as Matlab's ngrid): at the top of each closed-loop magnitude line.
  for (const PlotCurve& g : p.curves) {
    if (g.name.size() < 3 || g.name.compare(g.name.size() - 3, 3, " dB") != 0 || g.y.empty())
      continue;
    const size_t top = static_cast<size_t>(std::max_element(g.y.begin(), g.y.end()) - g.y.begin());
    if (g.y[top] < grid.dbMax - 1.0) p.labels.push_back({g.x[top], g.y[top], g.name});
  }
  for (const NamedNichols& l : loci) {
    PlotCurve c;
    c.name = l.name;
    c.parametric = true;
    c.x = l.data.phaseDeg;
    c.y = l.data.magDb;
    c.t = l.data.w;
    c.tLabel = "w";
    p.curves.push_back(std::move(c));
  }
  // Frequency marks along each locus: at every decade and at the gain crossovers (0 dB).
  for (const NamedNichols& l : loci) {
    const NicholsData& d = l.data;
    PlotCurve marks;
    marks.name = l.name + " frequency marks";
    marks.role = CurveRole::Grid;
    marks.parametric = true;
    marks.line = LineStyle::None;
    marks.markers = true;
    marks.color = "#404040";
    auto mark = [&](size_t k, const std::string& text) {
      if (k >= d.w.size() || !std::isfinite(d.phaseDeg[k]) || !std::isfinite(d.magDb[k])) return;
      if (d.magDb[k] < grid.dbMin || d.magDb[k] > grid.dbMax) return;
      marks.x.push_back(d.phaseDeg[k]);
      marks.y.push_back(d.magDb[k]);
      p.labels.push_back({d.phaseDeg[k] + 2.0, d.magDb[k] + 0.5, text});
    };
    char text[48];
    for (size_t k = 0; k + 1 < d.w.size(); ++k) {
      const double da = std::log10(d.w[k]), db = std::log10(d.w[k + 1]);
      if (std::floor(db) > std::floor(da) || da == std::floor(da)) {
        const size_t at = da == std::floor(da) ? k : k + 1;
        std::snprintf(text, sizeof text, "%g rad/s",
                      std::pow(10.0, std::round(std::log10(d.w[at]))));
        mark(at, text);
      }
      if (std::isfinite(d.magDb[k]) && std::isfinite(d.magDb[k + 1]) &&
          (d.magDb[k] >= 0.0) != (d.magDb[k + 1] >= 0.0)) {
        std::snprintf(text, sizeof text, "%.3g rad/s", d.w[k]);
        mark(k, text);
      }
    }
    if (!marks.x.empty()) p.curves.push_back(std::move(marks));
  }
  PlotCurve crit;
  crit.name = "critical point (-180 + k 360 deg, 0 dB)";
  crit.role = CurveRole::Reference;
  crit.parametric = true;
  crit.line = LineStyle::None;
  crit.markers = true;
  crit.color = "#d00000";
  for (double ph = -180.0 - 360.0 * 4; ph <= 360.0 * 4; ph += 360.0)
    if (ph >= grid.phaseMin && ph <= grid.phaseMax) {
      crit.x.push_back(ph);
      crit.y.push_back(0.0);
    }
  if (!crit.x.empty()) {
    for (double ph : crit.x) {  // each critical point with its own phase
      char text[48];
      std::snprintf(text, sizeof text, "(%g deg, 0 dB)", ph);
      p.labels.push_back({ph + 3.0, 1.0, text});
    }
    p.curves.push_back(std::move(crit));
  }
  p.x.fixedRange = true;
  p.x.lo = grid.phaseMin;
  p.x.hi = grid.phaseMax;
  p.y.fixedRange = true;
  p.y.lo = grid.dbMin;
  p.y.hi = grid.dbMax;
  return spec;
}

PlotSpec bodeSpec(const std::string& title, const std::vector<NamedBode>& curves) {
  PlotSpec spec;
  spec.title = title;
  spec.kind = PlotKind::Bode;
  spec.panels.resize(2);  // (no references kept across addPanel: it may reallocate)
  spec.panels[0].title = "Magnitude";
  spec.panels[0].x = {"Frequency (rad/s)", true};
  spec.panels[0].y.label = "Magnitude (dB)";
  spec.panels[1].title = "Phase";
  spec.panels[1].x = {"Frequency (rad/s)", true};
  spec.panels[1].y.label = "Phase (deg)";
  for (const NamedBode& b : curves) {
    spec.panels[0].curves.push_back(PlotCurve::of(b.name, b.data.w, b.data.magDb));
    spec.panels[1].curves.push_back(PlotCurve::of(b.name, b.data.w, b.data.phaseDeg));
  }
  // Margin marks (decoration: no legend entry, not in the CSV).
  for (const NamedBode& b : curves) {
    if (!b.margins || b.data.w.empty()) continue;
    auto nearest = [&](double wq) {
      const auto it = std::lower_bound(b.data.w.begin(), b.data.w.end(), wq);
      size_t k = std::min(static_cast<size_t>(it - b.data.w.begin()), b.data.w.size() - 1);
      if (k > 0 && std::abs(std::log(b.data.w[k - 1] / wq)) < std::abs(std::log(b.data.w[k] / wq)))
        --k;
      return k;
    };
    PlotCurve gm, pm;
    for (PlotCurve* c : {&gm, &pm}) {
      c->role = CurveRole::Grid;
      c->line = LineStyle::None;
      c->markers = true;
      c->color = "#d00000";
    }
    gm.name = b.name + " gain margins";
    pm.name = b.name + " phase margins";
    char text[64];
    for (const GainMargin& g : b.margins->gainMargins) {
      if (!(g.w >= b.data.w.front() && g.w <= b.data.w.back()))
        continue;  // w = 0 is off the log axis
      gm.x.push_back(g.w);
      gm.y.push_back(-g.db);
      std::snprintf(text, sizeof text, "GM %.1f dB", g.db);
      spec.panels[0].labels.push_back({g.w, -g.db, text});
    }
    for (const PhaseMargin& m : b.margins->phaseMargins) {
      if (!(m.w >= b.data.w.front() && m.w <= b.data.w.back())) continue;
      const double ph = b.data.phaseDeg[nearest(m.w)];
      if (!std::isfinite(ph)) continue;
      pm.x.push_back(m.w);
      pm.y.push_back(ph);
      std::snprintf(text, sizeof text, "PM %.1f deg", m.deg);
      spec.panels[1].labels.push_back({m.w, ph, text});
    }
    if (!gm.x.empty()) spec.panels[0].curves.push_back(std::move(gm));
    if (!pm.x.empty()) spec.panels[1].curves.push_back(std::move(pm));
  }
  spec.panels[1].legend = false;
  return spec;
}

PlotSpec sigmaSpec(const std::string& title, const SigmaData& sv, const std::string& name) {
  PlotSpec spec;
  spec.title = title;
  spec.kind = PlotKind::Sigma;
  PlotPanel& p = spec.addPanel();
  p.x = {"Frequency (rad/s)", true};
  p.y.label = "Singular values (dB)";
  for (int k = 0; k < sv.sv.rows(); ++k) {
    PlotCurve c;
    c.name = sv.sv.rows() == 1 ? name : name + " " + std::to_string(k + 1);
    c.x = sv.w;
    c.y.resize(sv.w.size());
    for (size_t i = 0; i < sv.w.size(); ++i)
      c.y[i] = 20.0 * std::log10(sv.sv(k, static_cast<int>(i)));
    p.curves.push_back(std::move(c));
  }
  return spec;
}

namespace {

std::string derivedLabel(const PanelGroup& g, const std::vector<NamedRun>& runs) {
  for (const std::string& col : g.columns)
    for (const NamedRun& r : runs) {
      if (!r.result) continue;
      const int j = findSignal(r.result->columns, col);
      if (j < 0) continue;
      std::string unit = r.result->columns[static_cast<size_t>(j)].unit;
      if (g.degrees) {
        for (size_t k = unit.find("rad"); k != std::string::npos; k = unit.find("rad", k + 3))
          unit.replace(k, 3, "deg");
        return "(" + (unit.empty() ? std::string("deg") : unit) + ")";
      }
      if (g.scale == 1.0) return unit.empty() ? std::string() : "(" + unit + ")";
      std::ostringstream os;
      os << std::setprecision(6) << g.scale;
      return (unit.empty() ? std::string("x ") : "(" + unit + ") x ") + os.str();
    }
  return {};
}

}  // namespace

PlotSpec timeHistorySpec(const std::string& title, const std::vector<NamedRun>& runs,
                         const std::vector<PanelGroup>& panels) {
  PlotSpec spec;
  spec.title = title;
  spec.kind = PlotKind::TimeHistory;
  for (const PanelGroup& g : panels) {
    PlotPanel& p = spec.addPanel(g.title);
    p.x.label = "Time (s)";
    p.y.label = g.yLabel.empty() ? derivedLabel(g, runs) : g.yLabel;
    for (const NamedRun& r : runs) {
      if (!r.result) continue;
      for (size_t k = 0; k < g.columns.size(); ++k) {
        const std::string& col = g.columns[k];
        const int j = findSignal(r.result->columns, col);
        if (j < 0) continue;
        PlotCurve c;
        c.name = runs.size() > 1 ? col + " (" + r.name + ")" : col;
        c.color = kPalette[k % 10];
        c.x.assign(r.result->t.data(), r.result->t.data() + r.result->t.size());
        c.y.resize(c.x.size());
        for (size_t i = 0; i < c.x.size(); ++i)
          c.y[i] = g.scale * r.result->y(static_cast<int>(i), j);
        if (&r != &runs.front()) c.line = LineStyle::Dashed;
        p.curves.push_back(std::move(c));
      }
    }
  }
  // Events of the first run on every panel: model switches, limit episodes.
  if (!runs.empty() && runs.front().result) {
    const SimResult& r = *runs.front().result;
    for (const PhaseSwitch& sw : r.switches)
      spec.marks.push_back({sw.time, sw.time, "switch to " + sw.to});
    for (const LimitEvent& e : r.limitEvents)
      spec.marks.push_back(
          {e.start, e.end, e.channel + (e.upper ? " at upper limit" : " at lower limit")});
  }
  spec.linkX = true;
  spec.legendsBeside = true;
  return spec;
}

std::vector<PanelGroup> presentPanels(const std::vector<PanelGroup>& panels,
                                      const std::vector<NamedRun>& runs,
                                      std::vector<std::string>* missing) {
  std::vector<PanelGroup> out;
  for (const PanelGroup& g : panels) {
    PanelGroup kept = g;
    kept.columns.clear();
    for (const std::string& c : g.columns) {
      bool any = false;
      for (const NamedRun& r : runs)
        any = any || (r.result && findSignal(r.result->columns, c) >= 0);
      if (any) kept.columns.push_back(c);
    }
    if (kept.columns.empty()) {
      if (missing) missing->push_back(g.title);
    } else {
      out.push_back(std::move(kept));
    }
  }
  return out;
}

std::vector<FigureFile> loopAnalysisFigures(const std::vector<LoopAnalysisResult>& results) {
  std::vector<FigureFile> figures;
  if (results.empty()) return figures;
  for (size_t i = 0; i < results.front().axes.size(); ++i) {
    std::vector<NamedNichols> loci;
    std::vector<NamedBode> curves;
    for (const auto& r : results) {
      if (i >= r.axes.size()) continue;
      loci.push_back({r.spec.configuration, nichols(r.axes[i].bode)});
      curves.push_back({r.spec.configuration, r.axes[i].bode, &r.axes[i].margins});
    }
    const std::string axis = results.front().axes[i].name;
    const std::string slug = slugify(axis);
    figures.push_back(
        {"nichols_" + slug + ".png",
         nicholsSpec(axis + " Axis Open-Loop Stability (" + axis + " loop opened, others closed)",
                     loci),
         1000, 700});
    figures.push_back(
        {"bode_" + slug + ".png", bodeSpec(axis + " Axis Loop Transfer", curves), 1000, 800});
  }
  for (const auto& r : results)
    for (const auto& s : r.sigmas)
      figures.push_back({"sigma_" + slugify(r.spec.configuration) + "_" + slugify(s.name) + ".png",
                         sigmaSpec(s.name + ", " + r.spec.configuration, s.sigma), 1000, 600});
  return figures;
}

}  // namespace maxq::plot
