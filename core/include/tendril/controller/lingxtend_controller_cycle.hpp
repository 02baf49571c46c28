// The LingXtend controller's cycle: step(), the motions' setpoints, the world-pose hold and
// the servo commands (included by lingxtend_controller.hpp; not a header to include on its
// own).
//
// Control structure, per axis:
//   sliders (ServoMode::Velocity)  u = PID(setpoint - measured) + kff * setpoint rate, the
//       gains those of the rail segment the slider's distance to go falls in ([0, 10],
//       [10, 500], [500, 1212] mm: the paper's segmented PID, control/gain_schedule.hpp); the
//       drive closes its own velocity loop on u.
//   joints (ServoMode::Position)   the S-curve's position, its rate as velocity feed-forward;
//       the drive closes its own position loop.
// The host's CAN master forwards the commands at its sync period; the controller writes every
// cycle whatever its rate.
//
// Latency. A setpoint written now reaches a drive servo_delay_ms later (the bus applies a
// cycle's targets at the next SYNC) and stays until the next write, one loop period: on
// average the drive follows it (servo_delay + period / 2) late. A slider's velocity loop adds
// its own first-order lag (slider_lag_ms): the carriage's speed is its command's, that much
// later. So the drives are sent the motion's setpoints for those times ahead: the joints the
// position and rate at t + servo_delay + period / 2, the sliders the rate at t +
// servo_delay + period / 2 + slider_lag as the feed-forward, while the sliders' PID and the
// following-error monitor compare the measurement with the setpoint at t. Every axis then
// follows the path at the same time, and the tip stays on the line instead of the slow axes
// trailing the fast ones. A planned motion is sampled ahead (clamped at its end); the hold and
// rest extrapolate the present setpoint at its rate.
#pragma once

#include "tendril/controller/lingxtend_controller.hpp"

