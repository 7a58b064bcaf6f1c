/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: compute granular/wet/ages.

   Histogram of the ages of the bridges and of the contacts that exist now, among the pairs
   born after the compute was defined (docs/model.md, section 3: the age distribution of the existing bridges;
   compute granular/wet/lifetimes gives the lifetimes of those that ended). Global array of
   NBINS rows:
     1 bin centre (time, or strain with 'strain RATE': age x RATE)
     2 bridges with an age in the bin   3 contacts with an age in the bin
   Bins are uniform on [0, MAX); older pairs are counted in the last bin.
   Global vector of 2: bridges and contacts that exist now and were born before the compute
   was defined (or before TIME with 'since TIME', the start of a shear an earlier run began).
   It counts the pair states as the last time step left them (the setup of a run does not
   update them: after a change_box remap, the counts of run 0 are those before it).
   Each pair is counted once over all ranks. Only during runs, or after one until atoms move
   between ranks.
     compute ID all granular/wet/ages NBINS MAX [strain RATE] [since TIME]
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(granular/wet/ages,ComputeGranularWetAges);
// clang-format on
#else

#ifndef LMP_COMPUTE_GRANULAR_WET_AGES_H
#define LMP_COMPUTE_GRANULAR_WET_AGES_H

#include "compute_granular_wet_age_table.h"

#include <vector>

namespace LAMMPS_NS {

class ComputeGranularWetAges : public ComputeGranularWetAgeTable {
 public:
  ComputeGranularWetAges(class LAMMPS *, int, char **);
  void compute_array() override;
  void compute_vector() override;

 private:
  std::vector<double> local;    // nbins x 2 (bridges, contacts), then the 2 born before
  std::vector<double> global;
  bigint counted_at;            // step of the last count
  double born_before[2];
  void count();
};

}    // namespace LAMMPS_NS

#endif
#endif
