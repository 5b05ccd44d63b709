#include "project/vehicle_processors.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include <filesystem>

#include "common/text.hpp"
#include "vehicle/flex_modes.hpp"
#include "vehicle/modal_data.hpp"
#include "vehicle/slosh_sp106.hpp"
#include "vehicle/vehicle_model.hpp"

namespace maxq {

namespace {

std::string num(double v) {
  std::ostringstream os;
  os << std::setprecision(6) << v;
  return os.str();
}

void report(Diagnostics& diag, const MaxqError& e, const SourceLocation& fallback) {
  Diagnostic d = e.toDiagnostic();
  if (!d.where.known()) d.where = fallback;
  diag.add(std::move(d));
}

// Reads the next line and exactly `count` numbers; fills `out` with zeros on failure so parsing
// continues. Returns the line (or nullptr at the end of the dataset).
const InpLine* readNumbers(DatasetReader& rd, int count, std::vector<double>& out,
                           const std::string& what, SourceLocation* where = nullptr,
                           bool* ended = nullptr) {
  out.assign(count, 0.0);
  if (ended && *ended) return nullptr;
  const InpLine* line = rd.next(what);
  if (!line) {
    if (ended) *ended = true;
    return nullptr;
  }
  if (where) *where = rd.at(*line);
  std::vector<double> v;
  if (rd.numbers(*line, count, v, what)) out = v;
  return line;
}

Eigen::Vector3d vec3(const std::vector<double>& v, size_t k = 0) {
  return {v[k], v[k + 1], v[k + 2]};
}

bool startsWithWord(const std::string& label, const std::string& prefix) {
  return label.size() >= prefix.size() && equalsIgnoreCase(label.substr(0, prefix.size()), prefix);
}

bool onOff(const std::string& value, bool& out) {
  if (equalsIgnoreCase(value, "on") || equalsIgnoreCase(value, "yes")) return out = true, true;
  if (equalsIgnoreCase(value, "off") || equalsIgnoreCase(value, "no")) return out = false, true;
  return false;
}

// "Attitude=Euler TWD=On AngAccel=Off NozzleMoment=Off" (any order, each optional).
void parseOptions(const InpLine& line, DatasetReader& rd, VehicleOptions& o) {
  o.where = rd.at(line);
  if (!rd.requireColon(
          line, "the options (Attitude=Euler/Body TWD=On/Off AngAccel=On/Off NozzleMoment=On/Off)"))
    return;
  for (const std::string& tok : line.values) {
    const auto eq = tok.find('=');
    const std::string key = eq == std::string::npos ? tok : tok.substr(0, eq);
    const std::string val = eq == std::string::npos ? "" : tok.substr(eq + 1);
    bool flag = false;
    if (equalsIgnoreCase(key, "Attitude")) {
      if (equalsIgnoreCase(val, "Euler"))
        o.attitude = AttitudeKind::Euler;
      else if (equalsIgnoreCase(val, "Body"))
        o.attitude = AttitudeKind::Body;
      else
        rd.diagnostics().error(rd.at(line),
                               "option Attitude must be Euler or Body, found " + quotedName(val));
    } else if (equalsIgnoreCase(key, "TWD") || equalsIgnoreCase(key, "AngAccel") ||
               equalsIgnoreCase(key, "NozzleMoment")) {
      if (!onOff(val, flag)) {
        rd.diagnostics().error(rd.at(line),
                               "option " + key + " must be On or Off, found " + quotedName(val));
        continue;
      }
      if (equalsIgnoreCase(key, "TWD"))
        o.tailWagsDog = flag;
      else if (equalsIgnoreCase(key, "AngAccel"))
        o.angularAccelerationOutputs = flag;
      else
        o.nozzleMassMoment = flag;
    } else {
      rd.diagnostics().error(
          rd.at(line),
          "unknown option " + quotedName(tok) +
              " (known: Attitude=Euler/Body, TWD=On/Off, AngAccel=On/Off, NozzleMoment=On/Off)");
    }
  }
}

// "1 2 4-9" -> {1, 2, 4, 5, 6, 7, 8, 9}; numbers between 1 and maxEngine.
bool parseEngineList(const InpLine& line, DatasetReader& rd, int maxEngine, std::vector<int>& out,
                     const std::string& what) {
  out.clear();
  if (!rd.requireColon(line, what)) return false;
  if (line.values.empty()) {
    rd.diagnostics().error(rd.at(line), "expected " + what + " after ':', found nothing");
    return false;
  }
  bool ok = true;
  for (const std::string& tok : line.values) {
    const auto dash = tok.find('-', 1);
    double a = 0, b = 0;
    bool good = dash == std::string::npos
                    ? parseNumber(tok, a) && (b = a, true)
                    : parseNumber(tok.substr(0, dash), a) && parseNumber(tok.substr(dash + 1), b);
    if (!good || a != std::floor(a) || b != std::floor(b) || b < a) {
      rd.diagnostics().error(rd.at(line), "expected engine numbers or ranges like 4-9 in " + what +
                                              ", found " + quotedName(tok));
      ok = false;
      continue;
    }
    if (a < 1 || b > maxEngine) {
      rd.diagnostics().error(rd.at(line), "engine number " + quotedName(tok) +
                                              " is out of range 1.." + std::to_string(maxEngine));
      ok = false;
      continue;
    }
    for (int k = static_cast<int>(a); k <= static_cast<int>(b); ++k) {
      if (std::find(out.begin(), out.end(), k) != out.end()) {
        rd.diagnostics().error(rd.at(line), "engine " + std::to_string(k) + " is listed twice");
        ok = false;
      } else {
        out.push_back(k);
      }
    }
  }
  return ok;
}

// "3.5 Hz" / "8 rad/s" at value positions k, k+1 -> rad/s.
bool parseBandwidth(const InpLine& line, DatasetReader& rd, size_t k, double& radPerSec,
                    double& hz) {
  double v = 0;
  if (line.values.size() < k + 2 || !parseNumber(line.values[k], v)) {
    rd.diagnostics().error(
        rd.at(line), "expected a bandwidth and its unit (e.g. '3.5 Hz' or '8 rad/s') as values " +
                         std::to_string(k + 1) + "-" + std::to_string(k + 2));
    return false;
  }
  const std::string& u = line.values[k + 1];
  if (equalsIgnoreCase(u, "Hz")) {
    hz = v;
  } else if (equalsIgnoreCase(u, "rad/s") || equalsIgnoreCase(u, "rad/sec")) {
    hz = v / (2.0 * M_PI);
  } else {
    rd.diagnostics().error(rd.at(line),
                           "bandwidth unit must be Hz or rad/s, found " + quotedName(u));
    return false;
  }
  radPerSec = 2.0 * M_PI * hz;
  if (!(v > 0.0)) {
    rd.diagnostics().error(rd.at(line), "bandwidth must be > 0, found " + line.values[k]);
    return false;
  }
  return true;
}

// Node ids after the ':' of `line`: exactly `count` integers ("none" when count is 0).
bool nodeIds(const InpLine& line, DatasetReader& rd, size_t count, std::vector<int>& out,
             const std::string& what) {
  out.clear();
  if (!rd.requireColon(line, what)) return false;
  if (count == 0 && line.values.size() == 1 && equalsIgnoreCase(line.values[0], "none"))
    return true;
  if (line.values.size() != count) {
    rd.diagnostics().error(rd.at(line), "expected " + std::to_string(count) + " node id(s) (" +
                                            what + ") after ':', found " +
                                            std::to_string(line.values.size()) +
                                            (count == 0 ? " (write 'none')" : ""));
    return false;
  }
  for (const auto& t : line.values) {
    double d = 0;
    if (!parseNumber(t, d) || d != std::floor(d) || std::abs(d) > 1e9) {
      rd.diagnostics().error(rd.at(line),
                             "expected integer node ids in " + what + ", found " + quotedName(t));
      return false;
    }
    out.push_back(static_cast<int>(d));
  }
  return true;
}

// "All", "List 1 3 5-7", "Band 1.0 8.0 Hz" (or rad/s), "Largest 8".
bool parseModeSelection(const InpLine& line, DatasetReader& rd, ModeSelection& s) {
  s = ModeSelection{};
  s.where = rd.at(line);
  Diagnostics& diag = rd.diagnostics();
  const std::string usage =
      " (expected All, List <modes and ranges>, Band <f1> <f2> Hz|rad/s, or Largest <N>)";
  if (!rd.requireColon(line, "the mode selection")) return false;
  const auto& v = line.values;
  if (v.empty()) {
    diag.error(s.where, "expected a mode selection after ':'" + usage);
    return false;
  }
  const std::string k = v[0];
  if (equalsIgnoreCase(k, "All") && v.size() == 1) {
    s.kind = ModeSelection::Kind::All;
    return true;
  }
  if (equalsIgnoreCase(k, "Largest") && v.size() == 2) {
    double n = 0;
    if (!parseNumber(v[1], n) || n != std::floor(n) || n < 1 || n > 100000) {
      diag.error(s.where, "Largest needs a mode count >= 1, found " + quotedName(v[1]));
      return false;
    }
    s.kind = ModeSelection::Kind::Largest;
    s.count = static_cast<int>(n);
    return true;
  }
  if (equalsIgnoreCase(k, "Band") && v.size() == 4) {
    double a = 0, b = 0;
    const bool hz = equalsIgnoreCase(v[3], "Hz");
    if (!parseNumber(v[1], a) || !parseNumber(v[2], b) || !(a >= 0) || !(b > a) ||
        !(hz || equalsIgnoreCase(v[3], "rad/s") || equalsIgnoreCase(v[3], "rad/sec"))) {
      diag.error(s.where, "Band needs 0 <= f1 < f2 and a unit Hz or rad/s, found " +
                              quotedName(line.valueText));
      return false;
    }
    s.kind = ModeSelection::Kind::Band;
    s.omegaMin = hz ? 2 * M_PI * a : a;
    s.omegaMax = hz ? 2 * M_PI * b : b;
    return true;
  }
  if (equalsIgnoreCase(k, "List") && v.size() >= 2) {
    s.kind = ModeSelection::Kind::List;
    for (size_t i = 1; i < v.size(); ++i) {
      const auto dash = v[i].find('-', 1);
      double a = 0, b = 0;
      const bool good = dash == std::string::npos ? parseNumber(v[i], a) && (b = a, true)
                                                  : parseNumber(v[i].substr(0, dash), a) &&
                                                        parseNumber(v[i].substr(dash + 1), b);
      if (!good || a != std::floor(a) || b != std::floor(b) || b < a || b - a > 100000) {
        diag.error(s.where, "expected mode numbers or ranges like 3-7 in the mode list, found " +
                                quotedName(v[i]));
        return false;
      }
      for (int m = static_cast<int>(a); m <= static_cast<int>(b); ++m) {
        if (std::find(s.list.begin(), s.list.end(), m) != s.list.end()) {
          diag.error(s.where, "mode " + std::to_string(m) + " is listed twice");
          return false;
        }
        s.list.push_back(m);
      }
    }
    return true;
  }
  diag.error(s.where, "unknown mode selection " + quotedName(line.valueText) + usage);
  return false;
}

// The optional flexibility lines at the end of a vehicle dataset (docs/file-formats/vehicle.md):
// modal-data file, gimbal nodes, tank nodes, sensor nodes, mode selection. Reads the modal file
// (relative to the input file's folder), resolves the shapes and applies the selection.
void parseFlexLines(DatasetReader& rd, const Dataset& ds, VehicleData& v, Diagnostics& diag,
                    const std::string& selectedModalFile) {
  const int before = diag.errorCount();
  FlexData& fx = v.flex;
  fx.enabled = true;
  if (const InpLine* l = rd.next("the modal data file")) {
    fx.whereFile = rd.at(*l);
    rd.text(*l, fx.modalFile, "the modal data file name");
  }
  if (const InpLine* l = rd.next("the flex node of each engine gimbal")) {
    fx.whereGimbals = rd.at(*l);
    nodeIds(*l, rd, v.engines.size(), fx.gimbalNodes, "the node of each engine gimbal");
  }
  if (const InpLine* l = rd.next("the flex node of each slosh tank")) {
    fx.whereTanks = rd.at(*l);
    nodeIds(*l, rd, v.tanks.size(), fx.tankNodes, "the node of each slosh tank");
  }
  if (const InpLine* l = rd.next("the flex nodes of the gyro, attitude sensor and accelerometer")) {
    fx.whereSensors = rd.at(*l);
    std::vector<int> s;
    if (nodeIds(*l, rd, 3, s, "the gyro, attitude sensor and accelerometer nodes"))
      fx.gyroNode = s[0], fx.attitudeNode = s[1], fx.accelNode = s[2];
  }
  if (const InpLine* l = rd.next("the mode selection (All, List .., Band f1 f2 Hz, Largest N)"))
    parseModeSelection(*l, rd, fx.selection);
  if (diag.errorCount() > before || fx.modalFile.empty()) return;
  if (fx.modalFile == "*") {  // the project's selected modal-data file
    if (selectedModalFile.empty()) {
      diag.error(
          fx.whereFile,
          "'Modal Data File : *' names the project's selected modal-data file, but none is selected "
          "(GUI: Select Input and System Filenames, Modal Data File)");
      return;
    }
    fx.modalFile = selectedModalFile;
  }
  std::filesystem::path p(fx.modalFile);
  if (p.is_relative()) p = std::filesystem::path(ds.where.file).parent_path() / p;
  fx.modalPath = p.lexically_normal().string();
  ModalData data;
  if (!readModalFile(fx.modalPath, fx.whereFile, data, diag)) return;
  if (!resolveFlexModes(v, data, diag)) return;
  selectFlexModes(v, diag);
}

void extraLines(DatasetReader& rd, const Dataset& ds) {
  if (const InpLine* l = rd.peek())
    rd.diagnostics().error(rd.at(*l), "unexpected line after the end of dataset " +
                                          quotedName(ds.title) + ": " +
                                          quotedName(trimCopy(l->text)));
}

// The lines of a vehicle dataset, read in order. A dataset that ends early is reported once, at
// the first missing line: after that, line() gives nullptr and numbers() zeros; a bad engine or
// tank count sets `ended` too (the following lines could not be assigned).
struct VehicleLines {
  DatasetReader& rd;
  std::vector<double> n;  // the numbers of the last numbers() line
  bool ended = false;

