/* ----------------------------------------------------------------------
   GRANULAR-WET package: fix granular/wet/velocity (see the header).
------------------------------------------------------------------------- */

#include "fix_granular_wet_velocity.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixGranularWetVelocity::FixGranularWetVelocity(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), kick(nullptr), spin_kick(nullptr), restored(false), spins(false)
{
  if (narg != 3) error->all(FLERR, "Illegal fix {} command: it takes no arguments (it is internal to pair granular/wet)", style);
  if (igroup != 0) error->all(FLERR, "Fix {} must use group all", style);
  comm_forward = 3;
  maxexchange = 6;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  for (int i = 0; i < atom->nmax; i++) set_arrays(i);
}

FixGranularWetVelocity::~FixGranularWetVelocity()
{
  if (copymode) return;
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(kick);
  memory->destroy(spin_kick);
}

void FixGranularWetVelocity::with_spins(bool on)
{
  spins = on;
  comm_forward = spins ? 6 : 3;
}

int FixGranularWetVelocity::setmask()
{
  // (a minimisation sets up with zero half-kicks and never integrates: MIN_PRE_FORCE only
  // sends those zeros to the ghosts of each new list)
  return INITIAL_INTEGRATE | PRE_FORCE | MIN_PRE_FORCE | POST_RUN;
}

// Before the integrator's first half-kick of step n + 1, the grains still hold the forces of
// step n (no fix changes them in initial_integrate), whatever the order of the fixes.
void FixGranularWetVelocity::initial_integrate(int /*vflag*/)
{
  const double half_dt = 0.5 * update->dt * force->ftm2v;
  double **f = atom->f;
  const double *m = atom->rmass;
  for (int i = 0; i < atom->nlocal; i++)
    for (int d = 0; d < 3; d++) kick[i][d] = half_dt * f[i][d] / m[i];
  if (!spins) return;
  // (as fix nve/sphere: the moment of inertia of a solid sphere)
  double **torque = atom->torque;
  const double *r = atom->radius;
  for (int i = 0; i < atom->nlocal; i++) {
    const double per_inertia = half_dt / (0.4 * m[i] * r[i] * r[i]);
    for (int d = 0; d < 3; d++) spin_kick[i][d] = per_inertia * torque[i][d];
  }
}

// (fix granular/wet/state restores the half-kicks in its own setup_pre_force, before or after
// this one: either way the restored values stay, and the flag is gone by the first step or
// the end of the run)
void FixGranularWetVelocity::setup_pre_force(int /*vflag*/)
{
  if (!restored)
    for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
  comm->forward_comm(this);
}

void FixGranularWetVelocity::pre_force(int /*vflag*/)
{
  restored = false;
  comm->forward_comm(this);
}

void FixGranularWetVelocity::min_pre_force(int /*vflag*/)
{
  comm->forward_comm(this);
}

void FixGranularWetVelocity::post_run()
{
  restored = false;
}

void FixGranularWetVelocity::restore_half_kick(int i, const double *value)
{
  std::memcpy(kick[i], value, 3 * sizeof(double));
  std::memcpy(spin_kick[i], value + 3, 3 * sizeof(double));
  restored = true;
}

double FixGranularWetVelocity::memory_usage()
{
  return 6.0 * atom->nmax * sizeof(double);
}

void FixGranularWetVelocity::grow_arrays(int nmax)
{
  memory->grow(kick, nmax, 3, "granular/wet/velocity:kick");
  memory->grow(spin_kick, nmax, 3, "granular/wet/velocity:spin_kick");
}

void FixGranularWetVelocity::copy_arrays(int i, int j, int /*delflag*/)
{
  std::memcpy(kick[j], kick[i], 3 * sizeof(double));
  std::memcpy(spin_kick[j], spin_kick[i], 3 * sizeof(double));
}

void FixGranularWetVelocity::set_arrays(int i)
{
  kick[i][0] = kick[i][1] = kick[i][2] = 0.0;
  spin_kick[i][0] = spin_kick[i][1] = spin_kick[i][2] = 0.0;
}

int FixGranularWetVelocity::pack_exchange(int i, double *buf)
{
  std::memcpy(buf, kick[i], 3 * sizeof(double));
  std::memcpy(buf + 3, spin_kick[i], 3 * sizeof(double));
  return 6;
}

int FixGranularWetVelocity::unpack_exchange(int nlocal, double *buf)
{
  std::memcpy(kick[nlocal], buf, 3 * sizeof(double));
  std::memcpy(spin_kick[nlocal], buf + 3, 3 * sizeof(double));
  return 6;
}

// a velocity difference: the same for every periodic image, also across a sheared boundary
int FixGranularWetVelocity::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  int m = 0;
  for (int k = 0; k < n; k++) {
    for (int d = 0; d < 3; d++) buf[m++] = kick[list[k]][d];
    if (spins)
      for (int d = 0; d < 3; d++) buf[m++] = spin_kick[list[k]][d];
  }
  return m;
}

void FixGranularWetVelocity::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) {
    for (int d = 0; d < 3; d++) kick[i][d] = buf[m++];
    if (spins)
      for (int d = 0; d < 3; d++) spin_kick[i][d] = buf[m++];
  }
}
