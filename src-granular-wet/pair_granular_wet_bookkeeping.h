/* ----------------------------------------------------------------------
   GRANULAR-WET package: the bookkeeping of pair style granular/wet, apart from its
   kinematics and its law: what the energy ledger (law/energy.h), the lifetime computes and
   the tallies of compute granular/wet/stress and coordination make of one pair's event (a
   pair lost, a distant bridge, a contact whose law has run). Included by
   pair_granular_wet.cpp only, after its using-directives for LAMMPS_NS and granular_wet;
   LEDGER and TALLY select it at compile time, so a scene that asks for none of it runs none
   of it. The functions eval's loop calls are always inlined: out of line (GCC's choice for a
   loop this large) the kernel ran 5-13 % slower (bench/ab.py, dry and wet).
------------------------------------------------------------------------- */
#pragma once

// Energy ledger of a pair whose record is cleared at this (advancing) step: the spring it held,
// and a bridge that broke (law/energy.h). del = x_i - x_j.
template <class F>
void PairGranularWet::account_pair_lost(const granular_wet::PairParams &p,
                                        const typename F::State &s, int i, int j,
                                        double delx, double dely, double delz, double weight)
{
  ledger.stiffness += weight * stored_spring_energy(p, s);
  if constexpr (F::rolling)
    ledger.rotational += weight * rotational_spring_energy(p, s, effective_radius(atom->radius[i], atom->radius[j]));
  const double r = std::sqrt(delx * delx + dely * dely + delz * delz);
  const double separating = -approach_speed(i, j, Vec3{-delx / r, -dely / r, -delz / r});
  if constexpr (F::damped)
    if (s.contact != 0.0) ledger.viscous += weight * contact_end<F>(p, s, i, j, -separating);
  if constexpr (F::wet) {
    if (s.bridge != 0.0) {
      const double gap = r - atom->radius[i] - atom->radius[j];
      ledger.bridge += weight * rupture_loss<F>(p, gap, separating * update->dt, atom->radius[i], atom->radius[j]);
    }
  }
}

template <class F>
double PairGranularWet::contact_end(const granular_wet::PairParams &p, const granular_wet::PairState &s,
                                    int i, int j, double approach) const
{
  const double *rmass = atom->rmass;
  return contact_end_viscous<F>(p, rmass[i] * rmass[j] / (rmass[i] + rmass[j]), s.normal_stiffness,
                                approach, update->dt);
}

// A pair whose record is cleared at this advancing step: the ledger's share of what it held,
// the lifetimes it ends, and the record emptied.
template <class F, bool LEDGER>
__attribute__((always_inline)) inline void
PairGranularWet::lose_pair(const PairParams &p, typename F::State &s, int i, int j, double delx,
                           double dely, double delz, double weight, double ledger_dt, double time)
{
  if constexpr (LEDGER)
    if (ledger_dt > 0.0) account_pair_lost<F>(p, s, i, j, delx, dely, delz, weight);
  if (!lifetime_sinks.empty()) report_endings(s, PairState{}, time, weight);
  separate(s);
}

// The force of a bridge between separated grains, at once, and what the ledger and the
// lifetime counts make of it and of the contact it may just have left.
template <class F, bool LEDGER>
__attribute__((always_inline)) inline PairForce
PairGranularWet::distant_bridge(const PairParams &p, typename F::State &s, int i, int j, const Vec3 &n,
                                double gap, double weight, [[maybe_unused]] double ledger_dt,
                                double time, bool track_lifetimes)
{
  const PairState before = s;
  if constexpr (LEDGER && F::damped)
    if (s.contact != 0.0 && ledger_dt > 0.0)
      ledger.viscous += weight * contact_end<F>(p, s, i, j, approach_speed(i, j, n));
  [[maybe_unused]] const double spring_left = LEDGER && s.contact != 0.0 ? stored_spring_energy(p, s) : 0.0;
  if constexpr (LEDGER && F::rolling)
    if (ledger_dt > 0.0)
      ledger.rotational += weight * rotational_spring_energy(p, s, effective_radius(atom->radius[i], atom->radius[j]));
  const BridgeInput in = bridge_input<F>(i, j, gap, n, time);
  const PairForce force = bridge<F>(p, in, s);
  if constexpr (LEDGER) {
    const bool formed = before.bridge == 0.0 && s.bridge != 0.0;
    const double approach = formed ? approach_speed(i, j, n) : 0.0;
    account_bridge<F>(ledger, p, force, gap, in.radius_i, in.radius_j, approach, spring_left, formed,
                      ledger_dt, weight, in.approach_speed);
  }
  if constexpr (F::stateful)
    if (track_lifetimes && before.contact != s.contact) report_endings(before, s, time, weight);
  return force;
}

