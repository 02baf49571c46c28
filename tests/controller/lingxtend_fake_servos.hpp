// A fake ServoHal for the LingXtend controller's tests: six first-order servo drives, faults
// to inject, and a record of what the controller asked.
//
// Each drive follows its command as a first-order system, integrated in sub-steps between
// the controller's cycles (the time comes from the calls' timestamps), from `delay_us` after
// the write that sent it (the CAN bus's: a drive takes a cycle's setpoints at the next SYNC
// and interpolates to them over one sync period, two periods in all, 10 ms on the in-process
// 5 ms bus; 0 applies them at once):
//   Velocity mode (the sliders):  v' = (v_cmd - v) / tau_velocity,  x' = v
//   Position mode (the joints):   x' = v_ff + (x_cmd - x) / tau_position
// A drive reads its own frame: position = input + the offset it was built with (what
// `calibrate` must learn). quick_stop() brings every drive to rest and holds it until
// enable(true), which also resets the drives' faults. Faults are injected per call of read():
// a BusReport once, a fault bit (that a reset clears unless its cause persists), a non-finite
// value, a drive that does not move.
#pragma once

#include <cmath>

#include "tendril/controller/servo_hal.hpp"

namespace tendril::controller::test {

template <typename T>
struct FakeServos {
  // The drives' state, in their own frame (input + offset).
  T position[k_servo_axes] = {};
  T velocity[k_servo_axes] = {};
  T offset[k_servo_axes] = {};
  T tau_velocity_s = T(0.010);
  T tau_position_s = T(0.015);
  u32 delay_us = 10000;

  // What the controller did.
  int writes = 0;
  int reads = 0;
  int quick_stops = 0;
  int enables = 0;
  bool enabled = false;
  bool stopped = false;  // quick stop active
  ServoCommand<T> last[k_servo_axes] = {};
  u32 last_us = 0;
  bool have_time = false;
  // Written, not applied yet (oldest first), with the time each takes effect.
  static constexpr int k_pending = 64;
  ServoCommand<T> pending[k_pending][k_servo_axes] = {};
  u32 pending_due_us[k_pending] = {};
  int pending_n = 0;

  // Injected faults.
  BusReport next_report{Status::Ok, k_servo_axes, 0};  // returned once by the next read()
  bool fault_bit[k_servo_axes] = {};  // cleared by enable(true) (a fault reset) ...
  bool fault_cause[k_servo_axes] = {};  // ... unless its cause persists
  u16 fault_code[k_servo_axes] = {};
  bool nan_position[k_servo_axes] = {};
  bool stuck[k_servo_axes] = {};   // the drive does not move, whatever it is told
  bool absent[k_servo_axes] = {};  // the drive has not answered (present false, reads 0)

  // Puts the arm at inputs q (m, rad), at rest, with the drives' readings offset by `off`.
  void place(const T (&q)[k_servo_axes], const T (&off)[k_servo_axes]) {
    for (u8 i = 0; i < k_servo_axes; ++i) {
      offset[i] = off[i];
      position[i] = q[i] + off[i];
      velocity[i] = 0;
      // Until the first write a drive holds where it stands.
      last[i] = ServoCommand<T>{i < 2 ? ServoMode::Velocity : ServoMode::Position, position[i],
                                T(0), T(0)};
    }
  }

  // The arm's inputs as the plant has them (m, rad): what FK is checked against.
  T input(u8 i) const { return position[i] - offset[i]; }

  void advance_to(u32 now_us) {
    if (!have_time) {
      last_us = now_us;
      have_time = true;
      return;
    }
    // The setpoints that fall due up to now, each from its time on.
    while (pending_n > 0 && static_cast<i32>(now_us - pending_due_us[0]) >= 0) {
      integrate_to(pending_due_us[0]);
      for (u8 i = 0; i < k_servo_axes; ++i) last[i] = pending[0][i];
      for (int k = 1; k < pending_n; ++k) {
        pending_due_us[k - 1] = pending_due_us[k];
        for (u8 i = 0; i < k_servo_axes; ++i) pending[k - 1][i] = pending[k][i];
      }
      --pending_n;
    }
    integrate_to(now_us);
  }

  void integrate_to(u32 now_us) {
    if (static_cast<i32>(now_us - last_us) <= 0) return;
    const T dt_total = static_cast<T>(static_cast<u32>(now_us - last_us)) * T(1e-6);
    last_us = now_us;
    const int n = static_cast<int>(std::ceil(dt_total / T(0.0002)));
    const T h = dt_total / static_cast<T>(n);
    for (int k = 0; k < n; ++k) {
      for (u8 i = 0; i < k_servo_axes; ++i) {
        if (!enabled || stopped || stuck[i]) {
          velocity[i] = 0;
          continue;
        }
        const ServoCommand<T>& c = last[i];
        if (c.mode == ServoMode::Velocity) {
          velocity[i] += h * (c.velocity - velocity[i]) / tau_velocity_s;
        } else {
          velocity[i] = c.velocity + (c.position - position[i]) / tau_position_s;
        }
        position[i] += h * velocity[i];
      }
    }
  }

  void enable(bool on, u32 now_us) {
    advance_to(now_us);
    ++enables;
    enabled = on;
    if (on) stopped = false;
    for (u8 i = 0; i < k_servo_axes && on; ++i) {
      if (!fault_cause[i]) fault_bit[i] = false;
    }
  }
  void write(const ServoCommand<T> (&cmd)[k_servo_axes], u32 now_us) {
    advance_to(now_us);
    ++writes;
    if (delay_us == 0 || pending_n == k_pending) {
      for (u8 i = 0; i < k_servo_axes; ++i) last[i] = cmd[i];
      return;
    }
    pending_due_us[pending_n] = now_us + delay_us;
    for (u8 i = 0; i < k_servo_axes; ++i) pending[pending_n][i] = cmd[i];
    ++pending_n;
  }
  BusReport read(ServoFeedback<T> (&fb)[k_servo_axes], u32 now_us) {
    advance_to(now_us);
    ++reads;
    for (u8 i = 0; i < k_servo_axes; ++i) {
      fb[i].present = !absent[i];
      fb[i].enabled = enabled && !stopped;
      fb[i].fault = fault_bit[i];
      fb[i].error_code = fault_code[i];
      fb[i].position = nan_position[i] ? std::nan("") : absent[i] ? T(0) : position[i];
      fb[i].velocity = velocity[i];
      fb[i].current_a = 0;
    }
    const BusReport r = next_report;
    next_report = BusReport{Status::Ok, k_servo_axes, 0};
    return r;
  }
  void quick_stop(u32 now_us) {
    advance_to(now_us);
    ++quick_stops;
    stopped = true;
    pending_n = 0;  // a quick-stopped drive drops its targets
  }
};

}  // namespace tendril::controller::test
