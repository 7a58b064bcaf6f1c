/* ----------------------------------------------------------------------
   GRANULAR-WET package: pair style granular/wet (see pair_granular_wet.h and
   doc/pair_granular_wet.md). Conventions as in law/kernel.h: n points from i to j, forces are
   forces on i, gap < 0 is an overlap.
------------------------------------------------------------------------- */

#include "law/vectorise.h"    // first: it applies to what follows

#include "pair_granular_wet.h"

#include "rank_error.h"
#include "age_bins.h"
#include "atom.h"
#include "citeme.h"
#include "comm.h"
#include "compute.h"
#include "domain.h"
#include "error.h"
#include "fix_granular_wet_state.h"
#include "fix_granular_wet_velocity.h"
#include "fix_granular_wet_wall.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>

using namespace LAMMPS_NS;
using namespace granular_wet;

#include "pair_granular_wet_bookkeeping.h"

static constexpr char STATE_FIX_ID[] = "GRANULAR_WET_STATE";
static constexpr char PLACEHOLDER_FIX_ID[] = "GRANULAR_WET_STATE_PLACEHOLDER";
static constexpr int DEFAULT_MAX_PARTNERS = 0;    // no limit
// An overlap beyond this fraction of the smaller diameter stops the run: Hertz contact is long
// invalid there, and it is what a too large time step (or overlapping input) produces first.
static constexpr double DEFAULT_MAX_OVERLAP = 0.1;
// Leads the pair style's restart settings (then a version): older files have none.
static constexpr int RESTART_MAGIC = 0x67775754;    // "gwWT"
// 3: followed by time_order (version 2 files have none: they get the default); 4: then the
// capillary law, which versions 2 and 3 kept in each type pair's record; 5: the type pairs'
// records hold the bridge viscosity and h_min (CoefficientTable); 6: and the tangential damping;
// 7: and the rolling friction, rolling damping and twisting flag
static constexpr int RESTART_VERSION = 7;
static constexpr int RESTART_VERSION_WITHOUT_ROLLING = 6;
static constexpr int RESTART_VERSION_WITHOUT_TANGENTIAL_DAMPING = 5;
static constexpr int RESTART_VERSION_WITHOUT_VISCOSITY = 4;
static constexpr int RESTART_VERSION_LAW_PER_PAIR = 3;
static constexpr int RESTART_VERSION_WITHOUT_TIME_ORDER = 2;
// Default fraction of critical damping; see doc/pair_granular_wet.md for the restitution.
static constexpr double DEFAULT_DAMPING = 0.8;

/* ---------------------------------------------------------------------- */

// what log.cite lists for a run with this pair style: the model and the package
static const char cite_granular_wet[] =
    "pair granular/wet (GRANULAR-WET package): the wet granular model of Than et al. 2017\n\n"
    "@Article{Than2017,\n"
    " author = {V.-D. Than and S. Khamseh and A. M. Tang and J.-M. Pereira and F. Chevoir and J.-N. Roux},\n"
    " title = {Basic Mechanical Properties of Wet Granular Materials: A {DEM} Study},\n"
    " journal = {Journal of Engineering Mechanics},\n"
    " year = 2017,\n"
    " volume = 143,\n"
    " number = 1\n"
    "}\n\n"
    "@Misc{GranularWet,\n"
    " title = {{GRANULAR-WET}: Hertz-Mindlin contacts with hysteretic capillary bridges, a {LAMMPS} package},\n"
    " note = {pair style granular/wet and its fixes and computes},\n"
    " year = 2026\n"
    "}\n\n";

PairGranularWet::PairGranularWet(LAMMPS *lmp) :
    Pair(lmp), params(nullptr), max_partners(DEFAULT_MAX_PARTNERS), max_overlap(DEFAULT_MAX_OVERLAP),
    second_order(true), block(new ContactBlock{}), pending(new Pending[block_capacity]),
    bridges(new PendingBridge[block_capacity]),
    block_limit(block_capacity), shared_params(nullptr), any_wet(false), any_friction(false), any_damping(false), any_viscous(false), any_tangential_damping(false), any_rolling(false), dashpot_warned(false),
    law_in_use(granular_wet::default_bridge_law), store(nullptr), velocity(nullptr), tally_on(false), ledger_on(false)
{
  single_block = std::make_unique<ContactBlock>();
  if (lmp->citeme) lmp->citeme->add(cite_granular_wet);
  single_enable = 1;
  restartinfo = 1;
  finitecutflag = 1;
  single_extra = 12;
  svector = new double[single_extra];
  std::memset(&tallies, 0, sizeof(tallies));
  tallies.step = -1;
  for (auto &plane : kernel)
    for (auto &row : plane)
      for (auto &k : row) k = nullptr;

  // Placeholder for the state store, so that it comes before every fix the input defines after
  // pair_style: its pre_exchange() must gather the per-pair state while the neighbour list and
  // the ghosts are still those of the last build, i.e. before fix deform flips the box and
  // migrates atoms in its own pre_exchange(). init_style() swaps in the real store in place.
  if (!modify->get_fix_by_id(STATE_FIX_ID) && !modify->get_fix_by_id(PLACEHOLDER_FIX_ID))
    modify->add_fix(fmt::format("{} all DUMMY", PLACEHOLDER_FIX_ID));
}

PairGranularWet::~PairGranularWet()
{
  delete[] svector;
  if (copymode) return;
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->sfree(params);
  }
  if (modify->get_fix_by_id(STATE_FIX_ID)) modify->delete_fix(STATE_FIX_ID);
  if (modify->get_fix_by_id(PLACEHOLDER_FIX_ID)) modify->delete_fix(PLACEHOLDER_FIX_ID);
  if (modify->get_fix_by_id(FixGranularWetVelocity::internal_id))
    modify->delete_fix(FixGranularWetVelocity::internal_id);
}

void PairGranularWet::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;
  memory->create(setflag, n, n, "pair:setflag");
  memory->create(cutsq, n, n, "pair:cutsq");
  coeffs.allocate(atom->ntypes);
  params = static_cast<PairParams **>(memory->smalloc(sizeof(PairParams *) * n, "pair:params"));
  params[0] = static_cast<PairParams *>(memory->smalloc(sizeof(PairParams) * n * n, "pair:params"));
  for (int i = 1; i < n; i++) params[i] = params[0] + i * n;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      setflag[i][j] = 0;
      params[i][j] = PairParams{};
    }
  maxrad.assign(n, 0.0);
}

/* ----------------------------------------------------------------------
   pair_style granular/wet [law paper|radius|willett] [max_partners N] [max_overlap X]
                           [time_order 1|2] [kernel block|pair]
   pair_modify law ... | max_overlap ... | time_order ... | kernel ...   (the others kept)
------------------------------------------------------------------------- */

void PairGranularWet::settings(int narg, char **arg)
{
  max_partners = DEFAULT_MAX_PARTNERS;
  max_overlap = DEFAULT_MAX_OVERLAP;
  second_order = true;
  block_limit = block_capacity;
  const BridgeLaw law_before = law_in_use;
  law_in_use = granular_wet::default_bridge_law;
  parse_settings(narg, arg, "Pair style granular/wet", true);
  // pair_style given again (its coefficients and pair states kept): say so if the law changed
  if (allocated) log_law_change(law_before);
}

// the keywords of pair_style, and of pair_modify for this style
static const std::string setting_keywords[] = {"law", "max_partners", "max_overlap", "time_order", "kernel"};

static bool is_setting_keyword(const std::string &key)
{
  return std::find(std::begin(setting_keywords), std::end(setting_keywords), key) != std::end(setting_keywords);
}

void PairGranularWet::log_law_change(BridgeLaw before) const
{
  if (law_in_use != before && comm->me == 0)
    utils::logmesg(lmp, "Pair granular/wet: capillary law {} (was {})\n",
                   granular_wet::bridge_law_name(law_in_use), granular_wet::bridge_law_name(before));
}

