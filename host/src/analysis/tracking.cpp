// Tracking studies: sampling a timed path, asking the arm at each sample, differencing the
// joint angles, and collecting peaks and limit reports.
#include "tendril/host/analysis/tracking.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "tendril/host/analysis/paper.hpp"

namespace tendril::host::analysis {

namespace {

// Step of the symmetric difference that gives the endpoint velocity from the core's
// trajectory: small against any feature of the paths (s), large against rounding.
constexpr double k_velocity_step_s = 1e-5;

struct PlaneAxes {
  Point u, v, normal;  // u then v, counter-clockwise about the normal
};

PlaneAxes plane_axes(Plane p) {
  const Point x{{1, 0, 0}}, y{{0, 1, 0}}, z{{0, 0, 1}};
  switch (p) {
    case Plane::XY:
      return {x, y, z};
    case Plane::XZ:
      return {x, z, Point{{0, -1, 0}}};
    case Plane::YZ:
      return {y, z, x};
  }
  return {x, y, z};
}

std::string mm_point(const Point& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.1f, %.1f, %.1f) mm", p[0] * 1e3, p[1] * 1e3, p[2] * 1e3);
  return buf;
}

Point canonical_endpoint(const Arm& arm) {
  return arm.skeleton(arm.canonical()).back();
}

Point velocity_at(const StudyTrajectory& tr, double t) {
  const double h = k_velocity_step_s, T = tr.duration();
  // Second-order differences throughout: central inside, one-sided at the ends.
  if (t - h < 0) {
    return (1 / (2 * h)) *
           (-3.0 * tr.position(t) + 4.0 * tr.position(t + h) - 1.0 * tr.position(t + 2 * h));
  }
  if (t + h > T) {
    return (1 / (2 * h)) *
           (3.0 * tr.position(t) - 4.0 * tr.position(t - h) + 1.0 * tr.position(t - 2 * h));
  }
  return (1 / (2 * h)) * (tr.position(t + h) - tr.position(t - h));
}

void track_peak(Peak& p, double value, double t) {
  if (std::fabs(value) > std::fabs(p.value)) p = {value, t};
}

void note_over(std::vector<OverLimitReport>& reports, std::size_t drive, double value, double limit,
               double t) {
  if (!(std::fabs(value) > limit)) return;
  for (OverLimitReport& r : reports)
    if (r.drive == drive) {
      ++r.samples;
      if (std::fabs(value) > std::fabs(r.peak)) {
        r.peak = value;
        r.peak_t_s = t;
      }
      return;
    }
  reports.push_back({drive, 1, t, value, t, limit});
}

void note_breach(std::vector<RangeReport>& reports, const LimitBreach& b, double t) {
  for (RangeReport& r : reports)
    if (r.joint == b.joint && r.bound == b.bound) {
      ++r.samples;
      if (std::fabs(b.value - b.bound) > std::fabs(r.worst_value - r.bound)) {
        r.worst_value = b.value;
        r.worst_t_s = t;
      }
      return;
    }
  reports.push_back({b.joint, 1, t, b.value, t, b.bound});
}

}  // namespace

const char* plane_name(Plane p) {
  switch (p) {
    case Plane::XY:
      return "xy";
    case Plane::XZ:
      return "xz";
    case Plane::YZ:
      return "yz";
  }
  return "?";
}

std::optional<Plane> parse_plane(std::string_view name) {
  for (Plane p : {Plane::XY, Plane::XZ, Plane::YZ})
    if (name == plane_name(p)) return p;
  return std::nullopt;
}

Point paper_force_n() {
  const double g = paper::k_standard_gravity_m_s2;
  return Point{{-paper::k_push_kgf * g, 0.0, paper::k_payload_kg * g}};
}

namespace {

std::string force_sentence() {
  return "the arm holds a 1 kg payload (+9.807 N along z) and pushes with 1 kgf along -x "
         "(-9.807 N): f = (-9.807, 0, 9.807) N";
}

std::string upper(const char* s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return r;
}

}  // namespace

