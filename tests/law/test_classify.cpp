// Pair classification and the bridge life cycle with hysteresis (law/kernel.h), docs/model.md, section 2.
#include "check.h"
#include "law/kernel.h"

#include <cmath>
#include <initializer_list>

using namespace granular_wet;

namespace {

using Wet = Features<true, true, true>;
using WetNoFriction = Features<true, false, false>;
using Dry = Features<false, true, true>;

PairParams wet_params(bool hysteresis)
{
  PairParams p;
  p.effective_modulus = 1.0e5;
  p.stiffness_ratio = 1.4 / 1.7;
  p.friction = 0.3;
  p.damping = 0.0;
  p.tension_cos = 0.073;
  p.volume = 1e-3;
  p.rupture_distance = 0.1;    // V^(1/3)
  p.hysteresis = hysteresis;
  return p;
}

bool same_state(const PairState &a, const PairState &b)
{
  return a.tangential_force.x == b.tangential_force.x &&
         a.tangential_force.y == b.tangential_force.y &&
         a.tangential_force.z == b.tangential_force.z &&
         a.normal_stiffness == b.normal_stiffness && a.bridge == b.bridge &&
         a.contact == b.contact && a.bridge_birth == b.bridge_birth &&
         a.contact_birth == b.contact_birth;
}

}    // namespace

