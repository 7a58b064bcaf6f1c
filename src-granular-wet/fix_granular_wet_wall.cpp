/* ----------------------------------------------------------------------
   GRANULAR-WET package: fix granular/wet/wall (see the header).
------------------------------------------------------------------------- */

#include "fix_granular_wet_wall.h"

#include "fix_granular_wet_velocity.h"
#include "pair_granular_wet.h"
#include "rank_error.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "memory.h"
#include "region.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace granular_wet;

static const char *const USAGE =
    "fix ID group granular/wet/wall xplane|yplane|zplane LO HI | region RID young E poisson NU friction MU "
    "[damping ZETA] [tangential_damping ZETA_T] [capillary GAMMA V] [angle THETA] [viscosity ETA HMIN] "
    "[hysteresis yes|no] [shear x|y|z VSHEAR]";
static constexpr const char *WHERE = "Fix granular/wet/wall";
// version of the per-atom restart record (the slots of the walls)
static constexpr int restart_format = 1;

FixGranularWetWall::FixGranularWetWall(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), region(nullptr), nslot(0), record(nullptr), record_doubles(0), force_on_wall{},
    contacts{}, bridges{}, work(0.0), reduced_step(-1), reduced{}
{
  if (narg < 5) error->all(FLERR, "{}: too few arguments: {}", WHERE, USAGE);
  const std::string style_word = arg[3];
  int axis = -1;
  if (style_word == "xplane") axis = 0;
  else if (style_word == "yplane") axis = 1;
  else if (style_word == "zplane") axis = 2;
  else if (style_word != "region")
    error->all(FLERR, "{}: unknown wall style '{}' (xplane, yplane, zplane or region): {}", WHERE, style_word, USAGE);
  int first_keyword = 6;
  if (axis < 0) {
    region_id = arg[4];
    region = domain->get_region_by_id(region_id);
    if (!region) error->all(FLERR, "{}: region {} does not exist", WHERE, region_id);
    nslot = region->tmax;
    first_keyword = 5;
  } else {
    if (narg < 6) error->all(FLERR, "{}: too few arguments: {}", WHERE, USAGE);
    parse_planes(axis, style_word, arg[4], arg[5]);
    nslot = static_cast<int>(planes.size());
  }
  const PairGranularWet *pair = PairGranularWet::in_use(lmp, "granular/wet/wall", "Fix");
  int iarg = pair->parse_coefficients(narg, arg, first_keyword, wall, WHERE, true);
  if (wall.material.rolling_friction > 0.0 || wall.material.twisting != 0.0)
    error->all(FLERR, "{}: a wall resists no rolling or twisting of the grains: keywords 'rolling' and "
               "'twisting' are pair_coeff's only", WHERE);
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key == "shear") {
      if (iarg + 2 >= narg) error->all(FLERR, "{}: shear needs a direction and a speed: {}", WHERE, USAGE);
      const std::string dim = arg[iarg + 1];
      const int d = dim == "x" ? 0 : dim == "y" ? 1 : dim == "z" ? 2 : -1;
      if (d < 0) error->all(FLERR, "{}: shear direction must be x, y or z, got '{}'", WHERE, dim);
      if (region) error->all(FLERR, "{}: shear moves plane walls; a region wall moves with the region (region ... move)", WHERE);
      if (d == axis)
        error->all(FLERR, "{}: shear {} moves a {} wall along its normal: a shear is in the wall's plane",
                   WHERE, dim, style_word);
      const double speed = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (!std::isfinite(speed)) error->all(FLERR, "{}: shear speed must be finite, got {}", WHERE, arg[iarg + 2]);
      for (PlaneWall &w : planes) {
        w.velocity = Vec3{};
        (d == 0 ? w.velocity.x : d == 1 ? w.velocity.y : w.velocity.z) = speed;
      }
      iarg += 3;
    } else {
      error->all(FLERR,
                 "{}: unknown keyword '{}' (known: young poisson friction damping tangential_damping "
                 "capillary angle viscosity hysteresis shear)", WHERE, key);
    }
  }

  record_doubles = nslot * slot_doubles;
  restart_peratom = 1;
  create_attribute = 1;
  maxexchange = record_doubles;
  vector_flag = 1;
  size_vector = nvector;
  global_freq = 1;
  extvector = 1;

  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nmax; i++) set_arrays(i);
}

