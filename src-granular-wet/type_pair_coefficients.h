// GRANULAR-WET: the pair_coeff values of pair style granular/wet, one record per type pair.
//
// Plain C++ (no LAMMPS), so that tests/law/test_type_pair_coefficients.cpp can call it. The pair
// style parses pair_coeff into a TypePairCoefficients, keeps them here, mixes from here, and writes
// and reads restart files through record(); the checks that name a bad value stay in the pair style
// (they need LAMMPS's error). Each real field is a 2-d array [i][j] over types 1..ntypes (set for
// i <= j, mirrored by the pair style's mixing), because fix adapt changes one in place through
// Pair::extract(): field(name) is that array.
// Units: those of the input (young in pressure, volume in length^3); contact_angle in radians.
#pragma once

#include "law/params.h"

#include <array>
#include <cstddef>
#include <cstring>
#include <vector>

namespace granular_wet {

struct TypePairCoefficients {
  Material material;
  int hysteresis = 1;    // 1: a bridge forms at contact and breaks at the rupture distance
};

class CoefficientTable {
 public:
  // The restart record of one type pair: the reals in the order of real_names, then hysteresis
  // and whether the pair was given explicitly (the record format since restart version 7;
  // version 6 ends the reals at tangential_damping, version 5 at min_gap, versions before 5 at
  // the angle, and versions 2 and 3 held the capillary law between the two integers, now a
  // pair_style setting).
  static constexpr int nreal = 13, nint = 2;
  static constexpr int nreal_before_viscosity = 7;
  static constexpr int nreal_before_tangential_damping = 9;
  static constexpr int nreal_before_rolling = 10;
  static constexpr const char *real_names[nreal] = {
      "young",     "poisson", "friction",           "damping",          "surface_tension",
      "volume",    "angle",   "viscosity",          "min_gap",          "tangential_damping",
      "rolling_friction", "rolling_damping", "twisting"};

  void allocate(int ntypes)
  {
    n = ntypes + 1;
    for (int f = 0; f < nreal; f++) {
      reals[f].assign(static_cast<std::size_t>(n) * n, 0.0);
      rows[f].resize(n);
      for (int i = 0; i < n; i++) rows[f][i] = reals[f].data() + static_cast<std::size_t>(i) * n;
    }
    hysteresis.assign(static_cast<std::size_t>(n) * n, 1);
    explicit_pair.assign(static_cast<std::size_t>(n) * n, 0);
  }

  // pair_coeff I J (i <= j): explicit = the values are the pair's own, not mixed from I I and J J
  void set(int i, int j, const TypePairCoefficients &c, bool is_explicit)
  {
    for (int f = 0; f < nreal; f++) rows[f][i][j] = c.material.*material_field[f];
    hysteresis[at(i, j)] = c.hysteresis;
    explicit_pair[at(i, j)] = is_explicit ? 1 : 0;
  }
  TypePairCoefficients get(int i, int j) const
  {
    TypePairCoefficients c;
    for (int f = 0; f < nreal; f++) c.material.*material_field[f] = rows[f][i][j];
    c.hysteresis = hysteresis[at(i, j)];
    return c;
  }
  bool is_explicit(int i, int j) const { return explicit_pair[at(i, j)] != 0; }

  void record(int i, int j, double *real, int *integer) const
  {
    for (int f = 0; f < nreal; f++) real[f] = rows[f][i][j];
    integer[0] = hysteresis[at(i, j)];
    integer[1] = explicit_pair[at(i, j)];
  }
  // (the caller checks the values, as it checks pair_coeff's)
  void set_record(int i, int j, const double *real, const int *integer)
  {
    for (int f = 0; f < nreal; f++) rows[f][i][j] = real[f];
    hysteresis[at(i, j)] = integer[0];
    explicit_pair[at(i, j)] = integer[1];
  }

  // The [i][j] array of one real field, by its name in real_names, or nullptr.
  double **field(const char *name)
  {
    for (int f = 0; f < nreal; f++)
      if (n > 0 && std::strcmp(name, real_names[f]) == 0) return rows[f].data();
    return nullptr;
  }
  std::size_t bytes() const
  {
    return static_cast<std::size_t>(n) * n * (nreal * sizeof(double) + nint * sizeof(int)) +
        nreal * n * sizeof(double *);
  }

 private:
  static constexpr double Material::*material_field[nreal] = {
      &Material::young,  &Material::poisson,       &Material::friction,  &Material::damping, &Material::surface_tension,
      &Material::volume, &Material::contact_angle, &Material::viscosity, &Material::min_gap,
      &Material::tangential_damping, &Material::rolling_friction, &Material::rolling_damping,
      &Material::twisting};
  std::size_t at(int i, int j) const { return static_cast<std::size_t>(i) * n + j; }

  int n = 0;
  std::array<std::vector<double>, nreal> reals;
  std::array<std::vector<double *>, nreal> rows;
  std::vector<int> hysteresis, explicit_pair;
};

}    // namespace granular_wet
