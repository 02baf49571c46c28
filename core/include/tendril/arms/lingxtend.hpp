// Kinematics of the LingXtend hybrid arm: the parallel linkage (eqs. 1-3), forward kinematics
// (eq. 11), the mechanism's limits, the 6 x 6 Jacobian and its singularities.
//
// Inputs q = (s1, s2, theta1, theta2, theta3, theta4), the paper's joints 1..6: the positions of
// the two sliders along the rail (m, each carriage's end nearer A) and the four serial joint
// angles (rad). The two sliders carry the links d1 to the meshed gears; the gears' platform stays
// parallel to the rail and carries C, the base of the serial part (docs/kinematics.md):
//   theta1, theta2  yaw about vertical axes (links d2, d3), the heading psi = theta1 + theta2;
//   theta3          pitch of the tool axis above the horizontal (0: level, +90 deg: up);
//   theta4          roll about the tool axis; the tool tip P lies d4 along it.
// Positions in metres in frame {A}: origin at the start of the rail, x along it, z up.
#pragma once

#include "tendril/arms/lingxtend_model.hpp"
#include "tendril/kin/dh.hpp"
#include "tendril/math/vec.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace lingxtend {

template <typename T>
using Inputs = Vec<T, 6>;

template <typename T>
using Mat6 = Mat<T, 6, 6>;

// Short name of input i (0-based), for messages: the paper numbers them joints 1..6.
constexpr const char* input_name(usize i) {
  return i == 0   ? "slider1"
         : i == 1 ? "slider2"
         : i == 2 ? "theta1"
         : i == 3 ? "theta2"
         : i == 4 ? "theta3"
         : i == 5 ? "theta4"
                  : "unknown";
}

// Tolerance on limits: rounding in a round trip through FK and IK must not turn a
// configuration on its limit into a failure. Metres or radians.
template <typename T>
constexpr T limit_tolerance() {
  return static_cast<T>(64) * math::epsilon<T>();
}

// ---------------------------------------------------------------------------------------------
// Parallel linkage

// Pivot distance s2 - s1 with the carriages at their minimum gap: the highest apex.
template <typename T>
constexpr T min_span(const Model<T>& m) {
  return m.slider_length_m + m.min_gap_m;
}

// Pivot distance at the straight-pose margin: the lowest apex. (The rail allows more only if
// it is longer than the margin's split; min() keeps the figure right for any model.)
template <typename T>
inline T max_span(const Model<T>& m) {
  const T margin =
      m.gear_distance_m + static_cast<T>(2) * m.link_m * math::cos(m.min_link_elevation_rad);
  return math::min(margin, m.rail_length_m - m.slider_length_m);
}

// State of the linkage for slider positions s1, s2.
template <typename T>
struct Linkage {
  Status status;    // Ok, or OutOfReach when the links cannot close (|spread| > d1)
  T span_m;         // pivot distance s2 - s1
  T gap_m;          // the paper's b: free space between the carriages, s2 - s1 - e3
  T spread_m;       // w: each link's run along the rail, (span - e2) / 2
  T rise_m;         // H: each link's rise, sqrt(d1^2 - w^2)
  T elevation_rad;  // the links' angle above the rail, atan2(H, w)
  Vec3<T> apex_m;   // C (eqs. 1-3): above the gear of slider 1's link
};

// The linkage's forward kinematics (eqs. 1-3 with b = s2 - s1 - e3).
template <typename T>
inline Linkage<T> linkage(const Model<T>& m, T s1_m, T s2_m) {
  Linkage<T> l{};
  l.span_m = s2_m - s1_m;
  l.gap_m = l.span_m - m.slider_length_m;
  l.spread_m = (l.span_m - m.gear_distance_m) / static_cast<T>(2);
  const T h2 = m.link_m * m.link_m - l.spread_m * l.spread_m;
  if (!(h2 >= 0)) {
    l.status = Status::OutOfReach;
    return l;
  }
  l.rise_m = math::sqrt(h2);
  l.elevation_rad = math::atan2(l.rise_m, l.spread_m);
  l.apex_m = Vec3<T>{{s1_m + m.slider_length_m / static_cast<T>(2) + l.spread_m, m.apex_lateral_m,
                      m.pivot_height_m + l.rise_m + m.apex_height_m}};
  l.status = Status::Ok;
  return l;
}

