#include "vehicle/flex_modes.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numeric>
#include <sstream>

#include "common/json.hpp"
#include "vehicle/vehicle_model.hpp"

namespace maxq {

namespace {
std::string num(double v, int prec = 6) {
  std::ostringstream os;
  os << std::setprecision(prec) << v;
  return os.str();
}
}  // namespace

bool resolveFlexModes(VehicleData& v, const ModalData& data, Diagnostics& diag) {
  const int before = diag.errorCount();
  FlexData& fx = v.flex;
  auto nodeOf = [&](int id, const SourceLocation& at, const std::string& what) {
    const int k = data.nodeIndex(id);
    if (k < 0) {
      std::string known;
      for (size_t i = 0; i < data.nodes.size() && i < 40; ++i)
        known += (i ? " " : "") + std::to_string(data.nodes[i].id);
      diag.error(at, what + ": node " + std::to_string(id) + " does not exist in the modal data " +
                         data.path + " (its nodes: " + known +
                         (data.nodes.size() > 40 ? " ..." : "") + ")");
    }
    return k;
  };
  if (fx.gimbalNodes.size() != v.engines.size())
    diag.error(fx.whereGimbals, "expected one gimbal node per engine (" +
                                    std::to_string(v.engines.size()) + "), found " +
                                    std::to_string(fx.gimbalNodes.size()));
  if (fx.tankNodes.size() != v.tanks.size())
    diag.error(fx.whereTanks, "expected one node per slosh tank (" +
                                  std::to_string(v.tanks.size()) + "), found " +
                                  std::to_string(fx.tankNodes.size()));
  if (diag.errorCount() > before) return false;
  std::vector<int> g, t;
  for (size_t k = 0; k < fx.gimbalNodes.size(); ++k)
    g.push_back(
        nodeOf(fx.gimbalNodes[k], fx.whereGimbals, "gimbal of engine " + std::to_string(k + 1)));
  for (size_t k = 0; k < fx.tankNodes.size(); ++k)
    t.push_back(nodeOf(fx.tankNodes[k], fx.whereTanks, "slosh tank " + std::to_string(k + 1)));
  const int gy = nodeOf(fx.gyroNode, fx.whereSensors, "gyro");
  const int at = nodeOf(fx.attitudeNode, fx.whereSensors, "attitude sensor");
  const int ac = nodeOf(fx.accelNode, fx.whereSensors, "accelerometer");
  if (diag.errorCount() > before) return false;
  fx.candidates.clear();
  for (size_t i = 0; i < data.modes.size(); ++i) {
    FlexMode m;
    const ModalMode& md = data.modes[i];
    m.number = md.number;
    m.omega = md.omega;
    m.damping = md.damping;
    m.genMass = md.genMass;
    m.where = md.where;
    for (int k : g) {
      m.phiGimbal.push_back(data.phi[i][k]);
      m.sigmaGimbal.push_back(data.sigma[i][k]);
    }
    for (int k : t) m.phiTank.push_back(data.phi[i][k]);
    m.sigmaGyro = data.sigma[i][gy];
    m.sigmaAttitude = data.sigma[i][at];
    m.phiAccel = data.phi[i][ac];
    m.sigmaAccel = data.sigma[i][ac];
    fx.candidates.push_back(std::move(m));
  }
  return true;
}

std::vector<ModeRank> rankFlexModes(const VehicleData& v, const std::vector<FlexMode>& modes) {
  std::vector<ModeRank> out;
  const double Ax = v.flight.Ax, V = v.flight.velocity;
  const Eigen::Vector3d xhat = Eigen::Vector3d::UnitX();
  for (const FlexMode& m : modes) {
    // Generalized force per unit input of every effector, as in the model's B columns.
    std::vector<double> b;
    for (size_t k = 0; k < v.engines.size() && k < m.phiGimbal.size(); ++k) {
      const Engine& e = v.engines[k];
      const EngineAxes a = engineAxes(e);
      const double T = e.thrustNominal, mel = e.nozzleMass * e.cgToGimbal;
      if (e.gimbaling)
        for (const Eigen::Vector3d& ax : {a.ep, a.ey}) {
          const Eigen::Vector3d f = ax.cross(a.d);
          double bk = m.phiGimbal[k].dot(T * f);
          if (v.options.nozzleMassMoment) bk += m.sigmaGimbal[k].dot(mel * Ax * f.cross(xhat));
          b.push_back(bk);
        }
      if (e.throttling) b.push_back(m.phiGimbal[k].dot(T * a.d));
    }
    double bn = 0.0;
    for (double x : b) bn += x * x;
    bn = std::sqrt(bn);
    ModeRank r;
    r.number = m.number;
    r.omega = m.omega;
    r.damping = m.damping;
    r.genMass = m.genMass;
    const double w = m.omega;
    r.inputGain = bn / m.genMass;
    const Eigen::Vector2d cA(-w * w * m.phiAccel.z() + Ax * m.sigmaAccel.y(),
                             -w * w * m.phiAccel.y() - Ax * m.sigmaAccel.z());
    const double peak = 2.0 * m.damping;  // |j 2 zeta w^2| / w^2
    r.gyroGain = m.sigmaGyro.norm() * w * r.inputGain / (peak * w * w);
    r.accelGain = cA.norm() * r.inputGain / (peak * w * w);
    if (bn == 0.0) r.gyroGain = r.accelGain = 0.0;  // 0/0 with zeta = 0: an unexcited mode
    r.score = r.gyroGain + r.accelGain / V;
    out.push_back(r);
  }
  std::vector<size_t> order(out.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return out[a].score > out[b].score; });
  for (size_t k = 0; k < order.size(); ++k) out[order[k]].rank = static_cast<int>(k) + 1;
  return out;
}

