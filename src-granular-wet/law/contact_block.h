// GRANULAR-WET: the contact law over a block of pairs at once.
//
// contact<F>() (kernel.h) is the law, one pair at a time. Run pair after pair inside the
// neighbour loop it is latency-bound: each pair's chain of square roots and divisions waits on
// the one before, between loads of the neighbour's data and stores of its forces. Here the
// inputs and the state of up to block_capacity contacts are laid out as arrays (structure of
// arrays), and one loop runs contact<F>() on them. The law is branch-free enough for the
// compiler to if-convert it, so the loop runs several contacts per vector instruction, provided
// the translation unit includes law/vectorise.h first (tests/lammps/test_plugin.py checks it).
// The law is the same code: a block gives, pair by pair, what contact<F>() gives (tests/law).
#pragma once

#include "kernel.h"

#include <cmath>

namespace granular_wet {

constexpr int block_capacity = 32;
// Each array is padded so that arrays do not start a multiple of 4 KiB apart: loads from one
// and stores to another would then look alike to the processor's store forwarding (4K aliasing).
constexpr int block_stride = block_capacity + 4;

struct ContactBlock {
  int size = 0;
  // inputs: the centre-to-centre vector x_j - x_i and its square; then those of ContactInput:
  // radii, reduced mass, relative velocity v_i - v_j, the spins and the full-step correction
  double dx[block_stride], dy[block_stride], dz[block_stride], distance_squared[block_stride];
  double radius_i[block_stride], radius_j[block_stride];
  double reduced_mass[block_stride];
  double vx[block_stride], vy[block_stride], vz[block_stride];
  double wix[block_stride], wiy[block_stride], wiz[block_stride];
  double wjx[block_stride], wjy[block_stride], wjz[block_stride];
  double cx[block_stride], cy[block_stride], cz[block_stride];
  double sxi[block_stride], syi[block_stride], szi[block_stride];    // (F::full_step_spin)
  double sxj[block_stride], syj[block_stride], szj[block_stride];
  double mass_i[block_stride], mass_j[block_stride];    // (F::rolling)
  // per-pair parameters, when the pairs of a block do not all share one PairParams
  double modulus[block_stride], stiffness_ratio[block_stride], friction[block_stride];
  double damping[block_stride], tension_cos[block_stride], rupture_distance[block_stride];
  double volume[block_stride], viscosity[block_stride], min_gap[block_stride];    // (F::viscous)
  double tangential_damping[block_stride];    // (F::tangential_damped)
  double rolling_friction[block_stride], rolling_damping[block_stride], twisting[block_stride];    // (F::rolling)
  // the pair state (PairState), read and advanced in place
  double ftx[block_stride], fty[block_stride], ftz[block_stride];
  double normal_stiffness[block_stride], bridge[block_stride], contact[block_stride];
  double bridge_birth[block_stride], contact_birth[block_stride];
  double rolling_x[block_stride], rolling_y[block_stride], rolling_z[block_stride];    // (F::rolling)
  double twisting_moment[block_stride];
  // outputs: the unit normal and the gap of ContactInput (the distance's square root and its
  // reciprocal run here, vectorised, not in the neighbour loop), PairForce and, on request, the
  // tangential losses (TangentialLosses)
  double nx[block_stride], ny[block_stride], nz[block_stride], gap[block_stride];
  double elastic[block_stride], viscous[block_stride], capillary[block_stride];
  double lubrication[block_stride];    // (F::viscous)
  double tx[block_stride], ty[block_stride], tz[block_stride];
  double lever_i[block_stride], lever_j[block_stride];
  double loss_stiffness[block_stride], loss_sliding[block_stride];
  double loss_dashpot[block_stride];    // (F::tangential_damped)
  double mx[block_stride], my[block_stride], mz[block_stride];    // (F::rolling) PairForce::moment
  double loss_rotational_stiffness[block_stride], loss_rotational_slip[block_stride];    // (F::rolling)
  double loss_rotational_dashpot[block_stride];

