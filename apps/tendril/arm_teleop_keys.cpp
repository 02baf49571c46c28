// Teleoperation's keys (arm_teleop_keys.hpp): terminal bytes to keys, keys to arm commands.
#include "arm_teleop_keys.hpp"

#include "output.hpp"

namespace tendril::cli {

namespace {

constexpr char k_esc = '\x1b';

// The key of a complete escape sequence `seq` (ESC included).
Key sequence_key(std::string_view seq) {
  const auto named = [](KeyKind k) { return Key{k, 0}; };
  if (seq.size() == 3 && (seq[1] == '[' || seq[1] == 'O')) {
    switch (seq[2]) {
      case 'A':
        return named(KeyKind::Up);
      case 'B':
        return named(KeyKind::Down);
      case 'C':
        return named(KeyKind::Right);
      case 'D':
        return named(KeyKind::Left);
      default:
        break;
    }
  }
  if (seq == "\x1b[5~") return named(KeyKind::PageUp);
  if (seq == "\x1b[6~") return named(KeyKind::PageDown);
  return named(KeyKind::Other);
}

// Length of the escape sequence at the start of `s` (which starts with ESC): 0 when it is not
// finished yet, 1 for a lone ESC.
std::size_t sequence_length(std::string_view s) {
  if (s.size() < 2) return 0;
  if (s[1] == 'O') return s.size() >= 3 ? 3 : 0;
  if (s[1] != '[') return 1;
  // CSI: parameter bytes 0x30-0x3F, then one final byte 0x40-0x7E.
  for (std::size_t i = 2; i < s.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c >= 0x40 && c <= 0x7E) return i + 1;
    if (c < 0x20 || c > 0x3F) return i;  // broken: end it before this byte
  }
  return 0;
}

Key plain_key(char c) {
  if (c == '\x03') return Key{KeyKind::CtrlC, 0};
  if (c == '\x04') return Key{KeyKind::CtrlD, 0};
  if (c >= 0x20 && c < 0x7F) return Key{KeyKind::Char, c};
  return Key{KeyKind::Other, 0};
}

}  // namespace

std::vector<Key> KeyDecoder::feed(std::string_view bytes) {
  pending_.append(bytes);
  std::vector<Key> keys;
  std::size_t i = 0;
  while (i < pending_.size()) {
    if (pending_[i] != k_esc) {
      keys.push_back(plain_key(pending_[i]));
      ++i;
      continue;
    }
    const std::string_view rest = std::string_view(pending_).substr(i);
    const std::size_t n = sequence_length(rest);
    if (n == 0) break;  // wait for the rest of the sequence
    keys.push_back(n == 1 ? Key{KeyKind::Escape, 0} : sequence_key(rest.substr(0, n)));
    i += n;
  }
  pending_.erase(0, i);
  return keys;
}

std::vector<Key> KeyDecoder::flush() {
  std::vector<Key> keys;
  if (!pending_.empty()) {
    keys.push_back(pending_ == std::string(1, k_esc) ? Key{KeyKind::Escape, 0}
                                                     : Key{KeyKind::Other, 0});
    pending_.clear();
  }
  return keys;
}

TeleopCommand teleop_command(const Key& key) {
  const auto step = [](int axis, int sign) {
    return TeleopCommand{TeleopAction::Step, axis, sign, 0};
  };
  const auto act = [](TeleopAction a) { return TeleopCommand{a, 0, 0, 0}; };
  switch (key.kind) {
    case KeyKind::Up:
      return step(0, +1);
    case KeyKind::Down:
      return step(0, -1);
    case KeyKind::Left:
      return step(1, +1);
    case KeyKind::Right:
      return step(1, -1);
    case KeyKind::PageUp:
      return step(2, +1);
    case KeyKind::PageDown:
      return step(2, -1);
    case KeyKind::CtrlC:
    case KeyKind::CtrlD:
      return act(TeleopAction::Quit);
    case KeyKind::Escape:
    case KeyKind::Other:
      return act(TeleopAction::None);
    case KeyKind::Char:
      break;
  }
  switch (key.ch) {
    case 'w':
    case 'W':
      return step(0, +1);
    case 's':
    case 'S':
      return step(0, -1);
    case 'a':
    case 'A':
      return step(1, +1);
    case 'd':
    case 'D':
      return step(1, -1);
    case 'r':
    case 'R':
      return step(2, +1);
    case 'f':
    case 'F':
      return step(2, -1);
    case '1':
    case '2':
    case '3':
      return TeleopCommand{TeleopAction::SetStep, 0, 0, key.ch - '1'};
    case '+':
    case ']':
    case '=':
      return act(TeleopAction::LargerStep);
    case '-':
    case '[':
      return act(TeleopAction::SmallerStep);
    case 'o':
    case 'O':
      return act(TeleopAction::GripperOpen);
    case 'c':
    case 'C':
      return act(TeleopAction::GripperClose);
    case ' ':
      return act(TeleopAction::Stop);
    case 'h':
    case 'H':
    case '?':
      return act(TeleopAction::Help);
    case 'q':
    case 'Q':
      return act(TeleopAction::Quit);
    default:
      return act(TeleopAction::None);
  }
}

std::string TeleopMapper::apply(const TeleopCommand& c) {
  const int last = static_cast<int>(k_teleop_steps_mm.size()) - 1;
  switch (c.action) {
    case TeleopAction::Step: {
      static const char* const axes[] = {"x", "y", "z"};
      return std::string("point ") + axes[c.axis] + " " + num(c.sign * step_mm());
    }
    case TeleopAction::SetStep:
      if (c.step_index >= 0 && c.step_index <= last) step_ = c.step_index;
      return "";
    case TeleopAction::LargerStep:
      if (step_ < last) ++step_;
      return "";
    case TeleopAction::SmallerStep:
      if (step_ > 0) --step_;
      return "";
    case TeleopAction::GripperOpen:
      return "gripper open";
    case TeleopAction::GripperClose:
      return "gripper close";
    case TeleopAction::Stop:
      return "stop";
    case TeleopAction::None:
    case TeleopAction::Help:
    case TeleopAction::Quit:
      return "";
  }
  return "";
}

std::string teleop_help() {
  return "keys: arrows or w/s +-x, a/d +-y, PgUp/PgDn or r/f +-z; 1/2/3 step 1/5/20 mm, +/- "
         "larger/smaller; o/c gripper open/close; space stop; h help; q quit";
}

}  // namespace tendril::cli
