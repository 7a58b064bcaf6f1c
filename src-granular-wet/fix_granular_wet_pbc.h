/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: fix granular/wet/pbc, a guard for Lees-Edwards shear with box flips.

   In LAMMPS 22 Jul 2025, fix deform's box flip (in its pre_exchange) wraps a grain that has
   just crossed the y boundary without the 'remap v' velocity shift, so that grain's velocity
   jumps by the shear rate times L_y (docs/known-issues.md). This fix wraps the grains into the
   box, with the velocity shifts, in its own pre_exchange, which must run before fix deform's:
   define it after pair_style and before fix deform.
     fix ID all granular/wet/pbc
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(granular/wet/pbc,FixGranularWetPbc);
// clang-format on
#else

#ifndef LMP_FIX_GRANULAR_WET_PBC_H
#define LMP_FIX_GRANULAR_WET_PBC_H

#include "fix.h"

namespace LAMMPS_NS {

class FixGranularWetPbc : public Fix {
 public:
  FixGranularWetPbc(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void pre_exchange() override;
};

}    // namespace LAMMPS_NS

#endif
#endif
