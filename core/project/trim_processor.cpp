#include "project/trim_processor.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "common/text.hpp"
#include "common/json.hpp"
#include "io/qdr_file.hpp"
#include "project/vehicle_processors.hpp"
#include "vehicle/vehicle_model.hpp"

namespace maxq {

namespace {

const char* const kAxis[3] = {"roll", "pitch", "yaw"};
const std::vector<std::string> kFixedColumns = {"time", "mass",  "xcg",  "ycg", "zcg", "v",
                                                "qbar", "alpha", "beta", "ax",  "ay",  "az"};

// "T4" -> 4, else 0.
int thrustColumnEngine(const std::string& name) {
  if (name.size() < 2 || (name[0] != 'T' && name[0] != 't')) return 0;
  int k = 0;
  for (size_t i = 1; i < name.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(name[i]))) return 0;
    k = k * 10 + (name[i] - '0');
    if (k > 1000) return 0;
  }
  return k;
}

std::string fmt(double v, int prec = 6) {
  std::ostringstream os;
  os << std::setprecision(prec) << v;
  return os.str();
}

}  // namespace

bool parseTrimDataset(const Dataset& ds, TrimRequest& r, Diagnostics& diag) {
  const int before = diag.errorCount();
  DatasetReader rd(ds, diag);
  r = TrimRequest{};
  r.title = ds.title;
  if (const InpLine* l = rd.next("the vehicle title")) {
    r.whereVehicle = rd.at(*l);
    rd.text(*l, r.vehicleTitle, "the vehicle title");
  }
  if (const InpLine* l = rd.next("whether to trim the forces too (Yes/No)")) {
    std::string yn;
    if (rd.word(*l, 0, {"Yes", "No"}, yn, "trim forces too")) r.options.trimForces = yn == "Yes";
  }
  if (const InpLine* l = rd.next("the failed engines (none = 0)")) {
    r.whereFailed = rd.at(*l);
    if (rd.requireColon(*l, "the failed engines")) {
      if (l->values.empty())
        diag.error(rd.at(*l), "expected the failed engines (or 0 for none) after ':'");
      if (!(l->values.size() == 1 &&
            (l->values[0] == "0" || equalsIgnoreCase(l->values[0], "none"))))
        for (const auto& w : l->values) {
          double x = 0;
          if (!parseNumber(w, x) || x != std::floor(x) || x < 1 || x > 1000)
            diag.error(rd.at(*l), "expected engine numbers >= 1 in the failed engines, found " +
                                      quotedName(w));
          else if (std::find(r.options.failedEngines.begin(), r.options.failedEngines.end(),
                             static_cast<int>(x)) != r.options.failedEngines.end())
            diag.error(rd.at(*l), "engine " + w + " is listed twice");
          else
            r.options.failedEngines.push_back(static_cast<int>(x));
        }
    }
  }
  if (const InpLine* l = rd.next("the dispersions Delta alpha Delta beta (deg)")) {
    std::vector<double> n;
    if (rd.numbers(*l, 2, n, "Delta alpha Delta beta (deg)")) {
      r.options.dispersionAlphaDeg = n[0];
      r.options.dispersionBetaDeg = n[1];
      if (!(n[0] >= 0.0 && n[0] < 90.0) || !(n[1] >= 0.0 && n[1] < 90.0))
        diag.error(rd.at(*l),
                   "dispersions must be >= 0 and < 90 deg, found " + fmt(n[0]) + " " + fmt(n[1]));
    }
  }
  // Optional lines, by label.
  while (!rd.atEnd()) {
    const InpLine* l = rd.next("an optional line");
    const std::string label = lowerCopy(l->label);
    const SourceLocation at = rd.at(*l);
    if (!l->hasColon) {
      diag.error(
          at,
          "expected 'Output File : name.csv', 'Trajectory Columns : ...' or 'Trajectory Row : ...', found " +
              quotedName(trimCopy(l->text)));
    } else if (label.starts_with("output file")) {
      r.whereOutput = at;
      r.outputFile = l->valueText;
      const std::filesystem::path p(r.outputFile);
      if (r.outputFile.empty())
        diag.error(at, "expected a CSV file name after ':'");
      else if (p.is_absolute() ||
               std::any_of(p.begin(), p.end(), [](const auto& c) { return c == ".."; }))
        diag.error(at, "output file " + quotedName(r.outputFile) +
                           " must be a relative path inside the project folder (no '..')");
    } else if (label.starts_with("trajectory columns")) {
      if (!r.columns.empty()) diag.error(at, "a second 'Trajectory Columns' line");
      r.whereColumns = at;
      r.columns = l->values;
      if (r.columns.empty() || lowerCopy(r.columns[0]) != "time")
        diag.error(at, "the first trajectory column must be 'time', found " +
                           (r.columns.empty() ? std::string("nothing") : quotedName(r.columns[0])));
      for (size_t k = 0; k < r.columns.size(); ++k) {
        const std::string c = lowerCopy(r.columns[k]);
        const bool known =
            std::find(kFixedColumns.begin(), kFixedColumns.end(), c) != kFixedColumns.end() ||
            thrustColumnEngine(r.columns[k]) > 0;
        if (!known)
          diag.error(at,
                     "unknown trajectory column " + quotedName(r.columns[k]) +
                         " (known: time mass Xcg Ycg Zcg V qbar alpha beta Ax Ay Az T<engine>)");
        for (size_t j = 0; j < k; ++j)
          if (lowerCopy(r.columns[j]) == c)
            diag.error(at, "trajectory column " + quotedName(r.columns[k]) + " appears twice");
      }
    } else if (label.starts_with("trajectory row")) {
      if (r.columns.empty()) {
        diag.error(at, "a 'Trajectory Row' before the 'Trajectory Columns' line");
        continue;
      }
      std::vector<double> n;
      if (l->values.size() != r.columns.size()) {
        diag.error(at, "expected " + std::to_string(r.columns.size()) +
                           " values (one per trajectory column), found " +
                           std::to_string(l->values.size()));
        continue;
      }
      if (!rd.numbers(*l, static_cast<int>(r.columns.size()), n, "a trajectory row")) continue;
      if (!r.rows.empty() && !(n[0] > r.rows.back()[0]))
        diag.error(at, "trajectory time must increase: t = " + fmt(n[0], 10) +
                           " follows t = " + fmt(r.rows.back()[0], 10));
      r.rows.push_back(n);
      r.rowWhere.push_back(at);
      if (r.rows.size() > 100000) {
        diag.error(at, "more than 100000 trajectory rows");
        break;
      }
    } else {
      diag.error(at, "unknown line " + quotedName(l->label) +
                         " (expected Output File, Trajectory Columns or Trajectory Row)");
    }
  }
  if (!r.columns.empty() && r.rows.empty() && r.whereColumns.known())
    diag.error(r.whereColumns, "'Trajectory Columns' without any 'Trajectory Row'");
  try {
    r.options.validate();
  } catch (const MaxqError& e) {
    diag.error(ds.titleWhere, e.message());
  }
  return diag.errorCount() == before;
}

