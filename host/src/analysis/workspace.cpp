// The Monte Carlo workspace sampler: chunks, threads, the pilot run and the reductions, then
// hit or miss for the models that test membership.
#include "tendril/host/analysis/workspace.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "tendril/host/analysis/random.hpp"

namespace tendril::host::analysis {

namespace {

constexpr std::uint64_t k_chunk = 65536;  // samples per chunk: the unit of seeding and merging
constexpr std::size_t k_batch = 256;      // samples per call of WorkspaceModel::evaluate
constexpr std::uint64_t k_pilot = 65536;  // samples of the pilot run that fits the grids
constexpr std::uint64_t k_stream_main = 1;
constexpr std::uint64_t k_stream_pilot = 2;
constexpr std::uint64_t k_stream_volume_points = 3;   // hit or miss in the bounding box
constexpr std::uint64_t k_stream_section_points = 4;  // hit or miss in the section rectangle
// The grids extend this fraction of the pilot's extent beyond it on every side.
constexpr double k_grid_margin = 0.1;

constexpr double k_inf = std::numeric_limits<double>::infinity();

// Per-chunk sums and extremes, merged in chunk order.
struct ChunkStats {
  std::uint64_t valid = 0;
  std::uint64_t outside = 0;
  double lo[3] = {k_inf, k_inf, k_inf};
  double hi[3] = {-k_inf, -k_inf, -k_inf};
  double r2_max = 0;
  double y_abs_max = 0;
  double u_lo = k_inf, u_hi = -k_inf, v_lo = k_inf, v_hi = -k_inf;
  double sum_w = 0, sum_w2 = 0;
  double sum_s = 0, sum_s2 = 0;

  void add(const WorkspaceSample& s) {
    ++valid;
    const double p[3] = {s.x_m, s.y_m, s.z_m};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
    r2_max = std::max(r2_max, s.x_m * s.x_m + s.y_m * s.y_m);
    y_abs_max = std::max(y_abs_max, std::fabs(s.y_m));
    u_lo = std::min(u_lo, s.section_u_m);
    u_hi = std::max(u_hi, s.section_u_m);
    v_lo = std::min(v_lo, s.section_v_m);
    v_hi = std::max(v_hi, s.section_v_m);
    sum_w += s.volume_weight;
    sum_w2 += s.volume_weight * s.volume_weight;
    sum_s += s.section_weight;
    sum_s2 += s.section_weight * s.section_weight;
  }

  void merge(const ChunkStats& c) {
    valid += c.valid;
    outside += c.outside;
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], c.lo[a]);
      hi[a] = std::max(hi[a], c.hi[a]);
    }
    r2_max = std::max(r2_max, c.r2_max);
    y_abs_max = std::max(y_abs_max, c.y_abs_max);
    u_lo = std::min(u_lo, c.u_lo);
    u_hi = std::max(u_hi, c.u_hi);
    v_lo = std::min(v_lo, c.v_lo);
    v_hi = std::max(v_hi, c.v_hi);
    sum_w += c.sum_w;
    sum_w2 += c.sum_w2;
    sum_s += c.sum_s;
    sum_s2 += c.sum_s2;
  }
};

// Draws `n` samples of one chunk and hands each to f(sample, coordinates, index in chunk),
// after before(batch, count) has seen each batch.
template <typename B, typename F>
void run_chunk(const WorkspaceModel& model, const std::vector<Interval>& box, std::uint64_t seed,
               std::uint64_t stream, std::uint64_t chunk, std::uint64_t n, B&& before, F&& f) {
  Xoshiro256Plus rng(seed, stream, chunk);
  const std::size_t dim = box.size();
  std::vector<double> q(k_batch * dim);
  std::vector<WorkspaceSample> out(k_batch);
  for (std::uint64_t start = 0; start < n; start += k_batch) {
    const std::size_t m = static_cast<std::size_t>(std::min<std::uint64_t>(k_batch, n - start));
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t a = 0; a < dim; ++a)
        q[i * dim + a] = box[a].min + (box[a].max - box[a].min) * rng.uniform();
    model.evaluate(q.data(), m, out.data());
    before(out.data(), m);
    for (std::size_t i = 0; i < m; ++i) f(out[i], &q[i * dim], start + i);
  }
}