void FixGranularWetWall::parse_planes(int axis, const std::string &style_word, const char *lo, const char *hi)
{
  if (axis == 2 && domain->dimension == 2) error->all(FLERR, "{}: no zplane in a 2d simulation", WHERE);
  if (domain->periodicity[axis])
    error->all(FLERR, "{}: the box is periodic along {}: a {} wall needs a non-periodic boundary there",
               WHERE, "xyz"[axis], style_word);
  for (int side = 0; side < 2; side++) {
    const std::string word = side == 0 ? lo : hi;
    if (word == "NULL") continue;
    PlaneWall w;
    w.axis = axis;
    w.position = utils::numeric(FLERR, word, false, lmp);
    if (!std::isfinite(w.position)) error->all(FLERR, "{}: wall position must be finite, got {}", WHERE, word);
    w.side = side == 0 ? 1 : -1;
    planes.push_back(w);
    plane_is_upper.push_back(side);
  }
  if (planes.empty()) error->all(FLERR, "{}: both walls are NULL: {}", WHERE, USAGE);
  if (planes.size() == 2 && !(planes[0].position < planes[1].position))
    error->all(FLERR, "{}: the lower wall ({}) must be below the upper one ({})", WHERE, lo, hi);

}

FixGranularWetWall::~FixGranularWetWall()
{
  if (copymode) return;
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(record);
}

// (no hook of its own: the pair style applies the walls in its force computation)
int FixGranularWetWall::setmask() { return 0; }

void FixGranularWetWall::init()
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "{} requires atom_style sphere", WHERE);
  PairGranularWet::in_use(lmp, "granular/wet/wall", "Fix");
  if (!region_id.empty()) {
    region = domain->get_region_by_id(region_id);
    if (!region) error->all(FLERR, "{}: region {} does not exist", WHERE, region_id);
    if (region->tmax != nslot)
      error->all(FLERR, "{}: region {} was redefined with another number of surfaces", WHERE, region_id);
  }
  if (params.size() != static_cast<size_t>(atom->ntypes + 1))
    error->all(FLERR, "{}: the pair style did not take this wall into account at its init "
               "(internal error)", WHERE);
}

void FixGranularWetWall::mix_with(const PairGranularWet &pair)
{
  params.assign(atom->ntypes + 1, PairParams{});
  for (int t = 1; t <= atom->ntypes; t++)
    params[t] = mix(pair.type_coefficients(t).material, wall.material, wall.hysteresis != 0);
}

bool FixGranularWetWall::has_velocity_forces() const
{
  for (const PairParams &p : params)
    if (p.damping > 0.0 || p.viscous() || p.tangential_damping > 0.0) return true;
  return false;
}

bool FixGranularWetWall::has_tangential_damping() const
{
  for (const PairParams &p : params)
    if (p.tangential_damping > 0.0) return true;
  return false;
}

/* ----------------------------------------------------------------------
   the walls' forces on the local grains of the group, called at the end of the pair compute
------------------------------------------------------------------------- */

void FixGranularWetWall::apply(PairGranularWet &pair)
{
  // Every law of the kernel, switched by the parameters: a wall's few contacts do not need the
  // scene's compile-time feature set (friction 0, damping 0 or a dry wall give zero terms).
  with_bridge_law(pair.bridge_law(), [&](auto law) {
    using Law = decltype(law);
    if (pair.is_second_order()) apply_features<Features<true, true, true, Law, true, true, true>>(pair);
    else apply_features<Features<true, true, true, Law, false, true, true>>(pair);
  });
}

