// The block law (law/contact_block.h) against the per-pair law contact<F>() it runs: over random
// contacts of every kind (new and old, loading and unloading, sticking and sliding, wet and dry,
// with and without viscous bridges, rolling resistance, shared and per-pair parameters), forces, levers, moments, losses and the advanced state agree to
// round-off. The block loop is vectorised and the per-pair one is not, so the two differ at most
// by the rounding of fused multiply-adds.
#include "law/vectorise.h"    // first, as in pair_granular_wet.cpp: the block loop under test is the vectorised one

#include "check.h"
#include "law/contact_block.h"

#include <random>

using namespace granular_wet;

namespace {

constexpr double rtol = 1e-12;

// a random contact between grains of diameter ~1, overlaps up to 2 %, and its stored state
struct Case {
  PairParams p;
  ContactInput in;
  RollingPairState s;    // (its PairState part for the kernels without rolling resistance)
};

Case random_case(std::mt19937 &g, bool wet)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  Case c;
  c.p.effective_modulus = 1e5 * (1.0 + pos(g));
  c.p.stiffness_ratio = 0.8 + 0.1 * u(g);
  c.p.friction = 0.3 * pos(g);
  c.p.damping = 0.8 * pos(g);
  c.p.tangential_damping = 0.5 * pos(g);    // (read by the kernels with the dashpot only)
  c.p.rolling_friction = 0.1 * pos(g);      // (and these by those with rolling resistance)
  c.p.rolling_damping = 0.5 * pos(g);
  c.p.twisting = pos(g) > 0.5 ? 1.0 : 0.0;
  if (wet) {
    c.p.tension_cos = 0.3 * (1.0 + pos(g));
    c.p.volume = 1e-3;
    c.p.rupture_distance = 0.1;
    c.p.viscosity = 1e-2 * pos(g);
    c.p.min_gap = 1e-3 * (1.0 + pos(g));
  }
  Vec3 n{u(g), u(g), u(g)};
  n = (1.0 / std::sqrt(dot(n, n))) * n;
  c.in.n = n;
  c.in.radius_i = 0.5 * (1.0 + 0.2 * u(g));
  c.in.radius_j = 0.5 * (1.0 + 0.2 * u(g));
  c.in.gap = -0.02 * pos(g) * c.in.radius_i;
  c.in.reduced_mass = 0.25 * (1.0 + 0.2 * u(g));
  c.in.mass_i = 0.5 * (1.0 + 0.2 * u(g));
  c.in.mass_j = 0.5 * (1.0 + 0.2 * u(g));
  c.in.relative_velocity = {1e-2 * u(g), 1e-2 * u(g), 1e-2 * u(g)};
  c.in.omega_i = {1e-2 * u(g), 1e-2 * u(g), 1e-2 * u(g)};
  c.in.omega_j = {1e-2 * u(g), 1e-2 * u(g), 1e-2 * u(g)};
  c.in.full_step_correction = {1e-4 * u(g), 1e-4 * u(g), 1e-4 * u(g)};
  c.in.spin_correction_i = {1e-4 * u(g), 1e-4 * u(g), 1e-4 * u(g)};
  c.in.spin_correction_j = {1e-4 * u(g), 1e-4 * u(g), 1e-4 * u(g)};
  c.in.dt = 0.05;
  c.in.damping_dt = 0.05;
  c.in.time = 7.0;
  const double kind = pos(g);
  if (kind > 0.2) {    // an old contact: loading or unloading, sticking or at the Coulomb bound
    c.s.contact = 1.0;
    c.s.contact_birth = 3.0;
    c.s.normal_stiffness = 2.0 * c.p.effective_modulus * std::sqrt(0.25 * 0.01 * (1.0 + u(g)));
    const double reach = kind > 0.6 ? 3.0 : 0.3;    // many slide
    c.s.tangential_force = {reach * u(g), reach * u(g), reach * u(g)};
    c.s.rotation.rolling = {0.1 * reach * u(g), 0.1 * reach * u(g), 0.1 * reach * u(g)};
    c.s.rotation.twisting = 0.01 * reach * u(g);
  }
  if (wet && pos(g) > 0.5) {
    c.s.bridge = 1.0;
    c.s.bridge_birth = 2.0;
  }
  return c;
}

