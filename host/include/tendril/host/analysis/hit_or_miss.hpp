// Hit-or-miss Monte Carlo: the measure of a region from points drawn uniformly in a box that
// holds it, and a test of whether each point is inside.
//
//   estimate  |box| * hits / points
//   sigma     |box| * sqrt(p (1 - p) / points)         one standard error of the binomial count
//
// with p the fraction of hits, taken as (hits + 1/2) / (points + 1) so that a run with no hits
// or no misses still states an uncertainty. The estimate is unbiased whatever the region's shape
// (convex or not, with holes or not) as long as the test is exact and the box holds the region;
// its standard error shrinks as points^(-1/2) and does not depend on the dimension.
//
// The points are drawn in chunks, each from its own generator seeded from (seed, stream, chunk),
// and counted per chunk, so the result is the same whatever the number of threads.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#include "tendril/host/analysis/arm.hpp"

namespace tendril::host::analysis {

struct HitOrMissEstimate {
  std::uint64_t points = 0;  // drawn in the box
  std::uint64_t hits = 0;    // inside the region
  double box_measure = 0;    // m^3 or m^2
  double estimate = 0;       // m^3 or m^2
  double sigma = 0;          // one standard error
};

// The estimate from `hits` of `points` in a box of measure `box_measure`.
HitOrMissEstimate hit_or_miss_estimate(std::uint64_t hits, std::uint64_t points,
                                       double box_measure);

// Draws `points` points uniformly in `box` (one interval per coordinate) and counts those for
// which inside(coordinates) is true. `inside` is called from `threads` threads at once (0: one
// per core). `done`, when not null, is advanced by every point tested, for a progress display.
// Throws std::invalid_argument for an empty box or range.
HitOrMissEstimate hit_or_miss(const std::vector<Interval>& box, std::uint64_t points,
                              std::uint64_t seed, std::uint64_t stream, unsigned threads,
                              const std::function<bool(const double*)>& inside,
                              std::atomic<std::uint64_t>* done = nullptr);

}  // namespace tendril::host::analysis
