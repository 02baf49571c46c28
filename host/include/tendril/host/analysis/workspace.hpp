// Monte Carlo workspace of an arm: joint coordinates drawn uniformly over their ranges (as the
// worm-drive paper does for its Fig. 10), mapped to the endpoint, and summarised on the fly.
//
// Any sample count up to 1e10 runs in bounded memory: no point is stored except a bounded,
// evenly spread subsample for the figures. Statistics are accumulated per chunk of 65 536
// samples, each chunk with its own generator seeded from (seed, chunk), and merged in chunk
// order, so the result is the same bit for bit whatever the thread count. The occupancy grids
// are fitted from a pilot run of the same model (another stream of the same seed).
//
// Measures (docs/analysis.md):
//  - the axis-aligned envelope, the largest horizontal radius about the base frame's vertical
//    axis and the largest |y| (for an arm on a rail along x, its reach from the rail's line);
//  - the volume by change of variables, |box| * mean |det dp/dq|, with its standard error
//    (exact in expectation for a one-to-one map), and by voxel occupancy with a worst-case bound;
//  - for an arm that can test membership (its inverse kinematics), the volume by hit or miss
//    in a box holding the workspace, with its standard error (hit_or_miss.hpp);
//  - the area of the arm's vertical section the same ways (pixels in the section plane, hit or
//    miss in a rectangle of it).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tendril/host/analysis/arm.hpp"
#include "tendril/host/analysis/hit_or_miss.hpp"
#include "tendril/host/analysis/occupancy.hpp"

namespace tendril::host::analysis {

struct WorkspaceOptions {
  std::uint64_t samples = 20000;
  std::uint64_t seed = 1;
  unsigned threads = 0;             // 0: one per core
  std::size_t plot_points = 20000;  // at most this many samples are kept for the figures
  // Grid resolution: cells sized for this many samples per occupied cell on average, so that
  // few cells inside the region stay empty where the sampling is sparsest (docs/analysis.md).
  double points_per_cell = 32;
  double max_voxels = 268435456;  // 2^28 bits: 32 MiB
  double max_pixels = 67108864;   // 2^26 bits: 8 MiB
  // Hit or miss (models with has_membership()): points drawn for the volume and again for the
  // section, as many as the samples but at most this many (a membership test costs micro-
  // seconds, a forward-kinematics sample nanoseconds); 0: no hit or miss.
  std::uint64_t max_membership_points = 262144;
  // Called from the calling thread about ten times a second with the samples done so far, and
  // once at the end; may be empty.
  std::function<void(std::uint64_t done, std::uint64_t total)> progress;
};

// A mean with its standard error (one sigma).
struct MonteCarloEstimate {
  double estimate = 0;
  double sigma = 0;
};

struct WorkspaceResult {
  std::uint64_t samples = 0;
  std::uint64_t valid_samples = 0;
  std::uint64_t seed = 0;
  unsigned threads = 0;
  double box_measure = 0;  // product of the sampled ranges (rad^k m^l)

  Interval envelope_m[3] = {};         // x, y, z
  double max_horizontal_radius_m = 0;  // largest sqrt(x^2 + y^2): about the base frame's z axis
  double max_abs_y_m = 0;              // largest |y|: from the vertical plane of the x axis
  ReachFrom reach_from = ReachFrom::BaseAxis;
  // The largest horizontal reach as the arm measures it (reach_from): one of the two above.
  double max_reach_m() const {
    return reach_from == ReachFrom::RailLine ? max_abs_y_m : max_horizontal_radius_m;
  }

  bool has_volume_density = false;
  MonteCarloEstimate volume_m3;     // change of variables (when has_volume_density)
  OccupancyEstimate voxels;         // voxel occupancy
  OccupancyEstimate voxels_coarse;  // the same at twice the voxel edge

  bool has_membership = false;
  HitOrMissEstimate volume_hit_or_miss;   // in the model's bounding box
  HitOrMissEstimate section_hit_or_miss;  // in the model's section rectangle
  std::uint64_t membership_checked = 0;   // plot samples whose endpoint was tested ...
  std::uint64_t membership_misses = 0;    // ... and found outside: 0 for an exact test

  bool has_section = false;
  bool has_section_density = false;
  Interval section_u_m = {}, section_v_m = {};  // extent of the section coordinates
  MonteCarloEstimate section_area_m2;
  OccupancyEstimate pixels;
  OccupancyEstimate pixels_coarse;

  // Samples that fell outside the grids fitted from the pilot run; 0 unless the pilot missed a
  // part of the workspace, which makes the occupancy figures lower bounds.
  std::uint64_t outside_grid = 0;

  // The subsample for the figures, in sample order, with its sampled coordinates (row-major,
  // sample_box().size() per sample). Only valid samples.
  std::vector<WorkspaceSample> plot_points;
  std::vector<double> plot_coordinates;

  double elapsed_s = 0;  // wall time of the sampling (the only field that varies run to run)
};

// A clause on an occupancy estimate (voxels or pixels) for the summary and the report, or ""
// when there is nothing to say: that it disagrees with the run's estimate of stated standard
// error (`reference`, `sigma`: change of variables or hit or miss; sigma < 0 for none) by more
// than its bound and three standard errors, so that its bound does not hold (the samples leave
// cells empty near the boundary); or that its bound is over a quarter of it, too coarse to quote.
std::string occupancy_caveat(const OccupancyEstimate& e, double reference, double sigma);

// Samples the workspace. Throws std::invalid_argument for a sample count below 1 or a model
// with an empty box, std::runtime_error when no sample is valid.
WorkspaceResult sample_workspace(const WorkspaceModel& model, const WorkspaceOptions& options);

}  // namespace tendril::host::analysis
