// The LingXtend controller's commands: handle(), realtime(), status(), `set`, and the planning
// of each motion (included by lingxtend_controller.hpp; not a header to include on its own).
//
// Every refusal happens before anything changes: a refused command leaves the state, the
// setpoints and the drives as they were. A motion is planned whole here and refused, naming
// the axis, the limit and the value, if any part of it would leave a limit; one motion runs at
// a time (a motion command while another runs is refused with 404 not_allowed).
#pragma once

#include "tendril/controller/lingxtend_controller.hpp"

namespace tendril {
namespace controller {

template <typename T, typename H>
typename LingxtendController<T, H>::Reply LingxtendController<T, H>::motion_gate() const {
  if (state_ == State::Alarm) {
    return refuse(Status::AlarmLatched, 0, static_cast<T>(status_code(fault_.status)), 0);
  }
  if (!calibrated_) return refuse(Status::NotCalibrated);
  if (state_ != State::Idle) {
    return refuse(Status::NotAllowed, 0, static_cast<T>(static_cast<u8>(state_)), 0);
  }
  for (u8 i = 0; i < k_servo_axes; ++i) {
    if (!fb_[i].enabled) return refuse(Status::NotAllowed, lx::servo_axis(i), 0, 0);
  }
  return ok();
}

template <typename T, typename H>
typename LingxtendController<T, H>::Reply LingxtendController<T, H>::start_joints(
    const Inputs& target) {
  Inputs q = target;
  const lingxtend::LimitViolation<T> v = lingxtend::enforce_limits(model_, q);
  if (v.violated) return refuse(lx::limit_fault(v, Status::JointLimit));
  const motion::CalculationError e = lingxtend::joint_move(q_set_, q, input_limits(), joints_);
  if (e.status != Status::Ok) return refuse(e.status, lx::servo_axis(e.axis), 0, 0);
  begin_motion(lx::MotionKind::Joints, joints_.duration);
  set_goal(q);
  return ok();
}

template <typename T, typename H>
typename LingxtendController<T, H>::Reply LingxtendController<T, H>::start_move(const Request& r) {
  const lingxtend::Endpoint<T> e = lingxtend::forward(model_, q_set_);
  if (e.status != Status::Ok) return refuse(e.status);
  lx::LinePlan<T> line{};
  line.from_m = e.p_m;
  line.to_m = Vec3<T>{{mm(r.arg[0]), mm(r.arg[1]), mm(r.arg[2])}};
  line.length_m = norm(line.to_m - line.from_m);
  line.pitch0_rad = q_set_[4];
  line.roll0_rad = q_set_[5];
  line.pitch1_rad = r.argc >= 5 ? deg(r.arg[3]) : q_set_[4];
  line.roll1_rad = r.argc >= 5 ? deg(r.arg[4]) : q_set_[5];
  const lingxtend::InputLimits<T> lim = input_limits();
  // The goal's posture: the IK policy's member of its family (lingxtend_ik_choose.hpp).
  const lingxtend::Choice<T> goal = solve_goal(line.target_at(line.length_m), q_set_);
  if (goal.status == Status::InvalidArgument) return refuse(Status::InvalidArgument);
  if (goal.status != Status::Ok) return refuse(lx::limit_fault(goal.limit, Status::JointLimit));
  line.q0 = q_set_;
  line.q1 = goal.q;
  const bool linear10 = r.selector == static_cast<u8>(protocol::lx::MoveMode::Linear10);

  // The line solved at points along it (lingxtend_motion.hpp, Line): refused at the first point
  // out of reach or limits. The continuous mode also learns how fast the inputs turn per metre of
  // path, and refuses a line along which the posture would jump.
  const usize n = linear10 ? lx::k_linear_points : 64;
  Inputs q = q_set_;
  T rate[6] = {0, 0, 0, 0, 0, 0};  // largest |dq/ds| (m/m, rad/m)
  T bend[6] = {0, 0, 0, 0, 0, 0};  // largest |d2q/ds2| (1/m, rad/m^2)
  T last[6] = {0, 0, 0, 0, 0, 0};  // the previous step's dq/ds
  for (usize k = 1; k <= n; ++k) {
    const T s = line.length_m * static_cast<T>(k) / static_cast<T>(n);
    const lingxtend::Choice<T> c =
        solve(line.target_at(s), line.reference_at(s), lingxtend::Policy::Nearest);
    if (c.status == Status::InvalidArgument) return refuse(Status::InvalidArgument);
    if (c.status != Status::Ok) return refuse(lx::limit_fault(c.limit, Status::JointLimit));
    const T ds = line.length_m / static_cast<T>(n);
    for (usize i = 0; i < 6 && ds > 0; ++i) {
      const T d = (c.q[i] - q[i]) / ds;
      rate[i] = math::max(rate[i], math::fabs(d));
      if (k > 1) bend[i] = math::max(bend[i], math::fabs(d - last[i]) / ds);
      last[i] = d;
    }
    if (linear10) points_.q[k - 1] = c.q;
    q = c.q;
  }
  if (linear10) {
    const motion::CalculationError ce = lingxtend::joint_move(q_set_, points_.q[0], lim, joints_);
    if (ce.status != Status::Ok) return refuse(ce.status, lx::servo_axis(ce.axis), 0, 0);
    points_.segment = 0;
    begin_motion(lx::MotionKind::Linear10, joints_.duration);
    set_goal(q);
    return ok();
  }
  // The path speed the inputs allow (with 10 % kept for what the points miss): each input's
  // rate |dq/ds| v within its speed, and the posture's bend |d2q/ds2| v^2 within its
  // acceleration.
  const T asked = mm(params_[lx::ParamId::MoveSpeedMmS]);
  T v = asked;
  usize slowest = 0;
  for (usize i = 0; i < 6; ++i) {
    if (rate[i] > 0 && static_cast<T>(0.9) * lim.speed[i] / rate[i] < v) {
      v = static_cast<T>(0.9) * lim.speed[i] / rate[i];
      slowest = i;
    }
    if (bend[i] > 0 && math::sqrt(static_cast<T>(0.9) * lim.accel[i] / bend[i]) < v) {
      v = math::sqrt(static_cast<T>(0.9) * lim.accel[i] / bend[i]);
      slowest = i;
    }
  }
  if (v < static_cast<T>(0.001)) {  // below 1 mm/s: the posture jumps between two points
    const T k = slowest < 2 ? static_cast<T>(1000) : math::rad_to_deg(static_cast<T>(1));
    return refuse(Status::Infeasible, lx::servo_axis(static_cast<u8>(slowest)),
                  rate[slowest] * asked * k, lim.speed[slowest] * k);
  }
  const motion::AxisLimits<T> pl{v, mm(params_[lx::ParamId::PathAccelMmS2]),
                                 mm(params_[lx::ParamId::PathJerkMmS3])};
  motion::rest_to_rest(static_cast<T>(0), line.length_m, pl, line.path);
  line_ = line;
  begin_motion(lx::MotionKind::Line, line_.path.duration);
  set_goal(q);
  return ok();
}

template <typename T, typename H>
typename LingxtendController<T, H>::Reply LingxtendController<T, H>::start_rotate(
    const Request& r) {
  const lingxtend::InputLimits<T> lim = input_limits();
  lingxtend::RotateRequest<T> rq{};
  rq.start = q_set_;
  rq.heading_sweep_rad = deg(r.arg[0]);
  rq.pitch_change_rad = r.argc >= 2 ? deg(r.arg[1]) : static_cast<T>(0);
  // No sweep beyond what the joints span (the heading is theta1 + theta2, the pitch theta3):
  // refused as it is, not planned.
  const T heading_span = model_.joint_rad[0].max - model_.joint_rad[0].min +
                         model_.joint_rad[1].max - model_.joint_rad[1].min;
  const T pitch_span = model_.joint_rad[2].max - model_.joint_rad[2].min;
  if (!(math::fabs(rq.heading_sweep_rad) <= heading_span)) {
    return refuse(Status::InvalidArgument, 1, r.arg[0], math::rad_to_deg(heading_span));
  }
  if (!(math::fabs(rq.pitch_change_rad) <= pitch_span)) {
    return refuse(Status::InvalidArgument, 2, r.arg[1], math::rad_to_deg(pitch_span));
  }
  rq.heading_limits = motion::AxisLimits<T>{lim.speed[2], lim.accel[2], lim.jerk[2]};
  rq.pitch_limits = motion::AxisLimits<T>{lim.speed[4], lim.accel[4], lim.jerk[4]};
  const lingxtend::RotatePlan<T> p =
      lingxtend::plan_rotate_about(model_, rq, lim, static_cast<T>(0.002));
  if (p.status != Status::Ok) return refuse(lx::check_fault(p.check));
  rotate_ = p.trajectory;
  begin_motion(lx::MotionKind::Rotate, rotate_.duration());
  set_goal(rotate_.sample_with(model_, rotate_.duration()).q);
  return ok();
}

template <typename T, typename H>
typename LingxtendController<T, H>::Reply LingxtendController<T, H>::start_duck(const Request& r) {
  if (!(r.arg[4] <= r.arg[5])) return refuse(Status::InvalidArgument, 6, r.arg[5], r.arg[4]);
  const lingxtend::Target<T> t{Vec3<T>{{mm(r.arg[0]), mm(r.arg[1]), mm(r.arg[2])}}, q_set_[4],
                               q_set_[5]};
  const lingxtend::Choice<T> c = solve_goal(t, q_set_);
  if (c.status == Status::InvalidArgument) return refuse(Status::InvalidArgument);
  if (c.status != Status::Ok) return refuse(lx::limit_fault(c.limit, Status::JointLimit));
  lingxtend::DuckRequest<T> rq{};
  rq.start = q_set_;
  rq.goal = c.q;
  rq.bar = lingxtend::Bar<T>{mm(r.arg[3]), mm(r.arg[4]), mm(r.arg[5])};
  rq.clearance_m = mm(params_[lx::ParamId::DuckClearanceMm]);
  const lingxtend::DuckPlan<T> p =
      lingxtend::plan_duck(model_, rq, input_limits(), static_cast<T>(0.002));
  if (p.status != Status::Ok) return refuse(lx::check_fault(p.check));
  duck_ = p.trajectory;
  begin_motion(lx::MotionKind::Duck, duck_.duration());
  set_goal(c.q);
  return ok();
}

template <typename T, typename H>
typename LingxtendController<T, H>::Reply LingxtendController<T, H>::start_hold(u32 now_us) {
  const lingxtend::Endpoint<T> e = lingxtend::forward(model_, q_set_);
  if (e.status != Status::Ok) return refuse(e.status);
  // The tool's pose in the world: the base's pose composed with the arm's.
  const T c = math::cos(base_[2]), s = math::sin(base_[2]);
  world_p_ = Vec3<T>{
      {base_[0] + c * e.p_m[0] - s * e.p_m[1], base_[1] + s * e.p_m[0] + c * e.p_m[1], e.p_m[2]}};
  world_heading_ = e.heading_rad + base_[2];
  world_pitch_ = e.pitch_rad;
  world_roll_ = e.roll_rad;
  base_rate_ = Vec3<T>{};
  base_fresh_ = false;
  base_us_ = now_us;
  hold_us_ = 0;
  begin_motion(lx::MotionKind::Hold, 0);
  set_goal(q_set_);
  return ok();
}

template <typename T, typename H>
typename LingxtendController<T, H>::Reply LingxtendController<T, H>::calibrate(const Request& r) {
  if (state_ == State::Alarm) {
    return refuse(Status::AlarmLatched, 0, static_cast<T>(status_code(fault_.status)), 0);
  }
  if (state_ != State::Idle && state_ != State::Uncalibrated) {
    return refuse(Status::NotAllowed, 0, static_cast<T>(static_cast<u8>(state_)), 0);
  }
  Inputs pose = lingxtend_reference_pose<T>();
  if (r.argc == 6) {
    for (usize i = 0; i < 6; ++i) pose[i] = i < 2 ? mm(r.arg[i]) : deg(r.arg[i]);
  } else if (r.argc != 0) {
    return refuse(Status::InvalidArgument, static_cast<i8>(r.argc), 0, 0);
  }
  for (usize i = 0; i < 6; ++i) {
    if (!math::isfinite(pose[i])) return refuse(Status::InvalidArgument, static_cast<i8>(i + 1));
  }
  Inputs q = pose;
  const lingxtend::LimitViolation<T> v = lingxtend::enforce_limits(model_, q);
  if (v.violated) return refuse(lx::limit_fault(v, Status::JointLimit));
  const Fault<T> f = lx::check_feedback(fb_);
  if (f.raised()) return refuse(f);
  for (u8 i = 0; i < k_servo_axes; ++i) offset_[i] = fb_[i].position - pose[i];
  measure();
  q_set_ = q_meas_;
  set_goal(q_set_);
  reset_control();
  calibrated_ = true;
  state_ = State::Idle;
  return ok();
}

template <typename T, typename H>
typename LingxtendController<T, H>::Reply LingxtendController<T, H>::clear(u32 now_us) {
  if (state_ != State::Alarm) return ok();
  if (clearing_) return refuse(Status::NotAllowed, 0, static_cast<T>(static_cast<u8>(state_)), 0);
  // Refused while the cause is still there: a drive silent, or the bus still faulty.
  for (u8 i = 0; i < k_servo_axes; ++i) {
    if (!fb_[i].present) return refuse(Status::ServoTimeout, lx::servo_axis(i));
  }
  if (bus_fault_ != Status::Ok && now_us - bus_fault_us_ < k_lx_bus_quiet_us) {
    return refuse(bus_fault_, lx::servo_axis(bus_axis_));
  }
  // The drives' faults reset and the drives enabled; the reply once they all are
  // (clearing_cycle()).
  hal_.enable(true, now_us);
  clearing_ = true;
  clear_us_ = now_us;
  defer_ = true;
  return ok();
}

template <typename T, typename H>
void LingxtendController<T, H>::begin_stop(bool hold) {
  if (kind_ == lx::MotionKind::Hold) {
    go_idle();
    return;
  }
  if (kind_ == lx::MotionKind::None) return;
  if (hold) {
    feed_hold_ = true;
  } else {
    stopping_ = true;
  }
  if (!(feed_.ramping() && feed_.target() == 0)) {
    feed_.ramp_to(static_cast<T>(0), params_[lx::ParamId::StopMs] / static_cast<T>(1000));
  }
}

template <typename T, typename H>
typename LingxtendController<T, H>::Reply LingxtendController<T, H>::handle(const Request& r,
                                                                            u32 now_us) {
  using protocol::lx::Verb;
  const usize need = r.verb == Verb::Joints || r.verb == Verb::Duck ? 6
                     : r.verb == Verb::Move || r.verb == Verb::Base ? 3
                     : r.verb == Verb::Rotate                       ? 1
                                                                    : 0;
  if (r.argc < need) return refuse(Status::InvalidArgument, static_cast<i8>(r.argc + 1), 0, 0);
  for (usize i = 0; i < r.argc && i < protocol::lx::k_max_args; ++i) {
    if (!math::isfinite(r.arg[i])) {
      return refuse(Status::InvalidArgument, static_cast<i8>(i + 1), r.arg[i], 0);
    }
  }
  switch (r.verb) {
    case Verb::Help:
    case Verb::Info:
    case Verb::Params:
    case Verb::Status:
    case Verb::Report:
      return ok();
    case Verb::Get: {
      lx::ParamId id;
      return lx::find_param_id<T>(r.name, id) ? ok() : refuse(Status::UnknownParameter);
    }
    case Verb::Set:
      return set_param(r);
    case Verb::Calibrate:
      return calibrate(r);
    case Verb::Joints:
    case Verb::Move:
    case Verb::Rotate:
    case Verb::Duck:
    case Verb::Hold: {
      const Reply gate = motion_gate();
      if (gate.status != Status::Ok) return gate;
      if (r.verb == Verb::Joints) {
        Inputs q{};
        for (usize i = 0; i < 6; ++i) q[i] = i < 2 ? mm(r.arg[i]) : deg(r.arg[i]);
        return start_joints(q);
      }
      if (r.verb == Verb::Move) return start_move(r);
      if (r.verb == Verb::Rotate) return start_rotate(r);
      if (r.verb == Verb::Duck) return start_duck(r);
      return start_hold(now_us);
    }
    case Verb::Base: {
      const Vec3<T> b{{mm(r.arg[0]), mm(r.arg[1]), deg(r.arg[2])}};
      const u32 dt_us = now_us - base_us_;
      if (kind_ == lx::MotionKind::Hold && dt_us > 0 && dt_us < 1000000u) {
        const T dt = static_cast<T>(dt_us) * static_cast<T>(1e-6);
        base_rate_ = Vec3<T>{{(b[0] - base_[0]) / dt, (b[1] - base_[1]) / dt,
                              math::wrap_angle(b[2] - base_[2]) / dt}};
        base_fresh_ = true;
        base_interval_us_ = dt_us;
      }
      base_prev_ = base_;
      base_ = b;
      base_us_ = now_us;
      hold_us_ = 0;
      return ok();
    }
    case Verb::Stop:
      begin_stop(false);
      return ok();
    case Verb::Clear:
      return clear(now_us);
    case Verb::Estop:
      raise(make_fault(Status::EmergencyStop, 0, static_cast<T>(0), static_cast<T>(0)), now_us);
      return ok();
  }
  return refuse(Status::UnknownCommand);
}

template <typename T, typename H>
void LingxtendController<T, H>::realtime(protocol::Realtime b, u32 now_us) {
  switch (b) {
    case protocol::Realtime::StatusQuery:
      return;
    case protocol::Realtime::FeedHold:
      if (state_ == State::Moving && !stopping_ && !feed_hold_) begin_stop(true);
      if (kind_ == lx::MotionKind::Hold) go_idle();
      return;
    case protocol::Realtime::Resume:
      if (!feed_hold_ || stopping_ || kind_ == lx::MotionKind::None) return;
      feed_hold_ = false;
      feed_.ramp_to(static_cast<T>(1), params_[lx::ParamId::StopMs] / static_cast<T>(1000));
      state_ = State::Moving;
      return;
    case protocol::Realtime::EmergencyStop:
      raise(make_fault(Status::EmergencyStop, 0, static_cast<T>(0), static_cast<T>(0)), now_us);
      return;
  }
}

template <typename T, typename H>
typename LingxtendController<T, H>::Reply LingxtendController<T, H>::set_param(const Request& r) {
  lx::ParamId id;
  if (!lx::find_param_id<T>(r.name, id)) return refuse(Status::UnknownParameter);
  if (r.argc < 1) return refuse(Status::InvalidArgument);
  const T value = r.arg[0];
  if (moving_state()) return refuse(Status::NotAllowed, 0, value, 0);
  const lx::ParamSpec<T> s = lx::param_spec<T>(id);
  if (!(value >= s.min)) return refuse(Status::InvalidArgument, 0, value, s.min);
  if (!(value <= s.max)) return refuse(Status::InvalidArgument, 0, value, s.max);
  params_[id] = value;
  apply_params();
  return ok();
}

template <typename T, typename H>
typename LingxtendController<T, H>::Report LingxtendController<T, H>::status() const {
  Report s{};
  s.state = state_;
  s.fault = fault_.status;
  s.fault_detail = fault_.detail;
  s.calibrated = calibrated_;
  s.holding_pose = kind_ == lx::MotionKind::Hold;
  const T k = static_cast<T>(1000);
  for (usize i = 0; i < 6; ++i) {
    s.joints[i] = i < 2 ? q_meas_[i] * k : math::rad_to_deg(q_meas_[i]);
    s.target_joints[i] = i < 2 ? q_set_[i] * k : math::rad_to_deg(q_set_[i]);
  }
  const lingxtend::Endpoint<T> em = lingxtend::forward(model_, q_meas_);
  const lingxtend::Endpoint<T> es = lingxtend::forward(model_, q_set_);
  for (usize i = 0; i < 3; ++i) {
    s.position_mm[i] = em.status == Status::Ok ? em.p_m[i] * k : static_cast<T>(0);
    s.target_mm[i] = es.status == Status::Ok ? es.p_m[i] * k : static_cast<T>(0);
  }
  s.base[0] = base_[0] * k;
  s.base[1] = base_[1] * k;
  s.base[2] = math::rad_to_deg(base_[2]);
  s.time_s = static_cast<T>(uptime_s_) + static_cast<T>(uptime_us_) * static_cast<T>(1e-6);
  return s;
}

}  // namespace controller
}  // namespace tendril
