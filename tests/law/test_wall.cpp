// A grain against a plane wall (law/wall.h): the sphere-on-plane forces by hand, friction
// against a sliding wall, rolling without slip, and the wall as the limit of a large grain.
#include "check.h"
#include "law/wall.h"

#include <cmath>

using namespace granular_wet;

namespace {

using All = Features<true, true, true, MaugisRadius, true, false, true>;

Material glass()
{
  Material m;
  m.young = 7e4;
  m.poisson = 0.25;
  m.friction = 0.4;
  m.damping = 0.0;
  m.surface_tension = 0.07;
  m.volume = 1e-3;
  return m;
}

}    // namespace

int main()
{
  const double R = 0.5, mass = 0.6;
  Material wall_material = glass();
  wall_material.young = 2e5;
  wall_material.poisson = 0.3;
  const PairParams p = mix(glass(), wall_material, true);

  // --- a lower wall at z = 1: gap and normal ------------------------------------------------
  PlaneWall lower;
  lower.axis = 2;
  lower.position = 1.0;
  lower.side = 1;
  {
    const WallGap g = wall_gap(lower, Vec3{3.0, -2.0, 1.49}, R);
    CHECK_NEAR(g.gap, -0.01, 1e-12, 0.0);
    CHECK(g.n.x == 0.0 && g.n.y == 0.0 && g.n.z == -1.0);
    PlaneWall upper = lower;
    upper.side = -1;
    upper.position = 4.0;
    const WallGap h = wall_gap(upper, Vec3{0.0, 0.0, 3.2}, R);
    CHECK_NEAR(h.gap, 0.3, 1e-12, 0.0);
    CHECK(h.n.z == 1.0);
  }

  // --- sphere on plane: Hertz with R* = R and E* of the two materials; F0 = 4 pi R Gamma ------
  {
    const double d = 2e-3;
    const WallGap g = wall_gap(lower, Vec3{0.0, 0.0, 1.0 + R - d}, R);
    const ContactInput in = wall_contact_input(plane_wall_radius, lower.velocity, g, R, mass, Vec3{}, Vec3{}, 0.0, 0.0);
    PairState s;
    const PairForce f = contact<All>(p, in, s);
    const double Estar = 1.0 / ((1.0 - 0.25 * 0.25) / 7e4 + (1.0 - 0.3 * 0.3) / 2e5);
    CHECK_NEAR(f.elastic, (4.0 / 3.0) * Estar * std::sqrt(R) * std::pow(d, 1.5), 1e-12, 0.0);
    CHECK_NEAR(f.capillary, 4.0 * pi * R * 0.07, 1e-12, 0.0);
    CHECK(s.bridge == 1.0 && s.contact == 1.0);
    // the force on the grain pushes it away from the wall: normal() n points up
    CHECK(f.normal() * g.n.z > 0.0);

    // the bridge when the grain has left the wall, with R* = R
    const double h = 0.02;
    const BridgeInput b{h, R, plane_wall_radius, 1.0};
    const PairForce fb = bridge<All>(p, b, s);
    const double F0 = 4.0 * pi * R * 0.07;
    CHECK_NEAR(fb.capillary, MaugisRadius::force(F0, h, MaugisRadius::decay(1e-3, R)), 1e-12, 0.0);
    CHECK(classify<All>(p, p.rupture_distance * 1.0001, s) == Category::None);
    CHECK(classify<All>(p, p.rupture_distance * 0.9999, s) == Category::Bridge);
  }

  // --- a wall sliding under a grain pressed on it: the friction reaches mu F_N^e, along the wall
  {
    PlaneWall moving = lower;
    moving.velocity = Vec3{0.3, 0.0, 0.0};
    const double d = 2e-3, dt = 1e-4;
    PairState s;
    PairForce f;
    for (int step = 0; step < 400; step++) {
      const WallGap g = wall_gap(moving, Vec3{0.0, 0.0, 1.0 + R - d}, R);
      f = contact<All>(p, wall_contact_input(plane_wall_radius, moving.velocity, g, R, mass, Vec3{}, Vec3{}, dt, step * dt), s);
    }
    CHECK(f.sliding);
    CHECK_NEAR(std::sqrt(dot(f.tangential, f.tangential)), p.friction * f.elastic, 1e-9, 0.0);
    CHECK(f.tangential.x > 0.0);    // dragged along with the wall
    CHECK(f.tangential.z == 0.0);   // in the wall's plane: the axis of a plane never turns
    CHECK_NEAR(f.lever_i, R, 1e-12, 0.0);
  }

  // --- rolling without slip on a resting wall: no spring builds up ----------------------------
  {
    const double u = 0.2, d = 2e-3, dt = 1e-4;
    PairState s;
    PairForce f;
    for (int step = 0; step < 200; step++) {
      const Vec3 centre{u * step * dt, 0.0, 1.0 + R - d};
      const WallGap g = wall_gap(lower, centre, R);
      f = contact<All>(p, wall_contact_input(plane_wall_radius, lower.velocity, g, R, mass, Vec3{u, 0.0, 0.0}, Vec3{0.0, u / R, 0.0}, dt,
                                             step * dt), s);
    }
    CHECK(std::sqrt(dot(f.tangential, f.tangential)) < 1e-12 * f.elastic);
  }

  // --- the wall is the limit of a large grain: a grain of radius 1e7 R gives the same forces to
  // about R / R_j ------------------------------------------------------------------------
  {
    const double d = 2e-3, dt = 1e-4, big = 1e7 * R;
    PairState s_wall, s_big;
    PairForce fw, fg;
    for (int step = 0; step < 100; step++) {
      const Vec3 v{0.05, -0.02, -0.001};
      const Vec3 w{0.3, 0.1, -0.2};
      const WallGap g = wall_gap(lower, Vec3{0.0, 0.0, 1.0 + R - d}, R);
      fw = contact<All>(p, wall_contact_input(plane_wall_radius, lower.velocity, g, R, mass, v, w, dt, step * dt), s_wall);
      ContactInput in = wall_contact_input(plane_wall_radius, lower.velocity, g, R, mass, v, w, dt, step * dt);
      in.radius_j = big;
      fg = contact<All>(p, in, s_big);
    }
    CHECK_NEAR(fw.elastic, fg.elastic, 1e-6, 0.0);
    CHECK_NEAR(fw.capillary, fg.capillary, 1e-6, 0.0);
    CHECK_NEAR(fw.tangential.x, fg.tangential.x, 1e-6, 1e-12 * fw.elastic);
    CHECK_NEAR(fw.tangential.y, fg.tangential.y, 1e-6, 1e-12 * fw.elastic);
    CHECK(std::sqrt(dot(fw.tangential, fw.tangential)) > 1e-3 * fw.elastic);
  }
  // --- inside a sphere of radius Rc (LAMMPS's regions give a sphere's inside -Rc): R* = R Rc / (Rc - R)
  {
    const double Rc = 3.0, d = 2e-3;
    const WallGap g = surface_gap(Vec3{R - d, 0.0, 0.0}, R);    // the surface point along +x
    CHECK_NEAR(g.gap, -d, 1e-12, 0.0);
    PairState s;
    const PairForce f =
        contact<All>(p, wall_contact_input(wall_radius(-Rc), Vec3{}, g, R, mass, Vec3{}, Vec3{}, 0.0, 0.0), s);
    const double Estar = 1.0 / ((1.0 - 0.25 * 0.25) / 7e4 + (1.0 - 0.3 * 0.3) / 2e5);
    const double Rstar = R * Rc / (Rc - R);
    CHECK_NEAR(f.elastic, (4.0 / 3.0) * Estar * std::sqrt(Rstar) * std::pow(d, 1.5), 1e-12, 0.0);
    CHECK_NEAR(f.capillary, 4.0 * pi * Rstar * 0.07, 1e-12, 0.0);
    CHECK(wall_radius(0.0) == plane_wall_radius && wall_radius(2.0) == 2.0);

    // outside it (convex, +Rc): R* = R Rc / (Rc + R)
    PairState u;
    const PairForce fo =
        contact<All>(p, wall_contact_input(wall_radius(Rc), Vec3{}, g, R, mass, Vec3{}, Vec3{}, 0.0, 0.0), u);
    CHECK_NEAR(fo.elastic, (4.0 / 3.0) * Estar * std::sqrt(R * Rc / (Rc + R)) * std::pow(d, 1.5), 1e-12, 0.0);
  }
  return check::report("test_wall");
}
