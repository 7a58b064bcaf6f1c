/* ----------------------------------------------------------------------
   GRANULAR-WET package: compute granular/wet/energy (see the header).
------------------------------------------------------------------------- */

#include "compute_granular_wet_energy.h"

#include "error.h"
#include "force.h"
#include "pair_granular_wet.h"
#include "update.h"

using namespace LAMMPS_NS;

ComputeGranularWetEnergy::ComputeGranularWetEnergy(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), pair(nullptr), values{}
{
  if (narg != 3) error->all(FLERR, "Compute {} takes no arguments: compute ID all {}", style, style);
  if (igroup != 0) error->all(FLERR, "Compute {} must use group all (the ledger is of all pairs)", style);
  scalar_flag = vector_flag = 1;
  size_vector = 13;
  extscalar = extvector = 1;
  vector = values;
}

ComputeGranularWetEnergy::~ComputeGranularWetEnergy() = default;

// The pair style finds this compute at its own init and keeps the ledger while it exists.
void ComputeGranularWetEnergy::init()
{
  pair = PairGranularWet::in_use(lmp, style);
}

void ComputeGranularWetEnergy::compute_vector()
{
  invoked_vector = update->ntimestep;
  pair = PairGranularWet::in_use(lmp, style);
  const granular_wet::EnergyLedger &e = pair->energy_ledger();
  const double local[11] = {e.normal_elastic, e.tangential_elastic, e.capillary, e.viscous,
                            e.sliding, e.stiffness, e.bridge, e.lubrication, e.tangential_viscous,
                            e.rotational_elastic, e.rotational};
  double sum[11];
  MPI_Allreduce(local, sum, 11, MPI_DOUBLE, MPI_SUM, world);
  for (int k = 0; k < 7; k++) values[k] = sum[k];
  values[7] = values[0] + values[1] + values[2] + sum[9];
  values[8] = values[3] + values[4] + values[5] + values[6] + sum[7] + sum[8] + sum[10];
  values[9] = sum[7];
  values[10] = sum[8];
  values[11] = sum[9];
  values[12] = sum[10];
}

double ComputeGranularWetEnergy::compute_scalar()
{
  invoked_scalar = update->ntimestep;
  compute_vector();
  scalar = values[7] + values[8];
  return scalar;
}
