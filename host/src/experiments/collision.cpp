// Experiment 3, collisions (collision.hpp): the scenarios, one run, its times and forces.
#include "tendril/host/experiments/collision.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace tendril::host::experiments {

namespace {

constexpr double k_current_off_a = 0.01;  // "decayed": below the ADC's 10 mA a count
constexpr double k_still_rad_s = 1e-6;

double norm3(const Vec3d& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

bool outputs_off(const CycleRecord& r) {
  return r.state == protocol::State::Alarm || r.state == protocol::State::Idle ||
         r.state == protocol::State::Uncalibrated;
}

}  // namespace

void analyse_collision(CollisionRun& r) {
  {
    CollisionRun fresh;
    fresh.scenario = std::move(r.scenario);
    fresh.config = std::move(r.config);
    fresh.threshold_v = r.threshold_v;
    fresh.records = std::move(r.records);
    fresh.alarm = std::move(r.alarm);
    fresh.alarm_code = r.alarm_code;
    r = std::move(fresh);
  }
  std::vector<double> t;
  r.penetration.clear();
  for (const CycleRecord& c : r.records) {
    t.push_back(c.t_s);
    r.penetration.push_back(penetration_m(r.scenario.obstacle, c.true_m));
  }
  const std::optional<double> entry = first_crossing_s(r.penetration, t);
  if (!entry) return;
  r.contact = true;
  r.contact_s = *entry;
  std::size_t k0 = 0;
  while (k0 < r.records.size() && r.records[k0].t_s < r.contact_s) ++k0;
  bool force_seen = false, still_seen = false, currents_seen = false;
  for (std::size_t k = k0; k < r.records.size(); ++k) {
    const CycleRecord& c = r.records[k];
    const double f = norm3(c.contact_n);
    r.peak_force_n = std::max(r.peak_force_n, f);
    r.max_penetration_m = std::max(r.max_penetration_m, r.penetration[k]);
    if (!force_seen && f > 0) {
      force_seen = true;
      r.first_force_s = c.t_s;
    }
    if (!r.stopped && outputs_off(c)) {
      r.stopped = true;
      r.detected = c.state == protocol::State::Alarm;
      r.outputs_off_s = c.t_s;
      r.force_at_stop_n = f;
    }
    if (r.stopped && !currents_seen) {
      bool off = true;
      for (double i : c.current_a) off = off && std::fabs(i) < k_current_off_a;
      if (off) {
        currents_seen = true;
        r.currents_off_s = c.t_s;
      }
    }
    if (r.stopped && !still_seen) {
      bool still = true;
      for (double w : c.motor_rad_s) still = still && std::fabs(w) < k_still_rad_s;
      if (still) {
        still_seen = true;
        r.motors_still_s = c.t_s;
      }
    }
  }
}

double penetration_m(const sim::Obstacle& o, const Vec3d& p) {
  const Vec3d d{p[0] - o.point_m[0], p[1] - o.point_m[1], p[2] - o.point_m[2]};
  if (o.shape == sim::Obstacle::Shape::Sphere) return o.radius_m - norm3(d);
  return -(d[0] * o.normal[0] + d[1] * o.normal[1] + d[2] * o.normal[2]);
}

std::vector<CollisionScenario> collision_scenarios() {
  std::vector<CollisionScenario> s;
  s.push_back({"table",
               "a move down at 200 mm/s onto a table 50 mm below the start (half-space z < 550 mm)",
               sim::half_space(Vec3<double>{{0, 0, 0.550}}, Vec3<double>{{0, 0, 1}}),
               "move 475 0 450 200"});
  // 60 degrees round the XY circle, where it runs at its full 471 mm/s.
  const double a = 3.14159265358979323846 / 3;
  s.push_back(
      {"branch", "the XY circle into a branch (sphere of 25 mm radius on its path, 60 deg round)",
       sim::sphere(Vec3<double>{{0.475 + 0.150 * std::cos(a), 0.150 * std::sin(a), 0.600}}, 0.025),
       "run circle xy"});
  return s;
}

CollisionRun run_collision(const CollisionScenario& s, const LoopConfig& c,
                           const std::vector<SetupLine>& extra) {
  CollisionRun r;
  r.scenario = s;
  r.config = c;
  Bench b;
  apply_setup(b, c, extra);
  r.threshold_v = b.param("collision_v");
  b.plant().add_obstacle(s.obstacle);
  b.clear_records();
  b.send_ok(s.line);
  const RunEnd end = b.run_until_done(10);
  b.run_for(end == RunEnd::Timeout ? 0 : 0.3);  // the coast after the stop
  r.alarm = b.last_alarm();
  r.alarm_code = line_code(r.alarm);
  r.records = b.records();
  analyse_collision(r);
  return r;
}

CollisionResult run_collision_experiment(const CollisionOptions& options) {
  CollisionResult res;
  res.scenarios = collision_scenarios();
  if (options.quick) res.scenarios.resize(1);
  res.configs = {tendril_pid_1khz(), tendril_pid_100hz(), paper_pd_100hz()};
  const std::size_t total = res.scenarios.size() * res.configs.size();
  std::size_t done = 0;
  for (const CollisionScenario& s : res.scenarios) {
    for (const LoopConfig& c : res.configs) {
      res.runs.push_back(run_collision(s, c, res.setup_extra));
      if (options.progress) options.progress(++done, total);
    }
  }
  return res;
}

}  // namespace tendril::host::experiments