// spring_rtol: the stored spring's tolerance relative to the tangential force; with the
// tangential dashpot a slipping spring is taken through spring + dashpot, so its rounding is the
// dashpot force's, which may be larger than the force felt
void same(const PairForce &a, const PairForce &b, const PairState &sa, const PairState &sb,
          double spring_rtol = rtol)
{
  CHECK_NEAR(a.elastic, b.elastic, rtol, 0.0);
  CHECK_NEAR(a.viscous, b.viscous, rtol, 1e-300);
  CHECK_NEAR(a.capillary, b.capillary, rtol, 0.0);
  CHECK_NEAR(a.lubrication, b.lubrication, rtol, 1e-300);
  const double scale = std::sqrt(dot(b.tangential, b.tangential)) + 1e-300;
  CHECK_NEAR(a.tangential.x, b.tangential.x, 0.0, rtol * scale);
  CHECK_NEAR(a.tangential.y, b.tangential.y, 0.0, rtol * scale);
  CHECK_NEAR(a.tangential.z, b.tangential.z, 0.0, rtol * scale);
  CHECK_NEAR(a.lever_i, b.lever_i, rtol, 0.0);
  CHECK_NEAR(a.lever_j, b.lever_j, rtol, 0.0);
  CHECK_NEAR(sa.tangential_force.x, sb.tangential_force.x, 0.0, spring_rtol * scale);
  CHECK_NEAR(sa.tangential_force.y, sb.tangential_force.y, 0.0, spring_rtol * scale);
  CHECK_NEAR(sa.tangential_force.z, sb.tangential_force.z, 0.0, spring_rtol * scale);
  CHECK_NEAR(sa.normal_stiffness, sb.normal_stiffness, rtol, 0.0);
  CHECK(sa.bridge == sb.bridge);
  CHECK(sa.contact == sb.contact);
  CHECK(sa.bridge_birth == sb.bridge_birth);
  CHECK(sa.contact_birth == sb.contact_birth);
}

// the block's geometry inputs for a contact of normal n and gap: x_j - x_i and its square
void put_geometry(ContactBlock &b, int k, const ContactInput &in)
{
  const double distance = in.radius_i + in.radius_j + in.gap;
  b.dx[k] = distance * in.n.x, b.dy[k] = distance * in.n.y, b.dz[k] = distance * in.n.z;
  b.distance_squared[k] = distance * distance;
}

