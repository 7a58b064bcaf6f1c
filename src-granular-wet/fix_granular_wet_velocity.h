/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: the full-step velocity estimate of pair style granular/wet's viscous
   forces (the contacts' damping and the bridges' viscous force).

   Velocity Verlet computes the forces of step n with the half-step velocities v(n - 1/2). The
   viscous force needs v(n) for a collision that is second order in dt; the pair style
   estimates it as v(n - 1/2) + dt/2 f(n - 1)/m, the half-kick of the step before. This
   internal fix (created by the pair style when the scene is damped or has viscous bridges and
   'time_order 2' is on,
   the default) keeps that half-kick per grain: it takes it from the forces
   of step n - 1 before the integrator kicks (initial_integrate), and sends it to the ghosts
   before the pair compute (pre_force).

   With the tangential dashpot (pair_coeff tangential_damping) the pair style also asks for the
   spins' half-kicks dt/2 torque(n - 1)/I (with_spins()); other scenes neither compute nor send
   them.

   In a run's setup the velocities are the full-step v(n): the half-kick is zero then, unless
   fix granular/wet/state continues a 'restart N' file, whose force record restores the
   half-step velocities and the half-kick the unbroken run used (restore_half_kick()).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(GRANULAR/WET/VELOCITY,FixGranularWetVelocity);
// clang-format on
#else

#ifndef LMP_FIX_GRANULAR_WET_VELOCITY_H
#define LMP_FIX_GRANULAR_WET_VELOCITY_H

#include "fix.h"

namespace LAMMPS_NS {

class FixGranularWetVelocity : public Fix {
 public:
  FixGranularWetVelocity(class LAMMPS *, int, char **);
  ~FixGranularWetVelocity() override;
  int setmask() override;
  void initial_integrate(int) override;
  void setup_pre_force(int) override;
  void pre_force(int) override;
  void min_pre_force(int) override;
  void post_run() override;

  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;

  // dt/2 f/m of the step before, per local and ghost grain (force x time / mass units of v)
  double **half_kick() const { return kick; }
  // dt/2 torque/I of the step before (I = 2/5 m r^2), per local and ghost grain, when the pair
  // style asked for them (else zero)
  double **spin_half_kick() const { return spin_kick; }
  // Whether the spins' half-kicks are kept: set by the pair style at each init, before the
  // communication buffers are sized.
  void with_spins(bool on);
  // For the setup of a run continued from a 'restart N' file: grain i's half-kick and spin
  // half-kick (6 values) of the step the file was written at. The setup then keeps these
  // instead of zeroing them.
  void restore_half_kick(int i, const double *value);

  static constexpr const char *internal_id = "GRANULAR_WET_VELOCITY";

 private:
  double **kick;
  double **spin_kick;
  bool restored;
  bool spins;
};

}    // namespace LAMMPS_NS

#endif
#endif
