// The worm-drive arm's controller: state machine, motion execution, safety monitors and
// parameters, the same code on the ATmega2560 (float, 1 kHz) and on the PC (double or float)
// against a simulated plant.
//
// One control cycle (step) is the paper's poll loop (section 7.7), made explicit:
//
//   encoders -> drive-axis angles -> joint angles            (worm_axis_measurements, ...)
//   active target at the motion's time tau                   (line, joint move, stored shape,
//        -> IK -> drive-axis setpoints                        point mode, hold)
//   three PIDs (velocity feed-forward) or the paper's PD     (pid.hpp, paper_pid.hpp)
//   monitors -> bridge commands -> HAL                       (monitors.hpp, hbridge.hpp)
//
// States (protocol::State) and what moves them, in short (docs/controller.md has the table of
// every command in every state):
//
//   power-up --> Uncalibrated --calibrate--> Idle <----------------------------+
//                   |  ^                      |  ^                              |
//                  jog |                  move/joints/run  motion complete,     |
//                   v  | jog 0/stop           v  | stop         queue empty     |
//                 Jogging              Moving / Tracking --'!'--> Holding --'~'-+
//                                          point x|y|z STEP  ----> Holding (point mode)
//   any fault, estop -----> Alarm (outputs off, latched) --clear--> Idle or Uncalibrated
//
// The HAL is a template parameter (hal.hpp): no virtual calls. Nothing is allocated; the
// object holds the motion queue, one running trajectory and the parameters. Time comes in as
// a microsecond timestamp that may wrap (u32 arithmetic gives the differences).
#pragma once

#include "tendril/arms/worm3dof.hpp"
#include "tendril/arms/worm3dof_drive.hpp"
#include "tendril/arms/worm3dof_model.hpp"
#include "tendril/arms/worm3dof_trajectory.hpp"
#include "tendril/control/hbridge.hpp"
#include "tendril/control/paper_pid.hpp"
#include "tendril/control/pid.hpp"
#include "tendril/control/worm_drive_output.hpp"
#include "tendril/controller/active_motion.hpp"
#include "tendril/controller/drive_map.hpp"
#include "tendril/controller/gripper.hpp"
#include "tendril/controller/hal.hpp"
#include "tendril/controller/monitors.hpp"
#include "tendril/controller/param_store.hpp"
#include "tendril/controller/params.hpp"
#include "tendril/controller/ring.hpp"
#include "tendril/motion/point_mode.hpp"
#include "tendril/protocol/messages.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace controller {

// Which controller closes the loop on the drive axes (parameter `controller`).
enum class Structure : u8 {
  TendrilPid = 0,  // PID with derivative on the measurement, anti-windup, velocity feed-forward
  PaperPd = 1,     // section 7.9's PD (derivative on the error, no feed-forward), clamped
};

constexpr usize k_queue_capacity = 8;
constexpr usize k_event_capacity = 4;
// A motor whose count has not changed for this long counts as standing still (calibrate).
constexpr u32 k_still_us = 100000;
// The measured endpoint (FK) and the speed monitor are updated about this often.
constexpr u32 k_fk_period_us = 10000;
// Time constant of the measured axis speeds behind the drive map's back-EMF (s).
constexpr float k_speed_filter_s = 0.003f;

// A motion's start is taken as unchanged while no joint moved by more than this (rad; under
// a fifth of an encoder count: 12 320 counts a gearmotor turn, before the belts) during its
// check; it is checked again otherwise, at most this many times.
constexpr float k_same_start_rad = 1e-4f;
constexpr u8 k_start_rechecks = 3;
// A drive request within this current of zero coasts (A): the worm gears hold the arm.
constexpr float k_zero_current_a = 0.002f;
// After a fault, and when a jog ends, the motors are braked (shorted through the bridge) until
// every encoder has been still this long, at most k_fault_brake_max_us, then the bridges are
// disabled: a coasting rotor carries its joint on by up to 23 deg (docs/simulation.md, "Brake
// against coast").
constexpr u32 k_fault_brake_still_us = 20000;
constexpr u32 k_fault_brake_max_us = 300000;

