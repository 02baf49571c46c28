// Hit-or-miss Monte Carlo over a box: chunks, threads and the binomial standard error.
#include "tendril/host/analysis/hit_or_miss.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "tendril/host/analysis/random.hpp"

namespace tendril::host::analysis {

namespace {

// Points per chunk: the unit of seeding and counting. A test of membership costs micro-
// seconds, so a chunk is a few milliseconds of work.
constexpr std::uint64_t k_chunk = 4096;

}  // namespace

HitOrMissEstimate hit_or_miss_estimate(std::uint64_t hits, std::uint64_t points,
                                       double box_measure) {
  HitOrMissEstimate e;
  e.points = points;
  e.hits = hits;
  e.box_measure = box_measure;
  if (points == 0) return e;
  const double n = static_cast<double>(points);
  e.estimate = box_measure * static_cast<double>(hits) / n;
  const double p = (static_cast<double>(hits) + 0.5) / (n + 1);
  e.sigma = box_measure * std::sqrt(p * (1 - p) / n);
  return e;
}

HitOrMissEstimate hit_or_miss(const std::vector<Interval>& box, std::uint64_t points,
                              std::uint64_t seed, std::uint64_t stream, unsigned threads,
                              const std::function<bool(const double*)>& inside,
                              std::atomic<std::uint64_t>* done) {
  if (box.empty()) throw std::invalid_argument("hit or miss: the box has no coordinate");
  double measure = 1;
  for (const Interval& r : box) {
    if (!(r.max > r.min)) throw std::invalid_argument("hit or miss: a range of the box is empty");
    measure *= r.max - r.min;
  }
  const std::uint64_t n_chunks = (points + k_chunk - 1) / k_chunk;
  std::vector<std::uint64_t> hits(static_cast<std::size_t>(n_chunks), 0);
  unsigned t = threads != 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
  t = static_cast<unsigned>(std::max<std::uint64_t>(1, std::min<std::uint64_t>(t, n_chunks)));

  std::atomic<std::uint64_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    try {
      std::vector<double> p(box.size());
      for (;;) {
        const std::uint64_t c = next.fetch_add(1);
        if (c >= n_chunks) break;
        const std::uint64_t n = std::min(k_chunk, points - c * k_chunk);
        Xoshiro256Plus rng(seed, stream, c);
        std::uint64_t h = 0;
        for (std::uint64_t i = 0; i < n; ++i) {
          for (std::size_t a = 0; a < box.size(); ++a)
            p[a] = box[a].min + (box[a].max - box[a].min) * rng.uniform();
          if (inside(p.data())) ++h;
        }
        hits[static_cast<std::size_t>(c)] = h;
        if (done != nullptr) done->fetch_add(n, std::memory_order_relaxed);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next.store(n_chunks);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < t; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
  std::uint64_t total = 0;
  for (std::uint64_t h : hits) total += h;
  return hit_or_miss_estimate(total, points, measure);
}

}  // namespace tendril::host::analysis
