// The worm-drive arm paper's own numbers, which the analyses repeat and the reports compare
// with, each with where the paper gives it (sections 4.4 and 8.1, eqs. 1-2, Figs. 10, 15-17).
#pragma once

#include <cstddef>

namespace tendril::host::analysis::paper {

// Section 4.4, Fig. 10: 20 000 configurations drawn uniformly over the joint ranges.
inline constexpr std::size_t k_workspace_samples = 20000;

// Section 8.1: circles of 0.15 m radius about the canonical endpoint (0.475, 0, 0.60) m in the
// XY, XZ and YZ planes, 500 points each, one revolution every 2 s.
inline constexpr double k_circle_radius_m = 0.15;
inline constexpr std::size_t k_circle_points = 500;
inline constexpr double k_circle_period_s = 2.0;

// Section 8.1 and Fig. 16: "an endpoint speed of 0.47 m/s", "peak joint speed ... 1.64 Rad/s",
// below "1.77 Rad/s, as denoted by Eqn. (1)"; eq. 1 itself gives 1.76 rad/s.
inline constexpr double k_endpoint_speed_m_s = 0.47;
inline constexpr double k_peak_joint_speed_rad_s = 1.64;
inline constexpr double k_speed_limit_eq1_rad_s = 1.76;
inline constexpr double k_speed_limit_section81_rad_s = 1.77;

// Section 8.1 and Fig. 17: a 1 kg payload while pushing 1 kgf along -x, around the YZ circle:
// "a peak joint torque of approximately 8.56Nm", above the 8.33 N m of eq. 2.
inline constexpr double k_payload_kg = 1.0;
inline constexpr double k_push_kgf = 1.0;
inline constexpr double k_peak_joint_torque_nm = 8.56;
inline constexpr double k_torque_limit_nm = 8.33;

inline constexpr double k_standard_gravity_m_s2 = 9.80665;

}  // namespace tendril::host::analysis::paper
