/* ----------------------------------------------------------------------
   GRANULAR-WET package: compute granular/wet/equilibrium (see the header).
------------------------------------------------------------------------- */

#include "compute_granular_wet_equilibrium.h"

#include "atom.h"
#include "error.h"
#include "input.h"
#include "update.h"
#include "variable.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

ComputeGranularWetEquilibrium::ComputeGranularWetEquilibrium(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg)
{
  if (narg != 5)
    error->all(FLERR, "Compute granular/wet/equilibrium: expected 'compute ID group "
                      "granular/wet/equilibrium FORCE LENGTH'");
  parse(force_scale, arg[3], "FORCE");
  parse(length_scale, arg[4], "LENGTH");
  if (!atom->torque_flag) error->all(FLERR, "Compute granular/wet/equilibrium requires per-atom torque (atom_style sphere)");
  vector_flag = 1;
  size_vector = 4;
  extvector = 0;
  vector = values;
}

void ComputeGranularWetEquilibrium::parse(Scale &s, const char *text, const char *what)
{
  if (strncmp(text, "v_", 2) == 0) {
    s.variable = text + 2;
  } else {
    s.value = utils::numeric(FLERR, text, false, lmp);
    if (!(s.value > 0.0))
      error->all(FLERR, "Compute granular/wet/equilibrium: {} scale must be > 0, got {}", what, text);
  }
}

void ComputeGranularWetEquilibrium::init()
{
  for (Scale *s : {&force_scale, &length_scale}) {
    if (s->variable.empty()) continue;
    s->index = input->variable->find(s->variable.c_str());
    if (s->index < 0)
      error->all(FLERR, "Compute granular/wet/equilibrium: variable {} does not exist", s->variable);
    if (!input->variable->equalstyle(s->index))
      error->all(FLERR, "Compute granular/wet/equilibrium: variable {} is not equal-style", s->variable);
  }
}

double ComputeGranularWetEquilibrium::evaluate(Scale &s) const
{
  if (s.variable.empty()) return s.value;
  const double v = input->variable->compute_equal(s.index);
  if (!(v > 0.0))
    error->all(FLERR, "Compute granular/wet/equilibrium: variable {} = {} is not > 0", s.variable, v);
  return v;
}

void ComputeGranularWetEquilibrium::compute_vector()
{
  invoked_vector = update->ntimestep;
  double **f = atom->f;
  double **t = atom->torque;
  const int *mask = atom->mask;
  double local_max[2] = {0.0, 0.0};
  double local_sum[3] = {0.0, 0.0, 0.0};    // |F|, |T|, count
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double fi = std::sqrt(f[i][0] * f[i][0] + f[i][1] * f[i][1] + f[i][2] * f[i][2]);
    const double ti = std::sqrt(t[i][0] * t[i][0] + t[i][1] * t[i][1] + t[i][2] * t[i][2]);
    local_max[0] = std::fmax(local_max[0], fi);
    local_max[1] = std::fmax(local_max[1], ti);
    local_sum[0] += fi;
    local_sum[1] += ti;
    local_sum[2] += 1.0;
  }
  double gmax[2], gsum[3];
  MPI_Allreduce(local_max, gmax, 2, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(local_sum, gsum, 3, MPI_DOUBLE, MPI_SUM, world);
  const double F = evaluate(force_scale);
  const double L = evaluate(length_scale);
  const double n = gsum[2] > 0.0 ? gsum[2] : 1.0;
  values[0] = gmax[0] / F;
  values[1] = gsum[0] / n / F;
  values[2] = gmax[1] / (L * F);
  values[3] = gsum[1] / n / (L * F);
}