MonteCarloEstimate mean_estimate(double sum, double sum2, double n, double box) {
  MonteCarloEstimate e;
  const double mean = sum / n;
  const double var = n > 1 ? std::max(0.0, (sum2 - sum * mean) / (n - 1)) : 0.0;
  e.estimate = box * mean;
  e.sigma = box * std::sqrt(var / n);
  return e;
}

// The grid for the full run: the pilot's extent with a margin, cells sized for the full count.
// The measure the cells are sized for is the pilot's own occupancy estimate, refined once.
GridSpec grid_from_pilot(int dims, const std::vector<std::array<double, 3>>& pts, double expected,
                         const WorkspaceOptions& opt, double max_cells) {
  double lo[3] = {k_inf, k_inf, k_inf}, hi[3] = {-k_inf, -k_inf, -k_inf};
  for (const auto& p : pts)
    for (int a = 0; a < dims; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  double extent = 0;
  for (int a = 0; a < dims; ++a) extent = std::max(extent, hi[a] - lo[a]);
  extent = std::max(extent, 1e-9);
  for (int a = 0; a < dims; ++a) {
    lo[a] -= k_grid_margin * extent;
    hi[a] += k_grid_margin * extent;
  }
  double box = 1;
  for (int a = 0; a < dims; ++a) box *= hi[a] - lo[a];
  double measure = box;
  for (int pass = 0; pass < 2; ++pass) {
    OccupancyGrid g(fit_grid(dims, lo, hi, measure, static_cast<double>(pts.size()),
                             opt.points_per_cell, max_cells));
    for (const auto& p : pts) g.mark(p[0], p[1], p[2]);
    measure = std::max(g.estimate().estimate, box * 1e-6);
  }
  return fit_grid(dims, lo, hi, measure, expected, opt.points_per_cell, max_cells);
}

// Hit or miss in the model's bounding box, and in its section rectangle when it has a section,
// with the progress display fed from the calling thread.
void run_hit_or_miss(const WorkspaceModel& model, const WorkspaceOptions& opt, std::uint64_t points,
                     bool section, std::uint64_t work, WorkspaceResult& r) {
  const std::vector<Interval> box = model.bounding_box();
  const std::vector<Interval> rect = model.section_box();
  if (box.size() != 3) throw std::invalid_argument("the model's bounding box is not 3D");
  if (section && rect.size() != 2)
    throw std::invalid_argument("the model's section rectangle is not 2D");
  std::atomic<std::uint64_t> done{0};
  std::atomic<bool> finished{false};
  std::exception_ptr failure;
  std::thread runner([&] {
    try {
      r.volume_hit_or_miss = hit_or_miss(
          box, points, opt.seed, k_stream_volume_points, opt.threads,
          [&](const double* p) {
            return model.contains(Point{{p[0], p[1], p[2]}});
          },
          &done);
      if (section)
        r.section_hit_or_miss = hit_or_miss(
            rect, points, opt.seed, k_stream_section_points, opt.threads,
            [&](const double* p) { return model.contains(model.section_point(p[0], p[1])); },
            &done);
    } catch (...) {
      failure = std::current_exception();
    }
    finished.store(true);
  });
  while (opt.progress && !finished.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    opt.progress(opt.samples + done.load(std::memory_order_relaxed), work);
  }
  runner.join();
  if (failure) std::rethrow_exception(failure);
  r.has_membership = true;
}

}  // namespace

