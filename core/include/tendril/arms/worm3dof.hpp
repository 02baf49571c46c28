// Kinematics of the worm-drive 3-DOF arm: forward, inverse, Jacobian and statics.
//
// Joint vector q = (theta1, theta2, theta3, theta4) in radians, classic DH as in
// docs/kinematics.md (the paper's Table 1 with alpha1 corrected to 90 degrees). theta1 turns
// the base about the vertical z axis; theta2 and theta3 are the parallelogram's shoulder and
// elbow; theta4 is passive: the second parallelogram holds theta_end = theta2+theta3+theta4.
// Positions in metres in the base frame (origin on the base plane, z up, x forward at
// theta1 = 0).
#pragma once

#include "tendril/arms/worm3dof_model.hpp"
#include "tendril/kin/dh.hpp"
#include "tendril/math/fast_math.hpp"
#include "tendril/math/vec.hpp"
#include "tendril/port/math.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace worm3dof {

template <typename T>
using Joints = Vec<T, 4>;

// Endpoint location and end-link orientation (eq. 7).
template <typename T>
struct Endpoint {
  Vec3<T> p_m;
  T theta_end_rad;
};

// Tolerance for joint limits and reach tests: rounding in a round trip through FK and IK
// must not turn a configuration on its limit into a failure.
template <typename T>
constexpr T limit_tolerance() {
  return static_cast<T>(64) * math::epsilon<T>();
}

// The arm as a classic-DH chain (a, alpha, d, theta offset per link).
template <typename T>
constexpr kin::DhChain<T, 4> dh_chain(const Model<T>& m) {
  return kin::DhChain<T, 4>{{{0, math::pi<T>() / 2, m.l1_m, 0},
                             {m.l2_m, 0, 0, 0},
                             {m.l3_m, 0, 0, 0},
                             {m.l4_m, 0, 0, 0}}};
}

// Completes the three actuated angles with the passive theta4 the parallelogram imposes.
template <typename T>
constexpr Joints<T> complete(const Model<T>& m, T theta1, T theta2, T theta3) {
  return Joints<T>{{theta1, theta2, theta3, m.theta_end_rad - theta2 - theta3}};
}

// Horizontal distance of the endpoint from the base axis, signed along the arm's plane
// (negative when the arm leans back over the base).
template <typename T>
inline T planar_radius(const Model<T>& m, const Joints<T>& q) {
  const T t23 = q[1] + q[2], t234 = t23 + q[3];
  return m.l2_m * math::cos(q[1]) + m.l3_m * math::cos(t23) + m.l4_m * math::cos(t234);
}

namespace detail {

// Sines and cosines of theta1 and of the link elevations theta2, theta2+theta3 and
// theta2+theta3+theta4, which the pose and the Jacobian share.
template <typename T>
struct Trig {
  T c1, s1, c2, s2, c23, s23, c234, s234;
};

template <typename T>
inline Trig<T> trig(const Joints<T>& q) {
  const T t23 = q[1] + q[2], t234 = t23 + q[3];
  const math::SinCos<T> a = math::fast_sincos(q[0]), b = math::fast_sincos(q[1]);
  const math::SinCos<T> c = math::fast_sincos(t23), d = math::fast_sincos(t234);
  return Trig<T>{a.c, a.s, b.c, b.s, c.c, c.s, d.c, d.s};
}

}  // namespace detail

// Full pose of the end frame (eq. 5, with the sign of element (2,2) corrected).
template <typename T>
inline Mat4<T> pose(const Model<T>& m, const Joints<T>& q) {
  const detail::Trig<T> g = detail::trig(q);
  const T c1 = g.c1, s1 = g.s1, c2 = g.c2, s2 = g.s2;
  const T c23 = g.c23, s23 = g.s23, c234 = g.c234, s234 = g.s234;
  const T r = m.l3_m * c23 + m.l2_m * c2 + m.l4_m * c234;
  const T z = m.l1_m + m.l3_m * s23 + m.l2_m * s2 + m.l4_m * s234;
  Mat4<T> h{};
  h.m[0][0] = c234 * c1;
  h.m[0][1] = -s234 * c1;
  h.m[0][2] = s1;
  h.m[0][3] = c1 * r;
  h.m[1][0] = c234 * s1;
  h.m[1][1] = -s234 * s1;
  h.m[1][2] = -c1;
  h.m[1][3] = s1 * r;
  h.m[2][0] = s234;
  h.m[2][1] = c234;
  h.m[2][2] = 0;
  h.m[2][3] = z;
  h.m[3][3] = 1;
  return h;
}

