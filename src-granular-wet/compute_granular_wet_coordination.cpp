/* ----------------------------------------------------------------------
   GRANULAR-WET package: compute granular/wet/coordination (see the header).
------------------------------------------------------------------------- */

#include "compute_granular_wet_coordination.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "pair_granular_wet.h"
#include "update.h"

using namespace LAMMPS_NS;

ComputeGranularWetCoordination::ComputeGranularWetCoordination(LAMMPS *lmp, int narg, char **arg) :
    ComputeGranularWetTallyClient(lmp, narg, arg)
{
  vector_flag = 1;
  size_vector = 8;
  extvector = 0;
  vector = values;
}

void ComputeGranularWetCoordination::compute_vector()
{
  invoked_vector = update->ntimestep;
  const PairGranularWet::Tally &t = current_tally();
  const double local[4] = {t.contacts, t.distant_bridges, t.bridge_candidates, t.bridged_contacts};
  double global[4];
  MPI_Allreduce(local, global, 4, MPI_DOUBLE, MPI_SUM, world);
  const double n = atom->natoms > 0 ? static_cast<double>(atom->natoms) : 1.0;
  values[0] = 2.0 * global[0] / n;
  values[1] = 2.0 * global[1] / n;
  values[2] = values[0] + values[1];
  const double within = global[0] + global[2];
  values[3] = within > 0.0 ? (global[3] + global[1]) / within : 0.0;
  values[4] = global[0];
  values[5] = global[1];
  values[6] = global[2];
  // the bridged proportion of Than et al.: among the separated pairs within D0, the share that
  // holds a bridge (contacts left out; 0 right after an assembly with hysteresis)
  values[7] = global[2] > 0.0 ? global[1] / global[2] : 0.0;
}