// pair_modify with a keyword of this style changes that setting and keeps the others (a deck
// that continues a restart file sets its law so, keeping the file's time_order); LAMMPS's own
// pair_modify keywords go to Pair in a command of their own.
void PairGranularWet::modify_params(int narg, char **arg)
{
  if (narg == 0 || !is_setting_keyword(arg[0])) {
    Pair::modify_params(narg, arg);
    return;
  }
  const BridgeLaw law_before = law_in_use;
  parse_settings(narg, arg, "Pair modify granular/wet", false);
  log_law_change(law_before);
}

void PairGranularWet::parse_settings(int narg, char **arg, const char *command, bool in_pair_style)
{
  for (int iarg = 0; iarg < narg; iarg += 2) {
    const std::string key = arg[iarg];
    if (!is_setting_keyword(key))
      error->all(FLERR, "{}: unknown keyword '{}' (known: law, max_partners, max_overlap, "
                 "time_order, kernel{})", command, key,
                 in_pair_style ? "" : "; LAMMPS's pair_modify keywords in a command of their own");
    if (iarg + 1 >= narg) error->all(FLERR, "{}: missing value after keyword {}", command, key);
    const std::string value = arg[iarg + 1];
    if (key == "law") {
      if (!bridge_law_from_name(value, law_in_use))
        error->all(FLERR, "{}: unknown law '{}' ({})", command, value, bridge_law_choices());
    } else if (key == "max_partners") {
      max_partners = value == "none" ? 0 : utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (max_partners < 1 && value != "none")
        error->all(FLERR, "{}: max_partners must be >= 1 or none, got {}", command, value);
    } else if (key == "max_overlap") {
      max_overlap = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    } else if (key == "kernel") {
      if (value != "block" && value != "pair")
        error->all(FLERR, "{}: kernel must be block or pair, got '{}'", command, value);
      block_limit = value == "block" ? block_capacity : 1;
    } else {
      if (value != "1" && value != "2")
        error->all(FLERR, "{}: time_order must be 1 or 2, got '{}'", command, value);
      second_order = value == "2";
    }
    check_settings(command);
  }
}

// The checks of every pair_style value, for the command and for a restart file alike.
void PairGranularWet::check_settings(const char *where) const
{
  if (max_partners < 0)
    error->all(FLERR, "{}: max_partners must be >= 1 or none (0), got {}", where, max_partners);
  if (!(max_overlap > 0.0 && max_overlap <= 1.0))
    error->all(FLERR, "{}: max_overlap must be in (0, 1] (a fraction of the smaller diameter), got {}",
               where, max_overlap);
}

// The checks of every pair_coeff value, for the command and for a restart file alike (the
// contact angle is stored in radians and named in degrees).
void PairGranularWet::check_coeffs(const char *where, const TypePairCoefficients &c) const
{
  const Material &m = c.material;
  if (!(m.young > 0.0) || !std::isfinite(m.young))
    error->all(FLERR, "{}: young must be finite and > 0, got {}", where, m.young);
  if (!(m.poisson > -1.0 && m.poisson < 0.5))
    error->all(FLERR, "{}: poisson must be in (-1, 0.5), got {}", where, m.poisson);
  if (!(m.friction >= 0.0) || !std::isfinite(m.friction))
    error->all(FLERR, "{}: friction must be finite and >= 0, got {}", where, m.friction);
  if (!(m.damping >= 0.0) || !std::isfinite(m.damping))
    error->all(FLERR, "{}: damping must be finite and >= 0, got {}", where, m.damping);
  if (!(m.surface_tension >= 0.0) || !std::isfinite(m.surface_tension))
    error->all(FLERR, "{}: capillary surface tension must be finite and >= 0, got {}", where, m.surface_tension);
  if (!(m.volume >= 0.0) || !std::isfinite(m.volume))
    error->all(FLERR, "{}: capillary volume must be finite and >= 0, got {}", where, m.volume);
  if (!(m.contact_angle >= 0.0 && m.contact_angle < 0.5 * pi))
    error->all(FLERR, "{}: angle must be in [0, 90) degrees, got {:.10g}", where,
               m.contact_angle * 180.0 / pi);
  if (m.contact_angle > 0.0 && m.volume == 0.0)
    error->all(FLERR, "{}: keyword 'angle' needs 'capillary GAMMA VOLUME'", where);
  if (!(m.tangential_damping >= 0.0) || !std::isfinite(m.tangential_damping))
    error->all(FLERR, "{}: tangential_damping must be finite and >= 0, got {}", where, m.tangential_damping);
  if (m.tangential_damping > 0.0 && m.friction == 0.0)
    error->all(FLERR, "{}: keyword 'tangential_damping' needs friction > 0 (the dashpot acts inside "
               "the Coulomb bound, which is 0 without friction)", where);
  if (!(m.viscosity >= 0.0) || !std::isfinite(m.viscosity))
    error->all(FLERR, "{}: viscosity must be finite and >= 0, got {}", where, m.viscosity);
  if (!(m.min_gap >= 0.0) || !std::isfinite(m.min_gap) || (m.viscosity > 0.0 && m.min_gap == 0.0))
    error->all(FLERR, "{}: viscosity: the smallest gap h_min must be finite and > 0, got {}", where, m.min_gap);
  if (m.viscosity > 0.0 && m.volume == 0.0)
    error->all(FLERR, "{}: keyword 'viscosity' needs 'capillary GAMMA VOLUME' (the force of a bridge's liquid)", where);
  if (!(m.rolling_friction >= 0.0) || !std::isfinite(m.rolling_friction))
    error->all(FLERR, "{}: rolling: the rolling friction MU_R must be finite and >= 0, got {}", where, m.rolling_friction);
  if (!(m.rolling_damping >= 0.0) || !std::isfinite(m.rolling_damping))
    error->all(FLERR, "{}: rolling: the damping ZETA_R must be finite and >= 0, got {}", where, m.rolling_damping);
  if (m.rolling_damping > 0.0 && m.rolling_friction == 0.0)
    error->all(FLERR, "{}: rolling: damping ZETA_R {} with rolling friction 0 (no rolling moment, "
               "whose dashpot it is)", where, m.rolling_damping);
  if (m.twisting != 0.0 && m.twisting != 1.0)
    error->all(FLERR, "{}: corrupt twisting flag {}", where, m.twisting);
  if ((m.rolling_friction > 0.0 || m.twisting != 0.0) && m.friction == 0.0)
    error->all(FLERR, "{}: keywords 'rolling' and 'twisting' need friction > 0 (their springs are "
               "the tangential spring's, K_T)", where);
  if (c.hysteresis != 0 && c.hysteresis != 1)
    error->all(FLERR, "{}: hysteresis must be yes or no, got {}", where, c.hysteresis);
}

// The law numbered `number` in a restart file, or an error naming the number.
BridgeLaw PairGranularWet::law_of_restart(int number) const
{
  BridgeLaw law;
  if (!bridge_law_from_number(number, law))
    error->all(FLERR, "Pair granular/wet restart file: capillary law number {} is not one of this "
               "build's ({})", number, bridge_law_choices());
  return law;
}

