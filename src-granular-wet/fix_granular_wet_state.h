/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: per-pair state store for pair style granular/wet.

   LAMMPS's FixNeighHistory is not among the public headers of the PyPI wheel, so the package
   keeps its own store, with the same two-level layout:
     - between neighbour-list builds, one PairState per neighbour-list entry ("slots"), so the
       kernel reads and writes its record by index with no search;
     - at every reneighbouring (and at the end of a run) the non-empty slots are handed to the
       atoms: both grains of a pair keep a copy keyed by the partner's tag (the partner's copy
       is swapped(record), law/pair_state.h; ghost copies reach their owners by reverse
       communication when newton_pair is on). These per-atom lists migrate with the atoms, go
       into restart files, and are read back into the slots once the new list exists.
   A record is a PairState, or a RollingPairState in scenes with rolling resistance (the fix's
   argument 'rolling'; law/pair_state.h): the rows and slots are arrays of doubles with the
   record's size as their stride, so a scene pays only for the record it uses.
   Only pairs holding a bridge or a contact are kept, so the per-atom list length is the number
   of bridged/touching partners. The lists are rows of one pool, packed in list order at every
   gather (a row per grain, no fixed capacity); an atom that arrives by migration or from a
   restart file gets a row at the pool's end, and copying an atom copies its row's position, as
   LAMMPS's FixNeighHistory does with its pages: rows left behind are dropped at the next gather.
   A restart file written during a run also holds each grain's force and torque of that step
   (and the half-kick of the full-step damping), with which the next run's setup computes the
   pair forces as the unbroken run did (fix_granular_wet_state_resume.cpp).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(GRANULAR/WET/STATE,FixGranularWetState);
// clang-format on
#else

#ifndef LMP_FIX_GRANULAR_WET_STATE_H
#define LMP_FIX_GRANULAR_WET_STATE_H

#include "atom.h"
#include "fix.h"
#include "neigh_list.h"
#include "law/pair_state.h"

#include <vector>

namespace LAMMPS_NS {

// Calls fn(i, jj, j) for entry jj of local grain i's neighbours in list, j unmasked.
template <class Fn> void for_each_list_entry(const NeighList *list, Fn fn)
{
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) fn(i, jj, jlist[jj] & NEIGHMASK);
  }
}

class FixGranularWetState : public Fix {
 public:
  FixGranularWetState(class LAMMPS *, int, char **);
  ~FixGranularWetState() override;
  int setmask() override;

  void setup_pre_exchange() override;
  void pre_exchange() override;
  void min_pre_exchange() override { pre_exchange(); }
  void setup_post_neighbor() override;
  void post_neighbor() override;
  void min_post_neighbor() override { post_neighbor(); }
  void post_run() override;
  void end_of_step() override;
  void setup_pre_force(int) override;
  void setup_pre_reverse(int, int) override;

  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  int pack_reverse_comm_size(int, int) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

  // The slots of local atom i, aligned with its neighbour-list entries; valid between
  // post_neighbor() and the next pre_exchange(). State: the record type of the scene
  // (record_size() doubles).
  template <class State> State *slots_of(int i)
  {
    return reinterpret_cast<State *>(slots.data() + first_slot[i] * record_doubles);
  }
  // doubles per record: granular_wet::pair_state_size, or rolling_pair_state_size
  int record_size() const { return record_doubles; }
  // Makes the records n doubles long (a scene that gains or loses rolling resistance between
  // runs): longer ones start with unloaded rotational springs, shorter ones drop them.
  void set_record_size(int n);
  // (and only while the atoms are those of the last build: delete_atoms between runs
  // leaves the list of the last run behind)
  bool slots_valid() const
  {
    return valid && atom->nlocal == nlocal_built && atom->nghost == nghost_built;
  }
  // Called by the pair style when a step advanced the slots past the per-atom lists.
  void mark_advanced() { per_atom_current = false; }
  // The record of pair (i, j) seen from i, for local i (nullptr if none is stored): from the
  // slots during a run, from the per-atom lists between runs.
  const granular_wet::PairState *find(int i, int j) const;
  void attach_list(class NeighList *l) { list = l; }
  // The most bridged or touching partners a grain may have (0: no limit); more stop the run
  // with an error naming the grain.
  void set_partner_limit(int limit) { partner_limit = limit; }
  // Calls fn(i, partner tag, state) for every non-empty record of local grain i: the slots
  // during a run, the per-atom lists between runs (a pair may then be seen from both grains).
  template <class Fn> void for_each_record(Fn fn) const
  {
    if (valid) {
      const tagint *tag = atom->tag;
      for_each_slot([&](int i, int j, const granular_wet::PairState &s) { fn(i, tag[j], s); });
    } else {
      for (int i = 0; i < atom->nlocal; i++)
        for (int k = 0; k < npartner[i]; k++) fn(i, partner_tag(i, k), partner_record(i, k));
    }
  }
  // Calls fn(i, j, state) for every non-empty slot: local grain i and its neighbour j (local
  // or ghost), each listed pair once on this rank. During a run only (slots_valid()).
  template <class Fn> void for_each_slot(Fn fn) const
  {
    for_each_listed([&](int i, int j, const granular_wet::PairState &s) {
      if (!s.empty()) fn(i, j, s);
    });
  }
  // Calls fn(i, j, state) for every entry of the list, with its slot (empty if the pair holds
  // neither bridge nor contact). During a run only (slots_valid()).
  template <class Fn> void for_each_listed(Fn fn) const
  {
    for_each_list_entry(list, [&](int i, int jj, int j) { fn(i, j, slot_record(first_slot[i] + jj)); });
  }
  // Number of stored pair records on this rank (each pair counted once per owned grain).
  bigint count_partners() const;
  // Forget every record (slots and per-atom lists): a stateless scene (dry and frictionless)
  // would otherwise keep bridges and springs that its kernel no longer updates.
  void clear_records();

