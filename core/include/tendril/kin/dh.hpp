// Classic (distal) Denavit-Hartenberg chains of revolute joints.
//
// Link i's transform from frame i-1 to frame i is Rot_z(theta_i) Trans_z(d_i) Trans_x(a_i)
// Rot_x(alpha_i), with theta_i = q_i + theta_offset_i:
//
//   | c(th)  -s(th)c(al)   s(th)s(al)  a c(th) |
//   | s(th)   c(th)c(al)  -c(th)s(al)  a s(th) |
//   |   0       s(al)        c(al)        d    |
//   |   0         0            0          1    |
//
// Sizes are template parameters; nothing is allocated. Lengths in metres, angles in radians.
#pragma once

#include "tendril/math/vec.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"

namespace tendril {
namespace kin {

template <typename T>
struct DhLink {
  T a_m;             // common normal length along x_i
  T alpha_rad;       // twist about x_i
  T d_m;             // offset along z_{i-1}
  T theta_offset_rad;  // added to the joint variable
};

// Homogeneous transform of one classic-DH link for joint value q (rad).
template <typename T>
inline Mat4<T> dh_transform(const DhLink<T>& l, T q_rad) {
  const T th = q_rad + l.theta_offset_rad;
  const T ct = math::cos(th), st = math::sin(th);
  const T ca = math::cos(l.alpha_rad), sa = math::sin(l.alpha_rad);
  Mat4<T> h{};
  h.m[0][0] = ct;
  h.m[0][1] = -st * ca;
  h.m[0][2] = st * sa;
  h.m[0][3] = l.a_m * ct;
  h.m[1][0] = st;
  h.m[1][1] = ct * ca;
  h.m[1][2] = -ct * sa;
  h.m[1][3] = l.a_m * st;
  h.m[2][0] = 0;
  h.m[2][1] = sa;
  h.m[2][2] = ca;
  h.m[2][3] = l.d_m;
  h.m[3][3] = 1;
  return h;
}

// Multiplies two homogeneous transforms, skipping the constant last row.
template <typename T>
inline Mat4<T> compose(const Mat4<T>& a, const Mat4<T>& b) {
  Mat4<T> r{};
  for (usize i = 0; i < 3; ++i) {
    for (usize j = 0; j < 4; ++j) {
      T s = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
      if (j == 3) s += a.m[i][3];
      r.m[i][j] = s;
    }
  }
  r.m[3][3] = 1;
  return r;
}

// A serial chain of N revolute joints described by classic DH parameters.
template <typename T, usize N>
struct DhChain {
  DhLink<T> link[N];

  static constexpr usize dof() { return N; }

  // Pose of the last frame in the base frame.
  Mat4<T> forward(const Vec<T, N>& q_rad) const {
    Mat4<T> h = Mat4<T>::identity();
    for (usize i = 0; i < N; ++i) h = compose(h, dh_transform(link[i], q_rad[i]));
    return h;
  }

  // Poses of all frames 0..N in the base frame (frames[0] is the identity).
  void forward_all(const Vec<T, N>& q_rad, Mat4<T> (&frames)[N + 1]) const {
    frames[0] = Mat4<T>::identity();
    for (usize i = 0; i < N; ++i) frames[i + 1] = compose(frames[i], dh_transform(link[i], q_rad[i]));
  }

  // Geometric Jacobian (6 x N: linear velocity rows, then angular velocity rows) of the last
  // frame's origin, all in the base frame.
  Mat<T, 6, N> geometric_jacobian(const Vec<T, N>& q_rad) const {
    Mat4<T> f[N + 1];
    forward_all(q_rad, f);
    Mat<T, 6, N> j{};
    const T px = f[N].m[0][3], py = f[N].m[1][3], pz = f[N].m[2][3];
    for (usize i = 0; i < N; ++i) {
      // Joint i+1 turns about z of frame i.
      const T zx = f[i].m[0][2], zy = f[i].m[1][2], zz = f[i].m[2][2];
      const T rx = px - f[i].m[0][3], ry = py - f[i].m[1][3], rz = pz - f[i].m[2][3];
      j.m[0][i] = zy * rz - zz * ry;
      j.m[1][i] = zz * rx - zx * rz;
      j.m[2][i] = zx * ry - zy * rx;
      j.m[3][i] = zx;
      j.m[4][i] = zy;
      j.m[5][i] = zz;
    }
    return j;
  }
};

}  // namespace kin
}  // namespace tendril
