// Objectivity of the contact law (law/kernel.h, law/mindlin.h), docs/model.md, section 1: the results
// must not depend on the orientation of the frame, and a rigidly moving pair must keep its
// forces (the stored tangential force turns with the pair, magnitudes unchanged).
#include "check.h"
#include "law/kernel.h"

#include <cmath>
#include <initializer_list>
#include <cstdio>

using namespace granular_wet;

namespace {

using Full = Features<true, true, true>;

double norm(Vec3 v) { return std::sqrt(dot(v, v)); }
Vec3 unit(Vec3 v) { return (1.0 / norm(v)) * v; }

// Rotation by angle th about unit axis e (Rodrigues), as an explicit matrix.
struct Mat3 {
  double m[3][3];
  Vec3 operator*(Vec3 v) const
  {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }
};
Mat3 rotation(Vec3 e, double th)
{
  const double c = std::cos(th), s = std::sin(th), C = 1.0 - c;
  const double x = e.x, y = e.y, z = e.z;
  return {{{c + x * x * C, x * y * C - z * s, x * z * C + y * s},
           {y * x * C + z * s, c + y * y * C, y * z * C - x * s},
           {z * x * C - y * s, z * y * C + x * s, c + z * z * C}}};
}

void check_vec(Vec3 got, Vec3 want, double atol)
{
  CHECK_NEAR(got.x, want.x, 0.0, atol);
  CHECK_NEAR(got.y, want.y, 0.0, atol);
  CHECK_NEAR(got.z, want.z, 0.0, atol);
}

constexpr double Estar = 1.0e5, mu = 0.3;
const double ratio = 1.4 / 1.7;

PairParams params()
{
  PairParams p;
  p.effective_modulus = Estar;
  p.stiffness_ratio = ratio;
  p.friction = mu;
  p.damping = 0.2;
  p.tension_cos = 0.05;
  p.volume = 1e-3;
  p.rupture_distance = 0.1;
  return p;
}

double hertz_force(double Rstar, double d)
{
  return (4.0 / 3.0) * Estar * std::sqrt(Rstar) * std::pow(d, 1.5);
}

double hertz_stiffness(double Rstar, double d) { return 2.0 * Estar * std::sqrt(Rstar * d); }

}    // namespace