std::string occupancy_caveat(const OccupancyEstimate& e, double reference, double sigma) {
  const auto percent = [](double x) { return std::to_string(std::lround(100 * x)) + " %"; };
  if (sigma >= 0 && reference > 0 && std::fabs(e.estimate - reference) > e.bound + 3 * sigma)
    return (e.estimate < reference ? percent(1 - e.estimate / reference) + " low"
                                   : percent(e.estimate / reference - 1) + " high") +
           " against the estimate of stated error: the samples leave cells empty near the "
           "boundary, its bound does not hold; a check only";
  if (e.estimate > 0 && e.bound > 0.25 * e.estimate)
    return "too coarse to quote: the bound is " + percent(e.bound / e.estimate) + " of it";
  return "";
}

WorkspaceResult sample_workspace(const WorkspaceModel& model, const WorkspaceOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<Interval> box = model.sample_box();
  if (opt.samples < 1) throw std::invalid_argument("the sample count must be at least 1");
  if (box.empty()) throw std::invalid_argument("the model samples no coordinate");
  double box_measure = 1;
  for (const Interval& r : box) {
    if (!(r.max > r.min)) throw std::invalid_argument("a sampled range is empty");
    box_measure *= r.max - r.min;
  }
  const std::size_t dim = box.size();
  const bool section = model.has_section();

  // Pilot run: where the workspace lies, to fit the grids.
  std::vector<std::array<double, 3>> pilot_p, pilot_s;
  run_chunk(
      model, box, opt.seed, k_stream_pilot, 0, k_pilot, [](const WorkspaceSample*, std::size_t) {},
      [&](const WorkspaceSample& s, const double*, std::uint64_t) {
        if (!s.valid) return;
        pilot_p.push_back({s.x_m, s.y_m, s.z_m});
        pilot_s.push_back({s.section_u_m, s.section_v_m, 0.0});
      });
  if (pilot_p.empty()) throw std::runtime_error("no sample of the pilot run is valid");
  const double expected_valid = static_cast<double>(opt.samples) *
                                static_cast<double>(pilot_p.size()) / static_cast<double>(k_pilot);
  OccupancyGrid voxels(grid_from_pilot(3, pilot_p, expected_valid, opt, opt.max_voxels));
  std::unique_ptr<OccupancyGrid> pixels;
  if (section)
    pixels = std::make_unique<OccupancyGrid>(
        grid_from_pilot(2, pilot_s, expected_valid, opt, opt.max_pixels));

  // The plot subsample: every stride-th sample by index, which is a uniform random subsample.
  const std::uint64_t stride = std::max<std::uint64_t>(
      1, (opt.samples + opt.plot_points - 1) / std::max<std::size_t>(opt.plot_points, 1));
  const std::size_t slots = static_cast<std::size_t>((opt.samples + stride - 1) / stride);
  std::vector<WorkspaceSample> slot_points(slots);
  std::vector<double> slot_q(slots * dim);

  // Hit or miss afterwards: as many points as samples, within the cap, for the volume and for
  // the section. The progress display counts them with the samples.
  const bool membership = model.has_membership() && opt.max_membership_points > 0;
  const std::uint64_t hm_points = membership ? std::min(opt.samples, opt.max_membership_points) : 0;
  const std::uint64_t work = opt.samples + hm_points * (section ? 2 : 1);

  const std::uint64_t n_chunks = (opt.samples + k_chunk - 1) / k_chunk;
  std::vector<ChunkStats> stats(static_cast<std::size_t>(n_chunks));
  unsigned threads =
      opt.threads != 0 ? opt.threads : std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::uint64_t>(threads, n_chunks));

  std::atomic<std::uint64_t> next_chunk{0}, done{0};
  std::atomic<unsigned> finished{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    try {
      for (;;) {
        const std::uint64_t c = next_chunk.fetch_add(1);
        if (c >= n_chunks) break;
        const std::uint64_t first = c * k_chunk;
        const std::uint64_t n = std::min(k_chunk, opt.samples - first);
        ChunkStats& st = stats[static_cast<std::size_t>(c)];
        std::uint64_t pick = (first + stride - 1) / stride * stride;  // next kept index
        // The bitmaps are read at random: ask for a batch's words before marking them.
        auto prefetch = [&](const WorkspaceSample* b, std::size_t m) {
          for (std::size_t i = 0; i < m; ++i) {
            voxels.prefetch(b[i].x_m, b[i].y_m, b[i].z_m);
            if (pixels) pixels->prefetch(b[i].section_u_m, b[i].section_v_m);
          }
        };
        run_chunk(model, box, opt.seed, k_stream_main, c, n, prefetch,
                  [&](const WorkspaceSample& s, const double* q, std::uint64_t i) {
                    if (first + i == pick) {
                      const std::size_t slot = static_cast<std::size_t>(pick / stride);
                      slot_points[slot] = s;
                      std::copy(q, q + dim, &slot_q[slot * dim]);
                      pick += stride;
                    }
                    if (!s.valid) return;
                    st.add(s);
                    bool inside = voxels.mark(s.x_m, s.y_m, s.z_m);
                    if (pixels) inside = pixels->mark(s.section_u_m, s.section_v_m) && inside;
                    if (!inside) ++st.outside;
                  });
        done.fetch_add(n, std::memory_order_relaxed);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next_chunk.store(n_chunks);
    }
    finished.fetch_add(1);
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  if (opt.progress) {
    while (finished.load() < threads) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      opt.progress(done.load(std::memory_order_relaxed), work);
    }
  }
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);

  ChunkStats all;
  for (const ChunkStats& c : stats) all.merge(c);
  if (all.valid == 0) throw std::runtime_error("no sample is valid");

  WorkspaceResult r;
  r.samples = opt.samples;
  r.valid_samples = all.valid;
  r.seed = opt.seed;
  r.threads = threads;
  r.box_measure = box_measure;
  for (int a = 0; a < 3; ++a) r.envelope_m[a] = {all.lo[a], all.hi[a]};
  r.max_horizontal_radius_m = std::sqrt(all.r2_max);
  r.max_abs_y_m = all.y_abs_max;
  r.reach_from = model.reach_from();
  const double n = static_cast<double>(opt.samples);
  r.has_volume_density = model.has_volume_density();
  if (r.has_volume_density) r.volume_m3 = mean_estimate(all.sum_w, all.sum_w2, n, box_measure);
  r.voxels = voxels.estimate();
  r.voxels_coarse = voxels.coarsened().estimate();
  r.has_section = section;
  r.has_section_density = section && model.has_section_density();
  if (section) {
    r.section_u_m = {all.u_lo, all.u_hi};
    r.section_v_m = {all.v_lo, all.v_hi};
    if (r.has_section_density)
      r.section_area_m2 = mean_estimate(all.sum_s, all.sum_s2, n, box_measure);
    r.pixels = pixels->estimate();
    r.pixels_coarse = pixels->coarsened().estimate();
  }
  r.outside_grid = all.outside;
  for (std::size_t s = 0; s < slots; ++s) {
    if (!slot_points[s].valid) continue;
    r.plot_points.push_back(slot_points[s]);
    r.plot_coordinates.insert(r.plot_coordinates.end(), &slot_q[s * dim], &slot_q[s * dim] + dim);
  }
  if (membership) {
    run_hit_or_miss(model, opt, hm_points, section, work, r);
    // Every endpoint the forward kinematics reached must pass the test: a check of the test on
    // the kept samples.
    for (const WorkspaceSample& p : r.plot_points) {
      ++r.membership_checked;
      if (!model.contains(Point{{p.x_m, p.y_m, p.z_m}})) ++r.membership_misses;
    }
  }
  if (opt.progress) opt.progress(work, work);
  r.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace tendril::host::analysis
