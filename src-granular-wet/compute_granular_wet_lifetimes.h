/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: compute granular/wet/lifetimes.

   Histogram of the lifetimes of the bridges that broke and of the contacts that ended since
   the compute was defined, among the pairs born after it was defined. Global array of NBINS
   rows:
     1 bin centre (time, or strain with 'strain RATE': lifetime x RATE)
     2 bridges broken in the bin   3 contacts ended in the bin
   Bins are uniform on [0, MAX); longer lifetimes are counted in the last bin.
   Global vector of 2: bridges broken and contacts ended that were born before the compute was
   defined, or before TIME with 'since TIME' (their lifetimes span the earlier runs, e.g. a
   preparation before a shear, so they are counted apart; a restart chain of one shear gives
   its pieces the time the shear began).
     compute ID all granular/wet/lifetimes NBINS MAX [strain RATE] [since TIME]
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(granular/wet/lifetimes,ComputeGranularWetLifetimes);
// clang-format on
#else

#ifndef LMP_COMPUTE_GRANULAR_WET_LIFETIMES_H
#define LMP_COMPUTE_GRANULAR_WET_LIFETIMES_H

#include "compute_granular_wet_age_table.h"

#include <vector>

namespace LAMMPS_NS {

class ComputeGranularWetLifetimes : public ComputeGranularWetAgeTable, public PairGranularWet::LifetimeSink {
 public:
  ComputeGranularWetLifetimes(class LAMMPS *, int, char **);
  void compute_array() override;
  void compute_vector() override;
  void pair_ended(bool bridge, double birth, double end, double weight) override;

 private:
  double born_before[2];        // bridges, contacts born before born_from (this rank)
  double born_before_all[2];
  std::vector<double> local;    // nbins x 2 (bridges, contacts)
};

}    // namespace LAMMPS_NS

#endif
#endif
