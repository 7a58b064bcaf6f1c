/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: fix granular/wet/shear, simple shear of a periodic cell by its tilt
   (Lees-Edwards boundaries), at a shear rate that stays the imposed one when L_y changes.

     fix ID all granular/wet/shear GDOT [flip yes|no]

   GDOT = the shear rate dv_x/dy (1/time, either sign). The box must be triclinic and periodic
   in x and y. On every step, once the grains have moved (post_integrate, before the forces),
   the tilt grows by
     d(xy) = GDOT * L_y * dt
   with the current L_y (a stress servo on L_y, fix granular/wet/servo, does not change the
   rate), and the grains keep their positions: the streaming velocity GDOT * y is part of their
   velocities, and a grain that crosses a y boundary, or its image, has its v_x shifted by
   GDOT * L_y (what fix deform ... remap v does). comm_modify vel yes is needed. When L_y
   changes (fix granular/wet/servo, which must then be defined before this fix), every grain's
   v_x changes by (lambda_y - 1/2) times the change of GDOT * L_y (lambda_y its fraction of the
   cell height), so that a grain and its image keep the velocity difference GDOT * L_y.
   With flip yes (the default) the tilt is taken back by L_x whenever |xy| exceeds L_x / 2: the
   same lattice of images, described by a less skewed cell. A flip moves grains by up to L_x in
   box fractions, which needs at most 2 processors along x.
   The fix has no state beyond the box: as the box change happens before the forces, the box,
   positions and forces at the end of a step belong together, and a run continued from any
   restart file (write_restart or restart N) is the unbroken run.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(granular/wet/shear,FixGranularWetShear);
// clang-format on
#else

#ifndef LMP_FIX_GRANULAR_WET_SHEAR_H
#define LMP_FIX_GRANULAR_WET_SHEAR_H

#include "fix.h"

namespace LAMMPS_NS {

class FixGranularWetShear : public Fix {
 public:
  FixGranularWetShear(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_integrate() override;
  double compute_scalar() override;

 private:
  double shear_rate;    // dv_x/dy (1/time)
  bool flip;
  void set_tilt_rate();
};

}    // namespace LAMMPS_NS

#endif
#endif
