/* ----------------------------------------------------------------------
   GRANULAR-WET package: per-pair state store (see fix_granular_wet_state.h).
------------------------------------------------------------------------- */

#include "fix_granular_wet_state.h"

#include "rank_error.h"
#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "output.h"
#include "neigh_list.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;
using granular_wet::PairState;
using granular_wet::pair_state_size;
using granular_wet::rolling_pair_state_size;

/* ---------------------------------------------------------------------- */

FixGranularWetState::FixGranularWetState(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), partner_limit(0), npartner(nullptr), row(nullptr), owner(nullptr),
    record_doubles(pair_state_size), longest_row(0),
    list(nullptr), valid(false), per_atom_current(true), nlocal_built(0), nghost_built(0), end_force(nullptr),
    has_end_force(nullptr), resume_step(-1), half_step_velocities(false), velocity_fix(nullptr)
{
  // (internal: the pair style creates it, with 'rolling' in scenes with rolling resistance;
  // the size is known here because LAMMPS restores a restart file's records in add_fix)
  if (narg == 4 && strcmp(arg[3], "rolling") == 0) record_doubles = rolling_pair_state_size;
  else if (narg != 3)
    error->all(FLERR, "Illegal fix {} command: its only argument is 'rolling', got '{}'", style, arg[3]);

  restart_peratom = 1;
  create_attribute = 1;
  maxexchange_dynamic = 1;
  update_exchange_size();

  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nmax; i++) npartner[i] = 0;
  for (int i = 0; i < atom->nmax; i++) row[i] = 0;
  for (int i = 0; i < atom->nmax; i++) owner[i] = 0;
  for (int i = 0; i < atom->nmax; i++) has_end_force[i] = 0;
}

FixGranularWetState::~FixGranularWetState()
{
  if (copymode) return;
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(npartner);
  memory->destroy(owner);
  memory->destroy(row);
  memory->destroy(end_force);
  memory->destroy(has_end_force);
}

int FixGranularWetState::setmask()
{
  // PRE_FORCE and PRE_REVERSE for their setup hooks only (the restart N force record)
  return PRE_EXCHANGE | MIN_PRE_EXCHANGE | POST_NEIGHBOR | MIN_POST_NEIGHBOR | POST_RUN | END_OF_STEP |
      PRE_FORCE | PRE_REVERSE;
}

// A restart file written during a run ('restart N') packs the per-atom lists at the end of its
// step. They were last gathered in that step's pre_exchange, before its force update (LAMMPS
// reneighbours on restart steps), so they would be one step behind the positions: gather the
// slots again on such steps.
void FixGranularWetState::end_of_step()
{
  if (valid && !per_atom_current && update->ntimestep == output->next_restart) gather();
}

/* ----------------------------------------------------------------------
   The rows of the pool
------------------------------------------------------------------------- */

void FixGranularWetState::check_partner_count(int i, int n) const
{
  if (partner_limit > 0 && n > partner_limit)
    granular_wet::rank_error(lmp, FLERR,
                             "Pair granular/wet: atom {} has {} bridged or touching partners, more than "
                             "max_partners {}: raise it or remove the limit (pair_modify max_partners none)",
                             atom->tag[i], n, partner_limit);
}

bigint FixGranularWetState::new_row(int i, int n)
{
  row[i] = static_cast<bigint>(pool_tag.size());
  npartner[i] = n;
  pool_tag.resize(pool_tag.size() + n);
  pool_record.resize(pool_tag.size() * record_doubles);
  if (n > longest_row) {
    longest_row = n;
    update_exchange_size();
  }
  return row[i];
}

bigint FixGranularWetState::extend_row(int i, int n)
{
  const int had = npartner[i];
  const bigint end = static_cast<bigint>(pool_tag.size());
  if (had > 0 && row[i] + had == end) {
    pool_tag.resize(end + n);
    pool_record.resize(pool_tag.size() * record_doubles);
  } else {
    const bigint from = row[i];
    new_row(i, had);
    std::copy_n(pool_tag.begin() + from, had, pool_tag.begin() + row[i]);
    std::copy_n(pool_record.begin() + from * record_doubles, had * record_doubles,
                pool_record.begin() + row[i] * record_doubles);
    pool_tag.resize(pool_tag.size() + n);
    pool_record.resize(pool_tag.size() * record_doubles);
  }
  npartner[i] = had + n;
  if (npartner[i] > longest_row) {
    longest_row = npartner[i];
    update_exchange_size();
  }
  return row[i] + had;
}

