// Pendular bridge laws (law/capillary.h) for an equal-sphere pair, docs/model.md, section 2.
#include "check.h"
#include "law/capillary.h"
#include "law/kernel.h"
#include "law/params.h"

#include <cmath>
#include <initializer_list>
#include <string_view>

using namespace granular_wet;

namespace {

template <class Law> double law_force(double F0, double h, double V, double Rstar)
{
  return Law::force(F0, h, Law::decay(V, Rstar));
}

// Hand formulas with a = diameter, R = a/2 (equal spheres).
double paper_hand(double F0, double h, double V, double a)
{
  return F0 * (1.0 - 1.0 / std::sqrt(1.0 + 2.0 * V / (pi * a * h * h)));
}
double radius_hand(double F0, double h, double V, double a)
{
  const double R = a / 2;
  return F0 * (1.0 - 1.0 / std::sqrt(1.0 + 2.0 * V / (pi * R * h * h)));
}
double willett_hand(double F0, double h, double V, double a)
{
  const double R = a / 2;
  const double S = 0.5 * h * std::sqrt(R / V);
  return F0 / (1.0 + 2.1 * S + 10.0 * S * S);
}

template <class Law> void monotone_and_continuous(double F0, double V, double a, double D0)
{
  const double Rstar = a / 4;
  double prev = law_force<Law>(F0, 1e-12 * a, V, Rstar);
  CHECK_NEAR(prev, F0, 1e-5, 0.0);    // h -> 0+: the contact value F0
  CHECK(prev <= F0);
  bool decreasing = true, positive = true;
  for (int k = 1; k <= 1000; ++k) {
    const double h = D0 * k / 1000.0;
    const double f = law_force<Law>(F0, h, V, Rstar);
    if (!(f < prev)) decreasing = false;
    if (!(f > 0.0)) positive = false;
    prev = f;
  }
  CHECK(decreasing);
  CHECK(positive);
}

}    // namespace