// The thresholds a cycle compares with, in the cycle's units, from the parameters (protocol
// units) and the soft ranges: derived once per parameter change.
template <typename T>
struct CycleLimits {
  SoftBounds<T> soft;      // the soft ranges and where the soft-limit monitor trips (rad)
  T follow_err_rad;        // the following-error limit (rad)
  T in_position_rad;       // a motion's end: every axis within this (rad)
  u32 stall_us;            // the stall monitor's time limit (us)
  u32 settle_us;           // the longest settling at a motion's end (us)
  u32 link_timeout_us;     // the link watchdog's timeout (us); 0 = off
};

template <typename T>
inline CycleLimits<T> make_cycle_limits(const Params<T>& p, const worm3dof::Model<T>& soft) {
  CycleLimits<T> l{};
  l.soft = make_soft_bounds(soft, math::deg_to_rad(p[ParamId::SoftMarginDeg]));
  l.follow_err_rad = math::deg_to_rad(p[ParamId::FollowErrDeg]);
  l.in_position_rad = math::deg_to_rad(p[ParamId::InPositionDeg]);
  l.stall_us = static_cast<u32>(p[ParamId::StallMs]) * 1000u;
  l.settle_us = static_cast<u32>(p[ParamId::SettleMs]) * 1000u;
  l.link_timeout_us = static_cast<u32>(p[ParamId::LinkTimeoutMs]) * 1000u;
  return l;
}

template <typename T, typename Hal>
class WormController {
 public:
  explicit WormController(Hal& hal, const worm3dof::Model<T>& model = worm3dof::default_model<T>())
      : hal_(hal),
        model_(model),
        soft_(model),
        params_(default_params(model)),
        paper_{control::PaperPid<T>(0, 0, 0), control::PaperPid<T>(0, 0, 0),
               control::PaperPid<T>(0, 0, 0)} {
    apply_params();
    hold_at(canonical_pose());
  }

  // Power-up: outputs off first, then the stored parameters (defaults and the ParamsCorrupt or
  // ParamsVersion alarm if the image is bad), then a Boot event. The arm is Uncalibrated.
  void begin(u32 now_us) {
    hal_.outputs_off();
    hal_.write_gripper_us(0);
    const LoadResult<T> r = load_params(hal_, model_, params_);
    apply_params();
    hal_.read_encoders(raw_);
    for (usize i = 0; i < 3; ++i) {
      prev_raw_[i] = raw_[i];
      offset_[i] = raw_[i];
      last_change_us_[i] = now_us - k_still_us;  // at rest until a count says otherwise
    }
    measure();
    hold_at(canonical_pose());
    state_ = protocol::State::Uncalibrated;
    calibrated_ = false;
    brake_us_ = 0;
    last_us_ = now_us;
    first_step_ = true;
    begun_ = true;
    link_.feed(now_us);
    Fault<T> boot = no_fault<T>();
    if (r.outcome == LoadOutcome::Version) {
      boot = make_fault(Status::ParamsVersion, 0, static_cast<T>(r.stored_version),
                        static_cast<T>(k_param_version));
    } else if (r.outcome == LoadOutcome::Corrupt) {
      boot = make_fault(Status::ParamsCorrupt, 0, static_cast<T>(r.index),
                        static_cast<T>(k_param_count));
    }
    push_event(protocol::EventKind::Boot, boot);
    if (boot.raised()) raise(boot);
  }

  // One control cycle at now_us (call every loop_period_us()). A now_us before the last
  // step's is ignored.
  void step(u32 now_us);

  u32 loop_period_us() const { return period_us_; }

  // One request from the host (protocol units); the reply says whether it was accepted.
  protocol::Reply<T> handle(const protocol::Request<T>& r, u32 now_us);