// The viscous force of a bridge is explicit: its rate 6 pi eta R*^2 / (h_min m*) (a grain and
// its like, at h_min) times dt must stay well below 2, where it turns unstable. Warned at init
// from the grains present, for the largest rate.
void PairGranularWet::check_viscous_step() const
{
  struct {
    double rate_dt;
    int type;
  } worst{0.0, 0}, all{0.0, 0};
  for (int i = 0; i < atom->nlocal; i++) {
    const PairParams &p = params[atom->type[i]][atom->type[i]];
    if (!p.viscous()) continue;
    const double Rstar = 0.5 * atom->radius[i], mstar = 0.5 * atom->rmass[i];
    const double rate = lubrication_coefficient(p.viscosity, Rstar, p.volume, p.min_gap, p.min_gap) / mstar;
    if (rate * update->dt > worst.rate_dt) worst = {rate * update->dt, atom->type[i]};
  }
  MPI_Allreduce(&worst, &all, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
  if (all.rate_dt > 0.2 && comm->me == 0)
    error->warning(FLERR,
                   "Pair granular/wet: viscous bridges of type {} damp at 6 pi eta R*^2 / (h_min m*) "
                   "= {:.3g} / dt: the explicit viscous force is near its stability limit (2 / dt); "
                   "raise h_min or lower the time step",
                   all.type, all.rate_dt);
}

// The tangential dashpot acts on the contact points, which the spins move too: for solid spheres
// (I = 2/5 m r^2, levers ~ r) the contact point's mass is m* / 3.5, so the dashpot damps it at
// gamma 3.5 / m* = 7 zeta_t sqrt(K_T / m*). Its explicit update, with the extrapolated full-step
// velocity, goes unstable near rate dt = 1; checked over the contacts at each neighbour build
// (K_N from their records), warned once per run. (collective)
void PairGranularWet::check_tangential_dashpot_step()
{
  struct {
    double rate_dt;
    int tag;
  } worst{0.0, 0}, all{0.0, 0};
  const double *rmass = atom->rmass;
  const int *type = atom->type;
  store->for_each_slot([&](int i, int j, const PairState &s) {
    if (s.contact == 0.0) return;
    const PairParams &p = params[type[i]][type[j]];
    const double mstar = rmass[i] * rmass[j] / (rmass[i] + rmass[j]);
    const double rate_dt = 7.0 * p.tangential_damping * std::sqrt(p.stiffness_ratio * s.normal_stiffness / mstar) * update->dt;
    if (rate_dt > worst.rate_dt) worst = {rate_dt, static_cast<int>(atom->tag[i])};
  });
  MPI_Allreduce(&worst, &all, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
  if (all.rate_dt > 1.0) {
    dashpot_warned = true;
    if (comm->me == 0)
      error->warning(FLERR,
                     "Pair granular/wet: the tangential dashpot of a contact of atom {} damps its contact "
                     "points at 7 zeta_t sqrt(K_T/m*) = {:.3g} / dt: its explicit update is past its "
                     "stability limit (about 1 / dt); lower tangential_damping or the time step",
                     all.tag, all.rate_dt);
  }
}

// The cutoffs come from the largest radius of each type at the start of the run: a grain that
// grew since (fix adapt on the diameter, set between runs is fine) could miss contacts. Checked
// at every neighbour-list build, O(N).
void PairGranularWet::check_radii() const
{
  const double *radius = atom->radius;
  const int *type = atom->type;
  for (int i = 0; i < atom->nlocal; i++)
    if (radius[i] > maxrad[type[i]] * (1.0 + 1e-12))
      granular_wet::rank_error(lmp, FLERR,
                 "Pair granular/wet: grain {} has radius {} at step {}, larger than the largest "
                 "radius {} of its type at the start of the run: grains must not grow during a "
                 "run (fix adapt on the diameter is not supported), nor may grains inserted "
                 "during a run be larger than those present at its start; start a new run after "
                 "changing diameters",
                 atom->tag[i], radius[i], update->ntimestep, maxrad[type[i]]);
}

void PairGranularWet::non_finite_force(int i) const
{
  const double *x = atom->x[i], *v = atom->v[i];
  granular_wet::rank_error(lmp, FLERR,
             "Pair granular/wet: non-finite force on grain {} at step {} (position {} {} {}, "
             "velocity {} {} {}): the input holds NaN/inf values, or the time step is far too "
             "large (see max_overlap)",
             atom->tag[i], update->ntimestep, x[0], x[1], x[2], v[0], v[1], v[2]);
}

void PairGranularWet::overlap_too_large(int i, int j, double overlap, double diameter) const
{
  granular_wet::rank_error(lmp, FLERR,
             "Pair granular/wet: grains {} and {} overlap by {:.4g} = {:.3g} of the smaller "
             "diameter at step {} (limit max_overlap {}): the time step is too large for the "
             "contact stiffness (reduce timestep / dtfrac), the grains were created overlapping, "
             "or the loading is far beyond Hertz contact; raise max_overlap only if intended",
             atom->tag[i], atom->tag[j], overlap, overlap / diameter, update->ntimestep,
             max_overlap);
}

/* ----------------------------------------------------------------------
   pair_coeff I J young E poisson NU friction MU [damping ZETA]
              [capillary GAMMA VOLUME] [angle THETA] [viscosity ETA HMIN] [hysteresis yes|no]
------------------------------------------------------------------------- */

void PairGranularWet::coeff(int narg, char **arg)
{
  if (narg < 2) error->all(FLERR, "Pair coeff granular/wet: expected 'I J young E poisson NU friction MU ...'");
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  TypePairCoefficients c;
  parse_coefficients(narg, arg, 2, c, "Pair coeff granular/wet", false);

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    for (int j = std::max(jlo, i); j <= jhi; j++) {
      coeffs.set(i, j, c, true);
      setflag[i][j] = 1;
      count++;
    }
  }
  if (count == 0) error->all(FLERR, "Pair coeff granular/wet: no type pair matches '{} {}'", arg[0], arg[1]);
}

// pair_coeff's keywords from arg[first] on into c, checked (where names the command in errors).
// With stop_at_unknown the first other word ends them (a fix's own keywords follow); else it is
// an error. Returns the index of that word (narg at the end).
int PairGranularWet::parse_coefficients(int narg, char **arg, int first, TypePairCoefficients &c,
                                        const char *where, bool stop_at_unknown) const
{
  c = TypePairCoefficients{};
  Material &m = c.material;
  m.damping = DEFAULT_DAMPING;
  bool have_young = false, have_poisson = false, have_friction = false;

  auto value = [&](int iarg, const char *key) -> const char * {
    if (iarg >= narg)
      error->all(FLERR, "{}: missing value after keyword '{}'", where, key);
    return arg[iarg];
  };

  int iarg = first;
  while (iarg < narg) {
    const char *key = arg[iarg];
    if (strcmp(key, "young") == 0) {
      m.young = utils::numeric(FLERR, value(iarg + 1, key), false, lmp);
      have_young = true;
      iarg += 2;
    } else if (strcmp(key, "poisson") == 0) {
      m.poisson = utils::numeric(FLERR, value(iarg + 1, key), false, lmp);
      have_poisson = true;
      iarg += 2;
    } else if (strcmp(key, "friction") == 0) {
      m.friction = utils::numeric(FLERR, value(iarg + 1, key), false, lmp);
      have_friction = true;
      iarg += 2;
    } else if (strcmp(key, "damping") == 0) {
      m.damping = utils::numeric(FLERR, value(iarg + 1, key), false, lmp);
      iarg += 2;
    } else if (strcmp(key, "tangential_damping") == 0) {
      m.tangential_damping = utils::numeric(FLERR, value(iarg + 1, key), false, lmp);
      iarg += 2;
    } else if (strcmp(key, "capillary") == 0) {
      m.surface_tension = utils::numeric(FLERR, value(iarg + 1, key), false, lmp);
      m.volume = utils::numeric(FLERR, value(iarg + 2, key), false, lmp);
      if (!(m.volume > 0.0))
        error->all(FLERR, "{}: capillary volume must be finite and > 0, got {}", where, m.volume);
      iarg += 3;
    } else if (strcmp(key, "viscosity") == 0) {
      m.viscosity = utils::numeric(FLERR, value(iarg + 1, key), false, lmp);
      m.min_gap = utils::numeric(FLERR, value(iarg + 2, key), false, lmp);
      iarg += 3;
    } else if (strcmp(key, "angle") == 0) {
      m.contact_angle = utils::numeric(FLERR, value(iarg + 1, key), false, lmp) * pi / 180.0;
      iarg += 2;
    } else if (strcmp(key, "hysteresis") == 0) {
      c.hysteresis = utils::logical(FLERR, value(iarg + 1, key), false, lmp);
      iarg += 2;
    } else if (strcmp(key, "rolling") == 0) {
      m.rolling_friction = utils::numeric(FLERR, value(iarg + 1, key), false, lmp);
      m.rolling_damping = utils::numeric(FLERR, value(iarg + 2, key), false, lmp);
      iarg += 3;
    } else if (strcmp(key, "twisting") == 0) {
      const char *model = value(iarg + 1, key);
      if (strcmp(model, "marshall") == 0) m.twisting = 1.0;
      else if (strcmp(model, "none") == 0) m.twisting = 0.0;
      else error->all(FLERR, "{}: twisting must be 'marshall' or 'none', got '{}'", where, model);
      iarg += 2;
    } else if (strcmp(key, "law") == 0) {
      error->all(FLERR, "{}: 'law' is a pair_style keyword (one capillary law "
                 "for the whole scene): pair_style granular/wet law {}", where, value(iarg + 1, key));
    } else if (stop_at_unknown) {
      break;
    } else {
      error->all(FLERR,
                 "{}: unknown keyword '{}' (known: young poisson friction "
                 "damping tangential_damping capillary angle viscosity hysteresis rolling twisting; "
                 "the law is a pair_style keyword)",
                 where, key);
    }
  }
  if (!have_young) error->all(FLERR, "{}: missing required keyword 'young'", where);
  if (!have_poisson) error->all(FLERR, "{}: missing required keyword 'poisson'", where);
  if (!have_friction) error->all(FLERR, "{}: missing required keyword 'friction'", where);
  check_coeffs(where, c);
  return iarg;

}

/* ---------------------------------------------------------------------- */

void PairGranularWet::init_style()
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR,
               "Pair style granular/wet requires atom_style sphere (per-atom radius, rmass, "
               "omega and torque)");
  if (comm->ghost_velocity == 0)
    error->all(FLERR, "Pair style granular/wet requires ghost velocities: add 'comm_modify vel yes'");
  find_clients();
  // Under pair hybrid the style would see a skip list and its per-pair store would not follow
  // the pairs of the other sub-styles: refuse rather than keep a wrong state.
  if (force->pair != this)
    error->all(FLERR, "Pair style granular/wet cannot be a sub-style of pair_style {} (its "
               "per-pair state needs the whole neighbour list): give every type pair granular/wet "
               "coefficients instead (a dry pair has no 'capillary')", force->pair_style);

  // largest radius per type, for the cutoffs
  const int ntypes = atom->ntypes;
  std::vector<double> local(ntypes + 1, 0.0);
  for (int i = 0; i < atom->nlocal; i++)
    local[atom->type[i]] = std::max(local[atom->type[i]], atom->radius[i]);
  MPI_Allreduce(local.data(), maxrad.data(), ntypes + 1, MPI_DOUBLE, MPI_MAX, world);

  select_features(true);
  if (any_viscous) check_viscous_step();
  dashpot_warned = false;

  neighbor->add_request(this);

  // fix adapt may later give friction to a frictionless scene (reinit): keep a store then too
  const bool adapted = !modify->get_fix_by_style("^adapt").empty();
  // (walls: the store also carries the end-of-step forces of restart N files, with which a run
  // continued from one computes the wall forces as the unbroken run did)
  const bool stateful = any_wet || any_friction || adapted || !walls.empty();
  store = dynamic_cast<FixGranularWetState *>(modify->get_fix_by_id(STATE_FIX_ID));
  if (stateful && store == nullptr) {
    const std::string cmd = fmt::format("{} all GRANULAR/WET/STATE{}", STATE_FIX_ID, any_rolling ? " rolling" : "");
    store = dynamic_cast<FixGranularWetState *>(modify->get_fix_by_id(PLACEHOLDER_FIX_ID)
                                                    ? modify->replace_fix(PLACEHOLDER_FIX_ID, cmd)
                                                    : modify->add_fix(cmd));
  }
  if (store) {
    store->set_partner_limit(max_partners);
    // (a store of an earlier run with or without rolling resistance: its records change size)
    store->set_record_size(any_rolling ? rolling_pair_state_size : pair_state_size);
  }
  // The half-kicks of the second-order damping, kept only while a kernel can use them (one left
  // from an earlier damped run would take them and send them to the ghosts every step for
  // nothing; a run that needs them again starts from a setup, where they are zero anyway)
  velocity = dynamic_cast<FixGranularWetVelocity *>(modify->get_fix_by_id(FixGranularWetVelocity::internal_id));
  bool walls_viscous = false, walls_tangential = false;
  for (FixGranularWetWall *w : walls) {
    w->mix_with(*this);
    walls_viscous |= w->has_velocity_forces();
    walls_tangential |= w->has_tangential_damping();
  }
  const bool half_kicks =
      second_order && (any_damping || any_viscous || any_tangential_damping || adapted || walls_viscous);
  if (half_kicks && velocity == nullptr)
    velocity = dynamic_cast<FixGranularWetVelocity *>(
        modify->add_fix(fmt::format("{} all GRANULAR/WET/VELOCITY", FixGranularWetVelocity::internal_id)));
  if (!half_kicks && velocity) {
    modify->delete_fix(FixGranularWetVelocity::internal_id);
    velocity = nullptr;
  }
  // the spins' half-kicks: for the tangential dashpot only (fix adapt cannot change it)
  if (velocity) velocity->with_spins(any_tangential_damping || walls_tangential);
  // A store left from an earlier, stateful run stays attached. A stateless kernel (dry and
  // frictionless) neither reads nor updates it, so its records are dropped: a bridge must not
  // come back after a dry run (a dry frictional run breaks them at the first update too).
  if (store && !(any_wet || any_friction)) store->clear_records();
}

