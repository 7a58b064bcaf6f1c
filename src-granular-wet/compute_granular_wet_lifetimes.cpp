/* ----------------------------------------------------------------------
   GRANULAR-WET package: compute granular/wet/lifetimes (see the header).
------------------------------------------------------------------------- */

#include "compute_granular_wet_lifetimes.h"

#include "error.h"
#include "force.h"
#include "memory.h"
#include "update.h"

using namespace LAMMPS_NS;

ComputeGranularWetLifetimes::ComputeGranularWetLifetimes(LAMMPS *lmp, int narg, char **arg) :
    ComputeGranularWetAgeTable(lmp, narg, arg)
{
  vector = born_before_all;
  born_before[0] = born_before[1] = born_before_all[0] = born_before_all[1] = 0.0;
  local.assign(2 * nbins, 0.0);
}

// The pair style finds this compute at its own init and reports every ending to it.

void ComputeGranularWetLifetimes::pair_ended(bool bridge, double birth, double end, double weight)
{
  if (granular_wet_ages::born_before(birth, born_from, update->dt))
    born_before[bridge ? 0 : 1] += weight;
  else
    local[2 * bins.bin(end - birth) + (bridge ? 0 : 1)] += weight;
}

void ComputeGranularWetLifetimes::compute_array()
{
  invoked_array = update->ntimestep;
  std::vector<double> global(2 * nbins);
  MPI_Allreduce(local.data(), global.data(), 2 * nbins, MPI_DOUBLE, MPI_SUM, world);
  for (int b = 0; b < nbins; b++) {
    table[b][0] = bins.centre(b);
    table[b][1] = global[2 * b];
    table[b][2] = global[2 * b + 1];
  }
}

void ComputeGranularWetLifetimes::compute_vector()
{
  invoked_vector = update->ntimestep;
  MPI_Allreduce(born_before, born_before_all, 2, MPI_DOUBLE, MPI_SUM, world);
}