VehicleData trajectoryVehicle(const VehicleData& base, const std::vector<std::string>& columns,
                              const std::vector<double>& row) {
  VehicleData v = base;
  bool haveAx = false;
  for (size_t k = 1; k < columns.size(); ++k) {
    const std::string c = lowerCopy(columns[k]);
    const double x = row[k];
    if (c == "mass")
      v.mass.mass = x;
    else if (c == "xcg")
      v.mass.cg.x() = x;
    else if (c == "ycg")
      v.mass.cg.y() = x;
    else if (c == "zcg")
      v.mass.cg.z() = x;
    else if (c == "v")
      v.flight.velocity = x;
    else if (c == "qbar")
      v.flight.dynamicPressure = x;
    else if (c == "alpha")
      v.flight.alphaDeg = x;
    else if (c == "beta")
      v.flight.betaDeg = x;
    else if (c == "ax")
      v.flight.Ax = x, haveAx = true;
    else if (c == "ay")
      v.flight.Ay = x;
    else if (c == "az")
      v.flight.Az = x;
    else if (int e = thrustColumnEngine(columns[k]);
             e >= 1 && e <= static_cast<int>(v.engines.size()))
      v.engines[e - 1].thrustNominal = x;
  }
  if (!haveAx) {
    // Axial aero force of the dataset's condition, scaled by qbar; Ax from the forces.
    double tx0 = 0.0, tx = 0.0;
    for (const Engine& e : base.engines) tx0 += e.thrustNominal * thrustDirection(e).x();
    for (const Engine& e : v.engines) tx += e.thrustNominal * thrustDirection(e).x();
    const double fa0 = base.mass.mass * base.flight.Ax - tx0;
    const double scale = base.flight.dynamicPressure > 0.0
                             ? v.flight.dynamicPressure / base.flight.dynamicPressure
                             : 1.0;
    if (v.mass.mass > 0.0) v.flight.Ax = (tx + fa0 * scale) / v.mass.mass;
  }
  return v;
}

