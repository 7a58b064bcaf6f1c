/* ----------------------------------------------------------------------
   GRANULAR-WET package: compute granular/wet/ages (see the header).
------------------------------------------------------------------------- */

#include "compute_granular_wet_ages.h"

#include "atom.h"
#include "error.h"
#include "fix_granular_wet_state.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "pair_granular_wet.h"
#include "update.h"

#include <algorithm>

using namespace LAMMPS_NS;
using namespace granular_wet;

ComputeGranularWetAges::ComputeGranularWetAges(LAMMPS *lmp, int narg, char **arg) :
    ComputeGranularWetAgeTable(lmp, narg, arg), counted_at(-1)
{
  vector = born_before;
  born_before[0] = born_before[1] = 0.0;
  local.assign(2 * nbins + 2, 0.0);
  global.assign(2 * nbins + 2, 0.0);
}

// One pass over the stored pair states fills both the array and the vector; a second request on
// the same step reuses it.
void ComputeGranularWetAges::count()
{
  if (counted_at == update->ntimestep) return;
  counted_at = update->ntimestep;
  pair = PairGranularWet::in_use(lmp, style);
  FixGranularWetState *store = pair->state_store();
  if (!store)
    error->all(FLERR, "Compute granular/wet/ages: the pair style keeps no pair state (dry and "
                      "frictionless), so there are no ages to count");
  // the slots are valid per rank (atoms that moved between ranks invalidate them): agree first,
  // so that every rank stops or none does
  int valid_here = store->slots_valid() ? 1 : 0, valid_all = 0;
  MPI_Allreduce(&valid_here, &valid_all, 1, MPI_INT, MPI_MIN, world);
  if (!valid_all) error->all(FLERR, "Compute granular/wet/ages can only be invoked during a run");
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const double time = pair->current_time();
  std::fill(local.begin(), local.end(), 0.0);

  auto tally = [&](double birth, int column) {
    if (granular_wet_ages::born_before(birth, born_from, update->dt))
      local[2 * nbins + column] += 1.0;
    else
      local[2 * bins.bin(time - birth) + column] += 1.0;
  };
  store->for_each_slot([&](int i, int j, const PairState &s) {
    if (!newton_pair && j >= nlocal && tag[i] > tag[j]) return;    // the other rank has it
    if (s.bridge != 0.0) tally(s.bridge_birth, 0);
    if (s.contact != 0.0) tally(s.contact_birth, 1);
  });
  MPI_Allreduce(local.data(), global.data(), 2 * nbins + 2, MPI_DOUBLE, MPI_SUM, world);
  for (int b = 0; b < nbins; b++) {
    table[b][0] = bins.centre(b);
    table[b][1] = global[2 * b];
    table[b][2] = global[2 * b + 1];
  }
  born_before[0] = global[2 * nbins];
  born_before[1] = global[2 * nbins + 1];
}

void ComputeGranularWetAges::compute_array()
{
  invoked_array = update->ntimestep;
  count();
}

void ComputeGranularWetAges::compute_vector()
{
  invoked_vector = update->ntimestep;
  count();
}
