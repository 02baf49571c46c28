// The LingXtend hybrid arm's controller: state machine, motion execution, the sliders'
// segmented PID and the joints' S-curves, safety monitors and parameters. Core code (it builds
// for the AVR too, see tests/controller/lingxtend_on_avr.cpp), run on the PC against the six
// CAN servo drives through a compile-time ServoHal (servo_hal.hpp).
//
// One control cycle (step), at the `loop_hz` rate (60 Hz as in the paper, 1000 Hz ours):
//
//   hal.read()  -> bus faults, drive fault bits, non-finite values     (lingxtend_monitors.hpp)
//   drive positions - calibration offsets -> measured inputs q (m, rad)
//   active motion at its time tau -> setpoints q_set, rates qd_set      (lingxtend_motion.hpp)
//       (a continuous `move` and `hold` solve the IK here, every cycle)
//   monitors: limits of the measured q, following error
//   sliders: gain-scheduled PID on position -> velocity command + feed-forward
//   joints:  position command on the S-curve, its rate as velocity feed-forward
//   hal.write() every cycle (the CAN master sends at its own sync period)
//
// States (protocol::State), as the worm arm's (docs/controller.md has the table):
//
//   begin --> Uncalibrated --calibrate--> Idle <------------------------------+
//                                          |  ^                               |
//                 joints/move/rotate/duck  |  | motion complete, stop          |
//                                          v  |                               |
//                                        Moving --'!'--> Holding --'~'--> Moving
//                                 hold --> Holding (the tool's world pose, `base` updates)
//   any fault, estop -----> Alarm (quick stop every cycle, latched) --clear--> Idle/Uncalibrated
//
// The first fault is latched (an emergency stop stays the reason once latched), the drives are
// sent quick_stop() at once and on every cycle until `clear`. `clear` is refused while the
// cause is still there (a drive silent, the bus faulty); otherwise it resets the drives'
// faults, enables them and answers once every drive is in operation enabled (a deferred
// reply, session.hpp), or refuses naming the drive that did not get there. Measurements flow in
// every state. A host silent for link_timeout_ms while the arm moves gets a controlled stop and
// alarm 515. Device interface for protocol::Session: the same members as WormController's, with
// the LingXtend grammar's request and status (lingxtend_grammar.hpp), and the deferred reply's
// take_deferred() and poll_reply().
#pragma once

#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_duck.hpp"
#include "tendril/arms/lingxtend_ik.hpp"
#include "tendril/arms/lingxtend_ik_choose.hpp"
#include "tendril/arms/lingxtend_model.hpp"
#include "tendril/arms/lingxtend_rotate_about.hpp"
#include "tendril/arms/lingxtend_trajectory.hpp"
#include "tendril/control/gain_schedule.hpp"
#include "tendril/controller/fault.hpp"
#include "tendril/controller/feed_scale.hpp"
#include "tendril/controller/lingxtend_monitors.hpp"
#include "tendril/controller/lingxtend_motion.hpp"
#include "tendril/controller/lingxtend_params.hpp"
#include "tendril/controller/link_watchdog.hpp"
#include "tendril/controller/ring.hpp"
#include "tendril/controller/servo_hal.hpp"
#include "tendril/motion/otg.hpp"
#include "tendril/motion/rest_to_rest.hpp"
#include "tendril/protocol/lingxtend_commands.hpp"
#include "tendril/protocol/messages.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace controller {

// Events held for the host (the oldest dropped when full).
constexpr usize k_lx_event_capacity = 4;
// The controlled-stop and feed-hold ramp ends when the speed scale is below this.
constexpr float k_lx_stopped_scale = 1e-4f;
// The longest `clear` waits for every drive to reach operation enabled (us), at least: the
// fault resets and the enable sequence take some ten sync periods (170 ms at the paper's
// 60 Hz); with slower buses, 20 servo delays (servo_delay_ms is about two sync periods).
constexpr u32 k_lx_clear_timeout_us = 2000000u;
// `clear` is refused while the bus reported a storm or frames that do not parse this recently
// (us): such reports come once per sync period while the cause lasts.
constexpr u32 k_lx_bus_quiet_us = 200000u;
// The reference pose `calibrate` without arguments assumes: slider 1 at 200 mm, slider 2 at
// 700 mm (C 416 mm above the rail), theta2 90 deg (link d3 square to d2), the tool level.
template <typename T>
constexpr lingxtend::Inputs<T> lingxtend_reference_pose() {
  return lingxtend::Inputs<T>{{static_cast<T>(0.2), static_cast<T>(0.7), static_cast<T>(0),
                               math::deg_to_rad<T>(90), static_cast<T>(0), static_cast<T>(0)}};
}

