// The motions the LingXtend controller runs, and how a planner's verdict becomes a Fault.
//
//   Joints     one synchronised S-curve of the six inputs (lingxtend_trajectory.hpp)
//   Line       `move` in scurve mode: the tool tip on the straight line, its distance along it
//              one rest-to-rest S-curve, the inputs from the IK every cycle (continuous). The
//              redundancy (one degree, lingxtend_ik.hpp) is resolved by taking, at each point,
//              the member of the family nearest the configuration part way from the start's to
//              the goal's (the IK policy's pick), in proportion to the distance along the line.
//   Linear10   `move` in linear10 mode, the paper's (section IV.C): ten points on the line,
//              each solved once, a joint-space S-curve from rest to rest between consecutive
//              points (the tip leaves the line between them and stops at each)
//   Rotate     the tool about its fixed tip (lingxtend_rotate_about.hpp)
//   Duck       lower, pass under the bar, rise (lingxtend_duck.hpp)
//   Hold       the tool's world pose kept while the base moves (lingxtend_controller_cycle.hpp)
//
// Everything is fixed capacity; a motion is planned whole when its command arrives, and
// refused then if any part of it leaves a limit.
#pragma once

#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_duck.hpp"
#include "tendril/arms/lingxtend_ik.hpp"
#include "tendril/arms/lingxtend_rotate_about.hpp"
#include "tendril/arms/lingxtend_trajectory.hpp"
#include "tendril/controller/fault.hpp"
#include "tendril/math/vec.hpp"
#include "tendril/motion/axis_profile.hpp"
#include "tendril/motion/otg.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace controller {
namespace lx {

enum class MotionKind : u8 { None = 0, Joints, Line, Linear10, Rotate, Duck, Hold };

// Points of a linear10 move (the paper's count).
constexpr usize k_linear_points = 10;

// The straight line of a continuous `move`: the tip at distance s along it, the pitch and
// roll interpolated with s.
template <typename T>
struct LinePlan {
  Vec3<T> from_m;
  Vec3<T> to_m;
  T length_m;
  T pitch0_rad, pitch1_rad;
  T roll0_rad, roll1_rad;
  lingxtend::Inputs<T> q0, q1;  // the start's configuration and the goal's (the IK policy's)
  motion::AxisProfile<T> path;  // s (m) from 0 to length_m

  lingxtend::Target<T> target_at(T s) const {
    const T u = length_m > 0 ? math::clamp(s / length_m, static_cast<T>(0), static_cast<T>(1))
                             : static_cast<T>(1);
    return lingxtend::Target<T>{from_m + u * (to_m - from_m),
                                pitch0_rad + u * (pitch1_rad - pitch0_rad),
                                roll0_rad + u * (roll1_rad - roll0_rad)};
  }
  // The configuration the member at s is drawn toward: q0 to q1 in proportion (the angles the
  // short way round).
  lingxtend::Inputs<T> reference_at(T s) const {
    const T u = length_m > 0 ? math::clamp(s / length_m, static_cast<T>(0), static_cast<T>(1))
                             : static_cast<T>(1);
    lingxtend::Inputs<T> q = q0;
    for (usize i = 0; i < 6; ++i) {
      const T d = i < 2 ? q1[i] - q0[i] : math::wrap_angle(q1[i] - q0[i]);
      q[i] = q0[i] + u * d;
    }
    return q;
  }
};

template <typename T>
struct LinearPoints {
  lingxtend::Inputs<T> q[k_linear_points];  // the inputs at each point, solved once
  usize segment;                            // the one running: from q[segment - 1] (or the
                                            // start) to q[segment]
};

// What a slider, joint or linkage limit is called in a Detail (lingxtend_commands.hpp):
// sliders and the gap in mm, the joints and the links' elevation in deg.
template <typename T>
inline Fault<T> limit_fault(const lingxtend::LimitViolation<T>& v, Status s) {
  using lingxtend::Constraint;
  const T mm = static_cast<T>(1000);
  const T bound = v.value < v.min ? v.min : v.max;
  switch (v.constraint) {
    case Constraint::Reach:
      // Two reaches (lingxtend_ik.hpp, solve()): the apex's height, whose range starts above
      // the links' pivots (detail index 1, the bound it misses), or the tip's distance across
      // the rail, whose range starts at 0 (index 0, the most the serial part reaches).
      if (v.min > 0) return make_fault(Status::OutOfReach, 1, v.value * mm, bound * mm);
      return make_fault(Status::OutOfReach, 0, v.value * mm, v.max * mm);
    case Constraint::RailStart:
    case Constraint::RailEnd:
      return make_fault(s, static_cast<i8>(v.input), v.value * mm, bound * mm);
    case Constraint::SliderGap:
      return make_fault(s, 7, v.value * mm, bound * mm);
    case Constraint::LinkageMargin:
      return make_fault(s, 8, math::rad_to_deg(v.value), math::rad_to_deg(bound));
    case Constraint::JointRange:
      return make_fault(s, static_cast<i8>(v.input), math::rad_to_deg(v.value),
                        math::rad_to_deg(bound));
    case Constraint::None:
      break;
  }
  return make_fault(s, 0, v.value, bound);
}

// A planner's verdict (lingxtend_trajectory.hpp) as the Fault a refusal names.
template <typename T>
inline Fault<T> check_fault(const lingxtend::MotionCheck<T>& c) {
  using lingxtend::Quantity;
  const T mm = static_cast<T>(1000);
  switch (c.quantity) {
    case Quantity::Position: {
      const lingxtend::LimitViolation<T> v{true, c.constraint, c.input, c.value, c.min, c.max};
      return limit_fault(v, Status::JointLimit);
    }
    case Quantity::Velocity:
    case Quantity::Acceleration: {
      const bool slider = c.input == 1 || c.input == 2;
      const T k = slider ? mm : math::rad_to_deg(static_cast<T>(1));
      const i8 add = c.quantity == Quantity::Acceleration ? 10 : 0;
      return make_fault(Status::Infeasible, static_cast<i8>(c.input + add), c.value * k, c.max * k);
    }
    case Quantity::Clearance:
      return make_fault(Status::Infeasible, 9, c.value * mm, c.max * mm);
    case Quantity::TipDrift:
    case Quantity::OrientationDrift:
      return make_fault(Status::Infeasible, 10, c.value * mm, c.max * mm);
    case Quantity::None:
      break;
  }
  return make_fault(c.status == Status::Ok ? Status::Infeasible : c.status,
                    static_cast<i8>(c.input), static_cast<T>(0), static_cast<T>(0));
}

}  // namespace lx
}  // namespace controller
}  // namespace tendril
