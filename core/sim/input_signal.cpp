#include "sim/input_signal.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/diagnostics.hpp"

namespace maxq {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw MaxqError("input signal: " + what);
}
std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
}  // namespace

InputSignal InputSignal::constant(double value) {
  require(std::isfinite(value), "constant value " + num(value) + " must be finite");
  InputSignal s;
  s.m_terms.push_back({Kind::Constant, value, 0, 0, 0, {}, {}});
  return s;
}

InputSignal InputSignal::step(double amplitude, double t0) {
  require(std::isfinite(amplitude) && std::isfinite(t0), "step amplitude and time must be finite");
  InputSignal s;
  s.m_terms.push_back({Kind::Step, amplitude, t0, 0, 0, {}, {}});
  return s;
}

InputSignal InputSignal::ramp(double slope, double t0, double tEnd) {
  require(std::isfinite(slope) && std::isfinite(t0), "ramp slope and start must be finite");
  require(tEnd > t0, "ramp end " + num(tEnd) + " must be after its start " + num(t0));
  InputSignal s;
  s.m_terms.push_back({Kind::Ramp, slope, t0, tEnd, 0, {}, {}});
  return s;
}

InputSignal InputSignal::lag(double amplitude, double t0, double tau) {
  require(std::isfinite(amplitude) && std::isfinite(t0), "lag amplitude and time must be finite");
  require(tau > 0 && std::isfinite(tau), "lag time constant tau = " + num(tau) + " must be > 0");
  InputSignal s;
  s.m_terms.push_back({Kind::Lag, amplitude, t0, tau, 0, {}, {}});
  return s;
}

InputSignal InputSignal::secondOrder(double amplitude, double t0, double wn, double zeta) {
  require(std::isfinite(amplitude) && std::isfinite(t0),
          "filter amplitude and time must be finite");
  require(wn > 0 && std::isfinite(wn), "second-order filter wn = " + num(wn) + " must be > 0");
  require(zeta > 0 && std::isfinite(zeta),
          "second-order filter zeta = " + num(zeta) + " must be > 0");
  InputSignal s;
  s.m_terms.push_back({Kind::SecondOrder, amplitude, t0, wn, zeta, {}, {}});
  return s;
}

InputSignal InputSignal::sine(double amplitude, double omega, double phase, double t0) {
  require(
      std::isfinite(amplitude) && std::isfinite(omega) && std::isfinite(phase) && std::isfinite(t0),
      "sine parameters must be finite");
  InputSignal s;
  s.m_terms.push_back({Kind::Sine, amplitude, t0, omega, phase, {}, {}});
  return s;
}

InputSignal InputSignal::table(std::vector<double> times, std::vector<double> values) {
  require(!times.empty(), "table has no points");
  require(times.size() == values.size(), "table has " + std::to_string(times.size()) +
                                             " times but " + std::to_string(values.size()) +
                                             " values");
  for (size_t i = 0; i < times.size(); ++i) {
    require(std::isfinite(times[i]) && std::isfinite(values[i]),
            "table point " + std::to_string(i + 1) + " is not finite");
    if (i > 0)
      require(times[i] > times[i - 1], "table times must increase strictly: point " +
                                           std::to_string(i + 1) + " t = " + num(times[i]) +
                                           " after t = " + num(times[i - 1]));
  }
  InputSignal s;
  Term term;
  term.kind = Kind::Table;
  term.times = std::move(times);
  term.values = std::move(values);
  s.m_terms.push_back(std::move(term));
  return s;
}

InputSignal& InputSignal::operator+=(const InputSignal& other) {
  m_terms.insert(m_terms.end(), other.m_terms.begin(), other.m_terms.end());
  return *this;
}

