// libFuzzer target: the LingXtend controller (lingxtend_controller.hpp) behind its protocol
// session, on the tests' six fake servo drives (tests/controller/lingxtend_fake_servos.hpp),
// stepped between lines so that motions run (controller_drive.hpp says how the input is read).
// Every received byte keeps the controller's link watchdog fed, as the transport does.
// Besides the session's and the emergency stop's invariants, every cycle checks:
//   - every command written to the drives is finite;
//   - in the alarm the drives are told velocity zero on every cycle, and quick-stopped on it
//     but while `clear` waits for them to enable;
//   - calibrated and not in the alarm, the setpoints lie within the measured limits (sliders,
//     gap, joints) widened by the limit margins;
//   - a deferred reply (`clear`'s) comes within 3 s of controller time (its timeout is 2 s).
// Plant events (bytes 0x01..0x07, the axis the input position modulo 6): 1 a bus fault in the
// next read (timeout, fault, storm or bad frame by turns), 2 the drive's fault bit (a fault
// reset clears it), 3 its position not finite on/off, 4 stuck on/off, 5 silent on/off, 6 its
// fault's cause persisting on/off (the reset cannot clear the bit); 7 nothing.
// Both scalar types run each input.
#include <cmath>
#include <cstdint>
#include <vector>

#include "controller_drive.hpp"
#include "number_mutator.hpp"
#include "lingxtend_fake_servos.hpp"
#include "tendril/controller/lingxtend_controller.hpp"

namespace {

using namespace tendril;
using controller::k_servo_axes;
using controller::ServoCommand;

// The fake drives, checking each write.
template <typename T>
struct Servos : controller::test::FakeServos<T> {
  ServoCommand<T> written[k_servo_axes] = {};
  void write(const ServoCommand<T> (&cmd)[k_servo_axes], u32 now_us) {
    for (u8 i = 0; i < k_servo_axes; ++i) {
      if (!std::isfinite(cmd[i].position) || !std::isfinite(cmd[i].velocity) ||
          !std::isfinite(cmd[i].effort)) {
        fuzz::fail("a command that is not finite reached a drive", "");
      }
      written[i] = cmd[i];
    }
    controller::test::FakeServos<T>::write(cmd, now_us);
  }
};

template <typename T>
struct Rig {
  using Ctl = controller::LingxtendController<T, Servos<T>>;
  using Check = fuzz::StreamCheck<T, Ctl, protocol::lx::Grammar<T>, fuzz::LingxtendOracle>;
  using Ref = fuzz::LingxtendOracle::Ref;
  Servos<T> hal;
  Ctl ctl{hal};
  Check check{ctl};
  u32 now = 0xfff00000u;  // the clock wraps after a second
  int quick_stops = 0;    // the drives' count before the last cycle
  u8 bus_faults = 0;
  u32 pending_us = 0;  // controller time a reply has been deferred

  Rig() {
    // At the reference pose, the drives' readings offset as calibrate must learn them.
    const lingxtend::Inputs<T> q0 = controller::lingxtend_reference_pose<T>();
    const T off[k_servo_axes] = {T(0.031), T(-0.047), T(0.3), T(-0.2), T(0.1), T(0.5)};
    T q[k_servo_axes];
    for (u8 i = 0; i < k_servo_axes; ++i) q[i] = q0[i];
    hal.place(q, off);
    ctl.begin(now);
  }

  typename Check::Outcome receive(std::uint8_t b) {
    ctl.link_activity(now);
    return check.receive(b, now);
  }
  const std::string& pending() const { return check.pending(); }
  static bool is_estop(const Ref& r) { return r.verb == protocol::lx::Verb::Estop; }
  static bool is_clear(const Ref& r) { return r.verb == protocol::lx::Verb::Clear; }
  bool estop_latched() const {
    return ctl.state() == protocol::State::Alarm && ctl.fault().status == Status::EmergencyStop;
  }
  bool stopped() const {
    if (!hal.stopped || hal.quick_stops == quick_stops) return false;
    for (u8 i = 0; i < k_servo_axes; ++i) {
      const ServoCommand<T>& c = hal.written[i];
      if (c.mode != controller::ServoMode::Velocity || c.velocity != 0) return false;
    }
    return true;
  }