void FixGranularWetState::compact()
{
  const int nlocal = atom->nlocal;
  bigint live = 0;
  for (int i = 0; i < nlocal; i++) live += npartner[i];
  std::vector<tagint> tags;
  std::vector<double> records;
  tags.reserve(live);
  records.reserve(live * record_doubles);
  longest_row = 0;
  for (int i = 0; i < nlocal; i++) {
    const bigint from = row[i];
    row[i] = static_cast<bigint>(tags.size());
    tags.insert(tags.end(), pool_tag.begin() + from, pool_tag.begin() + from + npartner[i]);
    records.insert(records.end(), pool_at(from), pool_at(from + npartner[i]));
    longest_row = std::max(longest_row, npartner[i]);
  }
  pool_tag.swap(tags);
  pool_record.swap(records);
  update_exchange_size();
}

// the most values pack_exchange writes for an atom of this rank
void FixGranularWetState::update_exchange_size()
{
  maxexchange = 2 + longest_row * (1 + record_doubles) + 1 + end_record_doubles;
}

/* ----------------------------------------------------------------------
   slots -> per-atom lists. Both grains of every non-empty pair get a copy; with newton_pair on
   a ghost partner's copy goes to the ghost's row and is reverse-communicated to its owner.
   The pool is refilled: a pass counts each grain's partners, a second writes the rows.
------------------------------------------------------------------------- */

void FixGranularWetState::pre_exchange()
{
  if (valid) gather();
  valid = false;
  agree_on_exchange_size();
}

// Between runs the per-atom lists are already current (post_run) and atoms may have been
// reordered since, so the slots are only gathered if a run advanced them without a post_run.
void FixGranularWetState::setup_pre_exchange()
{
  if (valid && !per_atom_current) gather();
  else compact();
  valid = false;
  agree_on_exchange_size();
}

// An atom may pass through a rank on its way (received in x, sent on in y) within one exchange,
// for which LAMMPS sizes the buffers once: every rank's bound must cover every rank's longest row.
void FixGranularWetState::agree_on_exchange_size()
{
  int longest = longest_row;
  MPI_Allreduce(&longest, &longest_row, 1, MPI_INT, MPI_MAX, world);
  update_exchange_size();
}

void FixGranularWetState::gather()
{
  // The slots index the atoms and ghosts of the last neighbour build: nothing may have moved
  // or dropped atoms since (fixes that migrate atoms in pre_exchange must come after this one).
  const int nlocal = atom->nlocal;
  if (nlocal != nlocal_built || atom->nghost != nghost_built)
    granular_wet::rank_error(lmp, FLERR,
               "Fix {}: atoms were migrated before the per-pair state was gathered; define "
               "pair_style granular/wet before fixes that change the box (e.g. fix deform)",
               style);
  const int nall = nlocal + atom->nghost;
  const int newton_pair = force->newton_pair;
  const tagint *tag = atom->tag;
  for (int i = 0; i < nall; i++) npartner[i] = 0;
  for_each_slot([&](int i, int j, const PairState &) {
    npartner[i]++;
    if (j < nlocal || newton_pair) npartner[j]++;
  });
  bigint total = 0;
  longest_row = 0;
  for (int i = 0; i < nall; i++) {
    row[i] = total;
    total += npartner[i];
    longest_row = std::max(longest_row, npartner[i]);
    npartner[i] = 0;
  }
  pool_tag.resize(total);
  pool_record.resize(total * record_doubles);
  for_each_slot([&](int i, int j, const PairState &s) {
    const double *record = reinterpret_cast<const double *>(&s);
    const bigint ki = row[i] + npartner[i]++;
    pool_tag[ki] = tag[j];
    std::copy_n(record, record_doubles, pool_at(ki));
    if (j < nlocal || newton_pair) {
      const bigint kj = row[j] + npartner[j]++;
      pool_tag[kj] = tag[i];
      granular_wet::swap_record(record, pool_at(kj), record_doubles);
    }
  });
  if (newton_pair) comm->reverse_comm_variable(this);
  for (int i = 0; i < nlocal; i++) check_partner_count(i, npartner[i]);
  update_exchange_size();
  for (int i = 0; i < nlocal; i++) owner[i] = tag[i];
  per_atom_current = true;
}

