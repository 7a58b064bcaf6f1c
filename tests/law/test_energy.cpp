// The energy ledger (law/energy.h): bridge potentials against their forces, the tangential
// spring's losses against the friction-loop area and the no-creation rule of Elata-Berryman, and
// the whole balance of a two-grain collision (damped, wet) integrated with velocity Verlet:
// kinetic + stored + dissipated stays put to second order in dt.
#include "check.h"
#include "law/energy.h"

#include <cmath>
#include <initializer_list>

using namespace granular_wet;

namespace {

template <class Law> void potential_is_the_integral_of_the_force(double F0, double V, double Rstar)
{
  const double c = Law::decay(V, Rstar), D0 = std::cbrt(V);
  CHECK_NEAR(Law::potential(F0, 0.0, c), 0.0, 0.0, 1e-15 * F0 * D0);
  CHECK_NEAR(bridge_energy<Law>(F0, D0, c, D0), 0.0, 0.0, 1e-15 * F0 * D0);
  // Simpson's rule of the force from 0 to h, and the derivative back
  for (double hr : {0.01, 0.2, 0.5, 1.0}) {
    const double h = hr * D0;
    const int n = 2000;
    double sum = Law::force(F0, 0.0, c) + Law::force(F0, h, c);
    for (int k = 1; k < n; ++k) sum += (k % 2 ? 4.0 : 2.0) * Law::force(F0, h * k / n, c);
    CHECK_NEAR(Law::potential(F0, h, c), sum * h / (3.0 * n), 1e-9, 0.0);
    const double e = 1e-6 * D0;
    CHECK_NEAR((Law::potential(F0, h + e, c) - Law::potential(F0, h - e, c)) / (2 * e),
               Law::force(F0, h, c), 1e-6, 0.0);
  }
  // continuous through contact, slope F0 inside it; negative below D0
  const double tiny = 1e-12 * D0;
  CHECK_NEAR(bridge_energy<Law>(F0, -tiny, c, D0), bridge_energy<Law>(F0, tiny, c, D0), 1e-9, 0.0);
  CHECK_NEAR(bridge_energy<Law>(F0, -0.01 * D0, c, D0) - bridge_energy<Law>(F0, 0.0, c, D0),
             -0.01 * D0 * F0, 1e-12, 0.0);
  CHECK(bridge_energy<Law>(F0, 0.5 * D0, c, D0) < 0.0);
}

// 1D tangential cycling at fixed normal force (constant K_N): an elastic-perfectly-plastic
// spring whose loop, amplitude A beyond the slip displacement u_s = mu F / K_T, has area
// 4 mu F (A - u_s) per cycle. Returns sliding loss per cycle; *stiffness gets the other channel.
double friction_loop(double amplitude_ratio, double *stiffness, double *stored_end)
{
  const double K = 1e4, ratio = 0.8, mu = 0.3, F = 10.0, KT = ratio * K;
  const double us = mu * F / KT, A = amplitude_ratio * us;
  const int steps = 4000;    // per cycle
  const double dt = 1.0 / steps, omega = 2 * M_PI;
  const Vec3 n{0, 0, 1};
  Vec3 f;
  double sliding = 0.0, stiff = 0.0;
  for (int cycle = 0; cycle < 3; ++cycle) {
    double slide_cycle = 0.0;
    for (int k = 0; k < steps; ++k) {
      const double t = (cycle * steps + k + 0.5) * dt;
      const Vec3 v{A * omega * std::cos(omega * t), 0, 0};    // u = A sin(omega t)
      TangentialLosses l;
      f = tangential_force(f, n, v, 0.0, dt, ratio, K, K, F, mu, &l).force;
      slide_cycle += l.sliding;
      stiff += l.stiffness;
    }
    sliding = slide_cycle;    // the last (steady) cycle
  }
  *stiffness = stiff;
  *stored_end = tangential_elastic_energy(f, KT);
  (void) F;
  return sliding / (4 * mu * F * (A - us));
}

// Head-on collision of two equal grains along x (R 0.5, m 1), velocity Verlet with the force
// evaluated at the half-step velocity as in LAMMPS, with the same ledger calls as the adapter
// (contact, bridge, and the rupture when the bridge is found broken). Returns
// |(K + stored + dissipated)_end - K_start| / dissipated.
template <class F> double collision_balance(double steps_per_contact, double *dissipated)
{
  PairParams p;
  p.effective_modulus = 1.0e6;
  p.stiffness_ratio = 0.8;
  p.damping = F::wet ? 0.2 : 0.5;    // wet: lively enough to escape the bridge
  if constexpr (F::wet) {
    p.tension_cos = 0.005 / (4.0 * pi * 0.25);    // F0 = 0.005
    p.volume = 1e-3;
    p.rupture_distance = 0.1;
  }
  const double R = 0.5, m = 1.0, v0 = 0.1;
  const double tc = 2.87 * std::pow(0.25 / (0.25 * 1e12 * v0), 0.2);
  const double dt = tc / steps_per_contact;
  double xi = 0.0, xj = 2 * R + 3 * v0 * dt, vi = 0.5 * v0, vj = -0.5 * v0, fi = 0.0;
  const double k0 = 0.5 * m * (vi * vi + vj * vj);
  PairState s;
  EnergyLedger e;
  bool left = false;
  for (int k = 0; k < 200000 && !left; ++k) {
    // the full-step estimate of (v_i - v_j): the pair style's, with the force of the step before
    const double correction = F::full_step_damping ? dt * fi / m : 0.0;
    vi += 0.5 * dt * fi / m;
    vj -= 0.5 * dt * fi / m;
    xi += dt * vi;
    xj += dt * vj;
    const double gap = xj - xi - 2 * R;
    e.clear_stored();
    fi = 0.0;
    const Category cat = classify<F>(p, gap, s);
    const bool had_bridge = s.bridge != 0.0;
    if (cat == Category::Contact) {
      ContactInput in{{1, 0, 0}, gap, R, R, 0.5 * m, {vi - vj, 0, 0}, {}, {}, dt, 0.0, {correction, 0, 0}, dt};
      TangentialLosses losses;
      const PairForce pf = contact<F>(p, in, s, &losses);
      account_contact<F>(e, p, pf, s, losses, gap, R, R, vi - vj, !had_bridge && s.bridge != 0.0, dt, 1.0,
                         vi - vj + correction);
      fi = pf.normal();
    } else if (cat == Category::Bridge) {
      const double spring = stored_spring_energy(p, s);
      if (s.contact != 0.0) e.viscous += contact_end_viscous<F>(p, 0.5 * m, s.normal_stiffness, vi - vj, dt);
      const PairForce pf = bridge<F>(p, BridgeInput{gap, R, R, 0.0}, s);
      account_bridge<F>(e, p, pf, gap, R, R, vi - vj, spring, !had_bridge && s.bridge != 0.0, dt, 1.0);
      fi = pf.normal();
    } else {
      if (had_bridge) e.bridge += rupture_loss<F>(p, gap, (vj - vi) * dt, R, R);
      if (s.contact != 0.0) e.viscous += contact_end_viscous<F>(p, 0.5 * m, s.normal_stiffness, vi - vj, dt);
      separate(s);
      left = gap > 0.2;
    }
    vi += 0.5 * dt * fi / m;
    vj -= 0.5 * dt * fi / m;
  }
  CHECK(left);
  const double k1 = 0.5 * m * (vi * vi + vj * vj);
  *dissipated = e.dissipated();
  return std::fabs(k1 + e.stored() + e.dissipated() - k0) / e.dissipated();
}

}    // namespace

