// Normal viscous damping (law/damping.h) and a direct integration of a two-sphere Hertz
// collision through contact(); plus every Features combination of the kernel instantiated.
#include "check.h"
#include "law/damping.h"
#include "law/kernel.h"

#include <cmath>
#include <cstdio>
#include <initializer_list>

using namespace granular_wet;

namespace {

// Head-on collision of two equal spheres (R = 0.5, m = 1) along x, integrated with the
// velocity-Verlet scheme of LAMMPS (force evaluated with the half-step velocity), with
// steps_per_contact steps per Hertz contact duration; full_step: the viscous force gets the
// full-step estimate v(n - 1/2) + dt/2 f(n - 1)/m, as the pair style gives it by default.
// Returns the normal restitution coefficient (and the contact time, the peak overlap).
double restitution(double zeta, double v0, double *contact_time = nullptr, double steps_per_contact = 4000,
                   bool full_step = false, double *peak_overlap = nullptr)
{
  PairParams p;
  p.effective_modulus = 1.0e6;
  p.stiffness_ratio = 1.4 / 1.7;
  p.damping = zeta;
  const double R = 0.5, m = 1.0, mstar = 0.5, Rstar = 0.25;
  // Hertz contact duration 2.87 (m*^2 / (R* E*^2 v0))^(1/5); 4000 steps per contact at least
  const double tc = 2.87 * std::pow(mstar * mstar / (Rstar * 1e12 * v0), 0.2);
  const double dt = tc / steps_per_contact;
  double xi = 0.0, xj = 2 * R + 5 * v0 * dt, vi = 0.5 * v0, vj = -0.5 * v0;
  double fi = 0.0;    // force on i along x (n = +x from i to j)
  bool touched = false;
  double t_in = 0.0, t = 0.0;
  PairState s;
  double peak = 0.0;
  for (int k = 0; k < 1000000; ++k) {
    // (v_i - v_j)(n) - (v_i - v_j)(n - 1/2) estimated with the force of the step before
    const Vec3 correction{full_step ? dt * fi / m : 0.0, 0.0, 0.0};
    vi += 0.5 * dt * fi / m;
    vj -= 0.5 * dt * fi / m;
    xi += dt * vi;
    xj += dt * vj;
    t += dt;
    const double gap = xj - xi - 2 * R;
    fi = 0.0;
    if (gap <= 0.0) {
      if (!touched) t_in = t;
      touched = true;
      peak = std::fmax(peak, -gap);
      const ContactInput in{{1, 0, 0}, gap, R, R, mstar, {vi - vj, 0, 0}, {}, {}, dt, t, correction, dt};
      fi = full_step ? contact<Features<false, false, true, MaugisRadius, true>>(p, in, s).normal()
                     : contact<Features<false, false, true>>(p, in, s).normal();
    } else if (touched) {
      separate(s);
      if (contact_time) *contact_time = t - t_in;
      if (peak_overlap) *peak_overlap = peak;
      return (vj - vi) / v0;
    }
    vi += 0.5 * dt * fi / m;
    vj -= 0.5 * dt * fi / m;
  }
  return -1.0;
}

// --- every Features combination --------------------------------------------------------------
template <bool W, bool Fr, bool D, class L> void one_combination()
{
  using F = Features<W, Fr, D, L>;
  PairParams p;
  p.effective_modulus = 1e5;
  p.stiffness_ratio = 0.8;
  p.friction = 0.5;
  p.damping = 0.25;
  p.tension_cos = 0.1;
  p.volume = 1e-3;
  p.rupture_distance = 0.1;
  const double d = 1e-3, Rstar = 0.25, mstar = 0.5, vn = 0.02, vt = 0.5, dt = 1e-4;
  PairState s;
  const ContactInput in{{0, 0, 1}, -d, 0.5, 0.5, mstar, {vt, 0, vn}, {}, {}, dt, 1.0};
  const PairForce f = contact<F>(p, in, s);
  const double Fe = (4.0 / 3.0) * 1e5 * std::sqrt(Rstar) * std::pow(d, 1.5);
  const double KN = 2.0 * 1e5 * std::sqrt(Rstar * d);
  CHECK(f.category == Category::Contact);
  CHECK_NEAR(f.elastic, Fe, 1e-13, 0.0);
  CHECK_NEAR(f.viscous, D ? 2.0 * 0.25 * std::sqrt(mstar * KN) * vn : 0.0, 1e-13, 0.0);
  CHECK_NEAR(f.capillary, W ? pi * 0.1 * 1.0 : 0.0, 1e-13, 0.0);
  CHECK_NEAR(f.tangential.x, Fr ? -0.8 * KN * vt * dt : 0.0, 1e-13, 0.0);
  CHECK(f.tangential.y == 0.0 && f.tangential.z == 0.0);
  CHECK_NEAR(f.lever_i, Fr ? 0.5 * (1.0 - d) : 0.0, 1e-14, 0.0);
  CHECK(s.contact == 1.0 && s.contact_birth == 1.0);
  CHECK(s.bridge == (W ? 1.0 : 0.0));
  CHECK(F::stateful == (W || Fr));
  // the bridge branch and the classification compile and obey the feature set too
  CHECK((classify<F>(p, 0.05, s) == Category::Bridge) == W);
  const PairForce b = bridge<F>(p, BridgeInput{0.05, 0.5, 0.5, 2.0}, s);
  const double c = L::decay(p.volume, Rstar);
  CHECK_NEAR(b.capillary, W ? L::force(pi * 0.1, 0.05, c) : 0.0, 1e-14, 0.0);
  CHECK(s.contact == 0.0);
}

template <class L> void all_for_law()
{
  one_combination<false, false, false, L>();
  one_combination<false, false, true, L>();
  one_combination<false, true, false, L>();
  one_combination<false, true, true, L>();
  one_combination<true, false, false, L>();
  one_combination<true, false, true, L>();
  one_combination<true, true, false, L>();
  one_combination<true, true, true, L>();
}

}    // namespace