// the cases of one block (all pairs share case 0's parameters when `shared`)
template <class F, bool Losses> void compare(std::mt19937 &g, bool shared, int size)
{
  static ContactBlock b;
  Case cases[block_capacity];
  b.size = size;
  for (int k = 0; k < size; k++) {
    cases[k] = random_case(g, F::wet);
    if (shared) cases[k].p = cases[0].p;
    const Case &c = cases[k];
    b.radius_i[k] = c.in.radius_i, b.radius_j[k] = c.in.radius_j;
    put_geometry(b, k, c.in);
    b.reduced_mass[k] = c.in.reduced_mass;
    b.vx[k] = c.in.relative_velocity.x, b.vy[k] = c.in.relative_velocity.y, b.vz[k] = c.in.relative_velocity.z;
    b.wix[k] = c.in.omega_i.x, b.wiy[k] = c.in.omega_i.y, b.wiz[k] = c.in.omega_i.z;
    b.wjx[k] = c.in.omega_j.x, b.wjy[k] = c.in.omega_j.y, b.wjz[k] = c.in.omega_j.z;
    b.cx[k] = c.in.full_step_correction.x, b.cy[k] = c.in.full_step_correction.y;
    b.cz[k] = c.in.full_step_correction.z;
    b.sxi[k] = c.in.spin_correction_i.x, b.syi[k] = c.in.spin_correction_i.y, b.szi[k] = c.in.spin_correction_i.z;
    b.sxj[k] = c.in.spin_correction_j.x, b.syj[k] = c.in.spin_correction_j.y, b.szj[k] = c.in.spin_correction_j.z;
    b.mass_i[k] = c.in.mass_i, b.mass_j[k] = c.in.mass_j;
    b.set_params<F>(k, c.p);
    b.set_state<F>(k, c.s);
  }
  contact_block<F, Losses>(b, shared ? &cases[0].p : nullptr, cases[0].in.dt, cases[0].in.damping_dt,
                           cases[0].in.time);
  for (int k = 0; k < size; k++) {
    Case &c = cases[k];
    // the normal and gap the block derived from the distance, to round-off; the law then runs
    // on exactly those
    CHECK_NEAR(b.gap[k], c.in.gap, 0.0, 1e-14);
    CHECK_NEAR(dot(b.normal(k), c.in.n), 1.0, 0.0, 1e-14);
    c.in.n = b.normal(k);
    c.in.gap = b.gap[k];
    TangentialLosses losses;
    RotationalLosses rotational_losses;
    const PairForce want = contact<F>(c.p, c.in, c.s, Losses ? &losses : nullptr, Losses ? &rotational_losses : nullptr);
    same(b.force<F>(k), want, b.state<F>(k), c.s, F::tangential_damped ? 1e-9 : rtol);
    if constexpr (F::rolling) {
      const PairForce got = b.force<F>(k);
      const RollingPairState state = b.state<F>(k);
      const double scale = std::sqrt(dot(want.moment, want.moment)) + std::sqrt(dot(c.s.rotation.rolling, c.s.rotation.rolling)) +
          std::fabs(c.s.rotation.twisting) + 1e-300;
      const double tol = F::tangential_damped ? 1e-9 : rtol;
      CHECK_NEAR(got.moment.x, want.moment.x, 0.0, tol * scale);
      CHECK_NEAR(got.moment.y, want.moment.y, 0.0, tol * scale);
      CHECK_NEAR(got.moment.z, want.moment.z, 0.0, tol * scale);
      CHECK_NEAR(state.rotation.rolling.x, c.s.rotation.rolling.x, 0.0, tol * scale);
      CHECK_NEAR(state.rotation.rolling.y, c.s.rotation.rolling.y, 0.0, tol * scale);
      CHECK_NEAR(state.rotation.rolling.z, c.s.rotation.rolling.z, 0.0, tol * scale);
      CHECK_NEAR(state.rotation.twisting, c.s.rotation.twisting, 0.0, tol * scale);
      if (Losses) {
        const double lscale = std::fabs(rotational_losses.stiffness) + std::fabs(rotational_losses.slip) +
            std::fabs(rotational_losses.dashpot) + 1e-300;
        CHECK_NEAR(b.loss_rotational_stiffness[k], rotational_losses.stiffness, 0.0, 1e-9 * lscale);
        CHECK_NEAR(b.loss_rotational_slip[k], rotational_losses.slip, 0.0, 1e-9 * lscale);
        CHECK_NEAR(b.loss_rotational_dashpot[k], rotational_losses.dashpot, 0.0, 1e-9 * lscale);
      }
    }
    if (Losses) {
      // the losses are differences of spring energies: their rounding is that of the energy
      const double scale = std::fabs(losses.stiffness) + std::fabs(losses.sliding) + 1e-300 +
          1e-2 * tangential_elastic_energy(c.s.tangential_force, c.p.stiffness_ratio * c.s.normal_stiffness);
      CHECK_NEAR(b.loss_stiffness[k], losses.stiffness, 0.0, 1e-10 * scale);
      CHECK_NEAR(b.loss_sliding[k], losses.sliding, 0.0, 1e-10 * scale);
      if constexpr (F::tangential_damped) {
        CHECK(losses.dashpot >= 0.0);
        // (|force - spring|^2: a difference, rounded at the scale of the force)
        CHECK_NEAR(b.loss_dashpot[k], losses.dashpot, 1e-8, 1e-10 * scale);
      }
    }
  }
}