/* ----------------------------------------------------------------------
   Commands between runs may renumber the atoms (delete_atoms with compress yes, reset_atoms
   id): the partner tags of the per-atom lists then name other atoms. Every atom knows the tag
   its list was written under, so the old -> new map is known: the lists follow it, and records
   of deleted partners are dropped. Copies of atoms (replicate) make the map ambiguous: refused.
------------------------------------------------------------------------- */

void FixGranularWetState::setup_post_neighbor()
{
  follow_renumbering();
  post_neighbor();
}

void FixGranularWetState::follow_renumbering()
{
  const int nlocal = atom->nlocal;
  const tagint *tag = atom->tag;
  int changed_here = 0, changed = 0;
  for (int i = 0; i < nlocal; i++)
    if (owner[i] != 0 && owner[i] != tag[i]) changed_here = 1;
  MPI_Allreduce(&changed_here, &changed, 1, MPI_INT, MPI_MAX, world);
  if (!changed) return;

  std::vector<tagint> mine;
  for (int i = 0; i < nlocal; i++)
    if (owner[i] != 0) {
      mine.push_back(owner[i]);
      mine.push_back(tag[i]);
    }
  int n = static_cast<int>(mine.size());
  std::vector<int> counts(comm->nprocs), displs(comm->nprocs, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int p = 1; p < comm->nprocs; p++) displs[p] = displs[p - 1] + counts[p - 1];
  std::vector<tagint> all(displs.back() + counts.back());
  MPI_Allgatherv(mine.data(), n, MPI_LMP_TAGINT, all.data(), counts.data(), displs.data(),
                 MPI_LMP_TAGINT, world);
  std::unordered_map<tagint, tagint> renamed;
  for (size_t k = 0; k < all.size(); k += 2)
    if (!renamed.emplace(all[k], all[k + 1]).second)
      error->all(FLERR,
                 "Pair granular/wet: atom {} now exists more than once (replicate after a run): "
                 "the bridges and tangential springs cannot follow copies of atoms; replicate the "
                 "packing before the first run that creates pair states, or start the copies from "
                 "a data file without them", all[k]);
  bigint moved_here = 0, dropped_here = 0;
  for (int i = 0; i < nlocal; i++) {
    int kept = 0;
    for (int k = 0; k < npartner[i]; k++) {
      const bigint at = row[i] + k;
      const auto it = renamed.find(pool_tag[at]);
      if (it == renamed.end()) {
        dropped_here++;
        continue;
      }
      moved_here += it->second != pool_tag[at];
      pool_tag[row[i] + kept] = it->second;
      std::copy_n(pool_at(at), record_doubles, pool_at(row[i] + kept));
      kept++;
    }
    npartner[i] = kept;
    owner[i] = tag[i];
  }
  bigint local[2] = {moved_here, dropped_here}, total[2] = {0, 0};
  MPI_Allreduce(local, total, 2, MPI_LMP_BIGINT, MPI_SUM, world);
  if (comm->me == 0)
    utils::logmesg(lmp, "Pair granular/wet: the atom IDs changed since the pair states were stored "
                        "(delete_atoms compress yes, reset_atoms id): {} records follow their atoms' "
                        "new IDs, {} of deleted atoms were dropped\n", total[0], total[1]);
}

/* ----------------------------------------------------------------------
   per-atom lists -> slots of the freshly built neighbour list
------------------------------------------------------------------------- */

