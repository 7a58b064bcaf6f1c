// The viscous force of a bridge (law/lubrication.h) against its closed form written another way,
// 6 pi eta R*^2 (1 - h / sqrt(h^2 + c))^2 v / h with c = V / (pi R*): its Reynolds limit, its
// regularisation below h_min and in contact, its sign; and the kernel (kernel.h) applies it to
// contacts and distant bridges of a viscous scene only, with the full-step velocity at time
// order 2.
#include "check.h"
#include "law/kernel.h"

#include <initializer_list>

using namespace granular_wet;

namespace {

double by_hand(double eta, double Rstar, double V, double h, double v)
{
  const double c = V / (pi * Rstar);
  const double filled = 1.0 - h / std::sqrt(h * h + c);
  return 6.0 * pi * eta * Rstar * Rstar * filled * filled * v / h;
}

}    // namespace

int main()
{
  const double eta = 1e-3, Rstar = 0.25, V = 1e-3, hmin = 1e-4;
  for (double h : {2e-4, 1e-3, 1e-2, 5e-2, 0.1})
    CHECK_NEAR(lubrication_force(eta, Rstar, V, h, hmin, 0.3), by_hand(eta, Rstar, V, h, 0.3), 1e-13, 0.0);
  // a bridge much fuller than the gap: the Reynolds force of two spheres
  // (h / sqrt(c) = 9e-7: the bracket is 1 - 1.8e-6)
  CHECK_NEAR(lubrication_force(eta, Rstar, 100.0, 1e-5, 1e-6, 1.0), 6.0 * pi * eta * Rstar * Rstar / 1e-5, 2e-6, 0.0);
  // thinner bridges, or wider gaps, are weaker
  CHECK(lubrication_force(eta, Rstar, V, 1e-2, hmin, 1.0) < lubrication_force(eta, Rstar, 2 * V, 1e-2, hmin, 1.0));
  CHECK(lubrication_force(eta, Rstar, V, 2e-2, hmin, 1.0) < lubrication_force(eta, Rstar, V, 1e-2, hmin, 1.0));
  // below h_min, and in contact, the force of h_min
  const double at_min = by_hand(eta, Rstar, V, hmin, 1.0);
  CHECK_NEAR(lubrication_force(eta, Rstar, V, 0.5 * hmin, hmin, 1.0), at_min, 1e-13, 0.0);
  CHECK_NEAR(lubrication_force(eta, Rstar, V, -0.01, hmin, 1.0), at_min, 1e-13, 0.0);
  // it opposes the relative normal motion: repels an approach, pulls a separation
  CHECK(lubrication_force(eta, Rstar, V, 1e-2, hmin, -1.0) == -lubrication_force(eta, Rstar, V, 1e-2, hmin, 1.0));
  CHECK(lubrication_force(eta, Rstar, V, 1e-2, hmin, 0.0) == 0.0);

  PairParams p;
  p.effective_modulus = 1e5;
  p.stiffness_ratio = 0.8;
  p.friction = 0.3;
  p.damping = 0.5;
  p.tension_cos = 0.1;
  p.volume = V;
  p.rupture_distance = std::cbrt(V);
  p.viscosity = eta;
  p.min_gap = hmin;
  const double Ri = 0.5, Rj = 0.5;    // R* = 0.25

  // a distant bridge: the force at its gap and approach speed, in `lubrication` (not `viscous`)
  {
    PairState s;
    s.bridge = 1.0;
    const BridgeInput in{0.02, Ri, Rj, 1.0, -0.4};
    PairState t = s;
    const PairForce f = bridge<Features<true, true, true, MaugisRadius, true, true>>(p, in, t);
    CHECK_NEAR(f.lubrication, by_hand(eta, Rstar, V, 0.02, -0.4), 1e-13, 0.0);
    CHECK(f.viscous == 0.0);
    CHECK_NEAR(f.normal(), f.capillary - f.lubrication, 1e-15, 0.0);
    using Inviscid = Features<true, true, true, MaugisRadius, true, false>;
    PairState u = s;
    CHECK(bridge<Inviscid>(p, in, u).lubrication == 0.0);
  }
  // a wet contact: the force at h_min, with the full-step velocity at time order 2 and the
  // half-step one at order 1
  {
    ContactInput in;
    in.n = {1.0, 0.0, 0.0};
    in.gap = -1e-3;
    in.radius_i = Ri;
    in.radius_j = Rj;
    in.reduced_mass = 0.25;
    in.relative_velocity = {0.2, 0.05, 0.0};
    in.full_step_correction = {0.01, 0.0, 0.0};
    in.dt = 1e-3;
    in.damping_dt = 1e-3;
    in.time = 1.0;
    PairState s1, s2, s3, s4;
    const PairForce two = contact<Features<true, true, true, MaugisRadius, true, true>>(p, in, s1);
    CHECK_NEAR(two.lubrication, by_hand(eta, Rstar, V, hmin, 0.21), 1e-13, 0.0);
    const PairForce one = contact<Features<true, true, true, MaugisRadius, false, true>>(p, in, s2);
    CHECK_NEAR(one.lubrication, by_hand(eta, Rstar, V, hmin, 0.2), 1e-13, 0.0);
    // (undamped: the full-step velocity is there for the bridge alone)
    const PairForce undamped = contact<Features<true, true, false, MaugisRadius, true, true>>(p, in, s3);
    CHECK_NEAR(undamped.lubrication, by_hand(eta, Rstar, V, hmin, 0.21), 1e-13, 0.0);
    CHECK(undamped.viscous == 0.0);
    // a scene compiled without viscous bridges has none, whatever its parameters say
    using Inviscid = Features<true, true, true, MaugisRadius, true, false>;
    CHECK(contact<Inviscid>(p, in, s4).lubrication == 0.0);
    // nor does a dry pair of a viscous scene
    PairParams dry = p;
    dry.rupture_distance = 0.0;
    PairState s5;
    using Viscous = Features<true, true, true, MaugisRadius, true, true>;
    CHECK(contact<Viscous>(dry, in, s5).lubrication == 0.0);
  }
  return check::report("test_lubrication");
}