// Heights of C the linkage can take within its limits (the split's vertical range).
template <typename T>
inline Range<T> apex_height_range(const Model<T>& m) {
  const T base = m.pivot_height_m + m.apex_height_m;
  const T w_hi = (min_span(m) - m.gear_distance_m) / static_cast<T>(2);
  const T w_lo = (max_span(m) - m.gear_distance_m) / static_cast<T>(2);
  return Range<T>{base + math::sqrt(m.link_m * m.link_m - w_lo * w_lo),
                  base + math::sqrt(m.link_m * m.link_m - w_hi * w_hi)};
}

// Travel of slider 1 while the pivots are `span_m` apart: [0, L - e3 - span].
template <typename T>
constexpr Range<T> slider1_travel(const Model<T>& m, T span_m) {
  return Range<T>{static_cast<T>(0), m.rail_length_m - m.slider_length_m - span_m};
}

// Largest horizontal distance of the tool tip from the rail's reference line (the x axis of
// {A}): serial part stretched level and sideways, on the side of C's offset e4.
template <typename T>
inline T max_horizontal_radius(const Model<T>& m) {
  return math::fabs(m.apex_lateral_m) + m.d2_m + m.d3_m + m.d4_m;
}

// ---------------------------------------------------------------------------------------------
// Forward kinematics

// The serial part as a classic-DH chain from C (axes parallel to {A}) to the tool frame:
// Table I read as modified DH, with theta3 measured from the horizontal (offset 90 deg).
template <typename T>
constexpr kin::DhChain<T, 4> dh_chain(const Model<T>& m) {
  return kin::DhChain<T, 4>{{{m.d2_m, 0, 0, 0},
                             {m.d3_m, math::pi<T>() / 2, 0, 0},
                             {0, math::pi<T>() / 2, 0, math::pi<T>() / 2},
                             {0, 0, m.d4_m, 0}}};
}

// Tool tip and the orientation angles the arm's joints set directly.
template <typename T>
struct Endpoint {
  Status status;   // Ok, or OutOfReach when the links cannot close, InvalidArgument for NaN
  Vec3<T> p_m;     // tool tip P in {A}
  T heading_rad;   // psi = theta1 + theta2 (wrapped): the tool axis' direction seen from above
  T pitch_rad;     // theta3: the tool axis above the horizontal
  T roll_rad;      // theta4: about the tool axis
  Vec3<T> apex_m;  // C
};

namespace detail {

// Points of the serial chain and the tool axis for the joint angles of q (C given).
template <typename T>
struct SerialPoints {
  T c1, s1, cpsi, spsi, c3, s3;
  Vec3<T> elbow_m;  // joint 2's axis at C's height
  Vec3<T> wrist_m;  // the pitch axis
  Vec3<T> tip_m;    // P
};

template <typename T>
inline SerialPoints<T> serial_points(const Model<T>& m, const Vec3<T>& c, const Inputs<T>& q) {
  SerialPoints<T> s{};
  s.c1 = math::cos(q[2]);
  s.s1 = math::sin(q[2]);
  s.cpsi = math::cos(q[2] + q[3]);
  s.spsi = math::sin(q[2] + q[3]);
  s.c3 = math::cos(q[4]);
  s.s3 = math::sin(q[4]);
  s.elbow_m = Vec3<T>{{c[0] + m.d2_m * s.c1, c[1] + m.d2_m * s.s1, c[2]}};
  s.wrist_m = Vec3<T>{{s.elbow_m[0] + m.d3_m * s.cpsi, s.elbow_m[1] + m.d3_m * s.spsi, c[2]}};
  const T run = m.d4_m * s.c3;
  s.tip_m =
      Vec3<T>{{s.wrist_m[0] + run * s.cpsi, s.wrist_m[1] + run * s.spsi, c[2] + m.d4_m * s.s3}};
  return s;
}

}  // namespace detail

// Tool tip, heading, pitch and roll (eq. 11's translation and the angles of its rotation).
template <typename T>
inline Endpoint<T> forward(const Model<T>& m, const Inputs<T>& q) {
  Endpoint<T> e{};
  if (!all_finite(q)) {
    e.status = Status::InvalidArgument;
    return e;
  }
  const Linkage<T> l = linkage(m, q[0], q[1]);
  if (l.status != Status::Ok) {
    e.status = l.status;
    return e;
  }
  const detail::SerialPoints<T> s = detail::serial_points(m, l.apex_m, q);
  e.status = Status::Ok;
  e.p_m = s.tip_m;
  e.heading_rad = math::wrap_angle(q[2] + q[3]);
  e.pitch_rad = q[4];
  e.roll_rad = q[5];
  e.apex_m = l.apex_m;
  return e;
}