// Endpoint and end-link orientation (eq. 7).
template <typename T>
inline Endpoint<T> forward(const Model<T>& m, const Joints<T>& q) {
  const detail::Trig<T> g = detail::trig(q);  // each angle's sine and cosine at once
  const T t234 = q[1] + q[2] + q[3];
  const T r = m.l2_m * g.c2 + m.l3_m * g.c23 + m.l4_m * g.c234;  // planar_radius()
  const T z = m.l1_m + m.l2_m * g.s2 + m.l3_m * g.s23 + m.l4_m * g.s234;
  return Endpoint<T>{{{g.c1 * r, g.s1 * r, z}}, t234};
}

// The first joint outside its range, if any.
template <typename T>
struct LimitViolation {
  bool violated;
  u8 joint;  // 1-based DH joint number (1..4), meaningful when violated
  T value_rad;
  T min_rad;
  T max_rad;
};

// Checks q against every joint range (theta4's derived one included). Values within
// limit_tolerance() of a bound are clamped onto it, so a returned configuration never lies
// outside a range.
template <typename T>
inline LimitViolation<T> enforce_limits(const Model<T>& m, Joints<T>& q) {
  const T tol = limit_tolerance<T>();
  for (usize i = 0; i < 4; ++i) {
    const Range<T> r = i < 3 ? m.joint_rad[i] : theta4_range(m);  // joint_range(m, i)
    if (q[i] >= r.min && q[i] <= r.max) continue;  // inside: nothing to clamp
    if (!(q[i] >= r.min - tol && q[i] <= r.max + tol)) {
      return LimitViolation<T>{true, static_cast<u8>(i + 1), q[i], r.min, r.max};
    }
    q[i] = math::clamp(q[i], r.min, r.max);
  }
  return LimitViolation<T>{false, 0, 0, 0, 0};
}

template <typename T>
inline LimitViolation<T> check_limits(const Model<T>& m, Joints<T> q) {
  return enforce_limits(m, q);
}

// Elbow branch of the planar two-link solution.
enum class Elbow : u8 {
  Down = 0,  // theta3 < 0: the paper's choice and the only one inside this arm's ranges
  Up = 1,    // theta3 > 0
};

// Which way the arm's plane faces the target.
enum class Reach : u8 {
  Front = 0,  // theta1 = atan2(y, x): the paper's solution
  Back = 1,   // theta1 = atan2(-y, -x): the arm leans back over the base axis
};

template <typename T>
struct IkOptions {
  Elbow elbow;
  bool allow_back;        // try the Back solution when the Front one is not within limits
  T theta1_on_axis_rad;   // theta1 to use when the target lies on the base axis
};

template <typename T>
constexpr IkOptions<T> default_ik_options() {
  return IkOptions<T>{Elbow::Down, true, 0};
}

template <typename T>
struct IkResult {
  Status status;
  Joints<T> q;       // valid when status == Ok
  Elbow elbow;
  Reach reach;
  LimitViolation<T> limit;  // when status == JointLimit
  T wrist_distance_m;  // shoulder-to-wrist distance needed (set for OutOfReach only)
  T reach_min_m;       // |L2 - L3|
  T reach_max_m;       // L2 + L3
};

