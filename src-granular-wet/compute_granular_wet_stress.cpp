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
    ComputeGranularWetTallyClient(lmp, narg, arg), table(nullptr)
{
  array_flag = 1;
  size_array_rows = NROWS;
  size_array_cols = 6;
  extarray = 0;
  memory->create(table, NROWS, 6, "granular/wet/stress:array");
  array = table;
}

ComputeGranularWetStress::~ComputeGranularWetStress()
{
  memory->destroy(table);
}

void ComputeGranularWetStress::compute_array()
{
  invoked_array = update->ntimestep;
  const PairGranularWet::Tally &t = current_tally();

  double local[NROWS * 6] = {0.0};
  for (int c = 0; c < 6; c++) {
    const double nc = t.virial[PairGranularWet::NORMAL_CONTACT][c];
    const double cc = t.virial[PairGranularWet::CAPILLARY_CONTACT][c];
    const double tg = t.virial[PairGranularWet::TANGENTIAL][c];
    const double cd = t.virial[PairGranularWet::CAPILLARY_DISTANT][c];
    const double vd = t.virial[PairGranularWet::VISCOUS_DISTANT][c];
    local[0 * 6 + c] = nc + cc;
    local[1 * 6 + c] = tg;
    local[2 * 6 + c] = cd + vd;
    local[3 * 6 + c] = nc + vd;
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
