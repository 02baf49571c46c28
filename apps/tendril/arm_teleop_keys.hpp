// Teleoperation's keys: bytes from a terminal decoded into keys, and keys mapped to what the
// arm should do. Kept apart from the terminal and the link so that both can be tested alone.
//
// The keyboard point mode of the paper (section 8.4): each key steps the endpoint target along
// one base-frame axis by the current step (1, 5 or 20 mm), the controller's `point x|y|z STEP`.
//
//   x  forward / back   up, down arrows    or w / s
//   y  left / right     left, right arrows or a / d      (+y is to the arm's left)
//   z  up / down        Page Up, Page Down or r / f
//   step 1 / 5 / 20 mm  1, 2, 3; + (or ]) a larger step, - (or [) a smaller one
//   gripper             o open, c close
//   stop                space (controlled stop; the next step starts point mode again)
//   help                h or ?
//   quit                q, Ctrl-C, Ctrl-D (and the end of the input)
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace tendril::cli {

// A key as the decoder sees it: a printable character, or a named special key.
enum class KeyKind { Char, Up, Down, Left, Right, PageUp, PageDown, Escape, CtrlC, CtrlD, Other };

struct Key {
  KeyKind kind = KeyKind::Other;
  char ch = 0;  // for Char

  bool operator==(const Key& o) const { return kind == o.kind && ch == o.ch; }
};

// Turns terminal bytes into keys, including ANSI escape sequences (ESC [ A, ESC O A,
// ESC [ 5 ~ ...) that may arrive split across reads. A lone ESC followed by anything that
// starts no sequence is Escape; unknown sequences are Other.
class KeyDecoder {
 public:
  // Decodes `bytes`; an unfinished escape sequence waits for the next call.
  std::vector<Key> feed(std::string_view bytes);
  // Ends an unfinished sequence (e.g. no byte followed ESC for a while): a lone ESC is Escape.
  std::vector<Key> flush();

 private:
  std::string pending_;
};

enum class TeleopAction {
  None,         // a key that means nothing
  Step,         // move the target: axis (0 x, 1 y, 2 z) and sign
  SetStep,      // step size: step_index
  LargerStep,   // the next larger step size
  SmallerStep,  // the next smaller step size
  GripperOpen,
  GripperClose,
  Stop,
  Help,
  Quit,
};

struct TeleopCommand {
  TeleopAction action = TeleopAction::None;
  int axis = 0;        // Step: 0 x, 1 y, 2 z
  int sign = 0;        // Step: +1 or -1
  int step_index = 0;  // SetStep: index into k_teleop_steps_mm
};

// The step sizes the keys 1, 2, 3 choose (mm).
inline constexpr std::array<double, 3> k_teleop_steps_mm = {1.0, 5.0, 20.0};
// The step teleop starts with (index into k_teleop_steps_mm).
inline constexpr int k_teleop_default_step = 1;

// What a key asks for (table at the top of the file).
TeleopCommand teleop_command(const Key& key);

// The state the keys change on the host side (the step size), and the protocol line a command
// sends: "point x 5", "gripper open", "stop"; "" when it sends nothing.
class TeleopMapper {
 public:
  // Applies `c` to the step size; returns the line to send ("" for none).
  std::string apply(const TeleopCommand& c);
  double step_mm() const { return k_teleop_steps_mm[static_cast<std::size_t>(step_)]; }

 private:
  int step_ = k_teleop_default_step;
};

// The key legend, one line.
std::string teleop_help();

}  // namespace tendril::cli
