// Every fixed piece of text the protocol sends or names, in one table in program memory.
//
// On the ATmega2560 a string literal is copied into its 8 KiB of RAM at start-up; the protocol's
// messages would take 1.5 KiB of it. So they live here instead, in one object placed in program
// memory (text.hpp explains FlashText and flash_char), and are used as `texts().queue_holds`.
// Each field is a FlashChars<N>, which LineBuffer::put() reads through flash_char(): passing
// one where a RAM string is expected does not compile, so no code can read flash as RAM by
// mistake. The compiler refuses a text longer than its field.
#pragma once

#include "tendril/port/types.hpp"
#include "tendril/protocol/text.hpp"

namespace tendril {
namespace protocol {

using Tiny = FlashChars<8>;
using Word = FlashChars<20>;
using Phrase = FlashChars<40>;
using Sentence = FlashChars<64>;

struct Texts {
  Tiny empty;  // ""
  // Line heads and status keys (format.hpp).
  Tiny ok, error, event, param, help, info, status;
  Tiny key_state, key_cal, key_q, key_p, key_tq, key_tp, key_fault, key_queue, key_hold,
      key_reduced, key_grip, key_t;
  Tiny none, open, closed, unknown;
  Word states[7];  // State order
  Word motion_complete, alarm, boot;
  Word info_arm, info_version, info_protocol, info_loop_hz, info_max_line, info_report_max_hz;
  // Framing and parse errors (format.hpp).
  Phrase no_command, is_not_a_command, is_not_a_number, is_not_a_parameter;
  Tiny takes;
  Word argument_comma, arguments_comma, given_open, is_not;
  Tiny over, byte_0x;
  Word in_column;
  Phrase characters_discarded, not_printable, sent_star, texts_is_star, not_understood;
  Sentence star_malformed;
  // Parser: argument names, what they allow, keywords (parser.hpp).
  Tiny count_none, count_1, count_2, count_2_3, count_3_4, count_1_2;
  Phrase count_square, count_circle;
  Word arg_motor, arg_direction, arg_duty, arg_name, arg_value, arg_step, arg_rate, arg_shape,
      arg_plane, arg_axis, arg_state, arg_mode;
  Word arg_joint[4], arg_xyz[4];
  Word allow_motor, allow_direction, allow_percent, allow_positive, allow_shape, allow_plane,
      allow_axis, allow_grip, allow_onoff;
  Tiny shapes[2], planes[3], axes[3], grip[2], onoff[2];
  // Detail messages (error_text.hpp).
  Tiny joint, axis, motor, servo, index;
  Word endpoint;
  Tiny request, value;
  Tiny deg, mm, deg_s, deg_s2, deg_s3, mm_s, volt, percent, ms;
  Phrase argument, not_accepted, limit_open, outside, comma, required;
  Phrase target, links_reach, above_upper, below_lower, from_singular, from_base_axis, needed;
  Phrase cannot_meet, needed_comma, allowed, not_a_command, queue_holds, retry_after;
  Phrase not_allowed_while, refused_motor, turned, still_for;
  Sentence needs_calibrate, lines_wait;
  Phrase refused_alarm, latched_clear, outputs_off, over_its_limit, lags, comma_limit, driven_at,
      duty_still, effort_off, host_silent;
  Sentence not_stored, params_corrupt, params_version, expected, defaults_loaded;
  Phrase encoder_jumped, counts_at_most, possible, cycle_took, deadline, watchdog, silent_for,
      fault_flags, frames_bus, bad_frame;
};

// The table (fields in program memory on the AVR: read them only through LineBuffer::put()
// or flash_char()).
inline const Texts& texts() {
  static const Texts t __attribute__((section(".progmem.data.tendril_texts"))) = {
      {""},
      {"ok"},
      {"error "},
      {"event "},
      {"param "},
      {"help "},
      {"info "},
      {"status"},
      {"state"},
      {"cal"},
      {"q"},
      {"p"},
      {"tq"},
      {"tp"},
      {"fault"},
      {"queue"},
      {"hold"},
      {"reduced"},
      {"grip"},
      {" t="},
      {"none"},
      {"open"},
      {"closed"},
      {"unknown"},
      {{"uncalibrated"}, {"idle"}, {"moving"}, {"jogging"}, {"tracking"}, {"holding"}, {"alarm"}},
      {"motion_complete"},
      {"alarm "},
      {"boot "},
      {"arm "},
      {"version "},
      {"protocol "},
      {"loop_hz "},
      {"max_line "},
      {"report_max_hz "},
      {"no command before the checksum"},
      {" is not a command (help lists them)"},
      {" is not a number"},
      {" is not a parameter (params lists them)"},
      {" takes "},
      {" argument, "},
      {" arguments, "},
      {" given ("},
      {" is not "},
      {"over "},
      {"byte 0x"},
      {" in column "},
      {" characters, discarded"},
      {" is not printable ASCII"},
      {"sent *"},
      {", the text's is *"},
      {"not understood"},
      {"'*' must be followed by two hex digits and the end of the line"},
      {"no"},
      {"1"},
      {"2"},
      {"2 or 3"},
      {"3 or 4"},
      {"1 or 2"},
      {"1 (square has no plane)"},
      {"2 (circle needs a plane)"},
      {"MOTOR"},
      {"direction"},
      {"DUTY_%"},
      {"NAME"},
      {"VALUE"},
      {"STEP_mm"},
      {"RATE_hz"},
      {"shape"},
      {"plane"},
      {"axis"},
      {"state"},
      {"mode"},
      {{"T1"}, {"T2"}, {"T3"}, {"SPEED_deg_s"}},
      {{"X"}, {"Y"}, {"Z"}, {"SPEED_mm_s"}},
      {"1, 2 or 3"},
      {"+, - or 0"},
      {"in [0, 100]"},
      {"> 0"},
      {"circle or square"},
      {"xy, xz or yz"},
      {"x, y or z"},
      {"open or close"},
      {"on or off"},
      {{"circle"}, {"square"}},
      {{"xy"}, {"xz"}, {"yz"}},
      {{"x"}, {"y"}, {"z"}},
      {{"close"}, {"open"}},
      {{"off"}, {"on"}},
      {"J"},
      {"axis "},
      {"motor "},
      {"servo "},
      {"index "},
      {"endpoint "},
      {"request"},
      {"value "},
      {"deg"},
      {"mm"},
      {"deg/s"},
      {"deg/s^2"},
      {"deg/s^3"},
      {"mm/s"},
      {"V"},
      {"%"},
      {"ms"},
      {" argument "},
      {" not accepted"},
      {" (limit "},
      {" outside ["},
      {", "},
      {", required "},
      {"target "},
      {" from the shoulder, links reach "},
      {" above its upper limit "},
      {" below its lower limit "},
      {" from its singular angle, "},
      {" from the base axis, "},
      {" needed"},
      {"cannot meet its limits"},
      {" needed, "},
      {" allowed"},
      {"not a command (help lists them)"},
      {"queue holds "},
      {" motions, retry after motion_complete"},
      {" not allowed while "},
      {" refused: "},
      {"turned "},
      {" ago; it must stand still for "},
      {" needs calibrate first (arm at the calibration posture)"},
      {" lines wait for a reply already: this line was not run"},
      {" refused: alarm "},
      {" latched, send clear"},
      {"outputs off, send clear"},
      {" over its limit "},
      {"lags "},
      {", limit "},
      {"driven at "},
      {" duty, encoder still (threshold "},
      {"effort off by "},
      {"host silent for "},
      {"the parameters could not be stored"},
      {"stored parameters failed their checksum, defaults loaded"},
      {"stored parameters are version "},
      {", expected "},
      {", defaults loaded"},
      {"encoder jumped "},
      {" counts, at most "},
      {" possible"},
      {"cycle took "},
      {", deadline "},
      {"the watchdog restarted the controller"},
      {"silent for "},
      {"reports fault flags "},
      {" frames/s, the bus carries "},
      {"sent a frame that does not parse"},
  };
  return t;
}

}  // namespace protocol
}  // namespace tendril