void FixGranularWetState::post_neighbor()
{
  if (list == nullptr)
    error->all(FLERR,
               "Fix {} is internal to pair style granular/wet and cannot be used alone", style);
  const int nlocal = atom->nlocal;
  tagint *tag = atom->tag;
  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  first_slot.assign(nlocal + 1, 0);
  bigint total = 0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    first_slot[i] = total;
    total += numneigh[i];
  }
  slots.assign(total * record_doubles, 0.0);

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int n = npartner[i];
    if (n == 0) continue;
    const int *jlist = firstneigh[i];
    double *s = slots.data() + first_slot[i] * record_doubles;
    for (int jj = 0; jj < numneigh[i]; jj++) {
      const tagint tj = tag[jlist[jj] & NEIGHMASK];
      for (int k = 0; k < n; k++) {
        if (partner_tag(i, k) == tj) {
          std::copy_n(pool_at(row[i] + k), record_doubles, s + jj * record_doubles);
          break;
        }
      }
    }
  }
  nlocal_built = nlocal;
  nghost_built = atom->nghost;
  valid = true;
}

// After a run the per-atom lists are made current, so that write_restart, write_data and
// commands that move or delete atoms between runs carry the state. The slots stay valid for a
// following 'run N pre no', which reuses the neighbour list, until atoms are moved or reordered
// (copy_arrays/set_arrays below).
void FixGranularWetState::post_run()
{
  if (valid) gather();
}

const PairState *FixGranularWetState::find(int i, int j) const
{
  if (i >= atom->nlocal) return nullptr;
  if (valid) {
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++)
      if ((jlist[jj] & NEIGHMASK) == j) return &slot_record(first_slot[i] + jj);
    return nullptr;
  }
  const tagint tj = atom->tag[j];
  for (int k = 0; k < npartner[i]; k++)
    if (partner_tag(i, k) == tj) return &partner_record(i, k);
  return nullptr;
}

void FixGranularWetState::clear_records()
{
  std::fill(slots.begin(), slots.end(), 0.0);
  for (int i = 0; i < atom->nmax; i++) npartner[i] = 0;
  pool_tag.clear();
  pool_record.clear();
}

bigint FixGranularWetState::count_partners() const
{
  bigint n = 0;
  for (int i = 0; i < atom->nlocal; i++) n += npartner[i];
  return n;
}

/* ----------------------------------------------------------------------
   per-atom array management
------------------------------------------------------------------------- */

double FixGranularWetState::memory_usage()
{
  const double nmax = atom->nmax;
  double bytes = nmax * (sizeof(int) + sizeof(bigint) + sizeof(tagint));
  bytes += pool_tag.capacity() * sizeof(tagint) + pool_record.capacity() * sizeof(double);
  bytes += slots.capacity() * sizeof(double) + first_slot.capacity() * sizeof(bigint);
  return bytes;
}

void FixGranularWetState::grow_arrays(int nmax)
{
  memory->grow(owner, nmax, "granular/wet/state:owner");
  memory->grow(npartner, nmax, "granular/wet/state:npartner");
  memory->grow(row, nmax, "granular/wet/state:row");
  grow_end_force(nmax);
}

void FixGranularWetState::copy_arrays(int i, int j, int /*delflag*/)
{
  valid = false;    // atom indices change: the slots no longer match

  // the row stays where it is: atom i is gone or overwritten after this
  npartner[j] = npartner[i];
  row[j] = row[i];
  owner[j] = owner[i];
  has_end_force[j] = has_end_force[i];
  std::memcpy(end_force[j], end_force[i], sizeof(double) * end_record_doubles);
}

void FixGranularWetState::set_arrays(int i)
{
  valid = false;
  npartner[i] = 0;
  row[i] = 0;
  owner[i] = 0;
  has_end_force[i] = 0;
}

int FixGranularWetState::pack_partners(int i, double *buf) const
{
  int m = 0;
  buf[m++] = npartner[i];
  for (int k = 0; k < npartner[i]; k++) {
    buf[m++] = ubuf(partner_tag(i, k)).d;
    std::copy_n(pool_at(row[i] + k), record_doubles, &buf[m]);
    m += record_doubles;
  }
  return m;
}

