// Hertz normal elasticity (law/hertz.h), checked against hand formulas (docs/model.md, section 1).
#include "check.h"
#include "law/hertz.h"
#include "law/params.h"

#include <cmath>
#include <initializer_list>

using namespace granular_wet;

namespace {

double hand_force(double Estar, double Rstar, double d)
{
  return (4.0 / 3.0) * Estar * std::sqrt(Rstar) * std::pow(d, 1.5);
}

// Composite Simpson rule for F(x) on [0, d].
template <class Fn> double simpson(Fn f, double lo, double hi, int n)
{
  const double h = (hi - lo) / n;
  double s = f(lo) + f(hi);
  for (int k = 1; k < n; ++k) s += (k % 2 ? 4.0 : 2.0) * f(lo + k * h);
  return s * h / 3.0;
}

}    // namespace

int main()
{
  // --- general pair: (4/3) E* sqrt(R*) d^1.5 with E*, R* computed by hand here -------------
  {
    const double Ei = 70.0e9, nui = 0.3, Ej = 200.0e9, nuj = 0.25;
    const double Ri = 1.0e-4, Rj = 3.0e-4;
    const double Estar_hand = 1.0 / ((1.0 - 0.09) / 70.0e9 + (1.0 - 0.0625) / 200.0e9);
    const double Rstar_hand = 1.0e-4 * 3.0e-4 / 4.0e-4;    // 7.5e-5
    CHECK_NEAR(effective_modulus(Ei, nui, Ej, nuj), Estar_hand, 1e-14, 0.0);
    CHECK_NEAR(effective_radius(Ri, Rj), Rstar_hand, 1e-14, 0.0);
    for (double d : {1e-9, 3.7e-8, 2e-6}) {
      const HertzResult r = elastic_normal_force(Estar_hand, Rstar_hand, d);
      CHECK_NEAR(r.force, hand_force(Estar_hand, Rstar_hand, d), 1e-13, 0.0);
      CHECK_NEAR(r.stiffness, 2.0 * Estar_hand * std::sqrt(Rstar_hand * d), 1e-13, 0.0);
    }
    // a numerical value worked out on paper: E* = 55.7239e9 Pa ... compute a fixed number
    // independently: d = 1e-8, F = 4/3 * E* * sqrt(7.5e-5) * 1e-12
    const double F = elastic_normal_force(Estar_hand, Rstar_hand, 1e-8).force;
    CHECK_NEAR(F, 4.0 / 3.0 * Estar_hand * 8.660254037844386e-3 * 1e-12, 1e-12, 0.0);
  }

  // --- equal spheres: F = (Etilde sqrt(a) / 3) d^1.5, Etilde = E/(1-nu^2) -----------------
  {
    const double E = 70.07e9, nu = 0.3, a = 1.15e-4;
    const double Etilde = E / (1.0 - nu * nu);
    CHECK_NEAR(Etilde, 77.0e9, 1e-3, 0.0);    // the reference glass
    const double Estar = effective_modulus(E, nu, E, nu);
    CHECK_NEAR(Estar, Etilde / 2.0, 1e-14, 0.0);
    const double Rstar = effective_radius(a / 2, a / 2);
    CHECK_NEAR(Rstar, a / 4, 1e-15, 0.0);
    for (double rel : {1e-6, 1e-4, 1e-2}) {
      const double d = rel * a;
      const double want = Etilde * std::sqrt(a) / 3.0 * std::pow(d, 1.5);
      CHECK_NEAR(elastic_normal_force(Estar, Rstar, d).force, want, 1e-12, 0.0);
    }
  }

  // --- stiffness = dF/dd by central difference ---------------------------------------------
  {
    const double Estar = 3.3e7, Rstar = 0.37;
    for (double d : {1e-5, 1e-3, 0.02}) {
      const double h = 1e-5 * d;
      const double dF = (elastic_normal_force(Estar, Rstar, d + h).force -
                         elastic_normal_force(Estar, Rstar, d - h).force) /
          (2.0 * h);
      CHECK_NEAR(elastic_normal_force(Estar, Rstar, d).stiffness, dF, 1e-8, 0.0);
    }
    // zero overlap: no force, no stiffness
    const HertzResult z = elastic_normal_force(Estar, Rstar, 0.0);
    CHECK(z.force == 0.0 && z.stiffness == 0.0);
  }

  // --- energy = integral_0^d F(x) dx ----------------------------------------------------------
  {
    const double Estar = 3.3e7, Rstar = 0.37;
    for (double d : {1e-4, 5e-3, 0.03}) {
      const double integral = simpson(
          [&](double x) { return elastic_normal_force(Estar, Rstar, x).force; }, 0.0, d, 20000);
      const double F = elastic_normal_force(Estar, Rstar, d).force;
      CHECK_NEAR(elastic_normal_energy(F, d), integral, 1e-8, 0.0);
      // and the closed form (8/15) E* sqrt(R*) d^2.5
      CHECK_NEAR(elastic_normal_energy(F, d), 8.0 / 15.0 * Estar * std::sqrt(Rstar) * std::pow(d, 2.5),
                 1e-12, 0.0);
    }
  }

  return check::report("hertz");
}