  // A real-time byte: status query, feed hold, resume, emergency stop.
  void realtime(protocol::Realtime b, u32 now_us);

  // Anything at all from the host (keeps the link watchdog fed).
  void link_activity(u32 now_us) { link_.feed(now_us); }

  protocol::StatusReport<T> status() const;

  // Pops the oldest pending event; false when there is none.
  bool poll_event(protocol::Event<T>& e) { return events_.pop(e); }

  usize param_count() const { return k_param_count; }
  protocol::ParamInfo<T> param(usize i) const {
    const ParamId id = static_cast<ParamId>(i < k_param_count ? i : 0);
    const ParamBounds<T> b = param_bounds(id, model_);
    return protocol::ParamInfo<T>{param_desc(id).name, param_desc(id).unit, params_[id], b.min,
                                  b.max};
  }
  bool find_param(const char* name, protocol::ParamInfo<T>& out) const {
    ParamId id;
    if (!find_param_id(name, id)) return false;
    out = param(static_cast<usize>(id));
    return true;
  }
  const char* arm_name() const { return "worm3dof"; }
  const char* version() const { return "0.1.0"; }
  T loop_hz() const { return params_[ParamId::LoopHz]; }

  // Inspection, for tests, experiments and logs.
  protocol::State state() const { return state_; }
  const Fault<T>& fault() const { return fault_; }
  bool calibrated() const { return calibrated_; }
  const Params<T>& params() const { return params_; }
  const Vec3<T>& axis_setpoint_rad() const { return a_set_; }
  const Vec3<T>& axis_measured_rad() const { return a_meas_; }
  const Vec3<T>& motor_voltage_v() const { return volts_; }
  const Vec3<T>& endpoint_target_m() const { return p_set_; }
  T collision_residual_v(usize i) const { return collision_.residual_v(i); }
  T speed_scale() const { return feed_.value(); }
  usize queued() const { return queue_.size(); }

 private:
  using Joints = worm3dof::Joints<T>;
  using Reply = protocol::Reply<T>;

  static Reply ok() { return Reply{Status::Ok, protocol::Detail<T>{0, 0, 0}}; }
  static Reply refuse(Status s, i8 index = 0, T value = 0, T limit = 0) {
    return Reply{s, protocol::Detail<T>{index, value, limit}};
  }
  static Reply refuse(const Fault<T>& f) { return Reply{f.status, f.detail}; }

  static T deg(T x) { return math::deg_to_rad(x); }
  static T ms(T x) { return x / static_cast<T>(1000); }

  // ---- parameters -------------------------------------------------------------------------

  // Derives every SI quantity the loop uses from params_.
  void apply_params() {
    const Params<T>& p = params_;
    const T per_deg = static_cast<T>(180) / math::pi<T>();  // V/deg -> V/rad
    for (usize i = 0; i < 3; ++i) {
      const usize b = i * 5;
      const T lim = p.v[b + 4];
      control::PidGains<T> g{p.v[b + 0] * per_deg,
                             p.v[b + 1] * per_deg,
                             p.v[b + 2] * per_deg,
                             ms(p[ParamId::PidTfMs]),
                             -lim,
                             lim,
                             static_cast<T>(0),
                             static_cast<T>(0),
                             p.v[b + 3] * per_deg,
                             false};
      pid_[i].set_gains(g);
    }
    structure_ =
        p[ParamId::Structure] > static_cast<T>(0.5) ? Structure::PaperPd : Structure::TendrilPid;
    const T hz = p[ParamId::LoopHz];
    period_us_ = static_cast<u32>(static_cast<T>(1000000) / hz + static_cast<T>(0.5));
    for (usize j = 0; j < 3; ++j) {
      soft_.joint_rad[j].min = deg(p.v[static_cast<usize>(ParamId::J1MinDeg) + 2 * j]);
      soft_.joint_rad[j].max = deg(p.v[static_cast<usize>(ParamId::J1MinDeg) + 2 * j + 1]);
    }
    for (usize i = 0; i < 3; ++i) {
      const control::HBridgeParams<T> b = control::l298n_worm_arm_params<T>();
      bridges_[i] = Channel{b.pwm_top, b.reversed,
                            b.pwm_top > 0 ? static_cast<T>(1) / static_cast<T>(b.pwm_top)
                                          : static_cast<T>(0)};
    }
    drive_ = make_drive_map(l298n_fast_decay(model_.drive.supply_v, p[ParamId::MotorROhm]));
    collision_params_ = CollisionParams<T>{p[ParamId::CollisionV],
                                           ms(p[ParamId::CollisionMs]),
                                           control::worm_velocity_feedforward_v_s_per_rad(model_),
                                           ms(p[ParamId::MotorTauMs]),
                                           p[ParamId::CurrentSense] > static_cast<T>(0.5),
                                           p[ParamId::MotorROhm]};
    derive_cycle_constants();
  }

