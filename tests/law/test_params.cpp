// Material mixing and derived pair parameters (law/params.h), docs/model.md, sections 1, 2 and 6.
#include "check.h"
#include "law/params.h"

#include <cmath>
#include <initializer_list>

using namespace granular_wet;

namespace {

Material glass_wet()
{
  Material m;
  m.young = 70.07e9;
  m.poisson = 0.3;
  m.friction = 0.3;
  m.damping = 0.5;
  m.surface_tension = 0.073;
  m.volume = 1e-3 * std::pow(1.15e-4, 3);
  m.contact_angle = 0.0;
  return m;
}

}    // namespace

int main()
{
  // --- K_T/K_N for equal materials = (2-2nu)/(2-nu) -------------------------------------------
  for (double nu : {0.0, 0.2, 0.3, 0.45}) {
    const double E = 1.7e9;
    CHECK_NEAR(stiffness_ratio(E, nu, E, nu), (2.0 - 2.0 * nu) / (2.0 - nu), 1e-14, 0.0);
    CHECK_NEAR(effective_modulus(E, nu, E, nu), E / (2.0 * (1.0 - nu * nu)), 1e-14, 0.0);
  }
  // nu = 0.3 worked out: 1.4/1.7
  CHECK_NEAR(stiffness_ratio(70e9, 0.3, 70e9, 0.3), 1.4 / 1.7, 1e-14, 0.0);

  // --- unlike materials: Mindlin 1/G* = (2-nu_i)/G_i + (2-nu_j)/G_j, K_T/K_N = 4 G*/E* -------
  {
    const double Ei = 70e9, nui = 0.3, Ej = 210e9, nuj = 0.28;
    const double Gi = 70e9 / 2.6, Gj = 210e9 / 2.56;
    const double Gstar = 1.0 / (1.7 / Gi + 1.72 / Gj);
    const double Estar = 1.0 / (0.91 / 70e9 + (1.0 - 0.0784) / 210e9);
    CHECK_NEAR(shear_modulus(Ei, nui), Gi, 1e-14, 0.0);
    CHECK_NEAR(effective_modulus(Ei, nui, Ej, nuj), Estar, 1e-14, 0.0);
    CHECK_NEAR(stiffness_ratio(Ei, nui, Ej, nuj), 4.0 * Gstar / Estar, 1e-13, 0.0);
    // symmetric in (i, j)
    CHECK_NEAR(stiffness_ratio(Ej, nuj, Ei, nui), stiffness_ratio(Ei, nui, Ej, nuj), 1e-15, 0.0);
  }

  // --- rupture distance D0 = V^(1/3) (1 + theta/2) -------------------------------------------
  CHECK_NEAR(rupture_distance(1e-3, 0.0), 0.1, 1e-14, 0.0);
  CHECK_NEAR(rupture_distance(8.0, 0.5), 2.0 * 1.25, 1e-14, 0.0);
  CHECK_NEAR(rupture_distance(0.027, 0.2), 0.3 * 1.1, 1e-14, 0.0);

  // --- mix() of two equal materials --------------------------------------------------------
  {
    const Material g = glass_wet();
    const PairParams p = mix(g, g, true);
    CHECK_NEAR(p.effective_modulus, 70.07e9 / (2.0 * 0.91), 1e-14, 0.0);
    CHECK_NEAR(p.stiffness_ratio, 1.4 / 1.7, 1e-14, 0.0);
    CHECK_NEAR(p.friction, 0.3, 1e-15, 0.0);
    CHECK_NEAR(p.damping, 0.5, 1e-15, 0.0);
    CHECK_NEAR(p.tension_cos, 0.073, 1e-15, 0.0);
    CHECK_NEAR(p.volume, g.volume, 1e-15, 0.0);
    CHECK_NEAR(p.rupture_distance, 0.1 * 1.15e-4, 1e-13, 0.0);    // D0 = 0.1 a
    CHECK(p.hysteresis);
    CHECK(p.wet());
    CHECK(!mix(g, g, false).hysteresis);

    // with a contact angle: Gamma cos(theta), D0 scaled by 1 + theta/2
    Material w = g;
    w.contact_angle = 0.4;
    const PairParams q = mix(w, w, true);
    CHECK_NEAR(q.tension_cos, 0.073 * std::cos(0.4), 1e-14, 0.0);
    CHECK_NEAR(q.rupture_distance, 0.1 * 1.15e-4 * 1.2, 1e-13, 0.0);
  }

  // --- unlike friction/damping mixed by geometric mean --------------------------------------
  {
    Material a = glass_wet(), b = glass_wet();
    a.friction = 0.2;
    b.friction = 0.8;
    a.damping = 0.1;
    b.damping = 0.4;
    const PairParams p = mix(a, b, true);
    CHECK_NEAR(p.friction, 0.4, 1e-14, 0.0);
    CHECK_NEAR(p.damping, 0.2, 1e-14, 0.0);
  }

  // --- wet x dry = dry ------------------------------------------------------------------
  {
    const Material wet = glass_wet();
    Material dry = glass_wet();
    dry.surface_tension = 0.0;
    dry.volume = 0.0;
    for (const PairParams &p : {mix(wet, dry, true), mix(dry, wet, true), mix(dry, dry, true)}) {
      CHECK(p.rupture_distance == 0.0);
      CHECK(!p.wet());
      CHECK(p.tension_cos == 0.0);
      // the elastic part is still there
      CHECK_NEAR(p.effective_modulus, 70.07e9 / 1.82, 1e-14, 0.0);
    }
  }

  // --- effective radius R* = Ri Rj / (Ri + Rj) ------------------------------------------------
  CHECK_NEAR(effective_radius(1.0, 1.0), 0.5, 1e-15, 0.0);
  CHECK_NEAR(effective_radius(1.0, 3.0), 0.75, 1e-15, 0.0);
  CHECK_NEAR(effective_radius(2.0, 1e12), 2.0, 1e-11, 0.0);    // sphere on a wall

  return check::report("params");
}