namespace tendril {
namespace controller {

template <typename T, typename H>
void LingxtendController<T, H>::step(u32 now_us) {
  const u32 dt_us = first_step_ ? period_us_ : now_us - last_us_;
  // A time before the last step's (the difference wraps past half the clock's range) is the
  // caller's mistake: the step is ignored, as the worm controller does.
  if (!first_step_ && dt_us >= 0x80000000u) return;
  first_step_ = false;
  last_us_ = now_us;
  uptime_us_ += dt_us;
  uptime_s_ += uptime_us_ / 1000000u;
  uptime_us_ %= 1000000u;
  const T dt = dt_us > 0 ? static_cast<T>(dt_us) * static_cast<T>(1e-6)
                         : static_cast<T>(period_us_) * static_cast<T>(1e-6);

  // The drives: every bus fault and fault bit stops the arm. What they measure is taken in
  // every state, alarms included.
  const BusReport rep = hal_.read(fb_, now_us);
  if (rep.status == Status::BusOverload || rep.status == Status::MalformedFrame) {
    bus_fault_ = rep.status;
    bus_axis_ = rep.axis;
    bus_fault_us_ = now_us;
  } else if (bus_fault_ != Status::Ok && now_us - bus_fault_us_ >= k_lx_bus_quiet_us) {
    bus_fault_ = Status::Ok;  // quiet long enough (and never mistaken after the clock wraps)
  }
  measure();
  if (clearing_) {
    clearing_cycle(rep, now_us);
    if (clearing_ || state_ == State::Alarm) {
      hold_commands();
      hal_.write(cmd_, now_us);
      return;
    }
  }
  Fault<T> f = lx::check_bus(rep, fb_);
  if (!f.raised()) f = lx::check_feedback(fb_);
  if (f.raised() && state_ != State::Alarm) raise(f, now_us);
  if (state_ != State::Alarm) check_link(now_us);

  if (state_ == State::Alarm) {
    hal_.quick_stop(now_us);  // every cycle until clear
    hold_commands();
    hal_.write(cmd_, now_us);
    return;
  }
  if (!calibrated_) {
    uncalibrated_commands(dt);
    hal_.write(cmd_, now_us);
    return;
  }

  if (kind_ == lx::MotionKind::Hold) {
    hold_cycle(dt, now_us);
  } else if (kind_ != lx::MotionKind::None) {
    advance(dt);
  }
  if (state_ != State::Alarm) {
    f = lx::check_measured_limits(limits_, q_meas_, mm(params_[lx::ParamId::MarginMm]),
                                  deg(params_[lx::ParamId::MarginDeg]));
    if (!f.raised()) {
      f = lx::check_following(q_set_, q_meas_, mm(params_[lx::ParamId::FollowSliderMm]),
                              deg(params_[lx::ParamId::FollowJointDeg]));
    }
    if (f.raised()) raise(f, now_us);
  }
  if (state_ == State::Alarm) {
    hold_commands();
  } else {
    control(dt);
  }
  hal_.write(cmd_, now_us);
}

template <typename T, typename H>
bool LingxtendController<T, H>::sample_motion(T tau, Inputs& q, Inputs& qd, Fault<T>& why) {
  lingxtend::Sample<T> s{};
  switch (kind_) {
    case lx::MotionKind::Joints:
    case lx::MotionKind::Linear10:
      s = lingxtend::joint_move_sample(joints_, tau);
      break;
    case lx::MotionKind::Rotate:
      s = rotate_.sample_with(model_, tau);
      break;
    case lx::MotionKind::Duck:
      s = duck_.sample(tau);
      break;
    case lx::MotionKind::Line: {
      // The IK of the tip's point now, and of its points 5 ms before and after: their central
      // difference is the rates' feed-forward (the IK's rounding in float, some 1e-5 m, would
      // make a one-sided millisecond's difference a noise of 0.05 m/s; the S-curve's jerk makes
      // the central one's error h^2 j / 6, under 0.1 mm/s).
      const T h = static_cast<T>(0.005);
      const T s0 = line_.path.at(tau).p;
      const lingxtend::Choice<T> a =
          solve(line_.target_at(s0), line_.reference_at(s0), lingxtend::Policy::Nearest);
      if (a.status != Status::Ok) {
        why = lx::limit_fault(a.limit, Status::JointLimit);
        return false;
      }
      const T t_lo = tau > h ? tau - h : static_cast<T>(0);
      const T s_lo = line_.path.at(t_lo).p, s_hi = line_.path.at(tau + h).p;
      const lingxtend::Choice<T> lo =
          solve(line_.target_at(s_lo), line_.reference_at(s_lo), lingxtend::Policy::Nearest);
      const lingxtend::Choice<T> hi =
          solve(line_.target_at(s_hi), line_.reference_at(s_hi), lingxtend::Policy::Nearest);
      q = a.q;
      const bool rate = lo.status == Status::Ok && hi.status == Status::Ok;
      for (usize i = 0; i < 6; ++i) qd[i] = rate ? (hi.q[i] - lo.q[i]) / (tau + h - t_lo) : 0;
      return true;
    }
    case lx::MotionKind::Hold:
    case lx::MotionKind::None:
      q = q_set_;
      qd = Inputs{};
      return true;
  }
  if (s.status != Status::Ok) {
    why = lx::limit_fault(s.limit, Status::JointLimit);
    return false;
  }
  q = s.q;
  qd = s.qd;
  return true;
}

template <typename T, typename H>
void LingxtendController<T, H>::advance(T dt) {
  const T scale = feed_.update(dt);
  tau_ += scale * dt;
  if (tau_ > duration_) tau_ = duration_;
  Inputs q, qd;
  Fault<T> why = no_fault<T>();
  if (!sample_motion(tau_, q, qd, why)) {
    raise(why, last_us_);
    return;
  }
  q_set_ = q;
  qd_set_ = scale * qd;
  lead_commands(dt, scale, true);
  lead_sampled_ = true;
  if ((stopping_ || feed_hold_) && !feed_.ramping() &&
      feed_.value() < static_cast<T>(k_lx_stopped_scale)) {
    qd_set_ = Inputs{};
    if (stopping_) {
      const Fault<T> why = stop_fault_;  // a stop the controller began ends in its alarm
      go_idle();
      if (why.raised()) raise(why, last_us_);
    } else {
      state_ = State::Holding;  // feed hold: the motion waits for '~'
    }
    return;
  }
  if (tau_ >= duration_) {
    if (kind_ == lx::MotionKind::Linear10 && points_.segment + 1 < lx::k_linear_points) {
      // The next of the ten points, from rest at this one.
      const usize k = ++points_.segment;
      const motion::CalculationError ce =
          lingxtend::joint_move(points_.q[k - 1], points_.q[k], input_limits(), joints_);
      if (ce.status != Status::Ok) {
        raise(make_fault(ce.status, lx::servo_axis(ce.axis), static_cast<T>(0), static_cast<T>(0)),
              last_us_);
        return;
      }
      tau_ = 0;
      duration_ = joints_.duration;
      return;
    }
    complete_motion();
  }
}

template <typename T, typename H>
void LingxtendController<T, H>::lead_commands(T dt, T scale, bool sampled) {
  const T ms = static_cast<T>(0.001);
  const T joint_lead = params_[lx::ParamId::ServoDelayMs] * ms + dt / static_cast<T>(2);
  const T slider_lead = joint_lead + params_[lx::ParamId::SliderLagMs] * ms;
  Inputs q, qd, qs, qds;
  Fault<T> why = no_fault<T>();
  if (sampled && sample_motion(math::min(tau_ + scale * joint_lead, duration_), q, qd, why) &&
      sample_motion(math::min(tau_ + scale * slider_lead, duration_), qs, qds, why)) {
    for (usize i = 0; i < 6; ++i) {
      q_lead_[i] = q[i];
      qd_lead_[i] = scale * (i < 2 ? qds[i] : qd[i]);
    }
    return;
  }
  for (usize i = 0; i < 6; ++i) {
    q_lead_[i] = q_set_[i] + (i < 2 ? slider_lead : joint_lead) * qd_set_[i];
    qd_lead_[i] = qd_set_[i];
  }
}

template <typename T, typename H>
void LingxtendController<T, H>::check_link(u32 now_us) {
  const T timeout_ms = params_[lx::ParamId::LinkTimeoutMs];
  if (!(timeout_ms > 0) || !moving_state() || stopping_) return;
  const u32 silent_us = link_.silence_us(now_us);
  if (static_cast<T>(silent_us) <= timeout_ms * static_cast<T>(1000)) return;
  const Fault<T> f = make_fault(Status::LinkTimeout, 0,
                                static_cast<T>(silent_us) / static_cast<T>(1000), timeout_ms);
  if (kind_ == lx::MotionKind::Hold) {
    raise(f, now_us);  // the pose is held against a base no one reports any more
    return;
  }
  begin_stop(false);  // along the path, then the alarm (advance())
  stop_fault_ = f;
}

template <typename T, typename H>
void LingxtendController<T, H>::clearing_cycle(const BusReport& rep, u32 now_us) {
  // What the bus reports fails the clear; a drive's fault bit is what the reset clears.
  Fault<T> f = rep.status != Status::Ok
                   ? make_fault(rep.status, lx::servo_axis(rep.axis),
                                static_cast<T>(rep.error_code), static_cast<T>(0))
                   : lx::check_feedback(fb_);
  if (f.raised()) {
    raise(f, now_us);
    return;
  }
  u8 first = k_servo_axes;  // the first drive not ready
  for (u8 i = 0; i < k_servo_axes && first == k_servo_axes; ++i) {
    if (!fb_[i].present || !fb_[i].enabled || fb_[i].fault) first = i;
  }
  if (first == k_servo_axes) {
    clearing_ = false;
    fault_ = no_fault<T>();
    q_set_ = q_meas_;  // hold where the quick stop left the arm
    set_goal(q_set_);
    latch_hold();
    go_idle();
    link_.feed(now_us);
    answer(ok());
    return;
  }
  const u32 timeout_us = math::max(
      k_lx_clear_timeout_us,
      static_cast<u32>(params_[lx::ParamId::ServoDelayMs] * static_cast<T>(20000)));
  if (now_us - clear_us_ < timeout_us) return;
  // Not ready in time: refused naming the drive; the alarm stays as it was.
  const ServoFeedback<T>& d = fb_[first];
  const i8 axis = lx::servo_axis(first);
  clearing_ = false;
  hal_.quick_stop(now_us);
  answer(!d.present ? refuse(Status::ServoTimeout, axis)
         : d.fault  ? refuse(Status::ServoFault, axis, static_cast<T>(d.error_code))
                    : refuse(Status::NotAllowed, axis));
}

template <typename T, typename H>
void LingxtendController<T, H>::complete_motion() {
  qd_set_ = Inputs{};
  go_idle();
  push_event(protocol::EventKind::MotionComplete, no_fault<T>());
}

template <typename T, typename H>
bool LingxtendController<T, H>::hold_target(const Vec3<T>& base, Inputs& out, Fault<T>& why) const {
  // The world pose in the arm's frame, with the base at `base`.
  const T c = math::cos(base[2]), s = math::sin(base[2]);
  const T dx = world_p_[0] - base[0], dy = world_p_[1] - base[1];
  const lingxtend::Target<T> t{Vec3<T>{{c * dx + s * dy, -s * dx + c * dy, world_p_[2]}},
                               world_pitch_, world_roll_};
  const T heading = math::wrap_angle(world_heading_ - base[2]);
  const lingxtend::IkFamily<T> f = lingxtend::solve(model_, t);
  if (f.status != Status::Ok) {
    why = lx::limit_fault(f.limit, Status::JointLimit);
    return false;
  }
  Inputs cand[2];
  const usize n = lingxtend::members_at_heading(model_, f, heading, cand);
  if (n == 0) {
    // Name the limit the configuration of the present posture would pass (the elbow sits
    // `run` behind the tip along the heading; C on the same side as now).
    const T ey = f.lateral_m - f.run_m * math::sin(heading);
    const T s1 = ey / model_.d2_m;
    if (!(math::fabs(s1) <= static_cast<T>(1))) {
      why = make_fault(Status::OutOfReach, 0, math::fabs(ey) * static_cast<T>(1000),
                       model_.d2_m * static_cast<T>(1000));
      return false;
    }
    const T c1 = (math::cos(q_set_[2]) >= 0 ? static_cast<T>(1) : static_cast<T>(-1)) *
                 math::sqrt(static_cast<T>(1) - s1 * s1);
    const T x = model_.d2_m * c1 + f.run_m * math::cos(heading);
    const T th1 = math::atan2(s1, c1);
    Inputs q{{f.x0_m - x, f.x0_m - x + f.span_m, th1, math::wrap_angle(heading - th1), world_pitch_,
              world_roll_}};
    const lingxtend::LimitViolation<T> v = lingxtend::enforce_limits(model_, q);
    why = v.violated ? lx::limit_fault(v, Status::JointLimit)
                     : make_fault(Status::JointLimit, 0, static_cast<T>(0), static_cast<T>(0));
    return false;
  }
  usize best = 0;
  T best_d = 0;
  for (usize k = 0; k < n; ++k) {
    T d = 0;
    for (usize i = 0; i < 6; ++i) {
      const T e = i < 2 ? cand[k][i] - q_set_[i] : math::wrap_angle(cand[k][i] - q_set_[i]);
      d += e * e;
    }
    if (k == 0 || d < best_d) {
      best = k;
      best_d = d;
    }
  }
  out = cand[best];
  return true;
}

template <typename T, typename H>
void LingxtendController<T, H>::hold_cycle(T dt, u32 now_us) {
  const u32 dt_us = static_cast<u32>(dt * static_cast<T>(1e6) + static_cast<T>(0.5));
  hold_us_ += dt_us;
  const T timeout_ms = params_[lx::ParamId::BaseTimeoutMs];
  if (static_cast<T>(hold_us_) > timeout_ms * static_cast<T>(1000)) {
    raise(make_fault(Status::LinkTimeout, 0, static_cast<T>(hold_us_) / static_cast<T>(1000),
                     timeout_ms),
          now_us);
    return;
  }
  // The base now: the last update carried on at its rate, for at most two update intervals
  // (then held: a base that stopped sending is not assumed to run on).
  const u32 reach_us = base_fresh_ ? math::min(hold_us_, 2 * base_interval_us_) : 0;
  const T ahead = static_cast<T>(reach_us) * static_cast<T>(1e-6);
  const Vec3<T> base = base_ + ahead * base_rate_;
  Inputs q;
  Fault<T> why = no_fault<T>();
  if (!hold_target(base, q, why)) {
    raise(why, now_us);
    return;
  }
  // Toward it within each input's full rate (the base's motion must be matched, so the model's
  // limits, not speed_pct's): a jump of the estimate becomes a short catch-up, never a step.
  const lingxtend::InputLimits<T> lim = lingxtend::input_limits(model_);
  for (usize i = 0; i < 6; ++i) {
    const T d = i < 2 ? q[i] - q_set_[i] : math::wrap_angle(q[i] - q_set_[i]);
    const T max = lim.speed[i] * dt;
    const T step = math::clamp(d, -max, max);
    q_set_[i] += step;
    qd_set_[i] = step / dt;
  }
  set_goal(q_set_);
}

template <typename T, typename H>
void LingxtendController<T, H>::control(T dt) {
  if (!lead_sampled_) lead_commands(dt, static_cast<T>(1), false);
  lead_sampled_ = false;
  for (usize i = 0; i < 2; ++i) {
    const T to_go = math::fabs(goal_[i] - q_meas_[i]);
    // The PID's feed-forward is kff v_ff with kff = 1 + kd: the drive's share is the rate
    // ahead (Latency above), the derivative's -kd v is made up with the rate now.
    const control::PidGains<T>& g = slider_pid_[i].pid().gains();
    const T v_ff = g.kff > 0 ? (qd_lead_[i] + g.kd * qd_set_[i]) / g.kff : qd_set_[i];
    const T u = slider_pid_[i].step(to_go, q_set_[i], q_meas_[i], dt, v_ff);
    cmd_[i] = ServoCommand<T>{ServoMode::Velocity, q_set_[i] + offset_[i], u, static_cast<T>(0)};
  }
  for (usize i = 2; i < 6; ++i) {
    cmd_[i] = ServoCommand<T>{ServoMode::Position, q_lead_[i] + offset_[i], qd_lead_[i],
                              static_cast<T>(0)};
  }
}

template <typename T, typename H>
void LingxtendController<T, H>::uncalibrated_commands(T dt) {
  // Where the drives stood at power-up (or at clear), in their own units: a position-mode
  // drive told to hold wherever it is measured would follow any sag.
  for (u8 i = 0; i < k_servo_axes; ++i) {
    if (!held_[i] && fb_[i].present && math::isfinite(fb_[i].position)) {
      held_[i] = true;
      hold_raw_[i] = fb_[i].position;
    }
  }
  for (usize i = 0; i < 2; ++i) {
    const T p = fb_[i].position;
    const T u = held_[i] ? slider_pid_[i].step(math::fabs(hold_raw_[i] - p), hold_raw_[i], p, dt)
                         : static_cast<T>(0);
    cmd_[i] = ServoCommand<T>{ServoMode::Velocity, hold_raw_[i], u, static_cast<T>(0)};
  }
  for (usize i = 2; i < 6; ++i) {
    // Not latched yet: velocity zero, which stands still whatever the drive's position reads.
    cmd_[i] = ServoCommand<T>{held_[i] ? ServoMode::Position : ServoMode::Velocity, hold_raw_[i],
                              static_cast<T>(0), static_cast<T>(0)};
  }
}

template <typename T, typename H>
void LingxtendController<T, H>::hold_commands() {
  // The drives are quick-stopped and hold on their own ramps and brakes; what they are sent
  // is velocity zero, which stands still whatever a drive's position reads.
  for (u8 i = 0; i < k_servo_axes; ++i) {
    const T p = math::isfinite(fb_[i].position) ? fb_[i].position : static_cast<T>(0);
    cmd_[i] = ServoCommand<T>{ServoMode::Velocity, p, static_cast<T>(0), static_cast<T>(0)};
  }
}

}  // namespace controller
}  // namespace tendril