// fix adapt changed coefficients (friction, surface_tension): mix again and choose the kernel
// again, since a value may have crossed a feature boundary (0 <-> non-zero friction, damping,
// capillarity), which compiles to another kernel.
void PairGranularWet::reinit()
{
  Pair::reinit();
  select_features(false);
  if (store && !(any_wet || any_friction)) store->clear_records();
  if ((any_wet || any_friction) && store == nullptr)
    error->all(FLERR, "Pair granular/wet: fix adapt made the scene need per-pair state, which "
                      "was not created at init (internal error)");
  if (store && store->record_size() != (any_rolling ? rolling_pair_state_size : pair_state_size))
    error->all(FLERR, "Pair granular/wet: fix adapt switched the rolling resistance {} (friction "
               "through 0 in a scene with 'rolling' or 'twisting'): a run cannot change the pair "
               "records' size; start a new run instead", any_rolling ? "on" : "off");
  if ((any_damping || any_viscous || any_tangential_damping) && second_order && velocity == nullptr)
    error->all(FLERR, "Pair granular/wet: fix adapt made the scene damped, but the half-kick fix "
                      "of the second-order viscous forces was not created at init (internal error)");
}

/* ----------------------------------------------------------------------
   the feature set of this scene, over all type pairs that can occur, and the kernel for it;
   at init also the check of the pendular range
------------------------------------------------------------------------- */

void PairGranularWet::select_features(bool at_init)
{
  const int ntypes = atom->ntypes;
  any_wet = any_friction = any_damping = any_viscous = any_tangential_damping = any_rolling = false;
  for (int i = 1; i <= ntypes; i++)
    for (int j = i; j <= ntypes; j++) {
      mix_params(i, j);
      const PairParams &p = params[i][j];
      any_friction |= p.friction > 0.0;
      any_damping |= p.damping > 0.0;
      any_tangential_damping |= p.tangential_damping > 0.0;
      any_rolling |= p.rolls();
      if (p.wet()) {
        any_wet = true;
        any_viscous |= p.viscous();
        if (at_init && comm->me == 0 && maxrad[i] > 0.0 && maxrad[j] > 0.0) {
          const double astar = 4.0 * effective_radius(maxrad[i], maxrad[j]);
          if (!pendular_volume_ok(p.volume, astar))
            error->warning(FLERR,
                           "Pair granular/wet: bridge volume V/a^3 = {:.3g} for types {} {} is "
                           "outside the pendular range [1e-4, 8e-3]",
                           p.volume / (astar * astar * astar), i, j);
        }
      }
    }

  // one set of law parameters for the whole scene: the block reads them once
  auto same_law = [](const PairParams &a, const PairParams &b) {
    return a.effective_modulus == b.effective_modulus && a.stiffness_ratio == b.stiffness_ratio &&
        a.friction == b.friction && a.damping == b.damping && a.tension_cos == b.tension_cos &&
        a.rupture_distance == b.rupture_distance && a.volume == b.volume && a.viscosity == b.viscosity &&
        a.min_gap == b.min_gap && a.tangential_damping == b.tangential_damping &&
        a.rolling_friction == b.rolling_friction && a.rolling_damping == b.rolling_damping &&
        a.twisting == b.twisting;
  };
  bool shared = true;
  for (int i = 1; i <= ntypes; i++)
    for (int j = i; j <= ntypes; j++) shared = shared && same_law(params[i][j], params[1][1]);
  shared_params = shared ? &params[1][1] : nullptr;

  if (any_wet) {
    if (any_friction) select_damping<true, true>();
    else select_damping<true, false>();
  } else if (any_friction) select_damping<false, true>();
  else select_damping<false, false>();
}

