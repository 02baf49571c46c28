// Obstacles for collision experiments: stiff spring-dampers that push on the arm's endpoint
// while it is inside them.
//
// A half-space (a wall, a table) or a sphere (a branch, a person's arm). With penetration
// depth d >= 0 along the outward normal n and the endpoint's velocity v, the force on the
// endpoint is
//   F = max(0, k d - c (v . n)) n
// (it pushes out, never pulls; the damping acts only while in contact). A controller driving
// into one sees the motion stall, the motor current rise to the stall current and the contact
// force grow until the motor's torque and the force balance.
#pragma once

#include "tendril/math/vec.hpp"
#include "tendril/port/types.hpp"

namespace tendril::sim {

struct Obstacle {
  enum class Shape : u8 { HalfSpace = 0, Sphere = 1 };
  Shape shape;
  Vec3<double> point_m;   // half-space: a point on its surface; sphere: the centre (m)
  Vec3<double> normal;    // half-space: unit normal pointing out of the solid, into free space
  double radius_m;        // sphere only
  double stiffness_n_m;   // k
  double damping_n_s_m;   // c
};

// The solid side of the plane through `point_m` with outward normal `normal` (normalised here).
Obstacle half_space(const Vec3<double>& point_m, const Vec3<double>& normal,
                    double stiffness_n_m = 2.0e4, double damping_n_s_m = 50.0);

// A solid sphere.
Obstacle sphere(const Vec3<double>& centre_m, double radius_m, double stiffness_n_m = 2.0e4,
                double damping_n_s_m = 50.0);

struct Contact {
  bool touching;
  double penetration_m;
  Vec3<double> force_n;  // on the endpoint, base frame
};

// Contact of the endpoint at p (m) moving at v (m/s) with obstacle o.
Contact contact(const Obstacle& o, const Vec3<double>& p_m, const Vec3<double>& v_m_s);

}  // namespace tendril::sim
