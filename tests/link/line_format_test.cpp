// The line protocol's text on the host side: line kinds, checksums, error replies, status
// lines, on golden strings.
#include "tendril/link/line_format.hpp"

#include <gtest/gtest.h>

#include "tendril/link/link_error.hpp"
#include "tendril/link/status_fields.hpp"

namespace tendril::link {
namespace {

TEST(LineKind, FirstWordDecides) {
  EXPECT_EQ(classify_line("ok"), LineKind::Ok);
  EXPECT_EQ(classify_line("ok queued 2"), LineKind::Ok);
  EXPECT_EQ(classify_line("error 201 joint_limit: x"), LineKind::Error);
  EXPECT_EQ(classify_line("param kp1=2.0"), LineKind::Data);
  EXPECT_EQ(classify_line("help move X Y Z"), LineKind::Data);
  EXPECT_EQ(classify_line("info arm=worm3dof"), LineKind::Data);
  EXPECT_EQ(classify_line("status state=idle"), LineKind::Status);
  EXPECT_EQ(classify_line("event motion_complete"), LineKind::Event);
  EXPECT_EQ(classify_line("event\tboot"), LineKind::Event);
  // Whole words only, and nothing before them.
  EXPECT_EQ(classify_line("okay"), LineKind::Unknown);
  EXPECT_EQ(classify_line("events"), LineKind::Unknown);
  EXPECT_EQ(classify_line(" ok"), LineKind::Unknown);
  EXPECT_EQ(classify_line("=0.00 t=1.2"), LineKind::Unknown);
  EXPECT_EQ(classify_line(""), LineKind::Unknown);
}

TEST(LineKind, WordsSplitOnBlanks) {
  EXPECT_EQ(first_word("event motion_complete now"), "event");
  EXPECT_EQ(after_first_word("event   motion_complete now"), "motion_complete now");
  EXPECT_EQ(after_first_word("ok"), "");
  EXPECT_EQ(first_word(""), "");
}

TEST(LineKind, ProblemEventsAreAlarmsAndBootsWithACode) {
  EXPECT_FALSE(is_problem_event("event boot worm3dof 0.1.0"));
  EXPECT_FALSE(is_problem_event("event boot worm3dof 0.1.0 "));
  EXPECT_TRUE(is_problem_event(
      "event boot worm3dof 0.1.0 516 params_corrupt: stored parameters failed their checksum"));
  EXPECT_TRUE(is_problem_event("event alarm 501 emergency_stop: stopped"));
  EXPECT_FALSE(is_problem_event("event motion_complete"));
  EXPECT_FALSE(is_problem_event("status state=idle"));
  EXPECT_FALSE(is_problem_event("error 516 params_corrupt: the parameters could not be stored"));
}

TEST(Checksum, XorOfTheTextAsTwoUpperCaseHexDigits) {
  // The NMEA 0183 example sentence and its published checksum.
  EXPECT_EQ(line_checksum("GPGGA,092750.000,5321.6802,N,00630.3372,W,1,8,1.03,61.7,M,55.2,M,,"),
            0x76);
  EXPECT_EQ(with_checksum("ping"), "ping*10");
  EXPECT_EQ(with_checksum("move 100 0 300"), "move 100 0 300*03");
  EXPECT_EQ(with_checksum("status"), "status*14");
  EXPECT_EQ(with_checksum(""), "*00");
  EXPECT_EQ(with_checksum("\xAB\xCD"), std::string("\xAB\xCD*66"));
}

TEST(Checksum, ReceivedLinesEndingInStarHexHex) {
  std::string_view text;
  EXPECT_EQ(split_checksum("ok*04", text), ChecksumState::Valid);  // 'o' ^ 'k' = 0x04
  EXPECT_EQ(text, "ok");
  EXPECT_EQ(with_checksum("status state=idle"), "status state=idle*7A");
  EXPECT_EQ(split_checksum("status state=idle*7a", text), ChecksumState::Valid);  // either case
  const std::string status = with_checksum("status state=idle t=1.5");
  EXPECT_EQ(split_checksum(status, text), ChecksumState::Valid);
  EXPECT_EQ(text, "status state=idle t=1.5");
  EXPECT_EQ(split_checksum("ok*05", text), ChecksumState::Wrong);
  EXPECT_EQ(text, "ok");
  for (const char* none : {"ok", "ok*4", "ok*XY", "*", "ok*04 ", "ok*0G", "a*b*"}) {
    EXPECT_EQ(split_checksum(none, text), ChecksumState::None) << none;
    EXPECT_EQ(text, none);
  }
  EXPECT_EQ(split_checksum("*00", text), ChecksumState::Valid);
  EXPECT_EQ(text, "");
}

TEST(ErrorLine, CodeNameAndMessage) {
  const ErrorReply e =
      parse_error_line("error 201 joint_limit: J3 -33.70 deg outside [-145.00, -35.00] deg");
  EXPECT_TRUE(e.well_formed);
  EXPECT_EQ(e.code, 201);
  EXPECT_EQ(e.status, Status::JointLimit);
  EXPECT_EQ(e.name, "joint_limit");
  EXPECT_EQ(e.message, "J3 -33.70 deg outside [-145.00, -35.00] deg");
}

TEST(ErrorLine, MessageMayHoldColonsAndBeMissing) {
  const ErrorReply a = parse_error_line("error 512 following_error: J2: lag 5.00 deg");
  EXPECT_EQ(a.name, "following_error");
  EXPECT_EQ(a.message, "J2: lag 5.00 deg");
  const ErrorReply b = parse_error_line("error 400 unknown_command");
  EXPECT_TRUE(b.well_formed);
  EXPECT_EQ(b.status, Status::UnknownCommand);
  EXPECT_EQ(b.name, "unknown_command");
  EXPECT_EQ(b.message, "");
  const ErrorReply c = parse_error_line("error 403 queue_full:");
  EXPECT_TRUE(c.well_formed);
  EXPECT_EQ(c.message, "");
}

TEST(ErrorLine, AnUnknownCodeIsKept) {
  const ErrorReply e = parse_error_line("error 777 brand_new: from a newer controller");
  EXPECT_TRUE(e.well_formed);
  EXPECT_EQ(e.code, 777);
  EXPECT_EQ(e.name, "brand_new");
  EXPECT_EQ(e.message, "from a newer controller");
}

TEST(ErrorLine, MalformedLinesStillGiveAnError) {
  for (const char* line : {"error", "error abc: x", "error 0 ok: fine", "error 70000 big: x",
                           "error -5 neg: x", "error 12x3 y: z"}) {
    const ErrorReply e = parse_error_line(line);
    EXPECT_FALSE(e.well_formed) << line;
    EXPECT_EQ(e.status, k_link_error) << line;
    EXPECT_EQ(e.code, 920) << line;
    EXPECT_EQ(e.name, "malformed_error") << line;
    EXPECT_EQ(e.message, line) << line;
  }
  // A readable code survives a broken name: the code's own name stands in.
  const ErrorReply e = parse_error_line("error 201 joint limit: J3 outside");
  EXPECT_FALSE(e.well_formed);
  EXPECT_EQ(e.status, Status::JointLimit);
  EXPECT_EQ(e.name, "joint_limit");
  EXPECT_EQ(e.message, "joint limit: J3 outside");
}

TEST(ErrorLine, AlarmEventsCarryTheSameParts) {
  const ErrorReply e = parse_coded_message("512 following_error: J2 lags 5.00 deg");
  EXPECT_EQ(e.status, Status::FollowingError);
  EXPECT_EQ(e.name, "following_error");
  EXPECT_EQ(e.message, "J2 lags 5.00 deg");
}

TEST(LinkErrorCode, HostOnly920) {
  EXPECT_EQ(status_code(k_link_error), 920);
  EXPECT_STREQ(link_status_name(k_link_error), "link_error");
  EXPECT_STREQ(link_status_name(Status::JointLimit), "joint_limit");
  const LinkError e(LinkError::Kind::Timeout, "no reply");
  EXPECT_EQ(e.code(), 920);
  EXPECT_STREQ(e.name(), "link_error");
  EXPECT_EQ(e.kind(), LinkError::Kind::Timeout);
  EXPECT_STREQ(e.what(), "no reply");
}

const char* const k_status =
    "status state=idle cal=1 q=0.00,90.00,-90.00 p=475.00,0.00,600.00 fault=none queue=0 "
    "t=1.234";

TEST(StatusFields, GoldenLine) {
  const StatusFields f = parse_status_line(k_status);
  EXPECT_EQ(f.size(), 7u);
  EXPECT_EQ(f.text("state"), "idle");
  EXPECT_TRUE(f.flag("cal"));
  EXPECT_EQ(f.numbers("q"), (std::vector<double>{0.0, 90.0, -90.0}));
  EXPECT_EQ(f.numbers("p", 3), (std::vector<double>{475.0, 0.0, 600.0}));
  EXPECT_EQ(f.text("fault"), "none");
  EXPECT_EQ(f.number("queue"), 0.0);
  EXPECT_DOUBLE_EQ(f.number("t"), 1.234);
  EXPECT_EQ(f.numbers("t"), (std::vector<double>{1.234}));
  EXPECT_TRUE(f.has("q"));
  EXPECT_FALSE(f.has("x"));
  EXPECT_EQ(f.find("x"), std::nullopt);
  EXPECT_EQ(f.find("state"), "idle");
  EXPECT_EQ(f.line(), k_status);
}

TEST(StatusFields, ExtraBlanksBareWordsAndRepeats) {
  const StatusFields f = parse_status_line("status  a=1\tb=  hold c=x=y a=2 =7 d=");
  EXPECT_EQ(f.text("a"), "2");
  EXPECT_EQ(f.text("b"), "");
  EXPECT_TRUE(f.has("hold"));
  EXPECT_EQ(f.text("hold"), "");
  EXPECT_EQ(f.text("c"), "x=y");
  EXPECT_EQ(f.text("d"), "");
  EXPECT_EQ(f.size(), 5u);  // a b hold c d; "=7" has no key
  EXPECT_TRUE(parse_status_line("status").all().empty());
}

// The message of the LinkError that `f` throws.
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const LinkError& e) {
    EXPECT_EQ(e.kind(), LinkError::Kind::Protocol);
    return e.what();
  }
  ADD_FAILURE() << "no LinkError";
  return "";
}

