// Experiment 4: position repeatability, as the LingXtend paper tests it (section IV.B: 20
// returns to one point, the spread of the reached positions) and as ISO 9283 defines it
// (RP = mean distance from the barycentre + 3 sample standard deviations).
//
// From a set start the arm moves to the point and back, 20 times, at 150 mm/s (the LingXtend
// test's speed). Where it comes to rest each time is read from the plant's true state (the
// dial indicator of the LingXtend test) and, for comparison, from the controller's encoders.
//
// The simulated plant is deterministic and has no sensor noise, so the spread has to come
// from stated causes:
//   - backlash: a dead band of `backlash_deg` at each joint, between the gearbox and the
//     joint pulley, which the encoders on the motor shafts cannot see (paper 9.6);
//   - disturbances: each trial a seeded random force of at most `disturbance_n`, uniform in a
//     ball, acts on the endpoint during the move out and the first `release_s` of the return
//     (the varying friction and contact loads of a real arm), so the joints take up their
//     backlash differently each time; it is gone well before the arm arrives;
//   - the controller's in-position band (`in_position_deg`, 0.05 deg at the axes): a motion
//     ends, and the motors go off, anywhere within it.
// Encoder quantisation (0.0175 deg at the joint) is in the plant; nothing else is random.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tendril/host/experiments/bench.hpp"
#include "tendril/host/experiments/metrics.hpp"
#include "tendril/host/experiments/setup.hpp"

namespace tendril::host::experiments {

struct RepeatabilityOptions {
  bool quick = false;  // 5 trials
  std::size_t trials = 20;
  double backlash_deg = 0.1;
  double disturbance_n = 2.0;
  double release_s = 0.3;
  std::uint64_t seed = 1;
  bool reference_without_backlash = true;  // also run with no backlash (not with quick)
  std::function<void(std::size_t done, std::size_t total)> progress;
};

struct RepeatabilityTrial {
  Vec3d force_n{};
  Vec3d true_m{};
  Vec3d encoder_m{};
  bool completed = false;  // both moves ended with motion_complete
};

struct RepeatabilitySeries {
  double backlash_deg = 0;
  std::vector<RepeatabilityTrial> trials;
  std::size_t completed = 0;  // trials whose moves both completed: the statistics use these
  Repeatability true_rp, encoder_rp;
  double accuracy_m = 0;  // ISO 9283 AP: |barycentre - commanded point|, true endpoint
  std::string alarm;      // "" unless a trial ended in an alarm
};

struct RepeatabilityResult {
  LoopConfig config;
  Vec3d start_m{}, point_m{};
  double speed_mm_s = 150;
  RepeatabilityOptions options;
  RepeatabilitySeries main;                    // with the backlash
  std::vector<RepeatabilitySeries> reference;  // without it (empty with quick)
  std::vector<SetupLine> setup_extra;
};

RepeatabilitySeries run_repeatability_series(const RepeatabilityResult& setup, double backlash_deg,
                                             const std::function<void()>& trial_done);

RepeatabilityResult run_repeatability_experiment(const RepeatabilityOptions& options);

}  // namespace tendril::host::experiments
