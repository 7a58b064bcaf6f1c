// Compile-only check that the package sources fit a LAMMPS source tree: LAMMPS's generated
// style_*.h headers include every style header twice, once plainly (class definitions) and
// once with <KIND>_CLASS defined inside the registration functions of force.cpp/modify.cpp,
// where the PairStyle/FixStyle/ComputeStyle macros expand to map insertions. Built by CMake
// (target intree_style_check) with the plugin's flags but without plugin.cpp.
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
#include "fix_granular_wet_shear.h"
#include "fix_granular_wet_state.h"
#include "fix_granular_wet_velocity.h"
#include "fix_granular_wet_wall.h"
#include "pair_granular_wet.h"

#include <map>
#include <string>

namespace LAMMPS_NS {
using PairCreator = Pair *(*) (LAMMPS *);
using FixCreator = Fix *(*) (LAMMPS *, int, char **);
using ComputeCreator = Compute *(*) (LAMMPS *, int, char **);
template <class T> static Pair *pair_creator(LAMMPS *lmp) { return new T(lmp); }
template <class T> static Fix *fix_creator(LAMMPS *lmp, int n, char **a) { return new T(lmp, n, a); }
template <class T> static Compute *compute_creator(LAMMPS *lmp, int n, char **a) { return new T(lmp, n, a); }

std::map<std::string, PairCreator> in_tree_pair_styles()
{
  std::map<std::string, PairCreator> m;
#define PAIR_CLASS
#define PairStyle(key, Class) m[#key] = &pair_creator<Class>;
#include "pair_granular_wet.h"
#undef PairStyle
#undef PAIR_CLASS
  return m;
}

std::map<std::string, FixCreator> in_tree_fix_styles()
{
  std::map<std::string, FixCreator> m;
#define FIX_CLASS
#define FixStyle(key, Class) m[#key] = &fix_creator<Class>;
#include "fix_granular_wet_pbc.h"
#include "fix_granular_wet_servo.h"
#include "fix_granular_wet_shear.h"
#include "fix_granular_wet_state.h"
#include "fix_granular_wet_velocity.h"
#include "fix_granular_wet_wall.h"
#undef FixStyle
#undef FIX_CLASS
  return m;
}

std::map<std::string, ComputeCreator> in_tree_compute_styles()
{
  std::map<std::string, ComputeCreator> m;
#define COMPUTE_CLASS
#define ComputeStyle(key, Class) m[#key] = &compute_creator<Class>;
#include "compute_granular_wet_ages.h"
#include "compute_granular_wet_clusters.h"
#include "compute_granular_wet_coordination.h"
#include "compute_granular_wet_energy.h"
#include "compute_granular_wet_equilibrium.h"
#include "compute_granular_wet_lifetimes.h"
#include "compute_granular_wet_pairs.h"
#include "compute_granular_wet_stress.h"
#undef ComputeStyle
#undef COMPUTE_CLASS
  return m;
}
}    // namespace LAMMPS_NS