template <typename T, typename ServoHal>
class LingxtendController {
 public:
  using Inputs = lingxtend::Inputs<T>;
  using Request = protocol::lx::Request<T>;
  using Report = protocol::lx::StatusReport<T>;
  using Reply = protocol::Reply<T>;

  explicit LingxtendController(ServoHal& hal,
                               const lingxtend::Model<T>& model = lingxtend::default_model<T>())
      : hal_(hal),
        model_(model),
        limits_(lx::measured_limits(model)),
        params_(lx::default_params<T>()),
        schedule_(control::lingxtend_rail_schedule<T>()),
        slider_pid_{control::ScheduledPid<T, 3>(schedule_, 0),
                    control::ScheduledPid<T, 3>(schedule_, 0)} {
    apply_params();
  }

  // Power-up: the drives enabled (they hold where they are), a Boot event; Uncalibrated, or
  // Alarm if the first read reports a bus fault.
  void begin(u32 now_us) {
    hal_.enable(true, now_us);
    const BusReport r = hal_.read(fb_, now_us);
    Fault<T> f = lx::check_bus(r, fb_);
    if (!f.raised()) f = lx::check_feedback(fb_);
    measure();
    latch_hold();
    q_set_ = q_meas_;
    qd_set_ = Inputs{};
    state_ = protocol::State::Uncalibrated;
    calibrated_ = false;
    last_us_ = now_us;
    first_step_ = true;
    link_.feed(now_us);
    push_event(protocol::EventKind::Boot, no_fault<T>());
    if (f.raised()) raise(f, now_us);  // a drive silent or faulty from the start
  }

  // One control cycle at now_us (call every loop_period_us()).
  void step(u32 now_us);

  u32 loop_period_us() const { return period_us_; }

  // One request from the host (protocol units); the reply says whether it was accepted.
  Reply handle(const Request& r, u32 now_us);

  // A real-time byte: status query, feed hold, resume, emergency stop.
  void realtime(protocol::Realtime b, u32 now_us);

  Report status() const;

  bool poll_event(protocol::Event<T>& e) { return events_.pop(e); }

  // Anything at all from the host (keeps the link watchdog fed): the transport calls it for the
  // bytes it receives; handle() does not, as in-process requests (the base's odometry) are
  // not the host.
  void link_activity(u32 now_us) { link_.feed(now_us); }

  // The deferred reply of `clear` (session.hpp): handle() left it for later (true once), and
  // the reply once the drives are ready or the clear failed.
  bool take_deferred() {
    const bool d = defer_;
    defer_ = false;
    return d;
  }
  bool poll_reply(Reply& r) {
    if (!reply_ready_) return false;
    r = deferred_;
    reply_ready_ = false;
    return true;
  }
  // True while `clear` waits for the drives.
  bool clearing() const { return clearing_; }

  usize param_count() const { return lx::k_param_count; }
  protocol::ParamInfo<T> param(usize i) const {
    const lx::ParamId id = static_cast<lx::ParamId>(i < lx::k_param_count ? i : 0);
    const lx::ParamSpec<T> s = lx::param_spec<T>(id);
    return protocol::ParamInfo<T>{s.name, s.unit, params_[id], s.min, s.max};
  }
  bool find_param(const char* name, protocol::ParamInfo<T>& out) const {
    lx::ParamId id;
    if (!lx::find_param_id<T>(name, id)) return false;
    out = param(static_cast<usize>(id));
    return true;
  }
  const char* arm_name() const { return "lingxtend"; }
  const char* version() const { return "0.1.0"; }
  T loop_hz() const { return params_[lx::ParamId::LoopHz]; }

