// The benchmarks' inputs: a fixed, seeded set of in-range configurations of the worm-drive arm
// and the endpoint targets they reach, shared by every benchmark and by the accuracy check so
// that all solvers see the same problems.
#pragma once

#include <kdl/frames.hpp>

#include <array>
#include <cstddef>
#include <cstdint>

#include "tendril/arms/worm3dof.hpp"
#include "tendril/math/vec.hpp"

namespace tendril::bench {

// A power of two, so the benchmarks cycle through the set with a mask.
inline constexpr std::size_t kSampleCount = 1024;
inline constexpr std::size_t kSampleMask = kSampleCount - 1;
inline constexpr std::uint64_t kSampleSeed = 20240611;

struct Dataset {
  std::array<worm3dof::Joints<double>, kSampleCount> q;
  std::array<worm3dof::Joints<float>, kSampleCount> q_f;  // q rounded to float
  std::array<Vec3<double>, kSampleCount> p_m;   // endpoint of q, by KDL's forward kinematics
  std::array<Vec3<float>, kSampleCount> p_f_m;  // p_m rounded to float
  std::array<KDL::Frame, kSampleCount> goal;    // p_m as a KDL goal (rotation left at identity)

  template <typename T>
  const std::array<worm3dof::Joints<T>, kSampleCount>& joints() const;
  template <typename T>
  const std::array<Vec3<T>, kSampleCount>& targets() const;
};

template <>
inline const std::array<worm3dof::Joints<double>, kSampleCount>& Dataset::joints<double>() const {
  return q;
}
template <>
inline const std::array<worm3dof::Joints<float>, kSampleCount>& Dataset::joints<float>() const {
  return q_f;
}
template <>
inline const std::array<Vec3<double>, kSampleCount>& Dataset::targets<double>() const {
  return p_m;
}
template <>
inline const std::array<Vec3<float>, kSampleCount>& Dataset::targets<float>() const {
  return p_f_m;
}

// Built on first use, then shared read-only.
const Dataset& dataset();

}  // namespace tendril::bench
