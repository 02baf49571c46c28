// Fixed-size vectors and matrices for the portable core: no heap, no standard library.
//
// Deliberately small: what kinematics and control need (element access, products, transpose,
// a linear solve). Sizes are template parameters so that every buffer's size is known at
// compile time, on the Mega as on the PC.
#pragma once

#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"

namespace tendril {

template <typename T, usize N>
struct Vec {
  T v[N];

  constexpr T& operator[](usize i) { return v[i]; }
  constexpr const T& operator[](usize i) const { return v[i]; }
  static constexpr usize size() { return N; }

  static constexpr Vec zero() {
    Vec r{};
    return r;
  }
};

template <typename T>
using Vec3 = Vec<T, 3>;
template <typename T>
using Vec4 = Vec<T, 4>;

template <typename T, usize N>
constexpr Vec<T, N> operator+(const Vec<T, N>& a, const Vec<T, N>& b) {
  Vec<T, N> r{};
  for (usize i = 0; i < N; ++i) r[i] = a[i] + b[i];
  return r;
}

template <typename T, usize N>
constexpr Vec<T, N> operator-(const Vec<T, N>& a, const Vec<T, N>& b) {
  Vec<T, N> r{};
  for (usize i = 0; i < N; ++i) r[i] = a[i] - b[i];
  return r;
}

template <typename T, usize N>
constexpr Vec<T, N> operator*(T s, const Vec<T, N>& a) {
  Vec<T, N> r{};
  for (usize i = 0; i < N; ++i) r[i] = s * a[i];
  return r;
}

template <typename T, usize N>
constexpr T dot(const Vec<T, N>& a, const Vec<T, N>& b) {
  T s = 0;
  for (usize i = 0; i < N; ++i) s += a[i] * b[i];
  return s;
}

template <typename T, usize N>
inline T norm(const Vec<T, N>& a) {
  return math::sqrt(dot(a, a));
}

template <typename T, usize N>
inline bool all_finite(const Vec<T, N>& a) {
  for (usize i = 0; i < N; ++i)
    if (!math::isfinite(a[i])) return false;
  return true;
}

// Row-major R x C matrix.
template <typename T, usize R, usize C>
struct Mat {
  T m[R][C];

  constexpr T& operator()(usize r, usize c) { return m[r][c]; }
  constexpr const T& operator()(usize r, usize c) const { return m[r][c]; }
  static constexpr usize rows() { return R; }
  static constexpr usize cols() { return C; }

  static constexpr Mat zero() {
    Mat r{};
    return r;
  }
  static constexpr Mat identity() {
    Mat r{};
    for (usize i = 0; i < R && i < C; ++i) r.m[i][i] = 1;
    return r;
  }
};

template <typename T>
using Mat4 = Mat<T, 4, 4>;

template <typename T, usize R, usize K, usize C>
constexpr Mat<T, R, C> operator*(const Mat<T, R, K>& a, const Mat<T, K, C>& b) {
  Mat<T, R, C> r{};
  for (usize i = 0; i < R; ++i)
    for (usize j = 0; j < C; ++j) {
      T s = 0;
      for (usize k = 0; k < K; ++k) s += a.m[i][k] * b.m[k][j];
      r.m[i][j] = s;
    }
  return r;
}

template <typename T, usize R, usize C>
constexpr Vec<T, R> operator*(const Mat<T, R, C>& a, const Vec<T, C>& x) {
  Vec<T, R> r{};
  for (usize i = 0; i < R; ++i) {
    T s = 0;
    for (usize k = 0; k < C; ++k) s += a.m[i][k] * x[k];
    r[i] = s;
  }
  return r;
}

template <typename T, usize R, usize C>
constexpr Mat<T, C, R> transpose(const Mat<T, R, C>& a) {
  Mat<T, C, R> r{};
  for (usize i = 0; i < R; ++i)
    for (usize j = 0; j < C; ++j) r.m[j][i] = a.m[i][j];
  return r;
}

// LU factorisation with partial pivoting, in place, of a square matrix.
// Returns false when a pivot is not larger than `pivot_tol` (singular to working precision).
// `det` receives the determinant.
template <typename T, usize N>
bool lu_factor(Mat<T, N, N>& a, usize (&perm)[N], T pivot_tol, T& det) {
  det = 1;
  for (usize i = 0; i < N; ++i) perm[i] = i;
  bool regular = true;
  for (usize k = 0; k < N; ++k) {
    usize p = k;
    T best = math::fabs(a.m[k][k]);
    for (usize i = k + 1; i < N; ++i) {
      const T v = math::fabs(a.m[i][k]);
      if (v > best) {
        best = v;
        p = i;
      }
    }
    if (p != k) {
      for (usize j = 0; j < N; ++j) {
        const T t = a.m[k][j];
        a.m[k][j] = a.m[p][j];
        a.m[p][j] = t;
      }
      const usize t = perm[k];
      perm[k] = perm[p];
      perm[p] = t;
      det = -det;
    }
    det *= a.m[k][k];
    if (!(best > pivot_tol)) {
      regular = false;
      continue;
    }
    for (usize i = k + 1; i < N; ++i) {
      a.m[i][k] /= a.m[k][k];
      for (usize j = k + 1; j < N; ++j) a.m[i][j] -= a.m[i][k] * a.m[k][j];
    }
  }
  return regular;
}

// Determinant of a square matrix by LU factorisation.
template <typename T, usize N>
T determinant(Mat<T, N, N> a) {
  usize perm[N];
  T det;
  lu_factor(a, perm, static_cast<T>(0), det);
  return det;
}

// Solves a x = b. Returns false, leaving x untouched, when a is singular to within `pivot_tol`.
template <typename T, usize N>
bool solve(Mat<T, N, N> a, const Vec<T, N>& b, Vec<T, N>& x, T pivot_tol) {
  usize perm[N];
  T det;
  if (!lu_factor(a, perm, pivot_tol, det)) return false;
  Vec<T, N> y{};
  for (usize i = 0; i < N; ++i) {
    T s = b[perm[i]];
    for (usize k = 0; k < i; ++k) s -= a.m[i][k] * y[k];
    y[i] = s;
  }
  for (usize ii = N; ii-- > 0;) {
    T s = y[ii];
    for (usize k = ii + 1; k < N; ++k) s -= a.m[ii][k] * x[k];
    x[ii] = s / a.m[ii][ii];
  }
  return true;
}

}  // namespace tendril
