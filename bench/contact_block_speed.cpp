// Time of the contact law per contact: the block loop of law/contact_block.h (vectorised)
// against the same loop with vectorisation switched off, on the same random block of sticking
// and sliding, damped, second-order contacts, dry and wet, with the parameters shared by the
// block and per pair (the two loops of contact_block). Prints ns per contact and the ratios.
//   cmake --build build --target bench_contact_block && build/bench_contact_block
#include "law/vectorise.h"    // first, as in pair_granular_wet.cpp

#include "law/contact_block.h"

#include <chrono>
#include <cstdio>
#include <random>

using namespace granular_wet;
using Dry = Features<false, true, true, MaugisRadius, true>;
using Wet = Features<true, true, true, MaugisRadius, true>;

// the same loop, compiled without the vectoriser
template <class F>
__attribute__((flatten, optimize("no-tree-vectorize"))) void scalar_block(ContactBlock &b, const PairParams *p,
                                                                          double dt, double time)
{
  for (int k = 0; k < b.size; k++) contact_in_block<F, false>(b, k, *p, dt, dt, time);
}

template <class F> void vector_block(ContactBlock &b, const PairParams *p, double dt, double time)
{
  contact_block<F, false>(b, p, dt, dt, time);
}

// the loop that reads the parameters from the block (pairs of several types)
template <class F> void per_pair_block(ContactBlock &b, const PairParams *p, double dt, double time)
{
  for (int k = 0; k < b.size; k++) b.set_params<F>(k, *p);
  contact_block<F, false>(b, nullptr, dt, dt, time);
}

static void fill(ContactBlock &b, std::mt19937 &g)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  b.size = block_capacity;
  for (int k = 0; k < block_capacity; k++) {
    Vec3 n{u(g), u(g), u(g)};
    n = (1.0 / std::sqrt(dot(n, n))) * n;
    const double distance = 1.0 - 1e-3 * (1.5 + u(g));    // radii 0.5
    b.dx[k] = distance * n.x, b.dy[k] = distance * n.y, b.dz[k] = distance * n.z;
    b.distance_squared[k] = distance * distance;
    b.radius_i[k] = b.radius_j[k] = 0.5;
    b.reduced_mass[k] = 0.25;
    b.vx[k] = 1e-2 * u(g), b.vy[k] = 1e-2 * u(g), b.vz[k] = 1e-2 * u(g);
    b.wix[k] = 1e-2 * u(g), b.wiy[k] = 1e-2 * u(g), b.wiz[k] = 1e-2 * u(g);
    b.wjx[k] = 1e-2 * u(g), b.wjy[k] = 1e-2 * u(g), b.wjz[k] = 1e-2 * u(g);
    b.cx[k] = b.cy[k] = b.cz[k] = 0.0;
    PairState s;
    s.contact = k % 7 ? 1.0 : 0.0;
    s.normal_stiffness = 1e3;
    s.tangential_force = {u(g), u(g), u(g)};
    b.set_state<Features<false, true, true>>(k, s);    // (any kernel without rolling: a PairState)
  }
}

template <class Run> double time_per_contact(Run run, const PairParams &p)
{
  static ContactBlock b;
  std::mt19937 g(1);
  const int repeats = 100000;
  double best = 1e300;
  for (int trial = 0; trial < 5; trial++) {
    fill(b, g);
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < repeats; r++) run(b, &p, 1e-4, r);
    const auto t1 = std::chrono::steady_clock::now();
    const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count() / (double(repeats) * block_capacity);
    best = ns < best ? ns : best;
  }
  return best;
}

int main()
{
  PairParams p;
  p.effective_modulus = 1e6;
  p.stiffness_ratio = 0.8;
  p.friction = 0.3;
  p.damping = 0.8;
  PairParams w = p;
  w.tension_cos = 0.07;
  w.volume = 1e-3;
  w.rupture_distance = 0.1;
  std::printf("contact law, damped, friction, time_order 2, blocks of %d (best of 5), ns per contact:\n",
              block_capacity);
  std::printf("  %-4s %-12s %8s %8s %8s\n", "", "parameters", "scalar", "vector", "ratio");
  auto row = [](const char *name, const char *params, double scalar, double vector) {
    std::printf("  %-4s %-12s %8.2f %8.2f %8.2f\n", name, params, scalar, vector, scalar / vector);
  };
  const double dry_scalar = time_per_contact(scalar_block<Dry>, p);
  row("dry", "shared", dry_scalar, time_per_contact(vector_block<Dry>, p));
  row("dry", "per pair", dry_scalar, time_per_contact(per_pair_block<Dry>, p));
  const double wet_scalar = time_per_contact(scalar_block<Wet>, w);
  row("wet", "shared", wet_scalar, time_per_contact(vector_block<Wet>, w));
  row("wet", "per pair", wet_scalar, time_per_contact(per_pair_block<Wet>, w));
}
