// The servo drives the LingXtend controller commands, as a compile-time interface.
//
// Where the worm-arm controller drives H-bridges itself (hal.hpp), the LingXtend arm has six
// servo drives that close their own current and position loops; the controller sends each a
// setpoint per cycle and reads back what it measured. Quantities are SI at the joint: metres
// and m/s for the two sliders (axes 0, 1), radians and rad/s for theta1..theta4 (axes 2..5);
// the HAL converts to and from drive units. One HAL per target: the CANopen master on the host
// (host/canopen), the simulated drives in sim/, and the tests' fakes. `NullServoHal` spells the
// members out and is what the compile checks instantiate.
//
//   void enable(bool on, u32 now_us);
//       Brings every drive toward "operation enabled" (on) or "switched on", outputs off (off).
//       Asynchronous: feedback[i].enabled tells when a drive got there.
//   void write(const ServoCommand<T> (&cmd)[6], u32 now_us);
//       This cycle's setpoints; the drives apply them together at the cycle's sync.
//   BusReport read(ServoFeedback<T> (&fb)[6], u32 now_us);
//       The drives' latest feedback, and the first bus fault seen since the last call (a drive
//       silent, an error flag, a frame storm, a malformed frame), naming the drive.
//   void quick_stop(u32 now_us);
//       Every drive to "quick stop active" at once: it decelerates on its own quick-stop ramp
//       and holds with its brake, whatever the bus does next. Safe to call at any time, also
//       from a fault path, and idempotent.
//
// Time is passed in, never read.
#pragma once

#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace controller {

// Number of LingXtend axes: slider 1, slider 2, theta1..theta4.
constexpr u8 k_servo_axes = 6;

// How a drive follows its setpoint (CiA 402 modes of operation 8, 9 and 10).
enum class ServoMode : u8 {
  Position = 0,  // cyclic synchronous position: position, with velocity as feed-forward
  Velocity = 1,  // cyclic synchronous velocity
  Torque = 2,    // cyclic synchronous torque (N at a slider, N m at a joint)
};

template <typename T>
struct ServoCommand {
  ServoMode mode;
  T position;  // m | rad
  T velocity;  // m/s | rad/s (feed-forward in Position mode)
  T effort;    // N | N m (Torque mode)
};

template <typename T>
struct ServoFeedback {
  bool present;  // the drive answered this cycle
  bool enabled;  // "operation enabled"
  bool fault;    // the drive's fault bit (statusword bit 3) or a nonzero error register
  u16 error_code;  // last EMCY error code (CiA 301/402), 0 when none
  T position;    // m | rad
  T velocity;    // m/s | rad/s
  T current_a;   // motor current (A)
};

// The first bus fault since the last read: ServoTimeout, ServoFault, BusOverload or
// MalformedFrame with the axis (0-based) it concerns, or Ok.
struct BusReport {
  Status status;
  u8 axis;          // 0..5; k_servo_axes when the fault is not one drive's (a storm, say)
  u16 error_code;   // the drive's EMCY code for ServoFault, 0 otherwise
};

// A HAL that does nothing: the interface in code, for compile checks and dry runs.
template <typename T>
struct NullServoHal {
  void enable(bool, u32) {}
  void write(const ServoCommand<T> (&)[k_servo_axes], u32) {}
  BusReport read(ServoFeedback<T> (&fb)[k_servo_axes], u32) {
    for (u8 i = 0; i < k_servo_axes; ++i) fb[i] = ServoFeedback<T>{};
    return BusReport{Status::Ok, k_servo_axes, 0};
  }
  void quick_stop(u32) {}
};

}  // namespace controller
}  // namespace tendril
