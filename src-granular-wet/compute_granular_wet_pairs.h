/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: compute granular/wet/pairs, per-pair local output for dump local.

   One row per pair in contact or holding a bridge (each pair once over all ranks):
     1 id_i  2 id_j  3 gap  4 F_N^e  5 capillary attraction  6 |F_T|  7 bridge flag
     8 contact flag  9 bridge age  10 contact age   (ages in time units)
   Forces are evaluated with the stored state, without advancing it. Only during runs.
     compute ID all granular/wet/pairs
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(granular/wet/pairs,ComputeGranularWetPairs);
// clang-format on
#else

#ifndef LMP_COMPUTE_GRANULAR_WET_PAIRS_H
#define LMP_COMPUTE_GRANULAR_WET_PAIRS_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeGranularWetPairs : public Compute {
 public:
  ComputeGranularWetPairs(class LAMMPS *, int, char **);
  ~ComputeGranularWetPairs() override;
  void init() override;
  void compute_local() override;
  double memory_usage() override;

 private:
  class PairGranularWet *pair;
  int nmax;
  double **rows;
};

}    // namespace LAMMPS_NS

#endif
#endif
