// Occupancy bitmaps: marking from many threads, and counting boundary cells by a row-wise
// erosion of the bitmap (64 cells per operation).
#include "tendril/host/analysis/occupancy.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

namespace tendril::host::analysis {

GridSpec fit_grid(int dims, const double* lo_m, const double* hi_m, double measure, double points,
                  double points_per_cell, double max_cells) {
  if (dims != 2 && dims != 3) throw std::invalid_argument("fit_grid: dims must be 2 or 3");
  GridSpec g;
  g.dims = dims;
  double box = 1;
  for (int a = 0; a < dims; ++a) {
    g.origin_m[a] = lo_m[a];
    box *= std::max(hi_m[a] - lo_m[a], 1e-12);
  }
  // Cells of measure points_per_cell * measure / points, but never more than max_cells in the box.
  const double per_cell =
      std::max(points_per_cell * std::max(measure, 1e-300) / std::max(points, 1.0),
               box / std::max(max_cells, 1.0));
  g.cell_m = std::pow(per_cell, 1.0 / dims);
  for (int a = 0; a < dims; ++a)
    g.cells[a] = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::ceil((hi_m[a] - lo_m[a]) / g.cell_m)));
  // Rounding up each axis can pass max_cells slightly; grow the cells until it fits.
  while (static_cast<double>(g.cells[0]) * static_cast<double>(g.cells[1]) *
             static_cast<double>(g.cells[2]) >
         max_cells * 1.0001) {
    g.cell_m *= 1.01;
    for (int a = 0; a < dims; ++a)
      g.cells[a] = std::max<std::size_t>(
          1, static_cast<std::size_t>(std::ceil((hi_m[a] - lo_m[a]) / g.cell_m)));
  }
  return g;
}

OccupancyGrid::OccupancyGrid(const GridSpec& spec)
    : spec_(spec),
      words_per_row_((spec.cells[0] + 63) / 64),
      inv_cell_(1.0 / spec.cell_m),
      words_(words_per_row_ * spec.cells[1] * (spec.dims == 3 ? spec.cells[2] : 1)) {
  if (spec.dims != 2 && spec.dims != 3)
    throw std::invalid_argument("OccupancyGrid: dims must be 2 or 3");
  if (spec.dims == 2) spec_.cells[2] = 1;
  for (int a = 0; a < 3; ++a) limit_[a] = static_cast<double>(spec_.cells[a]);
}

std::size_t OccupancyGrid::cell_count() const {
  return spec_.cells[0] * spec_.cells[1] * spec_.cells[2];
}

bool OccupancyGrid::marked(std::size_t i, std::size_t j, std::size_t k) const {
  if (i >= spec_.cells[0] || j >= spec_.cells[1] || k >= spec_.cells[2]) return false;
  return (words_[word_index(i, j, k)].load(std::memory_order_relaxed) >> (i & 63)) & 1u;
}

OccupancyEstimate OccupancyGrid::estimate() const {
  OccupancyEstimate e;
  e.cell_m = spec_.cell_m;
  const std::size_t nj = spec_.cells[1], nk = spec_.cells[2], wpr = words_per_row_;
  const long dk_max = spec_.dims == 3 ? 1 : 0;
  auto word = [&](std::size_t row, std::size_t w) {
    return words_[row * wpr + w].load(std::memory_order_relaxed);
  };
  for (std::size_t k = 0; k < nk; ++k)
    for (std::size_t j = 0; j < nj; ++j) {
      const std::size_t row = k * nj + j;
      for (std::size_t w = 0; w < wpr; ++w) {
        const std::uint64_t self = word(row, w);
        if (self == 0) continue;
        // A cell is interior when it and all its neighbours are occupied: the AND of the
        // neighbouring rows, each with itself shifted one cell either way.
        std::uint64_t interior = ~std::uint64_t{0};
        for (long dk = -dk_max; dk <= dk_max && interior != 0; ++dk)
          for (long dj = -1; dj <= 1 && interior != 0; ++dj) {
            const long kk = static_cast<long>(k) + dk, jj = static_cast<long>(j) + dj;
            if (kk < 0 || jj < 0 || kk >= static_cast<long>(nk) || jj >= static_cast<long>(nj)) {
              interior = 0;  // outside the grid counts as empty
              break;
            }
            const std::size_t r = static_cast<std::size_t>(kk) * nj + static_cast<std::size_t>(jj);
            const std::uint64_t c = word(r, w);
            const std::uint64_t lower = (c << 1) | (w > 0 ? word(r, w - 1) >> 63 : 0);
            const std::uint64_t upper = (c >> 1) | (w + 1 < wpr ? word(r, w + 1) << 63 : 0);
            interior &= c & lower & upper;
          }
        e.occupied += static_cast<std::uint64_t>(std::popcount(self));
        e.boundary += static_cast<std::uint64_t>(std::popcount(self & ~interior));
      }
    }
  const double cell_measure = std::pow(spec_.cell_m, spec_.dims);
  e.estimate =
      (static_cast<double>(e.occupied) - 0.5 * static_cast<double>(e.boundary)) * cell_measure;
  e.bound = 0.5 * static_cast<double>(e.boundary) * cell_measure;
  return e;
}

OccupancyGrid OccupancyGrid::coarsened() const {
  GridSpec c = spec_;
  c.cell_m = 2 * spec_.cell_m;
  for (int a = 0; a < spec_.dims; ++a) c.cells[a] = (spec_.cells[a] + 1) / 2;
  OccupancyGrid g(c);
  const std::size_t nj = spec_.cells[1], nk = spec_.cells[2];
  for (std::size_t k = 0; k < nk; ++k)
    for (std::size_t j = 0; j < nj; ++j)
      for (std::size_t w = 0; w < words_per_row_; ++w) {
        std::uint64_t bits =
            words_[(k * nj + j) * words_per_row_ + w].load(std::memory_order_relaxed);
        while (bits != 0) {
          const std::size_t i = w * 64 + static_cast<std::size_t>(std::countr_zero(bits));
          bits &= bits - 1;
          g.set(i / 2, j / 2, k / 2);
        }
      }
  return g;
}

}  // namespace tendril::host::analysis
