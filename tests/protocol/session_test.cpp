// The session with a fake controller: one final reply per line, data lines before the ok,
// what reaches the controller and what does not, real-time bytes, checksummed replies, the
// report rate, events, and a long seeded random stream checked against the reference parser.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "fake_device.hpp"
#include "reference_parser.hpp"
#include "support/sweep.hpp"
#include "tendril/protocol/session.hpp"

namespace tendril::protocol {
namespace {

using test::FakeDevice;
using test::LineSink;
using V = std::vector<std::string>;

template <typename T>
struct Rig {
  FakeDevice<T> dev;
  LineSink sink;
  Session<T, FakeDevice<T>, LineSink> session{dev, sink};

  // The lines written while these bytes were received.
  V send(const std::string& bytes, u32 now_us = 0) {
    const std::size_t before = sink.lines.size();
    for (char c : bytes) session.receive(static_cast<u8>(c), now_us);
    EXPECT_EQ(sink.framing_errors, 0);
    return V(sink.lines.begin() + static_cast<long>(before), sink.lines.end());
  }
  V tick(u32 now_us) {
    const std::size_t before = sink.lines.size();
    session.tick(now_us);
    return V(sink.lines.begin() + static_cast<long>(before), sink.lines.end());
  }
};

template <typename T>
class ProtocolSession : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(ProtocolSession, Scalars);

std::string with_checksum(const std::string& text) {
  unsigned x = 0;
  for (char c : text) x ^= static_cast<unsigned char>(c);
  char hh[4];
  std::snprintf(hh, sizeof(hh), "%02X", x);
  return text + "*" + hh;
}

TYPED_TEST(ProtocolSession, QueriesAnswerWithDataLinesThenOk) {
  using T = TypeParam;
  Rig<T> r;
  V out = r.send("help\n");
  ASSERT_EQ(out.size(), k_help_lines + 1);
  for (usize i = 0; i < k_help_lines; ++i) EXPECT_EQ(out[i].rfind("help ", 0), 0u) << out[i];
  EXPECT_EQ(out.back(), "ok");
  EXPECT_EQ(out[8], "help move X Y Z [SPEED_mm_s]: straight line to a Cartesian target (mm)");

  out = r.send("info\n");
  EXPECT_EQ(out, (V{"info arm worm3dof", "info version 0.1.0", "info protocol 1",
                    "info loop_hz 100", "info max_line 96", "info report_max_hz 100", "ok"}));
  out = r.send("params\n");
  EXPECT_EQ(out,
            (V{"param kp_v_per_deg 200 V/deg [0, 500]", "param max_speed_mm_s 50 mm/s [1, 120]",
               "param filter_s 0.002 s [0, 0.1]", "param encoder_counts 44 - [1, 10000]", "ok"}));
  EXPECT_EQ(r.send("get MAX_speed_mm_s\n"), (V{"param max_speed_mm_s 50 mm/s [1, 120]", "ok"}));
  EXPECT_EQ(r.send("get nothing\n"),
            V{"error 406 unknown_parameter: 'nothing' is not a parameter (params lists them)"});
  r.dev.report.state = State::Holding;
  r.dev.report.time_s = T(1.5);
  out = r.send("status\n");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].rfind("status state=holding ", 0), 0u) << out[0];
  EXPECT_NE(out[0].find(" t=1.500"), std::string::npos) << out[0];
  EXPECT_EQ(out[1], "ok");
  EXPECT_TRUE(r.dev.handled.empty()) << "queries never reach handle()";
}

