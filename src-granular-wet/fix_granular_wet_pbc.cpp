/* ----------------------------------------------------------------------
   GRANULAR-WET package: fix granular/wet/pbc (see the header).
------------------------------------------------------------------------- */

#include "fix_granular_wet_pbc.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "modify.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixGranularWetPbc::FixGranularWetPbc(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  if (narg != 3) error->all(FLERR, "Fix granular/wet/pbc takes no arguments: fix ID all granular/wet/pbc");
  if (igroup != 0) error->all(FLERR, "Fix granular/wet/pbc must use group all");
}

int FixGranularWetPbc::setmask()
{
  return PRE_EXCHANGE;
}

void FixGranularWetPbc::init()
{
  // must act before any fix deform
  for (int i = 0; i < modify->nfix; i++) {
    if (modify->fix[i] == this) break;
    if (strncmp(modify->fix[i]->style, "deform", 6) == 0)
      error->all(FLERR, "Fix granular/wet/pbc must be defined before fix {} ({})",
                 modify->fix[i]->id, modify->fix[i]->style);
  }
}

void FixGranularWetPbc::pre_exchange()
{
  if (domain->triclinic) domain->x2lamda(atom->nlocal);
  domain->pbc();
  if (domain->triclinic) domain->lamda2x(atom->nlocal);
}