// Full pose of the tool frame in {A} (eq. 11): z along the tool axis, x "up" in the tool's
// vertical plane at theta4 = 0. Returns the status of the linkage; h is set when Ok.
template <typename T>
inline Status pose(const Model<T>& m, const Inputs<T>& q, Mat4<T>& h) {
  if (!all_finite(q)) return Status::InvalidArgument;
  const Linkage<T> l = linkage(m, q[0], q[1]);
  if (l.status != Status::Ok) return l.status;
  const detail::SerialPoints<T> s = detail::serial_points(m, l.apex_m, q);
  const T c4 = math::cos(q[5]), s4 = math::sin(q[5]);
  h = Mat4<T>{};
  // x4 = c4 (-s3 u + c3 z) - s4 v,  y4 = s4 (s3 u - c3 z) - c4 v,  z4 = c3 u + s3 z,
  // with u = (cos psi, sin psi, 0) and v = z cross u = (-sin psi, cos psi, 0).
  h.m[0][0] = -c4 * s.s3 * s.cpsi + s4 * s.spsi;
  h.m[1][0] = -c4 * s.s3 * s.spsi - s4 * s.cpsi;
  h.m[2][0] = c4 * s.c3;
  h.m[0][1] = s4 * s.s3 * s.cpsi + c4 * s.spsi;
  h.m[1][1] = s4 * s.s3 * s.spsi - c4 * s.cpsi;
  h.m[2][1] = -s4 * s.c3;
  h.m[0][2] = s.c3 * s.cpsi;
  h.m[1][2] = s.c3 * s.spsi;
  h.m[2][2] = s.s3;
  for (usize i = 0; i < 3; ++i) h.m[i][3] = s.tip_m[i];
  h.m[3][3] = 1;
  return Status::Ok;
}

// ---------------------------------------------------------------------------------------------
// Mechanism limits

// Which limit a configuration or an IK target violates.
enum class Constraint : u8 {
  None = 0,
  RailStart = 1,      // slider 1 would leave the rail at its start (s1 < 0)
  RailEnd = 2,        // slider 2's carriage would leave the rail at its end (s2 + e3 > L)
  SliderGap = 3,      // the carriages closer than the minimum gap (they cannot pass)
  LinkageMargin = 4,  // the links flatter than the margin from their straight pose
  JointRange = 5,     // a serial joint outside its range
  Reach = 6,          // no configuration of the links reaches (geometry, not a limit)
};

constexpr const char* constraint_name(Constraint c) {
  return c == Constraint::None            ? "none"
         : c == Constraint::RailStart     ? "rail_start"
         : c == Constraint::RailEnd       ? "rail_end"
         : c == Constraint::SliderGap     ? "slider_gap"
         : c == Constraint::LinkageMargin ? "linkage_margin"
         : c == Constraint::JointRange    ? "joint_range"
         : c == Constraint::Reach         ? "reach"
                                          : "unknown";
}

// The first limit violated, if any: which constraint, which input, its value and the range.
//   RailStart, RailEnd:     input 1 or 2, the slider position (m) and its travel
//   SliderGap:              input 0 (both sliders), the gap b (m) and its range
//   LinkageMargin:          input 0, the links' elevation (rad) and [margin, steepest]
//   JointRange:             input 3..6, the angle (rad) and its range
//   Reach:                  the quantity that cannot be reached and the largest reachable
//                           (IK) or the gap at which the links cannot close (FK)
template <typename T>
struct LimitViolation {
  bool violated;
  Constraint constraint;
  u8 input;  // 1-based input number (1, 2: sliders; 3..6: theta1..theta4), 0: both sliders
  T value;
  T min;
  T max;
};

template <typename T>
constexpr LimitViolation<T> no_violation() {
  return LimitViolation<T>{false, Constraint::None, 0, 0, 0, 0};
}

template <typename T>
constexpr LimitViolation<T> violation(Constraint c, u8 input, T value, T lo, T hi) {
  return LimitViolation<T>{true, c, input, value, lo, hi};
}

// Range of the links' elevation within the limits: [margin, at the minimum gap].
template <typename T>
inline Range<T> link_elevation_range(const Model<T>& m) {
  const T w_hi = (min_span(m) - m.gear_distance_m) / static_cast<T>(2);
  const T rise = math::sqrt(m.link_m * m.link_m - w_hi * w_hi);
  return Range<T>{m.min_link_elevation_rad, math::atan2(rise, w_hi)};
}

