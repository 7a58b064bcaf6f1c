/* ----------------------------------------------------------------------
   GRANULAR-WET package: LAMMPS plugin entry point.

   The PyPI wheel ships no lammpsplugin.h, so the plugin record is declared here from the
   documented plugin interface (LAMMPS manual, "Writing plugins"): LAMMPS calls
   lammpsplugin_init(lmp, handle, regfunc) and we hand it one record per style.
   Not compiled for in-tree builds, where the PairStyle/FixStyle macros register the styles.
------------------------------------------------------------------------- */

#include "compute_granular_wet_ages.h"
#include "compute_granular_wet_clusters.h"
#include "compute_granular_wet_coordination.h"
#include "compute_granular_wet_energy.h"
#include "compute_granular_wet_equilibrium.h"
#include "compute_granular_wet_lifetimes.h"
#include "compute_granular_wet_pairs.h"
#include "compute_granular_wet_stress.h"
#include "fix_granular_wet_pbc.h"
#include "fix_granular_wet_servo.h"
#include "fix_granular_wet_wall.h"
#include "fix_granular_wet_shear.h"
#include "fix_granular_wet_state.h"
#include "fix_granular_wet_velocity.h"
#include "lammps.h"
#include "pair_granular_wet.h"

#ifndef GRANULAR_WET_LAMMPS_VERSION
#error "GRANULAR_WET_LAMMPS_VERSION (e.g. \"22 Jul 2025\") must be set by the build"
#endif

using namespace LAMMPS_NS;

extern "C" {
typedef void *(lammpsplugin_factory1)(void *);
typedef void *(lammpsplugin_factory2)(void *, int, char **);

typedef struct {
  const char *version;
  const char *style;
  const char *name;
  const char *info;
  const char *author;
  union {
    lammpsplugin_factory1 *v1;
    lammpsplugin_factory2 *v2;
  } creator;
  void *handle;
} lammpsplugin_t;

typedef void (*lammpsplugin_regfunc)(lammpsplugin_t *, void *);
}

static void *create_pair(void *lmp)
{
  return new PairGranularWet(static_cast<LAMMPS *>(lmp));
}

template <class T> static void *create_compute(void *lmp, int argc, char **argv)
{
  return new T(static_cast<LAMMPS *>(lmp), argc, argv);
}

static void *create_pbc_fix(void *lmp, int argc, char **argv)
{
  return new FixGranularWetPbc(static_cast<LAMMPS *>(lmp), argc, argv);
}

static void *create_servo_fix(void *lmp, int argc, char **argv)
{
  return new FixGranularWetServo(static_cast<LAMMPS *>(lmp), argc, argv);
}

static void *create_wall_fix(void *lmp, int argc, char **argv)
{
  return new FixGranularWetWall(static_cast<LAMMPS *>(lmp), argc, argv);
}

static void *create_state_fix(void *lmp, int argc, char **argv)
{
  return new FixGranularWetState(static_cast<LAMMPS *>(lmp), argc, argv);
}

static void *create_velocity_fix(void *lmp, int argc, char **argv)
{
  return new FixGranularWetVelocity(static_cast<LAMMPS *>(lmp), argc, argv);
}

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto reg = reinterpret_cast<lammpsplugin_regfunc>(regfunc);
  lammpsplugin_t plugin;

  plugin.version = GRANULAR_WET_LAMMPS_VERSION;
  plugin.style = "pair";
  plugin.name = "granular/wet";
  plugin.info = "GRANULAR-WET: Hertz-Mindlin contacts with hysteretic capillary bridges";
  plugin.author = "GRANULAR-WET developers";
  plugin.creator.v1 = &create_pair;
  plugin.handle = handle;
  (*reg)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "GRANULAR/WET/STATE";
  plugin.info = "GRANULAR-WET: per-pair bridge and contact state (internal to granular/wet)";
  plugin.creator.v2 = &create_state_fix;
  (*reg)(&plugin, lmp);

  plugin.name = "GRANULAR/WET/VELOCITY";
  plugin.info = "GRANULAR-WET: half-kicks for the full-step damping (internal to granular/wet)";
  plugin.creator.v2 = &create_velocity_fix;
  (*reg)(&plugin, lmp);

  plugin.name = "granular/wet/wall";
  plugin.info = "GRANULAR-WET: plane walls with the grains' contact law and capillary bridges";
  plugin.creator.v2 = &create_wall_fix;
  (*reg)(&plugin, lmp);

  plugin.name = "granular/wet/pbc";
  plugin.info = "GRANULAR-WET: wrap grains with remap-v velocity shifts before fix deform flips";
  plugin.creator.v2 = &create_pbc_fix;
  (*reg)(&plugin, lmp);

  plugin.name = "granular/wet/servo";
  plugin.info = "GRANULAR-WET: stress servo on box lengths with an affine dilation of the grains";
  plugin.creator.v2 = &create_servo_fix;
  (*reg)(&plugin, lmp);

  plugin.name = "granular/wet/shear";
  plugin.info = "GRANULAR-WET: Lees-Edwards simple shear by the box tilt, at a rate that follows L_y";
  plugin.creator.v2 = &create_compute<FixGranularWetShear>;
  (*reg)(&plugin, lmp);

  const struct {
    const char *name, *info;
    lammpsplugin_factory2 *creator;
  } computes[] = {
      {"granular/wet/stress", "GRANULAR-WET: stress decompositions of the model, section 3",
       &create_compute<ComputeGranularWetStress>},
      {"granular/wet/coordination", "GRANULAR-WET: z_c, z_d, z and the bridged fraction",
       &create_compute<ComputeGranularWetCoordination>},
      {"granular/wet/equilibrium", "GRANULAR-WET: unbalanced forces and torques",
       &create_compute<ComputeGranularWetEquilibrium>},
      {"granular/wet/clusters", "GRANULAR-WET: bridge-connected clusters",
       &create_compute<ComputeGranularWetClusters>},
      {"granular/wet/lifetimes", "GRANULAR-WET: lifetimes of broken bridges and contacts",
       &create_compute<ComputeGranularWetLifetimes>},
      {"granular/wet/ages", "GRANULAR-WET: ages of the existing bridges and contacts",
       &create_compute<ComputeGranularWetAges>},
      {"granular/wet/pairs", "GRANULAR-WET: per-pair local output",
       &create_compute<ComputeGranularWetPairs>},
      {"granular/wet/energy", "GRANULAR-WET: stored and dissipated energies by channel",
       &create_compute<ComputeGranularWetEnergy>},
  };
  plugin.style = "compute";
  for (const auto &c : computes) {
    plugin.name = c.name;
    plugin.info = c.info;
    plugin.creator.v2 = c.creator;
    (*reg)(&plugin, lmp);
  }
}
