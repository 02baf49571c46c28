// Occupancy of a point cloud on a voxel (3D) or pixel (2D) grid, and the volume or area it
// gives with a bound on its error.
//
// Why a bitmap: a Monte Carlo workspace of 1e8 points cannot be kept, but which cells hold at
// least one point can, in one bit per cell, marked from every thread at once. The region's
// measure then follows from the cells:
//
//   occupied  cells holding a sample                       (every cell the region fills, once the
//                                                           sampling is dense enough, plus the
//                                                           ones its boundary crosses)
//   boundary  occupied cells with an empty cell among their 8 (2D) or 26 (3D) neighbours: for a
//             boundary that is flat at the scale of a cell, exactly the cells it crosses
//   estimate  (occupied - boundary / 2) * cell^d           a crossed cell is half full on average
//   bound     boundary / 2 * cell^d                        the truth lies within +-bound unless a
//                                                           crossed cell is fuller or emptier than
//                                                           all or nothing
//
// The bound is a worst case, not a standard deviation; it shrinks with the cell size, which the
// sampler shrinks as the sample count grows (docs/analysis.md, "Volume").
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tendril::host::analysis {

struct GridSpec {
  int dims = 3;                      // 2: pixels in (x, y); 3: voxels in (x, y, z)
  double origin_m[3] = {0, 0, 0};    // lower corner of the grid
  double cell_m = 1;                 // cell edge
  std::size_t cells[3] = {1, 1, 1};  // per axis; cells[2] = 1 for a 2D grid
};

// The grid covering [lo, hi] (per axis; dims of them) with cells sized so that a region of
// measure `measure` (m^dims) sampled by `points` points gets about `points_per_cell` points
// per occupied cell, and no more than `max_cells` cells in all (the cells grow if needed).
GridSpec fit_grid(int dims, const double* lo_m, const double* hi_m, double measure, double points,
                  double points_per_cell, double max_cells);

struct OccupancyEstimate {
  double cell_m = 0;           // cell edge
  std::uint64_t occupied = 0;  // cells holding a point
  std::uint64_t boundary = 0;  // occupied cells next to an empty one
  double estimate = 0;         // (occupied - boundary/2) cell^dims: m^3 or m^2
  double bound = 0;            // boundary/2 cell^dims
};

class OccupancyGrid {
 public:
  explicit OccupancyGrid(const GridSpec& spec);

  const GridSpec& spec() const { return spec_; }
  std::size_t cell_count() const;

  // Marks the cell holding the point (z ignored in 2D). Returns false, marking nothing, for a
  // point outside the grid. Safe to call from several threads at once. (Inline: the sampler
  // calls it twice per sample.)
  bool mark(double x_m, double y_m, double z_m = 0) {
    const double u = (x_m - spec_.origin_m[0]) * inv_cell_;
    const double v = (y_m - spec_.origin_m[1]) * inv_cell_;
    const double w = spec_.dims == 3 ? (z_m - spec_.origin_m[2]) * inv_cell_ : 0.0;
    // Written so that NaN fails every test.
    if (!(u >= 0 && u < limit_[0] && v >= 0 && v < limit_[1] && w >= 0 && w < limit_[2]))
      return false;
    set(cell(u), cell(v), cell(w));
    return true;
  }

  // Asks the processor to fetch the word of the point's cell; marks nothing.
  void prefetch(double x_m, double y_m, double z_m = 0) const {
    const double u = (x_m - spec_.origin_m[0]) * inv_cell_;
    const double v = (y_m - spec_.origin_m[1]) * inv_cell_;
    const double w = spec_.dims == 3 ? (z_m - spec_.origin_m[2]) * inv_cell_ : 0.0;
    if (!(u >= 0 && u < limit_[0] && v >= 0 && v < limit_[1] && w >= 0 && w < limit_[2])) return;
    __builtin_prefetch(&words_[word_index(cell(u), cell(v), cell(w))]);
  }

  // Whether the cell (i, j, k) is marked.
  bool marked(std::size_t i, std::size_t j, std::size_t k = 0) const;

  // Counts and estimate. Not to be called while another thread marks.
  OccupancyEstimate estimate() const;

  // The same occupancy on cells of twice the edge (a coarse cell is occupied when any of its
  // fine cells is): the estimate at two resolutions from one pass over the points.
  OccupancyGrid coarsened() const;

 private:
  // A non-negative coordinate in cells to its cell index, through a signed conversion: one
  // instruction on x86-64, where converting a double to unsigned 64 bits takes several.
  static std::size_t cell(double c) {
    return static_cast<std::size_t>(static_cast<std::int64_t>(c));
  }
  std::size_t word_index(std::size_t i, std::size_t j, std::size_t k) const {
    return (k * spec_.cells[1] + j) * words_per_row_ + (i >> 6);
  }
  void set(std::size_t i, std::size_t j, std::size_t k) {
    std::atomic<std::uint64_t>& w = words_[word_index(i, j, k)];
    const std::uint64_t bit = std::uint64_t{1} << (i & 63);
    // Most marks hit a cell already marked: a plain load then, no locked operation.
    if ((w.load(std::memory_order_relaxed) & bit) == 0) w.fetch_or(bit, std::memory_order_relaxed);
  }

  GridSpec spec_;
  std::size_t words_per_row_;
  double inv_cell_;
  double limit_[3];                                // cells per axis, as doubles for the bounds test
  std::vector<std::atomic<std::uint64_t>> words_;  // rows along x, one bit per cell
};

}  // namespace tendril::host::analysis
