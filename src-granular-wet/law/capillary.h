// GRANULAR-WET: pendular capillary bridge force laws (docs/model.md, section 2).
//
// All laws return the magnitude of the ATTRACTION (>= 0) at a gap h > 0 between the surfaces,
// given the tensile strength at contact F0 = pi Gamma a* cos(theta), a* = 4 R*. Each law is a
// small policy class so the kernel picks one at compile time:
//   decay(V, R*)   : the constant the law needs, computed once per pair evaluation
//   force(F0,h,c)  : the attraction at gap h
//   potential(F0,h,c): its integral from contact, int_0^h force dh' (for the energy ledger)
// Rupture (h > D0) and hysteresis are decided by the kernel's classify(), not here.
#pragma once

#include "params.h"

#include <cmath>

namespace granular_wet {

inline double tensile_strength(double tension_cos, double effective_radius)
{
  return 4.0 * pi * tension_cos * effective_radius;    // pi Gamma cos(theta) a*, a* = 4 R*
}

// Maugis approximation as printed in Than et al. (2017): F0 [1 - 1/sqrt(1 + 2V/(pi a* h^2))],
// with a* the (effective) DIAMETER. Written as F0 (1 - h / sqrt(h^2 + c)), c = 2V/(pi a*).
// It is MaugisRadius with the volume halved; kept as 'law paper' for comparison only.
struct MaugisDiameter {
  static constexpr const char *name = "paper";
  static double decay(double volume, double effective_radius)
  {
    return volume / (2.0 * pi * effective_radius);
  }
  static double force(double F0, double gap, double c)
  {
    return F0 * (1.0 - gap / std::sqrt(gap * gap + c));
  }
  static double potential(double F0, double gap, double c)
  {
    return F0 * (gap - std::sqrt(gap * gap + c) + std::sqrt(c));
  }
};

// The usual Maugis/Pitois form with the RADIUS, 2V/(pi R h^2), R = a*/2 = 2 R* for the pair:
// the form whose prefactor is F0 = 2 pi Gamma R. The default law ('law radius').
struct MaugisRadius {
  static constexpr const char *name = "radius";
  static double decay(double volume, double effective_radius)
  {
    return volume / (pi * effective_radius);
  }
  static double force(double F0, double gap, double c) { return MaugisDiameter::force(F0, gap, c); }
  static double potential(double F0, double gap, double c)
  {
    return MaugisDiameter::potential(F0, gap, c);
  }
};

// Willett et al. (2000), closed-form approximation for equal spheres of radius R:
//   F = 2 pi R Gamma cos(theta) / (1 + 2.1 S + 10 S^2),  S = (h/2) sqrt(R/V),
// with R = 2 R* for unlike spheres; here c = R/V so S = (h/2) sqrt(c).
struct Willett {
  static constexpr const char *name = "willett";
  static double decay(double volume, double effective_radius)
  {
    return 2.0 * effective_radius / volume;
  }
  static double force(double F0, double gap, double c)
  {
    const double s = 0.5 * gap * std::sqrt(c);
    return F0 / (1.0 + 2.1 * s + 10.0 * s * s);
  }
  // dh = 2 ds / sqrt(c), and int ds / (10 s^2 + 2.1 s + 1) = (2/q) atan((20 s + 2.1)/q),
  // q = sqrt(4 * 10 - 2.1^2)
  static double potential(double F0, double gap, double c)
  {
    const double q = std::sqrt(40.0 - 2.1 * 2.1);
    const double s = 0.5 * gap * std::sqrt(c);
    return F0 * (4.0 / (q * std::sqrt(c))) *
        (std::atan((20.0 * s + 2.1) / q) - std::atan(2.1 / q));
  }
};

// Energy of a bridge, zero at the rupture distance D0 and negative below it: the work needed to
// pull the grains from gap h out to D0 is -U. In contact (h <= 0) the attraction is the constant
// F0, so U continues linearly. A bridge that forms with U < 0 (on contact, with hysteresis) and
// breaks at D0 with U = 0 has dissipated -U(formation): the hysteresis loss.
template <class Law>
inline double bridge_energy(double F0, double gap, double c, double rupture_distance)
{
  const double at_rupture = Law::potential(F0, rupture_distance, c);
  return gap > 0.0 ? Law::potential(F0, gap, c) - at_rupture : F0 * gap - at_rupture;
}

// Pendular-regime validity of the bridge volume (docs/model.md, section 2): V/a^3 in [1e-4, 8e-3].
inline bool pendular_volume_ok(double volume, double diameter)
{
  const double r = volume / (diameter * diameter * diameter);
  return r >= 1.0e-4 && r <= 8.0e-3;
}

}    // namespace granular_wet
