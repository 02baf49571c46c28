// Parameters of the LingXtend hybrid arm: the rail and its two sliders, the meshed-gear
// parallel linkage, the four serial joints and their ranges.
//
// models/lingxtend.yaml is the single source of these numbers; the constants below mirror it in
// SI units for targets that cannot read a file, and a test proves the two equal. Edit both
// together. The paper gives d1..d4 and the rail length; every other number (the offsets it
// leaves unnumbered, the limits) is chosen in docs/kinematics.md to meet the geometry it reports.
#pragma once

#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"

namespace tendril {
namespace lingxtend {

template <typename T>
struct Range {
  T min;
  T max;
};

// What the motion planners may ask of the inputs (lingxtend_trajectory.hpp). The paper gives
// one speed, 1.5 m/s (Table III), which we read as the sliders' top speed; the rest are our
// conservative choices, to be tuned on a real arm.
template <typename T>
struct MotionParams {
  T slider_speed_m_s;  // each slider, along the rail
  T slider_accel_m_s2;
  T slider_jerk_m_s3;
  T joint_speed_rad_s;  // each serial joint theta1..theta4
  T joint_accel_rad_s2;
  T joint_jerk_rad_s3;
};

// Frame {A}: origin at the start of the rail, x along the rail, z up, y = z cross x. The paper's
// names of the offsets are given beside each field.
template <typename T>
struct Model {
  // Rail and sliders. A slider's position is that of its end nearer A; its link pivots at the
  // middle of the carriage.
  T rail_length_m;    // the carriages stay within [0, rail_length]
  T slider_length_m;  // e3: carriage length along the rail
  T min_gap_m;        // closest approach of the two carriages (the paper's b, minimum)
  // Parallel linkage: two links d1 from the slider pivots to the two meshed gears, whose 1:1
  // mesh keeps the platform they carry parallel to the rail.
  T link_m;                  // d1
  T gear_distance_m;         // e2: distance between the gear centres (the links' top pivots)
  T pivot_height_m;          // h: slider pivots above A
  T apex_height_m;           // e1: C above the gear centres
  T apex_lateral_m;          // e4: C's offset from A along y
  T min_link_elevation_rad;  // margin from the straight (singular) pose: links this far above flat
  // Serial part on C (Table I, read as modified DH): two vertical yaw axes, a pitch, a roll.
  T d2_m;                 // joint 1 (theta1) to joint 2 (theta2)
  T d3_m;                 // joint 2 to the pitch axis (theta3)
  T d4_m;                 // pitch axis to the tool tip P, along the roll axis (theta4)
  Range<T> joint_rad[4];  // theta1..theta4 (the paper's joints 3..6)
  MotionParams<T> motion;
};

// The arm of the paper, as in models/lingxtend.yaml.
template <typename T>
constexpr Model<T> default_model() {
  return Model<T>{
      static_cast<T>(1.212),
      static_cast<T>(0.196),
      static_cast<T>(0.020),
      static_cast<T>(0.393),
      static_cast<T>(0.060),
      static_cast<T>(0.050),
      static_cast<T>(0.040),
      static_cast<T>(0.151),
      math::deg_to_rad<T>(static_cast<T>(17.2)),
      static_cast<T>(0.160),
      static_cast<T>(0.145),
      static_cast<T>(0.118),
      {{math::deg_to_rad<T>(-170), math::deg_to_rad<T>(170)},
       {math::deg_to_rad<T>(-150), math::deg_to_rad<T>(150)},
       {math::deg_to_rad<T>(-90), math::deg_to_rad<T>(90)},
       {math::deg_to_rad<T>(-180), math::deg_to_rad<T>(180)}},
      {static_cast<T>(1.5), static_cast<T>(3.0), static_cast<T>(30.0), math::deg_to_rad<T>(180),
       math::deg_to_rad<T>(720), math::deg_to_rad<T>(7200)},
  };
}

}  // namespace lingxtend
}  // namespace tendril
