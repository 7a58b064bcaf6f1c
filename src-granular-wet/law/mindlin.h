// GRANULAR-WET: incremental Mindlin tangential elasticity with Coulomb friction (docs/model.md, section 1).
//
// The stored force is the tangential force ON i. Per update:
//  1. turn it with the pair by the rotation vector Theta = (n x dn/dt + spin n) dt, spin the
//     pair's rotation about the normal (omega_i + omega_j)/2 . n, to second order in |Theta|;
//     then project onto the current tangent plane and restore its magnitude (objectivity: a
//     rigidly rotating pair keeps its force, and the force turns with it);
//  2. if the elastic normal force decreased, scale by (F_new/F_old)^(1/3) (Elata & Berryman
//     1996) so that no elastic energy is created in a load-unload cycle. For one pair (fixed E*,
//     R*) F_N^e ~ overlap^(3/2) and K_N ~ overlap^(1/2), so (F_new/F_old)^(1/3) = K_new/K_old:
//     the state keeps K_N and the rescale costs one division instead of a cube root;
//  3. add -K_T v_t dt, v_t the tangential velocity of i's contact point relative to j's (the
//     half-step velocity, the midpoint of the step); at second order K_T dt is the integral of
//     K_T over the step (step_stiffness_time below), otherwise K_T at the step's end times dt,
//     which is first order in dt on loading;
//  4. Coulomb: |F_T| <= mu F_N^e with the ELASTIC normal force only (capillarity not included).
//     With the optional tangential dashpot (law/damping.h) the contact is a spring and a
//     dashpot in parallel, in series with the Coulomb slider (law/slider.h: the bound is on the
//     force felt, spring plus dashpot; slipping, the spring relaxes towards the force felt).
// dt = 0 evaluates the current force without advancing it (used for setup forces).
#pragma once

#include "slider.h"
#include "vec3.h"

#include <cfloat>
#include <cmath>

