// Shared helpers for the LingXtend tests: degrees, and random configurations inside every
// limit of the mechanism.
#pragma once

#include <cmath>
#include <random>

#include "tendril/arms/lingxtend.hpp"

namespace tendril::lingxtend {

inline double deg(double d) { return d * M_PI / 180.0; }

// A uniform sample of configurations inside every limit: the split over its range, slider 1
// over the travel that split leaves, the joints over their ranges.
template <typename T>
Inputs<T> random_inputs(const Model<T>& m, std::mt19937_64& rng) {
  auto u = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const Model<double> md = default_model<double>();
  const double span = u(min_span(md), max_span(md));
  const double s1 = u(0, slider1_travel(md, span).max);
  Inputs<T> q{{static_cast<T>(s1), static_cast<T>(s1 + span), 0, 0, 0, 0}};
  for (int i = 0; i < 4; ++i)
    q[2 + i] = static_cast<T>(
        u(static_cast<double>(m.joint_rad[i].min), static_cast<double>(m.joint_rad[i].max)));
  return q;
}

}  // namespace tendril::lingxtend