// n partners from buf (records of `from` doubles) into atom i's row from position at on
int FixGranularWetState::unpack_partners(int n, bigint at, const double *buf, int from)
{
  int m = 0;
  for (int k = 0; k < n; k++) {
    pool_tag[at + k] = static_cast<tagint>(ubuf(buf[m++]).i);
    read_records(buf + m, from, at + k, 1);
    m += from;
  }
  return m;
}

void FixGranularWetState::read_records(const double *buf, int from, bigint at, int n)
{
  const int kept = std::min(from, record_doubles);
  for (int k = 0; k < n; k++) {
    double *to = pool_at(at + k);
    std::copy_n(buf + k * from, kept, to);
    std::fill(to + kept, to + record_doubles, 0.0);
  }
}

void FixGranularWetState::set_record_size(int n)
{
  if (n == record_doubles) return;
  if (valid && !per_atom_current) gather();
  const int from = record_doubles;
  const std::vector<double> old(pool_record);
  record_doubles = n;
  pool_record.assign(pool_tag.size() * n, 0.0);
  read_records(old.data(), from, 0, static_cast<int>(pool_tag.size()));
  slots.clear();
  valid = false;
  update_exchange_size();
}

int FixGranularWetState::pack_exchange(int i, double *buf)
{
  buf[0] = ubuf(owner[i]).d;
  int m = 1 + pack_partners(i, buf + 1);
  buf[m++] = has_end_force[i];
  if (has_end_force[i])
    for (int d = 0; d < end_record_doubles; d++) buf[m++] = end_force[i][d];
  return m;
}

int FixGranularWetState::unpack_exchange(int nlocal, double *buf)
{
  int m = 0;
  owner[nlocal] = static_cast<tagint>(ubuf(buf[m++]).i);
  const int n = static_cast<int>(buf[m++]);
  m += unpack_partners(n, new_row(nlocal, n), buf + m, record_doubles);
  has_end_force[nlocal] = static_cast<int>(buf[m++]);
  if (has_end_force[nlocal])
    for (int d = 0; d < end_record_doubles; d++) end_force[nlocal][d] = buf[m++];
  return m;
}

// Version of the per-atom restart record. 2: the pair state keeps K_N (not F_N^e) for the
// Elata-Berryman rescale; 3: followed by the end-of-step force record (a flag, then f and
// torque if 1); 4: the record also holds the half-kick of the full-step damping
// (fix_granular_wet_velocity.h); 5: and the spins' half-kick (of the tangential dashpot); 6:
// the size of a pair record (PairState or RollingPairState) before the partners. Files of
// versions 2 to 5 are read (records of PairState's size; no force record, no half-kick, no spin
// half-kick: the run that wrote them had none); others are refused, never reinterpreted.
static constexpr int restart_format = 6;
static constexpr int restart_format_without_record_size = 5;
static constexpr int restart_format_without_spin_kick = 4;
static constexpr int restart_format_without_kick = 3;
static constexpr int restart_format_without_force = 2;

int FixGranularWetState::pack_restart(int i, double *buf)
{
  // the file keys the records by partner tags: they must be those of the atoms now
  if (npartner[i] > 0 && owner[i] != atom->tag[i])
    granular_wet::rank_error(lmp, FLERR,
                             "Pair granular/wet: the atom IDs changed since the pair states were "
                             "stored (atom {} was {}): 'run 0' first, so that the states follow the "
                             "new IDs, then write_restart", atom->tag[i], owner[i]);
  // first value is the count of values LAMMPS skips over for this fix
  buf[1] = restart_format;
  buf[2] = record_doubles;
  int m = 3 + pack_partners(i, buf + 3);
  m += pack_end_force(i, buf + m);
  buf[0] = m;
  return m;
}

