/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: the age bins shared by compute granular/wet/lifetimes and
   granular/wet/ages ("NBINS MAX [strain RATE]"), and the rule for pairs born before a compute.

   Ages and lifetimes are in time units; with 'strain RATE' they are binned as age x RATE.
   Bins are uniform on [0, MAX); older pairs go to the last bin.
------------------------------------------------------------------------- */

#ifndef LMP_GRANULAR_WET_AGE_BINS_H
#define LMP_GRANULAR_WET_AGE_BINS_H

#include "error.h"
#include "lammps.h"
#include "update.h"
#include "utils.h"

#include <cstring>
#include <string>

namespace LAMMPS_NS {
namespace granular_wet_ages {

struct AgeBins {
  int nbins = 1;
  double max_age = 1.0;
  double scale = 1.0;    // RATE of 'strain RATE', 1 in time units

  int bin(double age) const
  {
    // clamp in floating point: the cast of a huge (or NaN) value to int is undefined
    const double x = age * scale / max_age * nbins;
    if (!(x > 0.0)) return 0;
    return x >= nbins - 1 ? nbins - 1 : static_cast<int>(x);
  }
  double centre(int b) const { return (b + 0.5) * max_age / nbins; }
};

// arg as given to the compute's constructor: ID group style NBINS MAX [strain RATE]
inline AgeBins parse_age_bins(LAMMPS *lmp, int narg, char **arg)
{
  const std::string style = arg[2];
  Error *error = lmp->error;
  if (narg != 5 && narg != 7)
    error->all(FLERR, "Compute {}: expected 'compute ID all {} NBINS MAX [strain RATE]'", style, style);
  AgeBins b;
  b.nbins = utils::inumeric(FLERR, arg[3], false, lmp);
  b.max_age = utils::numeric(FLERR, arg[4], false, lmp);
  if (b.nbins < 1) error->all(FLERR, "Compute {}: NBINS must be >= 1, got {}", style, b.nbins);
  if (!(b.max_age > 0.0)) error->all(FLERR, "Compute {}: MAX must be > 0, got {}", style, arg[4]);
  if (narg == 7) {
    if (strcmp(arg[5], "strain") != 0)
      error->all(FLERR, "Compute {}: unknown keyword '{}' (known: strain)", style, arg[5]);
    b.scale = utils::numeric(FLERR, arg[6], false, lmp);
    if (!(b.scale > 0.0)) error->all(FLERR, "Compute {}: strain RATE must be > 0, got {}", style, arg[6]);
  }
  return b;
}

// The time now (LAMMPS keeps it across restarts), for a compute's definition time.
inline double current_time(const Update *update)
{
  return update->atime + (update->ntimestep - update->atimestep) * update->dt;
}

// A pair born on the step a compute was defined after counts as born before it: half a step of
// slack against rounding of the time.
inline bool born_before(double birth, double defined_at, double dt)
{
  return birth < defined_at + 0.5 * dt;
}

}    // namespace granular_wet_ages
}    // namespace LAMMPS_NS

#endif