  // What the cycle would otherwise divide for, from the model and the parameters: the
  // soft-float divide costs some 500 MCU cycles on the Mega, a multiply 150.
  void derive_cycle_constants() {
    const Params<T>& p = params_;
    const T one = static_cast<T>(1);
    a_canon_rad_ = control::worm_axis_targets(worm3dof::complete(
        model_, model_.canonical_rad[0], model_.canonical_rad[1], model_.canonical_rad[2]));
    rad_per_count_ = worm3dof::axis_angle_from_counts(model_, 1);
    // The encoder check's bound is linear in the time step: base + per_s dt.
    jump_counts_base_ = max_plausible_counts(model_, static_cast<T>(0));
    jump_counts_per_s_ = max_plausible_counts(model_, one) - jump_counts_base_;
    axis_speed_max_ = worm3dof::max_axis_speed_rad_s(model_);
    ik_ = worm3dof::make_ik_plan(model_);
    for (usize i = 0; i < 3; ++i) {
      // The acceleration part of the feed-forward, K_e tau_m alpha, enters as c alpha with
      // c = K_e tau_m / kff (position_cycle()).
      const T kff = pid_[i].gains().kff;
      ff_accel_s_[i] = kff > 0 ? collision_params_.k_emf_v_s * collision_params_.tau_s / kff
                               : static_cast<T>(0);
    }
    stall_duty_ = p[ParamId::StallDutyPct] / static_cast<T>(100);
    limits_ = make_cycle_limits(p, soft_);
    step_.dt_us = 0;  // the time step's factors are derived again at the next cycle
  }

  // The factors of a time step of dt_us, derived when the step changes (a fixed-rate loop
  // derives them once).
  void derive_step_factors(u32 dt_us) {
    StepFactors& f = step_;
    f.dt_us = dt_us;
    f.dt = static_cast<T>(dt_us) * static_cast<T>(1e-6);
    f.inv_dt = static_cast<T>(1) / f.dt;
    f.speed_filter = static_cast<T>(1) / (static_cast<T>(k_speed_filter_s) + f.dt);
    f.speed_cap_rad = 2 * axis_speed_max_ * f.dt;
    f.jump_counts = jump_counts_base_ + jump_counts_per_s_ * f.dt;
  }

  PlanLimits<T> plan_limits() const {
    PlanLimits<T> l{};
    const T v = worm3dof::max_axis_speed_rad_s(model_);
    for (usize i = 0; i < 3; ++i) {
      l.axis.speed[i] = v;
      l.axis.accel[i] = deg(params_[ParamId::AxisAccelDegS2]);
      l.axis.jerk[i] = deg(params_[ParamId::AxisJerkDegS3]);
    }
    l.path_accel = params_[ParamId::PathAccelMmS2] / static_cast<T>(1000);
    l.path_jerk = params_[ParamId::PathJerkMmS3] / static_cast<T>(1000);
    l.endpoint_speed = endpoint_cap_m_s();
    return l;
  }

