#include "vehicle/mixing_logic.hpp"

#include "common/option_check.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "common/text.hpp"
#include "vehicle/vehicle_model.hpp"

namespace maxq {

namespace {
int directionRow(MixingDirection d) {  // row in the 6-row effectiveness matrices
  return static_cast<int>(d);
}
}  // namespace

const char* directionName(MixingDirection d) {
  switch (d) {
    case MixingDirection::Roll: return "Roll";
    case MixingDirection::Pitch: return "Pitch";
    case MixingDirection::Yaw: return "Yaw";
    case MixingDirection::Ax: return "Ax";
    case MixingDirection::Ay: return "Ay";
    case MixingDirection::Az: return "Az";
  }
  return "?";
}

std::optional<MixingDirection> parseDirection(const std::string& word) {
  const std::string w = lowerCopy(word);
  if (w == "roll" || w == "pdot") return MixingDirection::Roll;
  if (w == "pitch" || w == "qdot") return MixingDirection::Pitch;
  if (w == "yaw" || w == "rdot") return MixingDirection::Yaw;
  if (w == "ax") return MixingDirection::Ax;
  if (w == "ay") return MixingDirection::Ay;
  if (w == "az") return MixingDirection::Az;
  return std::nullopt;
}

void MixingOptions::validate() const {
  MAXQ_CHECK_OPTION(!directions.empty(), MixingOptions, directions,
                    "must hold at least one direction");
  for (size_t i = 0; i < directions.size(); ++i)
    for (size_t j = i + 1; j < directions.size(); ++j)
      if (directions[i] == directions[j])
        throwOptionError("MixingOptions", ("directions[" + std::to_string(j) + "]").c_str(),
                         optionValueText(std::string(directionName(directions[j]))),
                         "each direction at most once");
  MAXQ_CHECK_OPTION(rankTolerance > 0.0 && rankTolerance < 1.0, MixingOptions, rankTolerance,
                    "must be > 0 and < 1");
  MAXQ_CHECK_OPTION(!matrixName.empty(), MixingOptions, matrixName, "must be a non-empty name");
}

Eigen::VectorXd effectorAuthority(const VehicleData& v, const MixingOptions& opt) {
  for (int e : opt.failedEngines)
    if (e < 1 || e > static_cast<int>(v.engines.size()))
      throw MaxqError("mixing logic '" + opt.matrixName + "': failed engine " + std::to_string(e) +
                      " is out of range: vehicle '" + v.title + "' has engines 1.." +
                      std::to_string(v.engines.size()));
  auto isDead = [&](int index) {
    if (opt.zeroFailedEngines && v.engines[index].failed()) return true;
    return std::find(opt.failedEngines.begin(), opt.failedEngines.end(), index + 1) !=
           opt.failedEngines.end();
  };
  const double d2r = M_PI / 180.0;
  const auto gim = v.gimbalingEngines(), thr = v.throttlingEngines();
  const int ng = static_cast<int>(gim.size());
  Eigen::VectorXd uMax = Eigen::VectorXd::Zero(2 * ng + static_cast<int>(thr.size()));
  for (int k = 0; k < ng; ++k) {
    const Engine& e = v.engines[gim[k]];
    const bool dead = isDead(gim[k]);
    uMax(k) = dead ? 0.0 : e.maxPitchDeg * d2r;
    uMax(ng + k) = dead ? 0.0 : e.maxYawDeg * d2r;
  }
  for (size_t k = 0; k < thr.size(); ++k) {
    const Engine& e = v.engines[thr[k]];
    double u = 0.0;
    if (e.thrustNominal > 0.0) {
      const double up = e.thrustMax - e.thrustNominal;
      u = (opt.throttleRange == ThrottleRange::MinOfUpAndDown ? std::min(up, e.thrustNominal)
                                                              : up) /
          e.thrustNominal;
    }
    if (isDead(thr[k])) u = 0.0;
    uMax(2 * ng + static_cast<int>(k)) = std::max(0.0, u);
  }
  return uMax;
}

Eigen::MatrixXd weightedPseudoInverse(const Eigen::MatrixXd& Bc, const Eigen::VectorXd& uMax,
                                      Eigen::VectorXd* singular) {
  const Eigen::MatrixXd BS = Bc * uMax.asDiagonal();
  const Eigen::VectorXd rowNorm = BS.rowwise().norm();
  const Eigen::MatrixXd Nmat = rowNorm.cwiseInverse().asDiagonal() * BS;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Nmat, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  if (singular) *singular = sv;
  // N^+ = V Sigma^-1 U^T;  K = S N^+ diag(1/rowNorm).
  const Eigen::MatrixXd Npinv =
      svd.matrixV() * sv.cwiseInverse().asDiagonal() * svd.matrixU().transpose();
  return uMax.asDiagonal() * Npinv * rowNorm.cwiseInverse().asDiagonal();
}

MixingLogic computeMixingLogic(const VehicleData& v, const MixingOptions& opt) {
  opt.validate();

  for (int e : opt.failedEngines)
    if (e < 1 || e > static_cast<int>(v.engines.size()))
      throw MaxqError("mixing logic '" + opt.matrixName + "': failed engine " + std::to_string(e) +
                      " is out of range: vehicle '" + v.title + "' has engines 1.." +
                      std::to_string(v.engines.size()));
  const VehicleDescriptor desc = buildVehicleDescriptor(v);  // throws on input errors
  const StateSpace model = descriptorToStateSpace(desc, v.title);
  const int nu = desc.numEffectors;
  const int nd = static_cast<int>(opt.directions.size());

  MixingLogic out;
  out.name = opt.matrixName;
  out.vehicleTitle = v.title;
  out.directions = opt.directions;
  for (int j = 0; j < nu; ++j) {
    const Signal& s = desc.inputs[j];
    out.effectorInputs.push_back(s.name);
    const auto us = s.name.find('_');
    out.rows.push_back({s.name.substr(0, us) + "c" + s.name.substr(us), s.unit});
  }
  for (MixingDirection d : opt.directions) {
    switch (d) {
      case MixingDirection::Roll: out.cols.push_back({"pdot_cmd", "rad/s^2"}); break;
      case MixingDirection::Pitch: out.cols.push_back({"qdot_cmd", "rad/s^2"}); break;
      case MixingDirection::Yaw: out.cols.push_back({"rdot_cmd", "rad/s^2"}); break;
      case MixingDirection::Ax: out.cols.push_back({"Ax_cmd", "ft/s^2"}); break;
      case MixingDirection::Ay: out.cols.push_back({"Ay_cmd", "ft/s^2"}); break;
      case MixingDirection::Az: out.cols.push_back({"Az_cmd", "ft/s^2"}); break;
    }
  }

  // Authority per effector column, in model input order (dp..., dy..., thr...).
  out.uMax = effectorAuthority(v, opt);

  const Eigen::MatrixXd rigid = rigidEffectiveness(v);  // 6 x nu
  const Eigen::MatrixXd modelEff = modelEffectiveness(desc, model);
  out.effectiveness.resize(nd, nu);
  Eigen::MatrixXd modelRows(nd, nu);
  for (int i = 0; i < nd; ++i) {
    out.effectiveness.row(i) = rigid.row(directionRow(opt.directions[i]));
    modelRows.row(i) = modelEff.row(directionRow(opt.directions[i]));
  }

  // B_c S, rows normalized so directions of different units compare.
  const Eigen::MatrixXd BS = out.effectiveness * out.uMax.asDiagonal();
  Eigen::VectorXd rowNorm = BS.rowwise().norm();
  const double maxNorm = std::max(rowNorm.maxCoeff(), 0.0);
  for (int i = 0; i < nd; ++i) {
    // A row far below the others in its own units: compare with the same row of B_c unweighted
    // (what the effectors could do if every limit were 1).
    const double scale = out.effectiveness.row(i).norm();
    if (!(rowNorm(i) > 1e-12 * scale) || !(rowNorm(i) > 0.0) || !(maxNorm > 0.0)) {
      std::ostringstream os;
      os << "mixing logic '" << opt.matrixName << "' for vehicle '" << v.title << "': direction "
         << directionName(opt.directions[i]) << " cannot be reached by the effectors (no working "
         << "engine produces "
         << (directionRow(opt.directions[i]) < 3 ? "an angular acceleration" : "a force")
         << " in that direction)";
      throw MaxqError(os.str(), v.whereTitle);
    }
  }
  const Eigen::MatrixXd Nmat = rowNorm.cwiseInverse().asDiagonal() * BS;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Nmat, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  const double smax = sv(0), smin = sv(nd - 1);
  if (!(smin > opt.rankTolerance * smax)) {
    // The demand direction the effectors cannot produce: the left singular vector of sigma_min.
    const Eigen::VectorXd uvec = svd.matrixU().col(nd - 1);
    std::ostringstream os;
    os << "mixing logic '" << opt.matrixName << "' for vehicle '" << v.title << "': ";
    std::vector<int> involved;
    for (int i = 0; i < nd; ++i)
      if (std::abs(uvec(i)) > 0.1) involved.push_back(i);
    if (involved.size() == 1)
      os << "direction " << directionName(opt.directions[involved[0]])
         << " cannot be reached independently";
    else {
      os << "directions";
      for (int i : involved) os << ' ' << directionName(opt.directions[i]);
      os << " cannot be controlled independently (e.g. direction "
         << directionName(opt.directions[involved[0]]) << ")";
    }
    os << " by the working effectors: sigma_min/sigma_max = " << smin / smax << " < "
       << opt.rankTolerance;
    throw MaxqError(os.str(), v.whereTitle);
  }
  out.conditionNumber = smax / smin;
  out.K = weightedPseudoInverse(out.effectiveness, out.uMax);
  out.check = modelRows * out.K;
  return out;
}

StateSpace MixingLogic::toStateSpace() const {
  StateSpace s = staticGain(K, name);
  s.inputs = cols;
  s.outputs = rows;
  s.validate();
  return s;
}

NamedMatrix MixingLogic::toNamedMatrix() const {
  NamedMatrix m;
  m.name = name;
  std::ostringstream os;
  os << "Mixing logic for '" << vehicleTitle << "': rows = actuator commands, columns =";
  for (auto d : directions) os << ' ' << directionName(d);
  os << " acceleration demands";
  m.description = os.str();
  m.value = K;
  for (const auto& r : rows) m.rowNames.push_back(r.name);
  for (const auto& c : cols) m.colNames.push_back(c.name);
  return m;
}

}  // namespace maxq
