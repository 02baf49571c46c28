// Orocos KDL as an independent oracle for the worm-drive 3-DOF arm's kinematics.
//
// The KDL chain is built from the core's DH table, but everything computed on it (products of
// frames, the Jacobian, the iterative IK) is KDL's own code. Shared by the oracle tests
// (tests/oracle) and the benchmarks (bench/), so both work on the same chain and draw the same
// configurations for a given seed.
#pragma once

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/segment.hpp>

#include <cstdint>
#include <random>

#include "tendril/arms/worm3dof.hpp"
#include "tendril/kin/dh.hpp"
#include "tendril/math/vec.hpp"

namespace tendril::oracle {

// One KDL segment per classic-DH link: a revolute joint about z_{i-1}, then
// Frame::DH(a, alpha, d, theta_offset) = Rot_z(theta_offset) Trans_z(d) Trans_x(a) Rot_x(alpha).
// KDL's segment pose is joint(q) * tip, so link i's transform is Rot_z(q + theta_offset) ...
template <usize N>
inline KDL::Chain kdl_chain(const kin::DhChain<double, N>& c) {
  KDL::Chain chain;
  for (usize i = 0; i < N; ++i) {
    const kin::DhLink<double>& l = c.link[i];
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                                  KDL::Frame::DH(l.a_m, l.alpha_rad, l.d_m, l.theta_offset_rad)));
  }
  return chain;
}

// The worm-drive arm with the parameters of models/worm3dof.yaml.
inline KDL::Chain worm3dof_kdl_chain() {
  return kdl_chain(worm3dof::dh_chain(worm3dof::default_model<double>()));
}

template <typename T>
inline KDL::JntArray to_kdl(const worm3dof::Joints<T>& q) {
  KDL::JntArray j(4);
  for (unsigned i = 0; i < 4; ++i) j(i) = static_cast<double>(q[i]);
  return j;
}

inline Mat4<double> to_mat4(const KDL::Frame& f) {
  Mat4<double> h{};
  for (unsigned r = 0; r < 3; ++r) {
    for (unsigned c = 0; c < 3; ++c) h.m[r][c] = f.M(r, c);
    h.m[r][3] = f.p(r);
  }
  h.m[3][3] = 1;
  return h;
}

// Whether a sampled configuration obeys the end-link parallelogram.
enum class Linkage {
  Parallelogram,  // theta4 = theta_end - theta2 - theta3, as on the arm
  FreeTheta4,     // theta4 drawn on its own inside its range: the bare 4-joint DH chain
};

// Seeded uniform sampler of configurations inside the joint ranges. With the parallelogram,
// theta2 + theta3 + theta4 is the same for every sample, so formulas in theta234 are only
// exercised at one angle; the free-theta4 draws cover the rest of the chain's configurations.
// The draws come from the raw 64-bit Mersenne Twister output, whose sequence the C++ standard
// fixes, so a seed gives the same configurations with every standard library.
class ConfigurationSampler {
 public:
  explicit ConfigurationSampler(
      std::uint64_t seed, Linkage linkage = Linkage::Parallelogram,
      const worm3dof::Model<double>& m = worm3dof::default_model<double>())
      : model_(m), linkage_(linkage), rng_(seed) {}

  worm3dof::Joints<double> next() {
    const double t1 = uniform(model_.joint_rad[0]);
    const double t2 = uniform(model_.joint_rad[1]);
    const double t3 = uniform(model_.joint_rad[2]);
    worm3dof::Joints<double> q = worm3dof::complete(model_, t1, t2, t3);
    if (linkage_ == Linkage::FreeTheta4) q[3] = uniform(worm3dof::theta4_range(model_));
    return q;
  }

 private:
  // Uniform in [min, max] from the top 53 bits of one draw.
  double uniform(const worm3dof::Range<double>& r) {
    const double u = static_cast<double>(rng_() >> 11) * 0x1p-53;
    return r.min + u * (r.max - r.min);
  }

  worm3dof::Model<double> model_;
  Linkage linkage_;
  std::mt19937_64 rng_;
};

}  // namespace tendril::oracle