// (time_order 2 changes only the velocity-dependent forces and the tangential spring: a dry
// frictionless undamped scene has one kernel)
template <bool W, bool Fr> void PairGranularWet::select_damping()
{
  if (any_damping) {
    if (second_order) select_law<W, Fr, true, true>();
    else select_law<W, Fr, true, false>();
  } else {
    if (second_order && (Fr || any_viscous)) select_law<W, Fr, false, true>();
    else select_law<W, Fr, false, false>();
  }
}

// (the tangential dashpot and the rolling resistance: scenes with friction only)
template <bool W, bool Fr, bool D, bool SO> void PairGranularWet::select_law()
{
  if constexpr (Fr) {
    if (any_tangential_damping) return select_rolling<W, Fr, D, SO, true>();
  }
  select_rolling<W, Fr, D, SO, false>();
}

template <bool W, bool Fr, bool D, bool SO, bool TD> void PairGranularWet::select_rolling()
{
  if constexpr (Fr) {
    if (any_rolling) return select_bridge_law<W, Fr, D, SO, TD, true>();
  }
  select_bridge_law<W, Fr, D, SO, TD, false>();
}

// (viscous bridges: wet scenes only, each law its own kernel with and without them)
template <bool W, bool Fr, bool D, bool SO, bool TD, bool RO> void PairGranularWet::select_bridge_law()
{
  if constexpr (!W) {
    select_ev_tally<Features<W, Fr, D, MaugisRadius, SO, false, TD, RO>>();    // (a dry scene has no bridge)
  } else {
    with_bridge_law(law_in_use, [this](auto law) {
      if (any_viscous) select_ev_tally<Features<W, Fr, D, decltype(law), SO, true, TD, RO>>();
      else select_ev_tally<Features<W, Fr, D, decltype(law), SO, false, TD, RO>>();
    });
  }
}

template <class F> void PairGranularWet::select_ev_tally()
{
  kernel[0][0][0] = &PairGranularWet::eval<F, false, false, false>;
  kernel[0][1][0] = &PairGranularWet::eval<F, false, true, false>;
  kernel[1][0][0] = &PairGranularWet::eval<F, true, false, false>;
  kernel[1][1][0] = &PairGranularWet::eval<F, true, true, false>;
  kernel[0][0][1] = &PairGranularWet::eval<F, false, false, true>;
  kernel[0][1][1] = &PairGranularWet::eval<F, false, true, true>;
  kernel[1][0][1] = &PairGranularWet::eval<F, true, false, true>;
  kernel[1][1][1] = &PairGranularWet::eval<F, true, true, true>;
}

void PairGranularWet::init_list(int id, NeighList *ptr)
{
  Pair::init_list(id, ptr);
  if (store) store->attach_list(ptr);
}

PairGranularWet *PairGranularWet::in_use(LAMMPS *lmp, const char *who, const char *kind)
{
  auto *p = dynamic_cast<PairGranularWet *>(lmp->force->pair_match("granular/wet", 1, 0));
  if (!p)
    lmp->error->all(FLERR, "{} {} requires pair style granular/wet (the pair style now is {})", kind, who,
                    lmp->force->pair_style ? lmp->force->pair_style : "none");
  return p;
}

TypePairCoefficients PairGranularWet::type_coefficients(int type) const
{
  if (!allocated || !setflag[type][type])
    error->all(FLERR, "Pair granular/wet: grains of type {} need pair_coeff {} {} (their material)", type, type, type);
  return coeffs.get(type, type);
}

const char *PairGranularWet::bridge_law_name() const
{
  return granular_wet::bridge_law_name(law_in_use);
}

/* ----------------------------------------------------------------------
   mixing: an explicit pair_coeff I J uses its values for both grains; otherwise the I I and
   J J materials are combined (E*, G* as in contact mechanics, mu and zeta geometric means,
   Gamma cos(theta) and V arithmetic means, see law/params.h)
------------------------------------------------------------------------- */

void PairGranularWet::mix_params(int i, int j)
{
  PairParams p;
  if (coeffs.is_explicit(i, j)) {
    const TypePairCoefficients c = coeffs.get(i, j);
    p = mix(c.material, c.material, c.hysteresis != 0);
  } else {
    if (!setflag[i][i] || !setflag[j][j])
      error->all(FLERR, "Pair granular/wet: coefficients for types {} {} need pair_coeff {} {} and {} {}", i, j, i, i, j, j);
    const TypePairCoefficients ci = coeffs.get(i, i), cj = coeffs.get(j, j);
    if (ci.hysteresis != cj.hysteresis)
      error->all(FLERR, "Pair granular/wet: types {} and {} differ in 'hysteresis': give pair_coeff {} {} explicitly", i, j, i, j);
    p = mix(ci.material, cj.material, ci.hysteresis != 0);
  }
  params[i][j] = params[j][i] = p;
}

double PairGranularWet::init_one(int i, int j)
{
  mix_params(i, j);
  return maxrad[i] + maxrad[j] + params[i][j].rupture_distance;
}

// Every periodic width must exceed twice the neighbour cutoff, or a grain could meet two images
// of the same partner and the pair would need two states.
void PairGranularWet::setup()
{
  const double *h = domain->h;
  const double width[3] = {
      h[0] * h[1] * h[2] / std::sqrt(h[1] * h[1] * h[2] * h[2] + h[5] * h[5] * h[2] * h[2] +
                                     (h[5] * h[3] - h[1] * h[4]) * (h[5] * h[3] - h[1] * h[4])),
      h[1] * h[2] / std::sqrt(h[2] * h[2] + h[3] * h[3]), h[2]};
  const int periodic[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
  for (int d = 0; d < 3; d++)
    if (periodic[d] && width[d] <= 2.0 * neighbor->cutneighmax)
      error->all(FLERR,
                 "Pair granular/wet: periodic box width {:.6g} along {} is not larger than twice "
                 "the neighbour cutoff {:.6g} (largest diameter + rupture distance + skin)",
                 width[d], "xyz"[d], neighbor->cutneighmax);
}

/* ---------------------------------------------------------------------- */

void PairGranularWet::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  const int do_tally = tally_on && vflag != 0;
  if (do_tally) {
    std::memset(&tallies, 0, sizeof(tallies));
    tallies.step = update->ntimestep;
  }
  if (store && !store->slots_valid())
    error->all(FLERR,
               "Pair granular/wet: per-pair state is not aligned with the neighbour list (atoms "
               "were moved, added or reordered since the last neighbour build): use 'run N pre yes'");
  if (store && !update->setupflag) store->mark_advanced();
  if (neighbor->ago == 0) {
    check_radii();
    if (any_tangential_damping && store && !dashpot_warned) check_tangential_dashpot_step();
  }
  const int do_ledger = ledger_on ? 1 : 0;
  if (do_ledger) ledger.clear_stored();
  (this->*kernel[evflag ? 1 : 0][do_tally][do_ledger])();
  if (vflag_fdotr) virial_fdotr_compute();
  for (FixGranularWetWall *w : walls) w->apply(*this);
}

double PairGranularWet::approach_speed(int i, int j, const Vec3 &n) const
{
  double **v = atom->v;
  return (v[i][0] - v[j][0]) * n.x + (v[i][1] - v[j][1]) * n.y + (v[i][2] - v[j][2]) * n.z;
}