static Vec3 row(const double *a) { return Vec3{a[0], a[1], a[2]}; }

// The walls grain i is within `reach` of (from its surface), into `found`.
void FixGranularWetWall::find_contacts(int i, double reach)
{
  found.clear();
  const Vec3 centre = row(atom->x[i]);
  const double r = atom->radius[i];
  if (!region) {
    for (size_t k = 0; k < planes.size(); k++) {
      const WallGap g = wall_gap(planes[k], centre, r);
      if (g.gap <= reach) found.push_back({static_cast<int>(k), g, plane_wall_radius, planes[k].velocity, plane_is_upper[k]});
    }
    return;
  }
  const int n = region->surface(centre.x, centre.y, centre.z, r + reach);
  for (int m = 0; m < n; m++) {
    const Region::Contact &c = region->contact[m];
    if (!(c.r > 0.0)) continue;    // a centre on the surface has no normal
    double v[3] = {0.0, 0.0, 0.0};
    if (region->dynamic_check()) region->velocity_contact(v, atom->x[i], m);
    found.push_back({c.iwall, surface_gap(Vec3{-c.delx, -c.dely, -c.delz}, r), wall_radius(c.radius), row(v), 0});
  }
}

template <class F> void FixGranularWetWall::apply_features(PairGranularWet &pair)
{
  const bool advance = !update->setupflag;
  const double dt = advance ? update->dt : 0.0;
  const double ledger_dt = advance && update->whichflag == 1 ? update->dt : 0.0;
  const double time = pair.current_time();
  const double overlap_factor = 2.0 * pair.overlap_limit();
  EnergyLedger *ledger = pair.ledger_in_use();
  const FixGranularWetVelocity *half_kicks = pair.half_kicks();
  double *const *kick = half_kicks && F::full_step_velocity ? half_kicks->half_kick() : nullptr;
  double *const *spin_kick = half_kicks && F::full_step_spin ? half_kicks->spin_half_kick() : nullptr;
  // a bridge reaches D0 from the grain's surface; beyond it, one more radius of travel in a step
  // before a pair is missed (the overlap limit stops a run long before that)
  double reach = 0.0;
  for (const PairParams &p : params) reach = std::max(reach, p.rupture_distance);
  if (region && region->dynamic_check()) {
    region->prematch();
    region->set_velocity();
  }

  double **v = atom->v, **omega = atom->omega, **f = atom->f, **torque = atom->torque;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *type = atom->type, *mask = atom->mask;
  std::memset(force_on_wall, 0, sizeof(force_on_wall));
  contacts[0] = contacts[1] = bridges[0] = bridges[1] = 0.0;
  reduced_step = -1;

  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double r = radius[i], m = rmass[i];
    const Vec3 velocity = row(v[i]), spin = row(omega[i]);
    const Vec3 correction = kick ? row(kick[i]) : Vec3{};
    const Vec3 spin_correction = spin_kick ? row(spin_kick[i]) : Vec3{};
    const PairParams &p = params[type[i]];
    find_contacts(i, reach + r);
    double *slots = record[i];

    // A pair whose record ends at this (advancing) step: the ledger's share of what it held
    // (law/energy.h), and its slot freed. rupture_gap: the gap where its bridge broke (to a wall
    // of radius wall_radius), or < 0 for a wall out of reach (after a jump of a radius in a
    // step: the bridge broke somewhere beyond D0, where its energy is 0).
    auto lose = [&](double *slot, const PairState &s, double approach, double rupture_gap, double wall_radius) {
      if (ledger && ledger_dt > 0.0 && !s.empty()) {
        ledger->stiffness += stored_spring_energy(p, s);
        if (s.contact != 0.0) ledger->viscous += contact_end_viscous<F>(p, m, s.normal_stiffness, approach, ledger_dt);
        if (s.bridge != 0.0 && rupture_gap >= 0.0)
          ledger->bridge += rupture_loss<F>(p, rupture_gap, -approach * ledger_dt, r, wall_radius);
      }
      slot[0] = -1.0;
      const PairState empty;
      std::memcpy(slot + 1, &empty, sizeof(PairState));
    };
    if (advance) {
      for (int k = 0; k < nslot; k++) {
        double *slot = slots + k * slot_doubles;
        if (slot[0] < 0.0) continue;
        bool near = false;
        for (const WallContact &c : found) near |= c.wall == static_cast<int>(slot[0]);
        if (near) continue;
        PairState s;
        std::memcpy(static_cast<void *>(&s), slot + 1, sizeof(PairState));
        lose(slot, s, 0.0, -1.0, plane_wall_radius);
      }
    }

    for (const WallContact &c : found) {
      // the grain's slot for this wall: its own, else a free one
      double *slot = nullptr;
      for (int k = 0; k < nslot && !slot; k++)
        if (static_cast<int>(slots[k * slot_doubles]) == c.wall) slot = slots + k * slot_doubles;
      for (int k = 0; k < nslot && !slot; k++)
        if (slots[k * slot_doubles] < 0.0) slot = slots + k * slot_doubles;
      if (!slot)
        rank_error(lmp, FLERR, "{} {}: atom {} meets more surfaces of region {} than the {} it can touch at once "
                   "(internal error)", WHERE, id, atom->tag[i], region_id, nslot);
      PairState s;
      std::memcpy(static_cast<void *>(&s), slot + 1, sizeof(PairState));
      const PairState before = s;
      const WallGap &g = c.gap;
      const double approach = dot(velocity - c.velocity, g.n);
      const Category category = classify<F>(p, g.gap, s);
      if (category == Category::None) {
        if (advance) lose(slot, s, approach, g.gap, c.wall_radius);
        continue;
      }
      if (g.gap < 0.0 && -g.gap > overlap_factor * r)
        rank_error(lmp, FLERR,
                   "{} {}: atom {} overlaps the {} by {:.6g} (more than max_overlap {} of its diameter {:.6g}) "
                   "at step {}: a too large time step or load, or a grain created in the wall",
                   WHERE, id, atom->tag[i],
                   region ? "wall of region " + region_id
                          : fmt::format("{} wall at {}", c.upper ? "upper" : "lower", planes[c.wall].position),
                   -g.gap, pair.overlap_limit(), 2.0 * r, update->ntimestep);
      PairForce pf;
      if (category == Category::Contact) {
        TangentialLosses losses;
        const ContactInput in = wall_contact_input(c.wall_radius, c.velocity, g, r, m, velocity, spin, dt, time,
                                                   correction, update->dt, spin_correction);
        pf = contact<F>(p, in, s, ledger ? &losses : nullptr);
        if (ledger)
          account_contact<F>(*ledger, p, pf, s, losses, g.gap, r, c.wall_radius, approach,
                             before.bridge == 0.0 && s.bridge != 0.0, ledger_dt, 1.0,
                             approach + dot(correction, g.n));
        contacts[c.upper] += 1.0;
      } else {
        if (ledger && ledger_dt > 0.0 && s.contact != 0.0)
          ledger->viscous += contact_end_viscous<F>(p, m, s.normal_stiffness, approach, ledger_dt);
        const double spring_left = ledger && s.contact != 0.0 ? stored_spring_energy(p, s) : 0.0;
        BridgeInput in{g.gap, r, c.wall_radius, time};
        in.approach_speed = approach + dot(correction, g.n);
        pf = bridge<F>(p, in, s);
        if (ledger) {
          const bool formed = before.bridge == 0.0 && s.bridge != 0.0;
          account_bridge<F>(*ledger, p, pf, g.gap, r, c.wall_radius, formed ? approach : 0.0, spring_left,
                            formed, ledger_dt, 1.0, in.approach_speed);
        }
        bridges[c.upper] += 1.0;
      }
      const Vec3 fi = pf.normal() * g.n + pf.tangential;
      const Vec3 ti = pf.lever_i * cross(g.n, pf.tangential);
      f[i][0] += fi.x;
      f[i][1] += fi.y;
      f[i][2] += fi.z;
      torque[i][0] += ti.x;
      torque[i][1] += ti.y;
      torque[i][2] += ti.z;
      double *on_wall = force_on_wall[c.upper];
      on_wall[0] -= fi.x;
      on_wall[1] -= fi.y;
      on_wall[2] -= fi.z;
      if (advance) {
        if (ledger_dt > 0.0) work += dot(fi, c.velocity) * ledger_dt;
        slot[0] = c.wall;
        std::memcpy(slot + 1, &s, sizeof(PairState));
      }
    }
  }
}

