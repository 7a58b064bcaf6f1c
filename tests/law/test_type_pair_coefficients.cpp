// The pair_coeff table of pair style granular/wet (type_pair_coefficients.h): what is set is
// what is read back, field by field; the restart record has the layout of restart version 7
// (13 reals in the order young, poisson, friction, damping, surface tension, volume, angle,
// viscosity, min_gap, tangential damping, rolling friction, rolling damping, twisting; then
// hysteresis, explicit); and the arrays fix adapt
// writes through are
// the table's own storage.
#include "check.h"
#include "type_pair_coefficients.h"

#include <cstring>

using namespace granular_wet;

namespace {

TypePairCoefficients sample(double scale)
{
  TypePairCoefficients c;
  c.material.young = 1e4 * scale;
  c.material.poisson = 0.3 * scale;
  c.material.friction = 0.4 * scale;
  c.material.damping = 0.8 * scale;
  c.material.surface_tension = 0.07 * scale;
  c.material.volume = 1e-3 * scale;
  c.material.contact_angle = 0.2 * scale;
  c.material.viscosity = 1e-3 * scale;
  c.material.min_gap = 1e-4 * scale;
  c.material.tangential_damping = 0.5 * scale;
  c.material.rolling_friction = 0.05 * scale;
  c.material.rolling_damping = 0.3 * scale;
  c.material.twisting = 1.0;
  c.hysteresis = 0;
  return c;
}

bool same(const TypePairCoefficients &a, const TypePairCoefficients &b)
{
  const Material &m = a.material, &n = b.material;
  return m.young == n.young && m.poisson == n.poisson && m.friction == n.friction &&
      m.damping == n.damping && m.surface_tension == n.surface_tension && m.volume == n.volume &&
      m.contact_angle == n.contact_angle && m.viscosity == n.viscosity && m.min_gap == n.min_gap &&
      m.tangential_damping == n.tangential_damping && m.rolling_friction == n.rolling_friction &&
      m.rolling_damping == n.rolling_damping && m.twisting == n.twisting && a.hysteresis == b.hysteresis;
}

}    // namespace

int main()
{
  CoefficientTable t;
  CHECK(t.field("friction") == nullptr);    // nothing to view before allocate()
  t.allocate(3);
  CHECK(t.field("friction") != nullptr);

  // defaults of an unset cell: hysteresis on, not explicit
  const TypePairCoefficients unset = t.get(2, 3);
  CHECK(unset.hysteresis == 1);
  CHECK(!t.is_explicit(2, 3));

  const TypePairCoefficients a = sample(1.0), b = sample(2.0);
  t.set(1, 2, a, true);
  t.set(3, 3, b, false);
  CHECK(same(t.get(1, 2), a));
  CHECK(same(t.get(3, 3), b));
  CHECK(t.is_explicit(1, 2) && !t.is_explicit(3, 3));
  CHECK(!same(t.get(2, 1), a));    // (the table does not mirror: the pair style mixes [i][j], i <= j)

  // the restart record: the layout of restart version 7 (the law is a pair_style setting), and
  // it round-trips
  double d[CoefficientTable::nreal];
  int k[CoefficientTable::nint];
  t.record(1, 2, d, k);
  const double want[13] = {1e4, 0.3, 0.4, 0.8, 0.07, 1e-3, 0.2, 1e-3, 1e-4, 0.5, 0.05, 0.3, 1.0};
  for (int f = 0; f < 13; f++) CHECK_NEAR(d[f], want[f], 0.0, 0.0);
  CHECK(k[0] == 0 && k[1] == 1);
  CHECK(CoefficientTable::nreal == 13 && CoefficientTable::nint == 2 &&
        CoefficientTable::nreal_before_viscosity == 7 && CoefficientTable::nreal_before_tangential_damping == 9 &&
        CoefficientTable::nreal_before_rolling == 10);
  CoefficientTable u;
  u.allocate(3);
  u.set_record(2, 2, d, k);
  CHECK(same(u.get(2, 2), a) && u.is_explicit(2, 2));

  // fix adapt's view: every named field is the storage get() reads
  for (const char *name : CoefficientTable::real_names) {
    double **view = t.field(name);
    CHECK(view != nullptr);
    view[1][3] = 42.0;
  }
  const Material m = t.get(1, 3).material;
  CHECK(m.young == 42.0 && m.poisson == 42.0 && m.friction == 42.0 && m.damping == 42.0 &&
        m.surface_tension == 42.0 && m.volume == 42.0 && m.contact_angle == 42.0 &&
        m.viscosity == 42.0 && m.min_gap == 42.0 && m.tangential_damping == 42.0);
  CHECK(t.field("hysteresis") == nullptr && t.field("") == nullptr);
  CoefficientTable one;
  one.allocate(1);
  CHECK(t.bytes() > one.bytes() && one.bytes() > 0);    // grows with the number of types
  return check::report("test_type_pair_coefficients");
}