  // Inspection, for tests, experiments and logs (SI: m, rad).
  protocol::State state() const { return state_; }
  const Fault<T>& fault() const { return fault_; }
  bool calibrated() const { return calibrated_; }
  lx::MotionKind motion_kind() const { return kind_; }
  const Inputs& measured() const { return q_meas_; }
  const Inputs& setpoint() const { return q_set_; }
  const Inputs& setpoint_rate() const { return qd_set_; }
  const ServoCommand<T> (&commands() const)[k_servo_axes] { return cmd_; }
  usize slider_segment(usize i) const { return slider_pid_[i < 2 ? i : 0].segment(); }
  const lingxtend::Model<T>& model() const { return model_; }
  // The base pose the tool's world pose is kept against: x, y (m), yaw (rad).
  const Vec3<T>& base_pose() const { return base_; }

 private:
  using State = protocol::State;

  static Reply ok() { return Reply{Status::Ok, protocol::Detail<T>{0, 0, 0}}; }
  static Reply refuse(Status s, i8 index = 0, T value = 0, T limit = 0) {
    return Reply{s, protocol::Detail<T>{index, value, limit}};
  }
  static Reply refuse(const Fault<T>& f) { return Reply{f.status, f.detail}; }
  static T mm(T x) { return x / static_cast<T>(1000); }
  static T deg(T x) { return math::deg_to_rad(x); }

  // ---- parameters ---------------------------------------------------------------------------

  void apply_params() {
    const T hz = params_[lx::ParamId::LoopHz];
    period_us_ = static_cast<u32>(static_cast<T>(1000000) / hz + static_cast<T>(0.5));
    control::GainSchedule<T, 3> s = control::lingxtend_rail_schedule<T>();
    for (usize k = 0; k < 3; ++k) {
      const usize b = static_cast<usize>(lx::ParamId::Seg1Kp) + 3 * k;
      s.gains[k].kp = params_.v[b];
      s.gains[k].ki = params_.v[b + 1];
      s.gains[k].kd = params_.v[b + 2];
      s.gains[k].kff = static_cast<T>(1) + params_.v[b + 2];  // makes up the -kd v of the D term
    }
    schedule_ = s;
    for (usize i = 0; i < 2; ++i) slider_pid_[i] = control::ScheduledPid<T, 3>(schedule_, 0);
  }

  // The model's rate limits scaled by speed_pct.
  lingxtend::InputLimits<T> input_limits() const {
    lingxtend::InputLimits<T> l = lingxtend::input_limits(model_);
    const T k = params_[lx::ParamId::SpeedPct] / static_cast<T>(100);
    for (usize i = 0; i < 6; ++i) {
      l.speed[i] *= k;
      l.accel[i] *= k;
      l.jerk[i] *= k;
    }
    return l;
  }

  Reply set_param(const Request& r);

  lingxtend::Policy policy() const {
    return static_cast<lingxtend::Policy>(
        static_cast<u8>(params_[lx::ParamId::IkPolicy] + static_cast<T>(0.5)));
  }

  // ---- state helpers ------------------------------------------------------------------------

  bool moving_state() const { return state_ == State::Moving || state_ == State::Holding; }

  void push_event(protocol::EventKind k, const Fault<T>& f) {
    events_.push_overwrite(protocol::Event<T>{k, f.status, f.detail});
  }

  // Every fault path: the drives quick-stopped at once, the motion dropped, the alarm latched
  // and announced. A `clear` under way fails with this fault. A latched emergency stop stays
  // the reason (and a second one is not announced again).
  void raise(const Fault<T>& f, u32 now_us) {
    hal_.quick_stop(now_us);
    if (clearing_) {
      clearing_ = false;
      answer(refuse(f));
    }
    if (state_ == State::Alarm && fault_.status == Status::EmergencyStop) return;
    drop_motion();
    state_ = State::Alarm;
    fault_ = f;
    push_event(protocol::EventKind::AlarmRaised, f);
  }

  void answer(const Reply& r) {
    deferred_ = r;
    reply_ready_ = true;
  }

  void drop_motion() {
    kind_ = lx::MotionKind::None;
    feed_hold_ = false;
    stopping_ = false;
    stop_fault_ = no_fault<T>();
    feed_.set(static_cast<T>(1));
    qd_set_ = Inputs{};
  }

