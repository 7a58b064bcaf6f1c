// GRANULAR-WET: the energy ledger of the pair kernel (compute granular/wet/energy).
//
// Units are those of force x length. STORED energies belong to the pairs as they are at the
// current step and are recounted at every step; DISSIPATED energies are sums over the steps
// since the ledger was switched on. With W the work of the boundaries and K the kinetic energy
// (translation about the streaming profile plus rotation),
//   W = delta(K + stored) + dissipated
// up to the time-integration error, which is what stress/stress.py checks.
//   capillary  the bridge energy of law/capillary.h (<= 0, zero at the rupture distance)
//   viscous    work of the normal damping. The force at step k is c_k v_(k-1/2) with
//              c = 2 zeta sqrt(m* K_N); velocity Verlet's trapezoid of c v over the steps is,
//              to second order in dt, sum v_(k-1/2)^2 dt (3 c_k + c_(k-1)) / 4 (summation by
//              parts); c_(k-1) comes from the overlap one step back, overlap - v_n dt
//              (K_N ~ overlap^(1/2)), so a scene without per-pair state has it too; the sum
//              by parts leaves c_N v_(N+1/2)^2 dt / 4 at the step after the last contact step N,
//              booked when the state says a contact ended (a dry frictionless scene has no
//              state: there that term, of order dt^(5/4), is missing).
//              With the full-step damping (kernel.h) the force is F_k = c_k u_k, u_k the
//              estimate of v_k, and the trapezoid F_k (v_(k-1/2) + v_(k+1/2)) dt / 2 is
//              F_k u_k dt to second order (u_k is the midpoint of the two half steps up to
//              dt (a_k - a_(k-1)) / 2): each step books its own work, nothing is left at the
//              end of a contact
//   sliding    Coulomb clips, stiffness: K_T changes and Elata-Berryman rescales, plus the spring
//              energy left when a contact ends (law/mindlin.h)
//   bridge     -U of each bridge at its formation: with hysteresis, the energy a bridge gives
//              up when it forms on contact and never gets back when it breaks at D0. The force
//              jumps at formation (0 -> F0) and at rupture (f(D0) -> 0), and velocity Verlet
//              applies each new force over half of the step before: the ledger books the jumps
//              at mid-step, which keeps the balance second order in dt
//   lubrication  work of the bridges' viscous force (law/lubrication.h), F_k u_k dt with u_k the
//              approach speed the force used: second order with the full-step velocity, as the
//              damping's; at time order 1 (u_k the half-step speed) first order
//   tangential_viscous  the tangential dashpot's loss (law/mindlin.h, TangentialLosses::dashpot):
//              -F_k . u_k dt sticking, u_k the contact point's tangential velocity the force used;
//              second order with the full-step velocity and spins, first order at time order 1.
//              The spring's energy is that of the stored spring force, not of the force felt
//   rotational_elastic, rotational  (rolling resistance, law/rolling.h) the energy of the
//              rolling and twisting springs, |M|^2 / (2 k), stored; and what their sliders,
//              dashpots and stiffness changes took, plus the springs' energy left when a contact
//              ends, dissipated (first order in dt, as their dashpots)
#pragma once

#include "capillary.h"
#include "kernel.h"
#include "mindlin.h"
#include "rolling.h"

#include <cmath>

namespace granular_wet {

struct EnergyLedger {
  double normal_elastic = 0.0;        // stored: sum of (2/5) F_N^e overlap
  double tangential_elastic = 0.0;    // stored: sum of |F_T|^2 / (2 K_T)
  double capillary = 0.0;             // stored: sum of bridge energies
  double viscous = 0.0;               // dissipated
  double sliding = 0.0;               // dissipated
  double stiffness = 0.0;             // dissipated
  double bridge = 0.0;                // dissipated
  double lubrication = 0.0;           // dissipated
  double tangential_viscous = 0.0;    // dissipated
  double rotational_elastic = 0.0;    // stored: the rolling and twisting springs
  double rotational = 0.0;            // dissipated: by the rolling and twisting elements