// The model's constants the IK would divide for, derived once (a controller keeps one per
// model, 12 bytes; a plain inverse() call derives them each time): the elbow's law of cosines
// as c3 = (r^2 - (L2^2 + L3^2)) / (2 L2 L3) with the reciprocal, and the base-axis tolerance.
template <typename T>
struct IkPlan {
  T l23_sq_m2;         // L2^2 + L3^2
  T inv_2l2l3_per_m2;  // 1 / (2 L2 L3)
  T axis_tol_m;        // closer to the base axis than this, theta1 is undetermined
};

template <typename T>
inline IkPlan<T> make_ik_plan(const Model<T>& m) {
  return IkPlan<T>{m.l2_m * m.l2_m + m.l3_m * m.l3_m,
                   static_cast<T>(1) / (static_cast<T>(2) * m.l2_m * m.l3_m),
                   static_cast<T>(16) * math::epsilon<T>() * (m.l2_m + m.l3_m + m.l4_m)};
}

namespace detail {

// One candidate (reach side, elbow branch). Fills `out` with angles and the status.
template <typename T>
inline void ik_candidate(const Model<T>& m, const IkPlan<T>& k, const Vec3<T>& p, T rho,
                         Reach reach, Elbow elbow, T theta1_on_axis, IkResult<T>& out) {
  const T sign = reach == Reach::Front ? static_cast<T>(1) : static_cast<T>(-1);
  T theta1;
  if (rho > k.axis_tol_m) {
    theta1 = math::fast_atan2(sign * p[1], sign * p[0]);
  } else {
    theta1 = reach == Reach::Front ? theta1_on_axis : math::wrap_angle(theta1_on_axis + math::pi<T>());
  }
  // Planar coordinates of the wrist (J4) relative to the shoulder (J2), eqs. 18-19 and 31
  // generalised to any fixed theta_end (the paper's eq. 32 misplaces the square root).
  // (The parallelogram arm holds theta_end = 0: skip the trigonometry then.)
  const bool level = m.theta_end_rad == 0;
  const T end_x = level ? m.l4_m : m.l4_m * math::cos(m.theta_end_rad);
  const T end_z = level ? static_cast<T>(0) : m.l4_m * math::sin(m.theta_end_rad);
  const T xp2 = sign * rho - end_x;
  const T yp2 = p[2] - m.l1_m - end_z;
  const T r2 = xp2 * xp2 + yp2 * yp2;
  out.elbow = elbow;
  out.reach = reach;
  out.reach_min_m = math::fabs(m.l2_m - m.l3_m);
  out.reach_max_m = m.l2_m + m.l3_m;
  T c3 = (r2 - k.l23_sq_m2) * k.inv_2l2l3_per_m2;
  const T reach_tol = static_cast<T>(16) * math::epsilon<T>();
  if (c3 > static_cast<T>(1) + reach_tol || c3 < static_cast<T>(-1) - reach_tol) {
    out.wrist_distance_m = math::sqrt(r2);
    out.status = Status::OutOfReach;
    return;
  }
  out.wrist_distance_m = 0;  // only reported for OutOfReach
  c3 = math::clamp(c3, static_cast<T>(-1), static_cast<T>(1));
  const T s3_abs = math::sqrt(static_cast<T>(1) - c3 * c3);
  const T s3 = elbow == Elbow::Down ? -s3_abs : s3_abs;
  const T theta3 = math::fast_atan2(s3, c3);
  // theta2 = atan2(yp2, xp2) - atan2(k2, k1) (eq. 30), as one atan2 of the rotated vector.
  const T k1 = m.l2_m + m.l3_m * c3, k2 = m.l3_m * s3;
  const T theta2 = math::fast_atan2(yp2 * k1 - xp2 * k2, xp2 * k1 + yp2 * k2);
  out.q = complete(m, theta1, theta2, theta3);
  out.limit = enforce_limits(m, out.q);
  out.status = out.limit.violated ? Status::JointLimit : Status::Ok;
}

// How far a failed candidate is from success, to pick the most useful diagnostic.
template <typename T>
inline T violation_size(const IkResult<T>& r) {
  if (r.status == Status::OutOfReach) return static_cast<T>(1e30f);
  const T v = r.limit.value_rad;
  return v < r.limit.min_rad ? r.limit.min_rad - v : v - r.limit.max_rad;
}

}  // namespace detail