// Checks q against every mechanism limit, in the order rail, gap, linkage, joints. Slider
// positions and joint angles within `tol` (limit_tolerance()) of a bound are clamped onto it (a
// slider past a rail end by moving both, so that the split is kept), so a returned configuration
// never lies outside a range; the gap and the margin are accepted within the same tolerance.
template <typename T>
inline LimitViolation<T> enforce_limits(const Model<T>& m, Inputs<T>& q,
                                        T tol = limit_tolerance<T>()) {
  const T s1_max = m.rail_length_m - m.slider_length_m - min_span(m);
  const T s2_max = m.rail_length_m - m.slider_length_m;
  if (!(q[0] >= -tol))
    return violation<T>(Constraint::RailStart, 1, q[0], static_cast<T>(0), s1_max);
  if (!(q[1] <= s2_max + tol))
    return violation<T>(Constraint::RailEnd, 2, q[1], min_span(m), s2_max);
  // Onto the rail, both carriages together: the split (and C's height) stays as it was.
  if (q[0] < 0) {
    q[1] -= q[0];
    q[0] = 0;
  }
  if (q[1] > s2_max) {
    q[0] -= q[1] - s2_max;
    q[1] = s2_max;
  }
  const T gap = q[1] - q[0] - m.slider_length_m;
  const T gap_max = max_span(m) - m.slider_length_m;
  if (!(gap >= m.min_gap_m - tol))
    return violation<T>(Constraint::SliderGap, 0, gap, m.min_gap_m, gap_max);
  const Linkage<T> l = linkage(m, q[0], q[1]);
  if (l.status != Status::Ok) {
    // Farther apart than two links reach: report the gap against the gap of the straight pose.
    return violation<T>(Constraint::Reach, 0, gap, m.min_gap_m,
                        m.gear_distance_m + static_cast<T>(2) * m.link_m - m.slider_length_m);
  }
  if (!(gap <= gap_max + tol)) {
    const Range<T> e = link_elevation_range(m);
    return violation<T>(Constraint::LinkageMargin, 0, l.elevation_rad, e.min, e.max);
  }
  for (usize i = 0; i < 4; ++i) {
    const Range<T> r = m.joint_rad[i];
    if (!(q[2 + i] >= r.min - tol && q[2 + i] <= r.max + tol))
      return violation<T>(Constraint::JointRange, static_cast<u8>(3 + i), q[2 + i], r.min, r.max);
    q[2 + i] = math::clamp(q[2 + i], r.min, r.max);
  }
  return no_violation<T>();
}

template <typename T>
inline LimitViolation<T> check_limits(const Model<T>& m, Inputs<T> q) {
  return enforce_limits(m, q);
}

// ---------------------------------------------------------------------------------------------
// Jacobian and singularities

// Geometric Jacobian of the tool frame in {A}: rows (v_x, v_y, v_z, w_x, w_y, w_z) of the tool
// tip's linear velocity and the tool frame's angular velocity, columns the six inputs (m/s per
// m/s for the sliders, per rad/s for the joints). Closed form: the platform only translates,
// dC/ds1 = (1/2, 0, w/(2H)), dC/ds2 = (1/2, 0, -w/(2H)).
// Returns Ok, OutOfReach (links cannot close), Singular (links flat: H = 0) or InvalidArgument.
template <typename T>
inline Status jacobian(const Model<T>& m, const Inputs<T>& q, Mat6<T>& j) {
  if (!all_finite(q)) return Status::InvalidArgument;
  const Linkage<T> l = linkage(m, q[0], q[1]);
  if (l.status != Status::Ok) return l.status;
  if (!(l.rise_m > 0)) return Status::Singular;
  const detail::SerialPoints<T> s = detail::serial_points(m, l.apex_m, q);
  const Vec3<T>& c = l.apex_m;
  const Vec3<T>& p = s.tip_m;
  j = Mat6<T>{};
  const T half = static_cast<T>(0.5);
  const T k = l.spread_m / (static_cast<T>(2) * l.rise_m);
  j.m[0][0] = half;
  j.m[2][0] = k;
  j.m[0][1] = half;
  j.m[2][1] = -k;
  // theta1, theta2: z x (P - C), z x (P - elbow); angular velocity z.
  j.m[0][2] = -(p[1] - c[1]);
  j.m[1][2] = p[0] - c[0];
  j.m[5][2] = 1;
  j.m[0][3] = -(p[1] - s.elbow_m[1]);
  j.m[1][3] = p[0] - s.elbow_m[0];
  j.m[5][3] = 1;
  // theta3 about n = (sin psi, -cos psi, 0): n x (P - wrist) = d4 (-s3 u + c3 z).
  j.m[0][4] = -m.d4_m * s.s3 * s.cpsi;
  j.m[1][4] = -m.d4_m * s.s3 * s.spsi;
  j.m[2][4] = m.d4_m * s.c3;
  j.m[3][4] = s.spsi;
  j.m[4][4] = -s.cpsi;
  // theta4 about the tool axis t through P: no linear velocity at P.
  j.m[3][5] = s.c3 * s.cpsi;
  j.m[4][5] = s.c3 * s.spsi;
  j.m[5][5] = s.s3;
  return Status::Ok;
}