int main()
{
  for (double Rstar : {0.25, 0.4})
    for (double V : {1e-4, 1e-3, 8e-3}) {
      potential_is_the_integral_of_the_force<MaugisDiameter>(1.3, V, Rstar);
      potential_is_the_integral_of_the_force<MaugisRadius>(1.3, V, Rstar);
      potential_is_the_integral_of_the_force<Willett>(1.3, V, Rstar);
    }
  // With hysteresis a form-and-break cycle dissipates the whole integral of the force: for the
  // paper's law, F0 (sqrt(D0^2 + c) - sqrt(c) - D0) is worked out by hand below
  {
    const double F0 = 1.0, V = 1e-3, Rstar = 0.25, D0 = 0.1, c = V / (2 * pi * Rstar);
    CHECK_NEAR(-bridge_energy<MaugisDiameter>(F0, 0.0, c, D0),
               F0 * (D0 - std::sqrt(D0 * D0 + c) + std::sqrt(c)), 1e-12, 0.0);
  }

  // friction loop: the ledger's sliding loss is the loop area; nothing slides below u_s
  {
    double stiff, stored;
    CHECK_NEAR(friction_loop(3.0, &stiff, &stored), 1.0, 2e-3, 0.0);
    CHECK_NEAR(stiff, 0.0, 0.0, 1e-14);    // K_N constant: no stiffness channel
    CHECK_NEAR(friction_loop(0.9, &stiff, &stored), 0.0, 0.0, 1e-6);    // (A - u_s < 0: ratio 0)
  }

  // Elata-Berryman: load the normal contact, then unload it, with the tangential spring held
  // (no tangential motion, no work): the spring ends with less energy, never more, and the
  // stiffness channel holds exactly the difference
  {
    const double ratio = 0.8, mu = 10.0;
    Vec3 f{0.3, 0, 0};
    const Vec3 n{0, 0, 1};
    double K = 100.0, loss = 0.0;
    const double start = tangential_elastic_energy(f, ratio * K);
    for (double Knew : {150.0, 220.0, 300.0, 180.0, 90.0, 40.0, 100.0}) {
      TangentialLosses l;
      f = tangential_force(f, n, Vec3{}, 0.0, 1e-3, ratio, Knew, K, 1e3, mu, &l).force;
      CHECK(l.stiffness >= 0.0);
      CHECK_NEAR(l.sliding, 0.0, 0.0, 1e-18);
      loss += l.stiffness;
      K = Knew;
    }
    const double end = tangential_elastic_energy(f, ratio * K);
    CHECK(end < start);
    CHECK_NEAR(start - end, loss, 1e-12, 0.0);
  }

  // two-grain collisions: the balance error falls as dt^2 (the decks take ~50 steps per contact)
  {
    double d1, d2;
    using Dry = Features<false, true, true>;
    const double e1 = collision_balance<Dry>(25, &d1), e2 = collision_balance<Dry>(50, &d2);
    CHECK(e2 < 2e-3);
    CHECK(e1 / e2 > 3.0);
    CHECK_NEAR(d1, d2, 0.02, 0.0);
    using Wet = Features<true, true, true>;
    const double w1 = collision_balance<Wet>(25, &d1), w2 = collision_balance<Wet>(50, &d2);
    std::printf("balance error dry %.3g %.3g wet %.3g %.3g\n", e1, e2, w1, w2);
    CHECK(w2 < 2e-3);
    CHECK(w1 / w2 > 3.0);
    CHECK_NEAR(d1, d2, 0.02, 0.0);
    // the same with the full-step damping (the pair style's default)
    using DryFull = Features<false, true, true, MaugisRadius, true>;
    using WetFull = Features<true, true, true, MaugisRadius, true>;
    const double f1 = collision_balance<DryFull>(25, &d1), f2 = collision_balance<DryFull>(50, &d2);
    const double g1 = collision_balance<WetFull>(25, &d1), g2 = collision_balance<WetFull>(50, &d2);
    std::printf("full step: balance error dry %.3g %.3g wet %.3g %.3g\n", f1, f2, g1, g2);
    CHECK(f2 < 2e-3 && g2 < 2e-3);
    CHECK(f1 / f2 > 3.0 && g1 / g2 > 3.0);
    CHECK_NEAR(d1, d2, 0.02, 0.0);
  }
  return check::report("test_energy");
}
