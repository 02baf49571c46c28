// Experiment 1, tracking (circle.hpp): the shapes, the choice of the XZ circle, one run per
// shape and configuration, and the statistics of the shape phase.
#include "tendril/host/experiments/circle.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tendril/arms/worm3dof_trajectory.hpp"
#include "tendril/controller/stored_paths.hpp"
#include "tendril/motion/cartesian_trajectory.hpp"
#include "tendril/motion/path.hpp"

namespace tendril::host::experiments {

namespace {

using Path = controller::StoredPath<double>;
using Trajectory = motion::CartesianTrajectory<double, controller::k_path_capacity>;

Vec3d v3(const Vec3<double>& v) {
  return {v[0], v[1], v[2]};
}

Vec3d cross(const Vec3<double>& a, const Vec3<double>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

ShapeGeometry geometry_of(const Path& p) {
  ShapeGeometry g;
  if (p.kind == motion::PathKind::Circle) {
    g.circle = true;
    g.centre_m = v3(p.a);
    g.normal = cross(p.u, p.v);
    g.radius_m = p.radius_m;
  } else {
    g.circle = false;
    for (usize i = 0; i < p.count; ++i) g.vertices_m.push_back(v3(p.vertex[i]));
  }
  return g;
}

// The controller's own check of a trajectory (the soft model is the model by default; its
// check step: the duration / 500, at least 2 ms in double).
worm3dof::TrajectoryCheck<double> controller_check(const Trajectory& tr) {
  const worm3dof::Model<double> m = worm3dof::default_model<double>();
  const double step = std::max(tr.duration() / 500, 0.002);
  return worm3dof::check(m, tr, worm3dof::axis_motion_limits(m), step);
}

motion::PathLimits<double> path_limits(double speed_m_s) {
  const worm3dof::Model<double> m = worm3dof::default_model<double>();
  return {speed_m_s, m.motion.path_accel_m_s2, m.motion.path_jerk_m_s3};
}

// The XZ circle of radius r about the stored centre, as the stored one: +x towards +z.
Path xz_circle(double r) {
  Path p{};
  motion::circle(controller::stored_centre_m<double>(), Vec3<double>{{0, -1, 0}},
                 Vec3<double>{{1, 0, 0}}, r, 1.0, p);
  return p;
}

Trajectory plan(const Path& p, double period_s) {
  Trajectory tr;
  const double speed = p.kind == motion::PathKind::Circle
                           ? 2 * 3.14159265358979323846 * p.radius_m / period_s
                           : controller::stored_path_speed_m_s<double>();
  tr.plan(p, motion::Timing::SCurve, path_limits(speed));
  return tr;
}

std::string mm_line(const char* verb, const Vec3d& p_m, double speed_mm_s) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s %.3f %.3f %.3f %.1f", verb, p_m[0] * 1e3, p_m[1] * 1e3,
                p_m[2] * 1e3, speed_mm_s);
  return buf;
}

void finish_stats(TrackingRun& r) {
  std::vector<double> et, ee, ep, t;
  for (std::size_t k = 0; k < r.records.size(); ++k) {
    if (r.phase[k] != 1) continue;
    const CycleRecord& c = r.records[k];
    et.push_back(distance(c.true_m, c.target_m));
    ee.push_back(distance(c.encoder_m, c.target_m));
    ep.push_back(r.shape.geometry.distance_m(c.true_m));
    t.push_back(c.t_s);
    for (int a = 0; a < 3; ++a)
      r.peak_axis_rate_rad_s[a] =
          std::max(r.peak_axis_rate_rad_s[a], std::fabs(c.axis_true_rad_s[a]));
  }
  r.true_error = error_stats(et, t);
  r.encoder_error = error_stats(ee, t);
  r.path_error = error_stats(ep, t);
}

// A stored shape: `run ...`, then the controller's own approach and shape. The shape phase
// starts with state tracking and lasts the shape's planned duration; the settling after it
// (still state tracking until every axis is in position) is not part of it.
void run_stored(Bench& b, TrackingRun& r, double duration_s) {
  r.reply = b.send(r.shape.run_line);
  if (r.reply != "ok") return;
  r.end = b.run_until_done(30);
  if (r.end == RunEnd::Alarm) r.alarm = b.last_alarm();
  r.records = b.records();
  r.phase.assign(r.records.size(), 0);
  bool seen = false;
  for (std::size_t k = 0; k < r.records.size(); ++k) {
    if (!seen && r.records[k].state == protocol::State::Tracking) {
      seen = true;
      r.shape_start_s = r.records[k].t_s;
      r.shape_end_s = r.shape_start_s + duration_s;
    }
    if (seen) r.phase[k] = r.records[k].t_s <= r.shape_end_s + 1e-9 ? 1 : 2;
  }
}

// The planned duration of a stored shape at the paper's speed (as the controller plans it).
double stored_duration_s(const std::string& run_line) {
  protocol::RunShape shape = protocol::RunShape::Square;
  if (run_line == "run circle xy") shape = protocol::RunShape::CircleXy;
  if (run_line == "run circle yz") shape = protocol::RunShape::CircleYz;
  if (run_line == "run circle xz") shape = protocol::RunShape::CircleXz;
  Path p{};
  controller::stored_path(shape, p);
  return plan(p, 2).duration();
}

// A streamed shape: a move to its start, then point mode with the target stepped along the
// shape's S-curve timing once a control period; the shape phase is the trajectory's duration.
void run_streamed(Bench& b, TrackingRun& r, const Trajectory& tr) {
  const Vec3d start = v3(tr.position(0));
  r.reply = b.send(mm_line("move", start, 100));
  if (r.reply != "ok") return;
  r.end = b.run_until_done(30);
  if (r.end != RunEnd::Complete) {
    if (r.end == RunEnd::Alarm) r.alarm = b.last_alarm();
    r.records = b.records();
    r.phase.assign(r.records.size(), 0);
    return;
  }
  const double period = b.period_s();
  Vec3d held = start;
  const double t0 = b.now_s();
  r.shape_start_s = t0;
  r.shape_end_s = t0 + tr.duration();
  const char* axis_name[3] = {"x", "y", "z"};
  bool alarm = false;
  for (double tau = period; !alarm && tau <= tr.duration() + 0.5 * period; tau += period) {
    const Vec3d want = v3(tr.position(tau));
    for (int a = 0; a < 3 && !alarm; ++a) {
      const double step_mm = (want[a] - held[a]) * 1e3;
      if (std::fabs(step_mm) < 1e-6) continue;
      char line[64];
      std::snprintf(line, sizeof line, "point %s %.6f", axis_name[a], step_mm);
      const std::string reply = b.send(line);
      if (reply != "ok") {
        r.reply = std::string("'") + line + "' refused: " + reply;
        alarm = true;
        break;
      }
      held[a] += step_mm * 1e-3;
    }
    // Pace the steps to the arm's clock: the next one is due one period after this one.
    const double due = t0 + tau;
    if (b.now_s() < due) b.run_for(due - b.now_s());
    if (!b.last_alarm().empty()) alarm = true;
  }
  if (!alarm) {
    b.run_for(0.5);  // the point mode chaser settles on the end
    r.end = b.last_alarm().empty() ? RunEnd::Complete : RunEnd::Alarm;
    if (r.end == RunEnd::Complete) b.send("stop");
  } else {
    r.end = b.last_alarm().empty() ? RunEnd::Timeout : RunEnd::Alarm;
  }
  if (r.end == RunEnd::Alarm) r.alarm = b.last_alarm();
  r.records = b.records();
  r.phase.assign(r.records.size(), 0);
  for (std::size_t k = 0; k < r.records.size(); ++k) {
    const double t = r.records[k].t_s;
    r.phase[k] = t < r.shape_start_s ? 0 : (t <= r.shape_end_s ? 1 : 2);
  }
}

}  // namespace

