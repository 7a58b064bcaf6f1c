/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: the age bins shared by compute granular/wet/lifetimes and
   granular/wet/ages ("NBINS MAX [strain RATE] [since TIME]"), and the rule for pairs born
   before a compute.

   Ages and lifetimes are in time units; with 'strain RATE' they are binned as age x RATE.
   Bins are uniform on [0, MAX); older pairs go to the last bin. Pairs born before the time the
   compute was defined, or before TIME with 'since TIME' (a simulation time, e.g. the start of a
   shear that an earlier run of a restart chain began), are counted apart.
------------------------------------------------------------------------- */

#ifndef LMP_GRANULAR_WET_AGE_BINS_H
#define LMP_GRANULAR_WET_AGE_BINS_H

#include "error.h"
#include "lammps.h"
#include "update.h"
#include "utils.h"

#include <cmath>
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

// The time now (LAMMPS keeps it across restarts), for a compute's definition time.
inline double current_time(const Update *update)
{
  return update->atime + (update->ntimestep - update->atimestep) * update->dt;
}

constexpr int MAX_AGE_BINS = 1000000;

struct AgeOptions {
  AgeBins bins;
  double born_from = 0.0;    // pairs born before this time are counted apart
};

// arg as given to the compute's constructor: ID group style NBINS MAX [strain RATE] [since TIME]
inline AgeOptions parse_age_options(LAMMPS *lmp, int narg, char **arg)
{
  const std::string style = arg[2];
  Error *error = lmp->error;
  if (narg < 5)
    error->all(FLERR, "Compute {}: expected 'compute ID all {} NBINS MAX [strain RATE] [since TIME]'",
               style, style);
  AgeOptions o;
  AgeBins &b = o.bins;
  b.nbins = utils::inumeric(FLERR, arg[3], false, lmp);
  b.max_age = utils::numeric(FLERR, arg[4], false, lmp);
  // the histograms are global arrays of NBINS rows, summed over the ranks every invocation
  if (b.nbins < 1 || b.nbins > MAX_AGE_BINS)
    error->all(FLERR, "Compute {}: NBINS must be in [1, {}], got {}", style, MAX_AGE_BINS, arg[3]);
  if (!(b.max_age > 0.0) || !std::isfinite(b.max_age))
    error->all(FLERR, "Compute {}: MAX must be finite and > 0, got {}", style, arg[4]);
  const double now = current_time(lmp->update);
  o.born_from = now;
  for (int k = 5; k < narg; k += 2) {
    const std::string key = arg[k];
    if (key != "strain" && key != "since")
      error->all(FLERR, "Compute {}: unknown keyword '{}' (known: strain, since)", style, key);
    if (k + 1 >= narg) error->all(FLERR, "Compute {}: keyword '{}' needs a value", style, key);
    const double value = utils::numeric(FLERR, arg[k + 1], false, lmp);
    if (key == "strain") {
      b.scale = value;
      if (!(b.scale > 0.0))
        error->all(FLERR, "Compute {}: strain RATE must be > 0, got {}", style, arg[k + 1]);
    } else {
      // a start in the future would count every pair as born before it, silently
      if (!(value <= now + 0.5 * lmp->update->dt))
        error->all(FLERR, "Compute {}: since TIME must not be later than the time now ({}), got {}",
                   style, now, arg[k + 1]);
      o.born_from = value;
    }
  }
  return o;
}

// A pair born on the step the count starts from (the compute's definition, or 'since TIME')
// counts as born before it: half a step of slack against rounding of the time.
inline bool born_before(double birth, double born_from, double dt)
{
  return birth < born_from + 0.5 * dt;
}

}    // namespace granular_wet_ages
}    // namespace LAMMPS_NS

#endif