  void clear_stored() { normal_elastic = tangential_elastic = capillary = rotational_elastic = 0.0; }
  double stored() const { return normal_elastic + tangential_elastic + capillary + rotational_elastic; }
  double dissipated() const
  {
    return viscous + sliding + stiffness + bridge + lubrication + tangential_viscous + rotational;
  }
};
constexpr int energy_ledger_size = sizeof(EnergyLedger) / sizeof(double);

// One pair in contact after contact(): pf its forces, s its updated state, losses what
// contact() reported for its spring, approach_speed (v_i - v_j).n at the half step, formed
// whether the bridge was born in this update; with the full-step velocity also the full-step
// approach speed the viscous forces used.
// dt = 0 (a setup evaluation) counts the stored energies only. The weight is 1/2 for a pair
// that two ranks both evaluate (newton off across a rank boundary).
template <class F>
inline void account_contact(EnergyLedger &e, const PairParams &p, const PairForce &pf,
                            const PairState &s, const TangentialLosses &losses, double gap,
                            double radius_i, double radius_j, double approach_speed,
                            bool formed, double dt, double weight,
                            double full_step_approach_speed = 0.0)
{
  e.normal_elastic += weight * elastic_normal_energy(pf.elastic, -gap);
  if constexpr (F::friction)
    e.tangential_elastic +=
        weight * tangential_elastic_energy(s.tangential_force, p.stiffness_ratio * s.normal_stiffness);
  double u_cap = 0.0;
  if constexpr (F::wet) {
    if (pf.capillary > 0.0) {
      using Law = typename F::Law;
      const double c = Law::decay(p.volume, effective_radius(radius_i, radius_j));
      u_cap = bridge_energy<Law>(pf.capillary, gap, c, p.rupture_distance);
      e.capillary += weight * u_cap;
    }
  }
  if (dt > 0.0) {
    if constexpr (F::damped) {
      if constexpr (F::full_step_damping) {
        e.viscous += weight * pf.viscous * full_step_approach_speed * dt;
      } else {
        const double overlap = -gap, before = overlap - approach_speed * dt;
        const double c_ratio = before > 0.0 && overlap > 0.0 ? std::sqrt(std::sqrt(before / overlap)) : 0.0;
        e.viscous += weight * pf.viscous * approach_speed * dt * (0.75 + 0.25 * c_ratio);
      }
    }
    if constexpr (F::viscous)
      e.lubrication += weight * pf.lubrication *
          (F::full_step_velocity ? full_step_approach_speed : approach_speed) * dt;
    e.sliding += weight * losses.sliding;
    e.stiffness += weight * losses.stiffness;
    if constexpr (F::tangential_damped) e.tangential_viscous += weight * losses.dashpot;
    if (formed) e.bridge -= weight * (u_cap + 0.5 * pf.capillary * approach_speed * dt);
  }
}

// A bridge between separated grains after bridge(); spring_left is the tangential energy the
// pair held at its last contact step (its spring is gone now); lubrication_speed the approach
// speed its viscous force used (BridgeInput::approach_speed).
template <class F>
inline void account_bridge(EnergyLedger &e, const PairParams &p, const PairForce &pf, double gap,
                           double radius_i, double radius_j, double approach_speed,
                           double spring_left, bool formed, double dt, double weight,
                           double lubrication_speed = 0.0)
{
  if constexpr (F::wet) {
    using Law = typename F::Law;
    const double F0 = tensile_strength(p.tension_cos, effective_radius(radius_i, radius_j));
    const double c = Law::decay(p.volume, effective_radius(radius_i, radius_j));
    const double u_cap = bridge_energy<Law>(F0, gap, c, p.rupture_distance);
    e.capillary += weight * u_cap;
    if (dt > 0.0) {
      if constexpr (F::viscous) e.lubrication += weight * pf.lubrication * lubrication_speed * dt;
      e.stiffness += weight * spring_left;
      if (formed) e.bridge -= weight * (u_cap + 0.5 * pf.capillary * approach_speed * dt);
    }
  }
}

// A bridge found broken (gap beyond D0) at this step: at the previous step the pair was at
// gap - separation (separation = -(v_i - v_j).n dt > 0) with the bridge energy U and force f
// there; the grains have since done the work -f separation / 2 against it (half a step of the
// old force), and U is gone from the stored energies. What is neither is booked as dissipated.
template <class F>
inline double rupture_loss(const PairParams &p, double gap, double separation, double radius_i,
                           double radius_j)
{
  if constexpr (F::wet) {
    using Law = typename F::Law;
    const double Rstar = effective_radius(radius_i, radius_j);
    const double F0 = tensile_strength(p.tension_cos, Rstar);
    const double c = Law::decay(p.volume, Rstar);
    double before = gap - separation;
    if (before > p.rupture_distance) before = p.rupture_distance;
    const double f = before > 0.0 ? Law::force(F0, before, c) : F0;
    return bridge_energy<Law>(F0, before, c, p.rupture_distance) + 0.5 * f * separation;
  }
  return 0.0;
}

// The viscous term left at the end of a contact (see the header): last_stiffness the K_N of
// its last contact step, approach_speed (v_i - v_j).n now (half step).
template <class F>
inline double contact_end_viscous(const PairParams &p, double reduced_mass, double last_stiffness,
                                  double approach_speed, double dt)
{
  if constexpr (F::full_step_damping) return 0.0;    // (each step booked its own work)
  return 0.5 * dt * p.damping * std::sqrt(reduced_mass * last_stiffness) * approach_speed *
      approach_speed;
}

// The spring energy a pair holds in its state (before an update that may end the contact).
inline double stored_spring_energy(const PairParams &p, const PairState &s)
{
  return s.contact != 0.0
      ? tangential_elastic_energy(s.tangential_force, p.stiffness_ratio * s.normal_stiffness)
      : 0.0;
}

// The energy of the rolling and twisting springs of a contact's record (RollingPairState), with
// their stiffnesses from the record's K_N: k_r = K_T R*^2, k_tw = K_T a^2 / 2 (law/rolling.h).
inline double rotational_spring_energy(const PairParams &p, const RollingPairState &s, double Rstar)
{
  if (s.contact == 0.0) return 0.0;
  const double kt = p.stiffness_ratio * s.normal_stiffness;
  const double a = contact_radius(s.normal_stiffness, p.effective_modulus);
  const Vec3 twist{0.0, 0.0, s.rotation.twisting};
  return tangential_elastic_energy(s.rotation.rolling, rolling_stiffness(kt, Rstar)) +
      tangential_elastic_energy(twist, p.twisting * twisting_stiffness(kt, a));
}

// A contact's rolling and twisting after contact(): their springs' energy (stored) and, for an
// advancing step (dt > 0), what their elements took (law/rolling.h's RotationalLosses).
inline void account_rotation(EnergyLedger &e, const PairParams &p, const RollingPairState &s,
                             const RotationalLosses &losses, double Rstar, double dt, double weight)
{
  e.rotational_elastic += weight * rotational_spring_energy(p, s, Rstar);
  if (dt > 0.0) e.rotational += weight * (losses.stiffness + losses.slip + losses.dashpot);
}

}    // namespace granular_wet
