/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: what compute granular/wet/ages and granular/wet/lifetimes share.
   Both take 'compute ID all STYLE NBINS MAX [strain RATE] [since TIME]' and give a global
   array of NBINS rows (bin centre, bridges, contacts) and a global vector of 2 (bridges and
   contacts born before the count starts); they differ in what they count.
------------------------------------------------------------------------- */

#ifndef LMP_COMPUTE_GRANULAR_WET_AGE_TABLE_H
#define LMP_COMPUTE_GRANULAR_WET_AGE_TABLE_H

#include "age_bins.h"
#include "compute.h"
#include "error.h"
#include "memory.h"
#include "pair_granular_wet.h"

namespace LAMMPS_NS {

class ComputeGranularWetAgeTable : public Compute {
 public:
  ComputeGranularWetAgeTable(class LAMMPS *lmp, int narg, char **arg) : Compute(lmp, narg, arg)
  {
    const granular_wet_ages::AgeOptions options = granular_wet_ages::parse_age_options(lmp, narg, arg);
    bins = options.bins;
    born_from = options.born_from;
    if (igroup != 0) error->all(FLERR, "Compute {} must use group all", style);
    nbins = bins.nbins;
    array_flag = 1;
    size_array_rows = nbins;
    size_array_cols = 3;
    extarray = 0;
    vector_flag = 1;
    size_vector = 2;
    extvector = 0;
    memory->create(table, nbins, 3, "granular/wet/age_table:array");
    array = table;
  }
  ~ComputeGranularWetAgeTable() override { memory->destroy(table); }
  void init() override { pair = PairGranularWet::in_use(lmp, style); }

 protected:
  granular_wet_ages::AgeBins bins;
  int nbins;
  double born_from;    // pairs born before this time are counted apart
  PairGranularWet *pair = nullptr;
  double **table = nullptr;
};

}    // namespace LAMMPS_NS

#endif
