// The stored tracking trajectories that `run` executes: the worm-drive paper's circles
// (section 8.1) and a square.
//
// Circles: radius 150 mm about the canonical endpoint (475, 0, 600) mm, one revolution at the
// paper's 2 s per revolution (2 pi 0.15 m / 2 s = 0.4712 m/s). XY starts at +x and turns
// towards +y, XZ starts at +x towards +z, YZ starts at +y towards +z (as docs/analysis.md).
// Square: 200 mm side about the same centre in the YZ plane, from the corner (475, -100, 500)
// mm along +y first. Each is timed as one S-curve along its arc length (the circle) or one per
// side (the square), so it starts and ends at rest; the paper's circle starts at full speed,
// which no motor can follow from standstill. Evaluated by time, never stored as samples.
//
// The XZ circle is kept as the paper gives it, and the controller refuses it before moving:
// at 45 degrees round the wrist is 574 mm from the shoulder, which needs theta3 = -33.7 deg,
// outside the -145 .. -35 deg range (and its shoulder and forearm axes would need 1.886 rad/s,
// past the motors' 1.759). docs/controller.md records the decision.
#pragma once

#include "tendril/math/vec.hpp"
#include "tendril/motion/cartesian_trajectory.hpp"
#include "tendril/motion/path.hpp"
#include "tendril/port/math.hpp"
#include "tendril/protocol/messages.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace controller {

// Vertices a stored path needs (the square's corners and its return).
constexpr usize k_path_capacity = 5;

template <typename T>
using StoredPath = motion::Path<T, k_path_capacity>;

// Centre of the stored shapes: the canonical endpoint (m).
template <typename T>
constexpr Vec3<T> stored_centre_m() {
  return Vec3<T>{{static_cast<T>(0.475), static_cast<T>(0), static_cast<T>(0.600)}};
}

template <typename T>
constexpr T stored_circle_radius_m() {
  return static_cast<T>(0.150);
}

template <typename T>
constexpr T stored_square_side_m() {
  return static_cast<T>(0.200);
}

// The paper's path speed: one revolution of the 150 mm circle every 2 s (m/s).
template <typename T>
constexpr T stored_path_speed_m_s() {
  return static_cast<T>(2) * math::pi<T>() * stored_circle_radius_m<T>() / static_cast<T>(2);
}

// The geometry of a stored shape. InvalidArgument for an unknown shape.
template <typename T>
inline Status stored_path(protocol::RunShape shape, StoredPath<T>& out) {
  const Vec3<T> c = stored_centre_m<T>();
  const Vec3<T> x{{1, 0, 0}}, y{{0, 1, 0}}, z{{0, 0, 1}};
  const Vec3<T> neg_y{{0, -1, 0}};
  switch (shape) {
    case protocol::RunShape::CircleXy:  // +x towards +y: normal +z
      return motion::circle(c, z, x, stored_circle_radius_m<T>(), static_cast<T>(1), out);
    case protocol::RunShape::CircleXz:  // +x towards +z: normal x cross z = -y
      return motion::circle(c, neg_y, x, stored_circle_radius_m<T>(), static_cast<T>(1), out);
    case protocol::RunShape::CircleYz:  // +y towards +z: normal y cross z = +x
      return motion::circle(c, x, y, stored_circle_radius_m<T>(), static_cast<T>(1), out);
    case protocol::RunShape::Square:
      return motion::square(c, y, z, stored_square_side_m<T>(), out);
  }
  return Status::InvalidArgument;
}

// Plans a stored shape at path speed `speed_m_s` with the path's acceleration and jerk.
template <typename T>
inline Status plan_stored(protocol::RunShape shape, T speed_m_s, T accel_m_s2, T jerk_m_s3,
                          motion::CartesianTrajectory<T, k_path_capacity>& out) {
  StoredPath<T> p;
  const Status s = stored_path(shape, p);
  if (s != Status::Ok) return s;
  return out.plan(p, motion::Timing::SCurve,
                  motion::PathLimits<T>{speed_m_s, accel_m_s2, jerk_m_s3});
}

}  // namespace controller
}  // namespace tendril
