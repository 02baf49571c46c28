// The LingXtend grammar's parser: every command's arguments in protocol units, the optional
// mode word of `move`, argument counts, numbers and names refused with the argument they name;
// and a seeded stream of random lines through the parser and the error formatter, which must
// never accept a line the reference rules refuse.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "tendril/protocol/lingxtend_format.hpp"
#include "tendril/protocol/lingxtend_parser.hpp"

namespace tendril::protocol::lx {
namespace {

template <typename T>
class LxParser : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(LxParser, Scalars);

template <typename T>
std::string error_of(const char* line) {
  const ParseResult<T> r = parse_request<T>(line);
  LineBuffer<> b;
  format_parse_error(b, r);
  return std::string(b.data(), b.size());
}

TYPED_TEST(LxParser, EveryCommandWithItsArguments) {
  using T = TypeParam;
  ParseResult<T> r = parse_request<T>("JOINTS 250 800 -10.5 90 0 45");
  ASSERT_EQ(r.status, Status::Ok);
  EXPECT_EQ(r.request.verb, Verb::Joints);
  ASSERT_EQ(r.request.argc, 6);
  EXPECT_EQ(r.request.arg[0], T(250));
  EXPECT_EQ(r.request.arg[2], T(-10.5));
  EXPECT_EQ(r.request.arg[5], T(45));

  r = parse_request<T>("move 300 200 400");
  ASSERT_EQ(r.status, Status::Ok);
  EXPECT_EQ(r.request.argc, 3);
  EXPECT_EQ(r.request.selector, static_cast<u8>(MoveMode::SCurve));
  r = parse_request<T>("move 300 200 400 Linear10");
  ASSERT_EQ(r.status, Status::Ok);
  EXPECT_EQ(r.request.argc, 3);
  EXPECT_EQ(r.request.selector, static_cast<u8>(MoveMode::Linear10));
  r = parse_request<T>("move 300 200 400 -20 15 scurve");
  ASSERT_EQ(r.status, Status::Ok);
  EXPECT_EQ(r.request.argc, 5);
  EXPECT_EQ(r.request.arg[3], T(-20));
  EXPECT_EQ(r.request.selector, static_cast<u8>(MoveMode::SCurve));

  r = parse_request<T>("calibrate");
  EXPECT_EQ(r.status, Status::Ok);
  EXPECT_EQ(r.request.argc, 0);
  r = parse_request<T>("calibrate 1 2 3 4 5 6");
  EXPECT_EQ(r.status, Status::Ok);
  EXPECT_EQ(r.request.argc, 6);
  r = parse_request<T>("rotate -30 5");
  EXPECT_EQ(r.status, Status::Ok);
  EXPECT_EQ(r.request.argc, 2);
  r = parse_request<T>("duck 1000 200 300 350 800 900");
  EXPECT_EQ(r.status, Status::Ok);
  EXPECT_EQ(r.request.arg[3], T(350));
  r = parse_request<T>("base 12.5 -3 1.5");
  EXPECT_EQ(r.status, Status::Ok);
  EXPECT_EQ(r.request.verb, Verb::Base);
  for (const char* w : {"hold", "stop", "clear", "estop", "status", "help", "info", "params"}) {
    EXPECT_EQ(parse_request<T>(w).status, Status::Ok) << w;
  }
  r = parse_request<T>("set Seg2_Kp 12");
  ASSERT_EQ(r.status, Status::Ok);
  EXPECT_STREQ(r.request.name, "seg2_kp");
  EXPECT_EQ(r.request.arg[0], T(12));
}

TYPED_TEST(LxParser, RefusalsNameTheArgument) {
  using T = TypeParam;
  EXPECT_EQ(error_of<T>("calibrate 1 2 3"),
            "error 100 invalid_argument: calibrate takes 0 or 6 arguments, 3 given (calibrate "
            "[S1 S2 TH1 TH2 TH3 TH4])");
  EXPECT_EQ(error_of<T>("move 1 2 3 4"),
            "error 100 invalid_argument: move takes 3 to 6 arguments, 4 given (move X Y Z [PITCH "
            "ROLL] [MODE])");
  EXPECT_EQ(error_of<T>("move 1 2 3 4 5 6 7"),
            "error 100 invalid_argument: move takes 3 to 6 arguments, 7 given (move X Y Z [PITCH "
            "ROLL] [MODE])");
  EXPECT_EQ(error_of<T>("move 1 2 3 4 linear10"),
            "error 100 invalid_argument: move takes 3 to 6 arguments, 5 given (move X Y Z [PITCH "
            "ROLL] [MODE])");
  EXPECT_EQ(error_of<T>("move 1 2 3 sideways"),
            "error 100 invalid_argument: move MODE: 'sideways' is not scurve or linear10");
  EXPECT_EQ(error_of<T>("duck 1 2 3 4 5 inf"),
            "error 100 invalid_argument: duck BAR_X1_mm: 'inf' is not a number");
  EXPECT_EQ(error_of<T>("base 1 2"),
            "error 100 invalid_argument: base takes 3 arguments, 2 given (base X Y YAW)");
  EXPECT_EQ(error_of<T>("hold 1"),
            "error 100 invalid_argument: hold takes no arguments, 1 given (hold)");
  EXPECT_EQ(error_of<T>("report 101"),
            "error 100 invalid_argument: report RATE_hz: '101' is not in [0, 100]");
  EXPECT_EQ(error_of<T>("point x 5"),
            "error 400 unknown_command: 'point' is not a command (help lists them)");
  EXPECT_EQ(error_of<T>("get a-b"),
            "error 406 unknown_parameter: get NAME: 'a-b' is not a parameter (params lists them)");
}

// Random lines of command words, numbers and junk: whatever parses has exactly the argument
// count its command allows, and every refusal formats to an `error` line.
TYPED_TEST(LxParser, RandomLinesParseOrAreRefused) {
  using T = TypeParam;
  std::mt19937 rng(7);
  const char* words[] = {"move", "joints", "calibrate", "rotate",   "duck",   "hold",   "base",
                         "stop", "set",    "get",       "linear10", "scurve", "1",      "-2.5",
                         "1e3",  "nan",    "x",         "",         "300",    "seg1_kp"};
  for (int k = 0; k < 20000; ++k) {
    std::string line;
    const int n = static_cast<int>(rng() % 9);
    for (int i = 0; i < n; ++i) {
      if (i > 0) line += ' ';
      line += words[rng() % (sizeof(words) / sizeof(words[0]))];
    }
    const ParseResult<T> r = parse_request<T>(line.c_str());
    if (r.status != Status::Ok) {
      LineBuffer<> b;
      format_parse_error(b, r);
      ASSERT_EQ(std::string(b.data(), b.size()).rfind("error ", 0), 0u) << line;
      continue;
    }
    const u8 c = r.request.argc;
    switch (r.request.verb) {
      case Verb::Joints:
      case Verb::Duck:
        EXPECT_EQ(c, 6) << line;
        break;
      case Verb::Move:
        EXPECT_TRUE(c == 3 || c == 5) << line;
        break;
      case Verb::Calibrate:
        EXPECT_TRUE(c == 0 || c == 6) << line;
        break;
      case Verb::Base:
        EXPECT_EQ(c, 3) << line;
        break;
      case Verb::Rotate:
        EXPECT_TRUE(c == 1 || c == 2) << line;
        break;
      default:
        break;
    }
  }
}

}  // namespace
}  // namespace tendril::protocol::lx
