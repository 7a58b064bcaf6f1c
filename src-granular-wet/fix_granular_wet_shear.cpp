/* ----------------------------------------------------------------------
   GRANULAR-WET package: fix granular/wet/shear (see the header).
------------------------------------------------------------------------- */

#include "fix_granular_wet_shear.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "modify.h"
#include "update.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;

static const char *const USAGE = "fix ID all granular/wet/shear GDOT [flip yes|no]";

FixGranularWetShear::FixGranularWetShear(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), shear_rate(0.0), flip(true)
{
  if (narg < 4) error->all(FLERR, "Fix granular/wet/shear: missing the shear rate: {}", USAGE);
  if (igroup != 0) error->all(FLERR, "Fix granular/wet/shear must use group all (it tilts the box)");
  if (utils::is_double(arg[3])) shear_rate = std::strtod(arg[3], nullptr);
  if (!utils::is_double(arg[3]) || !std::isfinite(shear_rate))
    error->all(FLERR, "Fix granular/wet/shear: the shear rate GDOT must be a finite number, got '{}'", arg[3]);
  int iarg = 4;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key != "flip") error->all(FLERR, "Fix granular/wet/shear: unknown keyword '{}' (flip): {}", key, USAGE);
    if (iarg + 1 >= narg) error->all(FLERR, "Fix granular/wet/shear: missing yes or no after 'flip': {}", USAGE);
    const std::string value = arg[iarg + 1];
    if (value != "yes" && value != "no")
      error->all(FLERR, "Fix granular/wet/shear: flip must be yes or no, got '{}'", value);
    flip = value == "yes";
    iarg += 2;
  }
  if (!domain->triclinic)
    error->all(FLERR, "Fix granular/wet/shear needs a triclinic box (change_box all triclinic)");
  if (!domain->xperiodic || !domain->yperiodic)
    error->all(FLERR, "Fix granular/wet/shear needs a box periodic in x and y");
  box_change = BOX_CHANGE_XY;
  force_reneighbor = 1;
  next_reneighbor = -1;
  scalar_flag = 1;
  global_freq = 1;
  extscalar = 0;
}

int FixGranularWetShear::setmask()
{
  return POST_INTEGRATE;
}

void FixGranularWetShear::init()
{
  if (!comm->ghost_velocity)
    error->all(FLERR, "Fix granular/wet/shear needs comm_modify vel yes (the images' velocities carry the shear)");
  if (flip && (comm->style != Comm::BRICK || comm->procgrid[0] > 2))
    error->all(FLERR, "Fix granular/wet/shear: a box flip moves grains across the whole x range, which "
               "needs comm_style brick with at most 2 processors along x (here {}): use e.g. 'processors 2 * *' "
               "or 'processors 1 * *'", comm->style == Comm::BRICK ? comm->procgrid[0] : -1);
  // Domain::init clears these (they are fix deform's otherwise): the velocity shifts by h_rate
  // of a grain wrapped across a y boundary and of the ghost images. The atom style copies
  // them in Atom::init, which runs before the fixes' init: run it again (it only refreshes
  // settings once the restart data are unpacked), or the ghosts would lack the shift.
  domain->deform_flag = 1;
  domain->deform_vremap = 1;
  domain->deform_groupbit = groupbit;
  atom->init();
  // the tilt rate and velocities follow L_y of this step: a fix that moves box lengths after
  // the grains have moved must act first
  bool after_this = false;
  for (const Fix *f : modify->get_fix_list()) {
    if (f == this) after_this = true;
    else if (after_this && (f->box_change & BOX_CHANGE_Y) && std::strncmp(f->style, "granular/wet/servo", 18) == 0)
      error->all(FLERR, "Fix granular/wet/shear {} must be defined after fix {} ({}), which moves L_y",
                 id, f->id, f->style);
  }
  set_tilt_rate();
}

void FixGranularWetShear::setup(int /*vflag*/)
{
  set_tilt_rate();
}

void FixGranularWetShear::set_tilt_rate()
{
  for (int i = 0; i < 6; i++) domain->h_rate[i] = 0.0;
  for (int i = 0; i < 3; i++) domain->h_ratelo[i] = 0.0;
  domain->h_rate[5] = shear_rate * domain->yprd;
  // the streaming profile that compute temp/deform subtracts, h_rate[5] lambda_y + h_ratelo[0]:
  // GDOT (y - y_centre), centred like the velocity changes when L_y moves, so that it stays the
  // grains' mean profile (the box's x bounds do not move; nothing else reads h_ratelo)
  domain->h_ratelo[0] = -0.5 * domain->h_rate[5];
}

void FixGranularWetShear::post_integrate()
{
  // The grains have just drifted with the velocities of the last step, whose image shift was
  // h_rate[5]: the images drift as far. Then, if L_y has changed (a stress servo, which acts
  // before this fix), the images move at the new GDOT * L_y, and every grain's v_x takes the
  // matching share of the change, (lambda_y - 1/2) times it (about the centre, so the mean
  // velocity is kept): a grain and its image across y keep the velocity difference GDOT * L_y
  // whichever of them the cell holds.
  const double tilt_rate_before = domain->h_rate[5], tilt_rate_now = shear_rate * domain->yprd;
  domain->xy += tilt_rate_before * update->dt;
  if (tilt_rate_now != tilt_rate_before) {
    double **x = atom->x, **v = atom->v;
    const double ylo = domain->boxlo[1], ly = domain->yprd, yz = domain->yz, zlo = domain->boxlo[2];
    const double hinv_z = 1.0 / domain->zprd;
    for (int i = 0; i < atom->nlocal; i++) {
      const double lambda_z = (x[i][2] - zlo) * hinv_z;
      const double lambda_y = (x[i][1] - ylo - lambda_z * yz) / ly;
      v[i][0] += (tilt_rate_now - tilt_rate_before) * (lambda_y - 0.5);
    }
  }
  int m = 0;
  if (flip) {
    if (domain->xy > 0.5 * domain->xprd) m = -1;
    else if (domain->xy < -0.5 * domain->xprd) m = 1;
  }
  if (m) {
    // the same lattice of images: B' = B + m A; the image flags keep every unwrapped position,
    // and the reneighbouring of this step wraps the grains into the new cell (x only: no
    // velocity shift)
    domain->xy += m * domain->xprd;
    domain->image_flip(m, 0, 0);
    next_reneighbor = update->ntimestep;
  }
  domain->set_global_box();
  domain->set_local_box();
  set_tilt_rate();
}

double FixGranularWetShear::compute_scalar()
{
  return shear_rate * domain->yprd;    // d(xy)/dt (length/time)
}
