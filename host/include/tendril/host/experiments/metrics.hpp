// The numbers the experiments report, computed from recorded series: tracking error (RMSE and
// largest error), distance from a geometric path, ISO 9283 position repeatability, and the
// times between events in a series (contact to motors off).
//
// Everything here is a pure function of its inputs so that the tests can feed synthetic series
// with known answers. Units are whatever the caller's series carry (the experiments use SI:
// m, s); each function says what it assumes.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <vector>

namespace tendril::host::experiments {

using Vec3d = std::array<double, 3>;

double distance(const Vec3d& a, const Vec3d& b);

// Root mean square of the values; 0 for none.
double rms(std::span<const double> values);

// Largest value; 0 for none.
double max_value(std::span<const double> values);

// The error series |measured[k] - target[k]| (the two must have the same length).
std::vector<double> error_norms(std::span<const Vec3d> measured, std::span<const Vec3d> target);

// Tracking error of a series: RMSE and the largest error, with the time of the largest.
struct ErrorStats {
  std::size_t samples = 0;
  double rmse = 0;
  double max = 0;
  double max_t_s = 0;
};
ErrorStats error_stats(std::span<const double> errors, std::span<const double> t_s);

// Distance from p to a circle (centre c, unit normal n, radius r): the in-plane radial error
// and the out-of-plane offset combined.
double distance_to_circle(const Vec3d& p, const Vec3d& c, const Vec3d& n, double r);

// Distance from p to the closed or open polyline through `vertices` (at least one).
double distance_to_polyline(const Vec3d& p, std::span<const Vec3d> vertices);

// Position repeatability as ISO 9283 defines it (and the LingXtend paper reports it): of n
// positions reached for one commanded point, the barycentre P-bar, each position's distance
// l_j from it, their mean l-bar and sample standard deviation S_l, and RP = l-bar + 3 S_l.
// Also the per-axis spread (sample standard deviation, and the range max - min). Needs n >= 2.
struct Repeatability {
  std::size_t n = 0;
  Vec3d mean{};
  std::vector<Vec3d> deviations;  // P_j - P-bar, in trial order
  std::vector<double> distances;  // l_j
  double mean_distance = 0;       // l-bar
  double sd_distance = 0;         // S_l
  double rp = 0;                  // l-bar + 3 S_l
  Vec3d axis_sd{};
  Vec3d axis_range{};
};
Repeatability repeatability(std::span<const Vec3d> positions);

// The first index at or after `from` whose value satisfies `pred`; nullopt if none.
std::optional<std::size_t> first_index(std::span<const double> values,
                                       const std::function<bool(double)>& pred,
                                       std::size_t from = 0);

// The time at which a signed series first crosses from < 0 to >= 0, interpolated linearly
// between the two samples around the crossing (the sample time itself when it is the first
// sample). Used for contact onset from the penetration depth sampled once a control cycle.
std::optional<double> first_crossing_s(std::span<const double> signed_values,
                                       std::span<const double> t_s);

}  // namespace tendril::host::experiments
