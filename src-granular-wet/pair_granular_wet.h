/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: pair style granular/wet.

   Hertz-Mindlin-Deresiewicz contacts with Coulomb friction on the elastic normal force, normal
   viscous damping and hysteretic pendular capillary bridges (Than et al. 2017; see
   doc/pair_granular_wet.md). The physics lives in law/ (LAMMPS-free); this class mixes the
   coefficients, walks the neighbour list and moves the per-pair state in and out of
   FixGranularWetState.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(granular/wet,PairGranularWet);
// clang-format on
#else

#ifndef LMP_PAIR_GRANULAR_WET_H
#define LMP_PAIR_GRANULAR_WET_H

#include "pair.h"
#include "law/bridge_laws.h"
#include "law/contact_block.h"
#include "law/energy.h"
#include "law/kernel.h"
#include "type_pair_coefficients.h"

#include <memory>
#include <vector>

namespace LAMMPS_NS {

class PairGranularWet : public Pair {
 public:
  PairGranularWet(class LAMMPS *);
  // The pair style granular/wet in use now, or an ERROR naming `who` (a compute style). The
  // computes look it up at every invocation instead of keeping the pointer: pair_style may
  // replace the style between runs, and a compute invoked then would read a deleted object.
  static PairGranularWet *in_use(class LAMMPS *lmp, const char *who, const char *kind = "Compute");
  ~PairGranularWet() override;