  bool full() const { return size == block_capacity; }

  template <class F> void set_params(int k, const PairParams &p)
  {
    modulus[k] = p.effective_modulus;
    stiffness_ratio[k] = p.stiffness_ratio;
    friction[k] = p.friction;
    damping[k] = p.damping;
    tension_cos[k] = p.tension_cos;
    rupture_distance[k] = p.rupture_distance;
    if constexpr (F::viscous) {
      volume[k] = p.volume;
      viscosity[k] = p.viscosity;
      min_gap[k] = p.min_gap;
    }
    if constexpr (F::tangential_damped) tangential_damping[k] = p.tangential_damping;
    if constexpr (F::rolling) {
      rolling_friction[k] = p.rolling_friction;
      rolling_damping[k] = p.rolling_damping;
      twisting[k] = p.twisting;
    }
  }
  // (contact<F>() reads no other field of PairParams)
  template <class F> PairParams params(int k) const
  {
    PairParams p;
    p.effective_modulus = modulus[k];
    p.stiffness_ratio = stiffness_ratio[k];
    p.friction = friction[k];
    p.damping = damping[k];
    p.tension_cos = tension_cos[k];
    p.rupture_distance = rupture_distance[k];
    if constexpr (F::viscous) {
      p.volume = volume[k];
      p.viscosity = viscosity[k];
      p.min_gap = min_gap[k];
    }
    if constexpr (F::tangential_damped) p.tangential_damping = tangential_damping[k];
    if constexpr (F::rolling) {
      p.rolling_friction = rolling_friction[k];
      p.rolling_damping = rolling_damping[k];
      p.twisting = twisting[k];
    }
    return p;
  }
  template <class F> void set_state(int k, const typename F::State &s)
  {
    ftx[k] = s.tangential_force.x;
    fty[k] = s.tangential_force.y;
    ftz[k] = s.tangential_force.z;
    normal_stiffness[k] = s.normal_stiffness;
    bridge[k] = s.bridge;
    contact[k] = s.contact;
    bridge_birth[k] = s.bridge_birth;
    contact_birth[k] = s.contact_birth;
    if constexpr (F::rolling) {
      rolling_x[k] = s.rotation.rolling.x;
      rolling_y[k] = s.rotation.rolling.y;
      rolling_z[k] = s.rotation.rolling.z;
      twisting_moment[k] = s.rotation.twisting;
    }
  }
  template <class F> typename F::State state(int k) const
  {
    typename F::State s;
    s.tangential_force = {ftx[k], fty[k], ftz[k]};
    s.normal_stiffness = normal_stiffness[k];
    s.bridge = bridge[k];
    s.contact = contact[k];
    s.bridge_birth = bridge_birth[k];
    s.contact_birth = contact_birth[k];
    if constexpr (F::rolling) {
      s.rotation.rolling = {rolling_x[k], rolling_y[k], rolling_z[k]};
      s.rotation.twisting = twisting_moment[k];
    }
    return s;
  }
  template <class F> PairForce force(int k) const
  {
    PairForce f;
    f.category = Category::Contact;
    f.elastic = elastic[k];
    f.viscous = viscous[k];
    f.capillary = capillary[k];
    if constexpr (F::viscous) f.lubrication = lubrication[k];
    f.tangential = {tx[k], ty[k], tz[k]};
    f.lever_i = lever_i[k];
    f.lever_j = lever_j[k];
    if constexpr (F::rolling) f.moment = {mx[k], my[k], mz[k]};
    return f;
  }
  Vec3 normal(int k) const { return {nx[k], ny[k], nz[k]}; }
  Vec3 relative_velocity(int k) const { return {vx[k], vy[k], vz[k]}; }
  Vec3 full_step_correction(int k) const { return {cx[k], cy[k], cz[k]}; }
};

// contact<F>() on contact k of the block: p its parameters, dt, damping_dt and time as in
// ContactInput. With LossesT, loss_stiffness and loss_sliding receive TangentialLosses (and the
// loss_rotational_* arrays RotationalLosses).
template <class F, bool LossesT>
inline void contact_in_block(ContactBlock &b, int k, const PairParams &p, double dt, double damping_dt,
                             double time)
{
  ContactInput in;
  const double distance = std::sqrt(b.distance_squared[k]);
  const double inverse_distance = 1.0 / distance;
  in.n = {b.dx[k] * inverse_distance, b.dy[k] * inverse_distance, b.dz[k] * inverse_distance};
  in.radius_i = b.radius_i[k];
  in.radius_j = b.radius_j[k];
  in.gap = distance - (in.radius_i + in.radius_j);
  b.nx[k] = in.n.x;
  b.ny[k] = in.n.y;
  b.nz[k] = in.n.z;
  b.gap[k] = in.gap;
  in.reduced_mass = b.reduced_mass[k];
  in.relative_velocity = b.relative_velocity(k);
  if constexpr (F::friction) {
    in.omega_i = {b.wix[k], b.wiy[k], b.wiz[k]};
    in.omega_j = {b.wjx[k], b.wjy[k], b.wjz[k]};
  }
  if constexpr (F::full_step_velocity) in.full_step_correction = b.full_step_correction(k);
  if constexpr (F::full_step_spin) {
    in.spin_correction_i = {b.sxi[k], b.syi[k], b.szi[k]};
    in.spin_correction_j = {b.sxj[k], b.syj[k], b.szj[k]};
  }
  if constexpr (F::rolling) {
    in.mass_i = b.mass_i[k];
    in.mass_j = b.mass_j[k];
  }
  in.dt = dt;
  in.damping_dt = damping_dt;
  in.time = time;
  typename F::State s = b.state<F>(k);
  TangentialLosses losses;
  RotationalLosses rotational_losses;
  const PairForce f = contact<F>(p, in, s, LossesT ? &losses : nullptr, LossesT ? &rotational_losses : nullptr);
  b.set_state<F>(k, s);
  b.elastic[k] = f.elastic;
  b.viscous[k] = f.viscous;
  b.capillary[k] = f.capillary;
  if constexpr (F::viscous) b.lubrication[k] = f.lubrication;
  b.tx[k] = f.tangential.x;
  b.ty[k] = f.tangential.y;
  b.tz[k] = f.tangential.z;
  b.lever_i[k] = f.lever_i;
  b.lever_j[k] = f.lever_j;
  if constexpr (F::rolling) {
    b.mx[k] = f.moment.x;
    b.my[k] = f.moment.y;
    b.mz[k] = f.moment.z;
  }
  if constexpr (LossesT) {
    b.loss_stiffness[k] = losses.stiffness;
    b.loss_sliding[k] = losses.sliding;
    if constexpr (F::tangential_damped) b.loss_dashpot[k] = losses.dashpot;
    if constexpr (F::rolling) {
      b.loss_rotational_stiffness[k] = rotational_losses.stiffness;
      b.loss_rotational_slip[k] = rotational_losses.slip;
      b.loss_rotational_dashpot[k] = rotational_losses.dashpot;
    }
  }
}

// Runs contact<F>() on every contact of the block. shared: the parameters of every pair of the
// block, or nullptr to read them per pair (set_params).
template <class F, bool LossesT>
__attribute__((flatten)) inline void contact_block(ContactBlock &b, const PairParams *shared,
                                                   double dt, double damping_dt, double time)
{
  // two loops rather than a select per contact: a load under a condition needs masked loads
  // to vectorise, which the x86-64 baseline (SSE2) lacks
  const int n = b.size;
  if (shared) {
    const PairParams one = *shared;
    for (int k = 0; k < n; k++) contact_in_block<F, LossesT>(b, k, one, dt, damping_dt, time);
  } else {
    for (int k = 0; k < n; k++) contact_in_block<F, LossesT>(b, k, b.params<F>(k), dt, damping_dt, time);
  }
}

}    // namespace granular_wet