  void inject(std::uint8_t b, std::size_t i) {
    const u8 a = static_cast<u8>(i % k_servo_axes);
    switch (b) {
      case 1: {
        const Status s[4] = {Status::ServoTimeout, Status::ServoFault, Status::BusOverload,
                             Status::MalformedFrame};
        hal.next_report = controller::BusReport{s[bus_faults++ % 4], a, 0x2310};
        return;
      }
      case 2:
        hal.fault_bit[a] = true;
        hal.fault_code[a] = 0x7500;
        return;
      case 3:
        hal.nan_position[a] = !hal.nan_position[a];
        return;
      case 4:
        hal.stuck[a] = !hal.stuck[a];
        return;
      case 5:
        hal.absent[a] = !hal.absent[a];
        return;
      case 6:
        hal.fault_cause[a] = !hal.fault_cause[a];
        hal.fault_bit[a] = hal.fault_bit[a] || hal.fault_cause[a];
        return;
      default:
        return;
    }
  }

  std::vector<typename Check::Executed> cycle() {
    quick_stops = hal.quick_stops;
    const u32 period = ctl.loop_period_us();
    now += period;
    ctl.step(now);
    if (ctl.state() == protocol::State::Alarm) {
      if (!ctl.clearing() && !stopped()) fuzz::fail("the drives run in the alarm", check.pending());
      for (u8 i = 0; i < k_servo_axes; ++i) {
        const ServoCommand<T>& c = hal.written[i];
        if (c.mode != controller::ServoMode::Velocity || c.velocity != 0) {
          fuzz::fail("a drive told to move in the alarm", check.pending());
        }
      }
    }
    if (ctl.calibrated() && ctl.state() != protocol::State::Alarm) check_setpoints();
    pending_us = check.reply_pending() ? pending_us + period : 0;
    if (pending_us > 3000000u) fuzz::fail("a deferred reply never came", check.pending());
    return check.tick(now);
  }

  // The setpoints within the measured limits, widened by the margins (and a rounding's
  // tolerance): no motion may plan beyond them, and the monitors alarm there.
  void check_setpoints() const {
    const controller::lx::MeasuredLimits<T> l = controller::lx::measured_limits(ctl.model());
    const T tol = sizeof(T) == sizeof(float) ? T(1e-4) : T(1e-9);
    const T mm = ctl.param(static_cast<usize>(controller::lx::ParamId::MarginMm)).value / 1000;
    const T rad = ctl.param(static_cast<usize>(controller::lx::ParamId::MarginDeg)).value *
                  static_cast<T>(M_PI / 180);
    const lingxtend::Inputs<T>& q = ctl.setpoint();
    const auto within = [tol](T x, const lingxtend::Range<T>& r, T margin) {
      return x >= r.min - margin - tol && x <= r.max + margin + tol;
    };
    bool ok = within(q[0], l.slider[0], mm) && within(q[1], l.slider[1], mm) &&
              within(q[1] - q[0] - l.carriage_m, l.gap, mm);
    for (usize j = 0; j < 4; ++j) ok = ok && within(q[2 + j], l.joint[j], rad);
    if (!ok) fuzz::fail("a setpoint outside the limits", check.pending());
  }
};

template <typename T>
void run(const std::uint8_t* data, std::size_t size) {
  Rig<T> rig;
  fuzz::drive(rig, data, size);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const tendril::fuzz::CpuLimit limit(tendril::fuzz::k_cpu_seconds);
  run<double>(data, size);
  run<float>(data, size);
  return 0;
}
