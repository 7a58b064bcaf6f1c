/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: compute granular/wet/equilibrium.

   How far the packing is from mechanical equilibrium: a global vector
     1 max_i |F_i| / F,  2 mean_i |F_i| / F,  3 max_i |T_i| / (L F),  4 mean_i |T_i| / (L F)
   over the grains of the group, F_i and T_i the net force and torque on grain i (atom->f and
   atom->torque as the step left them), F and L the force and length scales given as numbers or
   equal-style variables (v_name, evaluated at each invocation).
     compute ID group granular/wet/equilibrium FORCE LENGTH
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(granular/wet/equilibrium,ComputeGranularWetEquilibrium);
// clang-format on
#else

#ifndef LMP_COMPUTE_GRANULAR_WET_EQUILIBRIUM_H
#define LMP_COMPUTE_GRANULAR_WET_EQUILIBRIUM_H

#include "compute.h"

#include <string>

namespace LAMMPS_NS {

class ComputeGranularWetEquilibrium : public Compute {
 public:
  ComputeGranularWetEquilibrium(class LAMMPS *, int, char **);
  void init() override;
  void compute_vector() override;

 private:
  struct Scale {
    double value = 0.0;
    std::string variable;    // empty: a constant
    int index = -1;
  } force_scale, length_scale;
  double values[4];
  double evaluate(Scale &) const;
  void parse(Scale &, const char *, const char *);
};

}    // namespace LAMMPS_NS

#endif
#endif