 private:
  int partner_limit;       // most partners of a grain (0: no limit)
  int *npartner;           // per-atom: number of stored partners
  bigint *row;             // per-atom: position of its first partner in the pool
  tagint *owner;           // per-atom: the atom's own tag when its list was written (0: none)
  int record_doubles;      // doubles per record (the stride of pool_record and slots)
  // the pool of rows: a partner's tag and its record (seen from the row's grain)
  std::vector<tagint> pool_tag;
  std::vector<double> pool_record;
  int longest_row;         // the most partners of a row made on this rank since the last gather
  class NeighList *list;   // the pair style's list the slots are aligned with
  std::vector<double> slots;
  std::vector<bigint> first_slot;
  // the record k of the slots or of the pool, as its PairState part (the first doubles)
  const granular_wet::PairState &slot_record(bigint k) const
  {
    return *reinterpret_cast<const granular_wet::PairState *>(slots.data() + k * record_doubles);
  }
  double *pool_at(bigint k) { return pool_record.data() + k * record_doubles; }
  const double *pool_at(bigint k) const { return pool_record.data() + k * record_doubles; }
  bool valid;               // slots aligned with the current list and atom order
  bool per_atom_current;    // per-atom lists hold the latest state (after post_run)
  int nlocal_built, nghost_built;    // atom counts when the slots were built

  // the end-of-step force record of restart N files (fix_granular_wet_state_resume.cpp)
  static constexpr int end_record_doubles = 12;    // f, torque, the half-kick, the spins' half-kick
  double **end_force;       // per-atom: that record of the step the file was written at
  int *has_end_force;       // per-atom: 1 if end_force holds a record not used yet
  bigint resume_step;       // the step of the file read (-1: none pending)
  bool half_step_velocities;
  // the pair style's half-kick fix (second-order damping), looked up at each run's setup
  class FixGranularWetVelocity *velocity_fix;
  std::vector<double> saved_velocity;
  void grow_end_force(int nmax);
  int pack_end_force(int i, double *buf) const;

  tagint partner_tag(int i, int k) const { return pool_tag[row[i] + k]; }
  const granular_wet::PairState &partner_record(int i, int k) const
  {
    return *reinterpret_cast<const granular_wet::PairState *>(pool_at(row[i] + k));
  }
  // n records of `from` doubles each at buf into the pool from record at on (longer ones are
  // cut, shorter ones padded with zeros)
  void read_records(const double *buf, int from, bigint at, int n);
  // a row of n partners at the pool's end for atom i (its old row is left behind)
  bigint new_row(int i, int n);
  // room for n more partners in atom i's row (moved to the pool's end unless it is there)
  bigint extend_row(int i, int n);
  void check_partner_count(int i, int n) const;
  void update_exchange_size();
  void agree_on_exchange_size();    // (collective)
  // the pool holding only the rows of the local atoms now (at each run's setup: rows left behind
  // by migrations and ghosts since the last gather go)
  void compact();
  int pack_partners(int i, double *buf) const;
  int unpack_partners(int n, bigint at, const double *buf, int file_record_doubles);
  void follow_renumbering();
  void gather();
};

}    // namespace LAMMPS_NS

#endif
#endif
