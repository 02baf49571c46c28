// Orocos KDL as the oracle for the worm-drive arm's closed-form kinematics: poses and Jacobians
// over seeded random sweeps of in-range configurations, in double and in float. Every sweep
// runs twice: on the arm's configurations (theta4 set by the parallelogram) and with theta4
// free inside its range, which reaches every term of the 4-joint chain (on the arm,
// theta2 + theta3 + theta4 never changes).
//
// Count and seed: TENDRIL_SWEEP_COUNT / TENDRIL_SWEEP_SEED, or --sweep-count / --sweep-seed
// (tests/support/sweep.hpp). Each check reports its worst sample rather than every failure.
#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <ostream>
#include <string>

#include "oracle/worm3dof_kdl.hpp"
#include "support/sweep.hpp"
#include "tendril/arms/worm3dof.hpp"

namespace tendril::oracle {

const char* linkage_name(Linkage l) {
  return l == Linkage::Parallelogram ? "Parallelogram" : "FreeTheta4";
}

// For GoogleTest's messages (found by argument-dependent lookup).
void PrintTo(Linkage l, std::ostream* os) {
  *os << linkage_name(l);
}

namespace {

constexpr double kPi = std::numbers::pi;
constexpr long kDefaultCount = 100000;
constexpr double kTolDouble = 1e-12;  // m for translations, dimensionless for rotations
constexpr double kTolFloat = 1e-5;

// Largest deviation seen in a sweep, with the configuration where it happened.
struct Worst {
  double error = 0;
  worm3dof::Joints<double> q{};
  long sample = -1;

  void update(double e, const worm3dof::Joints<double>& at, long i) {
    if (!(e <= error)) {  // NaN counts as worst
      error = e;
      q = at;
      sample = i;
    }
  }

  std::string where() const {
    char buf[160];
    std::snprintf(buf, sizeof buf, "sample %ld, q = (%.9f, %.9f, %.9f, %.9f) deg", sample,
                  q[0] * 180 / kPi, q[1] * 180 / kPi, q[2] * 180 / kPi, q[3] * 180 / kPi);
    return buf;
  }
};

template <typename T>
double max_rotation_diff(const Mat4<T>& a, const KDL::Frame& f) {
  double e = 0;
  for (unsigned r = 0; r < 3; ++r)
    for (unsigned c = 0; c < 3; ++c)
      e = std::fmax(e, std::fabs(static_cast<double>(a.m[r][c]) - f.M(r, c)));
  return e;
}

template <typename T>
double max_translation_diff(const Mat4<T>& a, const KDL::Frame& f) {
  double e = 0;
  for (unsigned r = 0; r < 3; ++r)
    e = std::fmax(e, std::fabs(static_cast<double>(a.m[r][3]) - f.p(r)));
  return e;
}

// Largest difference between the first `rows` rows of a and of the KDL Jacobian.
template <typename T, usize R>
double max_jacobian_diff(const Mat<T, R, 4>& a, const KDL::Jacobian& j, unsigned rows) {
  double e = 0;
  for (unsigned r = 0; r < rows; ++r)
    for (unsigned c = 0; c < 4; ++c)
      e = std::fmax(e, std::fabs(static_cast<double>(a.m[r][c]) - j(r, c)));
  return e;
}

template <typename T>
worm3dof::Joints<T> cast(const worm3dof::Joints<double>& q) {
  return worm3dof::Joints<T>{
      {static_cast<T>(q[0]), static_cast<T>(q[1]), static_cast<T>(q[2]), static_cast<T>(q[3])}};
}

class Worm3dofKdlOracle : public ::testing::TestWithParam<Linkage> {
 protected:
  Worm3dofKdlOracle() : chain_(worm3dof_kdl_chain()), fk_(chain_), jac_solver_(chain_), jac_(4) {}

  KDL::Frame kdl_pose(const worm3dof::Joints<double>& q) {
    KDL::Frame f;
    EXPECT_GE(fk_.JntToCart(to_kdl(q), f), 0);
    return f;
  }

