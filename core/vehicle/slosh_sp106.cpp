#include "vehicle/slosh_sp106.hpp"

#include <cmath>

#include "vehicle/vehicle_data.hpp"

namespace maxq {

Sp106Mode sp106FirstMode(double hOverR) {
  const double x = kSp106Xi1, t = std::tanh(x * hOverR);
  Sp106Mode m;
  m.omega2RoverA = x * t;
  m.massFraction = 2.0 * t / (x * (x * x - 1.0) * hOverR);
  m.depthOverR = 2.0 / x * std::tanh(x * hOverR / 2.0);
  return m;
}

Sp106Slosh sp106CylinderSlosh(double radius, double liquidDepth, double liquidMass) {
  const Sp106Mode m = sp106FirstMode(liquidDepth / radius);
  Sp106Slosh s;
  s.mass = m.massFraction * liquidMass;
  s.freq1g = std::sqrt(m.omega2RoverA * kG0 / radius);
  s.depth = m.depthOverR * radius;
  return s;
}

}  // namespace maxq
