/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: compute granular/wet/energy, the energy ledger of pair granular/wet
   (law/energy.h) summed over all ranks, as a global vector of 13 (energy units, extensive):
     1  Hertz elastic energy of the contacts            (stored, this step)
     2  elastic energy of the tangential springs        (stored)
     3  capillary energy of the bridges (<= 0)          (stored)
     4  dissipated by normal damping                    (since the first step after the
     5  dissipated by Coulomb sliding                    compute was defined)
     6  dissipated by tangential stiffness changes (Mindlin / Elata-Berryman)
     7  dissipated by bridge hysteresis (-U at each bridge formation)
     8  1+2+3+12 (stored),  9  4+5+6+7+10+11+13 (dissipated)
     10 dissipated by the viscous force of the bridges (pair_coeff viscosity; 0 without)
     11 dissipated by the tangential dashpot (pair_coeff tangential_damping; 0 without)
     12 elastic energy of the rolling and twisting springs (stored; pair_coeff rolling, twisting)
     13 dissipated by the rolling and twisting elements (0 without)
   The scalar is 8 + 9. While the compute exists the pair style keeps the ledger on every step
   (it looks for the compute at each init).
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(granular/wet/energy,ComputeGranularWetEnergy);
// clang-format on
#else

#ifndef LMP_COMPUTE_GRANULAR_WET_ENERGY_H
#define LMP_COMPUTE_GRANULAR_WET_ENERGY_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeGranularWetEnergy : public Compute {
 public:
  ComputeGranularWetEnergy(class LAMMPS *, int, char **);
  ~ComputeGranularWetEnergy() override;
  void init() override;
  double compute_scalar() override;
  void compute_vector() override;

 private:
  class PairGranularWet *pair;
  double values[13];
};

}    // namespace LAMMPS_NS

#endif
#endif
