// libFuzzer target: the worm-arm controller (worm_controller.hpp) behind its protocol session,
// on the tests' fake HAL and three-axis plant (tests/controller/worm_fake_hal.hpp), stepped
// between lines so that motions run (controller_drive.hpp says how the input is read). A line
// ended by CR also runs one control cycle at each run_due_cycles() of its command, as the
// Mega does while it checks a motion (the controller is re-entered mid-command). Every received
// byte keeps the controller's link watchdog fed, as the transport does.
// Besides the session's and the emergency stop's invariants, every cycle checks:
//   - every bridge duty is within the PWM's range, the gripper pulse 0 or 500..2500 us, the
//     motor voltages and the axis setpoints finite;
//   - in the alarm no bridge drives (each brakes or is off);
//   - while a motion runs, the joint setpoints lie within the hardware ranges widened by the
//     soft margin and 2 deg (the most a jog may leave the arm outside them).
// Plant events (bytes 0x01..0x07, the axis the input position modulo 3): 1 the axis blocked
// on/off, 2 forced to turn on/off, 3 an encoder jump of 3000 counts, 4 parameter storage
// failing on/off, 5 the current sense fitted on/off; 6 and 7 nothing.
// Both scalar types run each input.
#include <cmath>
#include <cstdint>
#include <vector>

#include "controller_drive.hpp"
#include "number_mutator.hpp"
#include "tendril/controller/worm_controller.hpp"
#include "worm_fake_hal.hpp"

namespace {

using namespace tendril;

// Cycles run inside commands (CR lines), at most, per input.
constexpr int k_check_cycle_budget = 2000;

// The fake HAL, checking each output.
struct Hal : controller::test::FakeHal {
  void write_bridges(const control::HBridgeCommand (&c)[3]) {
    for (int i = 0; i < 3; ++i) {
      if (c[i].duty > bridge.pwm_top) fuzz::fail("a bridge duty beyond the PWM's top", "");
    }
    FakeHal::write_bridges(c);
  }
  void write_gripper_us(u16 us) {
    if (us != 0 && (us < 500 || us > 2500)) fuzz::fail("a gripper pulse out of range", "");
    FakeHal::write_gripper_us(us);
  }
};

template <typename T>
struct Rig {
  using Ctl = controller::WormController<T, Hal>;
  using Check = fuzz::StreamCheck<T, Ctl, protocol::WormGrammar<T>, fuzz::WormOracle>;
  using Ref = fuzz::WormOracle::Ref;
  Hal hal;
  Ctl ctl{hal};
  Check check{ctl};
  u32 now = 0xfff00000u;  // the clock wraps after a second
  bool cycles_in_check = false;
  int check_cycles = k_check_cycle_budget;
  worm3dof::Model<double> model = worm3dof::default_model<double>();

  Rig() {
    hal.during_command = [this] {
      if (cycles_in_check && check_cycles > 0) {
        --check_cycles;
        cycle();
      }
    };
    ctl.begin(now);
  }

  typename Check::Outcome receive(std::uint8_t b) {
    cycles_in_check = b == '\r';
    ctl.link_activity(now);
    return check.receive(b, now);
  }
  const std::string& pending() const { return check.pending(); }
  static bool is_estop(const Ref& r) { return r.verb == protocol::Verb::Estop; }
  static bool is_clear(const Ref& r) { return r.verb == protocol::Verb::Clear; }
  bool estop_latched() const {
    return ctl.state() == protocol::State::Alarm && ctl.fault().status == Status::EmergencyStop;
  }
  bool stopped() const { return !hal.enabled; }

  void inject(std::uint8_t b, std::size_t i) {
    const std::size_t a = i % 3;
    controller::test::AxisPlant& p = hal.axis[a];
    switch (b) {
      case 1:
        p.blocked = !p.blocked;
        return;
      case 2:
        p.forced = !p.forced;
        p.forced_omega = i % 2 == 0 ? 2.0 : -2.0;
        return;
      case 3:
        hal.glitch[a] += 3000;
        return;
      case 4:
        hal.store_fails = !hal.store_fails;
        return;
      case 5:
        hal.current_fitted = !hal.current_fitted;
        return;
      default:
        return;
    }
  }

  std::vector<typename Check::Executed> cycle() {
    const u32 p = ctl.loop_period_us();
    hal.advance(p * 1e-6);
    now += p;
    ctl.step(now);
    for (usize i = 0; i < 3; ++i) {
      if (!std::isfinite(ctl.motor_voltage_v()[i]) || !std::isfinite(ctl.axis_setpoint_rad()[i])) {
        fuzz::fail("a motor voltage or axis setpoint that is not finite", check.pending());
      }
    }
    const protocol::State s = ctl.state();
    if (s == protocol::State::Alarm && !stopped()) {
      fuzz::fail("a bridge drives in the alarm", check.pending());
    }
    if (s == protocol::State::Moving || s == protocol::State::Tracking) check_setpoints();
    return check.tick(now);
  }

  void check_setpoints() const {
    const protocol::StatusReport<T> r = ctl.status();
    const double margin =
        (ctl.params()[controller::ParamId::SoftMarginDeg] + 2) * M_PI / 180 + 1e-4;
    for (usize j = 0; j < 3; ++j) {
      const worm3dof::Range<double> g = worm3dof::joint_range(model, j);
      const double q = r.target_joints_deg[j] * M_PI / 180;
      if (!(q >= g.min - margin && q <= g.max + margin)) {
        fuzz::fail("a joint setpoint outside its range", check.pending());
      }
    }
  }
};

template <typename T>
void run(const std::uint8_t* data, std::size_t size) {
  Rig<T> rig;
  fuzz::drive(rig, data, size);
}

}  // namespace

// Every UndefinedBehaviorSanitizer report is fatal but those fuzz/ubsan.supp names (a finding
// core/ has not fixed yet, fuzz/README.md): the build lets their checks recover.
extern "C" const char* __ubsan_default_options() {
  return "halt_on_error=1:print_stacktrace=1:suppressions=" TENDRIL_UBSAN_SUPPRESSIONS;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const tendril::fuzz::CpuLimit limit(tendril::fuzz::k_cpu_seconds);
  run<double>(data, size);
  run<float>(data, size);
  return 0;
}
