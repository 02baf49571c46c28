// Experiment 2, holding with the power off (hold.hpp).
#include "tendril/host/experiments/hold.hpp"

#include <algorithm>
#include <cmath>

namespace tendril::host::experiments {

namespace {

// A motor shaft slower than this counts as at rest (the worm's stick-slip stops it exactly).
constexpr double k_rest_rad_s = 1e-6;

}  // namespace

HoldResult run_hold_experiment(const HoldOptions& options) {
  HoldResult h;
  h.config = tendril_pid_1khz();
  h.window_s = options.quick ? 1.0 : 10.0;
  h.move_line = "move 475 100 520 100";
  Bench b;
  apply_setup(b, h.config);
  b.plant().set_payload_kg(h.payload_kg);
  b.run_for(0.3);  // the belts take up the payload
  b.clear_records();
  b.send_ok(h.move_line);
  b.run_for(0.6);  // half-way along the 128 mm line
  h.cut_s = b.now_s();
  b.plant().set_supply_on(false);
  if (options.progress) options.progress(1, 3);
  // Coast to rest (at most 3 s), then the hold window.
  double rest = -1;
  for (int k = 0; k < 300 && rest < 0; ++k) {
    b.run_for(0.01);
    const sim::PlantState& s = b.plant().state();
    bool still = true;
    for (const sim::AxisState& a : s.axis) still = still && std::fabs(a.motor_rad_s) < k_rest_rad_s;
    if (still) rest = b.now_s();
  }
  h.came_to_rest = rest >= 0;
  h.rest_s = h.came_to_rest ? rest : b.now_s();
  if (options.progress) options.progress(2, 3);
  b.run_for(h.settle_s + h.window_s);
  b.send("status");
  h.status_line = b.last_status();
  h.alarm = b.last_alarm();
  h.records = b.records();

  const CycleRecord* at_cut = nullptr;
  const CycleRecord* at_rest = nullptr;
  const CycleRecord* at_window = nullptr;
  for (const CycleRecord& r : h.records) {
    if (!at_cut && r.t_s >= h.cut_s) at_cut = &r;
    if (!at_rest && r.t_s >= h.rest_s) at_rest = &r;
    if (!at_window && r.t_s >= h.window_start_s()) at_window = &r;
    if (!h.alarmed && r.state == protocol::State::Alarm && r.t_s >= h.cut_s) {
      h.alarmed = true;
      h.alarm_after_cut_s = r.t_s - h.cut_s;
    }
  }
  if (at_cut && at_rest && at_window) {
    h.coast_m = distance(at_rest->true_m, at_cut->true_m);
    for (const CycleRecord& r : h.records) {
      if (r.t_s < h.rest_s) continue;
      if (r.t_s < h.window_start_s()) {
        h.ring_m = std::max(h.ring_m, distance(r.true_m, at_rest->true_m));
        continue;
      }
      h.drift_m = std::max(h.drift_m, distance(r.true_m, at_window->true_m));
      h.encoder_drift_m = std::max(h.encoder_drift_m, distance(r.encoder_m, at_window->encoder_m));
    }
  }
  if (!h.records.empty())
    h.encoder_gap_m = distance(h.records.back().encoder_m, h.records.back().true_m);
  if (options.progress) options.progress(3, 3);
  return h;
}

}  // namespace tendril::host::experiments
