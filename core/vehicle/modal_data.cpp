#include "vehicle/modal_data.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/text.hpp"
#include "io/inp_file.hpp"

namespace maxq {

namespace {

// Size bounds: the shape table is n_modes x n_nodes 3-vector pairs.
constexpr int kMaxModes = 5000;
constexpr int kMaxNodes = 20000;
constexpr long kMaxShapes = 4000000;

// One value as a number; NaN and infinities get their own message.
bool toNumber(const std::string& tok, double& v, const SourceLocation& at, const std::string& what,
              Diagnostics& diag) {
  if (parseNumber(tok, v)) return true;
  const std::string l = lowerCopy(trimCopy(tok));
  if (l.find("nan") != std::string::npos || l.find("inf") != std::string::npos)
    diag.error(at, what + ": " + quotedName(tok) +
                       " is not a finite number (NaN and infinite values are not allowed)");
  else
    diag.error(at, what + ": expected a number, found " + quotedName(tok));
  return false;
}

bool toInteger(const std::string& tok, int& v, const SourceLocation& at, const std::string& what,
               Diagnostics& diag) {
  double d = 0;
  if (!toNumber(tok, d, at, what, diag)) return false;
  if (d != std::floor(d) || std::abs(d) > 1e9) {
    diag.error(at, what + ": expected an integer, found " + quotedName(tok));
    return false;
  }
  v = static_cast<int>(d);
  return true;
}

// Shared builder: adds modes, nodes and shapes with their checks; finish() checks completeness.
struct Builder {
  ModalData& out;
  Diagnostics& diag;
  std::map<int, int> modeAt, nodeAt;
  std::vector<std::pair<int, int>> shapeMode;  // (mode number, node id) per shape record
  struct Shape {
    int mode = 0, node = 0;
    Eigen::Vector3d phi = Eigen::Vector3d::Zero(), sigma = Eigen::Vector3d::Zero();
    SourceLocation where;
  };
  std::vector<Shape> shapes;