TEST(StatusFields, ErrorsNameTheKeyAndTheText) {
  const StatusFields f = parse_status_line("status q=1,abc,3 t=nan s=idle cal=2 e= v=1,,2");
  EXPECT_NE(error_of([&] { f.text("missing"); }).find("no key 'missing'"), std::string::npos);
  const std::string q = error_of([&] { f.numbers("q"); });
  EXPECT_NE(q.find("'q' is '1,abc,3'"), std::string::npos) << q;
  EXPECT_NE(error_of([&] { f.number("t"); }).find("'t' is 'nan', not a finite number"),
            std::string::npos);
  EXPECT_NE(error_of([&] { f.number("s"); }).find("'s' is 'idle'"), std::string::npos);
  EXPECT_NE(error_of([&] { f.flag("cal"); }).find("not 0 or 1"), std::string::npos);
  error_of([&] { f.number("e"); });
  error_of([&] { f.numbers("e"); });
  error_of([&] { f.numbers("v"); });
  const StatusFields g = parse_status_line(k_status);
  const std::string count = error_of([&] { g.numbers("q", 4); });
  EXPECT_NE(count.find("not 4 comma-separated numbers"), std::string::npos) << count;
}

TEST(StatusFields, Numbers) {
  EXPECT_EQ(parse_number("+5e-3"), 5e-3);
  EXPECT_EQ(parse_number("-90.00"), -90.0);
  EXPECT_EQ(parse_number("12"), 12.0);
  for (const char* bad :
       {"", "+", "1.0.0", "1 ", " 1", "inf", "-inf", "nan", "1e999", "0x10", "--1", "+-1"}) {
    EXPECT_EQ(parse_number(bad), std::nullopt) << bad;
  }
}

}  // namespace
}  // namespace tendril::link
