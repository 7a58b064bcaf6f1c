// Incremental Mindlin tangential spring with Coulomb bound and Elata-Berryman rescale
// (law/mindlin.h and the friction branch of contact() in law/kernel.h), docs/model.md, section 1.
#include "check.h"
#include "law/damping.h"
#include "law/kernel.h"
#include "law/mindlin.h"

#include <cmath>
#include <cstdio>
#include <initializer_list>

using namespace granular_wet;

namespace {

using Dry = Features<false, true, false>;
using Wet = Features<true, true, false>;

double norm(Vec3 v) { return std::sqrt(dot(v, v)); }

// A generic (not axis-aligned) contact frame: n and two tangent unit vectors.
const Vec3 n{1.0 / 3, 2.0 / 3, 2.0 / 3};
const Vec3 t1{2.0 / 3, 1.0 / 3, -2.0 / 3};
const Vec3 t2{-2.0 / 3, 2.0 / 3, -1.0 / 3};    // n x t1

// Equal spheres a = 1 (R* = 1/4), E* = 1e5, nu = 0.3, mu = 0.3.
constexpr double Estar = 1.0e5, R = 0.5, Rstar = 0.25, mu = 0.3;
const double ratio = (2.0 - 2.0 * 0.3) / (2.0 - 0.3);

PairParams params(double tension_cos = 0.0)
{
  PairParams p;
  p.effective_modulus = Estar;
  p.stiffness_ratio = ratio;
  p.friction = mu;
  if (tension_cos > 0.0) {
    p.tension_cos = tension_cos;
    p.volume = 1e-3;
    p.rupture_distance = 0.1;
  }
  return p;
}

double hertz_force(double d) { return (4.0 / 3.0) * Estar * std::sqrt(Rstar) * std::pow(d, 1.5); }
double hertz_stiffness(double d) { return 2.0 * Estar * std::sqrt(Rstar * d); }

// One step of contact() with centre relative velocity v (no rotation).
template <class F>
PairForce advance(const PairParams &p, PairState &s, double overlap, Vec3 v, double dt)
{
  const ContactInput in{n, -overlap, R, R, 0.25, v, {}, {}, dt, 0.0};
  return contact<F>(p, in, s);
}

// Tangential work on i and the dissipation -W - dE over a path of (overlap, tangential
// displacement) legs; E = |F_T|^2 / (2 K_T) is the stored tangential elastic energy.
struct Path {
  PairParams p = params();
  PairState s;
  double overlap;
  double work = 0.0;
  explicit Path(double d0) : overlap(d0)
  {
    advance<Dry>(p, s, overlap, {}, 0.0);    // open the contact
  }
  double energy() const
  {
    return dot(s.tangential_force, s.tangential_force) / (2.0 * ratio * hertz_stiffness(overlap));
  }
  // move i relative to j by du along t1 in nsteps, overlap going linearly to d_end
  void leg(double du, double d_end, int nsteps)
  {
    const double dt = 1e-6;
    const Vec3 v = (du / (nsteps * dt)) * t1;
    const double d0 = overlap;
    for (int k = 1; k <= nsteps; ++k) {
      const Vec3 before = s.tangential_force;
      overlap = d0 + (d_end - d0) * k / nsteps;
      const PairForce f = advance<Dry>(p, s, overlap, v, dt);
      work += dot(0.5 * (before + f.tangential), dt * v);
    }
  }
};

// A tangential oscillation at a fixed overlap (the normal motion held, friction large): two
// equal spheres (R 0.5, m 1, I 0.4 m R^2) at overlap 1e-3, their contact points slipping at
// 0.05 along y at the start, integrated with velocity Verlet over `duration` (in units of the
// period of the contact's tangential mode) with `steps_per_period` steps per period; the
// tangential dashpot gets the full-step corrections at second order. Returns the slip velocity
// of the contact points at the end, over its start value.
template <class F> double tangential_ringdown(double steps_per_period, double zeta_t, double duration = 3.0)
{
  PairParams p;
  p.effective_modulus = 1.0e6;
  p.stiffness_ratio = 1.4 / 1.7;
  p.friction = 10.0;
  p.tangential_damping = zeta_t;
  const double R = 0.5, m = 1.0, I = 0.4 * m * R * R, d = 1e-3, w0 = 0.05;
  // the mode: K_T against the effective mass m* / (1 + 2 m* R^2 / I) of the contact points
  const double KT = p.stiffness_ratio * 2.0 * p.effective_modulus * std::sqrt(0.25 * d);
  const double period = 2.0 * pi / std::sqrt(KT * (1.0 + 2.0 * 0.5 * R * R / I) / 0.5);
  const double dt = period / steps_per_period;
  const Vec3 n{1, 0, 0};
  Vec3 vi{0, 0.5 * w0, 0}, vj{0, -0.5 * w0, 0}, oi, oj, fi, ti, tj;
  PairState s;
  auto slip = [&]() { return (vi - vj + cross(R * oi + R * oj, n)).y; };
  const int nsteps = static_cast<int>(std::lround(duration * steps_per_period));
  for (int k = 0; k < nsteps; ++k) {
    vi = vi + (0.5 * dt / m) * fi;
    vj = vj - (0.5 * dt / m) * fi;
    oi = oi + (0.5 * dt / I) * ti;
    oj = oj + (0.5 * dt / I) * tj;
    ContactInput in{n, -d, R, R, 0.5 * m, vi - vj, oi, oj, k ? dt : 0.0, 0.0};
    if constexpr (F::full_step_velocity) {
      in.full_step_correction = (dt / m) * fi;
      in.damping_dt = dt;
    }
    if constexpr (F::full_step_spin) {
      in.spin_correction_i = (0.5 * dt / I) * ti;
      in.spin_correction_j = (0.5 * dt / I) * tj;
    }
    const PairForce f = contact<F>(p, in, s);
    fi = f.tangential;    // (the normal force is held by the constraint)
    ti = f.lever_i * cross(n, f.tangential);
    tj = f.lever_j * cross(n, f.tangential);
    vi = vi + (0.5 * dt / m) * fi;
    vj = vj - (0.5 * dt / m) * fi;
    oi = oi + (0.5 * dt / I) * ti;
    oj = oj + (0.5 * dt / I) * tj;
  }
  return slip() / w0;
}

}    // namespace