TYPED_TEST(ProtocolSession, CommandsGoToTheControllerAndItsReplyIsTheFinalLine) {
  using T = TypeParam;
  Rig<T> r;
  EXPECT_EQ(r.send("move 475 0 600 20\r\n"), V{"ok"});
  ASSERT_EQ(r.dev.handled.size(), 1u);
  EXPECT_EQ(r.dev.handled[0].verb, Verb::Move);
  EXPECT_EQ(r.dev.handled[0].argc, 4);
  EXPECT_EQ(r.dev.handled[0].arg[0], T(475));
  EXPECT_EQ(r.dev.handled[0].arg[3], T(20));

  r.dev.reply = Reply<T>{Status::JointLimit, Detail<T>{3, T(-33.7), T(-35)}};
  EXPECT_EQ(r.send("joints 0 90 -33.7\n"),
            V{"error 201 joint_limit: J3 -33.70 deg above its upper limit -35.00 deg"});
  r.dev.reply = Reply<T>{Status::NotAllowed, {}};
  r.dev.report.state = State::Uncalibrated;
  EXPECT_EQ(r.send("run circle xy\n"),
            V{"error 404 not_allowed: run not allowed while uncalibrated"});
  r.dev.reply = Reply<T>{Status::AlarmLatched, {}};
  r.dev.report.fault = Status::Stall;
  EXPECT_EQ(r.send("point z 5\n"),
            V{"error 500 alarm_latched: point refused: alarm 513 stall latched, send clear"});
  r.dev.reply = Reply<T>{Status::QueueFull, Detail<T>{0, T(8), T(8)}};
  EXPECT_EQ(r.send("move 1 2 3\n"),
            V{"error 403 queue_full: queue holds 8 motions, retry after motion_complete"});
  // set goes to the controller; its refusal quotes the parameter's range.
  r.dev.reply = Reply<T>{Status::InvalidArgument, Detail<T>{0, T(900), T(500)}};
  EXPECT_EQ(r.send("set kp_v_per_deg 900\n"),
            V{"error 100 invalid_argument: kp_v_per_deg 900 outside [0, 500] V/deg"});
  EXPECT_STREQ(r.dev.handled.back().name, "kp_v_per_deg");
  EXPECT_EQ(r.dev.handled.back().arg[0], T(900));
  r.dev.reply = Reply<T>{Status::UnknownParameter, {}};
  EXPECT_EQ(r.send("set nope 1\n"),
            V{"error 406 unknown_parameter: 'nope' is not a parameter (params lists them)"});
  r.dev.reply = Reply<T>{Status::Ok, {}};
  for (const char* line : {"calibrate", "jog 1 + 50", "stop", "gripper close", "clear", "estop",
                           "reduced on", "run square", "set filter_s 0.01"}) {
    const std::size_t before = r.dev.handled.size();
    EXPECT_EQ(r.send(std::string(line) + "\n"), V{"ok"}) << line;
    EXPECT_EQ(r.dev.handled.size(), before + 1) << line;
  }
}

TYPED_TEST(ProtocolSession, ProtocolErrorsNeverReachTheController) {
  using T = TypeParam;
  Rig<T> r;
  std::string xor_status = with_checksum("status");
  const std::string hh = xor_status.substr(xor_status.size() - 2);
  const std::string wrong = hh == "00" ? "01" : "00";
  const std::pair<std::string, std::string> cases[] = {
      {"fly 1 2", "error 400 unknown_command: 'fly' is not a command (help lists them)"},
      {"abcdefghijklmnopqrstuvwxyz0123",
       "error 400 unknown_command: 'abcdefghijklmnopqrstuvwx...' is not a command (help lists "
       "them)"},
      {"*00", "error 400 unknown_command: no command before the checksum"},
      {"move 1 2",
       "error 100 invalid_argument: move takes 3 or 4 arguments, 2 given (move X Y Z "
       "[SPEED_mm_s])"},
      {"get", "error 100 invalid_argument: get takes 1 argument, 0 given (get NAME)"},
      {"status 1", "error 100 invalid_argument: status takes no arguments, 1 given (status)"},
      {"run circle",
       "error 100 invalid_argument: run takes 2 (circle needs a plane) arguments, "
       "1 given (run circle xy|xz|yz | square)"},
      {"move 1 nan 3", "error 100 invalid_argument: move Y: 'nan' is not a number"},
      {"jog 4 +", "error 100 invalid_argument: jog MOTOR: '4' is not 1, 2 or 3"},
      {"move 1 2 3 -5", "error 100 invalid_argument: move SPEED_mm_s: '-5' is not > 0"},
      {"report 500", "error 100 invalid_argument: report RATE_hz: '500' is not in [0, 100]"},
      {"get kp-v",
       "error 406 unknown_parameter: get NAME: 'kp-v' is not a parameter (params lists them)"},
      {std::string(k_max_line + 1, 'm'), "error 402 line_too_long: over 96 characters, discarded"},
      {"go\x01", "error 100 invalid_argument: byte 0x01 in column 3 is not printable ASCII"},
      {"status*" + wrong + "", "error 401 bad_checksum: sent *" + wrong + ", the text's is *" + hh},
      {"status*0",
       "error 401 bad_checksum: '*' must be followed by two hex digits and the end "
       "of the line"},
  };
  for (const auto& [line, reply] : cases) {
    const V out = r.send(line + "\n");
    ASSERT_EQ(out.size(), 1u) << line;
    // A line that carried '*' is answered with a checksum.
    const bool star = line.find('*') != std::string::npos;
    EXPECT_EQ(out[0], star ? with_checksum(reply) : reply) << line;
  }
  EXPECT_TRUE(r.dev.handled.empty());
  EXPECT_TRUE(r.dev.realtime_bytes.empty());
}

