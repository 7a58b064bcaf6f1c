/* ----------------------------------------------------------------------
   GRANULAR-WET package: compute granular/wet/pairs (see the header).
------------------------------------------------------------------------- */

#include "compute_granular_wet_pairs.h"

#include "atom.h"
#include "error.h"
#include "fix_granular_wet_state.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "pair_granular_wet.h"
#include "update.h"

#include <cmath>

using namespace LAMMPS_NS;
using namespace granular_wet;

static constexpr int NCOLS = 10;

ComputeGranularWetPairs::ComputeGranularWetPairs(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), pair(nullptr), nmax(0), rows(nullptr)
{
  if (narg != 3) error->all(FLERR, "Compute granular/wet/pairs takes no arguments: compute ID all granular/wet/pairs");
  if (igroup != 0) error->all(FLERR, "Compute granular/wet/pairs must use group all");
  local_flag = 1;
  size_local_rows = 0;
  size_local_cols = NCOLS;
}

ComputeGranularWetPairs::~ComputeGranularWetPairs()
{
  memory->destroy(rows);
}

void ComputeGranularWetPairs::init()
{
  pair = PairGranularWet::in_use(lmp, style);
}

void ComputeGranularWetPairs::compute_local()
{
  invoked_local = update->ntimestep;
  pair = PairGranularWet::in_use(lmp, style);
  NeighList *list = pair->neighbor_list();
  FixGranularWetState *store = pair->state_store();
  if (store && !store->slots_valid())
    error->all(FLERR, "Compute granular/wet/pairs can only be invoked during a run");
  double **x = atom->x;
  const double *radius = atom->radius;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const double time = pair->current_time();

  int n = 0;
  for (int pass = 0; pass < 2; pass++) {    // count, then fill
    n = 0;
    auto visit = [&](int i, int j, const PairState &stored) {
      if (!newton_pair && j >= nlocal && tag[i] > tag[j]) return;    // the other rank has it
      const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1], dz = x[j][2] - x[i][2];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double gap = r - radius[i] - radius[j];
      if (gap > 0.0 && stored.bridge == 0.0) return;
      PairState s = stored;
      const PairForce pf = pair->evaluate(i, j, r, gap, s);
      if (pf.category == Category::None) return;
      if (pass == 1) {
        double *row = rows[n];
        const bool bridged = s.bridge != 0.0;
        const bool touching = pf.category == Category::Contact;
        row[0] = tag[i];
        row[1] = tag[j];
        row[2] = gap;
        row[3] = pf.elastic;
        row[4] = pf.capillary;
        row[5] = std::sqrt(dot(pf.tangential, pf.tangential));
        row[6] = bridged ? 1.0 : 0.0;
        row[7] = touching ? 1.0 : 0.0;
        row[8] = bridged ? time - s.bridge_birth : 0.0;
        row[9] = touching ? time - s.contact_birth : 0.0;
      }
      n++;
    };
    if (store) store->for_each_listed(visit);
    else for_each_list_entry(list, [&](int i, int, int j) { visit(i, j, PairState{}); });
    if (pass == 0 && n > nmax) {
      nmax = n;
      memory->destroy(rows);
      memory->create(rows, nmax, NCOLS, "granular/wet/pairs:rows");
    }
  }
  size_local_rows = n;
  array_local = rows;
}

double ComputeGranularWetPairs::memory_usage()
{
  return static_cast<double>(nmax) * NCOLS * sizeof(double);
}