// Closed-form determinant of the Jacobian: det J = d2 w cos(theta1) cos(theta3) / (2 H).
// Undefined (returned as 0) where the links cannot close or lie flat.
template <typename T>
inline T jacobian_determinant(const Model<T>& m, const Inputs<T>& q) {
  const Linkage<T> l = linkage(m, q[0], q[1]);
  if (l.status != Status::Ok || !(l.rise_m > 0)) return 0;
  return m.d2_m * l.spread_m * math::cos(q[2]) * math::cos(q[4]) / (static_cast<T>(2) * l.rise_m);
}

template <typename T>
struct SingularityReport {
  bool singular;            // any condition below
  bool linkage_flat;        // links near the straight pose: the sliders' split drives the
                            // height with unbounded gain, and the links cannot carry a load
  bool linkage_upright;     // links near vertical (w = 0): the split no longer moves C up/down
  bool theta1_across_rail;  // cos theta1 = 0: link d2 across the rail, so theta1 moves the tool
                            // along the rail exactly as the sliders do
  bool tool_vertical;       // cos theta3 = 0: the roll axis is parallel to the yaw axes
  T determinant;            // det J (m, 0 where undefined)
  T link_elevation_rad;     // distance from the straight pose
  T spread_m;               // w: distance from the upright pose
  T cos_theta1;
  T cos_theta3;
};

// Default tolerances: links within 1 degree of flat, w below 1 mm, |cos| below 1e-3 (0.06 deg).
template <typename T>
inline SingularityReport<T> singularity(const Model<T>& m, const Inputs<T>& q,
                                        T flat_tol_rad = math::deg_to_rad<T>(1),
                                        T upright_tol_m = static_cast<T>(1e-3),
                                        T cos_tol = static_cast<T>(1e-3)) {
  SingularityReport<T> r{};
  const Linkage<T> l = linkage(m, q[0], q[1]);
  r.cos_theta1 = math::cos(q[2]);
  r.cos_theta3 = math::cos(q[4]);
  if (l.status == Status::Ok) {
    r.link_elevation_rad = l.elevation_rad;
    r.spread_m = l.spread_m;
    r.linkage_flat = math::fabs(l.elevation_rad) < flat_tol_rad;
    r.linkage_upright = math::fabs(l.spread_m) < upright_tol_m;
    r.determinant = jacobian_determinant(m, q);
  } else {
    r.linkage_flat = true;  // beyond the straight pose: no configuration at all
  }
  r.theta1_across_rail = math::fabs(r.cos_theta1) < cos_tol;
  r.tool_vertical = math::fabs(r.cos_theta3) < cos_tol;
  r.singular = r.linkage_flat || r.linkage_upright || r.theta1_across_rail || r.tool_vertical;
  return r;
}

// Input rates (m/s for the sliders, rad/s for the joints) for a tool twist (v: tool tip
// velocity in m/s, w: angular velocity in rad/s, both in {A}) through J^-1. Returns Singular,
// leaving qd untouched, at a singular configuration.
template <typename T>
inline Status input_rates(const Model<T>& m, const Inputs<T>& q, const Vec3<T>& v_m_s,
                          const Vec3<T>& w_rad_s, Inputs<T>& qd) {
  if (!all_finite(v_m_s) || !all_finite(w_rad_s)) return Status::InvalidArgument;
  Mat6<T> j;
  const Status st = jacobian(m, q, j);
  if (st != Status::Ok) return st;
  if (singularity(m, q).singular) return Status::Singular;
  const Inputs<T> rhs{{v_m_s[0], v_m_s[1], v_m_s[2], w_rad_s[0], w_rad_s[1], w_rad_s[2]}};
  return solve(j, rhs, qd, static_cast<T>(1e-6) * m.d2_m) ? Status::Ok : Status::Singular;
}

}  // namespace lingxtend
}  // namespace tendril
