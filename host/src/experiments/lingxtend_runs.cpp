// The LingXtend paper's experiments on the virtual arm (lingxtend.hpp): the motions, what is
// measured and how.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "lingxtend_bench.hpp"
#include "tendril/host/experiments/lingxtend.hpp"

namespace tendril::host::experiments::lx {

namespace {

std::string fmt(const char* f, double a, double b, double c) {
  char buf[128];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

double sd_of(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  double m = 0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

void finish_series(RepeatSeries& s, bool one_d) {
  s.iso = repeatability(s.positions);
  if (one_d) {
    std::vector<double> x;
    for (const Vec3d& p : s.positions) x.push_back(p[0]);
    s.sd_m = sd_of(x);
    s.range_m = x.empty()
                    ? 0
                    : *std::max_element(x.begin(), x.end()) - *std::min_element(x.begin(), x.end());
  } else {
    s.sd_m = s.iso.sd_distance;
    s.range_m = s.iso.distances.empty()
                    ? 0
                    : 2 * *std::max_element(s.iso.distances.begin(), s.iso.distances.end());
  }
}

// The reference pose's joints line with slider 1 and slider 2 at s1, s2 (mm).
std::string sliders_at(double s1_mm, double s2_mm) {
  return fmt("joints %.3f %.3f 0 90 0 0", s1_mm, s2_mm, 0);
}

}  // namespace

const char* kind_name(Kind k) {
  switch (k) {
    case Kind::Repeatability:
      return "repeatability";
    case Kind::Tracking:
      return "tracking";
    case Kind::Slider:
      return "slider";
    case Kind::JointSpeed:
      return "joint-speed";
  }
  return "?";
}

std::optional<std::vector<Kind>> parse_kinds(std::string_view name) {
  if (name == "all")
    return std::vector<Kind>{Kind::Repeatability, Kind::Tracking, Kind::Slider, Kind::JointSpeed};
  for (Kind k : {Kind::Repeatability, Kind::Tracking, Kind::Slider, Kind::JointSpeed}) {
    if (name == kind_name(k)) return std::vector<Kind>{k};
  }
  return std::nullopt;
}

double distance_to_segment(const Vec3d& p, const Vec3d& a, const Vec3d& b) {
  const Vec3d ab{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const Vec3d ap{p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  const double l2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
  double u = l2 > 0 ? (ap[0] * ab[0] + ap[1] * ab[1] + ap[2] * ab[2]) / l2 : 0;
  u = std::clamp(u, 0.0, 1.0);
  const Vec3d c{a[0] + u * ab[0], a[1] + u * ab[1], a[2] + u * ab[2]};
  return distance(p, c);
}

// 150 mm/s: the sliders' speed limit (1.5 m/s) at speed_pct 10, and `move`'s path speed. Each
// trial leaves the measuring point and comes back to it from the same side, as a shaft comes
// back onto the dial indicator; the position is the true one, averaged over 50 ms once the
// loop has settled (1.5 s after the motion's end).
RepeatabilityResult run_repeatability(int trials, bool quick) {
  RepeatabilityResult r;
  r.trials = trials;
  const double settle_s = quick ? 1.0 : 1.5;
  LxBench b;
  b.must("set speed_pct 10");
  b.must("set move_speed_mm_s 150");
  auto series = [&](RepeatSeries& s, const std::string& away, const std::string& to, int axis) {
    for (int k = 0; k < trials && s.alarm.empty(); ++k) {
      b.must(away);
      s.alarm = b.run_until_done(30);
      if (!s.alarm.empty()) break;
      b.run_for(0.3);
      b.must(to);
      s.alarm = b.run_until_done(30);
      if (!s.alarm.empty()) break;
      b.run_for(settle_s);
      if (axis >= 0) {
        s.positions.push_back(Vec3d{b.mean_inputs(0.05)[static_cast<std::size_t>(axis)], 0, 0});
      } else {
        s.positions.push_back(b.mean_tip(0.05));
      }
    }
    finish_series(s, axis >= 0);
  };
  r.slider1.name = "slider 1";
  series(r.slider1, sliders_at(200, 700), sliders_at(260, 700), 0);
  b.must(sliders_at(200, 700));
  b.run_until_done(30);
  r.slider2.name = "slider 2";
  series(r.slider2, sliders_at(200, 700), sliders_at(200, 760), 1);
  b.must(sliders_at(200, 700));
  b.run_until_done(30);
  r.end.name = "end";
  series(r.end, "move 678 414 415.65", "move 600 350 380", -1);
  return r;
}

namespace {

TrackingRun track(LxBench& b, const TrackingResult& r, const std::string& mode,
                  const std::string& name, double loop_hz) {
  TrackingRun run;
  run.mode = mode;
  run.name = name;
  run.loop_hz = loop_hz;
  const std::string to_a = fmt("move %.1f %.1f %.1f", r.a[0] * 1e3, r.a[1] * 1e3, r.a[2] * 1e3);
  b.must(to_a);
  run.alarm = b.run_until_done(30);
  if (!run.alarm.empty()) return run;
  b.run_for(1.5);
  b.record(&run.records);
  const double t0 = b.now_s();
  b.must(fmt("move %.1f %.1f %.1f ", r.b[0] * 1e3, r.b[1] * 1e3, r.b[2] * 1e3) + mode);
  run.alarm = b.run_until_done(30);
  run.duration_s = b.now_s() - t0;
  b.run_for(0.5);  // the arrival
  b.record(nullptr);
  // The path: the samples while the motion runs; the arrival: the 0.5 s after its end.
  // Lateral: the distance to the line through A and B, blind to running past B along it.
  std::vector<double> t, dm, ta, da, lat;
  const Vec3d far_b{2 * r.b[0] - r.a[0], 2 * r.b[1] - r.a[1], 2 * r.b[2] - r.a[2]};
  const Vec3d far_a{2 * r.a[0] - r.b[0], 2 * r.a[1] - r.b[1], 2 * r.a[2] - r.b[2]};
  for (const Sample& s : run.records) {
    const double d = distance_to_segment(s.tip_true, r.a, r.b);
    run.deviation_m.push_back(d);
    const bool moving = s.state == static_cast<int>(protocol::State::Moving);
    (moving ? t : ta).push_back(s.t_s - t0);
    (moving ? dm : da).push_back(d);
    if (moving) lat.push_back(distance_to_segment(s.tip_true, far_a, far_b));
  }
  run.path = error_stats(dm, t);
  run.lateral = error_stats(lat, t);
  run.arrival = error_stats(da, ta);
  return run;
}

}  // namespace

TrackingResult run_tracking() {
  TrackingResult r;
  LxBench b;
  r.linear10 = track(b, r, "linear10", "linear10", 1000);
  r.scurve = track(b, r, "scurve", "scurve", 1000);
  LxBench paper(60, 16667);
  r.paper60 = track(paper, r, "linear10", "linear10_60hz", 60);
  return r;
}

// Both sliders 300 mm along the rail at the default speed (speed_pct 50: 750 mm/s), the
// paper's Fig. 18(a). At full speed the sliders lag their S-curves by more than the 10 mm
// following-error limit.
SliderResult run_slider() {
  SliderResult r;
  LxBench b;
  r.s1 = SliderStep{0.200, 0.500};
  r.s2 = SliderStep{0.700, 1.000};
  b.record(&r.records);
  const double t0 = b.now_s();
  b.must(sliders_at(500, 1000));
  r.alarm = b.run_until_done(30);
  b.run_for(2.5);
  b.record(nullptr);
  auto step = [&](SliderStep& s, std::size_t i) {
    bool reached = false;
    double last_out = 0;
    for (const Sample& x : r.records) {
      const double e = x.q_true[i] - s.target_m;
      s.peak_speed_m_s = std::fmax(s.peak_speed_m_s, std::fabs(x.qd_true[i]));
      if (!reached && std::fabs(e) <= 0.001) {
        reached = true;
        s.reach_s = x.t_s - t0;
      }
      if (reached) s.overshoot_m = std::fmax(s.overshoot_m, e * (s.target_m > s.start_m ? 1 : -1));
      if (std::fabs(e) > 0.0001) last_out = x.t_s - t0;
    }
    s.settle_s = last_out;
    s.final_error_m = r.records.empty() ? 0 : r.records.back().q_true[i] - s.target_m;
  };
  step(r.s1, 0);
  step(r.s2, 1);
  return r;
}

// theta1 through 90 deg on its S-curve at half speed, the paper's Fig. 18(b).
JointSpeedResult run_joint_speed() {
  JointSpeedResult r;
  LxBench b;
  r.start_rad = 0;
  r.target_rad = M_PI / 2;
  b.record(&r.records);
  b.must("joints 200 700 90 90 0 0");
  r.alarm = b.run_until_done(30);
  b.run_for(0.5);
  b.record(nullptr);
  double se = 0;
  int n = 0;
  for (const Sample& s : r.records) {
    r.peak_speed_rad_s = std::fmax(r.peak_speed_rad_s, std::fabs(s.qd_true[2]));
    r.peak_set_rad_s = std::fmax(r.peak_set_rad_s, std::fabs(s.qd_set[2]));
    if (s.state == 2) {  // Moving
      se += (s.qd_true[2] - s.qd_set[2]) * (s.qd_true[2] - s.qd_set[2]);
      ++n;
    }
  }
  r.rms_speed_error_rad_s = n > 0 ? std::sqrt(se / n) : 0;
  r.final_error_rad = r.records.empty() ? 0 : r.records.back().q_true[2] - r.target_rad;
  return r;
}

}  // namespace tendril::host::experiments::lx