  // The next line (nullptr, reported, at the end of the dataset).
  const InpLine* line(const std::string& what) {
    if (ended) return nullptr;
    const InpLine* l = rd.next(what);
    if (!l) ended = true;
    return l;
  }
  // The next line's `count` numbers into n (zeros on failure); `where` receives its location.
  void numbers(int count, const std::string& what, SourceLocation* where) {
    readNumbers(rd, count, n, what, where, &ended);
  }
};

// The options line, the mass properties and the trim flight condition (the first lines).
void parseMassAndFlight(VehicleLines& in, VehicleData& v) {
  const std::vector<double>& n = in.n;
  if (const InpLine* l = in.line("the options line (Options : Attitude=Euler TWD=On ...)"))
    parseOptions(*l, in.rd, v.options);
  in.numbers(2, "mass (slug) and gravity g (ft/sec^2)", &v.mass.whereMass);
  v.mass.mass = n[0];
  v.mass.gravity = n[1];
  in.numbers(6, "Ixx Iyy Izz Ixy Ixz Iyz", &v.mass.whereInertia);
  v.mass.Ixx = n[0], v.mass.Iyy = n[1], v.mass.Izz = n[2], v.mass.Ixy = n[3], v.mass.Ixz = n[4],
  v.mass.Iyz = n[5];
  in.numbers(3, "CG location Xcg Ycg Zcg", &v.mass.whereCg);
  v.mass.cg = vec3(n);
  in.numbers(4, "Mach, V0, dynamic pressure, altitude", &v.flight.whereSpeed);
  v.flight.mach = n[0], v.flight.velocity = n[1], v.flight.dynamicPressure = n[2],
  v.flight.altitude = n[3];
  in.numbers(3, "sensed accelerations Ax Ay Az", &v.flight.whereAccel);
  v.flight.Ax = n[0], v.flight.Ay = n[1], v.flight.Az = n[2];
  in.numbers(2, "alpha beta", &v.flight.whereIncidence);
  v.flight.alphaDeg = n[0], v.flight.betaDeg = n[1];
  in.numbers(6, "Euler angles Phi Theta Psi and body rates Po Qo Ro", &v.flight.whereAttitude);
  v.flight.phiDeg = n[0], v.flight.thetaDeg = n[1], v.flight.psiDeg = n[2];
  v.flight.pDeg = n[3], v.flight.qDeg = n[4], v.flight.rDeg = n[5];
  in.numbers(2, "gust direction azimuth elevation", &v.flight.whereGust);
  v.flight.gustAzimuthDeg = n[0], v.flight.gustElevationDeg = n[1];
}

// The aerodynamic data: reference area, chord, span, moment reference center, and the side,
// normal, roll, pitch and yaw derivatives.
void parseAeroData(VehicleLines& in, AeroData& a) {
  const std::vector<double>& n = in.n;
  in.numbers(3, "reference area, chord, span", &a.whereReference);
  a.S = n[0], a.c = n[1], a.b = n[2];
  in.numbers(3, "moment reference center Xmrc Ymrc Zmrc", &a.whereMrc);
  a.mrc = vec3(n);
  in.numbers(5, "Cy_beta Cy_alfa Cy_p Cy_r Cy_betdot", &a.whereSide);
  a.cyBeta = n[0], a.cyAlpha = n[1], a.cyP = n[2], a.cyR = n[3], a.cyBetaDot = n[4];
  in.numbers(4, "Cz_alfa Cz_beta Cz_q Cz_alfdot", &a.whereNormal);
  a.czAlpha = n[0], a.czBeta = n[1], a.czQ = n[2], a.czAlphaDot = n[3];
  in.numbers(5, "Cl_beta Cl_alfa Cl_p Cl_r Cl_betdot", &a.whereRoll);
  a.clBeta = n[0], a.clAlpha = n[1], a.clP = n[2], a.clR = n[3], a.clBetaDot = n[4];
  in.numbers(4, "Cm_alfa Cm_beta Cm_q Cm_alfdot", &a.wherePitch);
  a.cmAlpha = n[0], a.cmBeta = n[1], a.cmQ = n[2], a.cmAlphaDot = n[3];
  in.numbers(5, "Cn_beta Cn_alfa Cn_p Cn_r Cn_betdot", &a.whereYaw);
  a.cnBeta = n[0], a.cnAlpha = n[1], a.cnP = n[2], a.cnR = n[3], a.cnBetaDot = n[4];
}

// An engine's "name and type" line: its name, then Gimbaling and/or Throttling.
void parseEngineNameAndType(VehicleLines& in, const std::string& who, Engine& e,
                            Diagnostics& diag) {
  DatasetReader& rd = in.rd;
  const InpLine* l = in.line(who + " name and type");
  if (!l) return;
  e.whereName = rd.at(*l);
  if (!rd.requireColon(*l, who + " name and type")) return;
  if (l->values.size() < 2) {
    diag.error(rd.at(*l), "expected " + who +
                              " name and type (Gimbaling and/or Throttling) after ':', found " +
                              std::to_string(l->values.size()) + " value(s)");
    return;
  }
  e.name = l->values[0];
  e.gimbaling = false;
  for (size_t k = 1; k < l->values.size(); ++k) {
    std::string t;
    if (!rd.word(*l, k, {"Gimbaling", "Throttling"}, t, who + " type")) continue;
    (t == "Gimbaling" ? e.gimbaling : e.throttling) = true;
  }
}

// The number of engines, then each engine: name and type, thrust, mounting, gimbal, nozzle,
// deflection limits.
void parseEngines(VehicleLines& in, VehicleData& v, Diagnostics& diag) {
  const std::vector<double>& n = in.n;
  int numEngines = 0;
  if (const InpLine* l = in.line("the number of engines")) {
    v.whereEngineCount = in.rd.at(*l);
    if (!in.rd.integer(*l, numEngines, "the number of engines", 0, 100))
      numEngines = 0, in.ended = true;
  }
  for (int i = 0; i < numEngines; ++i) {
    Engine e;
    const std::string who = "engine " + std::to_string(i + 1);
    parseEngineNameAndType(in, who, e, diag);
    in.numbers(2, who + " nominal and max thrust", &e.whereThrust);
    e.thrustNominal = n[0], e.thrustMax = n[1];
    in.numbers(2, who + " mounting angles elevation azimuth", &e.whereMounting);
    e.elevationDeg = n[0], e.azimuthDeg = n[1];
    in.numbers(3, who + " gimbal location Xg Yg Zg", &e.whereGimbal);
    e.gimbal = vec3(n);
    in.numbers(3, who + " nozzle mass, inertia about gimbal, CG to gimbal", &e.whereNozzle);
    e.nozzleMass = n[0], e.nozzleInertia = n[1], e.cgToGimbal = n[2];
    in.numbers(2, who + " max deflections pitch yaw", &e.whereLimits);
    e.maxPitchDeg = n[0], e.maxYawDeg = n[1];
    v.engines.push_back(e);
  }
}

// A tank given by the geometry of an upright cylindrical tank (its data line's label names
// SP-106): slosh mass and 1-g frequency from NASA SP-106 (vehicle/slosh_sp106.hpp), the mass
// located below the free surface; a note states them.
void parseSp106Tank(VehicleLines& in, const std::string& who, SloshTank& t, Diagnostics& diag) {
  const std::vector<double>& n = in.n;
  in.numbers(5, who + " SP-106 tank radius, liquid depth, liquid mass, dampings y z", &t.whereData);
  const double radius = n[0], depth = n[1], liquid = n[2];
  t.dampingY = n[3], t.dampingZ = n[4];
  in.numbers(3, who + " free-surface centre X Y Z", &t.whereLocation);
  t.location = vec3(n);
  if (!(radius > 0.0) || !(depth > 0.0) || !(liquid > 0.0)) {
    if (t.whereData.line > 0)
      diag.error(t.whereData,
                 who + ": SP-106 tank radius, liquid depth and liquid mass must be > 0, found " +
                     num(radius) + " " + num(depth) + " " + num(liquid));
    t.mass = t.freqY1g = t.freqZ1g =
        1.0;  // the dataset has failed; no second error for the same line
    return;
  }
  const Sp106Slosh sl = sp106CylinderSlosh(radius, depth, liquid);
  t.mass = sl.mass;
  t.freqY1g = t.freqZ1g = sl.freq1g;
  t.location.x() -= sl.depth;  // the liquid settles aft (thrust along +x)
  diag.note(t.whereData, who + " (SP-106, h/R = " + num(depth / radius) + "): slosh mass " +
                             num(sl.mass) + " slug of " + num(liquid) + ", 1-g frequency " +
                             num(sl.freq1g) + " rad/s, " + num(sl.depth) +
                             " ft below the free surface (X = " + num(t.location.x()) + " ft)");
}

// The number of slosh tanks, then each tank: name, then the slosh parameters and location or
// the SP-106 geometry.
void parseTanks(VehicleLines& in, VehicleData& v, Diagnostics& diag) {
  const std::vector<double>& n = in.n;
  int numTanks = 0;
  if (const InpLine* l = in.line("the number of slosh tanks")) {
    v.whereTankCount = in.rd.at(*l);
    if (!in.rd.integer(*l, numTanks, "the number of slosh tanks", 0, 500))
      numTanks = 0, in.ended = true;
  }
  for (int j = 0; j < numTanks; ++j) {
    SloshTank t;
    const std::string who = "slosh tank " + std::to_string(j + 1);
    if (const InpLine* l = in.line(who + " name")) {
      t.whereName = in.rd.at(*l);
      in.rd.text(*l, t.name, who + " name");
    }
    // Either the slosh parameters, or (a line whose label names SP-106) the geometry of an upright
    // cylindrical tank, from which NASA SP-106 gives them (vehicle/slosh_sp106.hpp).
    const InpLine* dataLine = in.ended ? nullptr : in.rd.peek();
    const bool sp106 = dataLine && upperCopy(dataLine->label).find("SP-106") != std::string::npos;
    if (!sp106) {
      in.numbers(5, who + " mass, 1-g frequencies y z, dampings y z", &t.whereData);
      t.mass = n[0], t.freqY1g = n[1], t.freqZ1g = n[2], t.dampingY = n[3], t.dampingZ = n[4];
      in.numbers(3, who + " location X Y Z", &t.whereLocation);
      t.location = vec3(n);
    } else {
      parseSp106Tank(in, who, t, diag);
    }
    v.tanks.push_back(t);
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// FLIGHT VEHICLE INPUT DATA

bool parseVehicleDataset(const Dataset& ds, VehicleData& v, Diagnostics& diag,
                         const std::string& selectedModalFile) {
  const int before = diag.errorCount();
  DatasetReader rd(ds, diag);
  v = VehicleData{};
  v.title = ds.title;
  v.whereTitle = ds.titleWhere;
  VehicleLines in{rd, {}, false};
  parseMassAndFlight(in, v);
  parseAeroData(in, v.aero);
  parseEngines(in, v, diag);
  parseTanks(in, v, diag);
  in.numbers(3, "accelerometer location X Y Z", &v.sensors.whereAccelerometer);
  v.sensors.accelerometer = vec3(in.n);
  in.numbers(3, "gyro location X Y Z", &v.sensors.whereGyro);
  v.sensors.gyro = vec3(in.n);
  if (!in.ended) {
    const InpLine* l = rd.peek();
    if (l && startsWithWord(l->label, "Modal Data File"))
      parseFlexLines(rd, ds, v, diag, selectedModalFile);
  }
  if (!in.ended) extraLines(rd, ds);

  if (diag.errorCount() == before) diag.append(validate(v));
  return diag.errorCount() == before;
}

bool parseModeSelectionText(const std::string& text, const SourceLocation& where,
                            ModeSelection& out, Diagnostics& diag) {
  Dataset ds;
  ds.where = where;
  ds.title = "mode selection";
  Diagnostics local;
  InpFile f =
      parseInpText("X ......\nselection\nMode Selection : " + text + "\n", where.file, local);
  if (f.datasets.empty() || f.datasets[0].lines.empty()) {
    diag.error(where, "cannot read the mode selection '" + text + "'");
    return false;
  }
  InpLine line = f.datasets[0].lines.back();
  line.line = where.line;
  ds.lines.push_back(line);
  DatasetReader rd(ds, diag);
  return parseModeSelection(ds.lines[0], rd, out);
}

bool processFlightVehicleDataset(const Dataset& ds, RunContext& ctx) {
  VehicleData v;
  if (!parseVehicleDataset(ds, v, *ctx.diag, ctx.inp ? ctx.inp->selectedModalFile : std::string()))
    return false;
  StateSpace g;
  try {
    g = buildVehicleModel(v);
  } catch (const MaxqError& e) {
    report(*ctx.diag, e, ds.titleWhere);
    return false;
  }
  ctx.logLine(
      "Flight Vehicle: " + ds.title + " (" + std::to_string(g.nstates()) + " states, " +
      std::to_string(g.ninputs()) + " inputs, " + std::to_string(g.noutputs()) + " outputs" +
      (v.flex.modes.empty() ? std::string()
                            : ", " + std::to_string(v.flex.modes.size()) + " bending modes") +
      ")");
  return ctx.saveSystem(std::move(g), ds.titleWhere);
}

// ---------------------------------------------------------------------------------------------
// MIXING LOGIC MATRIX

bool parseMixingDataset(const Dataset& ds, MixingRequest& r, Diagnostics& diag) {
  const int before = diag.errorCount();
  DatasetReader rd(ds, diag);
  r = MixingRequest{};
  r.title = ds.title;
  if (const InpLine* l = rd.next("the vehicle title")) {
    r.whereVehicle = rd.at(*l);
    rd.text(*l, r.vehicleTitle, "the vehicle title");
  }
  if (const InpLine* l = rd.next("the controlled directions (Roll Pitch Yaw Ax Ay Az)")) {
    r.whereDirections = rd.at(*l);
    r.options.directions.clear();
    if (rd.requireColon(*l, "the controlled directions")) {
      if (l->values.empty())
        diag.error(rd.at(*l),
                   "expected at least one controlled direction (Roll Pitch Yaw Ax Ay Az)");
      for (const auto& w : l->values) {
        auto d = parseDirection(w);
        if (!d) {
          diag.error(rd.at(*l),
                     "unknown direction " + quotedName(w) + " (known: Roll Pitch Yaw Ax Ay Az)");
        } else if (std::find(r.options.directions.begin(), r.options.directions.end(), *d) !=
                   r.options.directions.end()) {
          diag.error(rd.at(*l), std::string("direction ") + directionName(*d) + " is listed twice");
        } else {
          r.options.directions.push_back(*d);
        }
      }
    }
  }
  if (const InpLine* l = rd.next("the failed engines (none = 0)")) {
    r.whereFailed = rd.at(*l);
    if (rd.requireColon(*l, "the failed engines")) {
      if (!(l->values.size() == 1 &&
            (l->values[0] == "0" || equalsIgnoreCase(l->values[0], "none")))) {
        std::vector<int> list;
        if (parseEngineList(*l, rd, 100, list, "the failed engines"))
          r.options.failedEngines = list;
      }
    }
  }
  if (const InpLine* l = rd.next("the output matrix name")) {
    r.whereName = rd.at(*l);
    if (rd.text(*l, r.options.matrixName, "the output matrix name") &&
        r.options.matrixName.find_first_of(" \t") != std::string::npos)
      diag.error(rd.at(*l), "matrix name " + quotedName(r.options.matrixName) +
                                " must be one word (it becomes a Matlab name)");
  }
  extraLines(rd, ds);
  return diag.errorCount() == before;
}

bool buildMixingLogic(const Dataset& ds, const InpFile& inp, MixingLogic& out, Diagnostics& diag) {
  MixingRequest r;
  if (!parseMixingDataset(ds, r, diag)) return false;
  return buildMixingLogic(r, inp, out, diag);
}

std::string mixingLogicSummary(const MixingLogic& mix) {
  std::ostringstream os;
  os << std::setprecision(4);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(mix.check.rows(), mix.check.cols());
  os << "Mixing logic " << quotedName(mix.name) << " for " << quotedName(mix.vehicleTitle) << ": "
     << mix.K.rows() << " x " << mix.K.cols()
     << ", max |check - I| = " << (mix.check - I).cwiseAbs().maxCoeff() << ", condition number "
     << mix.conditionNumber << "\n\nK (rows: actuator commands; columns: demands)\n";
  auto header = [&] {
    os << std::setw(10) << "";
    for (const auto& c : mix.cols) os << std::setw(12) << c.name;
    os << '\n';
  };
  header();
  for (Eigen::Index i = 0; i < mix.K.rows(); ++i) {
    os << std::setw(10)
       << (static_cast<size_t>(i) < mix.rows.size() ? mix.rows[static_cast<size_t>(i)].name : "");
    for (Eigen::Index j = 0; j < mix.K.cols(); ++j) os << std::setw(12) << mix.K(i, j);
    os << '\n';
  }
  os << "\nCheck = effectiveness x K (ideally the identity)\n";
  header();
  for (Eigen::Index i = 0; i < mix.check.rows(); ++i) {
    os << std::setw(10)
       << (static_cast<size_t>(i) < mix.cols.size() ? mix.cols[static_cast<size_t>(i)].name : "");
    for (Eigen::Index j = 0; j < mix.check.cols(); ++j) os << std::setw(12) << mix.check(i, j);
    os << '\n';
  }
  return os.str();
}

bool buildMixingLogic(const MixingRequest& r, const InpFile& inp, MixingLogic& out,
                      Diagnostics& diag) {
  const Dataset* vds = inp.find(kFlightVehicleKeyword, r.vehicleTitle);
  if (!vds) {
    std::string known;
    for (const Dataset* d : inp.ofKeyword(kFlightVehicleKeyword))
      known += (known.empty() ? "" : ", ") + quotedName(d->title);
    diag.error(r.whereVehicle,
               "no FLIGHT VEHICLE INPUT DATA dataset titled " + quotedName(r.vehicleTitle) +
                   " in " + inp.path +
                   (known.empty() ? " (the file has none)" : " (it has: " + known + ")"));
    return false;
  }
  VehicleData v;
  if (!parseVehicleDataset(*vds, v, diag, inp.selectedModalFile)) return false;
  const int nEng = static_cast<int>(v.engines.size());
  for (int e : r.options.failedEngines)
    if (e > nEng) {
      diag.error(r.whereFailed, "failed engine " + std::to_string(e) +
                                    " is out of range: vehicle " + quotedName(v.title) +
                                    " has engines 1.." + std::to_string(nEng));
      return false;
    }
  try {
    out = computeMixingLogic(v, r.options);
  } catch (const MaxqError& e) {
    report(diag, e, r.whereDirections.known() ? r.whereDirections : vds->where);
    return false;
  }
  return true;
}

bool processMixingLogicDataset(const Dataset& ds, RunContext& ctx) {
  if (!ctx.inp) {
    ctx.diag->error(ds.where, "mixing logic needs the input file that holds the vehicle dataset");
    return false;
  }
  MixingLogic mix;
  if (!buildMixingLogic(ds, *ctx.inp, mix, *ctx.diag)) return false;
  std::ostringstream os;
  os << "Mixing Logic: " << ds.title << " -> matrix " << quotedName(mix.name) << " ("
     << mix.K.rows() << " x " << mix.K.cols() << "), max |check - I| = "
     << (mix.check - Eigen::MatrixXd::Identity(mix.check.rows(), mix.check.cols()))
            .cwiseAbs()
            .maxCoeff();
  ctx.logLine(os.str());
  return ctx.saveMatrix(mix.toNamedMatrix(), ds.titleWhere);
}

// ---------------------------------------------------------------------------------------------
// ACTUATOR MODEL

bool buildActuatorModel(const Dataset& ds, const InpFile* inp, StateSpace& out, Diagnostics& diag) {
  const int before = diag.errorCount();
  DatasetReader rd(ds, diag);
  std::string kind;
  const InpLine* kindLine = rd.next(
      "the actuator kind (Gimbal-2nd-Order / Gimbal-1st-Order / Throttle-1st-Order / Combined)");
  if (!kindLine ||
      !rd.word(*kindLine, 0,
               {"Gimbal-2nd-Order", "Gimbal-1st-Order", "Throttle-1st-Order", "Combined"}, kind,
               "the actuator kind"))
    return false;

  if (kind == "Combined") {
    ActuatorSetOptions o;
    o.title = ds.title;
    std::string vehicleTitle;
    SourceLocation whereVehicle;
    if (const InpLine* l = rd.next("the vehicle title")) {
      whereVehicle = rd.at(*l);
      rd.text(*l, vehicleTitle, "the vehicle title");
    }
    if (const InpLine* l =
            rd.next("the gimbal actuator order (1 or 2), bandwidth, unit, damping")) {
      int order = 0;
      double v = 0, w = 0;
      if (rd.requireColon(*l, "the gimbal actuator order, bandwidth, unit, damping")) {
        if (l->values.empty() || !parseNumber(l->values[0], v) || (v != 1 && v != 2))
          diag.error(rd.at(*l), "expected the gimbal actuator order 1 or 2 as value 1");
        else
          order = static_cast<int>(v);
        parseBandwidth(*l, rd, 1, w, o.gimbal.bandwidthHz);
        if (order == 2) {
          if (l->values.size() != 4 || !parseNumber(l->values[3], o.gimbal.damping))
            diag.error(rd.at(*l),
                       "expected the damping zeta as value 4 for a 2nd-order gimbal actuator");
        } else if (l->values.size() != 3 && order == 1) {
          diag.error(
              rd.at(*l),
              "expected 3 values (order, bandwidth, unit) for a 1st-order gimbal actuator, found " +
                  std::to_string(l->values.size()));
        }
        o.gimbal.order =
            order == 1 ? GimbalActuatorOptions::Order::First : GimbalActuatorOptions::Order::Second;
      }
    }
    if (const InpLine* l = rd.next("the throttle actuator bandwidth and unit")) {
      double hz = 0;
      if (rd.requireColon(*l, "the throttle actuator bandwidth and unit"))
        parseBandwidth(*l, rd, 0, o.throttle.bandwidth, hz);
    }
    if (const InpLine* l = rd.next("load-torque inputs (Yes/No)")) {
      std::string yn;
      if (rd.word(*l, 0, {"Yes", "No"}, yn, "load-torque inputs")) o.loadTorqueInputs = yn == "Yes";
    }
    extraLines(rd, ds);
    try {
      o.gimbal.validate();
      o.throttle.validate();
    } catch (const MaxqError& e) {
      diag.error(ds.titleWhere, e.message());
    }
    if (diag.errorCount() > before) return false;
    if (!inp) {
      diag.error(whereVehicle,
                 "a Combined actuator model needs the input file that holds the vehicle dataset");
      return false;
    }
    const Dataset* vds = inp->find(kFlightVehicleKeyword, vehicleTitle);
    if (!vds) {
      diag.error(whereVehicle, "no FLIGHT VEHICLE INPUT DATA dataset titled " +
                                   quotedName(vehicleTitle) + " in " + inp->path);
      return false;
    }
    VehicleData v;
    if (!parseVehicleDataset(*vds, v, diag, inp->selectedModalFile)) return false;
    try {
      out = buildActuatorSystem(v, o);
    } catch (const MaxqError& e) {
      report(diag, e, whereVehicle);
      return false;
    }
    return true;
  }

  const bool throttle = kind == "Throttle-1st-Order", second = kind == "Gimbal-2nd-Order";
  GimbalActuatorOptions g;
  g.order = second ? GimbalActuatorOptions::Order::Second : GimbalActuatorOptions::Order::First;
  ThrottleActuatorOptions t;
  if (const InpLine* l = rd.next(second ? "the bandwidth, unit and damping (e.g. 3.5 Hz 0.7)"
                                        : "the bandwidth and unit (e.g. 8 rad/s)")) {
    if (rd.requireColon(*l, "the bandwidth")) {
      double w = 0, hz = 0;
      const size_t want = second ? 3 : 2;
      if (l->values.size() != want)
        diag.error(rd.at(*l), "expected " + std::to_string(want) + " values (" +
                                  (second ? "bandwidth, unit, damping" : "bandwidth, unit") +
                                  ") after ':', found " + std::to_string(l->values.size()));
      else if (parseBandwidth(*l, rd, 0, w, hz)) {
        g.bandwidthHz = hz;
        t.bandwidth = w;
        if (second && (!parseNumber(l->values[2], g.damping) || !(g.damping > 0.0)))
          diag.error(rd.at(*l),
                     "damping zeta must be a number > 0, found " + quotedName(l->values[2]));
      }
    }
  }
  if (second) {
    if (const InpLine* l =
            rd.next("the nozzle inertia about the gimbal (slug-ft^2; 0 = no load-torque input)")) {
      std::vector<double> n;
      if (rd.numbers(*l, 1, n, "nozzle inertia about the gimbal")) {
        g.nozzleInertia = n[0];
        g.loadTorqueInput = n[0] > 0.0;
        if (n[0] < 0.0)
          diag.error(rd.at(*l), "nozzle inertia must be >= 0 slug-ft^2, found " + l->values[0]);
      }
    }
  }
  std::vector<int> engines;
  if (const InpLine* l = rd.next("the engine numbers (e.g. 1-9 or 4 5 6)"))
    parseEngineList(*l, rd, 100, engines, "the engine numbers");
  extraLines(rd, ds);
  if (diag.errorCount() > before) return false;
  try {
    out = throttle ? throttleActuatorBank(t, engines, ds.title)
                   : gimbalActuatorBank(g, engines, ds.title);
  } catch (const MaxqError& e) {
    report(diag, e, ds.titleWhere);
    return false;
  }
  return true;
}

bool processActuatorModelDataset(const Dataset& ds, RunContext& ctx) {
  StateSpace s;
  if (!buildActuatorModel(ds, ctx.inp, s, *ctx.diag)) return false;
  ctx.logLine("Actuator Model: " + ds.title + " (" + std::to_string(s.nstates()) + " states, " +
              std::to_string(s.ninputs()) + " inputs, " + std::to_string(s.noutputs()) +
              " outputs)");
  return ctx.saveSystem(std::move(s), ds.titleWhere);
}

}  // namespace maxq
