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
    Compute(lmp, narg, arg), pair(nullptr), table(nullptr)
{
  const granular_wet_ages::AgeOptions options = granular_wet_ages::parse_age_options(lmp, narg, arg);
  bins = options.bins;
  if (igroup != 0) error->all(FLERR, "Compute granular/wet/lifetimes must use group all");
  nbins = bins.nbins;
  array_flag = 1;
  size_array_rows = nbins;
  size_array_cols = 3;
  extarray = 0;
  vector_flag = 1;
  size_vector = 2;
  extvector = 0;
  vector = born_before_all;
  born_before[0] = born_before[1] = born_before_all[0] = born_before_all[1] = 0.0;
  born_from = options.born_from;
  local.assign(2 * nbins, 0.0);
  memory->create(table, nbins, 3, "granular/wet/lifetimes:array");
  array = table;
}

ComputeGranularWetLifetimes::~ComputeGranularWetLifetimes()
{
  memory->destroy(table);
}

// The pair style finds this compute at its own init and reports every ending to it.
void ComputeGranularWetLifetimes::init()
{
  pair = PairGranularWet::in_use(lmp, style);
}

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
