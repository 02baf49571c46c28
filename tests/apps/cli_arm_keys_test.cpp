// Teleoperation's keys alone: terminal bytes to keys (escape sequences split anywhere), keys
// to actions, and the lines the actions send.
#include <gtest/gtest.h>

#include "arm_teleop_keys.hpp"

namespace tendril::cli {
namespace {

Key ch(char c) {
  return Key{KeyKind::Char, c};
}
Key named(KeyKind k) {
  return Key{k, 0};
}

TEST(TeleopKeys, DecodesCharactersAndSequences) {
  KeyDecoder d;
  EXPECT_EQ(d.feed("wa"), (std::vector<Key>{ch('w'), ch('a')}));
  EXPECT_EQ(d.feed("\x1b[A\x1b[B\x1b[C\x1b[D"),
            (std::vector<Key>{named(KeyKind::Up), named(KeyKind::Down), named(KeyKind::Right),
                              named(KeyKind::Left)}));
  EXPECT_EQ(d.feed("\x1bOA"), std::vector<Key>{named(KeyKind::Up)});  // application mode
  EXPECT_EQ(d.feed("\x1b[5~\x1b[6~"),
            (std::vector<Key>{named(KeyKind::PageUp), named(KeyKind::PageDown)}));
  EXPECT_EQ(d.feed("\x03\x04"), (std::vector<Key>{named(KeyKind::CtrlC), named(KeyKind::CtrlD)}));
  EXPECT_EQ(d.feed("\x1b[2~"), std::vector<Key>{named(KeyKind::Other)});  // Insert
  EXPECT_EQ(d.feed("\x7f"), std::vector<Key>{named(KeyKind::Other)});
}

TEST(TeleopKeys, SequencesSplitAcrossReads) {
  const std::string seq = "x\x1b[6~y";
  // Every split point gives the same keys.
  for (std::size_t cut = 0; cut <= seq.size(); ++cut) {
    KeyDecoder d;
    std::vector<Key> keys = d.feed(seq.substr(0, cut));
    const std::vector<Key> rest = d.feed(seq.substr(cut));
    keys.insert(keys.end(), rest.begin(), rest.end());
    EXPECT_EQ(keys, (std::vector<Key>{ch('x'), named(KeyKind::PageDown), ch('y')})) << cut;
  }
}

TEST(TeleopKeys, LoneEscape) {
  KeyDecoder d;
  EXPECT_TRUE(d.feed("\x1b").empty());  // might start a sequence
  EXPECT_EQ(d.flush(), std::vector<Key>{named(KeyKind::Escape)});
  EXPECT_TRUE(d.flush().empty());
  EXPECT_EQ(d.feed("\x1bq"), (std::vector<Key>{named(KeyKind::Escape), ch('q')}));
}

TEST(TeleopKeys, MapsKeysToActions) {
  struct Case {
    Key key;
    TeleopAction action;
    int axis, sign;
  };
  const Case cases[] = {
      {ch('w'), TeleopAction::Step, 0, +1},
      {named(KeyKind::Up), TeleopAction::Step, 0, +1},
      {ch('s'), TeleopAction::Step, 0, -1},
      {named(KeyKind::Down), TeleopAction::Step, 0, -1},
      {ch('a'), TeleopAction::Step, 1, +1},
      {named(KeyKind::Left), TeleopAction::Step, 1, +1},
      {ch('d'), TeleopAction::Step, 1, -1},
      {named(KeyKind::Right), TeleopAction::Step, 1, -1},
      {ch('r'), TeleopAction::Step, 2, +1},
      {named(KeyKind::PageUp), TeleopAction::Step, 2, +1},
      {ch('f'), TeleopAction::Step, 2, -1},
      {named(KeyKind::PageDown), TeleopAction::Step, 2, -1},
      {ch('o'), TeleopAction::GripperOpen, 0, 0},
      {ch('c'), TeleopAction::GripperClose, 0, 0},
      {ch(' '), TeleopAction::Stop, 0, 0},
      {ch('q'), TeleopAction::Quit, 0, 0},
      {named(KeyKind::CtrlC), TeleopAction::Quit, 0, 0},
      {named(KeyKind::CtrlD), TeleopAction::Quit, 0, 0},
      {ch('h'), TeleopAction::Help, 0, 0},
      {ch('+'), TeleopAction::LargerStep, 0, 0},
      {ch('-'), TeleopAction::SmallerStep, 0, 0},
      {ch('z'), TeleopAction::None, 0, 0},
      {named(KeyKind::Escape), TeleopAction::None, 0, 0},
  };
  for (const Case& c : cases) {
    const TeleopCommand t = teleop_command(c.key);
    EXPECT_EQ(t.action, c.action) << "key '" << c.key.ch << "' kind "
                                  << static_cast<int>(c.key.kind);
    if (c.action == TeleopAction::Step) {
      EXPECT_EQ(t.axis, c.axis) << c.key.ch;
      EXPECT_EQ(t.sign, c.sign) << c.key.ch;
    }
  }
  EXPECT_EQ(teleop_command(ch('3')).action, TeleopAction::SetStep);
  EXPECT_EQ(teleop_command(ch('3')).step_index, 2);
}

TEST(TeleopKeys, StepSizesAndLines) {
  TeleopMapper m;
  EXPECT_DOUBLE_EQ(m.step_mm(), 5.0);  // the default
  EXPECT_EQ(m.apply(teleop_command(ch('w'))), "point x 5");
  EXPECT_EQ(m.apply(teleop_command(ch('1'))), "");
  EXPECT_EQ(m.apply(teleop_command(ch('d'))), "point y -1");
  EXPECT_EQ(m.apply(teleop_command(ch('-'))), "");  // already the smallest
  EXPECT_DOUBLE_EQ(m.step_mm(), 1.0);
  m.apply(teleop_command(ch('+')));
  m.apply(teleop_command(ch('+')));
  m.apply(teleop_command(ch('+')));  // no larger than 20
  EXPECT_DOUBLE_EQ(m.step_mm(), 20.0);
  EXPECT_EQ(m.apply(teleop_command(named(KeyKind::PageDown))), "point z -20");
  EXPECT_EQ(m.apply(teleop_command(ch('2'))), "");
  EXPECT_EQ(m.apply(teleop_command(ch('f'))), "point z -5");
  EXPECT_EQ(m.apply(teleop_command(ch('o'))), "gripper open");
  EXPECT_EQ(m.apply(teleop_command(ch('c'))), "gripper close");
  EXPECT_EQ(m.apply(teleop_command(ch(' '))), "stop");
  EXPECT_EQ(m.apply(teleop_command(ch('q'))), "");
  EXPECT_EQ(m.apply(teleop_command(ch('x'))), "");
}

}  // namespace
}  // namespace tendril::cli