  // The endpoint speed limit now (m/s): reduced mode's or the maximum.
  T endpoint_cap_m_s() const {
    const T max = params_[ParamId::MaxSpeedMmS];
    const T cap = reduced_ ? math::min(max, params_[ParamId::ReducedSpeedMmS]) : max;
    return cap / static_cast<T>(1000);
  }

  Reply set_param(const protocol::Request<T>& r);

  // ---- state helpers ----------------------------------------------------------------------

  Pose<T> canonical_pose() const {
    const Joints q = worm3dof::complete(model_, model_.canonical_rad[0], model_.canonical_rad[1],
                                        model_.canonical_rad[2]);
    return Pose<T>{worm3dof::forward(model_, q).p_m, q};
  }

  // Whether a motion checked from `a` may start from `b`: the two differ by less than the
  // encoders resolve (the arm held still, or the end of the motion before, as planned and as
  // reached by IK).
  static bool same_start(const Pose<T>& a, const Pose<T>& b) {
    for (usize i = 0; i < 4; ++i) {
      if (math::fabs(a.q[i] - b.q[i]) > static_cast<T>(k_same_start_rad)) return false;
    }
    return true;
  }

  Pose<T> measured_pose() const { return Pose<T>{worm3dof::forward(model_, q_meas_).p_m, q_meas_}; }

  // Makes `pose` the target of the position controllers and the start of the next motion.
  void hold_at(const Pose<T>& pose) {
    q_set_ = pose.q;
    p_set_ = pose.p_m;
    a_set_ = control::worm_axis_targets(q_set_);
    a_set_prev_ = a_set_;
    v_set_ = Vec3<T>{};
    alpha_set_ = Vec3<T>{};
    plan_end_ = pose;
    theta1_hint_ = pose.q[0];
  }

  bool moving_state() const {
    return state_ == protocol::State::Moving || state_ == protocol::State::Tracking ||
           state_ == protocol::State::Jogging;
  }
  bool driven_state() const { return moving_state() || state_ == protocol::State::Holding; }

  void push_event(protocol::EventKind k, const Fault<T>& f) {
    events_.push_overwrite(protocol::Event<T>{k, f.status, f.detail});
  }

  // Every fault path: outputs off at once, motion dropped, the alarm latched and announced.
  void raise(const Fault<T>& f) {
    hal_.outputs_off();
    volts_ = Vec3<T>{};
    brake_us_ = k_fault_brake_max_us;  // the next cycles brake the motors to rest
    if (state_ == protocol::State::Alarm && fault_.status == Status::EmergencyStop &&
        f.status != Status::EmergencyStop) {
      return;  // the estop stays the latched reason
    }
    drop_motion();
    state_ = protocol::State::Alarm;
    fault_ = f;
    push_event(protocol::EventKind::AlarmRaised, f);
  }

  void drop_motion() {
    motion_.clear();
    queue_.clear();
    point_mode_ = false;
    feed_hold_ = false;
    stopping_ = false;
    reduce_ramp_ = false;
    pending_ = no_fault<T>();
    for (usize i = 0; i < 3; ++i) jog_dir_[i] = 0;
  }

  // Outputs off, nothing running: Idle (or Uncalibrated), holding the last target as the
  // start of the next motion.
  void go_idle() {
    hal_.outputs_off();
    brake_us_ = 0;
    volts_ = Vec3<T>{};
    drop_motion();
    state_ = calibrated_ ? protocol::State::Idle : protocol::State::Uncalibrated;
    plan_end_ = Pose<T>{p_set_, q_set_};
  }