  void mode(int number, double omega, double zeta, double mass, const SourceLocation& at) {
    bool ok = true;
    if (modeAt.count(number)) {
      diag.error(at, "mode " + std::to_string(number) + " is defined twice (first at line " +
                         std::to_string(out.modes[modeAt[number]].where.line) + ")");
      return;
    }
    if (!(omega > 0.0))
      diag.error(at, "mode " + std::to_string(number) + ": frequency must be > 0, found " +
                         std::to_string(omega)),
          ok = false;
    if (!(zeta >= 0.0 && zeta < 1.0))
      diag.error(at, "mode " + std::to_string(number) + ": damping zeta must be in [0, 1), found " +
                         std::to_string(zeta)),
          ok = false;
    if (!(mass > 0.0))
      diag.error(at, "mode " + std::to_string(number) +
                         ": generalized mass must be > 0 slug, found " + std::to_string(mass)),
          ok = false;
    if (static_cast<int>(out.modes.size()) >= kMaxModes) {
      diag.error(at, "more than " + std::to_string(kMaxModes) + " modes");
      return;
    }
    (void)ok;
    modeAt[number] = static_cast<int>(out.modes.size());
    out.modes.push_back({number, omega, zeta, mass, at});
  }
  void node(int id, const std::string& name, const Eigen::Vector3d& loc, const SourceLocation& at) {
    if (nodeAt.count(id)) {
      diag.error(at, "node " + std::to_string(id) + " is defined twice (first at line " +
                         std::to_string(out.nodes[nodeAt[id]].where.line) + ")");
      return;
    }
    if (static_cast<int>(out.nodes.size()) >= kMaxNodes) {
      diag.error(at, "more than " + std::to_string(kMaxNodes) + " nodes");
      return;
    }
    nodeAt[id] = static_cast<int>(out.nodes.size());
    out.nodes.push_back({id, name, loc, at});
  }
  void shape(int mode, int node, const Eigen::Vector3d& phi, const Eigen::Vector3d& sigma,
             const SourceLocation& at) {
    if (static_cast<long>(shapes.size()) >= kMaxShapes) {
      if (static_cast<long>(shapes.size()) == kMaxShapes)
        diag.error(at, "more than " + std::to_string(kMaxShapes) + " shape records");
      shapes.push_back({});
      return;
    }
    shapes.push_back({mode, node, phi, sigma, at});
  }
  bool finish(const SourceLocation& fileAt) {
    const int before = diag.errorCount();
    const size_t nm = out.modes.size(), nn = out.nodes.size();
    if (nm == 0) diag.error(fileAt, "the modal data define no mode");
    if (nn == 0) diag.error(fileAt, "the modal data define no node");
    if (static_cast<long>(nm) * static_cast<long>(nn) > kMaxShapes) {
      diag.error(fileAt, std::to_string(nm) + " modes x " + std::to_string(nn) + " nodes exceed " +
                             std::to_string(kMaxShapes) + " shapes");
      return false;
    }
    out.phi.assign(nm, std::vector<Eigen::Vector3d>(nn, Eigen::Vector3d::Zero()));
    out.sigma = out.phi;
    std::vector<std::vector<int>> lineOf(nm, std::vector<int>(nn, 0));
    for (const Shape& s : shapes) {
      if (!s.where.known()) continue;
      auto mi = modeAt.find(s.mode);
      auto ni = nodeAt.find(s.node);
      if (mi == modeAt.end()) {
        diag.error(s.where, "shape of mode " + std::to_string(s.mode) +
                                ", which is not defined (no mode line with that number)");
        continue;
      }
      if (ni == nodeAt.end()) {
        diag.error(s.where, "shape at node " + std::to_string(s.node) +
                                ", which is not defined (no node line with that id)");
        continue;
      }
      int& l = lineOf[mi->second][ni->second];
      if (l) {
        diag.error(s.where, "shape of mode " + std::to_string(s.mode) + " at node " +
                                std::to_string(s.node) + " is given twice (first at line " +
                                std::to_string(l) + ")");
        continue;
      }
      l = s.where.line;
      out.phi[mi->second][ni->second] = s.phi;
      out.sigma[mi->second][ni->second] = s.sigma;
    }
    if (diag.errorCount() == before) {
      int missing = 0;
      for (size_t i = 0; i < nm; ++i)
        for (size_t k = 0; k < nn; ++k)
          if (!lineOf[i][k] && missing++ < 5)
            diag.error(out.modes[i].where,
                       "mode " + std::to_string(out.modes[i].number) + " has no shape at node " +
                           std::to_string(out.nodes[k].id) + " (" + out.nodes[k].name + ")");
      if (missing > 5)
        diag.error(
            fileAt,
            std::to_string(missing) +
                " (mode, node) shapes are missing in all (every mode needs a shape at every node)");
    }
    return diag.errorCount() == before;
  }
};

}  // namespace

int ModalData::nodeIndex(int id) const {
  for (size_t k = 0; k < nodes.size(); ++k)
    if (nodes[k].id == id) return static_cast<int>(k);
  return -1;
}

int ModalData::modeIndex(int number) const {
  for (size_t k = 0; k < modes.size(); ++k)
    if (modes[k].number == number) return static_cast<int>(k);
  return -1;
}

bool parseModalText(const std::string& text, const std::string& fileName, ModalData& out,
                    Diagnostics& diag) {
  const int before = diag.errorCount();
  out = ModalData{};
  out.path = fileName;
  InpFile f = parseInpText(text, fileName, diag);
  if (diag.errorCount() > before) return false;
  const Dataset* ds = nullptr;
  for (const Dataset& d : f.datasets) {
    if (d.keyword == kModalDataKeyword) {
      if (ds) {
        diag.error(d.where,
                   "a modal-data file holds one MODAL DATA dataset (the first is at line " +
                       std::to_string(ds->where.line) + ")");
        return false;
      }
      ds = &d;
    } else {
      diag.error(d.where, "unexpected dataset " + quotedName(d.keyword) +
                              " in a modal-data file (expected MODAL DATA ......)");
    }
  }
  if (!ds) {
    diag.error({fileName, 1}, "no 'MODAL DATA ......' dataset in the modal-data file");
    return false;
  }
  out.title = ds->title;
  DatasetReader rd(*ds, diag);
  Builder b{out, diag, {}, {}, {}, {}};
  double toRad = 2.0 * M_PI;
  if (const InpLine* l = rd.next("the frequency unit (Hz or rad/s)")) {
    std::string u;
    if (rd.word(*l, 0, {"Hz", "rad/s", "rad/sec"}, u, "the frequency unit"))
      toRad = equalsIgnoreCase(u, "Hz") ? 2.0 * M_PI : 1.0;
  }
  int nModes = -1, nNodes = -1;
  SourceLocation whereModes, whereNodes;
  if (const InpLine* l = rd.next("the number of modes")) {
    whereModes = rd.at(*l);
    if (!rd.integer(*l, nModes, "the number of modes", 1, kMaxModes)) nModes = -1;
  }
  if (const InpLine* l = rd.next("the number of nodes")) {
    whereNodes = rd.at(*l);
    if (!rd.integer(*l, nNodes, "the number of nodes", 1, kMaxNodes)) nNodes = -1;
  }
  if (diag.errorCount() > before) return false;
  int modeLines = 0, nodeLines = 0;
  while (!rd.atEnd()) {
    const InpLine* l = rd.next("a Mode, Node or Shape line");
    const SourceLocation at = rd.at(*l);
    if (!l->hasColon) {
      diag.error(
          at,
          "expected 'Mode ... : number frequency damping mass', 'Node ... : id name X Y Z' or "
          "'Shape ... : mode node phi_x phi_y phi_z sigma_x sigma_y sigma_z', found " +
              quotedName(trimCopy(l->text)));
      continue;
    }
    std::istringstream ls(l->label);
    std::string first;
    ls >> first;
    const std::string kind = lowerCopy(first);
    const auto& v = l->values;
    auto need = [&](size_t n, const std::string& what) {
      if (v.size() == n) return true;
      diag.error(at, "expected " + std::to_string(n) + " values (" + what + ") after ':', found " +
                         std::to_string(v.size()));
      return false;
    };
    if (kind == "mode") {
      ++modeLines;
      if (!need(4, "mode number, frequency, damping zeta, generalized mass")) continue;
      int num = 0;
      double w = 0, z = 0, m = 0;
      if (!toInteger(v[0], num, at, "mode number", diag) ||
          !toNumber(v[1], w, at, "mode frequency", diag) ||
          !toNumber(v[2], z, at, "mode damping", diag) ||
          !toNumber(v[3], m, at, "generalized mass", diag))
        continue;
      b.mode(num, w * toRad, z, m, at);
    } else if (kind == "node") {
      ++nodeLines;
      if (!need(5, "node id, name, X Y Z (ft)")) continue;
      int id = 0;
      double x = 0, y = 0, z = 0;
      if (!toInteger(v[0], id, at, "node id", diag) || !toNumber(v[2], x, at, "node X", diag) ||
          !toNumber(v[3], y, at, "node Y", diag) || !toNumber(v[4], z, at, "node Z", diag))
        continue;
      b.node(id, v[1], {x, y, z}, at);
    } else if (kind == "shape") {
      if (!need(8, "mode number, node id, phi_x phi_y phi_z (ft), sigma_x sigma_y sigma_z (rad)"))
        continue;
      int mode = 0, node = 0;
      double s[6];
      bool ok = toInteger(v[0], mode, at, "shape mode number", diag) &&
                toInteger(v[1], node, at, "shape node id", diag);
      for (int k = 0; k < 6 && ok; ++k)
        ok = toNumber(v[2 + k], s[k], at, "shape value " + std::to_string(k + 1), diag);
      if (!ok) continue;
      b.shape(mode, node, {s[0], s[1], s[2]}, {s[3], s[4], s[5]}, at);
    } else {
      diag.error(at, "unknown line " + quotedName(l->label) +
                         " (a modal-data line starts with Mode, Node or Shape)");
    }
  }
  if (nModes >= 0 && modeLines != nModes)
    diag.error(whereModes, "the number of modes is " + std::to_string(nModes) +
                               ", but the file has " + std::to_string(modeLines) + " Mode line(s)");
  if (nNodes >= 0 && nodeLines != nNodes)
    diag.error(whereNodes, "the number of nodes is " + std::to_string(nNodes) +
                               ", but the file has " + std::to_string(nodeLines) + " Node line(s)");
  if (diag.errorCount() > before) return false;
  return b.finish(ds->where);
}

bool parseModalCsv(const std::string& text, const std::string& fileName, ModalData& out,
                   Diagnostics& diag) {
  const int before = diag.errorCount();
  out = ModalData{};
  out.path = fileName;
  out.title = std::filesystem::path(fileName).filename().string();
  Builder b{out, diag, {}, {}, {}, {}};
  std::istringstream is(text);
  std::string line;
  int lineNo = 0;
  while (std::getline(is, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string t = trimCopy(line);
    if (t.empty() || t[0] == '#') continue;
    const SourceLocation at{fileName, lineNo};
    std::vector<std::string> f;
    std::string cell;
    std::istringstream ls(t);
    while (std::getline(ls, cell, ',')) f.push_back(trimCopy(cell));
    if (!t.empty() && t.back() == ',') f.push_back("");
    const std::string kind = upperCopy(f[0]);
    auto need = [&](size_t n, const std::string& what) {
      if (f.size() == n + 1) return true;
      diag.error(at, kind + " record: expected " + std::to_string(n) + " fields (" + what +
                         ") after '" + f[0] + "', found " + std::to_string(f.size() - 1));
      return false;
    };
    if (kind == "MODE") {
      if (!need(4, "number, frequency_hz, damping, generalized_mass")) continue;
      int num = 0;
      double w = 0, z = 0, m = 0;
      if (!toInteger(f[1], num, at, "mode number", diag) ||
          !toNumber(f[2], w, at, "mode frequency", diag) ||
          !toNumber(f[3], z, at, "mode damping", diag) ||
          !toNumber(f[4], m, at, "generalized mass", diag))
        continue;
      b.mode(num, 2.0 * M_PI * w, z, m, at);
    } else if (kind == "NODE") {
      if (!need(5, "id, name, x, y, z")) continue;
      int id = 0;
      double x = 0, y = 0, z = 0;
      if (!toInteger(f[1], id, at, "node id", diag) || !toNumber(f[3], x, at, "node x", diag) ||
          !toNumber(f[4], y, at, "node y", diag) || !toNumber(f[5], z, at, "node z", diag))
        continue;
      if (f[2].empty()) diag.error(at, "NODE record: empty node name");
      b.node(id, f[2], {x, y, z}, at);
    } else if (kind == "SHAPE") {
      if (!need(8, "mode, node, phi_x, phi_y, phi_z, sigma_x, sigma_y, sigma_z")) continue;
      int mode = 0, node = 0;
      double s[6];
      bool ok = toInteger(f[1], mode, at, "shape mode number", diag) &&
                toInteger(f[2], node, at, "shape node id", diag);
      for (int k = 0; k < 6 && ok; ++k)
        ok = toNumber(f[3 + k], s[k], at, "shape value " + std::to_string(k + 1), diag);
      if (!ok) continue;
      b.shape(mode, node, {s[0], s[1], s[2]}, {s[3], s[4], s[5]}, at);
    } else {
      diag.error(at, "unknown record " + quotedName(f[0]) +
                         " (expected MODE, NODE or SHAPE, or a '#' comment)");
    }
  }
  if (diag.errorCount() > before) return false;
  return b.finish({fileName, 1});
}

bool readModalFile(const std::string& path, const SourceLocation& requestedAt, ModalData& out,
                   Diagnostics& diag) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    diag.error(requestedAt,
               "modal-data file " + quotedName(path) + " does not exist (or is not a file)");
    return false;
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size > 512u * 1024u * 1024u) {
    diag.error(requestedAt, "modal-data file " + quotedName(path) + " cannot be read" +
                                (ec ? "" : " (larger than 512 MB)"));
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    diag.error(requestedAt, "cannot open modal-data file " + quotedName(path));
    return false;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string ext = std::filesystem::path(path).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".csv" ? parseModalCsv(ss.str(), path, out, diag)
                       : parseModalText(ss.str(), path, out, diag);
}

std::string modalText(const ModalData& d) {
  std::ostringstream os;
  os.precision(10);
  os << "MODAL DATA ......\n" << (d.title.empty() ? std::string("Modal data") : d.title) << "\n";
  os << "Frequency Unit (Hz or rad/s)                        : rad/s\n";
  os << "Number of Modes                                     : " << d.modes.size() << "\n";
  os << "Number of Nodes                                     : " << d.nodes.size() << "\n";
  for (const auto& m : d.modes)
    os << "Mode  Number, Frequency, Damping, Generalized Mass  : " << m.number << "  " << m.omega
       << "  " << m.damping << "  " << m.genMass << "\n";
  for (const auto& n : d.nodes)
    os << "Node  Id, Name, X Y Z (ft)                          : " << n.id << "  " << n.name << "  "
       << n.location.x() << "  " << n.location.y() << "  " << n.location.z() << "\n";
  for (size_t i = 0; i < d.modes.size(); ++i)
    for (size_t k = 0; k < d.nodes.size(); ++k) {
      const auto& p = d.phi[i][k];
      const auto& s = d.sigma[i][k];
      os << "Shape Mode, Node, phi xyz, sigma xyz               : " << d.modes[i].number << "  "
         << d.nodes[k].id << "  " << p.x() << " " << p.y() << " " << p.z() << "  " << s.x() << " "
         << s.y() << " " << s.z() << "\n";
    }
  os << "--------------------------------------------------------------------------------\n";
  return os.str();
}

}  // namespace maxq
