// GRANULAR-WET: a spring and a dashpot in parallel, in series with a Coulomb slider: the
// tangential contact with its dashpot (law/mindlin.h) and the rolling and twisting moments
// (law/rolling.h). The spring's value is a vector ("force" here; a moment for rolling).
//
// One update, from `turned` (the stored spring carried to this step: turned with the pair,
// rescaled) and `loaded` (turned plus this step's increment, -k dt rate). The dashpot gives
// `viscous` = -gamma u. While |loaded + viscous| <= bound the element sticks and takes the whole
// rate: felt = loaded + viscous, spring = loaded. Beyond it the slider slips and the element
// carries the bound along the trial loaded + viscous; the spring relaxes towards that value
// over the step (implicit Euler of gamma dxi/dt = F - k xi):
//   spring = F + gamma / (gamma + k dt) (turned - F),
// continuous with sticking at the bound and the plain cap without a dashpot; the spring stays
// within max(bound, |turned|) (|turned| exceeds the bound only where the bound fell faster than
// the rescale of the spring, on unloading) and the value felt within the bound. The value felt is then the bound applied to spring + viscous, from the NEW spring, so
// that it is a function of the stored spring: an evaluation without advancing (dt = 0, the
// setup after a restart) gets the value the run had. For that, the part of spring + viscous
// across the trial is dropped from the spring: none when the spring and the dashpot see the
// same rate; a second-order remainder when the dashpot sees the full-step rate.
// (LAMMPS GRANULAR and MercuryDPM store F - viscous as the spring instead: at the onset of an
// over-damped slip, gamma |u| > bound, it lies beyond the bound and along the slip, energy the
// contact gains without work and gives back as a push along the slip when it stops.)
#pragma once

#include "vec3.h"

#include <cmath>

namespace granular_wet {

// Step 4 of the tangential update (law/mindlin.h): f clipped to |f| <= friction *
// elastic_normal_force; *sliding tells whether it was.
inline Vec3 coulomb_limit(Vec3 f, double friction, double elastic_normal_force, bool *sliding)
{
  const double bound = friction * elastic_normal_force;
  const double f2 = dot(f, f);
  if (f2 <= bound * bound) {
    *sliding = false;
    return f;
  }
  *sliding = true;
  if (f2 == 0.0) return f;
  return (bound / std::sqrt(f2)) * f;
}

struct SliderResult {
  Vec3 felt;       // spring + dashpot, within the bound
  Vec3 spring;     // the new stored spring
  bool slipping;   // the bound was active
};

// k_dt: the spring's stiffness times the step (or its integral over the step); gamma >= 0 the
// dashpot's coefficient, rate the velocity it acts on.
inline SliderResult slider_update(Vec3 turned, Vec3 loaded, double gamma, Vec3 rate, double bound,
                                  double k_dt, double dt)
{
  SliderResult r;
  const Vec3 viscous = (-gamma) * rate;
  r.spring = loaded;
  const Vec3 trial = loaded + viscous;
  const double size2 = dot(trial, trial);
  const bool beyond = dt > 0.0 && size2 > bound * bound;
  if (beyond) {
    const Vec3 along = (1.0 / std::sqrt(size2)) * trial;
    const double total = gamma + k_dt;
    // (written so that a dashpot of zero gives the bound's value)
    const double keep = total > 0.0 ? gamma / total : 0.0;
    const Vec3 cap = bound * along;
    const Vec3 relaxed = cap + keep * (turned - cap);
    r.spring = dot(relaxed + viscous, along) * along - viscous;
  }
  r.felt = coulomb_limit(r.spring + viscous, 1.0, bound, &r.slipping);
  // (the relaxed spring puts spring + viscous on the bound, where the cap may or may not act by
  // rounding: the step slipped)
  r.slipping = r.slipping || beyond;
  return r;
}

// Where one update's work went, beside the spring's own energy change: the dashpot's loss
// gamma |dxi/dt|^2 dt = |felt - spring|^2 dt / gamma (sticking, felt - spring is the dashpot's
// value: gamma |u|^2 dt), and what the dashpot's share of the value felt did beyond it, which is
// the slip's (0 sticking, to rounding). One formula for both, with no select, so that the block
// law vectorises; a dashpot of zero has no share.
struct SliderLosses {
  double dashpot;
  double slip;
};

inline SliderLosses slider_losses(const SliderResult &r, double gamma, Vec3 rate, double dt)
{
  const Vec3 share = r.felt - r.spring;
  // (without a dashpot the share is the rounding of the cap, which must not be divided by ~0)
  const double inverse = gamma > 0.0 ? 1.0 / gamma : 0.0;
  SliderLosses l;
  l.dashpot = dot(share, share) * dt * inverse;
  l.slip = -dt * dot(share, rate) - l.dashpot;
  return l;
}

}    // namespace granular_wet
