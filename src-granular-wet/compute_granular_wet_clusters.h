/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: compute granular/wet/clusters.

   Clusters of grains joined by capillary bridges (contacts of wet pairs hold bridges too):
   global vector  1 number of clusters (an isolated grain is a cluster of one),
                  2 grains in the largest cluster, 3 isolated grains.
   All bridged pairs are gathered on every rank and joined by union-find, so the result is the
   same on any number of ranks; meant for occasional output (cost ~ number of bridges).
     compute ID all granular/wet/clusters
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(granular/wet/clusters,ComputeGranularWetClusters);
// clang-format on
#else

#ifndef LMP_COMPUTE_GRANULAR_WET_CLUSTERS_H
#define LMP_COMPUTE_GRANULAR_WET_CLUSTERS_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeGranularWetClusters : public Compute {
 public:
  ComputeGranularWetClusters(class LAMMPS *, int, char **);
  void init() override;
  void compute_vector() override;

 private:
  class PairGranularWet *pair;
  double values[3];
};

}    // namespace LAMMPS_NS

#endif
#endif
