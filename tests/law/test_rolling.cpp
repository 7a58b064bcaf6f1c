// Rolling and twisting resistance (law/rolling.h) against analytic cases: the springs load
// linearly below their bounds and hold the bound above them; a pair rolled by a torque below the
// bound comes to rest at the angle T / k_r, above it keeps rolling with the bound's moment; a
// rigidly rotating pair keeps its moments, turned with it; the work on the contact is the
// springs' energy plus the losses; the coefficients from the contact (Marshall's twisting, the
// reduced inertia about the contact point).
#include "check.h"
#include "law/params.h"
#include "law/rolling.h"

#include <cstdio>

using namespace granular_wet;

namespace {

const Vec3 n{1, 0, 0}, t1{0, 1, 0}, t2{0, 0, 1};

double norm(Vec3 v) { return std::sqrt(dot(v, v)); }

RotationalSprings springs(double k, double bound, double gamma = 0.0)
{
  RotationalSprings s;
  s.rolling_stiffness = s.rolling_stiffness_old = k;
  s.rolling_bound = bound;
  s.rolling_damping = gamma;
  s.twisting_stiffness = s.twisting_stiffness_old = 0.5 * k;
  s.twisting_bound = 0.5 * bound;
  s.twisting_damping = 0.5 * gamma;
  return s;
}

// Two equal spheres (moment of inertia I each) at a fixed contact along n, no tangential
// force; an external torque T on i and -T on j about t1, integrated with velocity Verlet (the
// moments from the half-step spins) for `steps` steps. Returns the relative rotation angle about
// t1 at the end, and writes the final relative spin.
double rolled_by_torque(double torque, const RotationalSprings &k, double I, double dt, int steps,
                        double *final_spin)
{
  RotationalState s;
  Vec3 oi, oj, mi;
  double angle = 0.0;
  for (int step = 0; step < steps; ++step) {
    oi = oi + (0.5 * dt / I) * (mi + torque * t1);
    oj = oj + (0.5 * dt / I) * (-1.0 * mi - torque * t1);
    angle += dt * dot(oi - oj, t1);
    // (the normal does not turn: the pair rotates about n only)
    mi = rotational_moments(k, n, oi - oj, (0.5 * dot(oi + oj, n)) * n, dt, s).moment;
    oi = oi + (0.5 * dt / I) * (mi + torque * t1);
    oj = oj + (0.5 * dt / I) * (-1.0 * mi - torque * t1);
  }
  *final_spin = dot(oi - oj, t1);
  return angle;
}

}    // namespace