/* ----------------------------------------------------------------------
   1-3 force of the grains on the lower wall, 4-6 on the upper wall (0 for a NULL wall), 7-8
   grains touching the lower and the upper wall, 9-10 grains bridged to them without touching,
   11 work the walls did on the grains since the fix was defined (shear walls)
------------------------------------------------------------------------- */

double FixGranularWetWall::compute_vector(int n)
{
  if (reduced_step != update->ntimestep) {
    const double mine[nvector] = {force_on_wall[0][0], force_on_wall[0][1], force_on_wall[0][2],
                                  force_on_wall[1][0], force_on_wall[1][1], force_on_wall[1][2],
                                  contacts[0],         contacts[1],         bridges[0],
                                  bridges[1],          work};
    MPI_Allreduce(mine, reduced, nvector, MPI_DOUBLE, MPI_SUM, world);
    reduced_step = update->ntimestep;
  }
  return reduced[n];
}

/* ----------------------------------------------------------------------
   per-atom state: one PairState per wall
------------------------------------------------------------------------- */

double FixGranularWetWall::memory_usage()
{
  return static_cast<double>(atom->nmax) * record_doubles * sizeof(double);
}

void FixGranularWetWall::grow_arrays(int nmax)
{
  memory->grow(record, nmax, record_doubles, "granular/wet/wall:record");
}