TYPED_TEST(ProtocolSession, RealtimeBytesActAtOnceAndTheLineStillCounts) {
  using T = TypeParam;
  Rig<T> r;
  V out = r.send("mo?ve 1 2!");
  ASSERT_EQ(out.size(), 1u) << "'?' answers at once, mid-line";
  EXPECT_EQ(out[0].rfind("status state=", 0), 0u);
  EXPECT_EQ(r.dev.realtime_bytes, std::vector<Realtime>{Realtime::FeedHold});
  out = r.send(" 3~\x18\n");
  EXPECT_EQ(out, V{"ok"});
  EXPECT_EQ(r.dev.realtime_bytes,
            (std::vector<Realtime>{Realtime::FeedHold, Realtime::Resume, Realtime::EmergencyStop}));
  ASSERT_EQ(r.dev.handled.size(), 1u);
  EXPECT_EQ(r.dev.handled[0].verb, Verb::Move);
  EXPECT_EQ(r.dev.handled[0].arg[2], T(3));
  EXPECT_EQ(r.send("?"), V{r.sink.lines[0]}) << "no ok for a real-time byte";
  EXPECT_EQ(r.send("?\n"), V{r.sink.lines[0]}) << "nor for the empty line it leaves";
}

TYPED_TEST(ProtocolSession, TerminatorsBlankLinesAndOverLongLines) {
  using T = TypeParam;
  Rig<T> r;
  EXPECT_EQ(r.send("stop\rstop\nstop\r\n\r\n  \t\n\n"), (V{"ok", "ok", "ok"}));
  const V out = r.send(std::string(300, 'x') + "\nstop\n");
  EXPECT_EQ(out, (V{"error 402 line_too_long: over 96 characters, discarded", "ok"}));
}

TYPED_TEST(ProtocolSession, ChecksummedLinesGetChecksummedLines) {
  using T = TypeParam;
  Rig<T> r;
  EXPECT_EQ(r.send(with_checksum("get filter_s") + "\n"),
            (V{with_checksum("param filter_s 0.002 s [0, 0.1]"), "ok*04"}));
  EXPECT_TRUE(r.session.checksum_replies());
  r.dev.events.push_back(Event<T>{EventKind::MotionComplete, Status::Ok, {}});
  EXPECT_EQ(r.tick(0), V{with_checksum("event motion_complete")}) << "pushed lines follow";
  const V st = r.send("?");
  ASSERT_EQ(st.size(), 1u);
  const std::string body = st[0].substr(0, st[0].size() - 3);
  EXPECT_EQ(st[0], with_checksum(body));
  EXPECT_EQ(r.send("stop\n"), V{"ok"}) << "a plain line: plain replies again";
  EXPECT_FALSE(r.session.checksum_replies());
  EXPECT_EQ(r.send(std::string("StOp*") + "\n").size(), 1u);
}

