#include "project/sim_figures.hpp"

#include <cmath>
#include <filesystem>

#include "common/parse_number.hpp"
#include "common/paths.hpp"
#include "common/text.hpp"
#include "io/inp_file.hpp"
#include "project/dataset_kinds.hpp"

namespace maxq {

namespace {

const double kRadToDeg = 180.0 / std::acos(-1.0);

// The text after the first ':' of the line, trimmed.
std::string valueAfterFirstColon(const InpLine& l) {
  const size_t c = l.text.find(':');
  return c == std::string::npos ? std::string() : trimCopy(l.text.substr(c + 1));
}

std::string columnList(const std::vector<Signal>& columns) {
  std::string s;
  for (const Signal& c : columns) s += (s.empty() ? "" : ", ") + c.name;
  return s;
}

}  // namespace

bool isFigureLineLabel(const std::string& label) {
  const std::string l = lowerCopy(trimCopy(label));
  return l.starts_with("figure") || l.starts_with("plot panel");
}

bool parsePanelText(const std::string& text, PanelGroup& panel, std::string& why) {
  const auto fields = splitTrimmed(text, '|');
  if (fields.size() < 3 || fields.size() > 4) {
    why =
        "expected 3 or 4 '|'-separated fields (TITLE | Y LABEL | COL1, COL2, ... [| SCALE]), found " +
        std::to_string(fields.size());
    return false;
  }
  panel.title = fields[0];
  panel.yLabel = fields[1];
  panel.columns.clear();
  panel.scale = 1.0;
  panel.degrees = false;
  if (panel.title.empty()) {
    why = "the panel title (field 1) is empty";
    return false;
  }
  for (const auto& c : splitTrimmed(fields[2], ',')) {
    if (c.empty()) {
      why = "empty column name in " + quoteForMessage(fields[2]);
      return false;
    }
    panel.columns.push_back(c);
  }
  if (panel.columns.size() > kMaxPanelColumns) {
    why = std::to_string(panel.columns.size()) + " columns; the limit is " +
          std::to_string(kMaxPanelColumns) + " per panel (docs/limits.md)";
    return false;
  }
  if (fields.size() == 4 && !fields[3].empty() && fields[3] != "-") {
    if (lowerCopy(fields[3]) == "deg") {
      panel.scale = kRadToDeg;
      panel.degrees = true;
    } else if (!parseNumber(fields[3], panel.scale) || panel.scale == 0.0 ||
               !std::isfinite(panel.scale)) {
      why = "scale " + quoteForMessage(fields[3]) + " is not a non-zero number, 'deg' or '-'";
      return false;
    }
  }
  return true;
}

bool parseSimulationFigures(const Dataset& ds, Diagnostics& diag, std::vector<SimFigure>& figures) {
  const int errors0 = diag.errorCount();
  figures.clear();
  bool skipping = false;  // panels of a figure that was refused
  for (const InpLine* lp : ds.dataLines()) {
    const InpLine& l = *lp;
    if (!l.hasColon || !isFigureLineLabel(l.label)) continue;
    const SourceLocation at = ds.at(l);
    const std::string value = valueAfterFirstColon(l);
    if (lowerCopy(trimCopy(l.label)).starts_with("figure")) {
      skipping = true;
      if (value.empty()) {
        diag.error(at, "a Figure line needs a name after ':'");
        continue;
      }
      if (value.size() > kMaxFigureNameLength) {
        diag.error(at, "the figure name has " + std::to_string(value.size()) +
                           " characters; the limit is " + std::to_string(kMaxFigureNameLength) +
                           " (docs/limits.md)");
        continue;
      }
      bool repeated = false;
      for (const SimFigure& f : figures)
        if (equalsIgnoreCase(f.name, value)) {
          diag.error(at, "figure " + quoteForMessage(value) + " is already named at line " +
                             std::to_string(f.where.line));
          repeated = true;
        }
      if (repeated) continue;
      if (figures.size() >= kMaxSimFigures) {
        diag.error(at, "more than " + std::to_string(kMaxSimFigures) +
                           " figures in one dataset (docs/limits.md)");
        continue;
      }
      figures.push_back({value, {}, at, {}});
      skipping = false;
      continue;
    }
    // Plot Panel
    if (figures.empty() && !skipping) {
      diag.error(at, "a Plot Panel line before any 'Figure : NAME' line");
      skipping = true;  // one error for the run of panels
      continue;
    }
    if (skipping) continue;
    SimFigure& fig = figures.back();
    PanelGroup p;
    std::string why;
    if (!parsePanelText(value, p, why)) {
      diag.error(at, "Plot Panel: " + why);
      continue;
    }
    if (fig.panels.size() >= kMaxFigurePanels) {
      diag.error(at, "figure " + quoteForMessage(fig.name) + " has more than " +
                         std::to_string(kMaxFigurePanels) + " panels (docs/limits.md)");
      continue;
    }
    fig.panels.push_back(std::move(p));
    fig.panelWhere.push_back(at);
  }
  for (const SimFigure& f : figures)
    if (f.panels.empty() && diag.errorCount() == errors0)
      diag.error(f.where, "figure " + quoteForMessage(f.name) + " has no 'Plot Panel' line");
  return diag.errorCount() == errors0;
}

bool checkFigureColumns(const std::vector<SimFigure>& figures, const std::vector<Signal>& columns,
                        Diagnostics& diag) {
  bool ok = true;
  for (const SimFigure& f : figures)
    for (size_t i = 0; i < f.panels.size(); ++i)
      for (const std::string& c : f.panels[i].columns)
        if (const PanelGroup& p = f.panels[i]; findSignal(columns, c) < 0) {
          diag.error(
              i < f.panelWhere.size() ? f.panelWhere[i] : f.where,
              "column " + quoteForMessage(c) + " of panel " + quoteForMessage(p.title) +
                  " (figure " + quoteForMessage(f.name) +
                  ") is not an output of this simulation; the outputs are: " + columnList(columns));
          ok = false;
        }
  return ok;
}

std::vector<SimFigure> defaultSimulationFigures(const std::vector<Signal>& columns) {
  auto present = [&](std::vector<std::string> names) {
    std::vector<std::string> kept;
    for (auto& n : names)
      if (findSignal(columns, n) >= 0) kept.push_back(std::move(n));
    return kept;
  };
  auto withPrefix = [&](const std::string& prefix) {
    std::vector<std::string> kept;
    for (const Signal& s : columns)
      if (s.name.size() > prefix.size() && s.name.starts_with(prefix) &&
          kept.size() < kMaxPanelColumns)
        kept.push_back(s.name);
    return kept;
  };
  std::vector<SimFigure> out;
  SimFigure vehicle{"Vehicle response", {}, {}, {}};
  SimFigure controls{"Controls", {}, {}, {}};
  auto add = [](SimFigure& f, const std::string& title, std::vector<std::string> cols,
                bool degrees) {
    if (cols.empty()) return;
    f.panels.push_back({title, "", std::move(cols), degrees ? kRadToDeg : 1.0, degrees});
  };
  add(vehicle, "Euler attitudes", present({"phi", "theta", "psi"}), true);
  add(vehicle, "Body rates", present({"p", "q", "r"}), true);
  add(vehicle, "Angle of attack and sideslip", present({"alpha", "beta"}), true);
  add(vehicle, "Accelerometers", present({"Nz", "Ny"}), false);
  std::vector<std::string> gimbals = withPrefix("dp_");
  for (auto& y : withPrefix("dy_"))
    if (gimbals.size() < kMaxPanelColumns) gimbals.push_back(std::move(y));
  add(controls, "Gimbal deflections (pitch dp_*, yaw dy_*)", std::move(gimbals), true);
  add(controls, "Throttles", withPrefix("thr_"), false);
  if (!vehicle.panels.empty()) out.push_back(std::move(vehicle));
  if (!controls.panels.empty()) out.push_back(std::move(controls));
  return out;
}

const SimFigure* findFigure(const std::vector<SimFigure>& figures, const std::string& name,
                            std::string* why) {
  for (const SimFigure& f : figures)
    if (equalsIgnoreCase(f.name, name)) return &f;
  const SimFigure* found = nullptr;
  int n = 0;
  for (const SimFigure& f : figures)
    if (startsWithIgnoreCase(f.name, name)) {
      found = &f;
      ++n;
    }
  if (n == 1 && !name.empty()) return found;
  if (why) {
    std::string names;
    for (const SimFigure& f : figures)
      names += (names.empty() ? "" : ", ") + quoteForMessage(f.name);
    *why =
        (n > 1 ? "several figures start with " : "no figure ") + quoteForMessage(name) +
        (figures.empty() ? std::string("; there are no figures") : "; the figures are: " + names);
  }
  return nullptr;
}

const Dataset* simulationDatasetWriting(const InpFile& inp, const std::string& projectDir,
                                        const std::string& csvPath) {
  namespace fs = std::filesystem;
  for (const Dataset* ds : inp.ofKeyword(kSimulationKeyword))
    for (const InpLine* l : ds->dataLines())
      if (l->hasColon && lowerCopy(trimCopy(l->label)).starts_with("output file")) {
        const std::string name = trimCopy(l->valueText);
        if (name.empty()) continue;
        const fs::path p =
            fs::path(name).is_absolute() ? fs::path(name) : fs::path(projectDir) / name;
        if (sameFile(p.string(), csvPath)) return ds;
      }
  return nullptr;
}

bool simulationFigures(const Dataset* dataset, const std::vector<Signal>& columns,
                       Diagnostics& diag, std::vector<SimFigure>& figures) {
  figures.clear();
  if (dataset && !parseSimulationFigures(*dataset, diag, figures)) return false;
  if (figures.empty()) figures = defaultSimulationFigures(columns);
  return true;
}

}  // namespace maxq