int main()
{
  const PairParams hyst = wet_params(true), nohyst = wet_params(false);
  const double D0 = hyst.rupture_distance;
  PairState none, bonded;
  bonded.bridge = 1;

  // --- classify ---------------------------------------------------------------------------
  for (double g : {-0.01, -1e-9, 0.0}) {
    CHECK(classify<Wet>(hyst, g, none) == Category::Contact);
    CHECK(classify<Wet>(hyst, g, bonded) == Category::Contact);
    CHECK(classify<Dry>(hyst, g, none) == Category::Contact);
  }
  for (double g : {1e-9, 0.05, D0}) {
    CHECK(classify<Wet>(hyst, g, none) == Category::None);      // hysteresis: no bridge yet
    CHECK(classify<Wet>(hyst, g, bonded) == Category::Bridge);  // existing bridge persists
    CHECK(classify<Wet>(nohyst, g, none) == Category::Bridge);  // option: form within D0
    CHECK(classify<Dry>(hyst, g, bonded) == Category::None);    // dry features never bridge
    CHECK(classify<Dry>(nohyst, g, none) == Category::None);
  }
  for (double g : {D0 * (1 + 1e-12), 0.2, 10.0}) {
    CHECK(classify<Wet>(hyst, g, bonded) == Category::None);
    CHECK(classify<Wet>(nohyst, g, none) == Category::None);
    CHECK(classify<Wet>(nohyst, g, bonded) == Category::None);
  }
  {    // a dry pair (D0 = 0) under wet features: no bridge at any positive gap
    PairParams dry = hyst;
    dry.rupture_distance = 0.0;
    dry.tension_cos = 0.0;
    dry.volume = 0.0;
    dry.hysteresis = false;
    CHECK(classify<Wet>(dry, 1e-9, bonded) == Category::None);
  }

  // --- full life cycle of a bridge, equal spheres a = 1 ----------------------------------------
  {
    const double a = 1.0, R = a / 2, Rstar = a / 4;
    const double F0 = pi * 0.073 * a;
    const Vec3 n{0.0, 0.0, 1.0};
    PairState s;
    double t = 0.0;
    const double dt = 1e-3;

    auto step = [&](double gap, Vec3 vrel) {
      PairForce f;
      switch (classify<Wet>(hyst, gap, s)) {
        case Category::Contact:
          f = contact<Wet>(hyst, ContactInput{n, gap, R, R, 0.25, vrel, {}, {}, dt, t}, s);
          break;
        case Category::Bridge: f = bridge<Wet>(hyst, BridgeInput{gap, R, R, t}, s); break;
        case Category::None: separate(s); break;
      }
      t += dt;
      return f;
    };

    // 1. approach from inside D0 without having touched: nothing
    for (double g : {0.09, 0.05, 0.001}) {
      const PairForce f = step(g, {0, 0, 1.0});
      CHECK(f.category == Category::None);
      CHECK(f.normal() == 0.0);
      CHECK(s.empty());
    }
    // 2. touch: contact forms the bridge at the contact time, attraction F0 = pi Gamma a
    const double t_touch = t;
    const double d = 1e-4;
    PairForce f = step(-d, {0.3, 0.0, 0.0});    // with some sliding to load the spring
    CHECK(f.category == Category::Contact);
    CHECK(s.bridge == 1.0 && s.contact == 1.0);
    CHECK(s.bridge_birth == t_touch && s.contact_birth == t_touch);
    CHECK_NEAR(f.capillary, F0, 1e-14, 0.0);
    const double Fe = (4.0 / 3.0) * 1.0e5 * std::sqrt(Rstar) * std::pow(d, 1.5);
    CHECK_NEAR(f.elastic, Fe, 1e-12, 0.0);
    CHECK_NEAR(f.normal(), F0 - Fe, 1e-12, 0.0);
    f = step(-d, {0.3, 0.0, 0.0});
    CHECK(s.bridge_birth == t_touch && s.contact_birth == t_touch);    // births are not reset
    CHECK(std::fabs(s.tangential_force.x) > 0.0);
    CHECK(s.normal_stiffness > 0.0);

    // 3. pull apart: the bridge holds at gaps up to D0 with the default (radius) law, R = a/2;
    // contact part reset
    for (double g : {1e-6, 0.02, 0.0999, D0}) {
      f = step(g, {0, 0, -1.0});
      CHECK(f.category == Category::Bridge);
      const double want = F0 * (1.0 - 1.0 / std::sqrt(1.0 + 2.0 * 1e-3 / (pi * (a / 2) * g * g)));
      CHECK_NEAR(f.capillary, want, 1e-12, 0.0);
      CHECK(f.elastic == 0.0 && f.viscous == 0.0);
      CHECK_NEAR(f.normal(), want, 1e-12, 0.0);    // attraction: along +n on i
      CHECK(s.bridge == 1.0 && s.contact == 0.0);
      CHECK(s.bridge_birth == t_touch);
      CHECK(s.tangential_force.x == 0.0 && s.tangential_force.y == 0.0 &&
            s.tangential_force.z == 0.0);
      CHECK(s.normal_stiffness == 0.0);
    }
    // 4. beyond D0: broken and cleared
    f = step(D0 * 1.001, {0, 0, -1.0});
    CHECK(f.category == Category::None);
    CHECK(same_state(s, PairState{}));
    // 5. come back within D0: no force until the next touch
    for (double g : {0.099, 0.01}) {
      f = step(g, {0, 0, 1.0});
      CHECK(f.category == Category::None);
      CHECK(s.empty());
    }
    // 6. touch again: new bridge with a new birth time
    const double t2 = t;
    f = step(-1e-5, {0, 0, 1.0});
    CHECK(f.category == Category::Contact && s.bridge == 1.0 && s.bridge_birth == t2);
  }

  // --- without hysteresis a bridge forms on first approach within D0 ------------------------
  {
    PairState s;
    CHECK(classify<WetNoFriction>(nohyst, 0.05, s) == Category::Bridge);
    const PairForce f = bridge<WetNoFriction>(nohyst, BridgeInput{0.05, 0.5, 0.5, 7.0}, s);
    CHECK(s.bridge == 1.0 && s.bridge_birth == 7.0 && s.contact == 0.0);
    CHECK_NEAR(f.capillary,
               pi * 0.073 * (1.0 - 1.0 / std::sqrt(1.0 + 2e-3 / (pi * 0.5 * 0.05 * 0.05))), 1e-12, 0.0);
  }

  // --- dry features: contact never creates a bridge, even with wet parameters -----------------
  {
    PairState s;
    const ContactInput in{{1, 0, 0}, -1e-4, 0.5, 0.5, 0.25, {}, {}, {}, 1e-3, 3.0};
    const PairForce f = contact<Dry>(hyst, in, s);
    CHECK(f.capillary == 0.0);
    CHECK(s.bridge == 0.0 && s.contact == 1.0 && s.contact_birth == 3.0);
    CHECK(classify<Dry>(hyst, 0.01, s) == Category::None);
  }

  // --- wet features with a dry pair: contact gives no attraction and no bridge ---------------
  {
    PairParams dry = hyst;
    dry.rupture_distance = 0.0;
    dry.tension_cos = 0.0;
    dry.volume = 0.0;
    PairState s;
    const ContactInput in{{1, 0, 0}, -1e-4, 0.5, 0.5, 0.25, {}, {}, {}, 1e-3, 3.0};
    const PairForce f = contact<Wet>(dry, in, s);
    CHECK(f.capillary == 0.0 && s.bridge == 0.0);
  }

  return check::report("classify");
}
