// GRANULAR-WET: a grain against a wall, as a pair whose partner j is the wall.
//
// The wall is the limit of a grain of infinite mass that does not spin: the same contact and
// bridge laws (kernel.h) apply with m* = m_i, v_j = the wall's velocity at the contact point,
// omega_j = 0, and R_j the wall's radius of curvature there:
//   a plane: R_j = plane_wall_radius, so R* = R_i (to round-off) and the pair axis does not turn
//       as the grain slides (its turn rate is |v_t| / r, r ~ R_j);
//   convex (the outside of a sphere or cylinder of radius R_w): R_j = R_w;
//   concave (the inside of one): R_j = -R_w, so R* = R_i R_w / (R_w - R_i) > R_i and the axis,
//       from the grain's centre towards the wall, turns with the grain about the wall's centre
//       (r = R_i + R_j + gap < 0 in kernel.h's turn rate).
// Sphere on plane: F_N^e = (4/3) E* sqrt(R_i) d^(3/2) and a bridge's F0 = 4 pi R_i Gamma cos(theta),
// twice that of two equal spheres of radius R_i. The wall's material is mixed with the grain's
// by the rules of params.h (mix()).
// Conventions as kernel.h: n from the grain's centre towards the wall, forces on the grain.
#pragma once

#include "kernel.h"

#include <cmath>

namespace granular_wet {

// (R_i R_j / (R_i + R_j) = R_i (1 - R_i / R_j): exact in double for any grain below 1e100)
constexpr double plane_wall_radius = 1e200;

// A plane x_axis = position; the grains are on the side `side` of it: +1 above (a lower wall),
// -1 below (an upper wall).
struct PlaneWall {
  int axis = 2;
  double position = 0.0;
  int side = 1;
  Vec3 velocity{};    // in the wall's plane (a normal part is not a moving plane: not allowed)
};

struct WallGap {
  Vec3 n;       // from the grain's centre towards the wall
  double gap;   // distance from the grain's surface to the plane; < 0: overlap
};

inline double component(const Vec3 &v, int axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }

inline WallGap wall_gap(const PlaneWall &w, const Vec3 &centre, double radius)
{
  WallGap g;
  const double towards = -static_cast<double>(w.side);
  g.n = Vec3{w.axis == 0 ? towards : 0.0, w.axis == 1 ? towards : 0.0, w.axis == 2 ? towards : 0.0};
  g.gap = w.side * (component(centre, w.axis) - w.position) - radius;
  return g;
}

// A region's surface point: x_s - x (`towards`: from the grain's centre to it) and the
// curvature radius there (0: flat, > 0 convex, < 0 concave).
inline WallGap surface_gap(const Vec3 &towards, double radius)
{
  const double distance = std::sqrt(dot(towards, towards));
  return WallGap{(1.0 / distance) * towards, distance - radius};
}

inline double wall_radius(double curvature_radius)
{
  return curvature_radius == 0.0 ? plane_wall_radius : curvature_radius;
}

// The contact law's input for grain i (radius, mass, velocity, spin) touching a wall of radius
// R_j (plane_wall_radius for a plane) that moves at wall_velocity; the corrections are the
// grain's full-step estimates (kernel.h), the wall's are zero.
inline ContactInput wall_contact_input(double wall_radius_j, const Vec3 &wall_velocity, const WallGap &g,
                                       double radius, double mass, const Vec3 &velocity, const Vec3 &spin,
                                       double dt, double time, const Vec3 &velocity_correction = {},
                                       double damping_dt = 0.0, const Vec3 &spin_correction = {})
{
  ContactInput in;
  in.n = g.n;
  in.gap = g.gap;
  in.radius_i = radius;
  in.radius_j = wall_radius_j;
  in.reduced_mass = mass;
  in.relative_velocity = velocity - wall_velocity;
  in.omega_i = spin;
  in.omega_j = Vec3{};
  in.dt = dt;
  in.time = time;
  in.full_step_correction = velocity_correction;
  in.damping_dt = damping_dt;
  in.spin_correction_i = spin_correction;
  return in;
}

}    // namespace granular_wet
