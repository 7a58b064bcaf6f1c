// GRANULAR-WET: normal viscous damping of a Hertz contact (docs/model.md, section 1).
//
// F_N^v = 2 zeta sqrt(m* K_N) v_approach, a fraction zeta of the critical damping of the current
// linearised contact. v_approach = (v_i - v_j).n > 0 when the grains close in; the returned
// magnitude acts like the elastic repulsion (positive = pushes the grains apart). It is not
// clipped, so a receding contact feels a small viscous pull; because sqrt(K_N) ~ overlap^(1/4)
// the restitution coefficient is then independent of the impact speed (Tsuji et al. 1992).
#pragma once

#include <cmath>

namespace granular_wet {

inline double viscous_normal_force(double damping_ratio, double reduced_mass, double stiffness,
                                   double approach_speed)
{
  return 2.0 * damping_ratio * std::sqrt(reduced_mass * stiffness) * approach_speed;
}

}    // namespace granular_wet
