// The mobile base the LingXtend arm rides on, as a scripted trajectory in the plane: where the
// base is (x, y, yaw in the world frame) at any time, and how fast it moves.
//
// The paper's demonstration (section IV-A3, Fig. 15) holds the arm's end pose fixed in the
// world while the base drives on: the controller asks pose_at(t), turns the world target into
// the base frame (world_to_base) and solves the arm for it. The base is not a physical model:
// its motion is given (constant velocity, or waypoints in time), as a chassis under its own
// velocity control would follow it. Nothing here reads a clock: t is passed in.
//
// Frames: world x, y on the ground, z up; the base frame's x points forward along its heading
// (yaw, counter-clockwise from world x). The arm's rail is mounted along the base's x axis in
// the paper's demonstration (the arm moves along the rail against the base's motion).
#pragma once

#include <vector>

namespace tendril::sim::lingxtend {

struct BasePose {
  double x_m = 0, y_m = 0;
  double yaw_rad = 0;
};

// World-frame velocity of the base.
struct BaseVelocity {
  double vx_m_s = 0, vy_m_s = 0;
  double yaw_rate_rad_s = 0;
};

// A pose the base passes through at time t_s.
struct Waypoint {
  double t_s;
  BasePose pose;
};

// A point in the plane (m).
struct PlanePoint {
  double x_m = 0, y_m = 0;
};

class MobileBase {
 public:
  // Standing still at `pose`.
  explicit MobileBase(BasePose pose = {});
  // From `start` at t = 0 with forward speed `speed_m_s` along its heading and `yaw_rate_rad_s`
  // (a straight line, or a circle of radius speed / yaw rate), for ever.
  static MobileBase constant_velocity(BasePose start, double speed_m_s, double yaw_rate_rad_s);
  // Through `points` (at least one, times strictly increasing), linearly in x, y and yaw
  // between them (yaw the short way round); before the first and after the last it stands at
  // them. std::invalid_argument naming the waypoint otherwise.
  static MobileBase waypoints(std::vector<Waypoint> points);

  BasePose pose_at(double t_s) const;
  BaseVelocity velocity_at(double t_s) const;

 private:
  enum class Kind { Constant, Waypoints };
  Kind kind_ = Kind::Constant;
  BasePose start_;
  double speed_ = 0, yaw_rate_ = 0;
  std::vector<Waypoint> points_;
};

// A world point in the base frame at `base`, and back.
PlanePoint world_to_base(const BasePose& base, PlanePoint world);
PlanePoint base_to_world(const BasePose& base, PlanePoint local);

// The demonstration of the paper (Fig. 15), with its speed assumed (the paper gives none):
// straight ahead along world x at 0.05 m/s, 8 s in all (0.375 m, well inside the 1.2 m rail),
// starting and ending at rest with 0.5 s ramps.
MobileBase paper_demo_base();

}  // namespace tendril::sim::lingxtend
