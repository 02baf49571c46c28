// The worm-arm controller's control cycle: WormController::step() and its parts (included by
// worm_controller.hpp; not a header to include on its own).
//
// Order within a cycle, each fault ending it with the outputs off:
//   1. time step from the timestamps (u32 differences survive the clock's wrap; a time
//      before the last step's ends the call);
//   2. encoders: plausibility of the jump, then axis and joint angles; every 10 ms the
//      endpoint by FK and the speed monitor;
//   3. the link watchdog (a controlled stop, or at once when jogging);
//   4. jogging: open-loop duty on the jogged motors; position control: the target at the
//      motion's time, IK, the axis setpoints and their rates, the PIDs;
//   5. the monitors on what is about to be applied; then the bridges;
//   6. progress: end of a motion (in position or settled), stops and holds completed.
#pragma once

#include "tendril/controller/worm_controller.hpp"

namespace tendril {
namespace controller {

template <typename T, typename Hal>
void WormController<T, Hal>::step(u32 now_us) {
  if (!begun_) return;
  const u32 dt_us = first_step_ ? period_us_ : now_us - last_us_;
  // A time before the last step's (the difference wraps past half the clock's range) is the
  // caller's mistake, not 71 minutes passing: the step is ignored rather than run with a time
  // step that would send every motion to its end at once.
  if (!first_step_ && dt_us >= 0x80000000u) return;
  first_step_ = false;
  last_us_ = now_us;
  if (dt_us == 0) return;
  uptime_us_ += dt_us;
  while (uptime_us_ >= 1000000u) {
    uptime_us_ -= 1000000u;
    ++uptime_s_;
  }
  if (dt_us != step_.dt_us) derive_step_factors(dt_us);
  const T dt = step_.dt;

  hal_.read_encoders(raw_);
  const Fault<T> jump = check_encoder_jumps(prev_raw_, raw_, step_.jump_counts);
  for (usize i = 0; i < 3; ++i) {
    if (raw_[i] != prev_raw_[i]) last_change_us_[i] = now_us;
    prev_raw_[i] = raw_[i];
  }
  const Vec3<T> before = a_meas_;
  measure();
  {
    // The speed behind the back-EMF the drive map needs: one encoder count per 1 ms cycle is
    // 0.3 rad/s (4 V of back-EMF), so it is low-passed (k_speed_filter_s).
    // At most twice the unloaded speed, as the encoder check allows: a glitch the jump check
    // catches must not leave a huge back-EMF in the filter. With w = da / dt and
    // k = dt / (tf + dt), w + k (w_in - w) = (tf w + da) / (tf + dt), 1 / (tf + dt) derived
    // with the step.
    const T tf = static_cast<T>(k_speed_filter_s);
    const T r = step_.speed_filter;
    const T cap = step_.speed_cap_rad;  // rad in this step
    for (usize i = 0; i < 3; ++i) {
      const T da = math::clamp(a_meas_[i] - before[i], -cap, cap);
      w_meas_[i] = r * (tf * w_meas_[i] + da);
    }
  }
  if (jump.raised() && state_ != protocol::State::Alarm) raise(jump);

  fk_accum_us_ += dt_us;
  if (fk_accum_us_ >= k_fk_period_us) {
    p_meas_ = worm3dof::forward(model_, q_meas_).p_m;
    if (motion_.phase() == ActiveMotion<T>::Phase::Joints)
      p_set_ = worm3dof::forward(model_, q_set_).p_m;
    // At rest with the motors off the worm gears hold the arm where it is (a motor may coast a
    // little after its last drive): that is where the next motion starts.
    if (calibrated_ && state_ == protocol::State::Idle) hold_at(Pose<T>{p_meas_, q_meas_});
    if (calibrated_ && driven_state()) {
      const T cap =
          reduce_ramp_ ? params_[ParamId::MaxSpeedMmS] / static_cast<T>(1000) : endpoint_cap_m_s();
      const Fault<T> f =
          speed_.update(p_meas_, a_meas_, static_cast<T>(fk_accum_us_) * static_cast<T>(1e-6), cap,
                        axis_speed_max_, params_[ParamId::SpeedTolPct] / static_cast<T>(100));
      if (f.raised()) raise(f);
    } else {
      speed_.reset();
    }
    fk_accum_us_ = 0;
  }
  if (state_ == protocol::State::Alarm) {
    // Nothing drives while latched: first the motors are braked until they stand still, then
    // (and every cycle after) the bridges are disabled.
    brake_to_rest(now_us, dt_us);
    return;
  }
  // A jog just ended: its motors are braked to rest the same way (Idle, not driven).
  if (brake_us_ > 0 && !driven_state()) brake_to_rest(now_us, dt_us);

  const u32 timeout_us = limits_.link_timeout_us;
  if (timeout_us > 0 && moving_state() && !stopping_ && link_.silence_us(now_us) > timeout_us) {
    const Fault<T> f =
        make_fault(Status::LinkTimeout, 0, static_cast<T>(link_.silence_us(now_us) / 1000u),
                   params_[ParamId::LinkTimeoutMs]);
    if (state_ == protocol::State::Jogging) {
      raise(f);
      return;
    }
    begin_stop(f);
    if (state_ == protocol::State::Alarm) return;
  }

  switch (state_) {
    case protocol::State::Jogging:
      jog_cycle(dt_us);
      break;
    case protocol::State::Moving:
    case protocol::State::Tracking:
    case protocol::State::Holding:
      position_cycle(dt_us, dt);
      break;
    default:
      break;
  }
}

template <typename T, typename Hal>
void WormController<T, Hal>::brake_to_rest(u32 now_us, u32 dt_us) {
  bool still = true;
  for (usize i = 0; i < 3; ++i)
    still = still && now_us - last_change_us_[i] >= k_fault_brake_still_us;
  if (brake_us_ > 0 && !still) {
    brake_us_ -= dt_us < brake_us_ ? dt_us : brake_us_;
    control::HBridgeCommand brake[3];
    for (usize i = 0; i < 3; ++i)
      brake[i] = control::HBridgeCommand{bridges_[i].pwm_top, false, true};
    hal_.write_bridges(brake);
  } else {
    brake_us_ = 0;
    hal_.outputs_off();
  }
}

template <typename T, typename Hal>
void WormController<T, Hal>::output_stage(const Vec3<T>& v, control::HBridgeCommand (&cmd)[3],
                                          Vec3<T>& applied, T (&drive)[3]) const {
  for (usize i = 0; i < 3; ++i) {
    const T emf = collision_params_.k_emf_v_s * w_meas_[i];
    const DriveCommand<T> d =
        drive_for_voltage(drive_, v[i], emf, static_cast<T>(k_zero_current_a));
    cmd[i] = bridge_command(d, bridges_[i].pwm_top, bridges_[i].reversed);
    // The voltage the command applies. Coasting (no direction, or a duty that rounded to no
    // count): the back-EMF. Below full duty the map's duty gives back the request exactly
    // (tests/controller/drive_map_test.cpp) but for its rounding to counts, under 0.03 V at
    // 800 counts (R di/dD is at most 43 V per unit duty): the request stands for it, which
    // spares the forward map's division per motor. At full duty the forward map says what
    // the saturated bridge gives.
    if (d.dir == 0 || cmd[i].duty == 0) {
      applied[i] = emf;
    } else if (d.duty < 1) {
      applied[i] = v[i];
    } else {
      const T back = static_cast<T>(cmd[i].duty) * bridges_[i].inv_top;
      applied[i] = mean_voltage(drive_, back, d.dir, emf);
    }
    drive[i] = math::min(math::fabs(v[i]) * drive_.inv_drive_v, static_cast<T>(1));
  }
}

template <typename T, typename Hal>
void WormController<T, Hal>::jog_cycle(u32 dt_us) {
  Vec3<T> v{};
  const T full = drive_.drive_v;
  for (usize i = 0; i < 3; ++i) v[i] = static_cast<T>(jog_dir_[i]) * jog_duty_[i] * full;
  control::HBridgeCommand cmd[3];
  Vec3<T> applied{};
  T duty[3];
  output_stage(v, cmd, applied, duty);
  Fault<T> f = stall_.update(duty, raw_, dt_us, stall_duty_, limits_.stall_us);
  // A jog may bring a joint back inside its range; going further out than the margin, or than
  // where it has come to if it started outside, trips.
  if (!f.raised() && calibrated_) f = check_excess();
  if (f.raised()) {
    raise(f);
    return;
  }
  volts_ = applied;
  hal_.write_bridges(cmd);
}

template <typename T, typename Hal>
bool WormController<T, Hal>::solve_target(const Vec3<T>& p) {
  worm3dof::IkOptions<T> opt = worm3dof::default_ik_options<T>();
  opt.theta1_on_axis_rad = theta1_hint_;
  const worm3dof::IkResult<T> ik = worm3dof::inverse(model_, ik_, p, opt);
  if (ik.status != Status::Ok) {
    raise(ik_fault(ik, Status::SoftLimit));
    return false;
  }
  q_set_ = ik.q;
  p_set_ = p;
  theta1_hint_ = ik.q[0];
  return true;
}

template <typename T, typename Hal>
bool WormController<T, Hal>::evaluate_target(u32 dt_us, T dt) {
  if (motion_.active()) {
    const T s = feed_.update(dt);
    // A phase starts at the first cycle that runs it, however long the command that started it
    // took (checking a motion on the Mega takes many periods): tau advances one period at most.
    const u32 adv_us = phase_fresh_ && dt_us > period_us_ ? period_us_ : dt_us;
    phase_fresh_ = false;
    const T inc = s * static_cast<T>(adv_us) + tau_frac_us_;
    const u32 whole = static_cast<u32>(inc);
    tau_us_ += whole;
    tau_frac_us_ = inc - static_cast<T>(whole);
    const T tau = tau_s();
    if (motion_.phase() == ActiveMotion<T>::Phase::Joints) {
      q_set_ = motion_.joints(model_, tau);
      return true;
    }
    return solve_target(motion_.position(tau));
  }
  if (point_mode_) {
    const T cap = math::min(params_[ParamId::SpeedMmS] / static_cast<T>(1000), endpoint_cap_m_s());
    const Vec3<T> p = pm_.update(dt, cap, params_[ParamId::PathAccelMmS2] / static_cast<T>(1000));
    return solve_target(p);
  }
  return true;  // a fixed hold
}

template <typename T, typename Hal>
void WormController<T, Hal>::position_cycle(u32 dt_us, T dt) {
  if (!evaluate_target(dt_us, dt)) return;
  a_set_ = control::worm_axis_targets(q_set_);
  const T inv_dt = step_.inv_dt;
  const Vec3<T> v = inv_dt * (a_set_ - a_set_prev_);
  alpha_set_ = inv_dt * (v - v_set_);
  v_set_ = v;
  a_set_prev_ = a_set_;

  // Feed-forward: a first-order motor needs K_e (v + tau_m alpha) for the axis to follow the
  // setpoint, and the derivative on the measurement takes kd v away; the PID's kff (about
  // K_e + kd) multiplies v_ff, so the acceleration part enters as K_e tau_m alpha / kff.
  Vec3<T> u{};
  for (usize i = 0; i < 3; ++i) {
    if (structure_ == Structure::TendrilPid) {
      u[i] = pid_[i].step(a_set_[i], a_meas_[i], dt, v[i] + ff_accel_s_[i] * alpha_set_[i]);
    } else {
      const T lim = params_.v[i * 5 + 4];
      u[i] = math::clamp(paper_[i].step(a_set_[i], a_meas_[i], dt), -lim, lim);
    }
  }
  control::HBridgeCommand cmd[3];
  Vec3<T> applied{};
  T duty[3];
  output_stage(u, cmd, applied, duty);

  Fault<T> f = check_following_error(a_set_, a_meas_, limits_.follow_err_rad);
  if (!f.raised()) f = check_excess();
  const Fault<T> stall = stall_.update(duty, raw_, dt_us, stall_duty_, limits_.stall_us);
  if (!f.raised()) f = stall;
  i16 ma[3] = {0, 0, 0};
  if (collision_params_.use_current) {
    // The sense resistor carries the current only while ENABLE is high (in the off-time it
    // returns through the diodes): the mean motor current is the reading over the duty.
    hal_.read_currents(ma);
    for (usize i = 0; i < 3; ++i) {
      const T d = static_cast<T>(cmd[i].duty) * bridges_[i].inv_top;
      const T amps = d > static_cast<T>(0.05) ? static_cast<T>(ma[i]) / d : static_cast<T>(0);
      ma[i] = static_cast<i16>(math::min(amps, static_cast<T>(32767)));
    }
  }
  const Fault<T> hit = collision_.update(applied, a_meas_, alpha_set_, ma, collision_params_, dt);
  if (!f.raised()) f = hit;
  if (f.raised()) {
    raise(f);
    return;
  }
  volts_ = applied;
  hal_.write_bridges(cmd);
  progress(dt_us);
}

template <typename T, typename Hal>
void WormController<T, Hal>::progress(u32 dt_us) {
  if (motion_.active()) {
    const bool still = !feed_.ramping() && feed_.value() == 0;
    if (stopping_) {
      if (still) finish_stop();
      return;
    }
    if (reduce_ramp_ && !feed_.ramping()) reduce_ramp_ = false;
    if (feed_hold_ && still) state_ = protocol::State::Holding;
    if (tau_s() < motion_.duration()) return;
    if (motion_.phase() == ActiveMotion<T>::Phase::Approach && feed_hold_) return;  // shape waits
    settle_us_ += dt_us;
    T worst = 0;
    for (usize i = 0; i < 3; ++i) worst = math::max(worst, math::fabs(a_set_[i] - a_meas_[i]));
    const bool in_position = worst <= limits_.in_position_rad;
    if (!in_position && settle_us_ < limits_.settle_us) return;
    if (motion_.phase() == ActiveMotion<T>::Phase::Approach) {
      if (motion_.start_shape(plan_limits()) != Status::Ok) {
        go_idle();
        return;
      }
      begin_motion_phase();
      return;
    }
    complete_motion();
    return;
  }
  if (point_mode_) {
    const bool at_rest = pm_.at_target() && norm(pm_.velocity()) == 0;
    if (stopping_) {
      if (at_rest) finish_stop();
      return;
    }
    if (!queue_.empty() && at_rest) {
      point_mode_ = false;
      start_next();
    }
    return;
  }
  // Holding without a motion: a feed hold that caught a motion's end.
  if (feed_hold_) return;
  if (!queue_.empty()) {
    start_next();
  } else {
    go_idle();
  }
}

template <typename T, typename Hal>
void WormController<T, Hal>::complete_motion() {
  usize axis = 0;
  T worst = 0;
  for (usize i = 0; i < 3; ++i) {
    const T e = a_set_[i] - a_meas_[i];
    if (math::fabs(e) > math::fabs(worst)) {
      worst = e;
      axis = i;
    }
  }
  const bool joints = motion_.phase() == ActiveMotion<T>::Phase::Joints;
  motion_.clear();
  if (joints) p_set_ = worm3dof::forward(model_, q_set_).p_m;
  push_event(protocol::EventKind::MotionComplete,
             make_fault(Status::Ok, static_cast<i8>(axis + 1), math::rad_to_deg(worst),
                        params_[ParamId::InPositionDeg]));
  if (feed_hold_) {
    state_ = protocol::State::Holding;
  } else if (!queue_.empty()) {
    start_next();
  } else {
    go_idle();
  }
}

}  // namespace controller
}  // namespace tendril
