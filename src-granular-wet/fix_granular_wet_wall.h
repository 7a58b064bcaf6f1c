/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: fix granular/wet/wall, plane and region walls with the grains' own
   contact law and hysteretic capillary bridges (docs/computes.md).

     fix ID group granular/wet/wall xplane|yplane|zplane LO HI | region RID  young E poisson NU friction MU
         [damping ZETA] [tangential_damping ZETA_T] [capillary GAMMA V] [angle THETA]
         [viscosity ETA HMIN] [hysteresis yes|no]  [shear x|y|z VSHEAR]

   The wall's material (pair_coeff's keywords) is mixed with each grain type's (pair_coeff t t)
   by the pair style's rules, and the pair (grain, wall) goes through law/kernel.h as a pair
   whose partner is the wall (law/wall.h). The pair style applies the walls at the end of its
   compute, so that they see the velocities, half-kicks and setup rules of the pair forces (a
   run continued from a 'restart N' file is the unbroken run), and their energies go into the
   pair style's energy ledger. Each grain keeps a slot per wall it can touch at once (a plane
   each; a region as many as it has surfaces a grain can touch at once, LAMMPS's tmax), each
   slot the wall's number and a PairState, which migrate with the grain and go into restart
   files.
   Output: a global vector of 11, forces on the walls and their bookkeeping (see the doc page).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(granular/wet/wall,FixGranularWetWall);
// clang-format on
#else

#ifndef LMP_FIX_GRANULAR_WET_WALL_H
#define LMP_FIX_GRANULAR_WET_WALL_H

#include "fix.h"
#include "law/params.h"
#include "law/wall.h"
#include "type_pair_coefficients.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class PairGranularWet;

class FixGranularWetWall : public Fix {
 public:
  FixGranularWetWall(class LAMMPS *, int, char **);
  ~FixGranularWetWall() override;
  int setmask() override;
  void init() override;
  double compute_vector(int) override;

  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;

  // Called by the pair style: at its init (the wall's parameters for each grain type, mixed
  // with the grains' materials), and at the end of each force computation.
  void mix_with(const PairGranularWet &pair);
  void apply(PairGranularWet &pair);
  // whether the full-step velocity estimate is needed (damping or viscous bridges), and the
  // spins' (the tangential dashpot), for the pair style's half-kick fix
  bool has_velocity_forces() const;
  bool has_tangential_damping() const;

  static constexpr int nvector = 11;

 private:
  granular_wet::TypePairCoefficients wall;    // the wall's material, as given
  std::vector<granular_wet::PlaneWall> planes;    // the lower wall first if both
  std::vector<int> plane_is_upper;
  class Region *region;    // a region wall (then no planes), looked up at each init
  std::string region_id;
  int nslot;               // slots per grain: [wall number (-1: free), PairState]
  std::vector<granular_wet::PairParams> params;    // per grain type, mixed (index 1..ntypes)
  double **record;    // per atom: nslot slots
  int record_doubles;
  static constexpr int slot_doubles = 1 + granular_wet::pair_state_size;
  // one wall contact of a grain at this step: its wall number, geometry, the wall's radius of
  // curvature (law/wall.h) and velocity there, and which of the outputs it counts in
  struct WallContact {
    int wall;
    granular_wet::WallGap gap;
    double wall_radius;
    granular_wet::Vec3 velocity;
    int upper;
  };
  std::vector<WallContact> found;
  void find_contacts(int i, double reach);
  void parse_planes(int axis, const std::string &style_word, const char *lo, const char *hi);
  // this rank's sums of the last force computation, [wall]: force on the wall, contacts,
  // distant bridges; and the work the walls did on the grains since the fix was defined
  double force_on_wall[2][3];
  double contacts[2], bridges[2];
  double work;
  bigint reduced_step;
  double reduced[nvector];

  template <class F> void apply_features(PairGranularWet &pair);
};

}    // namespace LAMMPS_NS

#endif
#endif