  // Nothing running: Idle (or Uncalibrated), holding the present setpoints.
  void go_idle() {
    drop_motion();
    state_ = calibrated_ ? State::Idle : State::Uncalibrated;
  }

  // Control starts from rest at the present setpoints: no bump, no history.
  void reset_control() {
    for (usize i = 0; i < 2; ++i) slider_pid_[i].pid().reset();
    qd_set_ = Inputs{};
  }

  void begin_motion(lx::MotionKind k, T duration_s) {
    kind_ = k;
    tau_ = 0;
    duration_ = duration_s;
    feed_.set(static_cast<T>(1));
    feed_hold_ = false;
    stopping_ = false;
    state_ = k == lx::MotionKind::Hold ? State::Holding : State::Moving;
  }

  // The final target of each slider for the gain schedule's rail distance (m).
  void set_goal(const Inputs& q) { goal_ = q; }

  Reply motion_gate() const;
  Reply start_joints(const Inputs& target);
  Reply start_move(const Request& r);
  Reply start_rotate(const Request& r);
  Reply start_duck(const Request& r);
  Reply start_hold(u32 now_us);
  Reply calibrate(const Request& r);
  Reply clear(u32 now_us);
  void clearing_cycle(const BusReport& rep, u32 now_us);
  void begin_stop(bool hold);
  void check_link(u32 now_us);

  // The member of the target's family the policy picks, from `from`.
  lingxtend::Choice<T> solve(const lingxtend::Target<T>& t, const Inputs& from,
                             lingxtend::Policy policy) const {
    lingxtend::ChooseOptions<T> o{policy, from, from[0]};
    return lingxtend::inverse(model_, t, o);
  }
  // A goal's posture: the policy's member, moved into its interval of slider-1 positions by a
  // margin (a quarter of the interval, at most 30 mm) so that the arm does not stop on a joint
  // limit (the nearest member of a family the start lies outside of is an interval's end).
  lingxtend::Choice<T> solve_goal(const lingxtend::Target<T>& t, const Inputs& from) const {
    const lingxtend::IkFamily<T> f = lingxtend::solve(model_, t);
    lingxtend::ChooseOptions<T> o{policy(), from, from[0]};
    lingxtend::Choice<T> c = lingxtend::choose(model_, f, o);
    if (c.status != Status::Ok) return c;
    const lingxtend::SliderInterval<T>& iv = f.interval[c.interval];
    const T margin =
        math::min((iv.s1_max_m - iv.s1_min_m) / static_cast<T>(4), static_cast<T>(0.03));
    const T s1 = math::clamp(c.q[0], iv.s1_min_m + margin, iv.s1_max_m - margin);
    const lingxtend::Member<T> m = lingxtend::member(model_, f, s1, iv.elbow);
    if (m.status == Status::Ok) c.q = m.q;
    return c;
  }
  static T distance(const Inputs& a, const Inputs& b) {
    T d = 0;
    for (usize i = 0; i < 6; ++i) {
      const T e = i < 2 ? a[i] - b[i] : math::wrap_angle(a[i] - b[i]);
      d += e * e;
    }
    return d;
  }
  // The pose the tool would have, for the world-pose hold: p (m), heading, pitch, roll (rad).
  bool hold_target(const Vec3<T>& base, Inputs& out, Fault<T>& why) const;

  // ---- the cycle's parts --------------------------------------------------------------------

  // Every finite reading, in every state (a non-finite one keeps the last).
  void measure() {
    for (u8 i = 0; i < k_servo_axes; ++i) {
      if (math::isfinite(fb_[i].position)) q_meas_[i] = fb_[i].position - offset_[i];
    }
  }
  void advance(T dt);  // the motion's setpoints at its next time
  // The setpoints the drives are sent, ahead of q_set_ by what lies between a write and the
  // axis following it (lingxtend_controller_cycle.hpp, "Latency").
  void lead_commands(T dt, T scale, bool sampled);
  bool sample_motion(T tau, Inputs& q, Inputs& qd, Fault<T>& why);
  void hold_cycle(T dt, u32 now_us);
  void control(T dt);                // the servo commands for the setpoints
  void hold_commands();              // alarm: velocity zero to every (quick-stopped) drive
  void uncalibrated_commands(T dt);  // every drive held where it stood (hold_raw_)
  // Latches where each drive stands; a drive that has not answered yet is latched when it
  // first does (uncalibrated_commands), never at a made-up position.
  void latch_hold() {
    for (u8 i = 0; i < k_servo_axes; ++i) {
      held_[i] = fb_[i].present && math::isfinite(fb_[i].position);
      hold_raw_[i] = held_[i] ? fb_[i].position : static_cast<T>(0);
    }
    reset_control();
  }
  void complete_motion();