// An oblique impact of two equal spheres (R 0.5, m 1, moment of inertia 0.4 m R^2), head-on
// speed 0.1 along x and a tangential speed 0.05 along y, undamped, sticking (MU large),
// integrated with velocity Verlet as in LAMMPS (forces from the half-step velocities).
// Returns the tangential velocity of i's contact point relative to j's after the impact, over
// its value before it. F: the kernel's features (first or second order in dt); zeta_t the
// tangential dashpot (F::tangential_damped), which at second order gets the full-step
// corrections of the velocities and the spins from the forces and torques of the step before,
// as the pair style gives them.
template <class F> double tangential_restitution(double steps_per_contact, double zeta_t = 0.0)
{
  PairParams p;
  p.effective_modulus = 1.0e6;
  p.stiffness_ratio = 1.4 / 1.7;
  p.friction = 10.0;
  p.tangential_damping = zeta_t;
  const double R = 0.5, m = 1.0, I = 0.4 * m * R * R, v0 = 0.1, w0 = 0.05;
  const double tc = 2.87 * std::pow(0.25 / (0.25 * 1e12 * v0), 0.2);
  const double dt = tc / steps_per_contact;
  Vec3 xi{0, 0, 0}, xj{2 * R + 0.37 * v0 * dt, 0, 0}, vi{0.5 * v0, 0.5 * w0, 0}, vj{-0.5 * v0, -0.5 * w0, 0};
  Vec3 oi, oj, fi, ti, tj;
  PairState s;
  bool touched = false;
  auto slip = [&](Vec3 n) {    // v_t of the contact points, i relative to j
    const Vec3 vc = vi - vj + cross(R * oi + R * oj, n);
    return vc - dot(vc, n) * n;
  };
  const double before = slip(Vec3{1, 0, 0}).y;
  for (int k = 0; k < 1000000; ++k) {
    vi = vi + (0.5 * dt / m) * fi;
    vj = vj - (0.5 * dt / m) * fi;
    oi = oi + (0.5 * dt / I) * ti;
    oj = oj + (0.5 * dt / I) * tj;
    xi = xi + dt * vi;
    xj = xj + dt * vj;
    const Vec3 d = xj - xi;
    const double r = std::sqrt(dot(d, d));
    const Vec3 n = (1.0 / r) * d;
    const Vec3 f_before = fi, ti_before = ti, tj_before = tj;
    fi = ti = tj = Vec3{};
    if (r - 2 * R <= 0.0) {
      touched = true;
      ContactInput in{n, r - 2 * R, R, R, 0.5 * m, vi - vj, oi, oj, dt, 0.0};
      if constexpr (F::full_step_velocity) {
        in.full_step_correction = (dt / m) * f_before;    // dt/2 (f_i/m - f_j/m), f_j = -f_i
        in.damping_dt = dt;
      }
      if constexpr (F::full_step_spin) {
        in.spin_correction_i = (0.5 * dt / I) * ti_before;
        in.spin_correction_j = (0.5 * dt / I) * tj_before;
      }
      const PairForce f = contact<F>(p, in, s);
      fi = f.normal() * n + f.tangential;
      ti = f.lever_i * cross(n, f.tangential);
      tj = f.lever_j * cross(n, f.tangential);
    } else if (touched) {
      return slip(n).y / before;
    }
    vi = vi + (0.5 * dt / m) * fi;
    vj = vj - (0.5 * dt / m) * fi;
    oi = oi + (0.5 * dt / I) * ti;
    oj = oj + (0.5 * dt / I) * tj;
  }
  return 0.0;
}