  void compute(int, int) override;
  void settings(int, char **) override;
  void modify_params(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  void init_list(int, class NeighList *) override;
  double init_one(int, int) override;
  void reinit() override;
  void setup() override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  double single(int, int, int, int, double, double, double, double &) override;
  void *extract(const char *, int &) override;
  double memory_usage() override;

  // Per-contribution tallies (docs/model.md, section 3), accumulated only on steps that compute the
  // global virial while a compute granular/wet/stress or /coordination exists.
  enum Part { NORMAL_CONTACT = 0, CAPILLARY_CONTACT, TANGENTIAL, CAPILLARY_DISTANT, VISCOUS_DISTANT, NPARTS };
  struct Tally {
    double virial[NPARTS][6];   // sum over pairs of F^a r^b, a<=b (xx,yy,zz,xy,xz,yz), this rank
    double contacts;            // pairs in contact (owned-pair weighted, like the virial)
    double bridged_contacts;    // of them, wet pairs (a wet contact always holds a bridge)
    double distant_bridges;     // bridges between separated grains
    double bridge_candidates;   // pairs with 0 < gap <= D0 (bridged or not)
    bigint step;                // timestep of the last accumulation (-1 = never)
  };

  // Energy ledger (law/energy.h): kept on every step while a compute granular/wet/energy
  // exists; the dissipated parts add up from the first run with one (after a run without).
  const granular_wet::EnergyLedger &energy_ledger() const { return ledger; }

  // Clients told about every bridge that breaks and every contact that ends (on the rare steps
  // where a pair changes state; nothing is done when there are none): the computes
  // granular/wet/lifetimes, found at every init.
  struct LifetimeSink {
    // birth and end in time units; weight 1/2 for a pair that two ranks both report
    virtual void pair_ended(bool bridge, double birth, double end, double weight) = 0;

   protected:
    ~LifetimeSink() = default;    // not owned through this interface
  };

  // Forces of local pair (i, j) with state s, without advancing s (single(), computes).
  granular_wet::PairForce evaluate(int i, int j, double r, double gap, granular_wet::PairState &s) const;
  class NeighList *neighbor_list() const { return list; }
  double current_time() const;
  const Tally &tally() const { return tallies; }
  const char *bridge_law_name() const;
  class FixGranularWetState *state_store() const { return store; }
  // What fix granular/wet/wall shares with the grains: pair_coeff's keywords (parsed and checked
  // as pair_coeff does), the material of type t's grains (pair_coeff t t), the scene's law and
  // time order, the half-kicks of the full-step viscous forces (or nullptr), max_overlap, and
  // the energy ledger the walls add to (nullptr while no compute granular/wet/energy exists).
  int parse_coefficients(int narg, char **arg, int first, granular_wet::TypePairCoefficients &c,
                         const char *where, bool stop_at_unknown) const;
  granular_wet::TypePairCoefficients type_coefficients(int type) const;
  granular_wet::BridgeLaw bridge_law() const { return law_in_use; }
  bool is_second_order() const { return second_order; }
  const class FixGranularWetVelocity *half_kicks() const { return velocity; }
  double overlap_limit() const { return max_overlap; }
  granular_wet::EnergyLedger *ledger_in_use() { return ledger_on ? &ledger : nullptr; }

 protected:
  granular_wet::CoefficientTable coeffs;    // pair_coeff as given, per type pair (i <= j)
  granular_wet::PairParams **params;   // mixed, per type pair
  std::vector<double> maxrad;          // largest radius of each type at init
  int max_partners;    // most partners per grain (0: no limit)
  double max_overlap;       // largest overlap allowed, as a fraction of the smaller diameter
  bool second_order;        // time_order 2 (law/kernel.h, fix_granular_wet_velocity.h)

  // The contacts of the list go through the law a block at a time (law/contact_block.h); the
  // pairs wait in `pending`, in the list's order, until their block has run. block_limit:
  // block_capacity, or 1 (pair_style keyword kernel pair: the law one pair at a time).
  struct Pending {
    int i, j;
    int contact;                          // index in the block, or -1 - index in bridges
    granular_wet::PairState *record;      // the stored record to advance (an F::State), or
                                          // nullptr (setup, stateless scene)
    double delx, dely, delz;
  };
  // the bridges between separated grains of the pending pairs: their force, normal and gap
  struct PendingBridge {
    granular_wet::PairForce force;
    granular_wet::Vec3 n;
    double gap;
  };
  struct GrainSum {
    int i = -1;
    granular_wet::Vec3 force, torque;
  };
  std::unique_ptr<granular_wet::ContactBlock> block;
  std::unique_ptr<Pending[]> pending;
  std::unique_ptr<PendingBridge[]> bridges;
  int block_limit;
  // the parameters of every type pair, when they all agree on what the law reads (else nullptr)
  const granular_wet::PairParams *shared_params;

  bool any_wet, any_friction, any_damping, any_viscous, any_tangential_damping, any_rolling;
  bool dashpot_warned;    // check_tangential_dashpot_step() warned in this run
  granular_wet::BridgeLaw law_in_use;    // the capillary law of the scene (pair_style law)
  class FixGranularWetState *store;
  class FixGranularWetVelocity *velocity;    // the half-kicks of the full-step damping, or nullptr
  bool tally_on, ledger_on;
  Tally tallies;
  granular_wet::EnergyLedger ledger;
  std::vector<LifetimeSink *> lifetime_sinks;
  std::vector<class FixGranularWetWall *> walls;    // applied at the end of compute()
  void report_endings(const granular_wet::PairState &before, const granular_wet::PairState &after,
                      double time, double weight) const;
  [[noreturn]] void overlap_too_large(int i, int j, double overlap, double diameter) const;
  [[noreturn]] void non_finite_force(int i) const;
  void check_radii() const;
  void check_viscous_step() const;
  void check_tangential_dashpot_step();
  void find_clients();

  using Kernel = void (PairGranularWet::*)();
  Kernel kernel[2][2][2];    // [evflag][tally][ledger]
  template <class F, bool EVFLAG, bool TALLY, bool LEDGER> void eval();
  template <class F, bool EVFLAG, bool TALLY, bool LEDGER>
  void apply_pending(int npending, GrainSum &grain, double ledger_dt, double time, bool track_lifetimes);
  template <class F> void apply_grain(const GrainSum &grain);
  // The per-grain arrays the law's inputs come from, read once per kernel call (the loop's
  // loads then do not go through atom->, which the compiler cannot keep in registers across
  // the block's stores). kick, spin_kick: the half-kicks of the full-step viscous forces, or
  // nullptr.
  struct GrainArrays {
    double *const *v, *const *omega;
    const double *radius, *rmass;
    double *const *kick, *const *spin_kick;
  };
  GrainArrays grain_arrays() const;
  // The law's inputs for the contact of i and j ((dx, dy, dz) = x_j - x_i and its square) into
  // entry k of a block: eval gathers its contacts this way, and single() runs the same block
  // law on a block of one.
  template <class F>
  static void gather_contact(granular_wet::ContactBlock &, int k, const GrainArrays &, int i, int j,
                             double dx, double dy, double dz, double distance_squared);
  std::unique_ptr<granular_wet::ContactBlock> single_block;    // single()'s block of one
  double approach_speed(int i, int j, const granular_wet::Vec3 &n) const;    // (v_i - v_j).n
  template <class F> double lubrication_speed(int i, int j, const granular_wet::Vec3 &n) const;
  template <class F>
  granular_wet::BridgeInput bridge_input(int i, int j, double gap, const granular_wet::Vec3 &n,
                                         double time) const;
  // The bookkeeping of one pair (energy ledger, lifetime endings, tallies), apart from the
  // kinematics and the law; LEDGER and TALLY select it at compile time.
  template <class F, bool LEDGER>
  void lose_pair(const granular_wet::PairParams &, typename F::State &, int i, int j,
                 double delx, double dely, double delz, double weight, double ledger_dt, double time);
  template <class F, bool LEDGER>
  granular_wet::PairForce distant_bridge(const granular_wet::PairParams &, typename F::State &,
                                         int i, int j, const granular_wet::Vec3 &n, double gap,
                                         double weight, double ledger_dt, double time, bool track_lifetimes);
  template <class F, bool LEDGER>
  void record_contact(const Pending &, int k, const granular_wet::PairForce &, double weight,
                      double ledger_dt, double time, bool track_lifetimes);
  template <class F>
  void tally_pair(const Pending &, const granular_wet::PairForce &, const granular_wet::Vec3 &n,
                  bool in_contact, double weight);
  template <class F>
  double contact_end(const granular_wet::PairParams &, const granular_wet::PairState &, int, int,
                     double) const;
  template <class F>
  void account_pair_lost(const granular_wet::PairParams &, const typename F::State &, int, int,
                         double, double, double, double);
  template <class F> void select_ev_tally();
  template <bool W, bool Fr> void select_damping();
  template <bool W, bool Fr, bool D, bool SO> void select_law();
  template <bool W, bool Fr, bool D, bool SO, bool TD> void select_rolling();
  template <bool W, bool Fr, bool D, bool SO, bool TD, bool RO> void select_bridge_law();

  void allocate();
  void mix_params(int, int);
  void select_features(bool at_init);
  void check_settings(const char *where) const;
  void check_coeffs(const char *where, const granular_wet::TypePairCoefficients &c) const;
  granular_wet::BridgeLaw law_of_restart(int number) const;
  void parse_settings(int narg, char **arg, const char *command, bool in_pair_style);
  void log_law_change(granular_wet::BridgeLaw before) const;
  int restart_version = 0;    // of the restart file whose settings were read last
};

}    // namespace LAMMPS_NS

#endif
#endif
