/* ----------------------------------------------------------------------
   GRANULAR-WET package: fix granular/wet/servo (see the header).
------------------------------------------------------------------------- */

#include "fix_granular_wet_servo.h"

#include "atom.h"
#include "comm.h"
#include "compute.h"
#include "domain.h"
#include "error.h"
#include "input.h"
#include "modify.h"
#include "update.h"
#include "variable.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static const char *const USAGE =
    "fix ID all granular/wet/servo PRESSURE dim TARGET [dim TARGET ...] rate RATE band BAND";

FixGranularWetServo::FixGranularWetServo(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), pressure(nullptr), pending_rate{0.0, 0.0, 0.0}
{
  if (narg < 8) error->all(FLERR, "Fix granular/wet/servo: too few arguments: {}", USAGE);
  if (igroup != 0) error->all(FLERR, "Fix granular/wet/servo must use group all (it moves the box)");
  pressure_id = arg[3];
  bool have_rate = false, have_band = false;
  int iarg = 4;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (iarg + 1 >= narg) error->all(FLERR, "Fix granular/wet/servo: missing value after '{}': {}", key, USAGE);
    if (key == "x" || key == "y" || key == "z") {
      const int d = key[0] - 'x';
      if (std::find(dims.begin(), dims.end(), d) != dims.end())
        error->all(FLERR, "Fix granular/wet/servo: dimension {} given twice", key);
      if (d == 2 && domain->dimension == 2)
        error->all(FLERR, "Fix granular/wet/servo: no z length in a 2d simulation");
      if (!domain->periodicity[d])
        error->all(FLERR, "Fix granular/wet/servo: the box must be periodic along {}", key);
      dims.push_back(d);
      targets.push_back(parse_value(arg[iarg], arg[iarg + 1]));
    } else if (key == "rate") {
      rate = parse_value("rate", arg[iarg + 1]);
      have_rate = true;
    } else if (key == "band") {
      band = parse_value("band", arg[iarg + 1]);
      have_band = true;
    } else {
      error->all(FLERR, "Fix granular/wet/servo: unknown keyword '{}' (x, y, z, rate, band): {}", key, USAGE);
    }
    iarg += 2;
  }
  if (dims.empty()) error->all(FLERR, "Fix granular/wet/servo: no dimension (x, y or z) to control: {}", USAGE);
  if (!have_rate) error->all(FLERR, "Fix granular/wet/servo: missing keyword 'rate': {}", USAGE);
  if (!have_band) error->all(FLERR, "Fix granular/wet/servo: missing keyword 'band': {}", USAGE);
  for (int d : dims) box_change |= (d == 0 ? BOX_CHANGE_X : d == 1 ? BOX_CHANGE_Y : BOX_CHANGE_Z);
  restart_global = 1;
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extvector = 0;
}

FixGranularWetServo::Value FixGranularWetServo::parse_value(const char *keyword, const char *text)
{
  Value v;
  if (strncmp(text, "v_", 2) == 0) {
    v.variable = text + 2;
    return v;
  }
  v.number = utils::numeric(FLERR, text, false, lmp);
  if (!std::isfinite(v.number))
    error->all(FLERR, "Fix granular/wet/servo: {} must be finite, got {}", keyword, text);
  if (strcmp(keyword, "rate") == 0 && !(v.number >= 0.0))
    error->all(FLERR, "Fix granular/wet/servo: rate must be >= 0, got {}", text);
  if (strcmp(keyword, "band") == 0 && !(v.number > 0.0))
    error->all(FLERR, "Fix granular/wet/servo: band must be > 0, got {}", text);
  return v;
}

void FixGranularWetServo::resolve(Value &v, const char *keyword)
{
  if (v.variable.empty()) return;
  v.index = input->variable->find(v.variable.c_str());
  if (v.index < 0)
    error->all(FLERR, "Fix granular/wet/servo: {}: no variable named {}", keyword, v.variable);
  if (!input->variable->equalstyle(v.index))
    error->all(FLERR, "Fix granular/wet/servo: {}: variable {} is not equal-style", keyword, v.variable);
}

