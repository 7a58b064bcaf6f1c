/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: compute granular/wet/coordination (docs/model.md, section 3).

   Global vector, from the pair style's tallies (so only on steps where it is invoked):
     1 z_c  contacts per grain            2 z_d  distant bridges per grain
     3 z    bridges per grain (z_c + z_d)
     4 bridged fraction with contacts: (wet contacts + distant bridges) / (contacts + separated
            pairs with gap <= D0), i.e. of all pairs within D0, the share that holds a bridge
            (1 without hysteresis; 0 without liquid: a wet contact always holds a bridge)
     5 contacts  6 distant bridges  7 separated pairs with 0 < gap <= D0   (counts)
     8 bridged proportion: distant bridges / separated pairs with 0 < gap <= D0 (the paper's
            definition: contacts left out; 0 right after an assembly with hysteresis)
   Per grain = 2 * count / number of grains.
     compute ID all granular/wet/coordination
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(granular/wet/coordination,ComputeGranularWetCoordination);
// clang-format on
#else

#ifndef LMP_COMPUTE_GRANULAR_WET_COORDINATION_H
#define LMP_COMPUTE_GRANULAR_WET_COORDINATION_H

#include "compute_granular_wet_tally_client.h"

namespace LAMMPS_NS {

class ComputeGranularWetCoordination : public ComputeGranularWetTallyClient {
 public:
  ComputeGranularWetCoordination(class LAMMPS *, int, char **);
  void compute_vector() override;

 private:
  double values[8];
};

}    // namespace LAMMPS_NS

#endif
#endif
