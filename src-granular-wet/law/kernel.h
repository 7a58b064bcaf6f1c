// GRANULAR-WET: the wet Hertz-Mindlin pair kernel, composed at compile time.
//
// Conventions (stated once for the whole package):
//   n      unit vector from the centre of i to the centre of j
//   gap    h = |x_j - x_i| - R_i - R_j; h < 0 is an overlap (elastic deflection -h)
//   forces are forces ON i; j receives the opposite force
//   "elastic", "viscous", "lubrication" are repulsive magnitudes, "capillary" an attractive
//   magnitude, so the normal force on i is (capillary - elastic - viscous - lubrication) n.
//
// A pair is first classified (no kinematics needed), then exactly one of contact() or bridge()
// runs; a pair classified None has its state cleared, which is how a bridge that stretched
// beyond the rupture distance is lost until the next contact.
//
// Order inside contact(), which carries physics: Hertz, then the tangential spring bounded by
// mu * ELASTIC normal force (so the capillary attraction never enters the Coulomb bound, unlike
// LAMMPS's cohesive models that shift it), then normal damping, then the capillary force and,
// with ViscousT, the bridge's viscous force (law/lubrication.h; it acts on every bridge, in
// contact at the regularised gap h_min).
#pragma once

#include "capillary.h"
#include "damping.h"
#include "hertz.h"
#include "lubrication.h"
#include "mindlin.h"
#include "pair_state.h"
#include "params.h"
#include "rolling.h"

#include <type_traits>