int main()
{
  // --- loading at fixed overlap by a constant tangential velocity ------------------------------
  {
    const PairParams p = params();
    const double d = 1e-3, v = 1.0, dt = 1e-6;
    const double Fe = hertz_force(d), KT = ratio * hertz_stiffness(d);
    const double us = mu * Fe / KT;    // displacement at which sliding starts
    PairState s;
    bool linear_ok = true, saturated_ok = true, direction_ok = true, flag_ok = true;
    for (int k = 0; k <= 1000; ++k) {
      const PairForce f = advance<Dry>(p, s, d, v * t1, k == 0 ? 0.0 : dt);
      const double u = v * dt * k;
      const double want = std::fmin(KT * u, mu * Fe);
      if (!(std::fabs(norm(f.tangential) - want) <= 1e-9 * mu * Fe)) {
        if (KT * u < mu * Fe) linear_ok = false;
        else saturated_ok = false;
      }
      if (k > 0 && !(norm(f.tangential + (norm(f.tangential)) * t1) <= 1e-12 * mu * Fe))
        direction_ok = false;    // the force on i opposes i's motion: along -t1
      if (KT * u < mu * Fe * (1 - 1e-9) && f.sliding) flag_ok = false;
      if (KT * u > mu * Fe * (1 + 1e-9) && !f.sliding) flag_ok = false;
      CHECK_NEAR(f.elastic, Fe, 1e-13, 0.0);
    }
    CHECK(linear_ok);
    CHECK(saturated_ok);
    CHECK(direction_ok);
    CHECK(flag_ok);
    CHECK(us > 100 * v * dt && us < 500 * v * dt);    // the run covers both regimes
    CHECK_NEAR(norm(s.tangential_force), mu * Fe, 1e-12, 0.0);
    CHECK_NEAR(s.normal_stiffness, hertz_stiffness(d), 1e-13, 0.0);
  }

  // --- wet pair: the Coulomb bound uses the ELASTIC normal force, not elastic - capillary ------
  {
    const double d = 1e-3;
    const double Fe = hertz_force(d);
    const double F0 = 0.5 * Fe;                       // strong bridge
    const PairParams p = params(F0 / (4.0 * pi * Rstar));    // F0 = 4 pi Gamma R*
    PairState s;
    PairForce f;
    for (int k = 0; k <= 2000; ++k) f = advance<Wet>(p, s, d, t2, k == 0 ? 0.0 : 1e-6);
    CHECK_NEAR(f.capillary, F0, 1e-12, 0.0);
    CHECK(f.sliding);
    CHECK_NEAR(norm(f.tangential), mu * Fe, 1e-12, 0.0);
    CHECK(std::fabs(norm(f.tangential) - mu * (Fe - F0)) > 0.4 * mu * Fe);
    CHECK(std::fabs(norm(f.tangential) - mu * (Fe + F0)) > 0.4 * mu * Fe);
  }

  // --- Coulomb projection keeps the direction ------------------------------------------------
  {
    bool sl = false;
    const Vec3 g = coulomb_limit({3, 4, 0}, 0.5, 4.0, &sl);
    CHECK(sl);
    CHECK_NEAR(g.x, 1.2, 1e-15, 0.0);
    CHECK_NEAR(g.y, 1.6, 1e-15, 0.0);
    CHECK(g.z == 0.0);
    const Vec3 h = coulomb_limit({0.3, -0.4, 0}, 0.5, 4.0, &sl);
    CHECK(!sl && h.x == 0.3 && h.y == -0.4);
    const Vec3 just = coulomb_limit({0.0, 2.0 * (1.0 + 1e-9), 0.0}, 0.5, 4.0, &sl);
    CHECK(sl && just.y == 2.0);
    const Vec3 below = coulomb_limit({0.0, 2.0 * (1.0 - 1e-12), 0.0}, 0.5, 4.0, &sl);
    CHECK(!sl && below.y == 2.0 * (1.0 - 1e-12));
    const Vec3 z = coulomb_limit({1e-3, 0, 0}, 0.3, 0.0, &sl);    // no elastic force: no friction
    CHECK(sl && norm(z) == 0.0);

    // in the kernel: sliding along an oblique tangent direction
    const PairParams p = params();
    const double d = 1e-3, Fe = hertz_force(d);
    const Vec3 dir = (1.0 / std::sqrt(5.0)) * (t1 + 2.0 * t2);
    PairState s;
    PairForce f;
    for (int k = 0; k <= 3000; ++k) f = advance<Dry>(p, s, d, 0.7 * dir, k == 0 ? 0.0 : 1e-6);
    CHECK(f.sliding);
    CHECK_NEAR(f.tangential.x, -mu * Fe * dir.x, 1e-10, 1e-12);
    CHECK_NEAR(f.tangential.y, -mu * Fe * dir.y, 1e-10, 1e-12);
    CHECK_NEAR(f.tangential.z, -mu * Fe * dir.z, 1e-10, 1e-12);
    // a normal component of the velocity does not load the spring
    PairState s2;
    advance<Dry>(p, s2, d, {}, 0.0);
    const PairForce g2 = advance<Dry>(p, s2, d, 0.3 * n + 1e-4 * t1, 1.0);
    CHECK_NEAR(g2.tangential.x, -ratio * hertz_stiffness(d) * 1e-4 * t1.x, 1e-12, 0.0);
    CHECK_NEAR(norm(g2.tangential), ratio * hertz_stiffness(d) * 1e-4, 1e-11, 0.0);
    CHECK(std::fabs(dot(g2.tangential, n)) < 1e-11 * norm(g2.tangential));
    // reverse the sliding direction: the force ends opposing the new motion, same magnitude
    // (the old direction decays like exp(-slip / u_s), u_s = mu F_N^e / K_T: slip 40 u_s here)
    for (int k = 0; k <= 14000; ++k) f = advance<Dry>(p, s, d, -0.7 * t2, 1e-6);
    CHECK_NEAR(f.tangential.x, mu * Fe * t2.x, 1e-10, 1e-12);
    CHECK_NEAR(f.tangential.y, mu * Fe * t2.y, 1e-10, 1e-12);
    CHECK_NEAR(norm(f.tangential), mu * Fe, 1e-12, 0.0);
  }

  // --- Elata-Berryman -----------------------------------------------------------------------
  {
    CHECK(elata_berryman_factor(8.0, 1.0) == 1.0);
    CHECK(elata_berryman_factor(1.0, 1.0) == 1.0);
    CHECK_NEAR(elata_berryman_factor(1.0, 8.0), 0.125, 1e-15, 0.0);
    CHECK_NEAR(elata_berryman_factor(0.0, 8.0), 0.0, 0.0, 1e-300);
    CHECK(elata_berryman_factor(1.0, 0.0) == 1.0);
    // the stiffness ratio is the cube root of the Hertz force ratio of the same pair
    for (double ratio_of_overlaps : {0.999, 0.7, 0.25, 1e-3}) {
      const double d_old = 1e-3, d_new = ratio_of_overlaps * d_old;
      CHECK_NEAR(elata_berryman_factor(hertz_stiffness(d_new), hertz_stiffness(d_old)),
                 std::cbrt(hertz_force(d_new) / hertz_force(d_old)), 1e-14, 0.0);
    }

    const PairParams p = params();
    const double d1 = 1e-3, d2 = 0.5e-3, KT1 = ratio * hertz_stiffness(d1);
    const double u = 0.3 * mu * hertz_force(d1) / KT1;    // well inside the cone
    PairState s;
    advance<Dry>(p, s, d1, {}, 0.0);
    advance<Dry>(p, s, d1, u * t1, 1.0);
    CHECK_NEAR(norm(s.tangential_force), KT1 * u, 1e-12, 0.0);
    // unload in one step, no tangential motion: scaled by (F2/F1)^(1/3) = (d2/d1)^(1/2)
    PairForce f = advance<Dry>(p, s, d2, {}, 1e-6);
    CHECK(!f.sliding);
    const double factor = std::cbrt(std::pow(d2 / d1, 1.5));
    CHECK_NEAR(factor, std::sqrt(0.5), 1e-15, 0.0);
    CHECK_NEAR(norm(f.tangential), KT1 * u * factor, 1e-12, 0.0);
    CHECK_NEAR(f.tangential.x, -KT1 * u * factor * t1.x, 1e-12, 0.0);
    // unload in many small steps: the factors telescope to the same value
    PairState s3;
    advance<Dry>(p, s3, d1, {}, 0.0);
    advance<Dry>(p, s3, d1, u * t1, 1.0);
    for (int k = 1; k <= 100; ++k) advance<Dry>(p, s3, d1 + (d2 - d1) * k / 100, {}, 1e-6);
    CHECK_NEAR(norm(s3.tangential_force), KT1 * u * factor, 1e-12, 0.0);
    // reload: the stored force is left as it is
    const double stored = norm(s.tangential_force);
    f = advance<Dry>(p, s, d1, {}, 1e-6);
    CHECK_NEAR(norm(f.tangential), stored, 1e-14, 0.0);
    f = advance<Dry>(p, s, 2 * d1, {}, 1e-6);
    CHECK_NEAR(norm(f.tangential), stored, 1e-14, 0.0);
  }

  // --- dt = 0 (setup evaluation) does not advance the spring --------------------------------
  {
    const PairParams p = params();
    const double d1 = 1e-3, d2 = 0.7e-3;
    PairState a;
    advance<Dry>(p, a, d1, {}, 0.0);
    advance<Dry>(p, a, d1, 1e-5 * t1, 1.0);
    PairState b = a;
    const PairForce f0 = advance<Dry>(p, b, d2, 3.0 * t2, 0.0);    // dt = 0: velocity ignored
    // only the Elata-Berryman rescale (0.7^1.5)^(1/3) = sqrt(0.7)
    CHECK_NEAR(norm(f0.tangential), norm(a.tangential_force) * std::sqrt(0.7), 1e-12, 0.0);
    const PairForce fb = advance<Dry>(p, b, d2, 1e-5 * t2, 1.0);
    const PairForce fa = advance<Dry>(p, a, d2, 1e-5 * t2, 1.0);    // without the dt = 0 call
    CHECK_NEAR(fb.tangential.x, fa.tangential.x, 1e-13, 1e-15);
    CHECK_NEAR(fb.tangential.y, fa.tangential.y, 1e-13, 1e-15);
    CHECK_NEAR(fb.tangential.z, fa.tangential.z, 1e-13, 1e-15);
    // gap exactly 0 is a contact with zero elastic force and no friction capacity
    PairState z;
    const PairForce g = advance<Dry>(p, z, 0.0, t1, 1e-3);
    CHECK(g.elastic == 0.0 && norm(g.tangential) == 0.0 && std::isfinite(g.normal()));
  }

  // --- no energy from a closed tangential cycle at fixed overlap ---------------------------
  {
    const double d = 1e-3, Fe = hertz_force(d), KT = ratio * hertz_stiffness(d);
    const double us = mu * Fe / KT;
    // elastic: 0 -> U -> -U -> 0 with U < us/2: zero work, the spring returns to zero
    {
      Path c(d);
      const double U = 0.4 * us;
      c.leg(U, d, 4000);
      c.leg(-2 * U, d, 8000);
      c.leg(U, d, 4000);
      CHECK(std::fabs(c.work) <= 1e-9 * KT * U * U);
      CHECK(norm(c.s.tangential_force) <= 1e-9 * KT * U);
    }
    // with sliding, U = 4 us: W = -mu Fe (4U - 4.5 us) (sliding 4U - 5us, final energy us/2)
    {
      Path c(d);
      const double U = 4.0 * us;
      c.leg(U, d, 40000);
      c.leg(-2 * U, d, 80000);
      c.leg(U, d, 40000);
      CHECK(c.work < 0.0);
      CHECK_NEAR(c.work, -mu * Fe * (4.0 * U - 4.5 * us), 2e-3, 0.0);
      CHECK_NEAR(norm(c.s.tangential_force), mu * Fe, 1e-12, 0.0);
      const double dissipated = -c.work - c.energy();
      CHECK_NEAR(dissipated, mu * Fe * (4.0 * U - 5.0 * us), 2e-3, 0.0);
    }
  }

  // --- load-unload cycle with normal overlap change: dissipation >= 0 -----------------------
  {
    const double d1 = 1e-3, d2 = 0.5e-3;
    const double K1 = ratio * hertz_stiffness(d1), K2 = ratio * hertz_stiffness(d2);
    const double u = 0.2 * mu * hertz_force(d1) / K1;
    Path c(d1);
    c.leg(u, d1, 2000);      // shear at d1
    c.leg(0.0, d2, 2000);    // unload normally
    c.leg(-u, d2, 2000);     // shear back at d2
    c.leg(0.0, d1, 2000);    // reload normally: closed path in (overlap, u)
    CHECK_NEAR(c.overlap, d1, 1e-15, 0.0);
    CHECK(norm(c.s.tangential_force) <= 1e-9 * K1 * u);    // the state is closed too
    const double dissipated = -c.work - c.energy();
    CHECK(dissipated >= 0.0);
    CHECK_NEAR(dissipated, 0.5 * (K1 - K2) * u * u, 1e-6, 0.0);

    // The same path without the rescale (force kept at unloading) would create energy: the
    // check above can fail. Drive mindlin.h directly with old = new elastic force.
    Vec3 f{};
    double W = 0.0;
    auto leg = [&](double du, double dstart, double dend, int nsteps) {
      const Vec3 v = du * t1;
      for (int k = 1; k <= nsteps; ++k) {
        const double dk = dstart + (dend - dstart) * k / nsteps;
        const Vec3 before = f;
        f = tangential_force(f, n, v, 0.0, 1.0 / nsteps, ratio, hertz_stiffness(dk),
                             hertz_stiffness(dk), hertz_force(dk), mu)
                .force;
        W += dot(0.5 * (before + f), (1.0 / nsteps) * v);
      }
    };
    leg(u, d1, d1, 2000);
    leg(0.0, d1, d2, 2000);
    leg(-u, d2, d2, 2000);
    leg(0.0, d2, d1, 2000);
    const double E = dot(f, f) / (2.0 * K1);
    CHECK(-W - E < -0.1 * (K1 - K2) * u * u);    // negative dissipation: energy created
  }

  // --- turn_with_pair -----------------------------------------------------------------------
  {
    const Vec3 f = 0.8 * t1 - 0.3 * t2;
    // new normal tilted by 0.1 rad towards t1
    const Vec3 m = (1.0 / std::sqrt(1.0 + 0.01)) * (n + 0.1 * t1);
    const Vec3 g = turn_with_pair(f, m, 0.0);
    CHECK_NEAR(norm(g), norm(f), 1e-14, 0.0);
    CHECK(std::fabs(dot(g, m)) < 1e-15);
    // the component along the tilt axis (t2) is unaffected up to the magnitude restoration
    CHECK(dot(g, t2) < 0.0 && dot(g, t1) > 0.0);
    // spin about the (unchanged) normal: angle theta to first order, magnitude kept
    const double th = 1e-3;
    const Vec3 r = turn_with_pair(f, n, th);
    CHECK_NEAR(norm(r), norm(f), 1e-14, 0.0);
    const Vec3 want = std::cos(th) * f + std::sin(th) * cross(n, f);
    CHECK_NEAR(r.x, want.x, 0.0, 1e-9 * norm(f));
    CHECK_NEAR(r.y, want.y, 0.0, 1e-9 * norm(f));
    CHECK_NEAR(r.z, want.z, 0.0, 1e-9 * norm(f));
    // rotation vector form: a small rigid rotation Q of the pair (axis e, angle th) turns a
    // tangential force into Q f, to third order in th, and keeps it in the new tangent plane
    {
      const Vec3 e = (1.0 / std::sqrt(0.29)) * Vec3{0.3, -0.2, 0.4};
      const double a = 0.02;
      auto Q = [&](Vec3 v) {    // Rodrigues
        return std::cos(a) * v + std::sin(a) * cross(e, v) + (1.0 - std::cos(a)) * dot(e, v) * e;
      };
      const Vec3 nq = Q(n);
      const Vec3 gq = turn_with_pair(f, nq, a * e);
      CHECK_NEAR(norm(gq), norm(f), 1e-14, 0.0);
      CHECK(std::fabs(dot(gq, nq)) < 1e-15);
      const Vec3 want = Q(f);
      CHECK_NEAR(gq.x, want.x, 0.0, a * a * a * norm(f));
      CHECK_NEAR(gq.y, want.y, 0.0, a * a * a * norm(f));
      CHECK_NEAR(gq.z, want.z, 0.0, a * a * a * norm(f));
      // projection alone (no rotation vector) is only first order: error ~ a^2
      const Vec3 pq = turn_with_pair(f, nq, Vec3{});
      CHECK(norm(pq - want) > 10 * a * a * a * norm(f));
    }
    // zero and purely normal vectors
    const Vec3 z = turn_with_pair(Vec3{}, n, 0.1);
    CHECK(norm(z) == 0.0);
    const Vec3 pn = turn_with_pair(2.0 * n, n, 0.1);
    CHECK(norm(pn) < 1e-14);
  }

  // a sticking oblique impact: the increment with K_T at the step's end is first order in dt;
  // integrating K_T over the step, from the touch, leaves an error ten times smaller, of order
  // 3/2 (measured 1.4-1.6): at the release F_T ~ K_T ~ overlap^(1/2) while the pair unloads
  // sticking, and velocity Verlet's kick samples that onset once per step (the spring already
  // integrates the half-step velocity, the midpoint of the step it advances)
  {
    using First = Features<false, true, false>;
    using Second = Features<false, true, false, MaugisRadius, true>;
    const double ref = tangential_restitution<Second>(20000);
    CHECK_NEAR(tangential_restitution<First>(20000), ref, 0.0, 1e-4);
    double first[3], second[3];
    const double steps[3] = {25, 50, 100};
    for (int k = 0; k < 3; ++k) {
      first[k] = std::fabs(tangential_restitution<First>(steps[k]) - ref);
      second[k] = std::fabs(tangential_restitution<Second>(steps[k]) - ref);
    }
    std::printf("tangential restitution %.6f; error at 25, 50, 100 steps per contact: first order %.3g "
                "%.3g %.3g, second order %.3g %.3g %.3g\n", ref, first[0], first[1], first[2], second[0],
                second[1], second[2]);
    CHECK(ref > 0.3 && ref < 0.8);    // sticking: the contact points rebound part of their slip
    for (int k = 0; k < 2; ++k) {
      CHECK_NEAR(first[k] / first[k + 1], 2.0, 0.3, 0.0);
      CHECK(second[k] / second[k + 1] > 2.6);    // order 1.4 and more
    }
    CHECK(second[1] < 0.1 * first[1] && second[2] < 0.05 * first[2]);
    // the stiffness integral: exact for K ~ overlap^(1/2) with the overlap linear in time
    const double k0 = 2.0, k1 = 3.0, d0 = 4.0, d1 = 9.0;    // K = sqrt(overlap)
    CHECK_NEAR(step_stiffness_time(k1, k0, 0.5), 0.5 * (2.0 / 3.0) * (std::pow(d1, 1.5) - std::pow(d0, 1.5)) / (d1 - d0),
               1e-14, 0.0);
    CHECK(step_stiffness_time(k0, k1, 0.5) == 0.5 * k0);    // unloading: K_T,new time
    CHECK_NEAR(step_stiffness_time(3.0, 0.0, 0.5), 1.0, 1e-15, 0.0);    // from the touch: (2/3) K time
  }
  // --- the tangential dashpot (law/damping.h) inside the Coulomb bound ----------------------
  {
    using Dashpot = Features<false, true, false, MaugisRadius, false, false, true>;
    PairParams p = params();
    p.tangential_damping = 0.3;
    const double d = 1e-3, dt = 1e-6, mstar = 0.25, KT = ratio * hertz_stiffness(d);
    CHECK_NEAR(tangential_damping_coefficient(0.3, mstar, KT), 0.6 * std::sqrt(mstar * KT), 1e-15, 0.0);
    // sticking: the force felt is spring + dashpot, the stored spring is the spring alone, and
    // the dashpot's work gamma |v_t|^2 dt is booked apart from the spring's losses
    const Vec3 v = 1e-3 * t1;
    PairState s, plain;
    advance<Dashpot>(p, s, d, {}, 0.0);
    advance<Dry>(p, plain, d, {}, 0.0);
    const ContactInput in{n, -d, R, R, mstar, v, {}, {}, dt, 0.0};
    TangentialLosses losses, plain_losses;
    const PairForce f = contact<Dashpot>(p, in, s, &losses);
    const PairForce g = contact<Dry>(p, in, plain, &plain_losses);
    const double gamma = 2.0 * 0.3 * std::sqrt(mstar * KT);
    CHECK(!f.sliding);
    CHECK_NEAR(dot(f.tangential, t1), -KT * 1e-3 * dt - gamma * 1e-3, 1e-12, 0.0);
    CHECK_NEAR(norm(f.tangential - (-gamma) * v - g.tangential), 0.0, 0.0, 1e-12 * norm(f.tangential));
    // (spring = (spring + dashpot) - dashpot: equal to the rounding of the sum)
    CHECK_NEAR(norm(s.tangential_force - plain.tangential_force), 0.0, 0.0, 1e-12 * norm(f.tangential));
    CHECK_NEAR(losses.dashpot, gamma * 1e-6 * dt, 1e-12, 0.0);
    CHECK(losses.stiffness == plain_losses.stiffness);
    CHECK_NEAR(losses.sliding, plain_losses.sliding, 0.0, 1e-9 * losses.dashpot);
    // sliding, over-damped (gamma |v_t| > mu F_N^e): the force felt is mu F_N^e along the trial
    // force; the spring relaxes towards it, (gamma spring + K_T dt F) / (gamma + K_T dt), and
    // stays within the bound; the dashpot's loss is gamma |dxi/dt|^2 dt, and the slip's >= 0
    const Vec3 fast = 50.0 * t2;
    CHECK(gamma * 50.0 > 2.0 * mu * hertz_force(d));
    const ContactInput slide{n, -d, R, R, mstar, fast, {}, {}, dt, 0.0};
    const Vec3 spring = s.tangential_force;
    const Vec3 trial = spring - KT * dt * fast - gamma * fast;
    const PairForce h = contact<Dashpot>(p, slide, s, &losses);
    CHECK(h.sliding);
    CHECK_NEAR(norm(h.tangential), mu * hertz_force(d), 1e-12, 0.0);
    CHECK_NEAR(norm(h.tangential - (mu * hertz_force(d) / norm(trial)) * trial), 0.0, 0.0,
               1e-9 * norm(h.tangential));
    const Vec3 relaxed = (1.0 / (gamma + KT * dt)) * (gamma * spring + KT * dt * h.tangential);
    // (to the rounding of the dashpot's force, which the spring is taken through)
    CHECK_NEAR(norm(s.tangential_force - relaxed), 0.0, 0.0, 1e-14 * (norm(relaxed) + gamma * norm(fast)));
    CHECK(norm(s.tangential_force) <= mu * hertz_force(d) + 1e-14 * gamma * norm(fast));
    const Vec3 rate = (1.0 / (gamma + KT * dt)) * (h.tangential - spring);
    CHECK_NEAR(losses.dashpot, gamma * dot(rate, rate) * dt, 1e-12, 0.0);
    CHECK(losses.sliding > 0.0);
    // the slide goes on for 5 relaxation times gamma / K_T: the spring tends to the force felt,
    // within the bound throughout
    const int relax = static_cast<int>(5.0 * gamma / (KT * dt));
    for (int k = 0; k < relax; ++k) {
      const PairForce g = contact<Dashpot>(p, slide, s, &losses);
      CHECK(g.sliding && norm(s.tangential_force) <= mu * hertz_force(d) + 1e-14 * gamma * norm(fast));
    }
    CHECK_NEAR(norm(s.tangential_force), mu * hertz_force(d), 0.0, 0.01 * mu * hertz_force(d));
    // the force felt is a function of the stored spring: evaluated again from it without
    // advancing (dt = 0, as the setup after a restart does, with the same velocities), a
    // sticking or slipping step gives the same force (to the rounding of the spring's turn into
    // the tangent plane, as without the dashpot), at second order too,
    // where the dashpot's full-step velocity is not the spring's half-step one
    {
      using Second = Features<false, true, false, MaugisRadius, true, false, true>;
      PairState q;
      advance<Second>(p, q, d, {}, 0.0);
      for (int k = 0; k < 40; ++k) {
        const double speed = k < 10 ? 1e-3 : k < 30 ? 50.0 : 0.0;
        ContactInput step{n, -d * (1.0 + 0.002 * (k % 4)), R, R, mstar, speed * t2 + 0.3 * speed * t1, {}, {}, dt, 0.0};
        step.full_step_correction = 1e-2 * (speed + 1e-3) * (t1 - 2.0 * t2);
        step.damping_dt = dt;
        step.spin_correction_i = (1e-2 * (speed + 1e-3)) * n;
        step.spin_correction_j = (3e-3 * (speed + 1e-3)) * t1;
        const PairForce f1 = contact<Second>(p, step, q);
        PairState again = q;
        ContactInput setup = step;
        setup.dt = 0.0;
        const PairForce f2 = contact<Second>(p, setup, again);
        // (the rounding of the dashpot's force, which the spring is taken through)
        const double scale = norm(f1.tangential) + 2.0 * gamma * speed;
        CHECK_NEAR(norm(f1.tangential - f2.tangential), 0.0, 0.0, 1e-14 * scale);
        CHECK_NEAR(norm(again.tangential_force - q.tangential_force), 0.0, 0.0, 1e-14 * scale);
        if (k == 20) CHECK(f1.sliding);
      }
    }
    // a dashpot of zero (a type pair without it in a scene with it) is the kernel without it,
    // to rounding (the compiler may fuse the spring's increment into a multiply-add in one
    // kernel and not in the other), and books no dashpot loss: slipping in generic directions,
    // the cap's rounding must not be divided by the zero coefficient
    PairParams none = params();
    PairState a, b;
    int slipped = 0;
    for (int k = 0; k < 50; ++k) {
      const Vec3 w = 1e3 * ((k % 7 - 3.0) * 1e-1 * t1 + (k % 5 - 2.0) * 1e-1 * t2 + 0.0137 * k * t2);
      const double overlap = d * (1.0 + 0.01 * (k % 3));
      const ContactInput ia{n, -overlap, R, R, 0.25, w, {}, {}, k ? dt : 0.0, 0.0};
      TangentialLosses la, lb;
      const PairForce fa = contact<Dashpot>(none, ia, a, &la);
      const PairForce fb = contact<Dry>(none, ia, b, &lb);
      CHECK(fa.sliding == fb.sliding);
      slipped += fa.sliding;
      CHECK(la.dashpot == 0.0);
      // (a loss is a difference of spring energies: its rounding is the energy's)
      const double energy = tangential_elastic_energy(b.tangential_force, ratio * hertz_stiffness(overlap));
      CHECK_NEAR(la.sliding, lb.sliding, 0.0, 1e-9 * (std::fabs(lb.sliding) + energy));
      CHECK_NEAR(norm(fa.tangential - fb.tangential), 0.0, 0.0, 1e-12 * norm(fb.tangential));
      CHECK_NEAR(norm(a.tangential_force - b.tangential_force), 0.0, 0.0, 1e-12 * norm(b.tangential_force));
    }
    CHECK(slipped > 10);
  }

  // --- the dashpot takes energy from an oblique impact; the ring-down converges as dt^2 at order 2
  {
    using First = Features<false, true, false, MaugisRadius, false, false, true>;
    using Second = Features<false, true, false, MaugisRadius, true, false, true>;
    const double zeta_t = 0.05;
    const double undamped = tangential_restitution<Second>(20000);
    const double impact = tangential_restitution<Second>(20000, zeta_t);
    CHECK_NEAR(tangential_restitution<First>(20000, zeta_t), impact, 0.0, 2e-4);
    CHECK(impact < undamped - 0.1);
    // the ring-down of the tangential mode: undamped it keeps its amplitude; damped it decays
    // by exp(-zeta_t omega t) nearly (an underdamped oscillator)
    const double ref = tangential_ringdown<Second>(20000, zeta_t);
    CHECK(std::fabs(tangential_ringdown<Second>(20000, 0.0) - 1.0) < 1e-3);
    CHECK(std::fabs(ref) < 0.6 && std::fabs(ref) > 0.1);
    CHECK_NEAR(tangential_ringdown<First>(20000, zeta_t), ref, 0.0, 1e-3);
    const double steps[3] = {25, 50, 100};
    double first[3], second[3];
    for (int k = 0; k < 3; ++k) {
      first[k] = std::fabs(tangential_ringdown<First>(steps[k], zeta_t) - ref);
      second[k] = std::fabs(tangential_ringdown<Second>(steps[k], zeta_t) - ref);
    }
    std::printf("oblique impact, tangential restitution with zeta_t %g: %.6f (without: %.6f); "
                "ring-down %.6f, its error at 25, 50, 100 steps per period: first order %.3g %.3g %.3g, "
                "second order %.3g %.3g %.3g\n", zeta_t, impact, undamped, ref, first[0], first[1],
                first[2], second[0], second[1], second[2]);
    for (int k = 0; k < 2; ++k) {
      CHECK_NEAR(first[k] / first[k + 1], 2.0, 0.3, 0.0);
      CHECK(second[k] / second[k + 1] > 3.5);
    }
    // (measured: 0.0129 0.00354 0.000927 against 0.00722 0.00358 0.00179: second order wins
    // from about 50 steps per period of the tangential mode on)
    CHECK(second[2] < 0.6 * first[2]);
  }
  return check::report("mindlin");
}