void FixGranularWetState::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  const double *rec = &extra[nlocal][m];
  const int size = static_cast<int>(rec[0]);
  const double format = rec[1];
  // (first: the layout of the rest depends on the version)
  if (!(format >= restart_format_without_force && format <= restart_format && format == std::floor(format)))
    granular_wet::rank_error(lmp, FLERR,
               "Restart file holds granular/wet pair states in another format than version {} "
               "of this build (written by an older version, or corrupt): start from a data file "
               "or rerun with the version that wrote it",
               restart_format);
  const bool sized = format == restart_format;
  const int file_record = sized ? static_cast<int>(rec[2]) : pair_state_size;
  const int head = sized ? 4 : 3;    // the values before the first partner
  const int n = static_cast<int>(rec[head - 1]);
  const int partners_size = head + n * (1 + file_record);
  if (sized && file_record != pair_state_size && file_record != rolling_pair_state_size)
    granular_wet::rank_error(lmp, FLERR,
               "Restart file holds granular/wet pair records of {} values for atom {} (this build "
               "knows {} and {}): the file is corrupt", file_record, atom->tag[nlocal], pair_state_size,
               rolling_pair_state_size);
  if (n < 0 || partners_size > size)
    granular_wet::rank_error(lmp, FLERR,
               "Restart file holds {} granular/wet partners for atom {} in a record of {} values: "
               "the file is corrupt", n, atom->tag[nlocal], size);
  // versions 3 to 6: a flag after the partners, then the force record if it is 1
  const bool old = format == restart_format_without_force && size == partners_size;
  const int record_size = format == restart_format || format == restart_format_without_record_size
      ? end_record_doubles
      : format == restart_format_without_spin_kick ? end_record_doubles - 3
      : format == restart_format_without_kick ? end_record_doubles - 6 : -1;
  const double flag = record_size > 0 && size > partners_size ? rec[partners_size] : -1.0;
  const bool with_force =
      (flag == 0.0 && size == partners_size + 1) || (flag == 1.0 && size == partners_size + 1 + record_size);
  if (!old && !with_force)
    granular_wet::rank_error(lmp, FLERR,
               "Restart file holds granular/wet pair states in another format than version {} "
               "of this build (written by an older version, or corrupt): start from a data file "
               "or rerun with the version that wrote it",
               restart_format);
  owner[nlocal] = atom->tag[nlocal];
  unpack_partners(n, new_row(nlocal, n), rec + head, file_record);
  has_end_force[nlocal] = flag == 1.0;
  if (has_end_force[nlocal]) {
    for (int d = 0; d < end_record_doubles; d++)
      end_force[nlocal][d] = d < record_size ? rec[partners_size + 1 + d] : 0.0;
    resume_step = update->ntimestep;
  }
}

int FixGranularWetState::size_restart(int i)
{
  return 4 + npartner[i] * (1 + record_doubles) + (update->whichflag == 0 ? 1 : 1 + end_record_doubles);
}

// (collective, as LAMMPS calls it on every rank: the file holds one bound for all atoms)
int FixGranularWetState::maxsize_restart()
{
  int longest = 0, longest_all = 0;
  for (int i = 0; i < atom->nlocal; i++) longest = std::max(longest, npartner[i]);
  MPI_Allreduce(&longest, &longest_all, 1, MPI_INT, MPI_MAX, world);
  return 4 + longest_all * (1 + record_doubles) + 1 + end_record_doubles;
}

/* ----------------------------------------------------------------------
   reverse communication of ghost copies (newton_pair on): variable length per atom
------------------------------------------------------------------------- */

int FixGranularWetState::pack_reverse_comm_size(int n, int first)
{
  int m = 0;
  for (int i = first; i < first + n; i++) m += 1 + npartner[i] * (1 + record_doubles);
  return m;
}

int FixGranularWetState::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) m += pack_partners(i, buf + m);
  return m;
}

void FixGranularWetState::unpack_reverse_comm(int n, int *list_, double *buf)
{
  int m = 0;
  for (int ii = 0; ii < n; ii++) {
    const int j = list_[ii];
    const int count = static_cast<int>(buf[m++]);
    if (count > 0) m += unpack_partners(count, extend_row(j, count), buf + m, record_doubles);
  }
}