namespace granular_wet {

// Compile-time feature set; features switched off compile away. SecondOrderT: the forces that
// depend on velocities or on the path are second order in dt. The normal damping of step n
// uses the full-step velocity estimate (ContactInput::full_step_correction) and its
// coefficient averaged over the step (law/damping.h); the tangential spring's increment
// integrates K_T over the step, from the touch in the step where the contact begins
// (law/mindlin.h). Without it the damping sees the half-step velocity and the increment takes
// K_T at the step's end, as LAMMPS's granular styles do: both are first order.
// ViscousT (wet scenes only): the bridges' viscous force, whose velocity is the full-step one
// under SecondOrderT as the damping's (full_step_velocity).
// TangentialDampedT (with friction only): the tangential dashpot (law/damping.h), at the
// full-step velocity of the contact point under SecondOrderT, spins included (full_step_spin).
// RollingT (with friction only): the rolling and twisting moments of law/rolling.h; the pair
// state is then a RollingPairState (State). Their springs take the half-step spins (the
// midpoint of the step they advance) and K at the step's end; their dashpots the half-step
// spins: first order in dt.
template <bool WetT, bool FrictionT, bool DampedT, class LawT = MaugisRadius, bool SecondOrderT = false,
          bool ViscousT = false, bool TangentialDampedT = false, bool RollingT = false>
struct Features {
  static constexpr bool wet = WetT;
  static constexpr bool friction = FrictionT;
  static constexpr bool damped = DampedT;
  static constexpr bool second_order = SecondOrderT;
  static constexpr bool viscous = WetT && ViscousT;
  static constexpr bool tangential_damped = FrictionT && TangentialDampedT;
  static constexpr bool full_step_damping = DampedT && SecondOrderT;
  static constexpr bool full_step_spin = tangential_damped && SecondOrderT;
  static constexpr bool full_step_velocity = SecondOrderT && (DampedT || viscous || tangential_damped);
  static constexpr bool rolling = FrictionT && RollingT;
  using Law = LawT;
  using State = std::conditional_t<rolling, RollingPairState, PairState>;
  // A pair state must be kept from step to step only for bridges or tangential springs.
  static constexpr bool stateful = WetT || FrictionT;
};

enum class Category { None = 0, Contact = 1, Bridge = 2 };

// A pair already known not to touch (e.g. from its squared distance): a bridge or nothing.
template <class F>
inline Category classify_apart(const PairParams &p, double gap, const PairState &s)
{
  if constexpr (F::wet) {
    if (gap <= p.rupture_distance && (s.bridge != 0.0 || !p.hysteresis)) return Category::Bridge;
  }
  return Category::None;
}

template <class F>
inline Category classify(const PairParams &p, double gap, const PairState &s)
{
  if (gap <= 0.0) return Category::Contact;
  return classify_apart<F>(p, gap, s);
}

// classify()'s contact test (gap <= 0) on the squared centre distance, without its square root
// (the neighbour loop: the root runs in the vectorised block law); it may differ from gap <= 0
// only by the rounding of a pair at exactly zero gap, where every force is zero.
inline bool touching(double distance_squared, double radius_sum)
{
  return distance_squared <= radius_sum * radius_sum;
}

// Full kinematics of a pair in contact.
struct ContactInput {
  Vec3 n;
  double gap;              // <= 0
  double radius_i, radius_j;
  double reduced_mass;     // m_i m_j / (m_i + m_j)
  Vec3 relative_velocity;  // v_i - v_j (centres)
  Vec3 omega_i, omega_j;
  double dt;               // 0 = evaluate without advancing the state
  double time;             // for contact and bridge birth times
  // Full-step velocity only (F::full_step_velocity). Velocity Verlet gives the forces of step n
  // the half-step velocities v(n - 1/2); the viscous forces need v(n). The caller's estimate of
  // (v_i - v_j)(n) - (v_i - v_j)(n - 1/2): dt/2 (f_i/m_i - f_j/m_j) of step n - 1. Only the
  // viscous forces (damping, bridge) use it: the tangential spring integrates the half-step
  // velocity, which is the midpoint of the step it advances.
  Vec3 full_step_correction{};
  double damping_dt = 0.0;    // the step the viscous force acts over (also in setup, where dt = 0)
  // With the tangential dashpot at second order (F::full_step_spin) the same for the spins:
  // omega(n) - omega(n - 1/2) of each grain, dt/2 torque/I of step n - 1.
  Vec3 spin_correction_i{}, spin_correction_j{};
  double mass_i = 0.0, mass_j = 0.0;    // (F::rolling: the rolling dashpot's inertia)
};

// What the adapter needs of a bridge between separated grains.
struct BridgeInput {
  double gap;              // in (0, D0]
  double radius_i, radius_j;
  double time;
  double approach_speed = 0.0;    // (v_i - v_j).n, for the viscous force (full step: see above)
};

struct PairForce {
  Category category = Category::None;
  double elastic = 0.0;      // F_N^e
  double viscous = 0.0;      // F_N^v of the contact's damping
  double capillary = 0.0;    // attraction magnitude
  double lubrication = 0.0;  // the bridge's viscous force (law/lubrication.h)
  Vec3 tangential;           // on i
  bool sliding = false;
  // Total force on i is normal() n + tangential. Torques: lever_i n x tangential on i and
  // lever_j n x tangential on j.
  double lever_i = 0.0, lever_j = 0.0;
  Vec3 moment;               // (F::rolling) the rolling and twisting moment on i; j gets -moment
  double normal() const { return capillary - elastic - viscous - lubrication; }
};

// The rolling and twisting springs of a contact at this step (law/rolling.h), from the tangential
// stiffnesses K_T of this step and the last, and the normal ones, whose ratio to 2 E* is the
// contact radius. twisting is 0 or 1 (pair_coeff ... twisting marshall): branch-free, so that
// the block law vectorises.
inline RotationalSprings rotational_springs(const PairParams &p, double Rstar, double inertia,
                                            double kt_new, double kt_old, double kn_new, double kn_old,
                                            double elastic_force, double tangential_gamma)
{
  RotationalSprings k;
  k.rolling_stiffness = rolling_stiffness(kt_new, Rstar);
  k.rolling_stiffness_old = rolling_stiffness(kt_old, Rstar);
  k.rolling_damping = tangential_damping_coefficient(p.rolling_damping, inertia, k.rolling_stiffness);
  k.rolling_bound = rolling_bound(p.rolling_friction, Rstar, elastic_force);
  const double a = contact_radius(kn_new, p.effective_modulus), a_old = contact_radius(kn_old, p.effective_modulus);
  k.twisting_stiffness = p.twisting * twisting_stiffness(kt_new, a);
  k.twisting_stiffness_old = p.twisting * twisting_stiffness(kt_old, a_old);
  k.twisting_damping = p.twisting * 0.5 * tangential_gamma * a * a;
  k.twisting_bound = p.twisting * twisting_bound(p.friction, a, elastic_force);
  return k;
}

// losses (optional): where the tangential spring's energy went in this update (energy ledger);
// rotational_losses (F::rolling, optional) that of the rolling and twisting springs.
template <class F>
inline PairForce contact(const PairParams &p, const ContactInput &in, typename F::State &s,
                         TangentialLosses *losses = nullptr, RotationalLosses *rotational_losses = nullptr)
{
  PairForce out;
  out.category = Category::Contact;
  // One division serves R* = R_i R_j / (R_i + R_j) and the lever arms.
  const double inverse_radius_sum = 1.0 / (in.radius_i + in.radius_j);
  const double Rstar = in.radius_i * in.radius_j * inverse_radius_sum;
  const double overlap = -in.gap;
  const HertzResult hertz = elastic_normal_force(p.effective_modulus, Rstar, overlap);
  out.elastic = hertz.force;

  if constexpr (F::friction) {
    // Lever arms split the centre distance r in the ratio of the radii (l_i + l_j = r), so a
    // rigid rotation of the pair has zero sliding velocity and the pair torques balance the
    // moment of the tangential forces exactly (angular momentum is conserved).
    const double r = in.radius_i + in.radius_j + in.gap;
    const double scale = r * inverse_radius_sum;
    out.lever_i = scale * in.radius_i;
    out.lever_j = scale * in.radius_j;
    const Vec3 lever = out.lever_i * in.omega_i + out.lever_j * in.omega_j;
    const Vec3 vc = in.relative_velocity + cross(lever, in.n);
    const Vec3 vt = vc - dot(vc, in.n) * in.n;
    // the pair axis turns at n x dn/dt = -(n x (v_i - v_j)) / r, and spins about n
    const double inverse_distance = 1.0 / r;
    const Vec3 rotation = (0.5 * dot(in.omega_i + in.omega_j, in.n)) * in.n -
        inverse_distance * cross(in.n, in.relative_velocity);
    const double previous = s.contact != 0.0 ? s.normal_stiffness : hertz.stiffness;
    const Vec3 stored = s.contact != 0.0 ? s.tangential_force : Vec3{};
    double stiffness_time = -1.0;    // first order: K_T,new dt
    if constexpr (F::second_order) {
      // the step where the grains touch holds the contact since the touch, overlap / approach
      // speed (the half-step speed is the mean one over the step) before its end, with K_T
      // grown from 0 (a new record of grains that already overlapped at the last step, e.g.
      // created so, counts the whole step at its K_T)
      double time = in.dt, before = previous;
      if (s.contact == 0.0) {
        const double approach = dot(in.relative_velocity, in.n);
        if (approach * in.dt > overlap) {
          time = overlap / approach;
          before = 0.0;
        }
      }
      stiffness_time = step_stiffness_time(p.stiffness_ratio * hertz.stiffness, p.stiffness_ratio * before, time);
    }
    TangentialDashpot dashpot{0.0, vt};
    if constexpr (F::tangential_damped) {
      // the velocity of the contact point at the step (full step: the spins' and the centres'
      // corrections), and the coefficient, ~ overlap^(1/4), averaged over the step as the
      // normal damping's
      double factor = 1.0;
      if constexpr (F::full_step_spin) {
        const Vec3 u = in.relative_velocity + in.full_step_correction +
            cross(lever + out.lever_i * in.spin_correction_i + out.lever_j * in.spin_correction_j, in.n);
        dashpot.velocity = u - dot(u, in.n) * in.n;
        factor = step_averaged_damping_factor(overlap, std::fabs(dot(u, in.n)) * in.damping_dt);
      }
      dashpot.coefficient = factor * tangential_damping_coefficient(p.tangential_damping, in.reduced_mass,
                                                                    p.stiffness_ratio * hertz.stiffness);
    }
    const TangentialResult t =
        tangential_force(stored, in.n, vt, rotation, in.dt, p.stiffness_ratio, hertz.stiffness,
                         previous, hertz.force, p.friction, losses, stiffness_time,
                         F::tangential_damped ? &dashpot : nullptr);
    out.tangential = t.force;
    out.sliding = t.sliding;
    s.tangential_force = t.spring;
    if constexpr (F::rolling) {
      const double kt_new = p.stiffness_ratio * hertz.stiffness, kt_old = p.stiffness_ratio * previous;
      const double inertia = reduced_rolling_inertia(in.mass_i, in.radius_i, in.mass_j, in.radius_j);
      const RotationalSprings k = rotational_springs(p, Rstar, inertia, kt_new, kt_old, hertz.stiffness,
                                                     previous, hertz.force, dashpot.coefficient);
      RotationalState held = s.contact != 0.0 ? s.rotation : RotationalState{};
      const RotationalResult m =
          rotational_moments(k, in.n, in.omega_i - in.omega_j, rotation, in.dt, held, rotational_losses);
      s.rotation = held;
      out.moment = m.moment;
    }
  }

  if constexpr (F::full_step_damping) {
    const double approach = dot(in.relative_velocity + in.full_step_correction, in.n);
    out.viscous = step_averaged_damping_factor(overlap, std::fabs(approach) * in.damping_dt) *
        viscous_normal_force(p.damping, in.reduced_mass, hertz.stiffness, approach);
  } else if constexpr (F::damped) {
    out.viscous = viscous_normal_force(p.damping, in.reduced_mass, hertz.stiffness,
                                       dot(in.relative_velocity, in.n));
  }

  if constexpr (F::wet) {
    // branch-free: with the parameters shared by a block, a branch on p.wet() keeps GCC from
    // vectorising the block loop
    const bool wet = p.wet();
    out.capillary = wet ? tensile_strength(p.tension_cos, Rstar) : 0.0;
    if constexpr (F::viscous) {
      const Vec3 u = F::full_step_velocity ? in.relative_velocity + in.full_step_correction
                                           : in.relative_velocity;
      // none on a dry pair; a pair without viscosity has h_min 0: evaluated with eta 0 at
      // h_min 1 instead, it gives 0 x finite = 0 (selects of the operands, not of the call,
      // keep the loop vectorised with parameters shared by the block)
      const double viscosity = wet ? p.viscosity : 0.0;
      const double min_gap = p.viscosity > 0.0 ? p.min_gap : 1.0;
      out.lubrication = lubrication_force(viscosity, Rstar, p.volume, in.gap, min_gap, dot(u, in.n));
    }
    const bool forms = wet && s.bridge == 0.0;
    s.bridge_birth = forms ? in.time : s.bridge_birth;
    s.bridge = wet ? 1.0 : 0.0;
  } else {
    // a dry pair holds no bridge: the flags a wet run left (a dried sample, a dry run from a
    // wet state) go at the pair's first contact update instead of being counted as breaking
    s.bridge = 0.0;
  }

  if (s.contact == 0.0) {
    s.contact = 1.0;
    s.contact_birth = in.time;
  }
  s.normal_stiffness = hertz.stiffness;
  return out;
}

// A bridge between separated grains: attraction only; the contact (and its tangential spring)
// is over, so that part of the state is reset.
template <class F>
inline PairForce bridge(const PairParams &p, const BridgeInput &in, typename F::State &s)
{
  PairForce out;
  out.category = Category::Bridge;
  if constexpr (F::wet) {
    using Law = typename F::Law;
    const double Rstar = effective_radius(in.radius_i, in.radius_j);
    out.capillary =
        Law::force(tensile_strength(p.tension_cos, Rstar), in.gap, Law::decay(p.volume, Rstar));
    if constexpr (F::viscous)
      out.lubrication = p.viscosity > 0.0
          ? lubrication_force(p.viscosity, Rstar, p.volume, in.gap, p.min_gap, in.approach_speed)
          : 0.0;
    if (s.bridge == 0.0) {    // only without hysteresis
      s.bridge = 1.0;
      s.bridge_birth = in.time;
    }
  }
  s.tangential_force = Vec3{};
  s.normal_stiffness = 0.0;
  s.contact = 0.0;
  s.contact_birth = 0.0;
  if constexpr (F::rolling) s.rotation = RotationalState{};
  return out;
}

template <class State> inline void separate(State &s) { s = State{}; }

}    // namespace granular_wet