TYPED_TEST(ProtocolSession, ReportsAtTheRequestedRate) {
  using T = TypeParam;
  for (const u32 start : {0u, 0xfff00000u}) {  // the second run wraps the microsecond clock
    Rig<T> r;
    EXPECT_EQ(r.send("report 10\n", start), V{"ok"});
    EXPECT_EQ(r.session.report_hz(), T(10));
    int reports = 0;
    for (u32 t = 0; t < 1000000; t += 1000) {
      for (const std::string& l : r.tick(start + t)) reports += l.rfind("status ", 0) == 0;
    }
    EXPECT_EQ(reports, 10) << "10 Hz over one second of 1 ms ticks, from " << start;
    EXPECT_EQ(r.send("report 0\n", start + 1000000), V{"ok"});
    for (u32 t = 1000000; t < 2000000; t += 1000) EXPECT_TRUE(r.tick(start + t).empty());
    EXPECT_EQ(r.send("report 100.5\n"),
              V{"error 100 invalid_argument: report RATE_hz: '100.5' is not in [0, 100]"});
    EXPECT_EQ(r.session.report_hz(), T(0));
    EXPECT_TRUE(r.dev.handled.empty()) << "report is the session's own";
  }
  Rig<T> r;
  r.send("report 100\n");
  int reports = 0;
  for (u32 t = 0; t < 1000000; t += 250) reports += static_cast<int>(r.tick(t).size());
  EXPECT_EQ(reports, 100);
  r.send("report 1\n", 0);
  EXPECT_EQ(r.tick(5000000).size(), 1u) << "after a stall it does not catch up";
  EXPECT_EQ(r.tick(5000001).size(), 0u);
}

TYPED_TEST(ProtocolSession, EventsAreDrained) {
  using T = TypeParam;
  Rig<T> r;
  r.dev.events.push_back(Event<T>{EventKind::Boot, Status::Ok, {}});
  r.dev.events.push_back(Event<T>{EventKind::AlarmRaised, Status::Stall, {2, T(85), T(80)}});
  r.dev.events.push_back(Event<T>{EventKind::MotionComplete, Status::Ok, {}});
  EXPECT_EQ(r.tick(0),
            (V{"event boot worm3dof 0.1.0",
               "event alarm 513 stall: motor 2 driven at 85.00 % duty, encoder still (threshold "
               "80.00 %)",
               "event motion_complete"}));
  EXPECT_TRUE(r.tick(1).empty());
  for (int i = 0; i < 20; ++i) {
    r.dev.events.push_back(Event<T>{EventKind::MotionComplete, Status::Ok, {}});
  }
  EXPECT_EQ(r.tick(2).size(), k_max_events_per_tick);
  EXPECT_EQ(r.tick(3).size(), k_max_events_per_tick);
  EXPECT_EQ(r.tick(4).size(), 20 - 2 * k_max_events_per_tick);
}

