// The worm-arm controller's commands: WormController::handle(), realtime(), status() and
// `set` (included by worm_controller.hpp; not a header to include on its own).
//
// Every refusal happens before anything changes: a refused command leaves the state, the
// queue and the outputs as they were. docs/controller.md tabulates each command per state.
#pragma once

#include "tendril/controller/worm_controller.hpp"

namespace tendril {
namespace controller {

template <typename T, typename Hal>
typename WormController<T, Hal>::Reply WormController<T, Hal>::motion_gate() const {
  if (state_ == protocol::State::Alarm) {
    return refuse(Status::AlarmLatched, 0, static_cast<T>(status_code(fault_.status)), 0);
  }
  if (!calibrated_) return refuse(Status::NotCalibrated);
  if (state_ == protocol::State::Jogging || stopping_) {
    return refuse(Status::NotAllowed, 0, static_cast<T>(static_cast<u8>(state_)), 0);
  }
  return ok();
}

template <typename T, typename Hal>
typename WormController<T, Hal>::Reply WormController<T, Hal>::queue_motion(
    const protocol::Request<T>& r) {
  const Reply gate = motion_gate();
  if (gate.status != Status::Ok) return gate;
  MotionEntry<T> e{};
  if (r.verb == protocol::Verb::Run) {
    if (r.selector > static_cast<u8>(protocol::RunShape::Square)) {
      return refuse(Status::InvalidArgument, 0, static_cast<T>(r.selector), static_cast<T>(3));
    }
    e.kind = MotionKind::Run;
    e.shape = static_cast<protocol::RunShape>(r.selector);
    e.speed = math::min(params_[ParamId::SpeedMmS] / static_cast<T>(1000), endpoint_cap_m_s());
  } else {
    if (r.argc < 3) return refuse(Status::InvalidArgument, static_cast<i8>(r.argc + 1), 0, 0);
    for (usize i = 0; i < 3; ++i) {
      if (!math::isfinite(r.arg[i]))
        return refuse(Status::InvalidArgument, static_cast<i8>(i + 1), r.arg[i], 0);
    }
    const bool line = r.verb == protocol::Verb::Move;
    T speed = r.argc >= 4 ? r.arg[3] : params_[line ? ParamId::SpeedMmS : ParamId::JointSpeedDegS];
    if (!(speed > 0) || !math::isfinite(speed)) return refuse(Status::InvalidArgument, 4, speed, 0);
    if (line) {
      e.kind = MotionKind::Line;
      for (usize i = 0; i < 3; ++i) e.target[i] = r.arg[i] / static_cast<T>(1000);
      e.speed = math::min(speed / static_cast<T>(1000), endpoint_cap_m_s());
    } else {
      e.kind = MotionKind::Joints;
      for (usize i = 0; i < 3; ++i) e.target[i] = deg(r.arg[i]);
      e.speed = deg(speed);
    }
  }
  // The check takes long on the Mega, which runs the control cycles due meanwhile
  // (run_due_cycles()): a motion under way goes on, and may end, fault or be stopped. What the
  // check assumed is looked at again after it: the gate, the queue's room, and the start,
  // which is checked again if it moved (the arm came to rest elsewhere, a stop).
  const auto cycles = [this] { hal_.run_due_cycles(); };
  Pose<T> end;
  const Reply full = refuse(Status::QueueFull, 0, static_cast<T>(k_queue_capacity),
                            static_cast<T>(k_queue_capacity));
  for (u8 attempt = 0;; ++attempt) {
    if (queue_.full()) return full;
    const Pose<T> from = plan_end_;
    const Fault<T> f = check_entry(model_, soft_, e, from, plan_limits(), end, cycles);
    const Reply again = motion_gate();
    if (again.status != Status::Ok) return again;
    if (queue_.full()) return full;
    if (f.raised()) return refuse(f);
    if (same_start(from, plan_end_)) break;
    if (attempt == k_start_rechecks) {
      // Still moving after so many checks (an arm that does not come to rest): refused, the
      // detail is how far the start moved during the last one (mm).
      return refuse(Status::NotAllowed, 0,
                    norm(plan_end_.p_m - from.p_m) * static_cast<T>(1000), static_cast<T>(0));
    }
  }
  queue_.push(e);
  plan_end_ = end;
  if (state_ == protocol::State::Idle) start_next();
  return ok();
}

template <typename T, typename Hal>
void WormController<T, Hal>::end_jog() {
  for (usize i = 0; i < 3; ++i) jog_dir_[i] = 0;
  hal_.outputs_off();
  if (calibrated_) hold_at(measured_pose());
  go_idle();
  // The rotors would coast on (about 10 deg at the joint after a fast jog): the next cycles
  // brake them to rest, as after a fault (step()).
  brake_us_ = k_fault_brake_max_us;
}

template <typename T, typename Hal>
typename WormController<T, Hal>::Reply WormController<T, Hal>::handle(const protocol::Request<T>& r,
                                                                      u32 now_us) {
  link_.feed(now_us);
  const bool alarm = state_ == protocol::State::Alarm;
  const Reply latched =
      refuse(Status::AlarmLatched, 0, static_cast<T>(status_code(fault_.status)), 0);
  switch (r.verb) {
    case protocol::Verb::Help:
    case protocol::Verb::Info:
    case protocol::Verb::Params:
    case protocol::Verb::Status:
    case protocol::Verb::Report:
      return ok();
    case protocol::Verb::Get: {
      ParamId id;
      return find_param_id(r.name, id) ? ok() : refuse(Status::UnknownParameter);
    }
    case protocol::Verb::Set:
      return set_param(r);

    case protocol::Verb::Calibrate: {
      if (alarm) return latched;
      if (state_ != protocol::State::Idle && state_ != protocol::State::Uncalibrated) {
        return refuse(Status::NotAllowed, 0, static_cast<T>(static_cast<u8>(state_)), 0);
      }
      for (usize i = 0; i < 3; ++i) {
        const u32 since = now_us - last_change_us_[i];
        if (since < k_still_us) {
          return refuse(Status::NotAllowed, static_cast<i8>(i + 1), static_cast<T>(since / 1000u),
                        static_cast<T>(k_still_us / 1000u));
        }
      }
      hal_.read_encoders(raw_);
      for (usize i = 0; i < 3; ++i) {
        offset_[i] = raw_[i];
        prev_raw_[i] = raw_[i];
      }
      measure();
      p_meas_ = worm3dof::forward(model_, q_meas_).p_m;
      calibrated_ = true;
      hold_at(canonical_pose());
      state_ = protocol::State::Idle;
      return ok();
    }

    case protocol::Verb::Jog: {
      if (alarm) return latched;
      if (state_ != protocol::State::Idle && state_ != protocol::State::Uncalibrated &&
          state_ != protocol::State::Jogging) {
        return refuse(Status::NotAllowed, 0, static_cast<T>(static_cast<u8>(state_)), 0);
      }
      if (r.selector < 1 || r.selector > 3) {
        return refuse(Status::InvalidArgument, 0, static_cast<T>(r.selector), static_cast<T>(3));
      }
      const usize m = static_cast<usize>(r.selector - 1);
      if (r.direction == 0) {
        jog_dir_[m] = 0;
        if (state_ == protocol::State::Jogging && jog_dir_[0] == 0 && jog_dir_[1] == 0 &&
            jog_dir_[2] == 0) {
          end_jog();
        }
        return ok();
      }
      const T duty = r.argc >= 1 ? r.arg[0] : params_[ParamId::JogDutyPct];
      if (!(duty > 0) || !(duty <= 100)) {
        return refuse(Status::InvalidArgument, static_cast<i8>(m + 1), duty, static_cast<T>(100));
      }
      // A joint past its soft range may only be jogged back toward it.
      for (usize j = 0; j < 4 && calibrated_; ++j) {
        const i8 turn = static_cast<i8>(worm3dof::joint_sign_of_axis(j, m) * r.direction);
        const worm3dof::Range<T>& rg = limits_.soft.range[j];
        if ((turn > 0 && q_meas_[j] > rg.max) || (turn < 0 && q_meas_[j] < rg.min)) {
          return refuse(Status::SoftLimit, static_cast<i8>(j + 1), math::rad_to_deg(q_meas_[j]),
                        math::rad_to_deg(turn > 0 ? rg.max : rg.min));
        }
      }
      if (state_ != protocol::State::Jogging) {
        brake_us_ = 0;  // a jog's braking ends when the next jog starts
        stall_.reset(raw_);
        speed_.reset();
        w_meas_ = Vec3<T>{};  // from rest
        set_excess_allowance();
        state_ = protocol::State::Jogging;
      }
      jog_dir_[m] = r.direction > 0 ? 1 : -1;
      jog_duty_[m] = duty / static_cast<T>(100);
      return ok();
    }

    case protocol::Verb::Move:
    case protocol::Verb::Joints:
    case protocol::Verb::Run:
      return queue_motion(r);

    case protocol::Verb::Point: {
      const Reply gate = motion_gate();
      if (gate.status != Status::Ok) return gate;
      if (state_ != protocol::State::Idle && !(state_ == protocol::State::Holding && point_mode_)) {
        return refuse(Status::NotAllowed, 0, static_cast<T>(static_cast<u8>(state_)), 0);
      }
      if (!queue_.empty()) return refuse(Status::NotAllowed, 0, static_cast<T>(queue_.size()), 0);
      if (r.selector > 2)
        return refuse(Status::InvalidArgument, 0, static_cast<T>(r.selector), static_cast<T>(2));
      if (r.argc < 1 || !math::isfinite(r.arg[0]))
        return refuse(Status::InvalidArgument, 1, r.argc >= 1 ? r.arg[0] : 0, 0);
      if (!point_mode_) pm_.reset(p_set_);
      const worm3dof::IkResult<T> ik =
          worm3dof::point_mode_step(soft_, pm_, r.selector, r.arg[0] / static_cast<T>(1000));
      if (ik.status != Status::Ok) return refuse(ik_fault(ik, ik.status));
      plan_end_ = Pose<T>{pm_.target(), ik.q};
      if (!point_mode_) {
        point_mode_ = true;
        state_ = protocol::State::Holding;
        enter_position_control();
      }
      return ok();
    }

    case protocol::Verb::Stop:
      if (state_ == protocol::State::Jogging) {
        end_jog();
      } else if (driven_state()) {
        if (!stopping_) begin_stop(no_fault<T>());
      }
      return ok();

    case protocol::Verb::Gripper: {
      if (alarm) return latched;
      hal_.write_gripper_us(gripper_.command(r.selector == 0, params_));
      return ok();
    }

    case protocol::Verb::Clear: {
      if (!alarm) return ok();
      const Status was = fault_.status;
      if (was == Status::EncoderImplausible) calibrated_ = false;
      if (was == Status::ParamsCorrupt || was == Status::ParamsVersion) store_params(hal_, params_);
      fault_ = no_fault<T>();
      measure();
      p_meas_ = worm3dof::forward(model_, q_meas_).p_m;
      hold_at(calibrated_ ? measured_pose() : canonical_pose());
      go_idle();
      return ok();
    }

    case protocol::Verb::Estop:
      raise(make_fault(Status::EmergencyStop, 0, static_cast<T>(0), static_cast<T>(0)));
      return ok();

    case protocol::Verb::Reduced: {
      reduced_ = r.selector != 0;
      if (reduced_ && motion_.active()) {
        const T cap = endpoint_cap_m_s();
        const T peak = motion_.peak_endpoint_m_s();
        if (peak > cap) {
          s_max_ = math::min(s_max_, cap / peak);
          if (!feed_hold_ && !stopping_ && feed_.value() > s_max_) {
            reduce_ramp_ = true;
            ramp_speed_to(s_max_);
          }
        }
      }
      return ok();
    }
  }
  return refuse(Status::UnknownCommand);
}

template <typename T, typename Hal>
void WormController<T, Hal>::realtime(protocol::Realtime b, u32 now_us) {
  link_.feed(now_us);
  switch (b) {
    case protocol::Realtime::StatusQuery:
      return;
    case protocol::Realtime::FeedHold:
      if (state_ == protocol::State::Jogging) {
        end_jog();
      } else if ((state_ == protocol::State::Moving || state_ == protocol::State::Tracking) &&
                 motion_.active() && !feed_hold_ && !stopping_) {
        feed_hold_ = true;
        reduce_ramp_ = false;
        ramp_speed_to(static_cast<T>(0));
      } else if (state_ == protocol::State::Holding && point_mode_) {
        pm_.stop(params_[ParamId::PathAccelMmS2] / static_cast<T>(1000));
      }
      return;
    case protocol::Realtime::Resume:
      if (!feed_hold_ || stopping_) return;
      feed_hold_ = false;
      if (motion_.active()) {
        ramp_speed_to(s_max_);
        state_ = motion_.tracking() ? protocol::State::Tracking : protocol::State::Moving;
      } else if (!queue_.empty()) {
        start_next();
      } else {
        go_idle();
      }
      return;
    case protocol::Realtime::EmergencyStop:
      raise(make_fault(Status::EmergencyStop, 0, static_cast<T>(0), static_cast<T>(0)));
      return;
  }
}

template <typename T, typename Hal>
typename WormController<T, Hal>::Reply WormController<T, Hal>::set_param(
    const protocol::Request<T>& r) {
  ParamId id;
  if (!find_param_id(r.name, id)) return refuse(Status::UnknownParameter);
  if (r.argc < 1) return refuse(Status::InvalidArgument);
  const T value = r.arg[0];
  if ((param_desc(id).flags & k_param_any_state) == 0 && (driven_state() || !queue_.empty())) {
    return refuse(Status::NotAllowed, 0, value, 0);
  }
  const ParamCheck<T> c = check_param(id, value, params_, model_);
  if (!c.ok) return refuse(Status::InvalidArgument, 0, value, c.limit);
  const T old = params_[id];
  params_[id] = clamp_param(id, value, model_);
  if (!store_params(hal_, params_)) {
    params_[id] = old;
    return refuse(Status::ParamsCorrupt, 0, value, 0);
  }
  apply_params();
  return ok();
}

template <typename T, typename Hal>
protocol::StatusReport<T> WormController<T, Hal>::status() const {
  protocol::StatusReport<T> s{};
  s.state = state_;
  s.fault = fault_.status;
  s.fault_detail = fault_.detail;
  s.calibrated = calibrated_;
  s.reduced_speed = reduced_;
  s.gripper_closed = gripper_.closed();
  s.feed_hold = feed_hold_;
  s.queued = static_cast<u8>(queue_.size());
  const T mm = static_cast<T>(1000);
  for (usize i = 0; i < 3; ++i) {
    s.joints_deg[i] = math::rad_to_deg(q_meas_[i]);
    s.position_mm[i] = p_meas_[i] * mm;
    s.target_joints_deg[i] = math::rad_to_deg(q_set_[i]);
    s.target_mm[i] = p_set_[i] * mm;
  }
  s.time_s = static_cast<T>(uptime_s_) + static_cast<T>(uptime_us_) * static_cast<T>(1e-6);
  return s;
}

}  // namespace controller
}  // namespace tendril
