// How the benchmarks set up KDL's Levenberg-Marquardt IK on the worm-drive arm, in one place so
// the timed runs and the accuracy check use the same solver.
#pragma once

#include <Eigen/Core>
#include <kdl/chain.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/jntarray.hpp>

#include <memory>

#include "tendril/arms/worm3dof_model.hpp"

namespace tendril::bench {

// Stop when the position error is below 0.1 micrometre: ten times tighter than the 1e-6 m that
// counts as a success, and the loosest setting that meets it (KDL's default is 1e-5).
inline constexpr double kLmaEps_m = 1e-7;
inline constexpr int kLmaMaxIterations = 500;  // KDL's default
inline constexpr double kLmaSuccessTolerance_m = 1e-6;

// Position only: translation weighted 1, rotation 0.
inline Eigen::Matrix<double, 6, 1> position_only_weights() {
  Eigen::Matrix<double, 6, 1> l;
  l << 1, 1, 1, 0, 0, 0;
  return l;
}

inline std::unique_ptr<KDL::ChainIkSolverPos_LMA> make_lma(const KDL::Chain& chain) {
  return std::make_unique<KDL::ChainIkSolverPos_LMA>(chain, position_only_weights(), kLmaEps_m,
                                                     kLmaMaxIterations);
}

// Every solve starts from the canonical posture (0, 90, -90, 0) degrees.
inline KDL::JntArray lma_seed() {
  const worm3dof::Model<double> m = worm3dof::default_model<double>();
  KDL::JntArray q(4);
  q(0) = m.canonical_rad[0];
  q(1) = m.canonical_rad[1];
  q(2) = m.canonical_rad[2];
  q(3) = m.theta_end_rad - m.canonical_rad[1] - m.canonical_rad[2];
  return q;
}

}  // namespace tendril::bench
