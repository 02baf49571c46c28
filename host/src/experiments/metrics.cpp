// The experiments' metrics (metrics.hpp): plain loops over the series.
#include "tendril/host/experiments/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tendril::host::experiments {

namespace {

Vec3d sub(const Vec3d& a, const Vec3d& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
double dot(const Vec3d& a, const Vec3d& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

}  // namespace

double distance(const Vec3d& a, const Vec3d& b) {
  const Vec3d d = sub(a, b);
  return std::sqrt(dot(d, d));
}

double rms(std::span<const double> values) {
  if (values.empty()) return 0;
  double s = 0;
  for (double v : values) s += v * v;
  return std::sqrt(s / static_cast<double>(values.size()));
}

double max_value(std::span<const double> values) {
  if (values.empty()) return 0;
  return *std::max_element(values.begin(), values.end());
}

std::vector<double> error_norms(std::span<const Vec3d> measured, std::span<const Vec3d> target) {
  if (measured.size() != target.size())
    throw std::invalid_argument("error_norms: " + std::to_string(measured.size()) +
                                " measured samples against " + std::to_string(target.size()) +
                                " targets");
  std::vector<double> e(measured.size());
  for (std::size_t k = 0; k < e.size(); ++k) e[k] = distance(measured[k], target[k]);
  return e;
}

ErrorStats error_stats(std::span<const double> errors, std::span<const double> t_s) {
  if (errors.size() != t_s.size())
    throw std::invalid_argument("error_stats: " + std::to_string(errors.size()) +
                                " errors against " + std::to_string(t_s.size()) + " times");
  ErrorStats s;
  s.samples = errors.size();
  s.rmse = rms(errors);
  for (std::size_t k = 0; k < errors.size(); ++k) {
    if (errors[k] > s.max || k == 0) {
      s.max = errors[k];
      s.max_t_s = t_s[k];
    }
  }
  return s;
}

double distance_to_circle(const Vec3d& p, const Vec3d& c, const Vec3d& n, double r) {
  const Vec3d d = sub(p, c);
  const double h = dot(d, n);  // out of the plane
  const Vec3d in{d[0] - h * n[0], d[1] - h * n[1], d[2] - h * n[2]};
  const double radial = std::sqrt(dot(in, in)) - r;
  return std::sqrt(radial * radial + h * h);
}

double distance_to_polyline(const Vec3d& p, std::span<const Vec3d> vertices) {
  if (vertices.empty()) throw std::invalid_argument("distance_to_polyline: no vertices");
  if (vertices.size() == 1) return distance(p, vertices[0]);
  double best = INFINITY;
  for (std::size_t k = 0; k + 1 < vertices.size(); ++k) {
    const Vec3d a = vertices[k], ab = sub(vertices[k + 1], a), ap = sub(p, a);
    const double len2 = dot(ab, ab);
    const double u = len2 > 0 ? std::clamp(dot(ap, ab) / len2, 0.0, 1.0) : 0.0;
    const Vec3d q{a[0] + u * ab[0], a[1] + u * ab[1], a[2] + u * ab[2]};
    best = std::min(best, distance(p, q));
  }
  return best;
}

Repeatability repeatability(std::span<const Vec3d> positions) {
  const std::size_t n = positions.size();
  if (n < 2)
    throw std::invalid_argument("repeatability needs at least 2 positions, " + std::to_string(n) +
                                " given");
  Repeatability r;
  r.n = n;
  for (const Vec3d& p : positions)
    for (int a = 0; a < 3; ++a) r.mean[a] += p[a] / static_cast<double>(n);
  Vec3d lo = positions[0], hi = positions[0];
  for (const Vec3d& p : positions) {
    r.deviations.push_back(sub(p, r.mean));
    r.distances.push_back(distance(p, r.mean));
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  }
  for (double l : r.distances) r.mean_distance += l / static_cast<double>(n);
  double ss = 0;
  Vec3d axis_ss{};
  for (std::size_t j = 0; j < n; ++j) {
    ss += (r.distances[j] - r.mean_distance) * (r.distances[j] - r.mean_distance);
    for (int a = 0; a < 3; ++a) axis_ss[a] += r.deviations[j][a] * r.deviations[j][a];
  }
  r.sd_distance = std::sqrt(ss / static_cast<double>(n - 1));
  r.rp = r.mean_distance + 3 * r.sd_distance;
  for (int a = 0; a < 3; ++a) {
    r.axis_sd[a] = std::sqrt(axis_ss[a] / static_cast<double>(n - 1));
    r.axis_range[a] = hi[a] - lo[a];
  }
  return r;
}

std::optional<std::size_t> first_index(std::span<const double> values,
                                       const std::function<bool(double)>& pred, std::size_t from) {
  for (std::size_t k = from; k < values.size(); ++k)
    if (pred(values[k])) return k;
  return std::nullopt;
}

std::optional<double> first_crossing_s(std::span<const double> signed_values,
                                       std::span<const double> t_s) {
  if (signed_values.size() != t_s.size())
    throw std::invalid_argument("first_crossing_s: " + std::to_string(signed_values.size()) +
                                " values against " + std::to_string(t_s.size()) + " times");
  for (std::size_t k = 0; k < signed_values.size(); ++k) {
    if (!(signed_values[k] >= 0)) continue;
    if (k == 0) return t_s[0];
    const double a = signed_values[k - 1], b = signed_values[k];
    const double u = b > a ? -a / (b - a) : 1.0;
    return t_s[k - 1] + std::clamp(u, 0.0, 1.0) * (t_s[k] - t_s[k - 1]);
  }
  return std::nullopt;
}

}  // namespace tendril::host::experiments
