#include "project/flex_selection.hpp"

#include "common/text.hpp"
#include "project/vehicle_processors.hpp"

namespace maxq {

namespace {

void markSelected(FlexRanking& r) {
  for (auto& k : r.ranks) {
    k.selected = false;
    for (const auto& m : r.vehicle.flex.modes)
      if (m.number == k.number) k.selected = true;
  }
}
}  // namespace

bool rankModes(const InpFile& inp, const std::string& title, const std::string& selection,
               FlexRanking& out, Diagnostics& diag) {
  out = FlexRanking{};
  const Dataset* ds = inp.find(kFlightVehicleKeyword, title);
  std::string sel = selection;
  SourceLocation selWhere{inp.path, 0};
  if (!ds) {
    const Dataset* fs = inp.find(kFlexModeSelectionKeyword, title);
    if (!fs) {
      diag.error({inp.path, 0},
                 "no FLIGHT VEHICLE INPUT DATA or FLEX MODE SELECTION dataset titled " +
                     quotedName(title));
      return false;
    }
    DatasetReader rd(*fs, diag);
    std::string vehicle;
    SourceLocation at = fs->titleWhere;
    if (const InpLine* l = rd.next("the vehicle title")) {
      at = rd.at(*l);
      if (!rd.text(*l, vehicle, "the vehicle title")) return false;
    } else {
      return false;
    }
    if (const InpLine* l = rd.peek()) {
      rd.next("the selection");
      selWhere = rd.at(*l);
      std::string t;
      if (!rd.text(*l, t, "the mode selection")) return false;
      if (sel.empty()) sel = t;
    }
    if (const InpLine* l = rd.peek()) {
      diag.error(rd.at(*l), "unexpected line in a FLEX MODE SELECTION dataset: " +
                                quotedName(trimCopy(l->text)));
      return false;
    }
    ds = inp.find(kFlightVehicleKeyword, vehicle);
    if (!ds) {
      diag.error(at, "no FLIGHT VEHICLE INPUT DATA dataset titled " + quotedName(vehicle) + " in " +
                         inp.path);
      return false;
    }
  }
  out.vehicleDataset = ds;
  if (!parseVehicleDataset(*ds, out.vehicle, diag, inp.selectedModalFile)) return false;
  if (!out.vehicle.flex.enabled) {
    diag.error(ds->titleWhere, "vehicle " + quotedName(ds->title) +
                                   " has no flex lines (Modal Data File ...): nothing to rank");
    return false;
  }
  if (!sel.empty()) {
    ModeSelection s;
    if (!parseModeSelectionText(sel, selWhere, s, diag)) return false;
    out.vehicle.flex.selection = s;
    if (!selectFlexModes(out.vehicle, diag)) return false;
  }
  out.ranks = rankFlexModes(out.vehicle, out.vehicle.flex.candidates);
  markSelected(out);
  return true;
}

bool saveModeSelection(InpFile& inp, const std::string& path, const FlexRanking& r,
                       const std::string& selection, Diagnostics& diag) {
  if (!r.vehicleDataset) return false;
  const SourceLocation at = r.vehicle.flex.selection.where;
  ModeSelection s;
  VehicleData check = r.vehicle;
  if (!parseModeSelectionText(selection, {path, 0}, s, diag)) return false;
  check.flex.selection = s;
  if (!selectFlexModes(check, diag)) return false;
  for (Dataset& d : inp.datasets) {
    if (d.keyword != r.vehicleDataset->keyword || d.title != r.vehicleDataset->title) continue;
    // The Mode Selection line: the last flex line of the dataset.
    const InpLine* line = nullptr;
    for (const InpLine& l : d.lines)
      if (!l.comment && !l.blank && l.line > 0 &&
          upperCopy(l.label).rfind("MODE SELECTION", 0) == 0)
        line = &l;
    const int idx = line ? line->line - d.where.line : -1;
    if (!line || idx < 0 || idx >= static_cast<int>(d.rawLines.size())) {
      diag.error(at, "cannot find the Mode Selection line of vehicle " + quotedName(d.title));
      return false;
    }
    std::string raw = d.rawLines[idx];
    const auto colon = raw.rfind(':');
    raw = raw.substr(0, colon + 1) + " " + selectionText(s);
    d.rawLines[idx] = raw;
    return saveInpFile(inp, path, diag);
  }
  diag.error(at,
             "vehicle dataset " + quotedName(r.vehicleDataset->title) + " not found in " + path);
  return false;
}

bool processFlexModeSelectionDataset(const Dataset& ds, RunContext& ctx) {
  if (!ctx.inp) {
    ctx.diag->error(ds.where,
                    "flex mode selection needs the input file that holds the vehicle dataset");
    return false;
  }
  FlexRanking r;
  if (!rankModes(*ctx.inp, ds.title, "", r, *ctx.diag)) return false;
  ctx.logLine("Flex Mode Selection: " + ds.title + " (" + std::to_string(r.ranks.size()) +
              " modes, selection " + selectionText(r.vehicle.flex.selection) + " keeps " +
              std::to_string(r.vehicle.flex.modes.size()) + ")");
  ctx.logLine(modeRankingTable(r.vehicle, r.ranks));
  return true;
}

}  // namespace maxq