  // How far each joint is outside its soft range now (rad; negative inside).
  T excess(usize j) const {
    const worm3dof::Range<T>& r = limits_.soft.range[j];
    return q_meas_[j] < r.min ? r.min - q_meas_[j] : q_meas_[j] - r.max;
  }
  // The allowances from where the joints stand: the margin, or 0.2 deg beyond an excess.
  void set_excess_allowance() {
    const T margin = deg(params_[ParamId::SoftMarginDeg]);
    for (usize j = 0; j < 4; ++j) {
      excess_allow_[j] = math::max(excess(j) + deg(static_cast<T>(0.2)), margin);
    }
  }
  // SoftLimit: the first joint beyond its allowance; a joint coming back keeps what it gained.
  Fault<T> check_excess() {
    const T margin = deg(params_[ParamId::SoftMarginDeg]);
    for (usize j = 0; j < 4; ++j) {
      const T e = excess(j);
      if (e > excess_allow_[j] || !math::isfinite(q_meas_[j])) {
        const worm3dof::Range<T>& r = limits_.soft.range[j];
        return make_fault(Status::SoftLimit, static_cast<i8>(j + 1), math::rad_to_deg(q_meas_[j]),
                          math::rad_to_deg(q_meas_[j] < r.min ? r.min : r.max));
      }
      const T gained = math::min(excess_allow_[j], e + deg(static_cast<T>(0.2)));
      excess_allow_[j] = math::max(gained, margin);
    }
    return no_fault<T>();
  }

  // Position control starts from rest at the present target: no bump, no history.
  void enter_position_control() {
    set_excess_allowance();
    for (usize i = 0; i < 3; ++i) {
      pid_[i].reset();
      const usize b = i * 5;
      paper_[i] = control::PaperPid<T>(params_.v[b] * (static_cast<T>(180) / math::pi<T>()),
                                       static_cast<T>(0),
                                       params_.v[b + 2] * (static_cast<T>(180) / math::pi<T>()));
    }
    a_set_prev_ = a_set_;
    v_set_ = Vec3<T>{};
    alpha_set_ = Vec3<T>{};
    w_meas_ = Vec3<T>{};  // from rest
    brake_us_ = 0;        // a jog's braking ends: position control holds from here
    collision_.reset(a_meas_);
    stall_.reset(raw_);
    speed_.reset();
  }

  // Starts the next queued motion from the present target (the queue must not be empty).
  void start_next() {
    MotionEntry<T> e;
    queue_.pop(e);
    const bool was_driven = driven_state();
    const Status s = motion_.start(model_, e, Pose<T>{p_set_, q_set_}, plan_limits());
    if (s != Status::Ok) {
      push_event(protocol::EventKind::MotionComplete,
                 make_fault(s, 0, static_cast<T>(0), static_cast<T>(0)));
      go_idle();
      return;
    }
    begin_motion_phase();
    if (!was_driven) enter_position_control();
  }

  void begin_motion_phase() {
    tau_us_ = 0;
    tau_frac_us_ = 0;
    phase_fresh_ = true;
    settle_us_ = 0;
    feed_.set(static_cast<T>(1));
    s_max_ = 1;
    reduce_ramp_ = false;
    state_ = motion_.tracking() ? protocol::State::Tracking : protocol::State::Moving;
  }

  T tau_s() const {
    return static_cast<T>(tau_us_) * static_cast<T>(1e-6) + tau_frac_us_ * static_cast<T>(1e-6);
  }

  // The running motion's nominal (s = 1) axis rates and endpoint speed at its present time.
  void nominal_rates(Vec3<T>& axis_rate, T& path_speed) {
    const T tau = tau_s();
    if (motion_.phase() == ActiveMotion<T>::Phase::Joints) {
      axis_rate = motion_.joint_axis_rates(tau);
      path_speed = motion_.peak_endpoint_m_s();
      return;
    }
    const T h = static_cast<T>(0.002);
    const Vec3<T> p0 = motion_.position(tau), p1 = motion_.position(tau + h);
    path_speed = norm(p1 - p0) / h;
    const worm3dof::IkResult<T> a = worm3dof::inverse(model_, ik_, p0),
                                b = worm3dof::inverse(model_, ik_, p1);
    if (a.status == Status::Ok && b.status == Status::Ok) {
      axis_rate = (static_cast<T>(1) / h) *
                  (control::worm_axis_targets(b.q) - control::worm_axis_targets(a.q));
    } else {
      axis_rate = Vec3<T>{};
    }
  }