StudySpec paper_circle(const Arm& arm, Plane plane, std::size_t samples) {
  const PlaneAxes ax = plane_axes(plane);
  const Point centre = canonical_endpoint(arm);
  StudySpec s;
  s.name = std::string("circle_") + plane_name(plane);
  s.title = "circle in the " + upper(plane_name(plane)) + " plane";
  const double r = paper::k_circle_radius_m;
  const double speed = 2 * std::numbers::pi * r / paper::k_circle_period_s;
  if (motion::circle(centre, ax.normal, ax.u, r, 1.0, s.path) != Status::Ok)
    throw std::invalid_argument("the circle cannot be built");
  s.timing = motion::Timing::ConstantSpeed;
  s.limits = arm.path_limits(speed);
  s.samples = samples;
  s.force_n = paper_force_n();
  s.force_text = force_sentence();
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "radius %.0f mm about %s, starting at +%c and turning towards +%c, one "
                "revolution in %.0f s at constant speed (%.4f m/s)",
                r * 1e3, mm_point(centre).c_str(), plane_name(plane)[0], plane_name(plane)[1],
                paper::k_circle_period_s, speed);
  s.shape = buf;
  return s;
}

StudySpec square_study(const Arm& arm, Plane plane, double side_m, std::size_t samples) {
  if (!(side_m > 0) || !std::isfinite(side_m))
    throw std::invalid_argument("the square's side must be a positive length");
  const PlaneAxes ax = plane_axes(plane);
  const Point centre = canonical_endpoint(arm);
  StudySpec s;
  s.name = std::string("square_") + plane_name(plane);
  s.title = "square in the " + upper(plane_name(plane)) + " plane";
  const double speed = 2 * std::numbers::pi * paper::k_circle_radius_m / paper::k_circle_period_s;
  if (motion::square(centre, ax.u, ax.v, side_m, s.path) != Status::Ok)
    throw std::invalid_argument("the square cannot be built");
  s.timing = motion::Timing::SCurve;
  s.limits = arm.path_limits(speed);
  s.samples = samples;
  s.force_n = paper_force_n();
  s.force_text = force_sentence();
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "side %.0f mm about %s, from the corner at -%c -%c along +%c first, each side a "
                "rest-to-rest S-curve at up to %.4f m/s, %.3g m/s^2, %.3g m/s^3",
                side_m * 1e3, mm_point(centre).c_str(), plane_name(plane)[0], plane_name(plane)[1],
                plane_name(plane)[0], speed, s.limits.accel, s.limits.jerk);
  s.shape = buf;
  return s;
}