int main()
{
  // --- coefficients from the contact ------------------------------------------------------
  CHECK_NEAR(rolling_stiffness(3.0, 0.25), 3.0 / 16.0, 1e-15, 0.0);
  // the twisting bound: mu p(rho) rho integrated over the Hertz pressure of the contact disc
  {
    const double mu = 0.4, a = 0.03, F = 2.5;
    const int n = 20000;
    double moment = 0.0;    // midpoint rule in rho
    for (int k = 0; k < n; k++) {
      const double rho = (k + 0.5) * a / n;
      const double pressure = 3.0 * F / (2.0 * pi * a * a) * std::sqrt(1.0 - rho * rho / (a * a));
      moment += mu * pressure * rho * 2.0 * pi * rho * (a / n);
    }
    CHECK_NEAR(twisting_bound(mu, a, F), moment, 1e-6, 0.0);
    CHECK_NEAR(rolling_bound(0.1, 0.25, F), 0.1 * 0.25 * F, 1e-15, 0.0);
  }
  {
    const double E = 1e4, Rstar = 0.25, d = 1e-3;
    const double a = contact_radius(2.0 * E * std::sqrt(Rstar * d), E);
    CHECK_NEAR(a, std::sqrt(Rstar * d), 1e-14, 0.0);
    CHECK_NEAR(twisting_stiffness(2.0, a), a * a, 1e-14, 0.0);
  }
  CHECK_NEAR(reduced_rolling_inertia(1.0, 0.5, 1.0, 0.5), 0.5 * 1.4 * 0.25, 1e-15, 0.0);
  CHECK_NEAR(reduced_rolling_inertia(2.0, 1.0, 1e12, 1.0), 2.8, 1e-9, 0.0);

  // --- quasi-static rolling and twisting at a set rate ---------------------------------------
  {
    const double k = 2.0, bound = 1e-3, dt = 1e-4, w = 0.1;
    const RotationalSprings ks = springs(k, bound);
    RotationalState s;
    RotationalLosses losses;
    double work = 0.0;
    Vec3 before;
    const Vec3 spin = w * t1 + 0.5 * w * n;    // rolling about t1, twisting about n
    int first_slip = -1;
    int first_twist_slip = -1;
    for (int step = 1; step <= 150; ++step) {
      const RotationalResult r = rotational_moments(ks, n, spin, Vec3{}, dt, s, &losses);
      work += -0.5 * dt * dot(before + r.moment, spin);
      before = r.moment;
      if (step <= 40) {
        // below the bounds: M_r = -k w t dt, M_tw = -(k/2)(w/2) t dt, springs only
        CHECK(!r.rolling_slips && !r.twisting_slips);
        CHECK_NEAR(dot(r.moment, t1), -k * w * step * dt, 1e-12, 0.0);
        CHECK_NEAR(dot(r.moment, n), -0.5 * k * 0.5 * w * step * dt, 1e-12, 0.0);
      }
      if (r.rolling_slips && first_slip < 0) first_slip = step;
      if (r.twisting_slips && first_twist_slip < 0) first_twist_slip = step;
    }
    // the rolling bound is reached at k w t = bound (step 50), the twisting one at
    // (k/2)(w/2) t = bound/2 (step 100); then the moments hold the bounds
    CHECK(first_slip == 51 || first_slip == 50);
    CHECK(first_twist_slip == 101 || first_twist_slip == 100);
    CHECK_NEAR(dot(before, t1), -bound, 1e-12, 0.0);
    CHECK_NEAR(dot(before, n), -0.5 * bound, 1e-12, 0.0);
    CHECK_NEAR(norm(s.rolling), bound, 1e-12, 0.0);
    CHECK_NEAR(s.twisting, -0.5 * bound, 1e-12, 0.0);
    // work = springs' energy + slip losses (no dashpot, no stiffness change)
    const double stored = 0.5 * dot(s.rolling, s.rolling) / k + 0.5 * s.twisting * s.twisting / (0.5 * k);
    CHECK(losses.slip > 0.0 && losses.dashpot == 0.0 && losses.stiffness == 0.0);
    CHECK_NEAR(work, stored + losses.slip, 1e-9, 0.0);
    // reversing: the moments unload along the springs, elastically
    const RotationalResult back = rotational_moments(ks, n, -1.0 * spin, Vec3{}, dt, s, &losses);
    CHECK(!back.rolling_slips && !back.twisting_slips);
    CHECK_NEAR(dot(back.moment, t1), -bound + k * w * dt, 1e-12, 0.0);
  }

  // --- slipping in a generic direction without a dashpot: no dashpot loss (the cap's rounding
  // must not be divided by the zero coefficient); a softening spring scales its moment by
  // k_new / k_old and books that as a stiffness loss >= 0
  {
    RotationalSprings ks = springs(2.0, 1e-3);
    RotationalState s;
    RotationalLosses losses;
    for (int step = 0; step < 200; ++step) {
      const Vec3 spin = 0.1 * std::cos(0.05 * step) * t1 + 0.1 * std::sin(0.05 * step) * t2 + 0.03 * n;
      rotational_moments(ks, n, spin, Vec3{}, 1e-4, s, &losses);
    }
    CHECK(losses.dashpot == 0.0 && losses.slip > 0.0);
    const Vec3 before = s.rolling;
    ks.rolling_stiffness = 0.5 * ks.rolling_stiffness_old;
    RotationalLosses soft;
    rotational_moments(ks, n, Vec3{}, Vec3{}, 1e-4, s, &soft);
    CHECK_NEAR(norm(s.rolling - 0.5 * before), 0.0, 0.0, 1e-12 * norm(before));
    // |M|^2/(2 k): before 1/(2 k_old) |M|^2, after (|M|/2)^2 / k_old = half of it: the other half lost
    CHECK_NEAR(soft.stiffness, 0.25 * dot(before, before) / ks.rolling_stiffness_old, 1e-12, 0.0);
  }

  // --- a pair rolled by a torque -----------------------------------------------------------
  {
    const double k = 2.0, bound = 1e-3, I = 0.1, Ir = 0.5 * I;    // I* of the relative rotation
    const double gamma = 2.0 * 0.5 * std::sqrt(Ir * k);             // half the critical damping
    const double period = 2.0 * pi * std::sqrt(Ir / k), dt = period / 200.0;
    const RotationalSprings ks = springs(k, bound, gamma);
    double spin = 0.0;
    // below the bound: the springs come to rest where the moment balances the torque
    const double angle = rolled_by_torque(0.5 * bound, ks, I, dt, 4000, &spin);
    CHECK_NEAR(angle, 0.5 * bound / k, 1e-3, 0.0);
    CHECK(std::fabs(spin) < 1e-6 * bound / (k * period));
    // above it: the moment holds the bound and the pair keeps rolling, the relative spin growing
    // as (T - bound) / I* per unit time
    double spin1 = 0.0, spin2 = 0.0;
    rolled_by_torque(2.0 * bound, ks, I, dt, 2000, &spin1);
    rolled_by_torque(2.0 * bound, ks, I, dt, 4000, &spin2);
    CHECK_NEAR((spin2 - spin1) / (2000 * dt), 2.0 * (2.0 * bound - bound) / I, 1e-3, 0.0);
  }

  // --- a rigidly rotating pair keeps its moments, turned with it ---------------------------
  {
    const double k = 2.0, bound = 1.0, dt = 1e-3;
    const RotationalSprings ks = springs(k, bound);
    RotationalState s;
    rotational_moments(ks, n, 0.2 * t1 + 0.1 * t2 + 0.3 * n, Vec3{}, 1.0, s);    // load the springs
    const Vec3 rolling = s.rolling;
    const double twisting = s.twisting;
    // the pair and both grains turn at Omega about t2: omega_i = omega_j, the normal turns
    const double rate = 0.7;
    const Vec3 omega = rate * t2;
    Vec3 normal = n, m;
    const int steps = 1000;
    for (int step = 0; step < steps; ++step) {
      const double angle = rate * dt * (step + 1);
      normal = Vec3{std::cos(angle), std::sin(angle), 0.0};
      m = rotational_moments(ks, normal, Vec3{}, omega, dt, s).moment;
    }
    // the rolling spring turned about t2 by the same angle
    const double angle = rate * dt * steps;
    const Vec3 turned{rolling.x * std::cos(angle) - rolling.y * std::sin(angle),
                      rolling.x * std::sin(angle) + rolling.y * std::cos(angle), rolling.z};
    CHECK_NEAR(norm(s.rolling - turned), 0.0, 0.0, 1e-5 * norm(rolling));
    CHECK_NEAR(norm(s.rolling), norm(rolling), 1e-12, 0.0);
    CHECK_NEAR(s.twisting, twisting, 1e-12, 0.0);
    CHECK_NEAR(norm(m - (s.rolling + s.twisting * normal)), 0.0, 0.0, 1e-12);
  }

  // --- no bound, no moment; dt = 0 does not advance ----------------------------------------
  {
    RotationalState s;
    const RotationalResult r = rotational_moments(springs(2.0, 0.0), n, 0.3 * t1 + 0.2 * n, Vec3{}, 1e-3, s);
    CHECK(norm(r.moment) == 0.0 && norm(s.rolling) == 0.0 && s.twisting == 0.0);
    RotationalState q;
    rotational_moments(springs(2.0, 1.0, 0.1), n, 0.3 * t1 + 0.2 * n, Vec3{}, 1e-2, q);
    const RotationalState kept = q;
    const RotationalResult again = rotational_moments(springs(2.0, 1.0, 0.1), n, 0.3 * t1 + 0.2 * n, Vec3{}, 0.0, q);
    CHECK(norm(q.rolling - kept.rolling) == 0.0 && q.twisting == kept.twisting);
    // (the setup's moment: springs plus dashpots at the given rates)
    CHECK_NEAR(dot(again.moment, t1), dot(kept.rolling, t1) - 0.1 * 0.3, 1e-12, 0.0);
  }
  return check::report("rolling");
}