bool selectFlexModes(VehicleData& v, Diagnostics& diag) {
  FlexData& fx = v.flex;
  const ModeSelection& s = fx.selection;
  std::vector<char> keep(fx.candidates.size(), 0);
  bool ok = true;
  switch (s.kind) {
    case ModeSelection::Kind::All: std::fill(keep.begin(), keep.end(), 1); break;
    case ModeSelection::Kind::List:
      for (int n : s.list) {
        bool found = false;
        for (size_t i = 0; i < fx.candidates.size(); ++i)
          if (fx.candidates[i].number == n) keep[i] = 1, found = true;
        if (!found) {
          diag.error(s.where, "mode " + std::to_string(n) +
                                  " is selected but the modal data have no mode " +
                                  std::to_string(n));
          ok = false;
        }
      }
      break;
    case ModeSelection::Kind::Band:
      for (size_t i = 0; i < fx.candidates.size(); ++i)
        keep[i] = fx.candidates[i].omega >= s.omegaMin && fx.candidates[i].omega <= s.omegaMax;
      break;
    case ModeSelection::Kind::Largest: {
      const std::vector<ModeRank> r = rankFlexModes(v, fx.candidates);
      for (size_t i = 0; i < r.size(); ++i) keep[i] = r[i].rank <= s.count && r[i].score > 0.0;
      break;
    }
  }
  fx.modes.clear();
  for (size_t i = 0; i < keep.size(); ++i)
    if (keep[i]) fx.modes.push_back(fx.candidates[i]);
  if (ok && fx.modes.empty()) {
    diag.error(s.where,
               "the mode selection '" + selectionText(s) + "' picks no mode (the modal data have " +
                   std::to_string(fx.candidates.size()) + " modes" +
                   (s.kind == ModeSelection::Kind::Largest ? ", none excited by the engines" : "") +
                   ")");
    ok = false;
  }
  return ok;
}

