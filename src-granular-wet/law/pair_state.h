// GRANULAR-WET: the state one grain pair carries from step to step.
//
// Stored from the point of view of the pair (i, j): vectors are forces ON i. When the record is
// handed to the partner j it becomes swapped(record): vectors flip, scalars and flags do not.
// The record is all-double and trivially copyable so the LAMMPS adapter can move it through
// communication buffers as plain doubles.
#pragma once

#include "vec3.h"

#include <cstring>
#include <type_traits>

namespace granular_wet {

struct PairState {
  Vec3 tangential_force;            // elastic tangential force on i, in the current tangent plane
  double normal_stiffness = 0;      // last K_N, for the Elata-Berryman rescale (mindlin.h)
  double bridge = 0;                // exactly 0 or 1: a capillary bridge exists
  double contact = 0;               // exactly 0 or 1: the grains touched at the last update
  double bridge_birth = 0;          // time at which the bridge formed
  double contact_birth = 0;         // time at which the current contact began

  bool empty() const { return bridge == 0.0 && contact == 0.0; }
};

static_assert(std::is_trivially_copyable_v<PairState>, "PairState is copied as raw doubles");
static_assert(sizeof(PairState) % sizeof(double) == 0, "PairState must be all-double");

constexpr int pair_state_size = sizeof(PairState) / sizeof(double);

// The springs of the rolling and twisting resistance (law/rolling.h), moments ON i.
struct RotationalState {
  Vec3 rolling;         // the rolling spring's moment, in the tangent plane
  double twisting = 0;  // the twisting spring's moment along n
};

// The record of a scene with rolling resistance (pair_coeff ... rolling): the store's records
// are then this longer one (fix_granular_wet_state.h); scenes without it keep PairState's size.
struct RollingPairState : PairState {
  RotationalState rotation;
};

static_assert(std::is_trivially_copyable_v<RollingPairState>, "RollingPairState is copied as raw doubles");
static_assert(sizeof(RollingPairState) % sizeof(double) == 0, "RollingPairState must be all-double");

constexpr int rolling_pair_state_size = sizeof(RollingPairState) / sizeof(double);

// The record as the partner j sees it (the one swap rule: fix_granular_wet_state hands records
// over with it). The moments on j are the opposite ones: the rolling spring's vector flips; the
// twisting spring's value along n stays, as n flips too.
inline PairState swapped(const PairState &s)
{
  PairState out = s;
  out.tangential_force = -s.tangential_force;
  return out;
}

inline RollingPairState swapped(const RollingPairState &s)
{
  RollingPairState out = s;
  out.tangential_force = -s.tangential_force;
  out.rotation.rolling = -s.rotation.rolling;
  return out;
}

// swapped() on a record of n doubles (pair_state_size or rolling_pair_state_size) at from, into to
inline void swap_record(const double *from, double *to, int n)
{
  if (n == rolling_pair_state_size) {
    RollingPairState s;
    std::memcpy(static_cast<void *>(&s), from, sizeof s);
    s = swapped(s);
    std::memcpy(to, &s, sizeof s);
  } else {
    PairState s;
    std::memcpy(static_cast<void *>(&s), from, sizeof s);
    s = swapped(s);
    std::memcpy(to, &s, sizeof s);
  }
}

}    // namespace granular_wet