  // Ramps the speed scale to `target` within the acceleration and jerk limits.
  void ramp_speed_to(T target) {
    Vec3<T> rate;
    T speed;
    nominal_rates(rate, speed);
    feed_.ramp_to(target, ramp_time_s(target - feed_.value(), rate, speed, plan_limits()));
  }

  // Controlled stop of the running motion along its path; `then` is raised once stopped.
  void begin_stop(const Fault<T>& then) {
    queue_.clear();
    pending_ = then;
    if (motion_.active() && feed_.value() > 0) {
      stopping_ = true;
      if (!(feed_.ramping() && feed_.target() == 0)) ramp_speed_to(static_cast<T>(0));
      return;
    }
    if (point_mode_) {
      pm_.stop(params_[ParamId::PathAccelMmS2] / static_cast<T>(1000));
      stopping_ = true;
      return;
    }
    finish_stop();
  }

  void finish_stop() {
    const Fault<T> then = pending_;
    motion_.clear();
    go_idle();
    if (then.raised()) raise(then);
  }

  // ---- the cycle's parts ------------------------------------------------------------------

  void measure() {
    for (usize i = 0; i < 3; ++i) {
      const i32 c = static_cast<i32>(static_cast<u32>(raw_[i]) - static_cast<u32>(offset_[i]));
      a_meas_[i] = static_cast<T>(c) * rad_per_count_ + a_canon_rad_[i];
    }
    q_meas_ = worm3dof::joints_from_control(model_, worm3dof::control_from_axis(a_meas_));
  }

  // Brakes the motors while brake_us_ lasts and an encoder still counts; then outputs off.
  void brake_to_rest(u32 now_us, u32 dt_us);
  void jog_cycle(u32 dt_us);
  // The bridge commands for the axis voltages `v` (V, mean across each motor) and the voltages
  // they apply; `drive` the request as a fraction of full drive, for the stall monitor.
  void output_stage(const Vec3<T>& v, control::HBridgeCommand (&cmd)[3], Vec3<T>& applied,
                    T (&drive)[3]) const;
  void position_cycle(u32 dt_us, T dt);
  bool evaluate_target(u32 dt_us, T dt);  // false: a fault was raised
  bool solve_target(const Vec3<T>& p);    // false: a fault was raised
  void end_jog();
  Reply queue_motion(const protocol::Request<T>& r);
  Reply motion_gate() const;
  void progress(u32 dt_us);
  void complete_motion();

  // ---- members ------------------------------------------------------------------------------

  Hal& hal_;
  worm3dof::Model<T> model_;  // the mechanism: hardware ranges (execution IK)
  worm3dof::Model<T> soft_;   // the same with the soft joint ranges (planning, monitors)
  Params<T> params_;
  control::Pid<T> pid_[3];
  control::PaperPid<T> paper_[3];
  // Each bridge channel as the cycle uses it (from control::l298n_worm_arm_params()).
  struct Channel {
    u16 pwm_top;  // compare value of full duty
    bool reversed;
    T inv_top;    // 1 / pwm_top
  };
  Channel bridges_[3] = {};
  DriveMap<T> drive_{};  // the L298N's fast-decay output stage, its constants derived once
  CollisionParams<T> collision_params_{};
  Structure structure_ = Structure::TendrilPid;
  u32 period_us_ = 1000;

  // Derived from the model and the parameters (derive_cycle_constants()).
  worm3dof::IkPlan<T> ik_{};  // the execution IK's constants
  Vec3<T> a_canon_rad_{};     // the canonical posture's axis angles (rad)
  T rad_per_count_ = 0;       // axis angle of one encoder count (rad)
  T jump_counts_base_ = 0;    // max_plausible_counts() = base + per_s dt (counts)
  T jump_counts_per_s_ = 0;   // (counts/s)
  T axis_speed_max_ = 0;      // unloaded drive-axis speed (rad/s)
  T ff_accel_s_[3] = {0, 0, 0};  // acceleration feed-forward per axis, K_e tau_m / kff (s)
  T stall_duty_ = 0;          // the stall monitor's duty threshold (fraction)
  CycleLimits<T> limits_{};   // the monitors' and the motion end's thresholds