int main()
{
  // Reference grains of docs/model.md, section 2.
  const double a = 1.15e-4, Gamma = 0.073, V = 1e-3 * a * a * a, theta = 0.0;
  const double Rstar = effective_radius(a / 2, a / 2);
  const double F0_hand = pi * Gamma * a * std::cos(theta);
  const double F0 = tensile_strength(Gamma * std::cos(theta), Rstar);
  CHECK_NEAR(F0, F0_hand, 1e-14, 0.0);
  CHECK_NEAR(F0, 2.63737e-5, 1e-5, 0.0);    // pi * 0.073 N/m * 0.115 mm, worked out on paper
  // with a contact angle and unlike spheres: pi Gamma cos(theta) a*, a* = 4 R*
  CHECK_NEAR(tensile_strength(0.05 * std::cos(0.3), effective_radius(1.0, 3.0)),
             pi * 0.05 * std::cos(0.3) * 3.0, 1e-14, 0.0);

  const double D0 = std::cbrt(V);
  CHECK_NEAR(D0, 0.1 * a, 1e-12, 0.0);

  for (double hr : {1e-4, 1e-3, 0.01, 0.05, 0.1}) {
    const double h = hr * a;
    CHECK_NEAR(law_force<MaugisDiameter>(F0, h, V, Rstar), paper_hand(F0, h, V, a), 1e-12, 0.0);
    CHECK_NEAR(law_force<MaugisRadius>(F0, h, V, Rstar), radius_hand(F0, h, V, a), 1e-12, 0.0);
    CHECK_NEAR(law_force<Willett>(F0, h, V, Rstar), willett_hand(F0, h, V, a), 1e-12, 0.0);
  }
  // One value per law worked out with a calculator at h = 0.01 a, V = 1e-3 a^3:
  //   paper : 2V/(pi a h^2) = 2e-3/(pi 1e-4) = 6.3662 -> 1 - 1/sqrt(7.3662) = 0.63155
  //   radius: 12.7324                          -> 1 - 1/sqrt(13.7324) = 0.73015
  //   willett: S = 0.005 sqrt(500) = 0.111803  -> 1/(1 + 0.234787 + 0.125) = 0.73541
  CHECK_NEAR(law_force<MaugisDiameter>(F0, 0.01 * a, V, Rstar) / F0, 0.63155, 2e-5, 0.0);
  CHECK_NEAR(law_force<MaugisRadius>(F0, 0.01 * a, V, Rstar) / F0, 0.73015, 2e-5, 0.0);
  CHECK_NEAR(law_force<Willett>(F0, 0.01 * a, V, Rstar) / F0, 0.73541, 2e-5, 0.0);
  // The radius form holds the bridge more strongly at every gap than the paper form.
  for (double hr : {1e-3, 0.02, 0.1})
    CHECK(law_force<MaugisRadius>(F0, hr * a, V, Rstar) >
          law_force<MaugisDiameter>(F0, hr * a, V, Rstar));

  monotone_and_continuous<MaugisDiameter>(F0, V, a, D0);
  monotone_and_continuous<MaugisRadius>(F0, V, a, D0);
  monotone_and_continuous<Willett>(F0, V, a, D0);

  // The kernel's bridge() applies the selected law with F0 from the pair parameters.
  {
    PairParams p;
    p.effective_modulus = 1e9;
    p.tension_cos = Gamma;
    p.volume = V;
    p.rupture_distance = D0;
    const double h = 0.03 * a;
    const BridgeInput in{h, a / 2, a / 2, 0.0};
    PairState s;
    s.bridge = 1;
    CHECK_NEAR((bridge<Features<true, true, true, MaugisDiameter>>(p, in, s).capillary),
               paper_hand(F0, h, V, a), 1e-12, 0.0);
    CHECK_NEAR((bridge<Features<true, true, true, MaugisRadius>>(p, in, s).capillary),
               radius_hand(F0, h, V, a), 1e-12, 0.0);
    CHECK_NEAR((bridge<Features<true, true, true, Willett>>(p, in, s).capillary),
               willett_hand(F0, h, V, a), 1e-12, 0.0);
    // the default law is the radius form
    CHECK_NEAR((bridge<Features<true, true, true>>(p, in, s).capillary), radius_hand(F0, h, V, a),
               1e-12, 0.0);
    // in contact the attraction is F0 whatever the law
    const ContactInput c{{1, 0, 0}, -1e-6 * a, a / 2, a / 2, 1.0, {}, {}, {}, 0.0, 0.0};
    PairState sc;
    CHECK_NEAR((contact<Features<true, false, false, Willett>>(p, c, sc).capillary), F0, 1e-14, 0.0);
    CHECK(sc.bridge == 1.0);
    // a dried pair (dry scene, or a dry type pair in a wet one) drops the bridge flag of its
    // wet past at its first contact update, and feels no attraction
    PairState dried = sc;
    CHECK((contact<Features<false, false, false>>(p, c, dried).capillary) == 0.0);
    CHECK(dried.bridge == 0.0 && dried.contact == 1.0);
    PairParams dry = p;
    dry.rupture_distance = 0.0;
    dry.tension_cos = 0.0;
    dried = sc;
    CHECK((contact<Features<true, false, false>>(dry, c, dried).capillary) == 0.0);
    CHECK(dried.bridge == 0.0);
  }

  // Names stated in output headers.
  CHECK(std::string_view(MaugisDiameter::name) == "paper");
  CHECK(std::string_view(MaugisRadius::name) == "radius");
  CHECK(std::string_view(Willett::name) == "willett");

  // --- pendular volume range V/a^3 in [1e-4, 8e-3] ----------------------------------------
  CHECK(pendular_volume_ok(1e-3, 1.0));
  CHECK(pendular_volume_ok(1e-4, 1.0));
  CHECK(pendular_volume_ok(8e-3, 1.0));
  CHECK(!pendular_volume_ok(0.99e-4, 1.0));
  CHECK(!pendular_volume_ok(8.1e-3, 1.0));
  CHECK(!pendular_volume_ok(0.0, 1.0));
  CHECK(pendular_volume_ok(1e-3 * a * a * a, a));
  CHECK(!pendular_volume_ok(1e-2 * a * a * a, a));
  CHECK(!pendular_volume_ok(1e-5 * a * a * a, a));

  return check::report("capillary");
}
