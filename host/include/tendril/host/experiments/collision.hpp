// Experiment 3: the endpoint meets an obstacle in the middle of a motion, and the controller's
// collision monitor (the paper's section 9.5: compare the drive effort with what the task
// predicts) has to stop the motors.
//
// Two scenarios, each on Tendril's PID at 1 kHz and at 100 Hz and on the paper's PD at 100 Hz:
//   table   a move straight down at 200 mm/s onto a half-space 50 mm below the start
//   branch  the XY circle at tracking speed into a sphere of 25 mm radius centred on its path
// Contact is the instant the endpoint enters the obstacle (the first non-zero contact force),
// interpolated between control cycles from the penetration depth; stopped is the first cycle
// that ends with every bridge output off (the controller latched an alarm, which disables the
// bridges in that cycle). Also reported: when every armature current has decayed (|i| < 10 mA)
// and when every motor shaft stands still, the peak contact force and the deepest penetration
// (the motors coast into the obstacle after the stop).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tendril/host/experiments/bench.hpp"
#include "tendril/host/experiments/setup.hpp"
#include "tendril/sim/obstacle.hpp"

namespace tendril::host::experiments {

struct CollisionScenario {
  std::string id;  // "table", "branch"
  std::string title;
  sim::Obstacle obstacle;
  std::string line;  // the motion that runs into it
};

std::vector<CollisionScenario> collision_scenarios();

// The obstacle's signed penetration depth at p (m): > 0 inside, < 0 outside.
double penetration_m(const sim::Obstacle& o, const Vec3d& p);

struct CollisionRun {
  CollisionScenario scenario;
  LoopConfig config;
  double threshold_v = 0;  // the collision monitor's threshold in force (collision_v)
  std::vector<CycleRecord> records;
  std::vector<double> penetration;  // per record (m)
  bool contact = false;
  double contact_s = 0;      // interpolated entry into the obstacle
  double first_force_s = 0;  // the first cycle that saw a non-zero contact force
  bool stopped = false;
  bool detected = false;      // stopped by an alarm (not by the motion ending)
  double outputs_off_s = 0;   // the first cycle after contact with every bridge off
  double currents_off_s = 0;  // every |current| < 10 mA
  double motors_still_s = 0;  // every motor shaft at rest
  double peak_force_n = 0;
  double force_at_stop_n = 0;
  double max_penetration_m = 0;
  std::string alarm;  // the alarm that stopped it
  int alarm_code = 0;

  double detection_s() const { return outputs_off_s - contact_s; }
};

struct CollisionOptions {
  bool quick = false;  // the table scenario only
  std::function<void(std::size_t done, std::size_t total)> progress;
};

struct CollisionResult {
  std::vector<CollisionScenario> scenarios;
  std::vector<LoopConfig> configs;
  std::vector<CollisionRun> runs;  // scenario-major
  std::vector<SetupLine> setup_extra;
};

// Fills in the contact, stop, force and penetration fields from r.records and the scenario's
// obstacle (the records and the scenario must be set).
void analyse_collision(CollisionRun& r);

CollisionRun run_collision(const CollisionScenario& s, const LoopConfig& c,
                           const std::vector<SetupLine>& extra);

CollisionResult run_collision_experiment(const CollisionOptions& options);

}  // namespace tendril::host::experiments