// The approach speed the viscous force of a bridge uses: (v_i - v_j).n, at the full step when
// the kernel is second order (the half-kicks, as in the contact law's full_step_correction).
template <class F> double PairGranularWet::lubrication_speed(int i, int j, const Vec3 &n) const
{
  double speed = approach_speed(i, j, n);
  if constexpr (F::full_step_velocity)
    if (velocity) {
      double *const *kick = velocity->half_kick();
      speed += (kick[i][0] - kick[j][0]) * n.x + (kick[i][1] - kick[j][1]) * n.y + (kick[i][2] - kick[j][2]) * n.z;
    }
  return speed;
}

// What the bridge law needs of the pair (i, j) apart by gap along n: eval's distant bridges and
// single() build it here alike.
template <class F>
inline BridgeInput PairGranularWet::bridge_input(int i, int j, double gap, const Vec3 &n, double time) const
{
  BridgeInput in{gap, atom->radius[i], atom->radius[j], time};
  if constexpr (F::viscous) in.approach_speed = lubrication_speed<F>(i, j, n);
  return in;
}

PairGranularWet::GrainArrays PairGranularWet::grain_arrays() const
{
  return {atom->v, atom->omega, atom->radius, atom->rmass, velocity ? velocity->half_kick() : nullptr,
          velocity ? velocity->spin_half_kick() : nullptr};
}

// The vectors of grains i and j of pair k into the block's six columns of them.
static inline void put_per_grain(double *xi, double *yi, double *zi, double *xj, double *yj, double *zj,
                                 int k, const double *of_i, const double *of_j)
{
  xi[k] = of_i[0];
  yi[k] = of_i[1];
  zi[k] = of_i[2];
  xj[k] = of_j[0];
  yj[k] = of_j[1];
  zj[k] = of_j[2];
}

// (always inlined: as a call from eval's loop, GCC keeps it out of line and the dry kernel
// runs 13 % slower, bench/ab.py)
template <class F>
__attribute__((always_inline)) inline void
PairGranularWet::gather_contact(ContactBlock &b, int k, const GrainArrays &g, int i, int j, double dx,
                                double dy, double dz, double distance_squared)
{
  b.dx[k] = dx;
  b.dy[k] = dy;
  b.dz[k] = dz;
  b.distance_squared[k] = distance_squared;
  b.radius_i[k] = g.radius[i];
  b.radius_j[k] = g.radius[j];
  b.vx[k] = g.v[i][0] - g.v[j][0];
  b.vy[k] = g.v[i][1] - g.v[j][1];
  b.vz[k] = g.v[i][2] - g.v[j][2];
  if constexpr (F::friction) put_per_grain(b.wix, b.wiy, b.wiz, b.wjx, b.wjy, b.wjz, k, g.omega[i], g.omega[j]);
  if constexpr (F::damped || F::tangential_damped)
    b.reduced_mass[k] = g.rmass[i] * g.rmass[j] / (g.rmass[i] + g.rmass[j]);
  if constexpr (F::full_step_velocity) {
    b.cx[k] = g.kick[i][0] - g.kick[j][0];
    b.cy[k] = g.kick[i][1] - g.kick[j][1];
    b.cz[k] = g.kick[i][2] - g.kick[j][2];
  }
  if constexpr (F::full_step_spin)
    put_per_grain(b.sxi, b.syi, b.szi, b.sxj, b.syj, b.szj, k, g.spin_kick[i], g.spin_kick[j]);
  if constexpr (F::rolling) {
    b.mass_i[k] = g.rmass[i];
    b.mass_j[k] = g.rmass[j];
  }
}

template <class F, bool EVFLAG, bool TALLY, bool LEDGER> void PairGranularWet::eval()
{
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const bool advance = !update->setupflag;
  const double dt = advance ? update->dt : 0.0;
  const double time = current_time();
  const double overlap_factor = 2.0 * max_overlap;    // times the smaller radius
  const bool track_lifetimes = advance && !lifetime_sinks.empty();
  // the energy ledger books dissipation during dynamics only (not in setup, nor in minimizer
  // iterations, whose velocities mean nothing)
  [[maybe_unused]] const double ledger_dt = advance && update->whichflag == 1 ? dt : 0.0;
  using State = typename F::State;
  State scratch;    // a copy of the record in setup, a fresh one for a stateless scene
  // (with the second-order damping, the half-kicks dt/2 f/m of the step before; zero in a setup)
  const GrainArrays grains = grain_arrays();

  // The pairs of the list in order: contacts gather into the block, whose law runs when it is
  // full; bridges and lost pairs are handled as they come (they are cheap and branchy). Then
  // the forces are applied in the list's order (apply_pending), so that the sums, and so the
  // trajectory, do not depend on where a block ends.
  ContactBlock &b = *block;
  b.size = 0;
  int npending = 0, nbridges = 0;
  PairParams **const par = params;
  const PairParams *const shared = shared_params;
  const int limit = block_limit;
  GrainSum grain;    // the running force and torque on the grain i of the pairs applied last

  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const double xi = x[i][0], yi = x[i][1], zi = x[i][2];
    const double radi = radius[i];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    State *slot = nullptr;
    if constexpr (F::stateful) slot = store->slots_of<State>(i);

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      // 1/2 for a pair that two ranks both evaluate (newton off, j a ghost): every tally of it
      [[maybe_unused]] const double weight = (newton_pair || j < nlocal) ? 1.0 : 0.5;
      const int jtype = type[j];
      const double delx = xi - x[j][0];
      const double dely = yi - x[j][1];
      const double delz = zi - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      const double radsum = radi + radius[j];
      const PairParams &p = par[itype][jtype];
      double reach = radsum;
      if constexpr (F::wet) reach += p.rupture_distance;
      if (rsq >= reach * reach) {
        if constexpr (F::stateful)
          if (advance && !slot[jj].empty())
            lose_pair<F, LEDGER>(p, slot[jj], i, j, delx, dely, delz, weight, ledger_dt, time);
        continue;
      }
      // Advancing steps update the stored record in place; setup forces work on a copy
      State *sp = &scratch;
      if constexpr (F::stateful) {
        if (advance) sp = &slot[jj];
        else scratch = slot[jj];
      } else {
        scratch = State{};
      }
      State &s = *sp;

      // the pair's entry in the list of pairs whose forces apply_pending adds up
      auto pend = [&]() -> Pending & {
        Pending &e = pending[npending++];
        e.i = i;
        e.j = j;
        e.delx = delx;
        e.dely = dely;
        e.delz = delz;
        return e;
      };

      // A contact's square root, normal and gap are computed in the block law, vectorised. Only
      // a pair apart needs them here.
      if (touching(rsq, radsum)) {
        const double radj = radius[j];
        const double smaller = radi < radj ? radi : radj;
        const double closest = radsum - overlap_factor * smaller;    // centre distance at the limit
        if (closest > 0.0 && rsq < closest * closest)
          overlap_too_large(i, j, radsum - std::sqrt(rsq), 2.0 * smaller);
        Pending &e = pend();
        const int k = b.size++;
        e.contact = k;
        e.record = F::stateful && advance ? &s : nullptr;
        gather_contact<F>(b, k, grains, i, j, -delx, -dely, -delz, rsq);
        if (!shared) b.set_params<F>(k, p);
        b.set_state<F>(k, s);
      } else {
        const double r = std::sqrt(rsq);
        const double rinv = 1.0 / r;
        const double gap = r - radsum;
        if constexpr (TALLY)
          if (gap <= p.rupture_distance) tallies.bridge_candidates += weight;
        if (classify_apart<F>(p, gap, s) == Category::None) {
          if constexpr (F::stateful)
            if (advance && !s.empty()) lose_pair<F, LEDGER>(p, s, i, j, delx, dely, delz, weight, ledger_dt, time);
          continue;
        }
        const Vec3 n{-delx * rinv, -dely * rinv, -delz * rinv};
        Pending &e = pend();
        PendingBridge &pb = bridges[nbridges];
        e.contact = -1 - nbridges++;
        pb.n = n;
        pb.gap = gap;
        pb.force = distant_bridge<F, LEDGER>(p, s, i, j, n, gap, weight, ledger_dt, time, track_lifetimes);
      }
      if (npending == limit || b.full()) {
        contact_block<F, LEDGER>(b, shared, dt, update->dt, time);
        apply_pending<F, EVFLAG, TALLY, LEDGER>(npending, grain, ledger_dt, time, track_lifetimes);
        b.size = 0;
        npending = nbridges = 0;
      }
    }
  }
  if (b.size) contact_block<F, LEDGER>(b, shared, dt, update->dt, time);
  apply_pending<F, EVFLAG, TALLY, LEDGER>(npending, grain, ledger_dt, time, track_lifetimes);
  apply_grain<F>(grain);
}