bool runTrimDataset(const Dataset& ds, const InpFile& inp, TrimRun& out, Diagnostics& diag) {
  out = TrimRun{};
  if (!parseTrimDataset(ds, out.request, diag)) return false;
  const TrimRequest& r = out.request;
  const Dataset* vds = inp.require(kFlightVehicleKeyword, r.vehicleTitle, r.whereVehicle, diag);
  if (!vds) return false;
  if (!parseVehicleDataset(*vds, out.vehicle, diag, inp.selectedModalFile)) return false;
  const int nEng = static_cast<int>(out.vehicle.engines.size());
  bool ok = true;
  for (int e : r.options.failedEngines)
    if (e > nEng) {
      diag.error(r.whereFailed, "failed engine " + std::to_string(e) +
                                    " is out of range: vehicle " + quotedName(out.vehicle.title) +
                                    " has engines 1.." + std::to_string(nEng));
      ok = false;
    }
  for (const auto& c : r.columns)
    if (int e = thrustColumnEngine(c); e > nEng) {
      diag.error(r.whereColumns, "trajectory column " + quotedName(c) + " names engine " +
                                     std::to_string(e) + ", but vehicle " +
                                     quotedName(out.vehicle.title) + " has engines 1.." +
                                     std::to_string(nEng));
      ok = false;
    }
  if (!ok) return false;
  try {
    out.point = computeTrim(out.vehicle, r.options);
  } catch (const MaxqError& e) {
    Diagnostic d = e.toDiagnostic();
    if (!d.where.known()) d.where = ds.titleWhere;
    diag.add(d);
    return false;
  }
  out.trajectory.reserve(r.rows.size());
  for (size_t k = 0; k < r.rows.size(); ++k) {
    const VehicleData v = trajectoryVehicle(out.vehicle, r.columns, r.rows[k]);
    const Diagnostics check = validate(v);
    if (check.hasErrors()) {
      for (const auto& d : check.all())
        if (d.severity == Severity::Error)
          diag.error(r.rowWhere[k], "trajectory row: " + d.message);
      ok = false;
      continue;
    }
    try {
      out.trajectory.push_back({r.rows[k][0], computeTrim(v, r.options)});
    } catch (const MaxqError& e) {
      diag.error(r.rowWhere[k], "trajectory row: " + e.message());
      ok = false;
    }
  }
  return ok;
}

std::string trimReportText(const TrimResult& r) {
  std::ostringstream os;
  os << "  trim " << (r.feasible ? "feasible" : "INFEASIBLE")
     << (r.forcesTrimmed ? " (moments and forces)" : " (moments)") << "; untrimmed moment ["
     << fmt(r.thrustMoment.x() + r.aeroMoment.x()) << ", "
     << fmt(r.thrustMoment.y() + r.aeroMoment.y()) << ", "
     << fmt(r.thrustMoment.z() + r.aeroMoment.z()) << "] ft-lb (aero [" << fmt(r.aeroMoment.x())
     << ", " << fmt(r.aeroMoment.y()) << ", " << fmt(r.aeroMoment.z()) << "])\n";
  os << "  effector   engine      kind           value      limit   fraction\n";
  for (const auto& e : r.effectors) {
    os << "  " << std::left << std::setw(10) << e.name << ' ' << std::setw(11) << e.engineName
       << ' ' << std::setw(13) << effectorKindName(e.kind) << std::right << std::setw(10)
       << std::fixed << std::setprecision(4) << e.displayValue() << ' ' << std::setw(10)
       << e.displayLimit() << ' ' << std::setw(9) << std::setprecision(3) << e.fraction
       << (e.binding ? "  at limit" : "")
       << (e.kind == EffectorKind::Throttle ? "  (dT/T)" : "  (deg)") << '\n';
    os.unsetf(std::ios::floatfield);
  }
  os << "  residual moment [" << fmt(r.residualMoment.x()) << ", " << fmt(r.residualMoment.y())
     << ", " << fmt(r.residualMoment.z()) << "] ft-lb";
  if (r.forcesTrimmed)
    os << ", residual force [Fy Fz] [" << fmt(r.residualForce.x()) << ", "
       << fmt(r.residualForce.y()) << "] lb";
  os << "\n  binding limits: ";
  if (r.binding.empty()) os << "none";
  for (size_t k = 0; k < r.binding.size(); ++k) os << (k ? " " : "") << r.binding[k];
  os << "\n  authority (rad/s^2): axis  +mixing  -mixing  +attainable  -attainable  disturbance  ratio\n";
  for (int k = 0; k < 3; ++k) {
    const AxisAuthority& a = r.authority[k];
    os << "    " << std::left << std::setw(6) << kAxis[k] << std::right << std::setprecision(4)
       << std::setw(9) << a.pos << std::setw(9) << a.neg << std::setw(13) << a.attainablePos
       << std::setw(13) << a.attainableNeg << std::setw(13) << a.disturbance << std::setw(8)
       << (std::isfinite(a.ratio) ? fmt(a.ratio, 4) : std::string("inf")) << '\n';
  }
  for (const auto& n : r.notes) os << "  note: " << n << '\n';
  return os.str();
}

