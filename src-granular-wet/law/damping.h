// GRANULAR-WET: viscous damping of a Hertz-Mindlin contact (docs/model.md, section 1).
//
// F_N^v = 2 zeta sqrt(m* K_N) v_approach, a fraction zeta of the critical damping of the current
// linearised contact. v_approach = (v_i - v_j).n > 0 when the grains close in; the returned
// magnitude acts like the elastic repulsion (positive = pushes the grains apart). It is not
// clipped, so a receding contact feels a small viscous pull; because sqrt(K_N) ~ overlap^(1/4)
// the restitution coefficient is then independent of the impact speed (Tsuji et al. 1992).
#pragma once

// The optional tangential dashpot (default off): F_T^v = -2 zeta_t sqrt(m* K_T) u_t on i, u_t the
// tangential velocity of i's contact point relative to j's, a fraction zeta_t of the critical
// damping of the tangential spring K_T. It acts in parallel with the spring, and the two in
// series with the Coulomb slider (law/slider.h): a sliding contact's force is mu F_N^e.

#include <cmath>

namespace granular_wet {

inline double viscous_normal_force(double damping_ratio, double reduced_mass, double stiffness,
                                   double approach_speed)
{
  return 2.0 * damping_ratio * std::sqrt(reduced_mass * stiffness) * approach_speed;
}

inline double tangential_damping_coefficient(double damping_ratio, double reduced_mass,
                                             double tangential_stiffness)
{
  return 2.0 * damping_ratio * std::sqrt(reduced_mass * tangential_stiffness);
}

// The coefficient 2 zeta sqrt(m* K_N), which goes as overlap^(1/4), averaged over the time the
// force acts for, as a factor on its value at `overlap`. Velocity Verlet applies the force of
// step n over t_n +- dt/2, while the overlap runs through overlap +- step/2 (step = |approach
// speed| dt). Where the step on the side of smaller overlap has no contact (overlap - step <= 0:
// the contact begins or ends within a step), the span reaches down to zero overlap, so that
// this kick carries the whole impulse from the touch (or to the release). With the value at the
// step instead, the onset of a force ~ overlap^(1/4) limits a collision to order 5/4 in dt.
//   factor = (hi^(5/4) - lo^(5/4)) / (5/4 step overlap^(1/4)), hi = overlap + step/2,
//   lo = overlap - step/2, or 0 at the ends of a contact.
inline double step_averaged_damping_factor(double overlap, double step)
{
  if (!(overlap > 0.0)) return 0.0;
  const double s = step / overlap;
  if (overlap - step > 0.0 && s < 1e-2) return 1.0 - s * s / 128.0;    // + O(s^4): < 1e-11
  auto five_quarters = [](double x) { return x * std::sqrt(std::sqrt(x)); };
  const double hi = 1.0 + 0.5 * s;
  const double lo = overlap - step > 0.0 ? 1.0 - 0.5 * s : 0.0;
  return (five_quarters(hi) - five_quarters(lo)) / (1.25 * s);
}

}    // namespace granular_wet