// The forces of the pending pairs, in the list's order, with their tallies; the advanced
// records of the contacts go back to the store (advancing steps only: e.record).
template <class F, bool EVFLAG, bool TALLY, bool LEDGER>
void PairGranularWet::apply_pending(int npending, GrainSum &grain, double ledger_dt, double time,
                                    bool track_lifetimes)
{
  double **f = atom->f;
  double **torque = atom->torque;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const ContactBlock &b = *block;
  for (int q = 0; q < npending; q++) {
    const Pending &e = pending[q];
    const int i = e.i, j = e.j;
    if (i != grain.i) {
      apply_grain<F>(grain);
      grain = GrainSum{};
      grain.i = i;
    }
    const double w = (newton_pair || j < nlocal) ? 1.0 : 0.5;
    const bool in_contact = e.contact >= 0;
    PairForce pf;
    Vec3 n;
    double gap;
    if (in_contact) {
      const int k = e.contact;
      pf = b.force<F>(k);
      n = b.normal(k);
      gap = b.gap[k];
      record_contact<F, LEDGER>(e, k, pf, w, ledger_dt, time, track_lifetimes);
    } else {
      const PendingBridge &pb = bridges[-1 - e.contact];
      pf = pb.force;
      n = pb.n;
      gap = pb.gap;
    }

    const double fn = pf.normal();
    const Vec3 fij = fn * n + pf.tangential;
    grain.force = grain.force + fij;
    Vec3 nxt;
    if constexpr (F::friction) {
      nxt = cross(n, pf.tangential);
      grain.torque = grain.torque + pf.lever_i * nxt;
    }
    // the rolling and twisting moments: a couple, +moment on i and -moment on j (zero for a
    // distant bridge)
    if constexpr (F::rolling) grain.torque = grain.torque + pf.moment;
    if (newton_pair || j < nlocal) {
      f[j][0] -= fij.x;
      f[j][1] -= fij.y;
      f[j][2] -= fij.z;
      if constexpr (F::friction) {
        Vec3 tj = pf.lever_j * nxt;
        if constexpr (F::rolling) tj = tj - pf.moment;
        torque[j][0] += tj.x;
        torque[j][1] += tj.y;
        torque[j][2] += tj.z;
      }
    }
    if constexpr (EVFLAG) {
      const double evdwl = eflag_either && gap < 0.0 ? elastic_normal_energy(pf.elastic, -gap) : 0.0;
      ev_tally_xyz(i, j, nlocal, newton_pair, evdwl, 0.0, fij.x, fij.y, fij.z, e.delx, e.dely, e.delz);
    }
    if constexpr (TALLY) tally_pair<F>(e, pf, n, in_contact, w);
  }
}

// The summed force and torque of grain i's pairs, added once to the grain.
template <class F> void PairGranularWet::apply_grain(const GrainSum &grain)
{
  const int i = grain.i;
  if (i < 0) return;
  // one test per grain: a NaN or inf from any pair of i (or in its inputs) stops the run here,
  // with the grain named, instead of spreading through the integrator
  if (!std::isfinite(grain.force.x + grain.force.y + grain.force.z)) non_finite_force(i);
  double **f = atom->f;
  f[i][0] += grain.force.x;
  f[i][1] += grain.force.y;
  f[i][2] += grain.force.z;
  if constexpr (F::friction) {
    double **torque = atom->torque;
    torque[i][0] += grain.torque.x;
    torque[i][1] += grain.torque.y;
    torque[i][2] += grain.torque.z;
  }
}

/* ----------------------------------------------------------------------
   single(): the force of one pair with its stored state, without advancing it.
   fforce * (x_i - x_j) is the normal force on i; svector holds
   0 elastic, 1 viscous (damping and the bridge's viscous force), 2 capillary (attraction)
   magnitudes, 3 |F_T|, 4-6 F_T on i,
   7 gap, 8 bridge flag, 9 contact flag.
------------------------------------------------------------------------- */

double PairGranularWet::single(int i, int j, int itype, int jtype, double rsq, double /*fc*/,
                               double /*flj*/, double &fforce)
{
  for (int k = 0; k < single_extra; k++) svector[k] = 0.0;
  fforce = 0.0;
  const int nall = atom->nlocal + atom->nghost;
  const bool atoms_ok = i < nall && j < nall;
  const double radi = atoms_ok ? atom->radius[i] : maxrad[itype];
  const double radj = atoms_ok ? atom->radius[j] : maxrad[jtype];
  const double r = std::sqrt(rsq);
  const double gap = r - radi - radj;
  svector[7] = gap;
  if (gap > params[itype][jtype].rupture_distance || r == 0.0) return 0.0;

  PairState s;
  PairForce pf;
  if (atoms_ok) {
    if (store) {
      if (const PairState *found = store->find(i, j)) s = *found;
      else if (const PairState *found = store->find(j, i)) s = swapped(*found);
    }
    pf = evaluate(i, j, r, gap, s);
  } else {
    // pair_write without atoms: a fresh pair of the types' largest grains along x
    if (gap <= 0.0 || !params[itype][jtype].hysteresis) {
      const PairParams &p = params[itype][jtype];
      if (gap <= 0.0) {
        pf.category = Category::Contact;
        pf.elastic = elastic_normal_force(p.effective_modulus, effective_radius(radi, radj), -gap).force;
        if (p.wet()) pf.capillary = tensile_strength(p.tension_cos, effective_radius(radi, radj));
      } else {
        PairState fresh;
        const BridgeInput in{gap, radi, radj, 0.0};
        pf = with_bridge_law(law_in_use, [&](auto law) {
          return bridge<Features<true, true, true, decltype(law)>>(p, in, fresh);
        });
      }
    }
  }
  const double time = current_time();
  fforce = -pf.normal() / r;
  svector[0] = pf.elastic;
  svector[1] = pf.viscous + pf.lubrication;
  svector[2] = pf.capillary;
  svector[3] = std::sqrt(dot(pf.tangential, pf.tangential));
  svector[4] = pf.tangential.x;
  svector[5] = pf.tangential.y;
  svector[6] = pf.tangential.z;
  const bool bridged = pf.category != Category::None && s.bridge != 0.0;
  const bool touching = pf.category == Category::Contact;
  svector[8] = bridged ? 1.0 : 0.0;
  svector[9] = touching ? 1.0 : 0.0;
  svector[10] = bridged ? time - s.bridge_birth : 0.0;
  svector[11] = touching ? time - s.contact_birth : 0.0;
  return gap < 0.0 ? elastic_normal_energy(pf.elastic, -gap) : 0.0;
}

double PairGranularWet::current_time() const
{
  return granular_wet_ages::current_time(update);
}

