// GRANULAR-WET: Hertz normal elasticity (docs/model.md, section 1).
//
// overlap = -gap > 0 is the elastic deflection; the returned force is the magnitude of the
// repulsion (>= 0), the stiffness is dF/d(overlap).
//   F_N^e = (4/3) E* sqrt(R*) overlap^(3/2),   K_N = 2 E* sqrt(R* overlap)
// so F_N^e = (2/3) K_N overlap: one square root per contact.
#pragma once

#include <cmath>

namespace granular_wet {

struct HertzResult {
  double force;        // F_N^e, repulsive magnitude
  double stiffness;    // K_N
};

inline HertzResult elastic_normal_force(double effective_modulus, double effective_radius,
                                        double overlap)
{
  const double stiffness = 2.0 * effective_modulus * std::sqrt(effective_radius * overlap);
  return {(2.0 / 3.0) * stiffness * overlap, stiffness};
}

// Elastic energy stored in the normal deflection: integral of F_N^e = (2/5) F overlap.
inline double elastic_normal_energy(double force, double overlap) { return 0.4 * force * overlap; }

}    // namespace granular_wet