double InputSignal::termValue(const Term& k, double t, bool left) {
  const bool on = left ? t > k.t0 : t >= k.t0;
  switch (k.kind) {
    case Kind::Constant: return k.a;
    case Kind::Step: return on ? k.a : 0.0;
    case Kind::Ramp:
      if (t <= k.t0) return 0.0;
      return k.a * (std::min(t, k.p1) - k.t0);
    case Kind::Lag:
      if (t <= k.t0) return 0.0;
      return k.a * -std::expm1(-(t - k.t0) / k.p1);
    case Kind::SecondOrder: {
      if (t <= k.t0) return 0.0;
      const double tau = t - k.t0, wn = k.p1, z = k.p2;
      double r;
      if (std::abs(z - 1.0) < 1e-8) {
        r = 1.0 - std::exp(-wn * tau) * (1.0 + wn * tau);
      } else if (z < 1.0) {
        const double q = std::sqrt(1.0 - z * z), wd = wn * q;
        r = 1.0 - std::exp(-z * wn * tau) * (std::cos(wd * tau) + z / q * std::sin(wd * tau));
      } else {
        const double q = std::sqrt(z * z - 1.0);
        const double s1 = -wn * (z - q), s2 = -wn * (z + q);
        r = 1.0 + (s2 * std::exp(s1 * tau) - s1 * std::exp(s2 * tau)) / (s1 - s2);
      }
      return k.a * r;
    }
    case Kind::Sine: return on ? k.a * std::sin(k.p1 * (t - k.t0) + k.p2) : 0.0;
    case Kind::Table: {
      const auto& T = k.times;
      if (t <= T.front()) return k.values.front();
      if (t >= T.back()) return k.values.back();
      const size_t i = static_cast<size_t>(std::upper_bound(T.begin(), T.end(), t) - T.begin());
      const double f = (t - T[i - 1]) / (T[i] - T[i - 1]);
      return k.values[i - 1] + f * (k.values[i] - k.values[i - 1]);
    }
  }
  return 0.0;
}

double InputSignal::value(double t, bool leftLimit) const {
  double sum = 0.0;
  for (const auto& k : m_terms) sum += termValue(k, t, leftLimit);
  return sum;
}

int InputSignal::termGeneratorSize(const Term& k) {
  switch (k.kind) {
    case Kind::Constant:
    case Kind::Step: return 1;
    case Kind::SecondOrder: return 3;
    default: return 2;
  }
}

InputSignal::Generator InputSignal::generator() const {
  int size = 0;
  for (const auto& k : m_terms) size += termGeneratorSize(k);
  Generator g;
  g.G = Eigen::MatrixXd::Zero(size, size);
  g.c = Eigen::RowVectorXd::Zero(size);
  int o = 0;
  for (const auto& k : m_terms) {
    g.c(o) = 1.0;
    switch (k.kind) {
      case Kind::Constant:
      case Kind::Step: break;
      case Kind::Ramp:
      case Kind::Table: g.G(o, o + 1) = 1.0; break;
      case Kind::Lag:
        g.c(o + 1) = 1.0;
        g.G(o + 1, o + 1) = -1.0 / k.p1;
        break;
      case Kind::SecondOrder:
        g.c(o + 1) = 1.0;
        g.G(o + 1, o + 2) = 1.0;
        g.G(o + 2, o + 1) = -k.p1 * k.p1;
        g.G(o + 2, o + 2) = -2.0 * k.p2 * k.p1;
        break;
      case Kind::Sine:
        g.G(o, o + 1) = 1.0;
        g.G(o + 1, o) = -k.p1 * k.p1;
        break;
    }
    o += termGeneratorSize(k);
  }
  return g;
}