double ShapeGeometry::distance_m(const Vec3d& p) const {
  if (circle) return distance_to_circle(p, centre_m, normal, radius_m);
  return distance_to_polyline(p, vertices_m);
}

XzChoice choose_xz_circle() {
  XzChoice c;
  for (protocol::RunShape s : {protocol::RunShape::CircleXy, protocol::RunShape::CircleYz}) {
    Path p{};
    controller::stored_path(s, p);
    c.reference_ratio = std::max(c.reference_ratio, controller_check(plan(p, 2)).peak_ratio);
  }
  for (int r_mm = 150; r_mm >= 50; r_mm -= 5) {
    const double r = r_mm * 1e-3;
    const worm3dof::TrajectoryCheck<double> k = controller_check(plan(xz_circle(r), 2));
    if (k.status != Status::Ok) continue;
    if (c.first_accepted_m == 0) {
      c.first_accepted_m = r;
      c.first_accepted_ratio = k.peak_ratio;
    }
    if (k.peak_ratio <= c.reference_ratio) {
      c.radius_m = r;
      c.peak_ratio = k.peak_ratio;
      break;
    }
  }
  return c;
}

std::vector<ShapeSpec> tracking_shapes(const XzChoice& xz) {
  std::vector<ShapeSpec> s;
  auto stored = [&](protocol::RunShape shape, const char* id, const char* title, const char* line,
                    int a, int b) {
    Path p{};
    controller::stored_path(shape, p);
    ShapeSpec sp;
    sp.id = id;
    sp.title = title;
    sp.run_line = line;
    sp.plane[0] = a;
    sp.plane[1] = b;
    sp.geometry = geometry_of(p);
    s.push_back(sp);
  };
  stored(protocol::RunShape::CircleXy, "circle_xy", "XY circle, r 150 mm (run circle xy)",
         "run circle xy", 0, 1);
  stored(protocol::RunShape::CircleYz, "circle_yz", "YZ circle, r 150 mm (run circle yz)",
         "run circle yz", 1, 2);
  stored(protocol::RunShape::Square, "square_yz", "YZ square, 200 mm (run square)", "run square", 1,
         2);
  if (xz.radius_m > 0) {
    ShapeSpec sp;
    const int r_mm = static_cast<int>(std::lround(xz.radius_m * 1e3));
    sp.id = "circle_xz_r" + std::to_string(r_mm);
    sp.title = "XZ circle, r " + std::to_string(r_mm) + " mm (streamed in point mode)";
    sp.plane[0] = 0;
    sp.plane[1] = 2;
    sp.geometry = geometry_of(xz_circle(xz.radius_m));
    sp.streamed = true;
    s.push_back(sp);
  }
  return s;
}

