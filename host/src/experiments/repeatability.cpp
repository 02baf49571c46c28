// Experiment 4, repeatability (repeatability.hpp).
#include "tendril/host/experiments/repeatability.hpp"

#include <cmath>
#include <cstdio>
#include <random>

namespace tendril::host::experiments {

namespace {

std::string move_line(const Vec3d& p_m, double speed_mm_s) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "move %.3f %.3f %.3f %.1f", p_m[0] * 1e3, p_m[1] * 1e3,
                p_m[2] * 1e3, speed_mm_s);
  return buf;
}

// A force uniform in the ball of radius r (N), drawn by rejection from the cube.
Vec3d random_force(std::mt19937_64& rng, double r) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (;;) {
    const Vec3d f{u(rng), u(rng), u(rng)};
    if (f[0] * f[0] + f[1] * f[1] + f[2] * f[2] <= 1) return {r * f[0], r * f[1], r * f[2]};
  }
}

// The mean of the last `window_s` of records (the arm at rest).
void rest_position(const std::vector<CycleRecord>& rec, double window_s, Vec3d& true_m,
                   Vec3d& encoder_m) {
  true_m = {0, 0, 0};
  encoder_m = {0, 0, 0};
  if (rec.empty()) return;
  const double from = rec.back().t_s - window_s;
  std::size_t n = 0;
  for (const CycleRecord& r : rec) {
    if (r.t_s < from) continue;
    for (int a = 0; a < 3; ++a) {
      true_m[a] += r.true_m[a];
      encoder_m[a] += r.encoder_m[a];
    }
    ++n;
  }
  for (int a = 0; a < 3; ++a) {
    true_m[a] /= static_cast<double>(n);
    encoder_m[a] /= static_cast<double>(n);
  }
}

}  // namespace

RepeatabilitySeries run_repeatability_series(const RepeatabilityResult& setup, double backlash_deg,
                                             const std::function<void()>& trial_done) {
  RepeatabilitySeries s;
  s.backlash_deg = backlash_deg;
  const RepeatabilityOptions& o = setup.options;
  Bench b;
  apply_setup(b, setup.config, setup.setup_extra);
  for (std::size_t a = 0; a < 3; ++a) b.plant().set_backlash_deg(a, backlash_deg);
  b.set_recording(false);
  b.send_ok(move_line(setup.start_m, setup.speed_mm_s));
  if (b.run_until_done(10) != RunEnd::Complete) s.alarm = b.last_alarm();
  std::mt19937_64 rng(o.seed);
  for (std::size_t j = 0; j < o.trials && s.alarm.empty(); ++j) {
    RepeatabilityTrial t;
    t.force_n = random_force(rng, o.disturbance_n);
    b.plant().set_external_force_n(Vec3<double>{{t.force_n[0], t.force_n[1], t.force_n[2]}});
    // Out to the start (the first trial starts there already) and back to the point.
    bool ok = true;
    if (j > 0) {
      b.send_ok(move_line(setup.start_m, setup.speed_mm_s));
      ok = b.run_until_done(10) == RunEnd::Complete;
    }
    if (ok) {
      b.send_ok(move_line(setup.point_m, setup.speed_mm_s));
      b.run_for(o.release_s);
      b.plant().set_external_force_n(Vec3<double>{{0, 0, 0}});
      ok = b.run_until_done(10) == RunEnd::Complete;
    }
    b.plant().set_external_force_n(Vec3<double>{{0, 0, 0}});
    // At rest with the motors off: read it as a dial indicator would, averaged over 50 ms.
    b.run_for(0.2);
    b.clear_records();
    b.set_recording(true);
    b.run_for(0.05);
    b.set_recording(false);
    rest_position(b.records(), 0.05, t.true_m, t.encoder_m);
    b.clear_records();
    t.completed = ok;
    if (!ok) s.alarm = b.last_alarm().empty() ? "a move did not complete" : b.last_alarm();
    s.trials.push_back(t);
    if (trial_done) trial_done();
  }
  std::vector<Vec3d> tp, ep;
  for (const RepeatabilityTrial& t : s.trials) {
    if (!t.completed) continue;
    ++s.completed;
    tp.push_back(t.true_m);
    ep.push_back(t.encoder_m);
  }
  if (tp.size() >= 2) {
    s.true_rp = repeatability(tp);
    s.encoder_rp = repeatability(ep);
    s.accuracy_m = distance(s.true_rp.mean, setup.point_m);
  }
  return s;
}

RepeatabilityResult run_repeatability_experiment(const RepeatabilityOptions& options) {
  RepeatabilityResult r;
  r.options = options;
  if (options.quick) {
    r.options.trials = 5;
    r.options.reference_without_backlash = false;
  }
  r.config = tendril_pid_1khz();
  r.start_m = {0.420, -0.080, 0.520};
  r.point_m = {0.500, 0.050, 0.580};
  const std::size_t series = r.options.reference_without_backlash ? 2 : 1;
  const std::size_t total = series * r.options.trials;
  std::size_t done = 0;
  auto tick = [&] {
    if (options.progress) options.progress(++done, total);
  };
  r.main = run_repeatability_series(r, r.options.backlash_deg, tick);
  if (r.options.reference_without_backlash)
    r.reference.push_back(run_repeatability_series(r, 0.0, tick));
  return r;
}

}  // namespace tendril::host::experiments
