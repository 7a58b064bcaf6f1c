// GRANULAR-WET: rolling and twisting resistance of a contact (an option beyond Than et al. 2017,
// whose contacts resist no relative rotation; docs/model.md).
//
// Units and signs as law/kernel.h: n points from i to j. The moments are ON i; j gets the
// opposite, so they are a couple: the pair's force, and the balance of angular momentum of its
// tangential forces, are those without them.
//
// Rolling: the relative rolling rate omega_r is the part of omega_i - omega_j across n. A rolling
// spring (the moment it holds, in the tangent plane, turned with the pair as the tangential
// spring is, law/mindlin.h) and a dashpot in parallel, in series with a slider (law/slider.h):
//   M_r = -k_r theta_r - gamma_r omega_r,   |M_r| <= mu_r R* F_N^e,
//   k_r = K_T R*^2 (Iwashita & Oda 1998),  gamma_r = 2 zeta_r sqrt(I* k_r),
// I* the reduced moment of inertia of the two grains about the contact point. mu_r is a length
// over R*: the moment's arm, as a fraction of R*, at which the normal force can act.
// Twisting: the relative spin about n, omega_tw = (omega_i - omega_j).n, and the same element
// about n, with the stiffness and damping of Marshall (2009) from the contact radius
// a = sqrt(R* overlap):
//   M_tw = -k_tw phi - gamma_tw omega_tw,   |M_tw| <= (3 pi / 16) mu a F_N^e,
//   k_tw = K_T a^2 / 2,  gamma_tw = gamma_T a^2 / 2  (gamma_T the tangential dashpot's).
// The bound is the moment of Coulomb friction slipping everywhere under the Hertz pressure
// p = (3 F / 2 pi a^2) sqrt(1 - rho^2/a^2) (Johnson 1985, 7.5); Marshall's (2/3) mu a F is that of
// a uniform pressure, which a Hertz contact does not have.
// The stored moments scale by k_new / max(k_old, k_new) when a spring softens (the Elata-Berryman
// rule of the tangential spring), so that unloading creates no energy.
#pragma once

#include "mindlin.h"
#include "pair_state.h"
#include "slider.h"
#include "vec3.h"

#include <cmath>

namespace granular_wet {

// The spring-dashpot-slider coefficients of one contact's rolling and twisting at one step.
// The *_old stiffnesses are the last step's (the new ones at a contact's first step): a stored
// moment with a zero old stiffness would book a negative stiffness loss.
struct RotationalSprings {
  double rolling_stiffness = 0.0, rolling_stiffness_old = 0.0;
  double rolling_damping = 0.0, rolling_bound = 0.0;
  double twisting_stiffness = 0.0, twisting_stiffness_old = 0.0;
  double twisting_damping = 0.0, twisting_bound = 0.0;
};

inline double rolling_stiffness(double tangential_stiffness, double effective_radius)
{
  return tangential_stiffness * effective_radius * effective_radius;
}

// a = sqrt(R* overlap) from the normal stiffness K_N = 2 E* a (law/hertz.h)
inline double contact_radius(double normal_stiffness, double effective_modulus)
{
  return normal_stiffness / (2.0 * effective_modulus);
}

// the largest moments: rolling mu_r R* F_N^e, twisting (3 pi / 16) mu a F_N^e (see the header)
inline double rolling_bound(double rolling_friction, double effective_radius, double elastic_force)
{
  return rolling_friction * effective_radius * elastic_force;
}

inline double twisting_bound(double friction, double contact_radius, double elastic_force)
{
  return (3.0 * pi / 16.0) * friction * contact_radius * elastic_force;
}

inline double twisting_stiffness(double tangential_stiffness, double contact_radius)
{
  return 0.5 * tangential_stiffness * contact_radius * contact_radius;
}

// About the contact point a sphere's moment of inertia is (2/5 + 1) m r^2.
inline double reduced_rolling_inertia(double mass_i, double radius_i, double mass_j, double radius_j)
{
  const double ii = 1.4 * mass_i * radius_i * radius_i, ij = 1.4 * mass_j * radius_j * radius_j;
  return ii * ij / (ii + ij);
}

struct RotationalResult {
  Vec3 moment;          // on i: rolling plus twisting (j gets -moment)
  bool rolling_slips = false, twisting_slips = false;
};

// Where the work of the moments went in one update (as TangentialLosses: the grains do the work
// -(M_old + M_new)/2 . (omega_i - omega_j) dt on the contact).
struct RotationalLosses {
  double stiffness = 0.0;    // the springs' stiffness changes and rescales (>= 0)
  double slip = 0.0;         // the sliders
  double dashpot = 0.0;      // the dashpots
};

namespace detail {
// One spring-dashpot-slider: `stored` the spring's moment at the last step, `carried` the
// same carried to this step's axes, `rate` the relative rotation rate it resists.
inline SliderResult rotational_element(Vec3 stored, Vec3 carried, Vec3 rate, double k_new, double k_old,
                                       double gamma, double bound, double dt, RotationalLosses *losses)
{
  const Vec3 turned = elata_berryman_factor(k_new, k_old) * carried;
  const SliderResult r = slider_update(turned, turned - (k_new * dt) * rate, gamma, rate, bound, k_new * dt, dt);
  if (losses) {
    const SliderLosses l = slider_losses(r, gamma, rate, dt);
    const double rescaled = tangential_elastic_energy(turned, k_new);
    losses->stiffness += tangential_elastic_energy(stored, k_old) - rescaled;
    losses->dashpot += l.dashpot;
    losses->slip += -0.5 * dt * dot(stored + r.spring, rate) - tangential_elastic_energy(r.spring, k_new) +
        rescaled + l.slip;
  }
  return r;
}
}    // namespace detail

// relative_spin: omega_i - omega_j; rotation_rate: the pair's angular velocity (as
// tangential_force's). dt = 0 evaluates the moments without advancing the springs.
inline RotationalResult rotational_moments(const RotationalSprings &k, Vec3 n, Vec3 relative_spin,
                                           Vec3 rotation_rate, double dt, RotationalState &s,
                                           RotationalLosses *losses = nullptr)
{
  RotationalResult out;
  const double spin = dot(relative_spin, n);
  const Vec3 rolling_rate = relative_spin - spin * n;
  const SliderResult r =
      detail::rotational_element(s.rolling, turn_with_pair(s.rolling, n, dt * rotation_rate), rolling_rate,
                                 k.rolling_stiffness, k.rolling_stiffness_old, k.rolling_damping,
                                 k.rolling_bound, dt, losses);
  // the twisting moment as a vector along n, which it follows
  const Vec3 twist = s.twisting * n;
  const SliderResult t = detail::rotational_element(twist, twist, spin * n, k.twisting_stiffness,
                                                    k.twisting_stiffness_old, k.twisting_damping,
                                                    k.twisting_bound, dt, losses);
  s.rolling = r.spring;
  s.twisting = dot(t.spring, n);
  out.moment = r.felt + t.felt;
  out.rolling_slips = r.slipping;
  out.twisting_slips = t.slipping;
  return out;
}

}    // namespace granular_wet
