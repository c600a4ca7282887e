// Newman and Raju's stress-intensity factor for a semi-elliptical surface crack in a plate
// (Newman & Raju, Eng. Fract. Mech. 15, 1981): the reference the sif and growth tests check
// crackmesh against.
#pragma once

#include <cmath>

namespace crackmesh::test {

// K_I for depth a, half length c (a <= c), in a plate of thickness t and width 2b under
// remote tension sigma, at the parametric angle phi (0 at the free surface, pi/2 at the
// deepest point).
inline double newman_raju(double a, double c, double t, double b, double sigma, double phi) {
  const double ac = a / c, at = a / t;
  const double m1 = 1.13 - 0.09 * ac, m2 = -0.54 + 0.89 / (0.2 + ac),
               m3 = 0.5 - 1.0 / (0.65 + ac) + 14.0 * std::pow(1.0 - ac, 24);
  const double q = 1.0 + 1.464 * std::pow(ac, 1.65);
  const double g = 1.0 + (0.1 + 0.35 * at * at) * std::pow(1.0 - std::sin(phi), 2);
  const double f_phi = std::pow(ac * ac * std::cos(phi) * std::cos(phi) + std::sin(phi) * std::sin(phi), 0.25);
  const double f_w = std::sqrt(1.0 / std::cos(M_PI * c / (2.0 * b) * std::sqrt(at)));
  return sigma * std::sqrt(M_PI * a / q) * (m1 + m2 * at * at + m3 * std::pow(at, 4)) * g * f_phi * f_w;
}

}  // namespace crackmesh::test
