// A fake HAL for the worm-arm controller on a simple three-axis plant, without the test
// framework (the rig in fake_arm.hpp and the controller fuzzer use it).
//
// Each drive axis is a DC gearmotor driving its joint pulley, seen from the motor voltage:
//   tau w' + w = K V,   theta' = w        (tau 9 ms, K = 1.759 rad/s / 24 V)
// The motor voltage is the mean an L298N channel with ENABLE chopped gives (fast decay:
// controller/drive_map.hpp's model, at the back-EMF w / K), so the controller's output stage
// is exercised as on the arm; the full plant (sim/plant) resolves every PWM edge instead.
// advanced exactly over 0.1 ms sub-steps with the bridge command held (as tests/control). The
// worm gears are not back-drivable: an unpowered axis stops (V = 0 decays w) and nothing
// else moves it. The encoder gives the quadrature count of the axis angle (20533 counts per
// axis turn) plus a power-up offset. Faults to inject: a blocked axis (an obstacle: w = 0), an
// axis forced to a speed (something pushing it), an encoder jump, a silent host. The motor
// current is (V - K_e w) / R; the sense resistor carries it only while ENABLE is high, so
// `current_fitted` reports duty x |i|, as the L298N's sense pin does.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "tendril/arms/worm3dof_drive.hpp"
#include "tendril/control/hbridge.hpp"
#include "tendril/controller/drive_map.hpp"

namespace tendril::controller::test {

struct AxisPlant {
  double tau_s = 0.009;
  double gain = (28.0 * 2.0 * M_PI / 60.0) * 24.0 / 40.0 / 24.0;  // (rad/s)/V
  double theta = 0;  // axis angle (rad), 0 in the calibration posture
  double omega = 0;
  bool blocked = false;
  bool forced = false;
  double forced_omega = 0;

  void advance(double v, double h) {
    if (blocked) {
      omega = 0;
      return;
    }
    if (forced) {
      omega = forced_omega;
      theta += omega * h;
      return;
    }
    const double w_ss = gain * v;
    const double a = std::exp(-h / tau_s);
    theta += w_ss * h + (omega - w_ss) * tau_s * (1 - a);
    omega = w_ss + (omega - w_ss) * a;
  }
};

struct FakeHal {
  std::array<AxisPlant, 3> axis{};
  std::array<std::int32_t, 3> count_offset{{1000, -500, 42}};  // counts at power-up posture
  std::array<std::int32_t, 3> glitch{{0, 0, 0}};               // added to the counts read
  bool enabled = false;  // a bridge driving (false after outputs_off and while braking)
  bool on = false;       // the bridges powered (written to since the last outputs_off)
  std::array<control::HBridgeCommand, 3> cmd{};
  long writes = 0;
  long offs = 0;
  std::uint16_t gripper_us = 0;
  bool current_fitted = false;
  double r_ohm = 4.4;
  std::vector<std::uint8_t> store;  // empty: nothing stored yet
  bool store_fails = false;
  control::HBridgeParams<double> bridge = control::l298n_worm_arm_params<double>();
  double counts_per_rad =
      worm3dof::counts_per_axis_rev(worm3dof::default_model<double>()) / (2 * M_PI);

  void read_encoders(i32 (&c)[3]) {
    for (int i = 0; i < 3; ++i) {
      c[i] = count_offset[i] + static_cast<i32>(std::lround(axis[i].theta * counts_per_rad)) +
             glitch[i];
    }
  }
  static constexpr double ke = 24.0 / ((28.0 * 2.0 * M_PI / 60.0) * 24.0 / 40.0);  // V s/rad
  DriveCommand<double> drive(int i) const {
    return on ? from_bridge_command<double>(cmd[i], bridge.pwm_top, bridge.reversed)
              : DriveCommand<double>{0, 0};
  }
  // Mean voltage across motor i (V): the back-EMF while the loop coasts it (no current);
  // braked, or with the outputs off, the worm gears stop the axis (as a 0 V drive would).
  double volts(int i) const {
    if (!on || cmd[i].brake) return 0.0;
    const DriveCommand<double> d = drive(i);
    const double emf = ke * axis[i].omega;
    return mean_voltage(l298n_fast_decay(24.0, r_ohm), d.duty, d.dir, emf);
  }
  void read_currents(i16 (&ma)[3]) {
    for (int i = 0; i < 3; ++i) {
      const double amps =
          current_fitted ? drive(i).duty * (volts(i) - ke * axis[i].omega) / r_ohm : 0.0;
      ma[i] = static_cast<i16>(std::lround(std::fabs(amps) * 1000));
    }
  }
  // Counts the writes that drive a motor (a brake is not one).
  void write_bridges(const control::HBridgeCommand (&c)[3]) {
    bool drives = false;
    for (int i = 0; i < 3; ++i) {
      cmd[i] = c[i];
      drives = drives || (!c[i].brake && c[i].duty > 0);
    }
    on = true;
    enabled = drives;
    if (drives) ++writes;
  }
  void outputs_off() {
    enabled = false;
    on = false;
    ++offs;
  }
  void write_gripper_us(u16 us) { gripper_us = us; }
  bool load_params(u8* dst, usize n) {
    if (store.empty()) return false;
    for (usize i = 0; i < n; ++i) dst[i] = i < store.size() ? store[i] : 0xFF;
    return true;
  }
  bool store_params(const u8* src, usize n) {
    if (store_fails) return false;
    store.assign(src, src + n);
    return true;
  }
  // Called between the steps of a long command; a test may run control cycles there, as the
  // Mega does (`during_command`), and counts the calls.
  std::function<void()> during_command;
  long command_yields = 0;
  void run_due_cycles() {
    ++command_yields;
    if (during_command) during_command();
  }

  // Advances the plant by h seconds in 0.1 ms sub-steps with the present commands.
  void advance(double h) {
    const int n = std::max(1, static_cast<int>(std::lround(h / 1e-4)));
    for (int k = 0; k < n; ++k)
      for (int i = 0; i < 3; ++i) axis[i].advance(volts(i), h / n);
  }
};

}  // namespace tendril::controller::test