Eigen::VectorXd InputSignal::generatorState(double t) const {
  int size = 0;
  for (const auto& k : m_terms) size += termGeneratorSize(k);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(size);
  int o = 0;
  for (const auto& k : m_terms) {
    const bool on = t >= k.t0;
    switch (k.kind) {
      case Kind::Constant: g(o) = k.a; break;
      case Kind::Step: g(o) = on ? k.a : 0.0; break;
      case Kind::Ramp:
        g(o) = termValue(k, t, false);
        g(o + 1) = (on && t < k.p1) ? k.a : 0.0;
        break;
      case Kind::Table: {
        const auto& T = k.times;
        g(o) = termValue(k, t, false);
        if (t >= T.front() && t < T.back()) {
          const size_t i = static_cast<size_t>(std::upper_bound(T.begin(), T.end(), t) - T.begin());
          g(o + 1) = (k.values[i] - k.values[i - 1]) / (T[i] - T[i - 1]);
        }
        break;
      }
      case Kind::Lag:
        if (on) {
          g(o) = k.a;
          g(o + 1) = -k.a * std::exp(-(t - k.t0) / k.p1);
        }
        break;
      case Kind::SecondOrder:
        if (on) {
          // y = A r(tau), dy/dt = A h(tau) with h the impulse response of wn^2/(s^2 + 2 zeta wn s + wn^2).
          const double tau = t - k.t0, wn = k.p1, z = k.p2;
          double h;
          if (std::abs(z - 1.0) < 1e-8) {
            h = wn * wn * tau * std::exp(-wn * tau);
          } else if (z < 1.0) {
            const double q = std::sqrt(1.0 - z * z);
            h = wn / q * std::exp(-z * wn * tau) * std::sin(wn * q * tau);
          } else {
            const double q = std::sqrt(z * z - 1.0);
            const double s1 = -wn * (z - q), s2 = -wn * (z + q);
            h = wn * wn * (std::exp(s1 * tau) - std::exp(s2 * tau)) / (s1 - s2);
          }
          g(o) = k.a;
          g(o + 1) = tau > 0 ? termValue(k, t, false) - k.a : -k.a;
          g(o + 2) = k.a * h;
        }
        break;
      case Kind::Sine:
        if (on) {
          const double ph = k.p1 * (t - k.t0) + k.p2;
          g(o) = k.a * std::sin(ph);
          g(o + 1) = k.a * k.p1 * std::cos(ph);
        }
        break;
    }
    o += termGeneratorSize(k);
  }
  return g;
}

std::vector<double> InputSignal::breakpoints() const {
  std::vector<double> b;
  for (const auto& k : m_terms) {
    switch (k.kind) {
      case Kind::Constant: break;
      case Kind::Ramp:
        b.push_back(k.t0);
        if (k.p1 < INFINITY_TIME) b.push_back(k.p1);
        break;
      case Kind::Table: b.insert(b.end(), k.times.begin(), k.times.end()); break;
      default: b.push_back(k.t0);
    }
  }
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  return b;
}

std::string InputSignal::describe() const {
  if (m_terms.empty()) return "0";
  std::ostringstream os;
  for (size_t i = 0; i < m_terms.size(); ++i) {
    const auto& k = m_terms[i];
    if (i) os << " + ";
    switch (k.kind) {
      case Kind::Constant: os << "constant(" << k.a << ")"; break;
      case Kind::Step: os << "step(" << k.a << " at " << k.t0 << ")"; break;
      case Kind::Ramp:
        os << "ramp(slope " << k.a << " from " << k.t0;
        if (k.p1 < INFINITY_TIME) os << " to " << k.p1;
        os << ")";
        break;
      case Kind::Lag: os << "lag(" << k.a << " at " << k.t0 << ", tau " << k.p1 << ")"; break;
      case Kind::SecondOrder:
        os << "filtered step(" << k.a << " at " << k.t0 << ", wn " << k.p1 << ", zeta " << k.p2
           << ")";
        break;
      case Kind::Sine:
        os << "sine(" << k.a << ", " << k.p1 << " rad/s, phase " << k.p2 << " from " << k.t0 << ")";
        break;
      case Kind::Table:
        os << "table(" << k.times.size() << " points, " << k.times.front() << ".." << k.times.back()
           << ")";
        break;
    }
  }
  return os.str();
}

}  // namespace maxq
