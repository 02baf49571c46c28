// The benchmarks of the worm-drive arm's kinematics and of the KDL IK they are compared with.
#pragma once

namespace tendril::bench {

// Registered names; the summary looks the results up by these.
template <typename T>
struct Names;

template <>
struct Names<double> {
  static constexpr const char* forward = "worm3dof::forward<double>";
  static constexpr const char* pose = "worm3dof::pose<double>";
  static constexpr const char* inverse = "worm3dof::inverse<double>";
  static constexpr const char* jacobian = "worm3dof::jacobian<double>";
};

template <>
struct Names<float> {
  static constexpr const char* forward = "worm3dof::forward<float>";
  static constexpr const char* pose = "worm3dof::pose<float>";
  static constexpr const char* inverse = "worm3dof::inverse<float>";
  static constexpr const char* jacobian = "worm3dof::jacobian<float>";
};

inline constexpr const char* kKdlLmaName = "KDL::ChainIkSolverPos_LMA<double>";

// Registers every benchmark with Google Benchmark (before RunSpecifiedBenchmarks).
void register_benchmarks();

}  // namespace tendril::bench
