// The LingXtend arm's command language: its verbs, the request the parser fills, the status
// report, the command table (`help`, the parser's words) and the texts its messages use.
//
// The LingXtend grammar shares the line reader, checksums, numbers, parameter, info and error
// framing with the worm arm's (session.hpp, format.hpp); what differs is here and in
// lingxtend_parser.hpp, lingxtend_format.hpp and lingxtend_grammar.hpp. Quantities are in
// protocol units: mm for the sliders and positions, deg for the joints and angles.
//
// Axis numbers in a Detail (docs/protocol.md, "LingXtend"): 1 slider 1, 2 slider 2, 3..6
// theta1..theta4, 7 the sliders' gap, 8 the links' elevation, 9 the arm's top (ducking), 10
// the tool's drift, 0 none. Rate limits (code 300) add 10 for an acceleration (11..16).
//
// The tables live in program memory on the AVR like the worm arm's (commands.hpp, texts.hpp);
// read them only through LineBuffer::put() and flash_char().
#pragma once

#include "tendril/port/types.hpp"
#include "tendril/protocol/commands.hpp"
#include "tendril/protocol/messages.hpp"
#include "tendril/protocol/text.hpp"
#include "tendril/protocol/texts.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace protocol {
namespace lx {

// Most numeric arguments a LingXtend request carries (joints, calibrate, duck: six).
constexpr usize k_max_args = 6;

// The commands, in table order. The numbers are not sent; the words are.
enum class Verb : u8 {
  Help = 0,
  Info = 1,
  Params = 2,
  Get = 3,
  Set = 4,
  Status = 5,
  Report = 6,
  Calibrate = 7,  // calibrate [S1 S2 TH1 TH2 TH3 TH4]: the drives' readings are this pose
  Joints = 8,     // joints S1 S2 TH1 TH2 TH3 TH4: synchronised S-curves (mm, deg)
  Move = 9,       // move X Y Z [PITCH ROLL] [scurve|linear10]: the tool tip to a point (mm)
  Rotate = 10,    // rotate SWEEP [PITCH_CHANGE]: turn the tool about its tip (deg)
  Duck = 11,      // duck X Y Z BAR_Z BAR_X0 BAR_X1: pass under a bar to a point (mm)
  Hold = 12,      // hold: keep the tool's pose fixed in the world while the base moves
  Base = 13,      // base X Y YAW: the mobile base's pose in the world (mm, deg)
  Stop = 14,
  Clear = 15,
  Estop = 16,
};

constexpr usize k_command_count = 17;

// How `move` gets there (Request::selector).
enum class MoveMode : u8 {
  SCurve = 0,    // the straight line, one S-curve along it, IK every cycle
  Linear10 = 1,  // the paper's: 10 points on the line, a joint-space S-curve between each
};

template <typename T>
struct Request {
  Verb verb;
  u8 selector;  // Move: MoveMode
  u8 argc;      // numeric arguments present in arg[]
  T arg[k_max_args];
  char name[k_max_name + 1];  // Get / Set
};

// A status report: the measured and target inputs and tool tip, the state and the fault.
template <typename T>
struct StatusReport {
  State state;
  Status fault;  // the latched alarm, or Ok
  Detail<T> fault_detail;
  bool calibrated;
  bool holding_pose;   // `hold` is keeping the tool's world pose
  T joints[6];         // measured s1, s2 (mm), theta1..theta4 (deg)
  T position_mm[3];    // measured tool tip (FK of the measured inputs)
  T target_joints[6];  // the setpoints now
  T target_mm[3];      // the tool tip of the setpoints
  T base[3];           // the base's last pose: x, y (mm), yaw (deg)
  T time_s;            // controller time since start
};

// The command with Verb value i. Fields in program memory: read them through the accessors.
inline const CommandSpec& command_spec(usize i) {
  static const CommandSpec table[k_command_count] __attribute__((
      section(".progmem.data.tendril_lx_commands"))) = {
      {"help", "", "list the commands"},
      {"info", "", "arm, firmware version, protocol, loop rate"},
      {"params", "", "every parameter: value, unit, range"},
      {"get", "NAME", "one parameter"},
      {"set", "NAME VALUE", "change a parameter (applied at once)"},
      {"status", "", "one status report"},
      {"report", "RATE_hz", "push status reports at 0..100 Hz (0: off)"},
      {"calibrate", "[S1 S2 TH1 TH2 TH3 TH4]", "the drives stand at the reference (or this) pose"},
      {"joints", "S1 S2 TH1 TH2 TH3 TH4", "synchronised move of the six inputs (mm, deg)"},
      {"move", "X Y Z [PITCH ROLL] [MODE]", "tool tip along a line (mm, deg; scurve|linear10)"},
      {"rotate", "SWEEP [PITCH_CHANGE]", "turn the tool about its fixed tip (deg)"},
      {"duck", "X Y Z BAR_Z BAR_X0 BAR_X1", "pass under a bar to a point (mm)"},
      {"hold", "", "keep the tool's world pose while the base moves"},
      {"base", "X Y YAW", "the mobile base's pose in the world (mm, deg)"},
      {"stop", "", "controlled stop along the path, then idle"},
      {"clear", "", "acknowledge and clear a latched alarm"},
      {"estop", "", "emergency stop: quick stop, alarm latched"},
  };
  return table[i < k_command_count ? i : 0];
}

inline FlashText command_word(usize i) {
  return FlashText{command_spec(i).word};
}
inline FlashText command_args(usize i) {
  return FlashText{command_spec(i).args};
}

// The word of a verb (found by argument-dependent lookup from the shared error messages).
inline FlashText verb_word(Verb v) {
  return command_word(static_cast<usize>(v));
}
inline bool is_set_verb(Verb v) {
  return v == Verb::Set;
}

// The texts of the LingXtend messages and arguments (program memory on the AVR).
struct LxTexts {
  Word axis[11];  // by axis number, 0..10 (see the top of this file)
  Tiny unit_mm, unit_deg;
  Tiny key_base;  // status report key
  Tiny count_none, count_0_6, count_3, count_6, count_1_2, count_3_6;
  Word arg_joint[6], arg_xyz[5], arg_duck[6], arg_base[3], arg_rotate[2], arg_mode;
  Word allow_mode;
  Word modes[2];
  Phrase at, beyond_limit, below_limit, lags, comma_limit, not_finite;
  Phrase needs, reaches, cannot_meet, needed, allowed, per_s, per_s2;
  Phrase servo_silent, servo_fault, error_code, storm, bad_frame, bus;
  Phrase clear_refused, top_above, drifts;
  Phrase across, apex_at, apex_high, apex_lowest, apex_highest, not_enabled;
  Phrase bus_silent, bus_fault, bus_bad_frame;
};

inline const LxTexts& lx_texts() {
  static const LxTexts t __attribute__((section(".progmem.data.tendril_lx_texts"))) = {
      {{""},
       {"slider 1"},
       {"slider 2"},
       {"theta1"},
       {"theta2"},
       {"theta3"},
       {"theta4"},
       {"slider gap"},
       {"link elevation"},
       {"arm top"},
       {"tool drift"}},
      {"mm"},
      {"deg"},
      {"base"},
      {"no"},
      {"0 or 6"},
      {"3"},
      {"6"},
      {"1 or 2"},
      {"3 to 6"},
      {{"S1_mm"}, {"S2_mm"}, {"TH1_deg"}, {"TH2_deg"}, {"TH3_deg"}, {"TH4_deg"}},
      {{"X_mm"}, {"Y_mm"}, {"Z_mm"}, {"PITCH_deg"}, {"ROLL_deg"}},
      {{"X_mm"}, {"Y_mm"}, {"Z_mm"}, {"BAR_Z_mm"}, {"BAR_X0_mm"}, {"BAR_X1_mm"}},
      {{"X_mm"}, {"Y_mm"}, {"YAW_deg"}},
      {{"SWEEP_deg"}, {"PITCH_CHANGE_deg"}},
      {"MODE"},
      {"scurve or linear10"},
      {{"scurve"}, {"linear10"}},
      {" at "},
      {" beyond its limit "},
      {" below its limit "},
      {" lags "},
      {", limit "},
      {" reports a value that is not finite"},
      {"target lies "},
      {", the arm reaches "},
      {" cannot meet its limits"},
      {" needs "},
      {", allowed "},
      {"/s"},
      {"/s^2"},
      {" servo stopped answering"},
      {" servo reports a fault"},
      {", error code 0x"},
      {" frame storm, over the bus capacity"},
      {" servo sent a frame that does not parse"},
      {"bus"},
      {"clear refused: "},
      {" above the ceiling "},
      {" would drift "},
      {" across the rail"},
      {"target puts the linkage apex "},
      {" high"},
      {", below its lowest "},
      {", above its highest "},
      {" servo is not in operation enabled"},
      {": the drives stopped answering"},
      {": a drive reports a fault"},
      {" received input that is not a frame"},
  };
  return t;
}

// The name of axis number a ("slider 2", "theta3"; "" for 0 or out of range).
inline const Word& axis_name(i8 a) {
  const LxTexts& x = lx_texts();
  return x.axis[a >= 0 && a <= 10 ? a : 0];
}

// Whether axis number a is measured in mm (sliders, gap, heights, drift) rather than deg.
inline bool axis_in_mm(i8 a) {
  return a == 1 || a == 2 || a == 7 || a == 9 || a == 10;
}

}  // namespace lx
}  // namespace protocol
}  // namespace tendril