StudyResult run_study(const Arm& arm, const StudySpec& spec) {
  if (spec.samples < 8) throw std::invalid_argument("a study needs at least 8 samples");
  StudyTrajectory tr;
  if (tr.plan(spec.path, spec.timing, spec.limits) != Status::Ok || !(tr.duration() > 0))
    throw std::invalid_argument("the core cannot time this path");
  const std::size_t nj = arm.joints().size(), nd = arm.drives().size();
  StudyResult r;
  r.spec = spec;
  r.duration_s = tr.duration();
  r.path_length_m = spec.path.length();
  // A closed path (back at its start) is sampled once round, and differenced periodically.
  const bool closed =
      norm(spec.path.point_on_segment(spec.path.segments() - 1,
                                      spec.path.segment_length(spec.path.segments() - 1)) -
           spec.path.start()) < 1e-12;
  const std::size_t n = spec.samples;
  r.step_s = r.duration_s / static_cast<double>(closed ? n : n - 1);
  r.samples.resize(n);

  const JointVector* previous = nullptr;
  for (std::size_t k = 0; k < n; ++k) {
    StudySample& s = r.samples[k];
    s.t_s = static_cast<double>(k) * r.step_s;
    s.p_m = tr.position(s.t_s);
    s.v_m_s = velocity_at(tr, s.t_s);
    r.peak_endpoint_speed_m_s = std::max(r.peak_endpoint_speed_m_s, norm(s.v_m_s));
    IkAnswer ik = arm.inverse(s.p_m, previous);
    if (!ik.reached) {
      ++r.unreached;
      continue;
    }
    s.reached = true;
    s.q = std::move(ik.q);
    s.breaches = std::move(ik.breaches);
    previous = &s.q;
    for (const LimitBreach& b : s.breaches) note_breach(r.range_reports, b, s.t_s);
    const std::optional<JointVector> qd = arm.joint_rates(s.q, s.v_m_s);
    if (qd) {
      s.qd_jinv = *qd;
      s.drive_rate = arm.drive_rates(s.q, s.qd_jinv);
    } else {
      s.singular = true;
      ++r.singular;
    }
    s.tau = arm.joint_efforts(s.q, spec.force_n);
    s.drive_effort = arm.drive_efforts(s.q, s.tau);
  }

  // Central differences of the joint angles: periodic on a closed path, second-order one-sided
  // at the ends of an open one. A sample next to an unreached one gets none.
  for (std::size_t k = 0; k < n; ++k) {
    StudySample& s = r.samples[k];
    if (!s.reached) continue;
    const bool first = k == 0, last = k + 1 == n;
    auto at = [&](long i) -> const StudySample& {
      return r.samples[static_cast<std::size_t>((i + static_cast<long>(n)) % static_cast<long>(n))];
    };
    const long i = static_cast<long>(k);
    const StudySample *a = nullptr, *b = nullptr, *c = nullptr;
    double w[3] = {0, 0, 0};
    if (closed || (!first && !last)) {
      a = &at(i - 1), c = &at(i + 1);
      w[0] = -0.5, w[2] = 0.5;
    } else if (first) {
      a = &s, b = &at(i + 1), c = &at(i + 2);
      w[0] = -1.5, w[1] = 2.0, w[2] = -0.5;
    } else {
      a = &at(i - 2), b = &at(i - 1), c = &s;
      w[0] = 0.5, w[1] = -2.0, w[2] = 1.5;
    }
    if (!a->reached || !c->reached || (b != nullptr && !b->reached)) continue;
    s.qd_fd.assign(nj, 0.0);
    for (std::size_t j = 0; j < nj; ++j) {
      double d = w[0] * a->q[j] + w[2] * c->q[j];
      if (b != nullptr) d += w[1] * b->q[j];
      s.qd_fd[j] = d / r.step_s;
    }
  }

  r.peak_joint_rate.assign(nj, {});
  r.peak_joint_effort.assign(nj, {});
  r.peak_drive_rate.assign(nd, {});
  r.peak_drive_effort.assign(nd, {});
  for (const StudySample& s : r.samples) {
    if (!s.reached) continue;
    for (std::size_t j = 0; j < nj; ++j) {
      track_peak(r.peak_joint_effort[j], s.tau[j], s.t_s);
      if (!s.qd_jinv.empty()) track_peak(r.peak_joint_rate[j], s.qd_jinv[j], s.t_s);
      if (!s.qd_jinv.empty() && !s.qd_fd.empty())
        r.max_rate_difference =
            std::max(r.max_rate_difference, std::fabs(s.qd_jinv[j] - s.qd_fd[j]));
    }
    for (std::size_t d = 0; d < nd; ++d) {
      const DriveInfo& di = arm.drives()[d];
      track_peak(r.peak_drive_effort[d], s.drive_effort[d], s.t_s);
      note_over(r.effort_reports, d, s.drive_effort[d], di.max_effort, s.t_s);
      if (s.drive_rate.empty()) continue;
      track_peak(r.peak_drive_rate[d], s.drive_rate[d], s.t_s);
      note_over(r.speed_reports, d, s.drive_rate[d], di.max_speed, s.t_s);
    }
  }
  r.core = arm.check_trajectory(tr);
  return r;
}

EffortPeaks peak_efforts(const Arm& arm, const StudyResult& r, const Point& f_n) {
  EffortPeaks p;
  p.joint.assign(arm.joints().size(), {});
  p.drive.assign(arm.drives().size(), {});
  for (const StudySample& s : r.samples) {
    if (!s.reached) continue;
    const JointVector tau = arm.joint_efforts(s.q, f_n);
    const std::vector<double> t = arm.drive_efforts(s.q, tau);
    for (std::size_t j = 0; j < tau.size(); ++j) track_peak(p.joint[j], tau[j], s.t_s);
    for (std::size_t d = 0; d < t.size(); ++d) track_peak(p.drive[d], t[d], s.t_s);
  }
  return p;
}

}  // namespace tendril::host::analysis