  const KDL::Jacobian& kdl_jacobian(const worm3dof::Joints<double>& q) {
    EXPECT_GE(jac_solver_.JntToJac(to_kdl(q), jac_), 0);
    return jac_;
  }

  ConfigurationSampler make_sampler(unsigned stream) const {
    return ConfigurationSampler(seed_ + stream, GetParam());
  }

  const long count_ = test::sweep_count(kDefaultCount);
  const unsigned seed_ = test::sweep_seed();
  const worm3dof::Model<double> model_ = worm3dof::default_model<double>();
  const worm3dof::Model<float> model_f_ = worm3dof::default_model<float>();
  const kin::DhChain<double, 4> dh_ = worm3dof::dh_chain(model_);
  KDL::Chain chain_;
  KDL::ChainFkSolverPos_recursive fk_;
  KDL::ChainJntToJacSolver jac_solver_;
  KDL::Jacobian jac_;
};

// The table the oracle is built from is the reference's Table 1 (alpha1 = 90 degrees).
TEST(Worm3dofKdlChain, DhTableIsTheReferenceTable) {
  const kin::DhChain<double, 4> dh = worm3dof::dh_chain(worm3dof::default_model<double>());
  const double a[4] = {0, 0.3, 0.3, 0.175};
  const double alpha[4] = {kPi / 2, 0, 0, 0};
  const double d[4] = {0.3, 0, 0, 0};
  for (usize i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(dh.link[i].a_m, a[i]) << "link " << i + 1;
    EXPECT_DOUBLE_EQ(dh.link[i].alpha_rad, alpha[i]) << "link " << i + 1;
    EXPECT_DOUBLE_EQ(dh.link[i].d_m, d[i]) << "link " << i + 1;
    EXPECT_EQ(dh.link[i].theta_offset_rad, 0.0) << "link " << i + 1;
  }
  const KDL::Chain chain = worm3dof_kdl_chain();
  EXPECT_EQ(chain.getNrOfJoints(), 4u);
  EXPECT_EQ(chain.getNrOfSegments(), 4u);
}

// Canonical posture (figure 8): upper arm vertical, forearm and end link horizontal.
TEST(Worm3dofKdlChain, CanonicalPostureIsTheReferenceGeometry) {
  const KDL::Chain chain = worm3dof_kdl_chain();
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::Frame f;
  ASSERT_GE(fk.JntToCart(to_kdl(worm3dof::Joints<double>{{0, kPi / 2, -kPi / 2, 0}}), f), 0);
  EXPECT_NEAR(f.p.x(), 0.3 + 0.175, kTolDouble);
  EXPECT_NEAR(f.p.y(), 0, kTolDouble);
  EXPECT_NEAR(f.p.z(), 0.3 + 0.3, kTolDouble);
}

TEST_P(Worm3dofKdlOracle, PoseMatchesKdl) {
  ConfigurationSampler sampler = make_sampler(0);
  Worst pose_rot, pose_pos, dh_rot, dh_pos, fwd_pos, fwd_end;
  for (long i = 0; i < count_; ++i) {
    const worm3dof::Joints<double> q = sampler.next();
    const KDL::Frame f = kdl_pose(q);
    const Mat4<double> p = worm3dof::pose(model_, q);
    const Mat4<double> h = dh_.forward(q);
    const worm3dof::Endpoint<double> e = worm3dof::forward(model_, q);
    pose_rot.update(max_rotation_diff(p, f), q, i);
    pose_pos.update(max_translation_diff(p, f), q, i);
    dh_rot.update(max_rotation_diff(h, f), q, i);
    dh_pos.update(max_translation_diff(h, f), q, i);
    double ep = 0;
    for (unsigned r = 0; r < 3; ++r) ep = std::fmax(ep, std::fabs(e.p_m[r] - f.p(r)));
    fwd_pos.update(ep, q, i);
    // The end link's angle in the arm's plane: R(2,0) = sin, R(2,1) = cos of theta234.
    const double kdl_end = std::atan2(f.M(2, 0), f.M(2, 1));
    fwd_end.update(std::fabs(std::remainder(e.theta_end_rad - kdl_end, 2 * kPi)), q, i);
  }
  EXPECT_LE(pose_rot.error, kTolDouble) << "pose() rotation, " << pose_rot.where();
  EXPECT_LE(pose_pos.error, kTolDouble) << "pose() translation, " << pose_pos.where();
  EXPECT_LE(dh_rot.error, kTolDouble) << "DhChain::forward rotation, " << dh_rot.where();
  EXPECT_LE(dh_pos.error, kTolDouble) << "DhChain::forward translation, " << dh_pos.where();
  EXPECT_LE(fwd_pos.error, kTolDouble) << "forward() position, " << fwd_pos.where();
  EXPECT_LE(fwd_end.error, kTolDouble) << "forward() theta_end, " << fwd_end.where();
  RecordProperty("samples", std::to_string(count_));
}

TEST_P(Worm3dofKdlOracle, JacobianMatchesKdl) {
  ConfigurationSampler sampler = make_sampler(1);
  Worst arm_lin, dh_lin, dh_ang;
  for (long i = 0; i < count_; ++i) {
    const worm3dof::Joints<double> q = sampler.next();
    const KDL::Jacobian& j = kdl_jacobian(q);
    arm_lin.update(max_jacobian_diff(worm3dof::jacobian(model_, q), j, 3), q, i);
    const Mat<double, 6, 4> g = dh_.geometric_jacobian(q);
    dh_lin.update(max_jacobian_diff(g, j, 3), q, i);
    // The angular rows too: the geometric Jacobian has them, worm3dof::jacobian does not.
    double ang = 0;
    for (unsigned r = 3; r < 6; ++r)
      for (unsigned c = 0; c < 4; ++c) ang = std::fmax(ang, std::fabs(g.m[r][c] - j(r, c)));
    dh_ang.update(ang, q, i);
  }
  EXPECT_LE(arm_lin.error, kTolDouble) << "jacobian() rows 1-3, " << arm_lin.where();
  EXPECT_LE(dh_lin.error, kTolDouble) << "geometric_jacobian linear rows, " << dh_lin.where();
  EXPECT_LE(dh_ang.error, kTolDouble) << "geometric_jacobian angular rows, " << dh_ang.where();
}

// The float core against the double oracle at the same (double) configuration: the error
// includes rounding the configuration and the link lengths to float.
TEST_P(Worm3dofKdlOracle, FloatPoseAndJacobianMatchKdl) {
  ConfigurationSampler sampler = make_sampler(2);
  Worst rot, pos, jac_lin;
  for (long i = 0; i < count_; ++i) {
    const worm3dof::Joints<double> q = sampler.next();
    const worm3dof::Joints<float> qf = cast<float>(q);
    const KDL::Frame f = kdl_pose(q);
    const Mat4<float> p = worm3dof::pose(model_f_, qf);
    rot.update(max_rotation_diff(p, f), q, i);
    pos.update(max_translation_diff(p, f), q, i);
    jac_lin.update(max_jacobian_diff(worm3dof::jacobian(model_f_, qf), kdl_jacobian(q), 3), q, i);
  }
  EXPECT_LE(pos.error, kTolFloat) << "pose<float>() translation (m), " << pos.where();
  EXPECT_LE(rot.error, kTolFloat) << "pose<float>() rotation, " << rot.where();
  EXPECT_LE(jac_lin.error, kTolFloat) << "jacobian<float>() rows 1-3, " << jac_lin.where();
}

INSTANTIATE_TEST_SUITE_P(Linkage, Worm3dofKdlOracle,
                         ::testing::Values(Linkage::Parallelogram, Linkage::FreeTheta4),
                         [](const ::testing::TestParamInfo<Linkage>& info) {
                           return std::string(linkage_name(info.param));
                         });

}  // namespace

}  // namespace tendril::oracle
