// The LingXtend controller's safety monitors. Each compares one thing with its limit and
// returns a Fault naming the servo or axis (lingxtend_commands.hpp numbers them: 1 slider 1,
// 2 slider 2, 3..6 theta1..theta4, 7 the sliders' gap), the value and the limit in protocol
// units (mm, deg). The controller latches the first into its alarm and quick-stops the
// drives (lingxtend_controller_cycle.hpp).
//
//   check_bus               ServoTimeout 600, ServoFault 601, BusOverload 602, MalformedFrame
//                           603: the HAL's report of the bus, and each drive's fault bit
//   check_feedback          EncoderImplausible 518: a drive reported a value that is not finite
//   check_measured_limits   SoftLimit 510: a slider past its travel, the gap outside
//                           [minimum gap, the linkage margin's], a joint past its range, by
//                           more than the margin
//   check_following         FollowingError 512: |setpoint - measurement| over the limit
#pragma once

#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_model.hpp"
#include "tendril/controller/fault.hpp"
#include "tendril/controller/servo_hal.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace controller {
namespace lx {

// The axis number of servo i (0-based): 1..6, or 0 when the fault is not one drive's.
inline i8 servo_axis(u8 i) {
  return static_cast<i8>(i < k_servo_axes ? i + 1 : 0);
}

// A bus fault from the HAL's report, else the first drive whose fault bit is set. Detail: the
// servo and, for ServoFault, its EMCY error code as the value.
template <typename T>
inline Fault<T> check_bus(const BusReport& r, const ServoFeedback<T> (&fb)[k_servo_axes]) {
  if (r.status != Status::Ok) {
    return make_fault(r.status, servo_axis(r.axis), static_cast<T>(r.error_code),
                      static_cast<T>(0));
  }
  for (u8 i = 0; i < k_servo_axes; ++i) {
    if (fb[i].fault) {
      return make_fault(Status::ServoFault, servo_axis(i), static_cast<T>(fb[i].error_code),
                        static_cast<T>(0));
    }
  }
  return no_fault<T>();
}

// The first drive whose position or velocity is not a finite number.
template <typename T>
inline Fault<T> check_feedback(const ServoFeedback<T> (&fb)[k_servo_axes]) {
  for (u8 i = 0; i < k_servo_axes; ++i) {
    if (!math::isfinite(fb[i].position) || !math::isfinite(fb[i].velocity)) {
      return make_fault(Status::EncoderImplausible, servo_axis(i), static_cast<T>(0),
                        static_cast<T>(0));
    }
  }
  return no_fault<T>();
}

// The limits a measured configuration must keep (m, rad), from the model.
template <typename T>
struct MeasuredLimits {
  lingxtend::Range<T> slider[2];  // each carriage's end nearer A
  lingxtend::Range<T> gap;        // free space between the carriages: [minimum, linkage margin]
  lingxtend::Range<T> joint[4];
  T carriage_m;  // e3: gap = s2 - s1 - e3
};

template <typename T>
inline MeasuredLimits<T> measured_limits(const lingxtend::Model<T>& m) {
  MeasuredLimits<T> l{};
  const T span_min = lingxtend::min_span(m);
  l.slider[0] =
      lingxtend::Range<T>{static_cast<T>(0), m.rail_length_m - m.slider_length_m - span_min};
  l.slider[1] = lingxtend::Range<T>{span_min, m.rail_length_m - m.slider_length_m};
  l.gap = lingxtend::Range<T>{m.min_gap_m, lingxtend::max_span(m) - m.slider_length_m};
  for (usize j = 0; j < 4; ++j) l.joint[j] = m.joint_rad[j];
  l.carriage_m = m.slider_length_m;
  return l;
}

// SoftLimit: the first of slider 1, slider 2, the gap, theta1..theta4 outside its range by
// more than the margin (m for the sliders and the gap, rad for the joints). Detail: the axis,
// the value and the bound it passed (mm, deg).
template <typename T>
inline Fault<T> check_measured_limits(const MeasuredLimits<T>& l, const lingxtend::Inputs<T>& q,
                                      T margin_m, T margin_rad) {
  const T mm = static_cast<T>(1000);
  for (usize i = 0; i < 2; ++i) {
    const lingxtend::Range<T>& r = l.slider[i];
    if (q[i] < r.min - margin_m || q[i] > r.max + margin_m) {
      return make_fault(Status::SoftLimit, static_cast<i8>(i + 1), q[i] * mm,
                        (q[i] < r.min ? r.min : r.max) * mm);
    }
  }
  const T gap = q[1] - q[0] - l.carriage_m;
  if (gap < l.gap.min - margin_m || gap > l.gap.max + margin_m) {
    return make_fault(Status::SoftLimit, 7, gap * mm,
                      (gap < l.gap.min ? l.gap.min : l.gap.max) * mm);
  }
  for (usize j = 0; j < 4; ++j) {
    const lingxtend::Range<T>& r = l.joint[j];
    const T a = q[2 + j];
    if (a < r.min - margin_rad || a > r.max + margin_rad) {
      return make_fault(Status::SoftLimit, static_cast<i8>(j + 3), math::rad_to_deg(a),
                        math::rad_to_deg(a < r.min ? r.min : r.max));
    }
  }
  return no_fault<T>();
}

// FollowingError: the first axis whose setpoint and measurement differ by more than its
// limit (m for the sliders, rad for the joints). Detail: the axis, the signed error setpoint -
// measurement and the limit (mm, deg).
template <typename T>
inline Fault<T> check_following(const lingxtend::Inputs<T>& set, const lingxtend::Inputs<T>& meas,
                                T slider_limit_m, T joint_limit_rad) {
  for (usize i = 0; i < 6; ++i) {
    const bool slider = i < 2;
    const T e = set[i] - meas[i];
    const T lim = slider ? slider_limit_m : joint_limit_rad;
    if (math::fabs(e) > lim) {
      const T k = slider ? static_cast<T>(1000) : math::rad_to_deg(static_cast<T>(1));
      return make_fault(Status::FollowingError, static_cast<i8>(i + 1), e * k, lim * k);
    }
  }
  return no_fault<T>();
}

}  // namespace lx
}  // namespace controller
}  // namespace tendril