  // ---- members ------------------------------------------------------------------------------

  ServoHal& hal_;
  lingxtend::Model<T> model_;
  lx::MeasuredLimits<T> limits_;
  lx::Params<T> params_;
  control::GainSchedule<T, 3> schedule_;
  control::ScheduledPid<T, 3> slider_pid_[2];
  u32 period_us_ = 1000;

  State state_ = State::Uncalibrated;
  Fault<T> fault_ = no_fault<T>();
  bool calibrated_ = false;
  bool first_step_ = true;
  bool feed_hold_ = false;
  bool stopping_ = false;
  Fault<T> stop_fault_ = no_fault<T>();  // raised when the controlled stop under way ends
  LinkWatchdog link_;
  // `clear`: waiting for the drives since clear_us_, and its reply.
  bool clearing_ = false;
  u32 clear_us_ = 0;
  bool defer_ = false;
  bool reply_ready_ = false;
  Reply deferred_{Status::Ok, protocol::Detail<T>{0, 0, 0}};
  // The last report of the bus itself being faulty (a storm, frames that do not parse): what,
  // where and when; `clear` is refused while it is recent.
  Status bus_fault_ = Status::Ok;
  u8 bus_axis_ = k_servo_axes;
  u32 bus_fault_us_ = 0;

  // Motion.
  lx::MotionKind kind_ = lx::MotionKind::None;
  T tau_ = 0;       // the motion's time (s), advanced at the speed scale
  T duration_ = 0;  // s
  FeedScale<T> feed_;
  motion::Trajectory<T, 6> joints_{};
  lx::LinePlan<T> line_{};
  lx::LinearPoints<T> points_{};
  lingxtend::RotateTrajectory<T> rotate_{};
  lingxtend::DuckTrajectory<T> duck_{};
  Inputs goal_{};  // where the running motion ends

  // Hold pose: the tool's pose in the world, the base's updates and their rate.
  Vec3<T> world_p_{};
  T world_heading_ = 0, world_pitch_ = 0, world_roll_ = 0;
  Vec3<T> base_{};       // last update: x, y (m), yaw (rad)
  Vec3<T> base_prev_{};  // the one before
  Vec3<T> base_rate_{};  // m/s, rad/s, from the last two updates
  u32 base_us_ = 0;
  u32 base_interval_us_ = 20000;  // between the last two updates
  bool base_fresh_ = false;       // two updates seen since hold began: the rate is known
  u32 hold_us_ = 0;               // since the last update

  // Setpoints and measurements (m, rad).
  Inputs q_set_{};
  Inputs qd_set_{};
  Inputs q_lead_{};            // the joints' position commands: the setpoints a latency ahead
  Inputs qd_lead_{};           // ... their rates; the sliders' rates also a velocity-loop lag ahead
  bool lead_sampled_ = false;  // this cycle's advance() sampled them from the motion
  Inputs q_meas_{};
  Inputs offset_{};               // drive reading - input, per axis, set by calibrate
  Inputs hold_raw_{};             // uncalibrated: where each drive is held (its own units)
  bool held_[k_servo_axes] = {};  // hold_raw_[i] latched from a reading
  ServoFeedback<T> fb_[k_servo_axes] = {};
  ServoCommand<T> cmd_[k_servo_axes] = {};

  // Time.
  u32 last_us_ = 0;
  u32 uptime_s_ = 0;
  u32 uptime_us_ = 0;

  Ring<protocol::Event<T>, k_lx_event_capacity> events_;
};

}  // namespace controller
}  // namespace tendril

#include "tendril/controller/lingxtend_controller_commands.hpp"
#include "tendril/controller/lingxtend_controller_cycle.hpp"
