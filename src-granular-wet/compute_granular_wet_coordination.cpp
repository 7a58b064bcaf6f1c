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
    Compute(lmp, narg, arg), pair(nullptr)
{
  if (narg != 3) error->all(FLERR, "Compute granular/wet/coordination takes no arguments: compute ID all granular/wet/coordination");
  if (igroup != 0) error->all(FLERR, "Compute granular/wet/coordination must use group all");
  vector_flag = 1;
  size_vector = 7;
  extvector = 0;
  vector = values;
  // tallies are made on steps with a virial: ask for it on the steps this compute is used
  pressflag = 1;
  timeflag = 1;
}

ComputeGranularWetCoordination::~ComputeGranularWetCoordination()
{
  if (pair) pair->request_tally(-1);
}

void ComputeGranularWetCoordination::init()
{
  auto *p = dynamic_cast<PairGranularWet *>(force->pair_match("granular/wet", 1, 0));
  if (!p) error->all(FLERR, "Compute granular/wet/coordination requires pair style granular/wet");
  if (p != pair) {
    if (pair) pair->request_tally(-1);
    pair = p;
    pair->request_tally(+1);
  }
}

void ComputeGranularWetCoordination::compute_vector()
{
  invoked_vector = update->ntimestep;
  const PairGranularWet::Tally &t = pair->tally();
  if (t.step != update->ntimestep)
    error->all(FLERR,
               "Compute granular/wet/coordination: no pair tallies on step {} (invoke it only "
               "on steps where output or a fix asks for it, like compute pressure)",
               update->ntimestep);
  const double local[3] = {t.contacts, t.distant_bridges, t.bridge_candidates};
  double global[3];
  MPI_Allreduce(local, global, 3, MPI_DOUBLE, MPI_SUM, world);
  const double n = atom->natoms > 0 ? static_cast<double>(atom->natoms) : 1.0;
  values[0] = 2.0 * global[0] / n;
  values[1] = 2.0 * global[1] / n;
  values[2] = values[0] + values[1];
  const double within = global[0] + global[2];
  values[3] = within > 0.0 ? (global[0] + global[1]) / within : 0.0;
  values[4] = global[0];
  values[5] = global[1];
  values[6] = global[2];
}
