// The request parser: every command with its arguments, case and blanks, and every way a line
// is refused (code, problem, argument and word named).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tendril/protocol/parser.hpp"

namespace tendril::protocol {
namespace {

template <typename T>
class ProtocolParser : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(ProtocolParser, Scalars);

template <typename T>
Request<T> ok(const std::string& line) {
  const ParseResult<T> r = parse_request<T>(line.data(), line.size());
  EXPECT_EQ(r.status, Status::Ok) << line;
  return r.request;
}

// (The result points into `line`: keep it alive while the result is read.)
template <typename T>
ParseResult<T> bad(const std::string& line, Status s, ParseProblem p) {
  const ParseResult<T> r = parse_request<T>(line.data(), line.size());
  EXPECT_EQ(r.status, s) << line;
  EXPECT_EQ(r.error.problem, p) << line;
  return r;
}

std::string token(const ParseError& e) {
  return std::string(e.token, e.token_len);
}

TYPED_TEST(ProtocolParser, CommandsWithoutArguments) {
  using T = TypeParam;
  const std::pair<const char*, Verb> cases[] = {
      {"help", Verb::Help},     {"info", Verb::Info},           {"params", Verb::Params},
      {"status", Verb::Status}, {"calibrate", Verb::Calibrate}, {"stop", Verb::Stop},
      {"clear", Verb::Clear},   {"estop", Verb::Estop}};
  for (const auto& [word, verb] : cases) {
    const Request<T> r = ok<T>(word);
    EXPECT_EQ(r.verb, verb) << word;
    EXPECT_EQ(r.argc, 0) << word;
    EXPECT_EQ(r.selector, 0) << word;
    const ParseResult<T> e =
        bad<T>(std::string(word) + " 1", Status::InvalidArgument, ParseProblem::ArgCount);
    EXPECT_EQ(e.error.given, 1);
    EXPECT_STREQ(e.error.expected.p, "no");
  }
}

TYPED_TEST(ProtocolParser, CommandsWithArguments) {
  using T = TypeParam;
  Request<T> r = ok<T>("get KP_V_per_deg");
  EXPECT_EQ(r.verb, Verb::Get);
  EXPECT_STREQ(r.name, "kp_v_per_deg") << "names are lower-cased";
  r = ok<T>("set max_speed_mm_s 42.5");
  EXPECT_EQ(r.verb, Verb::Set);
  EXPECT_STREQ(r.name, "max_speed_mm_s");
  EXPECT_EQ(r.argc, 1);
  EXPECT_EQ(r.arg[0], T(42.5));
  r = ok<T>("jog 2 -");
  EXPECT_EQ(r.verb, Verb::Jog);
  EXPECT_EQ(r.selector, 2);
  EXPECT_EQ(r.direction, -1);
  EXPECT_EQ(r.argc, 0);
  r = ok<T>("jog 3 + 60");
  EXPECT_EQ(r.selector, 3);
  EXPECT_EQ(r.direction, 1);
  EXPECT_EQ(r.argc, 1);
  EXPECT_EQ(r.arg[0], T(60));
  EXPECT_EQ(ok<T>("jog 1 0").direction, 0);
  r = ok<T>("move 475 0 -600.5");
  EXPECT_EQ(r.verb, Verb::Move);
  EXPECT_EQ(r.argc, 3);
  EXPECT_EQ(r.arg[0], T(475));
  EXPECT_EQ(r.arg[1], T(0));
  EXPECT_EQ(r.arg[2], T(-600.5));
  r = ok<T>("move 1 2 3 25");
  EXPECT_EQ(r.argc, 4);
  EXPECT_EQ(r.arg[3], T(25));
  r = ok<T>("joints 0 90 -90 30");
  EXPECT_EQ(r.verb, Verb::Joints);
  EXPECT_EQ(r.argc, 4);
  EXPECT_EQ(r.arg[2], T(-90));
  EXPECT_EQ(ok<T>("joints 0 90 -90").argc, 3);
  const std::pair<const char*, RunShape> runs[] = {{"run circle xy", RunShape::CircleXy},
                                                   {"run circle xz", RunShape::CircleXz},
                                                   {"run circle yz", RunShape::CircleYz},
                                                   {"run square", RunShape::Square}};
  for (const auto& [line, shape] : runs) {
    r = ok<T>(line);
    EXPECT_EQ(r.verb, Verb::Run);
    EXPECT_EQ(r.selector, static_cast<u8>(shape)) << line;
  }
  for (int axis = 0; axis < 3; ++axis) {
    r = ok<T>(std::string("point ") + "xyz"[axis] + " -2.5");
    EXPECT_EQ(r.verb, Verb::Point);
    EXPECT_EQ(r.selector, axis);
    EXPECT_EQ(r.arg[0], T(-2.5));
  }
  EXPECT_EQ(ok<T>("gripper open").selector, 1);
  EXPECT_EQ(ok<T>("gripper close").selector, 0);
  EXPECT_EQ(ok<T>("reduced on").selector, 1);
  EXPECT_EQ(ok<T>("reduced off").selector, 0);
  r = ok<T>("report 12.5");
  EXPECT_EQ(r.verb, Verb::Report);
  EXPECT_EQ(r.arg[0], T(12.5));
  EXPECT_EQ(ok<T>("report 0").arg[0], T(0));
  EXPECT_EQ(ok<T>("report 100").arg[0], T(100));
}

TYPED_TEST(ProtocolParser, WordsIgnoreCaseAndBlanks) {
  using T = TypeParam;
  const Request<T> r = ok<T>("\t MoVe   1\t2 \t 3  ");
  EXPECT_EQ(r.verb, Verb::Move);
  EXPECT_EQ(r.argc, 3);
  EXPECT_EQ(r.arg[2], T(3));
  EXPECT_EQ(ok<T>("RUN Circle YZ").selector, static_cast<u8>(RunShape::CircleYz));
  EXPECT_EQ(ok<T>("POINT Z 1e1").arg[0], T(10));
  EXPECT_EQ(ok<T>("Gripper OPEN").selector, 1);
}

TYPED_TEST(ProtocolParser, UnknownWordsAndEmptyText) {
  using T = TypeParam;
  const std::string fly = "fly 1 2";
  ParseResult<T> e = bad<T>(fly, Status::UnknownCommand, ParseProblem::UnknownVerb);
  EXPECT_EQ(token(e.error), "fly");
  bad<T>("moves 1 2 3", Status::UnknownCommand, ParseProblem::UnknownVerb);
  bad<T>("mov 1 2 3", Status::UnknownCommand, ParseProblem::UnknownVerb);
  bad<T>("", Status::UnknownCommand, ParseProblem::NoCommand);
  bad<T>(" \t ", Status::UnknownCommand, ParseProblem::NoCommand);
}

TYPED_TEST(ProtocolParser, ArgumentCounts) {
  using T = TypeParam;
  struct Case {
    const char* line;
    const char* expected;
    int given;
  };
  const Case cases[] = {{"get", "1", 0},
                        {"get a b", "1", 2},
                        {"set a", "2", 1},
                        {"jog 1", "2 or 3", 1},
                        {"jog 1 + 5 6", "2 or 3", 4},
                        {"move 1 2", "3 or 4", 2},
                        {"move 1 2 3 4 5", "3 or 4", 5},
                        {"move 1 2 3 4 5 6 7 8 9", "3 or 4", 9},
                        {"joints", "3 or 4", 0},
                        {"run", "1 or 2", 0},
                        {"run circle", "2 (circle needs a plane)", 1},
                        {"run square xy", "1 (square has no plane)", 2},
                        {"run circle xy z", "1 or 2", 3},
                        {"point x", "2", 1},
                        {"gripper", "1", 0},
                        {"reduced on off", "1", 2},
                        {"report", "1", 0}};
  for (const Case& c : cases) {
    const ParseResult<T> e = bad<T>(c.line, Status::InvalidArgument, ParseProblem::ArgCount);
    EXPECT_STREQ(e.error.expected.p, c.expected) << c.line;
    EXPECT_EQ(e.error.given, c.given) << c.line;
  }
}

TYPED_TEST(ProtocolParser, NumbersMustBeFiniteDecimals) {
  using T = TypeParam;
  struct Case {
    const char* line;
    const char* what;
    const char* tok;
  };
  const Case cases[] = {
      {"move 1 nan 3", "Y", "nan"},     {"move inf 2 3", "X", "inf"},
      {"move 1 2 3e999", "Z", "3e999"}, {"move 1 2 3 fast", "SPEED_mm_s", "fast"},
      {"joints 1 2 x", "T3", "x"},      {"joints 1 2 3 0x10", "SPEED_deg_s", "0x10"},
      {"set kp 1,5", "VALUE", "1,5"},   {"point y 1mm", "STEP_mm", "1mm"},
      {"jog 1 + -", "DUTY_%", "-"},     {"report ten", "RATE_hz", "ten"}};
  for (const Case& c : cases) {
    const std::string line = c.line;
    const ParseResult<T> e = bad<T>(line, Status::InvalidArgument, ParseProblem::NotANumber);
    EXPECT_STREQ(e.error.what.p, c.what) << c.line;
    EXPECT_EQ(token(e.error), c.tok) << c.line;
  }
}

TYPED_TEST(ProtocolParser, ValuesOutsideTheirDomain) {
  using T = TypeParam;
  struct Case {
    const char* line;
    const char* what;
    const char* expected;
    const char* tok;
  };
  const Case cases[] = {{"jog 4 +", "MOTOR", "1, 2 or 3", "4"},
                        {"jog 0 +", "MOTOR", "1, 2 or 3", "0"},
                        {"jog 1.0 +", "MOTOR", "1, 2 or 3", "1.0"},
                        {"jog 1 up", "direction", "+, - or 0", "up"},
                        {"jog 1 +1", "direction", "+, - or 0", "+1"},
                        {"jog 1 + 101", "DUTY_%", "in [0, 100]", "101"},
                        {"jog 1 + -1", "DUTY_%", "in [0, 100]", "-1"},
                        {"move 1 2 3 -5", "SPEED_mm_s", "> 0", "-5"},
                        {"move 1 2 3 0", "SPEED_mm_s", "> 0", "0"},
                        {"joints 1 2 3 -0", "SPEED_deg_s", "> 0", "-0"},
                        {"run triangle", "shape", "circle or square", "triangle"},
                        {"run circle xx", "plane", "xy, xz or yz", "xx"},
                        {"point w 1", "axis", "x, y or z", "w"},
                        {"gripper half", "state", "open or close", "half"},
                        {"reduced maybe", "mode", "on or off", "maybe"},
                        {"report 101", "RATE_hz", "in [0, 100]", "101"},
                        {"report -1", "RATE_hz", "in [0, 100]", "-1"}};
  for (const Case& c : cases) {
    const std::string line = c.line;
    const ParseResult<T> e = bad<T>(line, Status::InvalidArgument, ParseProblem::NotInDomain);
    EXPECT_STREQ(e.error.what.p, c.what) << c.line;
    EXPECT_STREQ(e.error.expected.p, c.expected) << c.line;
    EXPECT_EQ(token(e.error), c.tok) << c.line;
  }
}

TYPED_TEST(ProtocolParser, NamesThatCannotBeParameters) {
  using T = TypeParam;
  const std::string longest(k_max_name, 'a');
  EXPECT_STREQ(ok<T>("get " + longest).name, longest.c_str());
  for (const std::string& line : {"get " + longest + "b", std::string("get kp-v"),
                                  std::string("set k.p 1"), std::string("get \"kp\"")}) {
    const ParseResult<T> e = bad<T>(line, Status::UnknownParameter, ParseProblem::BadName);
    EXPECT_STREQ(e.error.what.p, "NAME");
    EXPECT_EQ(token(e.error), line.substr(4, line.find(' ', 4) - 4)) << line;
  }
}

}  // namespace
}  // namespace tendril::protocol