template <class F> void all_kinds(std::mt19937 &g)
{
  for (int size : {1, 3, 17, block_capacity})
    for (bool shared : {true, false}) {
      compare<F, false>(g, shared, size);
      compare<F, true>(g, shared, size);
    }
}

}    // namespace

int main()
{
  std::mt19937 g(20261220);
  for (int rep = 0; rep < 20; rep++) {
    all_kinds<Features<false, true, true, MaugisRadius, true>>(g);
    all_kinds<Features<false, true, true, MaugisRadius, false>>(g);
    all_kinds<Features<true, true, true, MaugisRadius, true>>(g);
    all_kinds<Features<true, true, false, Willett, true>>(g);
    all_kinds<Features<false, false, true, MaugisRadius, true>>(g);
    all_kinds<Features<false, false, false, MaugisRadius, false>>(g);
    all_kinds<Features<true, true, true, MaugisRadius, true, true>>(g);    // viscous bridges
    all_kinds<Features<true, true, false, MaugisRadius, true, true>>(g);
    all_kinds<Features<true, false, false, Willett, false, true>>(g);
    // the tangential dashpot, at both orders, with and without the normal damping
    all_kinds<Features<false, true, true, MaugisRadius, true, false, true>>(g);
    all_kinds<Features<false, true, false, MaugisRadius, true, false, true>>(g);
    all_kinds<Features<false, true, true, MaugisRadius, false, false, true>>(g);
    all_kinds<Features<true, true, true, MaugisRadius, true, true, true>>(g);
    // rolling and twisting resistance, with and without the dashpots, at both orders
    all_kinds<Features<false, true, true, MaugisRadius, true, false, false, true>>(g);
    all_kinds<Features<false, true, true, MaugisRadius, false, false, true, true>>(g);
    all_kinds<Features<true, true, true, MaugisRadius, true, true, true, true>>(g);
  }
  // the block changes nothing it was not asked to: a sticking pair that did not move keeps its
  // force exactly (no rounding from the vector path)
  {
    using F = Features<false, true, true, MaugisRadius, true>;
    static ContactBlock b;
    std::mt19937 h(3);
    Case c = random_case(h, false);
    c.s.contact = 1.0;
    c.s.tangential_force = {1e-6, 0.0, 0.0};
    c.in.relative_velocity = {};
    c.in.omega_i = c.in.omega_j = {};
    c.in.full_step_correction = {};
    c.in.n = {0.0, 0.0, 1.0};
    c.s.normal_stiffness = 2.0 * c.p.effective_modulus *
        std::sqrt(effective_radius(c.in.radius_i, c.in.radius_j) * -c.in.gap);
    b.size = 1;
    b.radius_i[0] = c.in.radius_i, b.radius_j[0] = c.in.radius_j;
    put_geometry(b, 0, c.in);
    b.reduced_mass[0] = c.in.reduced_mass;
    b.vx[0] = b.vy[0] = b.vz[0] = b.wix[0] = b.wiy[0] = b.wiz[0] = b.wjx[0] = b.wjy[0] = b.wjz[0] = 0.0;
    b.cx[0] = b.cy[0] = b.cz[0] = 0.0;
    b.set_state<F>(0, c.s);
    // one step stores the block's own K_N of this geometry (a K_N computed here could differ
    // in the last bit and rescale the force); the next must keep the force as it is
    contact_block<F, false>(b, &c.p, c.in.dt, c.in.damping_dt, c.in.time);
    b.ftx[0] = 1e-6, b.fty[0] = b.ftz[0] = 0.0;
    contact_block<F, false>(b, &c.p, c.in.dt, c.in.damping_dt, c.in.time);
    CHECK(b.ftx[0] == 1e-6 && b.fty[0] == 0.0 && b.ftz[0] == 0.0);
  }
  return check::report("test_contact_block");
}