  // Derived from the time step (derive_step_factors()).
  struct StepFactors {
    u32 dt_us = 0;          // the step these are for; 0 = none yet
    T dt = 0;               // (s)
    T inv_dt = 0;           // 1 / dt (1/s)
    T speed_filter = 0;     // 1 / (k_speed_filter_s + dt) (1/s)
    T speed_cap_rad = 0;    // the largest axis angle change the speed filter takes (rad)
    T jump_counts = 0;      // the encoder check's bound (counts)
  };
  StepFactors step_{};

  protocol::State state_ = protocol::State::Uncalibrated;
  Fault<T> fault_ = no_fault<T>();
  Fault<T> pending_ = no_fault<T>();  // raised when a controlled stop ends (link timeout)
  bool begun_ = false;
  bool first_step_ = true;
  bool calibrated_ = false;
  bool reduced_ = false;
  bool feed_hold_ = false;
  bool stopping_ = false;
  bool reduce_ramp_ = false;  // slowing down for reduced mode: the old cap holds meanwhile
  bool point_mode_ = false;
  Gripper gripper_{};

  // Motion.
  Ring<MotionEntry<T>, k_queue_capacity> queue_;
  ActiveMotion<T> motion_;
  FeedScale<T> feed_;
  T s_max_ = 1;  // the speed scale resume returns to (below 1 after reduced mode cut in)
  u32 tau_us_ = 0;
  T tau_frac_us_ = 0;
  bool phase_fresh_ = false;  // tau has not advanced yet in the running phase
  u32 settle_us_ = 0;
  Pose<T> plan_end_{};  // where the last queued motion ends
  motion::PointMode<T> pm_;
  T theta1_hint_ = 0;

  // Targets (setpoints) and measurements.
  Joints q_set_{};
  Vec3<T> p_set_{};
  Vec3<T> a_set_{};
  Vec3<T> a_set_prev_{};
  Vec3<T> v_set_{};      // axis setpoint rates (rad/s)
  Vec3<T> alpha_set_{};  // axis setpoint accelerations (rad/s^2)
  i32 raw_[3] = {0, 0, 0};
  i32 prev_raw_[3] = {0, 0, 0};
  i32 offset_[3] = {0, 0, 0};
  u32 last_change_us_[3] = {0, 0, 0};
  Vec3<T> a_meas_{};
  Vec3<T> w_meas_{};  // measured axis speeds, low-passed (rad/s): the back-EMF for the drive map
  Joints q_meas_{};
  Vec3<T> p_meas_{};
  Vec3<T> volts_{};
  i8 jog_dir_[3] = {0, 0, 0};
  T jog_duty_[3] = {0, 0, 0};
  // Per joint: how far outside its soft range it may be measured before alarm 510 (rad): the
  // margin, or for a joint that starts a jog or motion outside its range, where it stood (and
  // as it comes back, where it has come to), so that it can only come back, never creep out.
  T excess_allow_[4] = {0, 0, 0, 0};

  // Monitors.
  SpeedMonitor<T> speed_;
  StallMonitor<T> stall_;
  CollisionMonitor<T> collision_;
  LinkWatchdog link_;
  u32 fk_accum_us_ = 0;
  u32 brake_us_ = 0;  // after a fault or a jog: how much longer the motors may be braked


  // Time.
  u32 last_us_ = 0;
  u32 uptime_s_ = 0;
  u32 uptime_us_ = 0;

  Ring<protocol::Event<T>, k_event_capacity> events_;
};

}  // namespace controller
}  // namespace tendril

#include "tendril/controller/worm_controller_commands.hpp"
#include "tendril/controller/worm_controller_cycle.hpp"