double FixGranularWetServo::value_of(Value &v)
{
  return v.variable.empty() ? v.number : input->variable->compute_equal(v.index);
}

int FixGranularWetServo::setmask()
{
  return POST_INTEGRATE | END_OF_STEP;
}

void FixGranularWetServo::init()
{
  pressure = modify->get_compute_by_id(pressure_id);
  if (!pressure) error->all(FLERR, "Fix granular/wet/servo: no compute with ID {}", pressure_id);
  if (!pressure->pressflag || !pressure->vector_flag)
    error->all(FLERR, "Fix granular/wet/servo: compute {} is not a compute pressure", pressure_id);
  for (auto &t : targets) resolve(t, "target");
  resolve(rate, "rate");
  resolve(band, "band");
  // another fix moving the same length is refused by LAMMPS itself (box_change flags)
}

void FixGranularWetServo::setup(int /*vflag*/)
{
  pressure->addstep(update->ntimestep + 1);
}

void FixGranularWetServo::end_of_step()
{
  if (pressure->invoked_vector != update->ntimestep) pressure->compute_vector();
  const double *stress = pressure->vector;    // xx yy zz xy xz yz
  const double rmax = value_of(rate), width = value_of(band);
  if (!(rmax >= 0.0) || !(width > 0.0) || !std::isfinite(rmax) || !std::isfinite(width))
    error->all(FLERR, "Fix granular/wet/servo: rate {} must be finite and >= 0 and band {} finite "
               "and > 0 at step {}", rmax, width, update->ntimestep);
  for (size_t k = 0; k < dims.size(); k++) {
    const int d = dims[k];
    const double target = value_of(targets[k]);
    if (!std::isfinite(target))
      error->all(FLERR, "Fix granular/wet/servo: the {} target is {} at step {}", "xyz"[d], target, update->ntimestep);
    pending_rate[d] = rmax * std::clamp((stress[d] - target) / width, -1.0, 1.0);
  }
  pressure->addstep(update->ntimestep + 1);
}

void FixGranularWetServo::post_integrate()
{
  const double dt = update->dt;
  // box fractions before, new lengths about the centre, positions back from the fractions
  domain->x2lamda(atom->nlocal);
  for (int d : dims) {
    const double centre = 0.5 * (domain->boxlo[d] + domain->boxhi[d]);
    const double half = 0.5 * (domain->boxhi[d] - domain->boxlo[d]) * (1.0 + pending_rate[d] * dt);
    domain->boxlo[d] = centre - half;
    domain->boxhi[d] = centre + half;
  }
  domain->set_global_box();
  domain->set_local_box();
  domain->lamda2x(atom->nlocal);
}

// restart record: a tag (the number of values that follow) and the three pending rates
void FixGranularWetServo::write_restart(FILE *fp)
{
  const double record[4] = {3.0, pending_rate[0], pending_rate[1], pending_rate[2]};
  if (comm->me == 0) {
    const int size = sizeof(record);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(record, sizeof(double), 4, fp);
  }
}

void FixGranularWetServo::restart(char *buf)
{
  const auto *record = reinterpret_cast<const double *>(buf);
  if (record[0] != 3.0)
    error->all(FLERR, "Fix granular/wet/servo {}: the restart file holds a servo record of another format", id);
  for (int d : dims) {
    pending_rate[d] = record[1 + d];
    if (!std::isfinite(pending_rate[d]))
      error->all(FLERR, "Fix granular/wet/servo {}: the restart file's rate of {} is {}", id, "xyz"[d], pending_rate[d]);
  }
}

double FixGranularWetServo::compute_vector(int n)
{
  return pending_rate[n];    // strain rate (1/L dL/dt) of x, y, z for the next step (0 if fixed)
}