namespace {
void writeResult(JsonWriter& j, const TrimResult& r) {
  j.key("feasible").value(r.feasible);
  j.key("forces_trimmed").value(r.forcesTrimmed);
  j.key("effectors").beginArray();
  for (const auto& e : r.effectors) {
    j.beginObject();
    j.key("name").value(e.name);
    j.key("engine").value(e.engine);
    j.key("engine_name").value(e.engineName);
    j.key("kind").value(effectorKindName(e.kind));
    j.key("unit").value(e.kind == EffectorKind::Throttle ? "dT/T_nom" : "deg");
    j.key("value").value(e.displayValue());
    j.key("limit").value(e.displayLimit());
    j.key("fraction").value(e.fraction);
    j.key("binding").value(e.binding);
    j.endObject();
  }
  j.endArray();
  j.key("untrimmed_moment")
      .values({r.thrustMoment.x() + r.aeroMoment.x(), r.thrustMoment.y() + r.aeroMoment.y(),
               r.thrustMoment.z() + r.aeroMoment.z()});
  j.key("aero_moment").values({r.aeroMoment.x(), r.aeroMoment.y(), r.aeroMoment.z()});
  j.key("residual_moment")
      .values({r.residualMoment.x(), r.residualMoment.y(), r.residualMoment.z()});
  if (r.forcesTrimmed) j.key("residual_force").values({r.residualForce.x(), r.residualForce.y()});
  j.key("binding").beginArray();
  for (const auto& b : r.binding) j.value(b);
  j.endArray();
  j.key("authority").beginObject();
  for (int k = 0; k < 3; ++k) {
    const AxisAuthority& a = r.authority[k];
    j.key(kAxis[k]).beginObject();
    j.key("pos").value(a.pos);
    j.key("neg").value(a.neg);
    j.key("attainable_pos").value(a.attainablePos);
    j.key("attainable_neg").value(a.attainableNeg);
    j.key("disturbance").value(a.disturbance);
    j.key("has_authority").value(a.hasAuthority);
    j.endObject();
  }
  j.endObject();
  j.key("authority_ratio").beginObject();
  for (int k = 0; k < 3; ++k) j.key(kAxis[k]).value(r.authority[k].ratio);  // inf -> null
  j.endObject();
  j.key("notes").beginArray();
  for (const auto& n : r.notes) j.value(n);
  j.endArray();
}
}  // namespace

std::string trimResultJson(const TrimRun& run) {
  JsonWriter j;
  j.beginObject();
  j.key("dataset").value(run.request.title);
  j.key("vehicle").value(run.vehicle.title);
  j.key("dispersion_deg")
      .values({run.request.options.dispersionAlphaDeg, run.request.options.dispersionBetaDeg});
  writeResult(j, run.point);
  if (!run.trajectory.empty()) {
    j.key("trajectory").beginArray();
    for (const auto& p : run.trajectory) {
      j.beginObject();
      j.key("time").value(p.time);
      writeResult(j, p.result);
      j.endObject();
    }
    j.endArray();
  }
  j.endObject();
  return j.str() + "\n";
}

std::string trimTrajectoryCsv(const TrimRun& run) {
  std::ostringstream os;
  os << std::setprecision(10);
  os << "t (s)";
  for (const auto& e : run.point.effectors)
    os << ',' << e.name << (e.kind == EffectorKind::Throttle ? " (dT/T)" : " (deg)");
  os << ",res_roll (ft-lb),res_pitch (ft-lb),res_yaw (ft-lb),feasible,ratio_roll,ratio_pitch,ratio_yaw\n";
  auto row = [&](double t, const TrimResult& r) {
    os << t;
    for (const auto& e : r.effectors) os << ',' << e.displayValue();
    os << ',' << r.residualMoment.x() << ',' << r.residualMoment.y() << ',' << r.residualMoment.z()
       << ',' << (r.feasible ? 1 : 0);
    for (int k = 0; k < 3; ++k)
      os << ',' << (std::isfinite(r.authority[k].ratio) ? r.authority[k].ratio : 1e9);
    os << '\n';
  };
  if (run.trajectory.empty()) row(0.0, run.point);
  for (const auto& p : run.trajectory) row(p.time, p.result);
  return os.str();
}

