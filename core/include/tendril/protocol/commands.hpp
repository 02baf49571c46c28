// The command words, their arguments and one-line descriptions, in Verb order.
//
// One table serves the parser (the words), `help` (usage and description) and the error
// messages (usage on a wrong argument count). docs/protocol.md describes each command fully.
// The tables live in program memory on the AVR (sections .progmem.data.*, 8 KiB of RAM being
// scarce there; one section per table, so that each stays its own object where the compiler
// merges the copies of inline functions' statics): their characters are read only through
// flash_char() (text.hpp).
#pragma once

#include "tendril/port/types.hpp"
#include "tendril/protocol/messages.hpp"
#include "tendril/protocol/text.hpp"

namespace tendril {
namespace protocol {

// Fixed-size fields, so that a whole table is one object in program memory.
struct CommandSpec {
  char word[10];  // lower case, as typed (any case is accepted)
  char args[26];  // the arguments as `help` shows them; "" for none
  char text[56];  // what the command does
};

// Number of commands (the Verb values 0..k_command_count-1).
constexpr usize k_command_count = 18;

// The command with Verb value i (i < k_command_count). Its fields are in program memory: read
// them through command_word() and the other accessors below, never directly.
inline const CommandSpec& command_spec(usize i) {
  static const CommandSpec table[k_command_count]
      __attribute__((section(".progmem.data.tendril_commands"))) = {
          {"help", "", "list the commands"},
          {"info", "", "arm, firmware version, protocol, loop rate"},
          {"params", "", "every parameter: value, unit, range"},
          {"get", "NAME", "one parameter"},
          {"set", "NAME VALUE", "change a parameter (applied and stored)"},
          {"status", "", "one status report"},
          {"calibrate", "", "reset the encoders: arm at the calibration posture"},
          {"jog", "MOTOR +|-|0 [DUTY_%]", "turn one drive motor (0 stops it)"},
          {"move", "X Y Z [SPEED_mm_s]", "straight line to a Cartesian target (mm)"},
          {"joints", "T1 T2 T3 [SPEED_deg_s]", "synchronised joint move (deg)"},
          {"run", "circle xy|xz|yz | square", "follow a stored tracking trajectory"},
          {"point", "x|y|z STEP_mm", "point mode: step the target along an axis"},
          {"stop", "", "controlled stop, queue cleared"},
          {"gripper", "open|close", "open or close the gripper"},
          {"clear", "", "acknowledge and clear a latched alarm"},
          {"report", "RATE_hz", "push status reports at 0..100 Hz (0: off)"},
          {"estop", "", "emergency stop: outputs off, alarm latched"},
          {"reduced", "on|off", "reduced-speed mode"},
      };
  return table[i < k_command_count ? i : 0];
}

// The word of command i, e.g. "move".
inline FlashText command_word(usize i) {
  return FlashText{command_spec(i).word};
}
// Its arguments as `help` shows them, e.g. "X Y Z [SPEED_mm_s]" ("" for none).
inline FlashText command_args(usize i) {
  return FlashText{command_spec(i).args};
}
// What it does.
inline FlashText command_text(usize i) {
  return FlashText{command_spec(i).text};
}

// The word of a verb, e.g. "move".
inline FlashText verb_word(Verb v) {
  return command_word(static_cast<usize>(v));
}

// True for the verbs that make the arm move or change what drives it: the ones a line must
// parse as exactly to reach the controller's motion paths.
inline bool is_motion_verb(Verb v) {
  return v == Verb::Calibrate || v == Verb::Jog || v == Verb::Move || v == Verb::Joints ||
         v == Verb::Run || v == Verb::Point || v == Verb::Gripper;
}

// The real-time bytes as `help` lists them after the commands (fields in program memory, as
// above).
constexpr usize k_realtime_help_count = 4;
inline const CommandSpec& realtime_help(usize i) {
  static const CommandSpec table[k_realtime_help_count]
      __attribute__((section(".progmem.data.tendril_realtime_help"))) = {
          {"?", "", "status report now (real-time byte)"},
          {"!", "", "feed hold: stop along the path and hold (real-time)"},
          {"~", "", "resume after a feed hold (real-time)"},
          {"ctrl-x", "", "emergency stop, byte 0x18 (real-time)"},
      };
  return table[i < k_realtime_help_count ? i : 0];
}

}  // namespace protocol
}  // namespace tendril
