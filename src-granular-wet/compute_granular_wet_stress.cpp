/* ----------------------------------------------------------------------
   GRANULAR-WET package: compute granular/wet/stress (see the header).
------------------------------------------------------------------------- */

#include "compute_granular_wet_stress.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "pair_granular_wet.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;

static constexpr int NROWS = 6;

ComputeGranularWetStress::ComputeGranularWetStress(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), pair(nullptr), table(nullptr)
{
  if (narg != 3) error->all(FLERR, "Compute granular/wet/stress takes no arguments: compute ID all granular/wet/stress");
  if (igroup != 0) error->all(FLERR, "Compute granular/wet/stress must use group all (the pair sums are global)");
  array_flag = 1;
  size_array_rows = NROWS;
  size_array_cols = 6;
  extarray = 0;
  // ask the integrator for the virial on the steps this compute is invoked: the pair style
  // tallies its parts only then
  pressflag = 1;
  timeflag = 1;
  memory->create(table, NROWS, 6, "granular/wet/stress:array");
  array = table;
}

ComputeGranularWetStress::~ComputeGranularWetStress()
{
  if (pair) pair->request_tally(-1);
  memory->destroy(table);
}

void ComputeGranularWetStress::init()
{
  auto *p = dynamic_cast<PairGranularWet *>(force->pair_match("granular/wet", 1, 0));
  if (!p) error->all(FLERR, "Compute granular/wet/stress requires pair style granular/wet");
  if (p != pair) {
    if (pair) pair->request_tally(-1);
    pair = p;
    pair->request_tally(+1);
  }
}

void ComputeGranularWetStress::compute_array()
{
  invoked_array = update->ntimestep;
  const PairGranularWet::Tally &t = pair->tally();
  if (t.step != update->ntimestep)
    error->all(FLERR,
               "Compute granular/wet/stress: no pair tallies on step {} (invoke it only on "
               "steps where output or a fix asks for it, like compute pressure)",
               update->ntimestep);

  double local[NROWS * 6] = {0.0};
  for (int c = 0; c < 6; c++) {
    const double nc = t.virial[PairGranularWet::NORMAL_CONTACT][c];
    const double cc = t.virial[PairGranularWet::CAPILLARY_CONTACT][c];
    const double tg = t.virial[PairGranularWet::TANGENTIAL][c];
    const double cd = t.virial[PairGranularWet::CAPILLARY_DISTANT][c];
    local[0 * 6 + c] = nc + cc;
    local[1 * 6 + c] = tg;
    local[2 * 6 + c] = cd;
    local[3 * 6 + c] = nc;
    local[4 * 6 + c] = cc + cd;
  }
  double **v = atom->v;
  const double *rmass = atom->rmass;
  for (int i = 0; i < atom->nlocal; i++) {
    const double m = rmass[i];
    local[30] += m * v[i][0] * v[i][0];
    local[31] += m * v[i][1] * v[i][1];
    local[32] += m * v[i][2] * v[i][2];
    local[33] += m * v[i][0] * v[i][1];
    local[34] += m * v[i][0] * v[i][2];
    local[35] += m * v[i][1] * v[i][2];
  }
  double global[NROWS * 6];
  MPI_Allreduce(local, global, NROWS * 6, MPI_DOUBLE, MPI_SUM, world);

  double volume = domain->xprd * domain->yprd;
  if (domain->dimension == 3) volume *= domain->zprd;
  const double virial_scale = force->nktv2p / volume;
  const double kinetic_scale = force->mvv2e * force->nktv2p / volume;
  for (int r = 0; r < NROWS; r++)
    for (int c = 0; c < 6; c++) table[r][c] = global[r * 6 + c] * (r == 5 ? kinetic_scale : virial_scale);
}