std::string trimMarkdown(const std::vector<TrimRun>& runs) {
  std::ostringstream os;
  os << "## Trim and control authority\n\n"
        "TRIM / STATIC PERFORMANCE ANALYSIS datasets (docs/trim.md): the gimbal and throttle trim that "
        "zeroes the moment about the CG with the mixing logic's weights, and the angular acceleration "
        "left about it per axis (through the mixing logic, + / -), against the aero moment of the "
        "dataset's alpha/beta dispersions (ratio > 1: controllable).\n\n";
  if (runs.empty()) return os.str();
  os << "| |";
  for (const auto& r : runs) os << ' ' << r.request.title << " |";
  os << "\n|---|";
  for (size_t i = 0; i < runs.size(); ++i) os << "---|";
  os << '\n';
  auto row = [&](const std::string& name, auto cell) {
    os << "| " << name << " |";
    for (const auto& r : runs) os << ' ' << cell(r) << " |";
    os << '\n';
  };
  auto vec = [](const Eigen::Vector3d& v) {
    return "[" + fmt(v.x(), 3) + ", " + fmt(v.y(), 3) + ", " + fmt(v.z(), 3) + "]";
  };
  row("trim", [](const TrimRun& r) {
    return std::string(r.point.feasible ? "feasible" : "**infeasible**");
  });
  row("largest use of a limit", [](const TrimRun& r) {
    const TrimEffector* w = nullptr;
    for (const auto& e : r.point.effectors)
      if (!w || std::abs(e.fraction) > std::abs(w->fraction)) w = &e;
    return w ? w->name + " " + fmt(w->displayValue(), 3) +
                   (w->kind == EffectorKind::Throttle ? "" : " deg") + " (" +
                   fmt(100.0 * std::abs(w->fraction), 3) + " %)"
             : std::string("-");
  });
  row("untrimmed moment (ft-lb)",
      [&](const TrimRun& r) { return vec(r.point.thrustMoment + r.point.aeroMoment); });
  row("residual moment (ft-lb)", [&](const TrimRun& r) { return vec(r.point.residualMoment); });
  row("binding limits", [](const TrimRun& r) {
    std::string b;
    for (const auto& x : r.point.binding) b += (b.empty() ? "" : " ") + x;
    return b.empty() ? std::string("none") : b;
  });
  for (int k = 0; k < 3; ++k)
    row(std::string(kAxis[k]) + " authority +/- (rad/s^2), ratio", [&](const TrimRun& r) {
      const AxisAuthority& a = r.point.authority[k];
      return fmt(a.pos, 3) + " / " + fmt(a.neg, 3) + ", " +
             (std::isfinite(a.ratio) ? fmt(a.ratio, 3) : std::string("inf"));
    });
  row("trajectory rows feasible", [](const TrimRun& r) {
    if (r.trajectory.empty()) return std::string("-");
    int n = 0;
    for (const auto& p : r.trajectory) n += p.result.feasible ? 1 : 0;
    return std::to_string(n) + " of " + std::to_string(r.trajectory.size());
  });
  return os.str();
}

bool processTrimDataset(const Dataset& ds, RunContext& ctx) {
  if (!ctx.inp) {
    ctx.diag->error(ds.where, "trim needs the input file that holds the vehicle dataset");
    return false;
  }
  TrimRun run;
  if (!runTrimDataset(ds, *ctx.inp, run, *ctx.diag)) return false;
  ctx.logLine("Trim / Static Performance: " + ds.title + " (vehicle '" + run.vehicle.title + "')");
  if (ctx.log) *ctx.log << trimReportText(run.point);
  if (!run.request.outputFile.empty()) {
    const std::string path = ctx.resolve(run.request.outputFile);
    if (!writeFileAtomically(path, trimTrajectoryCsv(run), *ctx.diag, FileDurability::Regenerable))
      return false;
    int feasible = 0;
    for (const auto& p : run.trajectory) feasible += p.result.feasible ? 1 : 0;
    ctx.logLine("  " + std::to_string(std::max<size_t>(1, run.trajectory.size())) + " row(s)" +
                (run.trajectory.empty() ? "" : ", " + std::to_string(feasible) + " feasible") +
                " -> " + path);
  }
  return true;
}

}  // namespace maxq
