#include "plot_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace maxq::plot {

int PlotPanel::dataCurveCount() const {
  return static_cast<int>(std::count_if(
      curves.begin(), curves.end(), [](const PlotCurve& c) { return c.role == CurveRole::Data; }));
}

PlotPanel& PlotSpec::addPanel(std::string panelTitle) {
  panels.emplace_back();
  panels.back().title = std::move(panelTitle);
  return panels.back();
}

std::string PlotSpec::inconsistency() const {
  std::ostringstream os;
  for (size_t p = 0; p < panels.size(); ++p) {
    const PlotPanel& panel = panels[p];
    for (const PlotCurve& c : panel.curves) {
      if (c.x.size() != c.y.size()) {
        os << "panel " << p + 1 << " curve '" << c.name << "': x has " << c.x.size()
           << " points, y has " << c.y.size();
        return os.str();
      }
      if (!c.parametric && !std::is_sorted(c.x.begin(), c.x.end())) {
        os << "panel " << p + 1 << " curve '" << c.name
           << "': x is not sorted ascending; mark the curve parametric";
        return os.str();
      }
    }
    if (panel.x.fixedRange && !(panel.x.lo < panel.x.hi)) {
      os << "panel " << p + 1 << " x axis: range [" << panel.x.lo << ", " << panel.x.hi
         << "] must have lo < hi";
      return os.str();
    }
    if (panel.y.fixedRange && !(panel.y.lo < panel.y.hi)) {
      os << "panel " << p + 1 << " y axis: range [" << panel.y.lo << ", " << panel.y.hi
         << "] must have lo < hi";
      return os.str();
    }
    if (panel.x.log && panel.x.fixedRange && panel.x.lo <= 0) {
      os << "panel " << p + 1 << " x axis is logarithmic but its range starts at " << panel.x.lo;
      return os.str();
    }
  }
  return {};
}

static void appendNumber(std::string& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  out += buf;
}

static std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) {
    if (ch == '"') q += '"';
    q += ch;
  }
  return q + "\"";
}

std::string toCsv(const PlotSpec& spec) {
  std::string out;
  for (size_t p = 0; p < spec.panels.size(); ++p) {
    const PlotPanel& panel = spec.panels[p];
    for (const PlotCurve& c : panel.curves) {
      if (c.role == CurveRole::Grid) continue;
      out += "# panel,curve,x,y\n";
      out += csvField(panel.title.empty() ? "panel " + std::to_string(p + 1) : panel.title) + "," +
             csvField(c.name) + "," + csvField(panel.x.label) + "," + csvField(panel.y.label) +
             "\n";
      for (size_t i = 0; i < c.x.size() && i < c.y.size(); ++i) {
        appendNumber(out, c.x[i]);
        out += ',';
        appendNumber(out, c.y[i]);
        out += '\n';
      }
      out += '\n';
    }
  }
  return out;
}

bool dataRange(const PlotPanel& panel, bool xAxis, double& lo, double& hi) {
  bool any = false;
  const bool logAxis = xAxis ? panel.x.log : panel.y.log;
  for (const PlotCurve& c : panel.curves) {
    if (c.role == CurveRole::Grid) continue;
    for (double v : xAxis ? c.x : c.y) {
      if (!std::isfinite(v) || (logAxis && v <= 0)) continue;
      if (!any) {
        lo = hi = v;
        any = true;
      } else {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  return any;
}

}  // namespace maxq::plot
