// What travels between the line protocol and the controller, as plain structs.
//
// The protocol layer turns a received line into a Request (parse), hands it to the controller,
// and turns the controller's Reply, status reports and events back into text (format). Neither
// side knows the other's internals: the parser never touches the arm, the controller never
// sees a character. Every quantity here is in protocol units — millimetres, degrees, mm/s,
// deg/s, per cent — because those are what a person types and reads; the controller converts
// to SI at its edge. docs/protocol.md is the user's reference for the text form.
#pragma once

#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace protocol {

// Longest line the receiver accepts, without its terminator (characters).
constexpr usize k_max_line = 96;
// Longest parameter name (characters, without the terminating NUL).
constexpr usize k_max_name = 23;
// Most numeric arguments a request carries.
constexpr usize k_max_args = 4;

// The commands. The numbers are not sent; the words are (docs/protocol.md).
enum class Verb : u8 {
  Help = 0,       // help                        list the commands
  Info = 1,       // info                        arm, firmware version, loop rate
  Params = 2,     // params                      every parameter with its value, unit, range
  Get = 3,        // get NAME
  Set = 4,        // set NAME VALUE              applied at once and stored (kept across restarts)
  Status = 5,     // status                      one status report (as the real-time '?')
  Calibrate = 6,  // calibrate                   encoders reset: the arm is at the calibration posture
  Jog = 7,        // jog MOTOR +|-|0 [DUTY_%]    manual rotation of one drive motor (the paper's menu)
  Move = 8,       // move X Y Z [SPEED_mm_s]     straight line to a Cartesian target (mm)
  Joints = 9,     // joints T1 T2 T3 [SPEED_deg_s]  synchronised joint move (deg)
  Run = 10,       // run circle xy|xz|yz | run square   the stored tracking trajectories
  Point = 11,     // point x|y|z STEP_mm         point mode: move the target by a step (teleoperation)
  Stop = 12,      // stop                        controlled stop, queue cleared, then idle/holding
  Gripper = 13,   // gripper open|close
  Clear = 14,     // clear                       acknowledge and clear a latched alarm
  Report = 15,    // report RATE_hz              push status reports at this rate (0: off)
  Estop = 16,     // estop                       emergency stop (latched; as real-time 0x18)
  Reduced = 17,   // reduced on|off              reduced-speed mode (endpoint speed capped)
};

// Bytes acted on the moment they arrive, even mid-line or with the queue full; they are taken
// out of the stream and never become part of a line.
enum class Realtime : u8 {
  StatusQuery = '?',  // send one status report now
  FeedHold = '!',     // decelerate along the path and hold there; resume continues
  Resume = '~',       // continue after a feed hold
  EmergencyStop = 0x18,  // Ctrl-X: outputs off at once, alarm latched
};

// What `selector` means, per verb:
//   Jog: the motor, 1..3.         Point: the axis, 0 x, 1 y, 2 z.
//   Run: the shape (RunShape).     Gripper / Reduced: 1 open/on, 0 close/off.
//   other verbs: 0.
enum class RunShape : u8 { CircleXy = 0, CircleXz = 1, CircleYz = 2, Square = 3 };

// Jog direction: +1, -1, or 0 (stop that motor).
template <typename T>
struct Request {
  Verb verb;
  u8 selector;
  i8 direction;           // Jog only
  u8 argc;                // numeric arguments present in arg[]
  T arg[k_max_args];      // protocol units, see Verb
  char name[k_max_name + 1];  // Get / Set: the parameter name, NUL-terminated
};

// The controller's states (docs/protocol.md describes the transitions).
enum class State : u8 {
  Uncalibrated = 0,  // after power-up: only jog, calibrate, parameters and status
  Idle = 1,          // calibrated, motors off (the worm gears hold the arm)
  Moving = 2,        // executing a queued move or joint move
  Jogging = 3,       // a motor is being turned by hand command
  Tracking = 4,      // following a stored trajectory (run)
  Holding = 5,       // position control on a fixed target (after point mode or a feed hold)
  Alarm = 6,         // a fault is latched: motors off until clear
};

// The detail an error reply or an alarm names: which joint or motor, the value and the limit,
// in protocol units (deg, deg/s, mm, mm/s, V, A as the code implies).
template <typename T>
struct Detail {
  i8 index;  // joint or motor number (1-based), 0 when none applies
  T value;
  T limit;
};

// The one reply to one request. status Ok means "ok"; anything else is "error CODE ...".
// Requests whose answer is data (get, info, params, help, status) get the data as lines
// before the final ok; the controller exposes that data through its own accessors.
// QueueFull's detail index for a line the session refused because the lines it holds while a
// reply is deferred are full (session.hpp); the limit is how many it holds.
constexpr i8 k_held_full = 1;

template <typename T>
struct Reply {
  Status status;
  Detail<T> detail;
};

// A status report: measured (from the encoders) and target positions, the state and the fault.
template <typename T>
struct StatusReport {
  State state;
  Status fault;           // the latched alarm, or Ok
  Detail<T> fault_detail;
  bool calibrated;
  bool reduced_speed;
  bool gripper_closed;
  bool feed_hold;
  u8 queued;              // motions waiting in the queue
  T joints_deg[3];        // measured theta1..theta3
  T position_mm[3];       // measured endpoint x, y, z (FK of the measured joints)
  T target_joints_deg[3]; // what the joint controllers are asked for now
  T target_mm[3];         // the endpoint target now
  T time_s;               // controller time since start
};

// One parameter as `params` and `get` show it.
//
// name and unit point into the controller's parameter table, which is in program memory on
// the AVR: there they are read only through flash_char() (the printers wrap them as FlashText,
// text.hpp), never as RAM. On the host they are ordinary strings (any string will do, as the
// tests' devices give). They stay `const char*` so that host code reads them as it always has.
template <typename T>
struct ParamInfo {
  const char* name;  // snake_case, at most k_max_name characters
  const char* unit;  // "mm", "deg/s", "V/deg", "Hz", "" ...
  T value;
  T min;
  T max;
};

// Events the controller pushes without being asked.
enum class EventKind : u8 {
  MotionComplete = 0,  // a queued motion or run finished and the arm is on its target
  AlarmRaised = 1,     // a fault latched the alarm (status and detail name it)
  Boot = 2,            // the controller started (status: ParamsCorrupt/ParamsVersion if so)
};

template <typename T>
struct Event {
  EventKind kind;
  Status status;
  Detail<T> detail;
};

}  // namespace protocol
}  // namespace tendril
