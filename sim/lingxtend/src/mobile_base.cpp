// The scripted mobile base (mobile_base.hpp).
#include "tendril/sim/lingxtend/mobile_base.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace tendril::sim::lingxtend {
namespace {

constexpr double k_pi = std::numbers::pi;

// a wrapped to (-pi, pi].
double wrap(double a) {
  a = std::remainder(a, 2 * k_pi);
  return a <= -k_pi ? a + 2 * k_pi : a;
}

}  // namespace

MobileBase::MobileBase(BasePose pose) : start_(pose) {}

MobileBase MobileBase::constant_velocity(BasePose start, double speed_m_s, double yaw_rate_rad_s) {
  if (!std::isfinite(speed_m_s) || !std::isfinite(yaw_rate_rad_s)) {
    throw std::invalid_argument("mobile base: speed and yaw rate must be finite");
  }
  MobileBase b(start);
  b.speed_ = speed_m_s;
  b.yaw_rate_ = yaw_rate_rad_s;
  return b;
}

MobileBase MobileBase::waypoints(std::vector<Waypoint> points) {
  if (points.empty()) throw std::invalid_argument("mobile base: no waypoints");
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (!(points[i].t_s > points[i - 1].t_s)) {
      throw std::invalid_argument("mobile base: waypoint " + std::to_string(i) + " at " +
                                  std::to_string(points[i].t_s) + " s is not after waypoint " +
                                  std::to_string(i - 1) + " at " +
                                  std::to_string(points[i - 1].t_s) + " s");
    }
  }
  MobileBase b(points.front().pose);
  b.kind_ = Kind::Waypoints;
  b.points_ = std::move(points);
  return b;
}

BasePose MobileBase::pose_at(double t_s) const {
  if (kind_ == Kind::Constant) {
    const double yaw = start_.yaw_rad + yaw_rate_ * t_s;
    BasePose p{start_.x_m, start_.y_m, wrap(yaw)};
    if (std::fabs(yaw_rate_) < 1e-12) {
      p.x_m += speed_ * t_s * std::cos(start_.yaw_rad);
      p.y_m += speed_ * t_s * std::sin(start_.yaw_rad);
    } else {
      const double r = speed_ / yaw_rate_;
      p.x_m += r * (std::sin(yaw) - std::sin(start_.yaw_rad));
      p.y_m -= r * (std::cos(yaw) - std::cos(start_.yaw_rad));
    }
    return p;
  }
  if (t_s <= points_.front().t_s) return points_.front().pose;
  if (t_s >= points_.back().t_s) return points_.back().pose;
  std::size_t i = 1;
  while (points_[i].t_s < t_s) ++i;
  const Waypoint& a = points_[i - 1];
  const Waypoint& b = points_[i];
  const double s = (t_s - a.t_s) / (b.t_s - a.t_s);
  const double dyaw = wrap(b.pose.yaw_rad - a.pose.yaw_rad);
  return BasePose{a.pose.x_m + s * (b.pose.x_m - a.pose.x_m),
                  a.pose.y_m + s * (b.pose.y_m - a.pose.y_m), wrap(a.pose.yaw_rad + s * dyaw)};
}

BaseVelocity MobileBase::velocity_at(double t_s) const {
  if (kind_ == Kind::Constant) {
    const double yaw = start_.yaw_rad + yaw_rate_ * t_s;
    return BaseVelocity{speed_ * std::cos(yaw), speed_ * std::sin(yaw), yaw_rate_};
  }
  if (t_s < points_.front().t_s || t_s >= points_.back().t_s || points_.size() < 2) {
    return BaseVelocity{};
  }
  std::size_t i = 1;
  while (points_[i].t_s <= t_s) ++i;
  const Waypoint& a = points_[i - 1];
  const Waypoint& b = points_[i];
  const double dt = b.t_s - a.t_s;
  return BaseVelocity{(b.pose.x_m - a.pose.x_m) / dt, (b.pose.y_m - a.pose.y_m) / dt,
                      wrap(b.pose.yaw_rad - a.pose.yaw_rad) / dt};
}

PlanePoint world_to_base(const BasePose& base, PlanePoint world) {
  const double dx = world.x_m - base.x_m, dy = world.y_m - base.y_m;
  const double c = std::cos(base.yaw_rad), s = std::sin(base.yaw_rad);
  return PlanePoint{c * dx + s * dy, -s * dx + c * dy};
}

PlanePoint base_to_world(const BasePose& base, PlanePoint local) {
  const double c = std::cos(base.yaw_rad), s = std::sin(base.yaw_rad);
  return PlanePoint{base.x_m + c * local.x_m - s * local.y_m,
                    base.y_m + s * local.x_m + c * local.y_m};
}

MobileBase paper_demo_base() {
  // Ramps approximated by waypoints every 0.1 s (constant acceleration 0.1 m/s^2 over 0.5 s).
  std::vector<Waypoint> w;
  const double v = 0.05, ramp = 0.5, cruise = 8.0 - ramp, a = v / ramp;
  for (int i = 0; i <= 5; ++i) {
    const double t = 0.1 * i;
    w.push_back({t, BasePose{0.5 * a * t * t, 0, 0}});
  }
  const double x_ramp = 0.5 * a * ramp * ramp;
  const double x_cruise_end = x_ramp + v * (cruise - ramp);
  w.push_back({cruise, BasePose{x_cruise_end, 0, 0}});
  for (int i = 1; i <= 5; ++i) {
    const double t = 0.1 * i;
    w.push_back({cruise + t, BasePose{x_cruise_end + v * t - 0.5 * a * t * t, 0, 0}});
  }
  return MobileBase::waypoints(std::move(w));
}

}  // namespace tendril::sim::lingxtend