PairForce PairGranularWet::evaluate(int i, int j, double r, double gap, PairState &s) const
{
  const PairParams &p = params[atom->type[i]][atom->type[j]];
  double **x = atom->x;
  const double time = current_time();
  PairForce pf;
  // the line of the centres (pair_write asks for any r, whatever the positions)
  const Vec3 d{x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]};
  const double length = std::sqrt(dot(d, d));
  const Vec3 n = length > 0.0 ? (1.0 / length) * d : Vec3{1.0, 0.0, 0.0};
  auto run = [&](auto features) {
    using F = decltype(features);
    const Category c = classify<F>(p, gap, s);
    if (c == Category::Contact) {
      // the block law of eval on a block of one, not advancing (dt 0), at the distance r
      ContactBlock &b = *single_block;
      gather_contact<F>(b, 0, grain_arrays(), i, j, r * n.x, r * n.y, r * n.z, r * r);
      b.set_params<F>(0, p);
      b.set_state<F>(0, s);
      contact_in_block<F, false>(b, 0, p, 0.0, update->dt, time);
      s = b.state<F>(0);
      pf = b.force<F>(0);
    } else if (c == Category::Bridge) {
      pf = bridge<F>(p, bridge_input<F>(i, j, gap, n, time), s);
    }
  };
  // the force the kernel applied: at the time order it used
  auto with_law = [&](auto order) {
    constexpr bool SO = decltype(order)::value;
    with_bridge_law(law_in_use, [&](auto law) { run(Features<true, true, true, decltype(law), SO, true, true>{}); });
  };
  if (velocity) with_law(std::true_type{});    // (none at time_order 1)
  else with_law(std::false_type{});
  return pf;
}

// The computes that read the tallies, the ledger or the pair endings, found again at every init:
// nothing registers, so a deleted compute or a redefined pair style leaves no stale pointer.
void PairGranularWet::find_clients()
{
  tally_on = !modify->get_compute_by_style("granular/wet/stress").empty() ||
      !modify->get_compute_by_style("granular/wet/coordination").empty();
  const bool ledger_was_on = ledger_on;
  ledger_on = !modify->get_compute_by_style("granular/wet/energy").empty();
  if (ledger_on && !ledger_was_on) ledger = EnergyLedger{};
  walls.clear();
  for (Fix *f : modify->get_fix_by_style("^granular/wet/wall$"))
    if (auto *w = dynamic_cast<FixGranularWetWall *>(f)) walls.push_back(w);
  lifetime_sinks.clear();
  for (Compute *c : modify->get_compute_by_style("granular/wet/lifetimes"))
    if (auto *sink = dynamic_cast<LifetimeSink *>(c)) lifetime_sinks.push_back(sink);
}

/* ---------------------------------------------------------------------- */

void *PairGranularWet::extract(const char *str, int &dim)
{
  dim = 2;
  // (fix adapt changes these in place, then reinit() mixes again)
  if (strcmp(str, "surface_tension") == 0 || strcmp(str, "friction") == 0) return (void *) coeffs.field(str);
  dim = 0;
  return nullptr;
}

double PairGranularWet::memory_usage()
{
  const double n = atom->ntypes + 1;
  return n * n * (2 * sizeof(double) + sizeof(PairParams)) + coeffs.bytes();
}

/* ----------------------------------------------------------------------
   restart: the pair_coeff values of every explicitly set type pair, and the settings
------------------------------------------------------------------------- */

void PairGranularWet::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (!setflag[i][j]) continue;
      double d[CoefficientTable::nreal];
      int k[CoefficientTable::nint];
      coeffs.record(i, j, d, k);
      fwrite(d, sizeof(double), CoefficientTable::nreal, fp);
      fwrite(k, sizeof(int), CoefficientTable::nint, fp);
    }
}

void PairGranularWet::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  const int version = restart_version;
  allocate();
  const int me = comm->me;
  // versions 2 and 3: each record holds a law (hysteresis, law, explicit); the scene's is that
  // of its wet pairs, which those versions required to agree
  const bool law_per_pair = version <= RESTART_VERSION_LAW_PER_PAIR;
  int wet_law = -1;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (!setflag[i][j]) continue;
      const int nreal = version <= RESTART_VERSION_WITHOUT_VISCOSITY ? CoefficientTable::nreal_before_viscosity
          : version == RESTART_VERSION_WITHOUT_TANGENTIAL_DAMPING ? CoefficientTable::nreal_before_tangential_damping
          : version == RESTART_VERSION_WITHOUT_ROLLING ? CoefficientTable::nreal_before_rolling
                                                       : CoefficientTable::nreal;
      const int nint = law_per_pair ? CoefficientTable::nint + 1 : CoefficientTable::nint;
      double d[CoefficientTable::nreal] = {};    // (older versions: no viscosity, tangential damping, rolling)
      int k[CoefficientTable::nint + 1];
      if (me == 0) {
        utils::sfread(FLERR, d, sizeof(double), nreal, fp, nullptr, error);
        utils::sfread(FLERR, k, sizeof(int), nint, fp, nullptr, error);
      }
      MPI_Bcast(d, nreal, MPI_DOUBLE, 0, world);
      MPI_Bcast(k, nint, MPI_INT, 0, world);
      const int law = law_per_pair ? static_cast<int>(law_of_restart(k[1])) : -1;
      if (law_per_pair) k[1] = k[2];
      coeffs.set_record(i, j, d, k);
      if (law_per_pair && coeffs.get(i, j).material.volume > 0.0) {    // a wet pair's law
        if (wet_law >= 0 && law != wet_law)
          error->all(FLERR, "Pair granular/wet restart file (version {}): its wet type pairs have "
                     "different capillary laws", version);
        wet_law = law;
      }
      // a restart file is input too: the same checks as pair_coeff
      const std::string where = fmt::format("Pair granular/wet restart file, type pair {} {}", i, j);
      check_coeffs(where.c_str(), coeffs.get(i, j));
      if (k[1] != 0 && k[1] != 1)
        error->all(FLERR, "{}: corrupt record (explicit flag {})", where, k[1]);
    }
  if (wet_law >= 0) law_in_use = BridgeLaw(wet_law);
}

void PairGranularWet::write_restart_settings(FILE *fp)
{
  const int head[3] = {RESTART_MAGIC, RESTART_VERSION, max_partners};
  fwrite(head, sizeof(int), 3, fp);
  fwrite(&max_overlap, sizeof(double), 1, fp);
  const int order = second_order ? 2 : 1;
  fwrite(&order, sizeof(int), 1, fp);
  const int law = static_cast<int>(law_in_use);
  fwrite(&law, sizeof(int), 1, fp);
}

void PairGranularWet::read_restart_settings(FILE *fp)
{
  int head[3] = {0, 0, 0};
  if (comm->me == 0) utils::sfread(FLERR, head, sizeof(int), 1, fp, nullptr, error);
  MPI_Bcast(head, 1, MPI_INT, 0, world);
  if (head[0] != RESTART_MAGIC)
    error->all(FLERR, "Pair granular/wet: this restart file was written by a version older than "
               "restart format {} (or is corrupt): start from a data file or rerun with the "
               "version that wrote it", RESTART_VERSION_WITHOUT_TIME_ORDER);
  if (comm->me == 0) utils::sfread(FLERR, &head[1], sizeof(int), 2, fp, nullptr, error);
  MPI_Bcast(head, 3, MPI_INT, 0, world);
  if (head[1] < RESTART_VERSION_WITHOUT_TIME_ORDER || head[1] > RESTART_VERSION)
    error->all(FLERR, "Pair granular/wet: restart format {} is not the {} of this build",
               head[1], RESTART_VERSION);
  max_partners = head[2];
  if (comm->me == 0) utils::sfread(FLERR, &max_overlap, sizeof(double), 1, fp, nullptr, error);
  MPI_Bcast(&max_overlap, 1, MPI_DOUBLE, 0, world);
  int order = 2;
  if (head[1] > RESTART_VERSION_WITHOUT_TIME_ORDER) {
    if (comm->me == 0) utils::sfread(FLERR, &order, sizeof(int), 1, fp, nullptr, error);
    MPI_Bcast(&order, 1, MPI_INT, 0, world);
  }
  if (order != 1 && order != 2)
    error->all(FLERR, "Pair granular/wet restart file: time_order must be 1 or 2, got {}", order);
  second_order = order == 2;
  law_in_use = granular_wet::default_bridge_law;    // (older versions: from the records)
  if (head[1] > RESTART_VERSION_LAW_PER_PAIR) {
    int law = 0;
    if (comm->me == 0) utils::sfread(FLERR, &law, sizeof(int), 1, fp, nullptr, error);
    MPI_Bcast(&law, 1, MPI_INT, 0, world);
    law_in_use = law_of_restart(law);
  }
  check_settings("Pair granular/wet restart file");
  restart_version = head[1];
}