// A contact whose law has run in the block: its advanced state back to the store (advancing
// steps: e.record), the lifetimes it ends and the ledger's account of it.
template <class F, bool LEDGER>
__attribute__((always_inline)) inline void
PairGranularWet::record_contact(const Pending &e, int k, const PairForce &pf, double weight,
                                [[maybe_unused]] double ledger_dt, double time,
                                bool track_lifetimes)
{
  const ContactBlock &b = *block;
  const typename F::State s = b.state<F>(k);
  // (until it is written back, the record holds the state before this update)
  [[maybe_unused]] const bool had_bridge = e.record && e.record->bridge != 0.0;
  if (e.record) {
    if (track_lifetimes && e.record->contact != s.contact) report_endings(*e.record, s, time, weight);
    *static_cast<typename F::State *>(e.record) = s;
  }
  if constexpr (LEDGER) {
    const PairParams &p = params[atom->type[e.i]][atom->type[e.j]];
    TangentialLosses losses{b.loss_stiffness[k], b.loss_sliding[k]};
    if constexpr (F::tangential_damped) losses.dashpot = b.loss_dashpot[k];
    const Vec3 n = b.normal(k);
    account_contact<F>(ledger, p, pf, s, losses, b.gap[k], b.radius_i[k], b.radius_j[k],
                       dot(b.relative_velocity(k), n), !had_bridge && s.bridge != 0.0, ledger_dt, weight,
                       dot(b.relative_velocity(k) + b.full_step_correction(k), n));
    if constexpr (F::rolling)
      account_rotation(ledger, p, s,
                       RotationalLosses{b.loss_rotational_stiffness[k], b.loss_rotational_slip[k],
                                        b.loss_rotational_dashpot[k]},
                       effective_radius(b.radius_i[k], b.radius_j[k]), ledger_dt, weight);
  }
}

// The pair's share of the stress parts and the counts of compute granular/wet/stress and
// coordination (del = x_i - x_j).
template <class F>
__attribute__((always_inline)) inline void
PairGranularWet::tally_pair(const Pending &e, const PairForce &pf, const Vec3 &n, bool in_contact,
                            double w)
{
  auto add = [&](Part part, Vec3 fv) {
    double *t = tallies.virial[part];
    t[0] += w * e.delx * fv.x;
    t[1] += w * e.dely * fv.y;
    t[2] += w * e.delz * fv.z;
    t[3] += w * e.delx * fv.y;
    t[4] += w * e.delx * fv.z;
    t[5] += w * e.dely * fv.z;
  };
  if (in_contact) {
    tallies.contacts += w;
    if constexpr (F::wet)
      if (params[atom->type[e.i]][atom->type[e.j]].rupture_distance > 0.0) tallies.bridged_contacts += w;
    const double viscous = F::viscous ? pf.viscous + pf.lubrication : pf.viscous;
    add(NORMAL_CONTACT, -(pf.elastic + viscous) * n);
    add(CAPILLARY_CONTACT, pf.capillary * n);
    add(TANGENTIAL, pf.tangential);
  } else {
    tallies.distant_bridges += w;
    add(CAPILLARY_DISTANT, pf.capillary * n);
    if constexpr (F::viscous) add(VISCOUS_DISTANT, -pf.lubrication * n);
  }
}

inline void PairGranularWet::report_endings(const PairState &before, const PairState &after, double time,
                                     double weight) const
{
  for (LifetimeSink *sink : lifetime_sinks) {
    if (before.bridge != 0.0 && after.bridge == 0.0)
      sink->pair_ended(true, before.bridge_birth, time, weight);
    if (before.contact != 0.0 && after.contact == 0.0)
      sink->pair_ended(false, before.contact_birth, time, weight);
  }
}
