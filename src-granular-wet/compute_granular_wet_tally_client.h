/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: common base of the computes that read the pair style's tallies
   (granular/wet/stress, granular/wet/coordination). Not a style of its own.

   Such a compute takes no arguments and group all. The pair style finds the computes of these
   styles at every init and then tallies on steps with a virial; the compute asks the
   integrator for the virial on the steps it is invoked (pressflag), so the tallies cost nothing
   on other steps.
------------------------------------------------------------------------- */

#ifndef LMP_COMPUTE_GRANULAR_WET_TALLY_CLIENT_H
#define LMP_COMPUTE_GRANULAR_WET_TALLY_CLIENT_H

#include "compute.h"
#include "error.h"
#include "force.h"
#include "pair_granular_wet.h"
#include "update.h"

namespace LAMMPS_NS {

class ComputeGranularWetTallyClient : public Compute {
 public:
  ComputeGranularWetTallyClient(class LAMMPS *lmp, int narg, char **arg) :
      Compute(lmp, narg, arg), pair(nullptr)
  {
    if (narg != 3) error->all(FLERR, "Compute {} takes no arguments: compute ID all {}", style, style);
    if (igroup != 0) error->all(FLERR, "Compute {} must use group all (the pair sums are global)", style);
    pressflag = 1;
    timeflag = 1;
  }

  void init() override
  {
    pair = PairGranularWet::in_use(lmp, style);
  }

 protected:
  PairGranularWet *pair;

  // The tallies of the current step, or an error saying why there are none.
  const PairGranularWet::Tally &current_tally()
  {
    pair = PairGranularWet::in_use(lmp, style);
    const PairGranularWet::Tally &t = pair->tally();
    if (t.step != update->ntimestep)
      error->all(FLERR,
                 "Compute {}: no pair tallies on step {} (invoke it only on steps where output "
                 "or a fix asks for it, like compute pressure)",
                 style, update->ntimestep);
    return t;
  }
};

}    // namespace LAMMPS_NS

#endif