std::string modalDataText(const VehicleData& v) {
  const FlexData& fx = v.flex;
  std::ostringstream os;
  os << "Modal data " << fx.modalFile << " of " << v.title << ": " << fx.candidates.size()
     << " modes, " << fx.modes.size() << " selected (" << selectionText(fx.selection) << ")\n";
  os << "  mode   freq(Hz)     zeta     gen.mass  selected\n";
  for (const FlexMode& m : fx.candidates) {
    bool sel = false;
    for (const FlexMode& k : fx.modes) sel = sel || k.number == m.number;
    os << std::setw(6) << m.number << std::fixed << std::setprecision(4) << std::setw(11)
       << m.omega / (2 * M_PI) << std::setw(9) << m.damping << std::setprecision(1) << std::setw(13)
       << m.genMass << std::setw(10) << (sel ? "yes" : "-") << std::defaultfloat << "\n";
  }
  auto v3 = [](const Eigen::Vector3d& x) {
    std::ostringstream o;
    o << std::scientific << std::setprecision(3) << std::setw(11) << x.x() << std::setw(11) << x.y()
      << std::setw(11) << x.z();
    return o.str();
  };
  for (const FlexMode& m : fx.candidates) {
    os << "\nmode " << m.number << " (" << num(m.omega / (2 * M_PI), 5)
       << " Hz): point, node, phi x y z (ft), sigma x y z (rad)\n";
    for (size_t k = 0; k < m.phiGimbal.size() && k < fx.gimbalNodes.size(); ++k)
      os << "  gimbal " << std::setw(2) << k + 1 << "  " << std::setw(6) << fx.gimbalNodes[k]
         << v3(m.phiGimbal[k]) << " " << v3(m.sigmaGimbal[k]) << "\n";
    for (size_t k = 0; k < m.phiTank.size() && k < fx.tankNodes.size(); ++k)
      os << "  tank   " << std::setw(2) << k + 1 << "  " << std::setw(6) << fx.tankNodes[k]
         << v3(m.phiTank[k]) << "\n";
    os << "  gyro        " << std::setw(6) << fx.gyroNode << std::string(33, ' ') << " "
       << v3(m.sigmaGyro) << "\n";
    os << "  attitude    " << std::setw(6) << fx.attitudeNode << std::string(33, ' ') << " "
       << v3(m.sigmaAttitude) << "\n";
    os << "  accel       " << std::setw(6) << fx.accelNode << v3(m.phiAccel) << " "
       << v3(m.sigmaAccel) << "\n";
  }
  return os.str();
}

std::string selectionText(const ModeSelection& s) {
  std::ostringstream os;
  switch (s.kind) {
    case ModeSelection::Kind::All: os << "All"; break;
    case ModeSelection::Kind::List:
      os << "List";
      for (int n : s.list) os << " " << n;
      break;
    case ModeSelection::Kind::Band:
      os << "Band " << num(s.omegaMin / (2 * M_PI), 8) << " " << num(s.omegaMax / (2 * M_PI), 8)
         << " Hz";
      break;
    case ModeSelection::Kind::Largest: os << "Largest " << s.count; break;
  }
  return os.str();
}

std::string modeRankingTable(const VehicleData& v, const std::vector<ModeRank>& ranks) {
  std::ostringstream os;
  os << "Flex mode ranking: " << v.title << "\n";
  os << "modal gain at each mode's peak s = j w, mode alone: gyro |sigma(R)||b|/(2 zeta w M) (rad/s per unit input),\n"
        "accelerometer |c_A||b|/(2 zeta w^2 M) (ft/s^2 per unit input), score = gyro + accel / V0\n";
  os << "  rank  mode   freq(Hz)    zeta      gen.mass     gyro gain    accel gain        score  selected\n";
  std::vector<const ModeRank*> order;
  for (const auto& r : ranks) order.push_back(&r);
  std::sort(order.begin(), order.end(),
            [](const ModeRank* a, const ModeRank* b) { return a->rank < b->rank; });
  for (const ModeRank* r : order) {
    os << std::setw(6) << r->rank << std::setw(6) << r->number << std::setw(11) << std::fixed
       << std::setprecision(4) << r->omega / (2 * M_PI) << std::setw(8) << std::setprecision(4)
       << r->damping << std::setw(14) << std::setprecision(1) << r->genMass << std::scientific
       << std::setprecision(4) << std::setw(13) << r->gyroGain << std::setw(14) << r->accelGain
       << std::setw(13) << r->score << std::setw(10) << (r->selected ? "yes" : "-")
       << std::defaultfloat << "\n";
  }
  return os.str();
}

std::string modeRankingJson(const VehicleData& v, const std::vector<ModeRank>& ranks) {
  JsonWriter j;
  j.beginObject();
  j.key("vehicle").value(v.title);
  j.key("modal_file").value(v.flex.modalFile);
  j.key("selection").value(selectionText(v.flex.selection));
  j.key("modes").beginArray();
  for (const auto& r : ranks) {
    j.beginObject();
    j.key("mode").value(r.number);
    j.key("rank").value(r.rank);
    j.key("freq_hz").value(r.omega / (2 * M_PI));
    j.key("damping").value(r.damping);
    j.key("generalized_mass").value(r.genMass);
    j.key("gyro_gain").value(r.gyroGain);
    j.key("accel_gain").value(r.accelGain);
    j.key("score").value(r.score);
    j.key("selected").value(r.selected);
    j.endObject();
  }
  j.endArray();
  j.endObject();
  return j.str();
}

}  // namespace maxq
