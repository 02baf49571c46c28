// Success rates of the IK solvers on the benchmark targets, judged by KDL's forward kinematics
// of each returned configuration. Untimed; run once after the benchmarks.
#pragma once

#include <cstddef>

namespace tendril::bench {

struct SolverAccuracy {
  std::size_t total = 0;
  std::size_t solved = 0;      // reported success and reached the target within tolerance_m
  double tolerance_m = 0;      // position error that still counts as reached
  double max_error_m = 0;      // largest position error among the solved targets
  double mean_iterations = 0;  // iterative solvers only
  std::size_t in_ranges = 0;   // solved, with theta1..theta3 inside their joint ranges
  std::size_t on_linkage = 0;  // solved, with theta2 + theta3 + theta4 = theta_end (1e-6 rad)

  double rate() const { return total ? static_cast<double>(solved) / total : 0; }
};

struct Accuracy {
  SolverAccuracy ours_double;  // worm3dof::inverse<double>, tolerance 1e-9 m
  SolverAccuracy ours_float;   // worm3dof::inverse<float>, tolerance 1e-5 m
  SolverAccuracy kdl_lma;      // return code >= 0, tolerance 1e-6 m
};

Accuracy measure_accuracy();

}  // namespace tendril::bench
