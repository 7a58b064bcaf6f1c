// GRANULAR-WET: per-type-pair parameters of the wet Hertz-Mindlin contact law.
//
// Units: whatever consistent unit system the caller uses (LAMMPS "units"); every quantity here
// is in that system. Nothing in law/ knows about LAMMPS.
//
// Material mixing for unlike grains (docs/model.md, section 6):
//   1/E* = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j            (Hertz)
//   1/G* = (2-nu_i)/G_i + (2-nu_j)/G_j,  G = E/(2(1+nu)) (Mindlin)
// For like grains K_T/K_N = G*/E* * 4 = (2-2nu)/(2-nu), the ratio of docs/model.md, section 1.
#pragma once

#include <cmath>

namespace granular_wet {

constexpr double pi = 3.14159265358979323846;

// What one grain type says about itself in a pair_coeff line.
struct Material {
  double young = 0.0;          // E
  double poisson = 0.0;        // nu
  double friction = 0.0;       // Coulomb mu
  double damping = 0.0;        // zeta, fraction of critical normal damping
  double tangential_damping = 0.0;    // zeta_t, fraction of critical damping of the tangential spring
  double surface_tension = 0.0;  // Gamma (0 = dry)
  double volume = 0.0;         // meniscus volume V (length^3)
  double contact_angle = 0.0;  // theta in radians
  double viscosity = 0.0;      // eta of the bridges' liquid (pressure x time; 0: no viscous force)
  double min_gap = 0.0;        // h_min, the gap below which the viscous force stops growing
  double rolling_friction = 0.0;   // mu_r, the rolling moment's arm over R* (law/rolling.h)
  double rolling_damping = 0.0;    // zeta_r, fraction of critical damping of the rolling spring
  double twisting = 0.0;           // 1: twisting resistance (Marshall), 0: none
};

// Everything the kernel needs for one type pair; atom-pair dependent pieces (R*, F0, the decay
// constant) are derived from it per pair because radii are per atom.
struct PairParams {
  double effective_modulus = 0.0;   // E*
  double stiffness_ratio = 0.0;     // K_T / K_N
  double friction = 0.0;            // mu
  double damping = 0.0;             // zeta
  double tension_cos = 0.0;         // Gamma cos(theta)
  double volume = 0.0;              // V
  double rupture_distance = 0.0;    // D0 = V^(1/3) (1 + theta/2); 0 for a dry pair
  bool hysteresis = true;           // bridge forms on contact only (true) or whenever gap <= D0
  double viscosity = 0.0;           // eta (law/lubrication.h); 0: no viscous bridge force
  double min_gap = 0.0;             // h_min of the viscous force's regularisation
  double tangential_damping = 0.0;  // zeta_t (law/damping.h); 0: no tangential dashpot
  double rolling_friction = 0.0;    // mu_r (law/rolling.h); 0 with rolling_damping 0: no rolling
  double rolling_damping = 0.0;     // zeta_r
  double twisting = 0.0;            // 1: twisting moments (law/rolling.h), 0: none
  bool wet() const { return rupture_distance > 0.0; }
  bool viscous() const { return wet() && viscosity > 0.0; }
  // any moment of relative rotation (a scene with one compiles the rolling kernel)
  bool rolls() const { return friction > 0.0 && (rolling_friction > 0.0 || twisting != 0.0); }
};

inline double effective_modulus(double Ei, double nui, double Ej, double nuj)
{
  return 1.0 / ((1.0 - nui * nui) / Ei + (1.0 - nuj * nuj) / Ej);
}

inline double shear_modulus(double E, double nu) { return E / (2.0 * (1.0 + nu)); }

// K_T/K_N = 8 G* sqrt(R* d) / (2 E* sqrt(R* d)) = 4 G*/E*.
inline double stiffness_ratio(double Ei, double nui, double Ej, double nuj)
{
  const double Gstar =
      1.0 / ((2.0 - nui) / shear_modulus(Ei, nui) + (2.0 - nuj) / shear_modulus(Ej, nuj));
  return 4.0 * Gstar / effective_modulus(Ei, nui, Ej, nuj);
}

inline double rupture_distance(double volume, double contact_angle)
{
  return std::cbrt(volume) * (1.0 + 0.5 * contact_angle);
}

// Mixed parameters for a type pair built from two materials. Friction, the dampings and the liquid
// (Gamma cos theta, V, eta) are mixed by the geometric mean for friction (rolling friction too)
// and dampings and the arithmetic mean for the liquid, h_min by the larger of the two; a pair is
// wet only if both sides are wet, twists only if both sides twist.
inline PairParams mix(const Material &a, const Material &b, bool hysteresis)
{
  PairParams p;
  p.effective_modulus = effective_modulus(a.young, a.poisson, b.young, b.poisson);
  p.stiffness_ratio = stiffness_ratio(a.young, a.poisson, b.young, b.poisson);
  p.friction = std::sqrt(a.friction * b.friction);
  p.damping = std::sqrt(a.damping * b.damping);
  p.tangential_damping = std::sqrt(a.tangential_damping * b.tangential_damping);
  p.rolling_friction = std::sqrt(a.rolling_friction * b.rolling_friction);
  p.rolling_damping = std::sqrt(a.rolling_damping * b.rolling_damping);
  p.twisting = a.twisting != 0.0 && b.twisting != 0.0 ? 1.0 : 0.0;
  p.hysteresis = hysteresis;
  if (a.volume > 0.0 && b.volume > 0.0) {
    p.tension_cos = 0.5 * (a.surface_tension * std::cos(a.contact_angle) +
                           b.surface_tension * std::cos(b.contact_angle));
    p.volume = 0.5 * (a.volume + b.volume);
    p.rupture_distance = rupture_distance(p.volume, 0.5 * (a.contact_angle + b.contact_angle));
    p.viscosity = 0.5 * (a.viscosity + b.viscosity);
    // (the larger h_min: a type without viscosity, h_min 0, does not shrink the other's)
    p.min_gap = a.min_gap > b.min_gap ? a.min_gap : b.min_gap;
  }
  return p;
}

// R* = Ri Rj / (Ri + Rj); the effective diameter of docs/model.md is a* = 4 R*.
inline double effective_radius(double Ri, double Rj) { return Ri * Rj / (Ri + Rj); }

}    // namespace granular_wet
