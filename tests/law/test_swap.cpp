// (i, j) exchange symmetry of the kernel and of the stored pair state (law/kernel.h,
// law/pair_state.h): the pair seen from j must give the opposite force on j's side.
#include "check.h"
#include "law/kernel.h"
#include "law/pair_state.h"

#include <cmath>
#include <initializer_list>
#include <cstring>

using namespace granular_wet;

namespace {

double norm(Vec3 v) { return std::sqrt(dot(v, v)); }
Vec3 unit(Vec3 v) { return (1.0 / norm(v)) * v; }

PairParams params()
{
  PairParams p;
  p.effective_modulus = 2.0e5;
  p.stiffness_ratio = 1.4 / 1.7;
  p.friction = 0.4;
  p.damping = 0.3;
  p.tension_cos = 0.07;
  p.volume = 2e-3;
  p.rupture_distance = std::cbrt(2e-3);
  return p;
}

void check_same_state(const PairState &a, const PairState &b, double atol)
{
  CHECK_NEAR(a.tangential_force.x, b.tangential_force.x, 0.0, atol);
  CHECK_NEAR(a.tangential_force.y, b.tangential_force.y, 0.0, atol);
  CHECK_NEAR(a.tangential_force.z, b.tangential_force.z, 0.0, atol);
  CHECK_NEAR(a.normal_stiffness, b.normal_stiffness, 1e-14, 0.0);
  CHECK(a.bridge == b.bridge && a.contact == b.contact);
  CHECK(a.bridge_birth == b.bridge_birth && a.contact_birth == b.contact_birth);
}

template <class F> void swap_symmetry(double speed)
{
  const PairParams p = params();
  const Vec3 n = unit({0.6, -0.2, 0.9});
  const Vec3 t = unit(cross(n, {0, 1, 0}));
  const double Ri = 0.45, Rj = 0.8, d = 1.5e-3;
  ContactInput ij{n, -d, Ri, Rj, 0.2, speed * Vec3{0.2, -0.5, 0.1}, {3.0, -1.0, 0.5},
                  {-0.5, 2.0, 1.5}, 2e-4, 5.0};
  PairState sij;
  sij.tangential_force = 0.3 * t;
  sij.normal_stiffness = 1.3 * 2.0 * 2.0e5 * std::sqrt(Ri * Rj / (Ri + Rj) * d);    // unloading
  sij.contact = 1;
  sij.bridge = 1;
  sij.bridge_birth = 1.0;
  sij.contact_birth = 2.0;

  ContactInput ji{-n, -d, Rj, Ri, 0.2, -ij.relative_velocity, ij.omega_j, ij.omega_i, 2e-4, 5.0};
  PairState sji = swapped(sij);
  // (second order only) the full-step estimate changes sign with the pair
  ij.full_step_correction = speed * Vec3{0.01, 0.02, -0.03};
  ji.full_step_correction = -ij.full_step_correction;
  ij.damping_dt = ji.damping_dt = 2e-4;

  const PairForce f = contact<F>(p, ij, sij);
  const PairForce g = contact<F>(p, ji, sji);
  const double scale = f.elastic;
  CHECK(scale > 0.0);
  CHECK_NEAR(g.elastic, f.elastic, 1e-14, 0.0);
  CHECK_NEAR(g.viscous, f.viscous, 1e-13, 1e-15 * scale);
  CHECK_NEAR(g.capillary, f.capillary, 1e-14, 0.0);
  CHECK(g.sliding == f.sliding);
  CHECK_NEAR(g.lever_i, f.lever_j, 1e-14, 0.0);
  CHECK_NEAR(g.lever_j, f.lever_i, 1e-14, 0.0);
  CHECK(g.category == f.category);
  // total force on j (computed as j's "i") is minus the force on i
  const Vec3 Fi = f.normal() * n + f.tangential;
  const Vec3 Fj = g.normal() * (-n) + g.tangential;
  CHECK_NEAR(Fj.x, -Fi.x, 0.0, 1e-13 * scale);
  CHECK_NEAR(Fj.y, -Fi.y, 0.0, 1e-13 * scale);
  CHECK_NEAR(Fj.z, -Fi.z, 0.0, 1e-13 * scale);
  CHECK_NEAR(g.tangential.x, -f.tangential.x, 0.0, 1e-13 * scale);
  // torque on j: from (i,j) lever_j n x F_T; from (j,i) it is j's own lever_i (-n) x (-F_T)
  const Vec3 ti = f.lever_j * cross(n, f.tangential), tj = g.lever_i * cross(-n, g.tangential);
  CHECK_NEAR(tj.x, ti.x, 0.0, 1e-13 * scale);
  CHECK_NEAR(tj.y, ti.y, 0.0, 1e-13 * scale);
  CHECK_NEAR(tj.z, ti.z, 0.0, 1e-13 * scale);
  // the states stay each other's swap
  check_same_state(sji, swapped(sij), 1e-13 * scale);
  if constexpr (F::friction) CHECK(norm(f.tangential) > 0.0);
}

}    // namespace

int main()
{
  // --- swapped(): the tangential force flips, nothing else --------------------------------------------------
  {
    PairState s;
    s.tangential_force = {1.5, -2.5, 3.5};
    s.normal_stiffness = 4.5;
    s.bridge = 1;
    s.contact = 1;
    s.bridge_birth = 6.5;
    s.contact_birth = 7.5;
    const PairState w = swapped(s);
    CHECK(w.tangential_force.x == -1.5 && w.tangential_force.y == 2.5 &&
          w.tangential_force.z == -3.5);
    CHECK(w.normal_stiffness == 4.5 && w.bridge == 1 && w.contact == 1);
    CHECK(w.bridge_birth == 6.5 && w.contact_birth == 7.5);
    check_same_state(swapped(w), s, 0.0);    // an involution
    CHECK(pair_state_size == 8);
    CHECK(!s.empty() && PairState{}.empty());
  }

  // --- contact() from both sides ------------------------------------------------------------
  for (double speed : {0.01, 1.0, 50.0}) {
    swap_symmetry<Features<true, true, true>>(speed);
    swap_symmetry<Features<false, true, true>>(speed);
    swap_symmetry<Features<true, true, false, MaugisRadius>>(speed);
    swap_symmetry<Features<false, false, true>>(speed);
    swap_symmetry<Features<true, true, true, MaugisRadius, true>>(speed);    // second order
  }

  // --- bridge() is symmetric in the radii ---------------------------------------------------
  {
    const PairParams p = params();
    PairState a, b;
    a.bridge = b.bridge = 1;
    const PairForce f = bridge<Features<true, true, true>>(p, BridgeInput{0.03, 0.4, 0.9, 1.0}, a);
    const PairForce g = bridge<Features<true, true, true>>(p, BridgeInput{0.03, 0.9, 0.4, 1.0}, b);
    CHECK_NEAR(f.capillary, g.capillary, 1e-15, 0.0);
    CHECK(f.capillary > 0.0);
  }

  return check::report("swap");
}