// Inverse kinematics for an endpoint target p (m), with theta_end fixed by the model
// (eqs. 17-35 and the pseudocode of section 7.8, corrected as in docs/kinematics.md).
//
// Returns Ok with q inside every joint range, or OutOfReach (no link configuration reaches p),
// or JointLimit naming the first joint outside its range for the closest candidate, or
// InvalidArgument for a non-finite target. Never returns angles outside the ranges as Ok.
// `k` is make_ik_plan(m).
template <typename T>
inline IkResult<T> inverse(const Model<T>& m, const IkPlan<T>& k, const Vec3<T>& p_m,
                           const IkOptions<T>& opt = default_ik_options<T>()) {
  IkResult<T> best{};
  if (!all_finite(p_m) || !math::isfinite(opt.theta1_on_axis_rad)) {
    best.status = Status::InvalidArgument;
    return best;
  }
  const T rho = math::hypot(p_m[0], p_m[1]);
  detail::ik_candidate(m, k, p_m, rho, Reach::Front, opt.elbow, opt.theta1_on_axis_rad, best);
  if (best.status == Status::Ok || !opt.allow_back) return best;
  IkResult<T> back{};
  detail::ik_candidate(m, k, p_m, rho, Reach::Back, opt.elbow, opt.theta1_on_axis_rad, back);
  if (back.status == Status::Ok) return back;
  return detail::violation_size(back) < detail::violation_size(best) ? back : best;
}

template <typename T>
inline IkResult<T> inverse(const Model<T>& m, const Vec3<T>& p_m,
                           const IkOptions<T>& opt = default_ik_options<T>()) {
  return inverse(m, make_ik_plan(m), p_m, opt);
}

// Every solution inside the joint ranges (front/back, elbow down/up), at most four.
// Returns how many were written to `out`.
template <typename T>
inline usize inverse_all(const Model<T>& m, const Vec3<T>& p_m, IkResult<T> (&out)[4],
                         T theta1_on_axis_rad = 0) {
  if (!all_finite(p_m)) return 0;
  const T rho = math::hypot(p_m[0], p_m[1]);
  const IkPlan<T> k = make_ik_plan(m);
  usize n = 0;
  const Reach reaches[2] = {Reach::Front, Reach::Back};
  const Elbow elbows[2] = {Elbow::Down, Elbow::Up};
  for (usize r = 0; r < 2; ++r)
    for (usize e = 0; e < 2; ++e) {
      IkResult<T> c{};
      detail::ik_candidate(m, k, p_m, rho, reaches[r], elbows[e], theta1_on_axis_rad, c);
      if (c.status == Status::Ok) out[n++] = c;
    }
  return n;
}

// The 4x4 Jacobian of (x, y, z, theta_end) with respect to (theta1..theta4) (eq. 12).
template <typename T>
inline Mat4<T> jacobian(const Model<T>& m, const Joints<T>& q) {
  const detail::Trig<T> g = detail::trig(q);
  const T c1 = g.c1, s1 = g.s1, c2 = g.c2, s2 = g.s2;
  const T c23 = g.c23, s23 = g.s23, c234 = g.c234, s234 = g.s234;
  const T r = m.l3_m * c23 + m.l2_m * c2 + m.l4_m * c234;  // d(radius)/.. pieces
  const T h2 = m.l3_m * s23 + m.l2_m * s2 + m.l4_m * s234;
  const T h3 = m.l3_m * s23 + m.l4_m * s234;
  const T h4 = m.l4_m * s234;
  const T r3 = m.l3_m * c23 + m.l4_m * c234;
  const T r4 = m.l4_m * c234;
  Mat4<T> j{};
  j.m[0][0] = -s1 * r;
  j.m[0][1] = -c1 * h2;
  j.m[0][2] = -c1 * h3;
  j.m[0][3] = -c1 * h4;
  j.m[1][0] = c1 * r;
  j.m[1][1] = -s1 * h2;
  j.m[1][2] = -s1 * h3;
  j.m[1][3] = -s1 * h4;
  j.m[2][0] = 0;
  j.m[2][1] = r;
  j.m[2][2] = r3;
  j.m[2][3] = r4;
  j.m[3][0] = 0;
  j.m[3][1] = 1;
  j.m[3][2] = 1;
  j.m[3][3] = 1;
  return j;
}

