// NASA SP-106 spring-mass model of the first lateral slosh mode of an upright, flat-bottomed
// cylindrical tank (Abramson, "The Dynamic Behavior of Liquids in Moving Containers", 1966): the
// helper for users who know the tank geometry but not the slosh parameters.
//
//   xi1 = 1.8411838 (first zero of J1'), R = tank radius, h = liquid depth, a = axial acceleration
//   omega^2                  = (xi1 a / R) tanh(xi1 h / R)
//   m_1 / m_liquid           = 2 tanh(xi1 h / R) / (xi1 (xi1^2 - 1) h / R)
//   depth of m_1 below the free surface = (2 R / xi1) tanh(xi1 h / (2 R))
//
// (docs/model.md#modelling-choices: the depth is (2R/xi1) tanh(xi1 h/2R), not the wall-pressure centre
// (R/xi1) tanh(...).) The frequency is returned at 1 g (a = kG0) because the vehicle model scales
// every slosh frequency by sqrt(Ax / kG0). The mode is the same in both lateral directions.
#pragma once

namespace maxq {

inline constexpr double kSp106Xi1 = 1.8411837813406593;

// Dimensionless first mode for a fill ratio h/R > 0.
struct Sp106Mode {
  double omega2RoverA = 0.0;  // omega^2 R / a
  double massFraction = 0.0;  // m_1 / m_liquid
  double depthOverR = 0.0;    // depth of m_1 below the free surface / R
};
Sp106Mode sp106FirstMode(double hOverR);

// The spring-mass slosh parameters of a tank: R (ft), h (ft), liquid mass (slug), all > 0.
struct Sp106Slosh {
  double mass = 0.0;    // m_1, slug
  double freq1g = 0.0;  // rad/s at 1 g
  double depth = 0.0;   // ft below the free surface (aft, along -x, for thrust along +x)
};
Sp106Slosh sp106CylinderSlosh(double radius, double liquidDepth, double liquidMass);

}  // namespace maxq
