#include "dataset.hpp"

#include <kdl/chainfksolverpos_recursive.hpp>

#include <memory>

#include "oracle/worm3dof_kdl.hpp"

namespace tendril::bench {

namespace {

std::unique_ptr<Dataset> build() {
  auto d = std::make_unique<Dataset>();
  const KDL::Chain chain = oracle::worm3dof_kdl_chain();
  KDL::ChainFkSolverPos_recursive fk(chain);
  oracle::ConfigurationSampler sampler(kSampleSeed);
  for (std::size_t i = 0; i < kSampleCount; ++i) {
    d->q[i] = sampler.next();
    KDL::Frame f;
    fk.JntToCart(oracle::to_kdl(d->q[i]), f);
    d->goal[i] = KDL::Frame(f.p);
    for (unsigned k = 0; k < 4; ++k) d->q_f[i][k] = static_cast<float>(d->q[i][k]);
    for (unsigned k = 0; k < 3; ++k) {
      d->p_m[i][k] = f.p(k);
      d->p_f_m[i][k] = static_cast<float>(f.p(k));
    }
  }
  return d;
}

}  // namespace

const Dataset& dataset() {
  static const std::unique_ptr<Dataset> d = build();
  return *d;
}

}  // namespace tendril::bench