namespace granular_wet {

// Step 1: keep |f|, rotate it by the rotation vector theta (second order: f + T x f +
// T x (T x f) / 2) and put it in the plane normal to n.
inline Vec3 turn_with_pair(Vec3 f, Vec3 n, Vec3 theta)
{
  const double before = dot(f, f);
  if (before == 0.0) return f;
  const Vec3 tf = cross(theta, f);
  Vec3 g = f + tf + 0.5 * cross(theta, tf);
  g = g - dot(g, n) * n;
  const double after = dot(g, g);
  // a force (almost) along n has no tangential part left: what remains of it is rounding
  // noise, which must not be blown up to the old magnitude
  if (after <= 1e-20 * before) return Vec3{};
  return std::sqrt(before / after) * g;
}

// The same for a rotation about the normal only, by spin_angle.
inline Vec3 turn_with_pair(Vec3 f, Vec3 n, double spin_angle)
{
  return turn_with_pair(f, n, spin_angle * n);
}

// Step 2, from the normal stiffnesses K_N (not the forces) of the same pair at the two steps:
// K_new / max(K_old, K_new), which is 1 on loading. Written without a branch because loading
// and unloading alternate at random in a packing (a mispredicted branch costs more than the
// division); the DBL_MIN floor makes a pair at exactly zero overlap twice give 0, not 0/0.
inline double elata_berryman_factor(double normal_stiffness_new, double normal_stiffness_old)
{
  double larger = normal_stiffness_old > normal_stiffness_new ? normal_stiffness_old
                                                               : normal_stiffness_new;
  larger = larger > DBL_MIN ? larger : DBL_MIN;    // (std::fmax is a libm call, not maxsd)
  return normal_stiffness_new / larger;
}

struct TangentialResult {
  Vec3 force;      // new tangential force on i (spring plus dashpot)
  Vec3 spring;     // the new stored spring force
  bool sliding;    // the Coulomb bound was active
};

// The tangential dashpot of one update: gamma = 2 zeta_t sqrt(m* K_T) (times the step-averaging
// factor), and the contact point's tangential velocity it acts on (the full step at second order).
struct TangentialDashpot {
  double coefficient;
  Vec3 velocity;
};

// Elastic energy of the tangential spring, |F_T|^2 / (2 K_T); a spring with no stiffness (zero
// overlap) holds no force and no energy.
inline double tangential_elastic_energy(Vec3 force, double tangential_stiffness)
{
  return tangential_stiffness > 0.0 ? 0.5 * dot(force, force) / tangential_stiffness : 0.0;
}

// Where the spring's energy goes in one update. The grains do the work
//   -(F_old + F_new)/2 . v_t dt
// on the contact (the trapezoid of the forces they feel, which is what velocity Verlet's energy
// balance counts); what is not stored as the change of |F|^2/(2 K_T) is dissipated:
//   stiffness: the change of K_T at fixed force and the Elata-Berryman rescale (>= 0: no energy
//              is created when K_N changes, whichever way);
//   dashpot:   the tangential dashpot's gamma |dxi/dt|^2 dt (law/slider.h);
//   sliding:   the rest, the Coulomb slip (without slip it is a rounding-size term of second
//              order in dt, from the turn of the stored force).
struct TangentialLosses {
  double stiffness = 0.0;
  double sliding = 0.0;
  double dashpot = 0.0;
};

// The integral of K_T over a step, for the second-order increment: `time` is dt, or the time
// since the touch in the step where the contact begins (then K_old = 0). On loading
// K_T ~ overlap^(1/2) with the overlap linear in time gives
//   (2/3) K_T,new time (1 + rho + rho^2) / (1 + rho),  rho = K_old / K_new (1 at a steady overlap);
// on unloading the Elata-Berryman rescale already carries F_T / K_T, so K_T,new time is exact.
inline double step_stiffness_time(double kt_new, double kt_old, double time)
{
  if (!(kt_new > kt_old)) return kt_new * time;
  const double rho = kt_old / kt_new;
  return (2.0 / 3.0) * kt_new * time * (1.0 + rho + rho * rho) / (1.0 + rho);
}

// rotation_rate: the pair's angular velocity, n x dn/dt + spin n. The tangential stiffness is
// K_T = stiffness_ratio * K_N (new). stiffness_time: the integral of K_T over the step
// (step_stiffness_time), or < 0 for K_T,new dt (first order). dashpot: the tangential dashpot,
// or nullptr for none.
inline TangentialResult tangential_force(Vec3 stored, Vec3 n, Vec3 tangential_velocity,
                                         Vec3 rotation_rate, double dt, double stiffness_ratio,
                                         double normal_stiffness_new, double normal_stiffness_old,
                                         double elastic_force_new, double friction,
                                         TangentialLosses *losses = nullptr, double stiffness_time = -1.0,
                                         const TangentialDashpot *dashpot = nullptr)
{
  Vec3 f = turn_with_pair(stored, n, dt * rotation_rate);
  const double kt_old = stiffness_ratio * normal_stiffness_old;
  const double kt_new = stiffness_ratio * normal_stiffness_new;
  f = elata_berryman_factor(normal_stiffness_new, normal_stiffness_old) * f;
  const double rescaled = losses ? tangential_elastic_energy(f, kt_new) : 0.0;
  const double kdt = stiffness_time < 0.0 ? kt_new * dt : stiffness_time;
  const Vec3 turned = f;
  f = f - kdt * tangential_velocity;
  TangentialResult r;
  if (dashpot) {
    const SliderResult t = slider_update(turned, f, dashpot->coefficient, dashpot->velocity,
                                         friction * elastic_force_new, kdt, dt);
    r.force = t.felt;
    r.spring = t.spring;
    r.sliding = t.slipping;
  } else {
    r.force = coulomb_limit(f, friction, elastic_force_new, &r.sliding);
    r.spring = r.force;
  }
  if (losses) {
    const double work = -0.5 * dt * dot(stored + r.spring, tangential_velocity);
    losses->stiffness = tangential_elastic_energy(stored, kt_old) - rescaled;
    double slip = 0.0;
    if (dashpot) {
      const SliderLosses l = slider_losses({r.force, r.spring, r.sliding}, dashpot->coefficient,
                                           dashpot->velocity, dt);
      losses->dashpot = l.dashpot;
      slip = l.slip;
    }
    losses->sliding = work - tangential_elastic_energy(r.spring, kt_new) + rescaled + slip;
  }
  return r;
}

// Variant for a pair whose normal does not turn: spin_rate about n only.
inline TangentialResult tangential_force(Vec3 stored, Vec3 n, Vec3 tangential_velocity,
                                         double spin_rate, double dt, double stiffness_ratio,
                                         double normal_stiffness_new, double normal_stiffness_old,
                                         double elastic_force_new, double friction,
                                         TangentialLosses *losses = nullptr)
{
  return tangential_force(stored, n, tangential_velocity, spin_rate * n, dt, stiffness_ratio,
                          normal_stiffness_new, normal_stiffness_old, elastic_force_new, friction,
                          losses);
}

}    // namespace granular_wet