void FixGranularWetWall::copy_arrays(int i, int j, int /*delflag*/)
{
  std::memcpy(record[j], record[i], sizeof(double) * record_doubles);
}

void FixGranularWetWall::set_arrays(int i)
{
  const PairState empty;
  for (int k = 0; k < nslot; k++) {
    record[i][k * slot_doubles] = -1.0;
    std::memcpy(record[i] + k * slot_doubles + 1, &empty, sizeof(PairState));
  }
}

int FixGranularWetWall::pack_exchange(int i, double *buf)
{
  std::memcpy(buf, record[i], sizeof(double) * record_doubles);
  return record_doubles;
}

int FixGranularWetWall::unpack_exchange(int nlocal, double *buf)
{
  std::memcpy(record[nlocal], buf, sizeof(double) * record_doubles);
  return record_doubles;
}

int FixGranularWetWall::pack_restart(int i, double *buf)
{
  buf[0] = 2 + record_doubles;    // the count of values LAMMPS skips over for this fix
  buf[1] = restart_format;
  std::memcpy(buf + 2, record[i], sizeof(double) * record_doubles);
  return 2 + record_doubles;
}

void FixGranularWetWall::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
  const double *rec = &extra[nlocal][m];
  if (static_cast<int>(rec[0]) != 2 + record_doubles || rec[1] != restart_format)
    rank_error(lmp, FLERR,
               "{} {}: the restart file holds wall states of another format or another number of walls "
               "({} values for atom {}, this fix has {} slots of {}): define the fix as it was when the file "
               "was written", WHERE, id, static_cast<int>(rec[0]) - 2, atom->tag[nlocal], nslot, slot_doubles);
  std::memcpy(record[nlocal], rec + 2, sizeof(double) * record_doubles);
}

int FixGranularWetWall::size_restart(int /*nlocal*/) { return 2 + record_doubles; }

int FixGranularWetWall::maxsize_restart() { return 2 + record_doubles; }
