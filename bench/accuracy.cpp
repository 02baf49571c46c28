#include "accuracy.hpp"

#include <kdl/chainfksolverpos_recursive.hpp>

#include <cmath>
#include <limits>

#include "dataset.hpp"
#include "kdl_lma.hpp"
#include "oracle/worm3dof_kdl.hpp"
#include "tendril/arms/worm3dof.hpp"

namespace tendril::bench {
namespace {

constexpr double kOursDoubleTolerance_m = 1e-9;
constexpr double kOursFloatTolerance_m = 1e-5;
constexpr double kLinkageTolerance_rad = 1e-6;

// Distance between the endpoint of q (KDL's forward kinematics) and the target.
double position_error(KDL::ChainFkSolverPos_recursive& fk, const KDL::JntArray& q,
                      const Vec3<double>& target) {
  KDL::Frame f;
  if (fk.JntToCart(q, f) < 0) return std::numeric_limits<double>::infinity();
  return std::hypot(f.p.x() - target[0], f.p.y() - target[1], f.p.z() - target[2]);
}

// Range and linkage checks, with angles wrapped to (-pi, pi] first (KDL's joints are
// unbounded, so its solutions may be off by whole turns).
void classify(const worm3dof::Model<double>& m, const KDL::JntArray& q, SolverAccuracy& a) {
  bool in = true;
  for (unsigned k = 0; k < 3; ++k) {
    const double v = math::wrap_angle(q(k));
    in = in && v >= m.joint_rad[k].min && v <= m.joint_rad[k].max;
  }
  if (in) ++a.in_ranges;
  const double linkage = math::wrap_angle(q(1) + q(2) + q(3) - m.theta_end_rad);
  if (std::fabs(linkage) < kLinkageTolerance_rad) ++a.on_linkage;
}

template <typename T>
SolverAccuracy ours(KDL::ChainFkSolverPos_recursive& fk, double tolerance_m) {
  const Dataset& d = dataset();
  const worm3dof::Model<T> m = worm3dof::default_model<T>();
  const worm3dof::Model<double> md = worm3dof::default_model<double>();
  SolverAccuracy a;
  a.tolerance_m = tolerance_m;
  for (std::size_t i = 0; i < kSampleCount; ++i) {
    ++a.total;
    const worm3dof::IkResult<T> r = worm3dof::inverse(m, d.targets<T>()[i]);
    if (r.status != Status::Ok) continue;
    const KDL::JntArray q = oracle::to_kdl(r.q);
    const double e = position_error(fk, q, d.p_m[i]);
    if (e < tolerance_m) {
      classify(md, q, a);
      ++a.solved;
      a.max_error_m = std::fmax(a.max_error_m, e);
    }
  }
  return a;
}

SolverAccuracy kdl(KDL::ChainFkSolverPos_recursive& fk, const KDL::Chain& chain) {
  const Dataset& d = dataset();
  const worm3dof::Model<double> md = worm3dof::default_model<double>();
  const auto solver = make_lma(chain);
  const KDL::JntArray seed = lma_seed();
  KDL::JntArray q(4);
  SolverAccuracy a;
  a.tolerance_m = kLmaSuccessTolerance_m;
  double iterations = 0;
  for (std::size_t i = 0; i < kSampleCount; ++i) {
    ++a.total;
    const int rc = solver->CartToJnt(seed, d.goal[i], q);
    iterations += solver->lastNrOfIter;
    if (rc < 0) continue;
    const double e = position_error(fk, q, d.p_m[i]);
    if (e < kLmaSuccessTolerance_m) {
      classify(md, q, a);
      ++a.solved;
      a.max_error_m = std::fmax(a.max_error_m, e);
    }
  }
  a.mean_iterations = iterations / kSampleCount;
  return a;
}

}  // namespace

Accuracy measure_accuracy() {
  const KDL::Chain chain = oracle::worm3dof_kdl_chain();
  KDL::ChainFkSolverPos_recursive fk(chain);
  Accuracy acc;
  acc.ours_double = ours<double>(fk, kOursDoubleTolerance_m);
  acc.ours_float = ours<float>(fk, kOursFloatTolerance_m);
  acc.kdl_lma = kdl(fk, chain);
  return acc;
}

}  // namespace tendril::bench