int main()
{
  const PairParams p = params();

  // --- frame rotation: rotate every input vector, outputs rotate the same way ------------------
  {
    // check the matrix itself: orthogonal, proper, fixes its axis
    const Vec3 axis = unit({0.2, -0.7, 0.4});
    const Mat3 Q = rotation(axis, 1.1);
    check_vec(Q * axis, axis, 1e-15);
    const Vec3 ex = Q * Vec3{1, 0, 0}, ey = Q * Vec3{0, 1, 0}, ez = Q * Vec3{0, 0, 1};
    CHECK_NEAR(dot(ex, ey), 0.0, 0.0, 1e-15);
    CHECK_NEAR(norm(ez), 1.0, 1e-15, 0.0);
    CHECK_NEAR(dot(cross(ex, ey), ez), 1.0, 1e-15, 0.0);

    const Vec3 n0 = unit({1.0, -2.0, 0.5});
    const Vec3 t = unit(cross(n0, {0, 0, 1}));
    const double Ri = 0.4, Rj = 0.7, d = 2e-3;
    const double Fe = hertz_force(Ri * Rj / (Ri + Rj), d);
    for (double speed : {0.01, 30.0}) {    // inside the cone, then sliding
      ContactInput in{n0, -d, Ri, Rj, 0.1, speed * Vec3{0.3, 0.1, -0.2}, {1.0, 2.0, -0.5},
                      {-0.7, 0.3, 1.2}, 1e-4, 2.0};
      PairState s;
      s.tangential_force = 0.2 * mu * Fe * t + 1e-3 * Fe * n0;    // slightly off-plane
      s.normal_stiffness = 1.2 * hertz_stiffness(Ri * Rj / (Ri + Rj), d);    // unloading: EB on
      s.contact = 1;
      s.bridge = 1;
      PairState sr = s;
      sr.tangential_force = Q * s.tangential_force;
      ContactInput ir = in;
      ir.n = Q * in.n;
      ir.relative_velocity = Q * in.relative_velocity;
      ir.omega_i = Q * in.omega_i;
      ir.omega_j = Q * in.omega_j;

      const PairForce f = contact<Full>(p, in, s);
      const PairForce g = contact<Full>(p, ir, sr);
      CHECK(f.sliding == (speed > 1.0));
      CHECK(g.sliding == f.sliding);
      CHECK_NEAR(g.elastic, f.elastic, 1e-14, 0.0);
      CHECK_NEAR(g.viscous, f.viscous, 1e-12, 1e-13 * Fe);
      CHECK_NEAR(g.capillary, f.capillary, 1e-14, 0.0);
      CHECK_NEAR(norm(g.tangential), norm(f.tangential), 1e-12, 0.0);
      check_vec(g.tangential, Q * f.tangential, 1e-12 * Fe);
      check_vec(sr.tangential_force, Q * s.tangential_force, 1e-12 * Fe);
      CHECK(std::fabs(dot(f.tangential, n0)) < 1e-12 * Fe);
      CHECK(norm(f.tangential) > 0.05 * mu * Fe);    // something non-trivial was tested
    }
  }

  // --- a pair spinning rigidly about its normal: stored force turns by w dt about n -----------
  {
    const Vec3 n0 = unit({0.3, 0.4, -1.0});
    const Vec3 t = unit(cross(n0, {1, 0, 0}));
    const double R = 0.5, d = 1e-3, Fe = hertz_force(0.25, d);
    const double w = 10.0, dt = 1e-4;    // w dt = 1e-3 rad per step, 1 rad in 1000 steps
    const Vec3 f0 = 0.5 * mu * Fe * t;
    PairState s;
    s.tangential_force = f0;
    s.normal_stiffness = hertz_stiffness(0.25, d);
    s.contact = 1;
    PairForce f;
    for (int k = 0; k < 1000; ++k) {
      // omega_i = omega_j = w n and v_i - v_j = w n x (x_i - x_j) = 0
      f = contact<Full>(p, ContactInput{n0, -d, R, R, 0.1, {}, w * n0, w * n0, dt, 0.0}, s);
    }
    CHECK(!f.sliding);
    CHECK_NEAR(norm(f.tangential), norm(f0), 1e-12, 0.0);
    const Vec3 want = std::cos(1.0) * f0 + std::sin(1.0) * cross(n0, f0);
    check_vec(f.tangential, want, 1e-6 * norm(f0));
    // w = 0 leaves the force where it is
    PairState s0;
    s0.tangential_force = f0;
    s0.normal_stiffness = hertz_stiffness(0.25, d);
    s0.contact = 1;
    f = contact<Full>(p, ContactInput{n0, -d, R, R, 0.1, {}, {}, {}, dt, 0.0}, s0);
    check_vec(f.tangential, f0, 1e-15 * Fe);
  }

  // --- a pair rotating rigidly about an axis perpendicular to n -------------------------------
  // x_i, x_j rotate together at angular velocity W e, both grains spin at W e:
  //   n(t) = Q(W t) n0,  v_i - v_j = W e x (x_i - x_j) = -W |x_j - x_i| e x n,  omega = W e.
  // Nothing deforms, so the tangential force must stay what it was (zero here) and |F_T| must
  // not change (docs/model.md, section 1: a rigidly rotating pair keeps its forces).
  {
    const Vec3 n0 = unit({1.0, 1.0, 0.0});
    const Vec3 e = {0.0, 0.0, 1.0};
    const double W = 1.0, dt = 1e-4;
    for (double Rj : {0.5, 1.5}) {
      const double Ri = 0.5, d = 1e-3, dist = Ri + Rj - d;
      const double Rstar = Ri * Rj / (Ri + Rj);
      const double Fe = hertz_force(Rstar, d);
      PairState s;
      s.normal_stiffness = hertz_stiffness(Rstar, d);
      s.contact = 1;
      PairForce f;
      const int steps = 1000;    // 0.1 rad
      bool in_plane = true;
      for (int k = 1; k <= steps; ++k) {
        const Vec3 nk = rotation(e, W * k * dt) * n0;
        const Vec3 vrel = -(W * dist) * cross(e, nk);
        f = contact<Full>(p, ContactInput{nk, -d, Ri, Rj, 0.1, vrel, W * e, W * e, dt, 0.0}, s);
        if (std::fabs(dot(f.tangential, nk)) > 1e-12 * Fe) in_plane = false;
      }
      CHECK(in_plane);
      CHECK_NEAR(f.elastic, Fe, 1e-14, 0.0);
      const double ratio_T = norm(f.tangential) / (mu * Fe);
      if (!(ratio_T < 1e-3)) {
        // the spurious slip rate is d W (the contact-point velocities use the full radii):
        // |F_T| ~ K_T d (W t) = (K_T/K_N) (3/2) F_N^e * angle
        std::printf("rigid rotation by 0.1 rad (R_j = %g): |F_T| = %.4g = %.3f mu F_N^e "
                    "(K_T d angle = %.4g)\n",
                    Rj, norm(f.tangential), ratio_T,
                    ratio * 2.0 * Estar * std::sqrt(Rstar * d) * d * W * steps * dt);
      }
      CHECK(ratio_T < 1e-3);
    }
  }

  // --- general rigid motion of a loaded contact: axis neither along nor across n ------------
  // Rotation W about a generic axis plus a common translation: the stored force must follow
  // the pair, F_T(t) = Q(t) F_T(0), with its magnitude unchanged.
  // Also with coarse steps (0.01 rad each), where the turn must be better than a mere
  // projection onto the new tangent plane (error ~ angle^2 per step).
  for (double Rj : {0.5, 1.2, -1.0}) {
    const bool coarse = Rj < 0.0;
    if (coarse) Rj = 0.8;
    const Vec3 n0 = unit({0.2, -1.0, 0.7});
    const Vec3 e = unit({0.3, -0.4, 0.8});
    const double W = 2.0, dt = coarse ? 5e-3 : 5e-5;
    const int steps = coarse ? 20 : 2000;    // 0.2 rad
    const double Ri = 0.5, d = 1e-3, dist = Ri + Rj - d;
    const double Fe = hertz_force(Ri * Rj / (Ri + Rj), d);
    const Vec3 f0 = 0.6 * mu * Fe * unit(cross(n0, {1.0, 0.3, 0.0}));
    PairState s;
    s.tangential_force = f0;
    s.normal_stiffness = hertz_stiffness(Ri * Rj / (Ri + Rj), d);
    s.contact = 1;
    s.bridge = 1;
    PairForce f;
    bool in_plane = true, magnitude = true;
    for (int k = 1; k <= steps; ++k) {
      const Vec3 nk = rotation(e, W * k * dt) * n0;
      const Vec3 vrel = -(W * dist) * cross(e, nk);    // W e x (x_i - x_j)
      f = contact<Full>(p, ContactInput{nk, -d, Ri, Rj, 0.1, vrel, W * e, W * e, dt, 0.0}, s);
      if (std::fabs(dot(f.tangential, nk)) > 1e-12 * Fe) in_plane = false;
      if (std::fabs(norm(f.tangential) - norm(f0)) > 1e-12 * norm(f0)) magnitude = false;
    }
    CHECK(in_plane);
    CHECK(magnitude);
    CHECK(!f.sliding);
    const Vec3 want = rotation(e, W * steps * dt) * f0;
    if (coarse) std::printf("coarse rigid rotation: |F_T - Q F_T0| / |F_T0| = %.3g\n",
                            norm(f.tangential - want) / norm(f0));
    // second order turn: ~3e-6 here; a projection-only turn would be ~1e-4
    CHECK(norm(f.tangential - want) < (coarse ? 2e-5 : 1e-6) * norm(f0));
    // the normal force is unchanged too (no normal relative velocity in a rigid motion)
    CHECK_NEAR(f.normal(), pi * 0.05 * 4.0 * Ri * Rj / (Ri + Rj) - Fe, 1e-12, 1e-12 * Fe);
  }

  // --- lever arms: l_i + l_j = centre distance, l_i / l_j = R_i / R_j; torques balance -----
  {
    const Vec3 n0 = unit({0.5, 0.5, -0.2});
    const double Ri = 0.3, Rj = 0.9, d = 4e-3;
    PairState s;
    const ContactInput in{n0, -d, Ri, Rj, 0.1, {0.4, -0.3, 0.2}, {1, 0, 2}, {0, -3, 1}, 1e-4, 0};
    const PairForce f = contact<Full>(p, in, s);
    CHECK_NEAR(f.lever_i + f.lever_j, Ri + Rj - d, 1e-14, 0.0);
    CHECK_NEAR(f.lever_i / f.lever_j, Ri / Rj, 1e-14, 0.0);
    CHECK(norm(f.tangential) > 0.0);
    // x_i = 0, x_j = r n: moment of the pair forces + torques = 0 (angular momentum)
    const double r = Ri + Rj - d;
    const Vec3 Fi = f.normal() * n0 + f.tangential;
    const Vec3 moment = cross(r * n0, -1.0 * Fi);    // force on j at x_j
    const Vec3 torque = f.lever_i * cross(n0, f.tangential) + f.lever_j * cross(n0, f.tangential);
    check_vec(moment + torque, Vec3{}, 1e-14 * norm(Fi) * r);
  }

  return check::report("objectivity");
}
