#include "vehicle/actuators.hpp"

#include "common/option_check.hpp"

#include <cmath>
#include <sstream>

namespace maxq {

namespace {

enum class Kind { Gimbal2, Gimbal1, Throttle1 };

struct Channel {
  Kind kind;
  std::string tag;  // "p_1", "y_1" (gimbal) or "4" (throttle)
  double w = 0.0;   // rad/s
  double zeta = 0.0;
  double inertia = 0.0;  // slug-ft^2; > 0 with loadTorque
  bool loadTorque = false;
};

// Assembles a block-diagonal bank. Input order: all commands, then all load torques.
// Output order: all deflections (gimbal channels, then throttles would be mixed), so the caller
// gives the channel order; deflection/throttle outputs come first in channel order, except that
// gimbal accelerations are inserted after the last gimbal deflection output.
StateSpace assemble(const std::vector<Channel>& ch, const std::string& title) {
  int n = 0, nCmd = 0, nTl = 0, nAcc = 0;
  for (const auto& c : ch) {
    n += c.kind == Kind::Gimbal2 ? 2 : 1;
    ++nCmd;
    if (c.kind == Kind::Gimbal2) ++nAcc;
    if (c.kind == Kind::Gimbal2 && c.loadTorque) ++nTl;
  }
  int nGimbal = 0;
  for (const auto& c : ch)
    if (c.kind != Kind::Throttle1) ++nGimbal;
  const int m = nCmd + nTl, p = nCmd + nAcc;
  StateSpace s;
  s.title = title;
  s.A = Eigen::MatrixXd::Zero(n, n);
  s.B = Eigen::MatrixXd::Zero(n, m);
  s.C = Eigen::MatrixXd::Zero(p, n);
  s.D = Eigen::MatrixXd::Zero(p, m);
  s.inputs.resize(m);
  s.outputs.resize(p);
  int x = 0, tl = nCmd, acc = nGimbal;
  // Output rows: gimbal deflections [0, nGimbal), accelerations [nGimbal, nGimbal + nAcc),
  // throttles after that.
  int thrOut = nGimbal + nAcc, gOut = 0;
  for (int k = 0; k < static_cast<int>(ch.size()); ++k) {
    const Channel& c = ch[k];
    if (c.kind == Kind::Throttle1) {
      s.A(x, x) = -c.w;
      s.B(x, k) = c.w;
      s.C(thrOut, x) = 1.0;
      s.inputs[k] = {"thrc_" + c.tag, ""};
      s.outputs[thrOut] = {"thr_" + c.tag, ""};
      s.states.push_back({"act_thr_" + c.tag, ""});
      ++thrOut;
      x += 1;
      continue;
    }
    s.inputs[k] = {
        c.tag.empty() ? std::string("dc") : "d" + c.tag.substr(0, 1) + "c" + c.tag.substr(1),
        "rad"};
    s.outputs[gOut] = {"d" + c.tag, "rad"};
    if (c.kind == Kind::Gimbal1) {
      s.A(x, x) = -c.w;
      s.B(x, k) = c.w;
      s.C(gOut, x) = 1.0;
      s.states.push_back({"act_d" + c.tag, "rad"});
      ++gOut;
      x += 1;
      continue;
    }
    const double w2 = c.w * c.w, dmp = 2.0 * c.zeta * c.w;
    s.A(x, x + 1) = 1.0;
    s.A(x + 1, x) = -w2;
    s.A(x + 1, x + 1) = -dmp;
    s.B(x + 1, k) = w2;
    s.C(gOut, x) = 1.0;
    s.C(acc, x) = -w2;
    s.C(acc, x + 1) = -dmp;
    s.D(acc, k) = w2;
    if (c.loadTorque) {
      s.B(x + 1, tl) = 1.0 / c.inertia;
      s.D(acc, tl) = 1.0 / c.inertia;
      s.inputs[tl] = {"TL" + c.tag, "ft-lb"};
      ++tl;
    }
    s.outputs[acc] = {"dd" + c.tag, "rad/s^2"};
    s.states.push_back({"act_d" + c.tag, "rad"});
    s.states.push_back({"act_d" + c.tag + "_dot", "rad/s"});
    ++gOut;
    ++acc;
    x += 2;
  }
  s.validate();
  return s;
}

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

Channel gimbalChannel(const GimbalActuatorOptions& o, const std::string& tag, double inertia,
                      bool loadTorque) {
  Channel c;
  c.kind = o.order == GimbalActuatorOptions::Order::Second ? Kind::Gimbal2 : Kind::Gimbal1;
  c.tag = tag;
  c.w = 2.0 * M_PI * o.bandwidthHz;
  c.zeta = o.damping;
  c.inertia = inertia;
  c.loadTorque = c.kind == Kind::Gimbal2 && loadTorque && inertia > 0.0;
  return c;
}

}  // namespace

void GimbalActuatorOptions::validate() const {
  MAXQ_CHECK_OPTION(bandwidthHz > 0.0, GimbalActuatorOptions, bandwidthHz, "must be > 0 (Hz)");
  MAXQ_CHECK_OPTION(order != Order::Second || damping > 0.0, GimbalActuatorOptions, damping,
                    "must be > 0 (second order)");
  MAXQ_CHECK_OPTION(nozzleInertia >= 0.0, GimbalActuatorOptions, nozzleInertia,
                    "must be >= 0 (slug-ft^2)");
}

void ThrottleActuatorOptions::validate() const {
  MAXQ_CHECK_OPTION(bandwidth > 0.0, ThrottleActuatorOptions, bandwidth, "must be > 0 (rad/s)");
}

StateSpace gimbalActuator(const GimbalActuatorOptions& o, const std::string& tag,
                          const std::string& title) {
  o.validate();
  if (o.order == GimbalActuatorOptions::Order::Second && o.loadTorqueInput &&
      !(o.nozzleInertia > 0.0))
    throw MaxqError("gimbal actuator '" + title +
                    "': the load-torque input needs nozzleInertia > 0 (found " +
                    num(o.nozzleInertia) + " slug-ft^2)");
  return assemble({gimbalChannel(o, tag, o.nozzleInertia, o.loadTorqueInput)}, title);
}

StateSpace throttleActuator(const ThrottleActuatorOptions& o, const std::string& tag,
                            const std::string& title) {
  o.validate();
  Channel c{Kind::Throttle1, tag, o.bandwidth, 0.0, 0.0, false};
  StateSpace s = assemble({c}, title);
  if (tag.empty()) {
    s.inputs[0].name = "thrc";
    s.outputs[0].name = "thr";
  }
  return s;
}

StateSpace gimbalActuatorBank(const GimbalActuatorOptions& o, const std::vector<int>& engines,
                              const std::string& title) {
  o.validate();
  if (o.order == GimbalActuatorOptions::Order::Second && o.loadTorqueInput &&
      !(o.nozzleInertia > 0.0))
    throw MaxqError("gimbal actuators '" + title +
                    "': the load-torque input needs nozzleInertia > 0");
  std::vector<Channel> ch;
  for (const char* axis : {"p_", "y_"})
    for (int e : engines)
      ch.push_back(gimbalChannel(o, axis + std::to_string(e), o.nozzleInertia, o.loadTorqueInput));
  return assemble(ch, title);
}

StateSpace throttleActuatorBank(const ThrottleActuatorOptions& o, const std::vector<int>& engines,
                                const std::string& title) {
  o.validate();
  std::vector<Channel> ch;
  for (int e : engines)
    ch.push_back({Kind::Throttle1, std::to_string(e), o.bandwidth, 0.0, 0.0, false});
  return assemble(ch, title);
}

StateSpace buildActuatorSystem(const VehicleData& v, const ActuatorSetOptions& o) {
  o.gimbal.validate();
  o.throttle.validate();
  const bool tl = o.loadTorqueInputs && v.options.tailWagsDog &&
                  o.gimbal.order == GimbalActuatorOptions::Order::Second;
  std::vector<Channel> ch;
  const auto gim = v.gimbalingEngines();
  for (const char* axis : {"p_", "y_"})
    for (int i : gim) {
      const double inertia = v.engines[i].nozzleInertia;
      if (tl && !(inertia > 0.0))
        throw MaxqError(
            "actuators '" + o.title + "': engine " + std::to_string(i + 1) +
                " has nozzle inertia " + num(inertia) +
                " slug-ft^2; the load-torque input needs > 0 (or turn load-torque inputs off)",
            v.engines[i].whereNozzle);
      ch.push_back(gimbalChannel(o.gimbal, axis + std::to_string(i + 1), inertia, tl));
    }
  for (int i : v.throttlingEngines())
    ch.push_back({Kind::Throttle1, std::to_string(i + 1), o.throttle.bandwidth, 0.0, 0.0, false});
  return assemble(ch, o.title);
}

}  // namespace maxq
