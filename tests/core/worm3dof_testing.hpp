// Shared helpers for the worm3dof tests: random in-range configurations and unit helpers.
#pragma once

#include <random>

#include "tendril/arms/worm3dof.hpp"

namespace tendril::test {

template <typename T>
T deg(double d) {
  return static_cast<T>(d * 3.14159265358979323846 / 180.0);
}

// Uniform sample of the three actuated joints inside their ranges, theta4 completed.
template <typename T>
worm3dof::Joints<T> random_joints(const worm3dof::Model<T>& m, std::mt19937_64& rng) {
  auto draw = [&](const worm3dof::Range<T>& r) {
    std::uniform_real_distribution<double> u(static_cast<double>(r.min), static_cast<double>(r.max));
    return static_cast<T>(u(rng));
  };
  return worm3dof::complete(m, draw(m.joint_rad[0]), draw(m.joint_rad[1]), draw(m.joint_rad[2]));
}

template <typename T>
double distance(const Vec3<T>& a, const Vec3<T>& b) {
  double s = 0;
  for (int i = 0; i < 3; ++i) {
    const double d = static_cast<double>(a[i]) - static_cast<double>(b[i]);
    s += d * d;
  }
  return std::sqrt(s);
}

}  // namespace tendril::test