int main()
{
  // --- F_v = 2 zeta sqrt(m* K_N) v ------------------------------------------------------------
  CHECK_NEAR(viscous_normal_force(0.5, 2.0, 8.0, 3.0), 2.0 * 0.5 * 4.0 * 3.0, 1e-15, 0.0);
  CHECK_NEAR(viscous_normal_force(0.3, 1e-9, 250.0, -0.2), -2.0 * 0.3 * 5e-4 * 0.2, 1e-14, 0.0);
  CHECK(viscous_normal_force(0.0, 1.0, 1.0, 1.0) == 0.0);
  {
    // in contact(): sign convention, approach (v_i - v_j).n > 0 is resisted
    PairParams p;
    p.effective_modulus = 1e6;
    p.damping = 0.4;
    const double d = 2e-3, KN = 2.0 * 1e6 * std::sqrt(0.25 * d);
    PairState s;
    const Vec3 n{0, 1, 0};
    PairForce f = contact<Features<false, false, true>>(
        p, ContactInput{n, -d, 0.5, 0.5, 0.3, {0.1, 0.7, 0.0}, {}, {}, 1e-4, 0}, s);
    CHECK_NEAR(f.viscous, 2.0 * 0.4 * std::sqrt(0.3 * KN) * 0.7, 1e-13, 0.0);
    CHECK(f.normal() < -f.elastic);    // pushes i away from j harder than elasticity alone
    f = contact<Features<false, false, true>>(
        p, ContactInput{n, -d, 0.5, 0.5, 0.3, {0.0, -0.7, 0.0}, {}, {}, 1e-4, 0}, s);
    CHECK(f.viscous < 0.0);    // receding: not clipped, a small viscous pull
    // undamped features: no viscous force even with zeta > 0
    f = contact<Features<false, false, false>>(
        p, ContactInput{n, -d, 0.5, 0.5, 0.3, {0.0, 0.7, 0.0}, {}, {}, 1e-4, 0}, s);
    CHECK(f.viscous == 0.0);
  }

  // --- collisions -------------------------------------------------------------------------
  {
    double tc1 = 0.0, tc2 = 0.0;
    const double e0a = restitution(0.0, 0.1, &tc1);
    const double e0b = restitution(0.0, 1.0, &tc2);
    CHECK_NEAR(e0a, 1.0, 0.0, 1e-3);
    CHECK_NEAR(e0b, 1.0, 0.0, 1e-3);
    // Hertz contact time ~ v^(-1/5): ratio 10^(1/5) between the two speeds
    CHECK_NEAR(tc1 / tc2, std::pow(10.0, 0.2), 2e-3, 0.0);
    // absolute value: 2.87 (m*^2/(R* E*^2 v))^(1/5) for the elastic collision (within 1%)
    CHECK_NEAR(tc2, 2.87 * std::pow(0.25 / (0.25 * 1e12 * 1.0), 0.2), 1e-2, 0.0);

    const double ea = restitution(0.3, 0.1), eb = restitution(0.3, 1.0);
    CHECK(ea > 0.0 && ea < 0.9);
    CHECK_NEAR(ea, eb, 1e-2, 0.0);    // speed independent (sqrt(K_N) ~ overlap^(1/4))
    const double ec = restitution(0.1, 0.5), ed = restitution(0.6, 0.5);
    CHECK(ec > ea && ea > ed && ed >= 0.0);    // more damping, less restitution
  }

  // --- order in dt: the half-step damping is first order, the full-step one second ----------
  // (reference: the full-step scheme at 40 000 steps per contact; the decks take ~50)
  for (double zeta : {0.3, 0.8}) {
    double peak_ref = 0.0, peak[2][3], error[2][3];
    const double e_ref = restitution(zeta, 0.1, nullptr, 40000, true, &peak_ref);
    const double steps[3] = {25, 50, 100};
    for (int full = 0; full < 2; ++full)
      for (int k = 0; k < 3; ++k) {
        error[full][k] = std::fabs(restitution(zeta, 0.1, nullptr, steps[k], full == 1, &peak[full][k]) - e_ref);
        peak[full][k] = std::fabs(peak[full][k] / peak_ref - 1.0);
      }
    std::printf("zeta %g, restitution error at 25, 50, 100 steps: half step %.3g %.3g %.3g, full step "
                "%.3g %.3g %.3g; peak overlap: half step %.3g %.3g %.3g, full step %.3g %.3g %.3g\n", zeta,
                error[0][0], error[0][1], error[0][2], error[1][0], error[1][1], error[1][2],
                peak[0][0], peak[0][1], peak[0][2], peak[1][0], peak[1][1], peak[1][2]);
    for (int k = 0; k < 2; ++k) CHECK(error[1][k] / error[1][k + 1] > 3.2);    // second order
    if (zeta == 0.8)
      for (int k = 0; k < 2; ++k) CHECK_NEAR(error[0][k] / error[0][k + 1], 2.0, 0.3, 0.0);    // first
    for (int k = 1; k < 3; ++k) {
      CHECK(error[1][k] < 0.6 * error[0][k]);
      CHECK(peak[1][k] < 0.15 * peak[0][k]);
    }
    // the reference converged: half of its step changes e far less than the errors above
    CHECK_NEAR(restitution(zeta, 0.1, nullptr, 80000, true), e_ref, 0.0, 1e-3 * error[1][2]);
  }
  // the averaged coefficient: its series inside a contact, the integral at its ends
  CHECK_NEAR(step_averaged_damping_factor(1.0, 0.4),
             (std::pow(1.2, 1.25) - std::pow(0.8, 1.25)) / (1.25 * 0.4), 1e-15, 0.0);
  CHECK_NEAR(step_averaged_damping_factor(1.0, 0.009999), 1.0 - 0.009999 * 0.009999 / 128.0, 1e-13, 0.0);
  CHECK_NEAR(step_averaged_damping_factor(1.0, 0.010001),
             (std::pow(1.0050005, 1.25) - std::pow(0.9949995, 1.25)) / (1.25 * 0.010001), 1e-12, 0.0);
  // touch within the step: from zero overlap up to overlap + step/2
  CHECK_NEAR(step_averaged_damping_factor(0.3, 0.5), std::pow(0.55, 1.25) / (1.25 * 0.5 * std::pow(0.3, 0.25)),
             1e-14, 0.0);
  CHECK(step_averaged_damping_factor(0.0, 0.1) == 0.0 && step_averaged_damping_factor(0.2, 0.0) == 1.0);

  // --- all 24 kernels ---------------------------------------------------------------------
  all_for_law<MaugisDiameter>();
  all_for_law<MaugisRadius>();
  all_for_law<Willett>();

  return check::report("damping");
}