// A line for the random stream: a valid command, one mangled, or noise.
std::string random_line(std::mt19937& rng) {
  static const char* const valid[] = {"help",
                                      "info",
                                      "params",
                                      "get kp_v_per_deg",
                                      "get nothing",
                                      "set filter_s 0.01",
                                      "status",
                                      "calibrate",
                                      "jog 1 + 50",
                                      "jog 3 -",
                                      "jog 2 0",
                                      "move 475 0 600",
                                      "move 1.5 -2e1 .3 20",
                                      "joints 0 90 -90",
                                      "joints 10 20 30 5",
                                      "run circle xy",
                                      "run circle yz",
                                      "run square",
                                      "point x 5",
                                      "point z -1.25",
                                      "stop",
                                      "gripper open",
                                      "gripper close",
                                      "clear",
                                      "report 0",
                                      "estop",
                                      "reduced on",
                                      "reduced off"};
  std::uniform_int_distribution<int> kind(0, 9), pick(0, 27), byte(0, 255), len(0, 120);
  std::string s = valid[pick(rng)];
  const int k = kind(rng);
  if (k <= 2) return s;
  if (k <= 7) {  // mangle: replace, insert or delete a few characters (any byte)
    std::uniform_int_distribution<int> edits(1, 3);
    for (int e = edits(rng); e > 0; --e) {
      std::uniform_int_distribution<std::size_t> at(0, s.size());
      const std::size_t i = at(rng);
      const char c = byte(rng) < 128 ? " 0123456789.-+eExyzsquarecircle*"[byte(rng) % 32]
                                     : static_cast<char>(byte(rng));
      switch (byte(rng) % 3) {
        case 0:
          if (i < s.size()) s[i] = c;
          break;
        case 1:
          s.insert(s.begin() + static_cast<long>(i), c);
          break;
        default:
          if (i < s.size()) s.erase(i, 1);
          break;
      }
    }
    if (byte(rng) % 4 == 0) s = with_checksum(s);
    return s;
  }
  s.clear();
  for (int i = len(rng); i > 0; --i) s += static_cast<char>(byte(rng));
  return s;
}

// 10 000 random lines: each gets exactly one final reply unless it is empty or blank once its
// real-time bytes are taken out, and reaches handle() exactly when the reference parser says
// it is a valid command the controller executes, with the same numbers.
TYPED_TEST(ProtocolSession, RandomStreamOneReplyPerLineAndNoStrayMotion) {
  using T = TypeParam;
  std::mt19937 rng(tendril::test::sweep_seed() + 7);
  const long n = tendril::test::sweep_count(10000);
  Rig<T> r;
  long lines = 0, executed = 0;
  std::string pending;  // bytes of the line being received, real-time bytes excluded
  for (long k = 0; k < n; ++k) {
    const std::string bytes = random_line(rng) + (k % 3 == 0 ? "\r\n" : "\n");
    for (char c : bytes) {
      const int replies_before = r.sink.replies();
      const std::size_t handled_before = r.dev.handled.size();
      r.session.receive(static_cast<u8>(c), 0);
      if (is_realtime(static_cast<u8>(c))) continue;
      if (c != '\r' && c != '\n') {
        pending += c;
        ASSERT_EQ(r.sink.replies(), replies_before);
        continue;
      }
      const std::string line = pending;
      pending.clear();
      const bool blank =
          line.size() <= k_max_line && line.find_first_not_of(" \t") == std::string::npos;
      ASSERT_EQ(r.sink.replies(), replies_before + (blank ? 0 : 1)) << "'" << line << "'";
      if (blank) continue;
      ++lines;
      const auto ref = test::reference_parse<T>(line);
      const bool device = ref && !test::answered_by_session(ref->verb);
      ASSERT_EQ(r.dev.handled.size(), handled_before + (device ? 1 : 0)) << "'" << line << "'";
      if (!device) continue;
      ++executed;
      const Request<T>& q = r.dev.handled.back();
      ASSERT_EQ(q.verb, ref->verb) << line;
      ASSERT_EQ(q.selector, ref->selector) << line;
      ASSERT_EQ(q.direction, ref->direction) << line;
      ASSERT_EQ(q.argc, ref->args.size()) << line;
      for (std::size_t i = 0; i < ref->args.size(); ++i) {
        ASSERT_TRUE(test::same_number(q.arg[i], ref->args[i]))
            << line << ": " << q.arg[i] << " vs " << ref->args[i];
      }
      ASSERT_EQ(std::string(q.name), ref->name) << line;
    }
  }
  EXPECT_EQ(r.sink.framing_errors, 0);
  EXPECT_GT(lines, n * 9 / 10);
  EXPECT_GT(executed, n / 10) << "the stream must exercise the controller path too";
  EXPECT_LT(executed, lines / 2) << "and mostly garbage";
}

}  // namespace
}  // namespace tendril::protocol
