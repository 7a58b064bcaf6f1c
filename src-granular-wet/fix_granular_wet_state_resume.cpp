/* ----------------------------------------------------------------------
   GRANULAR-WET package: the per-pair state store's end-of-step force record, with which a run
   continued from a 'restart N' file is the unbroken run (see fix_granular_wet_state.h).

   Velocity Verlet computes the forces of step n with the half-step velocities v(n - 1/2) and
   omega(n - 1/2), then kicks them to v(n), omega(n), which restart files hold. A run continued
   from such a file recomputes step n's forces in its setup; with the full-step velocities the
   velocity-dependent forces (normal and tangential damping, the tangential springs' sliding
   limit) would differ from those the unbroken run used for its next half-kick. So a file
   written during a run also holds each grain's force and torque of that step (the integrator's
   f(n), torque(n)), and the setup of the first run after reading it computes the pair forces
   with the half-step velocities the unbroken run had:
     v(n - 1/2) = v(n) - dt/2 f(n)/m,   omega(n - 1/2) = omega(n) - dt/2 torque(n)/(0.4 m r^2)
   (fix nve/sphere's half-kick, undone), restoring v(n) and omega(n) right after the pair
   compute. With the full-step damping (fix_granular_wet_velocity.h) the record also holds the
   half-kick dt/2 f(n-1)/m the unbroken run added to v(n - 1/2) for the viscous force of step n
   (and the spins' dt/2 torque(n-1)/I of the tangential dashpot), which the setup gives back to
   that fix. Positions, coefficients and every other force are computed afresh, so a deck that
   changes something before the run gets that change. write_restart between runs holds no such
   record: 'run A' then 'run B' recompute the forces at the second setup as well.
------------------------------------------------------------------------- */

#include "fix_granular_wet_state.h"
#include "fix_granular_wet_velocity.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;

// The time integrator whose half-kick the setup undoes, or nullptr (with the reason) if the
// scene has another one.
static const Fix *sphere_integrator(LAMMPS *lmp, std::string &why)
{
  const Fix *found = nullptr;
  for (const Fix *f : lmp->modify->get_fix_list()) {
    if (!f->time_integrate) continue;
    if (found || std::strcmp(f->style, "nve/sphere") != 0 || f->igroup != 0) {
      why = fmt::format("fix {} ({}) integrates the grains", f->id, f->style);
      return nullptr;
    }
    found = f;
  }
  if (!found) why = "no fix nve/sphere integrates the grains";
  if (lmp->domain->dimension != 3) why = "the half-kick of a 2d disc is not undone";
  return lmp->domain->dimension == 3 ? found : nullptr;
}

void FixGranularWetState::grow_end_force(int nmax)
{
  memory->grow(end_force, nmax, end_record_doubles, "granular/wet/state:end_force");
  memory->grow(has_end_force, nmax, "granular/wet/state:has_end_force");
}

int FixGranularWetState::pack_end_force(int i, double *buf) const
{
  // during a run (restart N) the atoms hold the forces of this step's end; between runs
  // (write_restart) the next run recomputes them anyway
  if (update->whichflag == 0) {
    buf[0] = 0.0;
    return 1;
  }
  buf[0] = 1.0;
  for (int d = 0; d < 3; d++) {
    buf[1 + d] = atom->f[i][d];
    buf[4 + d] = atom->torque[i][d];
    buf[7 + d] = velocity_fix ? velocity_fix->half_kick()[i][d] : 0.0;
    buf[10 + d] = velocity_fix ? velocity_fix->spin_half_kick()[i][d] : 0.0;
  }
  return 1 + end_record_doubles;
}

void FixGranularWetState::setup_pre_force(int /*vflag*/)
{
  // (the pair style creates it in its init, before this setup; restart N files written during
  // the run take the half-kicks from it)
  velocity_fix = dynamic_cast<FixGranularWetVelocity *>(modify->get_fix_by_id(FixGranularWetVelocity::internal_id));
  if (resume_step != update->ntimestep || update->whichflag != 1) return;
  const int nlocal = atom->nlocal;
  int mine = 0, any = 0;
  for (int i = 0; i < nlocal; i++) mine |= has_end_force[i];
  MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, world);
  if (!any) return;
  std::string why;
  if (!sphere_integrator(lmp, why)) {
    if (comm->me == 0)
      error->warning(FLERR, "Pair granular/wet: the forces of restart step {} are recomputed with the "
                     "full-step velocities ({}): the run departs from the unbroken one at round-off "
                     "times the damping", update->ntimestep, why);
    return;
  }
  double **v = atom->v, **omega = atom->omega, **f = end_force;
  const double *m = atom->rmass, *r = atom->radius;
  const double half_dt = 0.5 * update->dt * force->ftm2v;
  saved_velocity.resize(6 * static_cast<size_t>(nlocal));
  for (int i = 0; i < nlocal; i++)
    for (int d = 0; d < 3; d++) {
      saved_velocity[6 * i + d] = v[i][d];
      saved_velocity[6 * i + 3 + d] = omega[i][d];
      if (!has_end_force[i]) continue;
      v[i][d] -= half_dt * f[i][d] / m[i];
      omega[i][d] -= half_dt * f[i][3 + d] / (0.4 * m[i] * r[i] * r[i]);
    }
  comm->forward_comm();    // the ghosts' half-step velocities
  half_step_velocities = true;
  // the half-kicks of the unbroken run, for the velocity fix's setup to keep
  if (velocity_fix) {
    const double zero[6] = {};
    for (int i = 0; i < nlocal; i++) velocity_fix->restore_half_kick(i, has_end_force[i] ? &end_force[i][6] : zero);
    comm->forward_comm(velocity_fix);
  }
}

// right after the pair compute of the setup: the full-step velocities back, the record used
void FixGranularWetState::setup_pre_reverse(int /*eflag*/, int /*vflag*/)
{
  resume_step = -1;
  for (int i = 0; i < atom->nlocal; i++) has_end_force[i] = 0;
  if (!half_step_velocities) return;
  double **v = atom->v, **omega = atom->omega;
  for (int i = 0; i < atom->nlocal; i++)
    for (int d = 0; d < 3; d++) {
      v[i][d] = saved_velocity[6 * i + d];
      omega[i][d] = saved_velocity[6 * i + 3 + d];
    }
  saved_velocity.clear();
  half_step_velocities = false;
}