// Closed-form determinant of the 4x4 Jacobian, valid for every theta1 and theta_end:
// det J = -L2 L3 sin(theta3) R, with R the signed planar radius of the endpoint. The paper's
// eq. 14 is the special case theta_end = 0 (where L4 cos(theta234) = L4).
template <typename T>
inline T jacobian_determinant(const Model<T>& m, const Joints<T>& q) {
  return -m.l2_m * m.l3_m * math::sin(q[2]) * planar_radius(m, q);
}

template <typename T>
struct SingularityReport {
  bool singular;          // either condition below holds
  bool elbow_straight;    // |sin theta3| below tolerance: links 2 and 3 aligned or folded
  bool on_base_axis;      // endpoint over the base axis: theta1 is undetermined
  T determinant;          // det J (m^3: three length rows)
  T sin_theta3;           // distance from the elbow singularity
  T axis_distance_m;      // |R|, distance from the base-axis singularity
};

// Default tolerances: 1e-3 on |sin theta3| (0.06 degrees) and 1 mm from the axis.
template <typename T>
inline SingularityReport<T> singularity(const Model<T>& m, const Joints<T>& q,
                                        T sin_tol = static_cast<T>(1e-3),
                                        T axis_tol_m = static_cast<T>(1e-3)) {
  SingularityReport<T> s{};
  s.sin_theta3 = math::sin(q[2]);
  const T r = planar_radius(m, q);
  s.axis_distance_m = math::fabs(r);
  s.determinant = -m.l2_m * m.l3_m * s.sin_theta3 * r;
  s.elbow_straight = math::fabs(s.sin_theta3) < sin_tol;
  s.on_base_axis = s.axis_distance_m < axis_tol_m;
  s.singular = s.elbow_straight || s.on_base_axis;
  return s;
}

// Joint velocities (rad/s) for an endpoint velocity v (m/s) and end-link rate (rad/s) through
// J^-1 (eq. 15). Returns Singular, leaving qd untouched, where J cannot be inverted.
template <typename T>
inline Status joint_velocities(const Model<T>& m, const Joints<T>& q, const Vec3<T>& v_m_s,
                               T theta_end_rate_rad_s, Joints<T>& qd_rad_s) {
  if (!all_finite(v_m_s) || !math::isfinite(theta_end_rate_rad_s) || !all_finite(q))
    return Status::InvalidArgument;
  const Vec4<T> rhs{{v_m_s[0], v_m_s[1], v_m_s[2], theta_end_rate_rad_s}};
  const T pivot_tol = static_cast<T>(1e-6) * (m.l2_m + m.l3_m + m.l4_m);
  if (singularity(m, q).singular) return Status::Singular;
  return solve(jacobian(m, q), rhs, qd_rad_s, pivot_tol) ? Status::Ok : Status::Singular;
}

// Static joint torques (N m) with which the arm exerts the force f (N) at its endpoint:
// tau = J3^T f with J3 the first three rows of J (eq. 16). To hold a payload of mass M,
// f = (0, 0, +M g); to push on the environment, f is the push.
template <typename T>
inline Vec4<T> joint_torques(const Model<T>& m, const Joints<T>& q, const Vec3<T>& f_n) {
  const Mat4<T> j = jacobian(m, q);
  Vec4<T> tau{};
  for (usize i = 0; i < 4; ++i) tau[i] = j.m[0][i] * f_n[0] + j.m[1][i] * f_n[1] + j.m[2][i] * f_n[2];
  return tau;
}

}  // namespace worm3dof
}  // namespace tendril
