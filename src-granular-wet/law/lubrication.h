// GRANULAR-WET: the viscous (lubrication) force of a liquid bridge.
//
// The Reynolds squeeze force of two spheres approaching along n through a viscous liquid,
// with the finite bridge volume of Pitois, Moucheront & Chateau (J. Colloid Interface Sci.
// 231, 2000):
//   F_v = 6 pi eta R*^2 (v_n / h) [1 - 1/sqrt(1 + c / h^2)]^2,   c = V / (pi R*)
// with v_n = (v_i - v_j).n the approach speed (> 0: approaching; the force then repels, and
// pulls when the grains separate), R* = R_i R_j / (R_i + R_j), V the bridge volume. The
// bracket is 1 while the liquid fills the gap (h^2 << c) and falls as the bridge thins. The
// force diverges as 1/h at contact: it is regularised by a smallest gap h_min (a surface
// roughness), h -> max(h, h_min), which also gives the force of a bridge between grains in
// contact (h <= 0). It acts only while a bridge exists.
// Units: eta in pressure x time (Pa s), lengths and speeds in the caller's units; the result
// is a force, in the "viscous" (repulsive) magnitude convention of kernel.h.
#pragma once

#include "params.h"

#include <cmath>

namespace granular_wet {

// 6 pi eta R*^2 [1 - 1/sqrt(1 + c/h^2)]^2 / h at the regularised gap: F_v = coefficient x v_n.
inline double lubrication_coefficient(double viscosity, double Rstar, double volume, double gap,
                                      double min_gap)
{
  const double h = gap > min_gap ? gap : min_gap;
  const double c = volume / (pi * Rstar);
  const double filled = 1.0 - 1.0 / std::sqrt(1.0 + c / (h * h));
  return 6.0 * pi * viscosity * Rstar * Rstar * filled * filled / h;
}

inline double lubrication_force(double viscosity, double Rstar, double volume, double gap,
                                double min_gap, double approach_speed)
{
  return lubrication_coefficient(viscosity, Rstar, volume, gap, min_gap) * approach_speed;
}

}    // namespace granular_wet
