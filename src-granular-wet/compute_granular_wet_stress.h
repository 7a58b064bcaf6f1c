/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: compute granular/wet/stress, the stress decompositions of docs/model.md
   section 3 as a global 6x6 array (rows: parts, columns: xx yy zz xy xz yz), in pressure units,
   compression positive like LAMMPS pressure:
     row 1  sigma^{N,c}: normal forces of contacts (elastic + viscous + capillary in contact)
     row 2  sigma^T    : tangential forces
     row 3  sigma^d    : forces of distant bridges (capillary, and viscous with pair_coeff viscosity)
     row 4  sigma^{Ne} : normal elastic + viscous forces (of contacts; with viscous bridges also
                         the viscous force of distant bridges)
     row 5  sigma^cap  : all capillary forces (contacts and distant bridges)
     row 6  kinetic    : sum m v v / V (no streaming-velocity subtraction)
   rows 1+2+3 = rows 4+2+5 = the pair virial pressure (compute pressure NULL virial).
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(granular/wet/stress,ComputeGranularWetStress);
// clang-format on
#else

#ifndef LMP_COMPUTE_GRANULAR_WET_STRESS_H
#define LMP_COMPUTE_GRANULAR_WET_STRESS_H

#include "compute_granular_wet_tally_client.h"

namespace LAMMPS_NS {

class ComputeGranularWetStress : public ComputeGranularWetTallyClient {
 public:
  ComputeGranularWetStress(class LAMMPS *, int, char **);
  ~ComputeGranularWetStress() override;
  void compute_array() override;

 private:
  double **table;
};

}    // namespace LAMMPS_NS

#endif
#endif
