// Time of the contact law per contact: the block loop of law/contact_block.h (vectorised)
// against the same loop with vectorisation switched off, on the same random block of sticking
// and sliding, damped, second-order dry contacts. Prints ns per contact and the ratio.
//   cmake --build build --target bench_contact_block && build/bench_contact_block
#include "law/vectorise.h"    // first, as in pair_granular_wet.cpp

#include "law/contact_block.h"

#include <chrono>
#include <cstdio>
#include <random>

using namespace granular_wet;
using F = Features<false, true, true, MaugisRadius, true>;

// the same loop, compiled without the vectoriser
__attribute__((flatten, optimize("no-tree-vectorize"))) void scalar_block(ContactBlock &b, const PairParams *p,
                                                                          double dt, double time)
{
  for (int k = 0; k < b.size; k++) contact_in_block<F, false>(b, k, *p, dt, dt, time);
}

void vector_block(ContactBlock &b, const PairParams *p, double dt, double time)
{
  contact_block<F, false>(b, p, dt, dt, time);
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
    b.set_state(k, s);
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
  const double scalar = time_per_contact(scalar_block, p);
  const double vector = time_per_contact(vector_block, p);
  std::printf("contact law, dry, damped, friction, time_order 2, blocks of %d (best of 5):\n", block_capacity);
  std::printf("  scalar loop     %7.2f ns per contact\n", scalar);
  std::printf("  vectorised loop %7.2f ns per contact\n", vector);
  std::printf("  ratio           %7.2f\n", scalar / vector);
}
