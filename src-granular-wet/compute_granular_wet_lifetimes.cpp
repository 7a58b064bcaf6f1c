/* ----------------------------------------------------------------------
   GRANULAR-WET package: compute granular/wet/lifetimes (see the header).
------------------------------------------------------------------------- */

#include "compute_granular_wet_lifetimes.h"

#include "error.h"
#include "force.h"
#include "memory.h"
#include "update.h"

#include <algorithm>
#include <cstring>

using namespace LAMMPS_NS;

ComputeGranularWetLifetimes::ComputeGranularWetLifetimes(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), scale(1.0), pair(nullptr), table(nullptr)
{
  if (narg != 5 && narg != 7)
    error->all(FLERR, "Compute granular/wet/lifetimes: expected 'compute ID all "
                      "granular/wet/lifetimes NBINS MAX [strain RATE]'");
  if (igroup != 0) error->all(FLERR, "Compute granular/wet/lifetimes must use group all");
  nbins = utils::inumeric(FLERR, arg[3], false, lmp);
  max_lifetime = utils::numeric(FLERR, arg[4], false, lmp);
  if (nbins < 1) error->all(FLERR, "Compute granular/wet/lifetimes: NBINS must be >= 1, got {}", nbins);
  if (!(max_lifetime > 0.0)) error->all(FLERR, "Compute granular/wet/lifetimes: MAX must be > 0, got {}", arg[4]);
  if (narg == 7) {
    if (strcmp(arg[5], "strain") != 0)
      error->all(FLERR, "Compute granular/wet/lifetimes: unknown keyword '{}' (known: strain)", arg[5]);
    scale = utils::numeric(FLERR, arg[6], false, lmp);
    if (!(scale > 0.0)) error->all(FLERR, "Compute granular/wet/lifetimes: strain RATE must be > 0, got {}", arg[6]);
  }
  array_flag = 1;
  size_array_rows = nbins;
  size_array_cols = 3;
  extarray = 0;
  vector_flag = 1;
  size_vector = 2;
  extvector = 0;
  vector = born_before_all;
  born_before[0] = born_before[1] = born_before_all[0] = born_before_all[1] = 0.0;
  defined_at = update->atime + (update->ntimestep - update->atimestep) * update->dt;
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
  pair = dynamic_cast<PairGranularWet *>(force->pair_match("granular/wet", 1, 0));
  if (!pair) error->all(FLERR, "Compute granular/wet/lifetimes requires pair style granular/wet");
}

void ComputeGranularWetLifetimes::pair_ended(bool bridge, double birth, double end, double weight)
{
  // a pair born on the step the compute was defined after is 'before' too: half a step of slack
  if (birth < defined_at + 0.5 * update->dt) {
    born_before[bridge ? 0 : 1] += weight;
    return;
  }
  const double x = (end - birth) * scale;
  int bin = static_cast<int>(x / max_lifetime * nbins);
  bin = std::min(std::max(bin, 0), nbins - 1);
  local[2 * bin + (bridge ? 0 : 1)] += weight;
}

void ComputeGranularWetLifetimes::compute_array()
{
  invoked_array = update->ntimestep;
  std::vector<double> global(2 * nbins);
  MPI_Allreduce(local.data(), global.data(), 2 * nbins, MPI_DOUBLE, MPI_SUM, world);
  for (int b = 0; b < nbins; b++) {
    table[b][0] = (b + 0.5) * max_lifetime / nbins;
    table[b][1] = global[2 * b];
    table[b][2] = global[2 * b + 1];
  }
}

void ComputeGranularWetLifetimes::compute_vector()
{
  invoked_vector = update->ntimestep;
  MPI_Allreduce(born_before, born_before_all, 2, MPI_DOUBLE, MPI_SUM, world);
}
