// Geometric paths in Cartesian space, parameterised by arc length.
//
// Three primitives cover the papers' tasks: a straight line, a circle (or arc) in any plane,
// and a polyline through fixed-capacity waypoints (a square is a closed polyline; the
// LingXtend test's "line in N interpolated points" is a polyline whose vertices lie on the
// line). A path knows its length and the point at any arc length s (m); how fast s advances
// is the timing's business (cartesian_trajectory.hpp).
#pragma once

#include "tendril/math/fast_math.hpp"
#include "tendril/math/vec.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace motion {

enum class PathKind : u8 {
  Line = 0,
  Circle = 1,
  Polyline = 2,
};

template <typename T, usize Cap>
struct Path {
  PathKind kind;
  // Line: from `a` to `b`.
  Vec3<T> a;
  Vec3<T> b;
  // Circle: centre `a`, in the plane spanned by the orthonormal `u` and `v`, starting at
  // a + r u and turning towards v for `sweep_rad` (2 pi per revolution; negative turns back).
  Vec3<T> u;
  Vec3<T> v;
  T radius_m;
  T sweep_rad;
  // Polyline: `count` vertices.
  Vec3<T> vertex[Cap];
  usize count;
  // The lengths (m), measured once by the builders below (measure_lengths()): a sample then
  // needs no square root (a trajectory samples its path every control cycle).
  T segment_m[Cap];  // polyline: segment k from vertex k to k + 1
  T length_m;        // the whole path

  static constexpr usize capacity() { return Cap; }

  // Measures length_m and segment_m from the geometry; every builder ends with it.
  void measure_lengths() {
    switch (kind) {
      case PathKind::Line:
        length_m = norm(b - a);
        return;
      case PathKind::Circle:
        length_m = radius_m * math::fabs(sweep_rad);
        return;
      case PathKind::Polyline: {
        T s = 0;
        for (usize i = 1; i < count; ++i) {
          segment_m[i - 1] = norm(vertex[i] - vertex[i - 1]);
          s += segment_m[i - 1];
        }
        length_m = s;
        return;
      }
    }
  }

  T length() const { return length_m; }

  // Number of segments a polyline stops at the end of (1 for a line or a circle).
  usize segments() const { return kind == PathKind::Polyline ? (count > 1 ? count - 1 : 0) : 1; }

  // Length of segment k.
  T segment_length(usize k) const { return kind == PathKind::Polyline ? segment_m[k] : length_m; }

  // Point at arc length s (m) along segment k from its start (clamped to the segment).
  Vec3<T> point_on_segment(usize k, T s) const {
    switch (kind) {
      case PathKind::Line: {
        const T len = length_m;
        const T f = len > 0 ? math::clamp(s / len, static_cast<T>(0), static_cast<T>(1)) : static_cast<T>(0);
        return a + f * (b - a);
      }
      case PathKind::Circle: {
        const T len = length_m;
        const T f = len > 0 ? math::clamp(s / len, static_cast<T>(0), static_cast<T>(1)) : static_cast<T>(0);
        const T ang = f * sweep_rad;
        // The table-based pair is exact to float rounding for every finite angle.
        const math::SinCos<T> sc = math::fast_sincos(ang);
        return a + (radius_m * sc.c) * u + (radius_m * sc.s) * v;
      }
      case PathKind::Polyline: {
        const Vec3<T> d = vertex[k + 1] - vertex[k];
        const T len = segment_m[k];
        const T f = len > 0 ? math::clamp(s / len, static_cast<T>(0), static_cast<T>(1)) : static_cast<T>(0);
        return vertex[k] + f * d;
      }
    }
    return a;
  }

  Vec3<T> start() const { return point_on_segment(0, 0); }
};

template <typename T, usize Cap>
inline Path<T, Cap> line(const Vec3<T>& from, const Vec3<T>& to) {
  Path<T, Cap> p{};
  p.kind = PathKind::Line;
  p.a = from;
  p.b = to;
  p.measure_lengths();
  return p;
}

// A circle of radius r about `centre` in the plane with normal `normal`, starting at
// centre + r * start_dir (start_dir is projected into the plane and normalised), turning
// counter-clockwise about the normal for `revolutions` turns. InvalidArgument for a zero
// normal, a start direction along the normal, or a non-positive radius.
template <typename T, usize Cap>
inline Status circle(const Vec3<T>& centre, const Vec3<T>& normal, const Vec3<T>& start_dir, T r,
                     T revolutions, Path<T, Cap>& out) {
  const T nn = norm(normal);
  if (!(nn > 0) || !(r > 0) || !math::isfinite(revolutions) || !all_finite(centre))
    return Status::InvalidArgument;
  const Vec3<T> n = (static_cast<T>(1) / nn) * normal;
  const Vec3<T> d = start_dir - dot(start_dir, n) * n;
  const T dn = norm(d);
  if (!(dn > static_cast<T>(1e-6f) * norm(start_dir))) return Status::InvalidArgument;
  out = Path<T, Cap>{};
  out.kind = PathKind::Circle;
  out.a = centre;
  out.u = (static_cast<T>(1) / dn) * d;
  out.v = Vec3<T>{{n[1] * out.u[2] - n[2] * out.u[1], n[2] * out.u[0] - n[0] * out.u[2],
                   n[0] * out.u[1] - n[1] * out.u[0]}};
  out.radius_m = r;
  out.sweep_rad = revolutions * 2 * math::pi<T>();
  out.measure_lengths();
  return Status::Ok;
}

// A polyline through `n` vertices (n <= Cap); InvalidArgument if it does not fit or n < 2.
template <typename T, usize Cap>
inline Status polyline(const Vec3<T>* vertices, usize n, Path<T, Cap>& out) {
  if (n < 2 || n > Cap) return Status::InvalidArgument;
  out = Path<T, Cap>{};
  out.kind = PathKind::Polyline;
  out.count = n;
  for (usize i = 0; i < n; ++i) {
    if (!all_finite(vertices[i])) return Status::InvalidArgument;
    out.vertex[i] = vertices[i];
  }
  out.measure_lengths();
  return Status::Ok;
}

// The straight line from `from` to `to` as `points` equally spaced stops (both ends
// included): the form of the LingXtend tracking test (10 points from A to B).
template <typename T, usize Cap>
inline Status line_points(const Vec3<T>& from, const Vec3<T>& to, usize points, Path<T, Cap>& out) {
  if (points < 2 || points > Cap) return Status::InvalidArgument;
  out = Path<T, Cap>{};
  out.kind = PathKind::Polyline;
  out.count = points;
  for (usize i = 0; i < points; ++i) {
    const T f = static_cast<T>(i) / static_cast<T>(points - 1);
    out.vertex[i] = from + f * (to - from);
  }
  out.measure_lengths();
  return Status::Ok;
}

// A closed square of side `side` centred on `centre`, in the plane spanned by the unit
// directions `u` and `v` (perpendicular), starting and ending at the corner centre - (u+v) s/2,
// going along u first. Needs Cap >= 5.
template <typename T, usize Cap>
inline Status square(const Vec3<T>& centre, const Vec3<T>& u, const Vec3<T>& v, T side,
                     Path<T, Cap>& out) {
  if (Cap < 5 || !(side > 0)) return Status::InvalidArgument;
  const T h = side / 2;
  const Vec3<T> c[5] = {centre - h * u - h * v, centre + h * u - h * v, centre + h * u + h * v,
                        centre - h * u + h * v, centre - h * u - h * v};
  return polyline(c, 5, out);
}

}  // namespace motion
}  // namespace tendril