TrackingRun run_tracking(const ShapeSpec& shape, const LoopConfig& config,
                         const std::vector<SetupLine>& extra) {
  Bench b;
  apply_setup(b, config, extra);
  TrackingRun r;
  r.shape = shape;
  r.config = config;
  if (shape.streamed) {
    // The chaser of point mode follows at up to this speed and acceleration.
    b.send_ok("set path_accel_mm_s2 10000");
    b.send_ok("set speed_mm_s 1000");
    const Trajectory tr = plan(xz_circle(shape.geometry.radius_m), shape.period_s);
    b.clear_records();
    run_streamed(b, r, tr);
  } else {
    b.clear_records();
    run_stored(b, r, stored_duration_s(shape.run_line));
  }
  if (!r.records.empty()) finish_stats(r);
  return r;
}

CircleResult run_circle_experiment(const CircleOptions& options) {
  CircleResult res;
  res.configs = {paper_pd_100hz(), tendril_pid_1khz()};
  res.xz = choose_xz_circle();
  res.shapes = tracking_shapes(res.xz);
  if (options.quick) res.shapes.resize(1);  // the XY circle
  const std::size_t total = res.shapes.size() * res.configs.size() + 1;
  std::size_t done = 0;
  {
    Bench b;
    apply_setup(b, res.configs.back());
    res.xz.paper_refusal = b.send("run circle xz");
  }
  if (options.progress) options.progress(++done, total);
  for (const ShapeSpec& s : res.shapes) {
    for (const LoopConfig& c : res.configs) {
      res.runs.push_back(run_tracking(s, c, res.setup_extra));
      if (options.progress) options.progress(++done, total);
    }
  }
  return res;
}

}  // namespace tendril::host::experiments
