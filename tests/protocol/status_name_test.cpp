// The status names (status.hpp): each code's name, read through the program-memory accessor the
// printers use, is the documented text; every other value reads "unknown"; the table holds each
// name exactly once and no byte more.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "tendril/protocol/error_text.hpp"
#include "tendril/protocol/text.hpp"
#include "tendril/status.hpp"

namespace tendril::protocol {
namespace {

struct Named {
  Status status;
  u16 code;
  const char* name;
};

// docs/protocol.md's table of codes.
const Named k_expected[] = {
    {Status::Ok, 0, "ok"},
    {Status::InvalidArgument, 100, "invalid_argument"},
    {Status::ConstraintViolated, 101, "constraint_violated"},
    {Status::OutOfReach, 200, "out_of_reach"},
    {Status::JointLimit, 201, "joint_limit"},
    {Status::Singular, 202, "singular"},
    {Status::Infeasible, 300, "infeasible"},
    {Status::UnknownCommand, 400, "unknown_command"},
    {Status::BadChecksum, 401, "bad_checksum"},
    {Status::LineTooLong, 402, "line_too_long"},
    {Status::QueueFull, 403, "queue_full"},
    {Status::NotAllowed, 404, "not_allowed"},
    {Status::NotCalibrated, 405, "not_calibrated"},
    {Status::UnknownParameter, 406, "unknown_parameter"},
    {Status::AlarmLatched, 500, "alarm_latched"},
    {Status::EmergencyStop, 501, "emergency_stop"},
    {Status::SoftLimit, 510, "soft_limit"},
    {Status::SpeedLimit, 511, "speed_limit"},
    {Status::FollowingError, 512, "following_error"},
    {Status::Stall, 513, "stall"},
    {Status::Collision, 514, "collision"},
    {Status::LinkTimeout, 515, "link_timeout"},
    {Status::ParamsCorrupt, 516, "params_corrupt"},
    {Status::ParamsVersion, 517, "params_version"},
    {Status::EncoderImplausible, 518, "encoder_implausible"},
    {Status::LoopOverrun, 519, "loop_overrun"},
    {Status::WatchdogReset, 520, "watchdog_reset"},
    {Status::ServoTimeout, 600, "servo_timeout"},
    {Status::ServoFault, 601, "servo_fault"},
    {Status::BusOverload, 602, "bus_overload"},
    {Status::MalformedFrame, 603, "malformed_frame"},
};

// The string in program memory, read as the printers read it.
std::string read_flash(FlashText t) {
  std::string s;
  for (const char* p = t.p; flash_char(p) != '\0'; ++p) s += flash_char(p);
  return s;
}

TEST(StatusNames, EveryCodeReadsItsNameThroughTheFlashAccessor) {
  for (const Named& n : k_expected) {
    EXPECT_EQ(status_code(n.status), n.code);
    EXPECT_EQ(read_flash(status_text(n.status)), n.name) << n.code;
    EXPECT_STREQ(status_name(n.status), n.name) << n.code;  // the host's view of the same
    LineBuffer<> b;
    b.clear();
    put_code_head(b, n.status);
    EXPECT_EQ(std::string(b.data(), b.size()), std::to_string(n.code) + " " + n.name + ": ");
  }
}

TEST(StatusNames, TheTableListsTheCodesInOrderAndNothingElse) {
  ASSERT_EQ(k_status_count, sizeof(k_expected) / sizeof(k_expected[0]));
  for (usize i = 0; i < k_status_count; ++i) {
    const StatusEntry e = flash_copy(status_entry(i));
    EXPECT_EQ(e.code, k_expected[i].code) << i;
    EXPECT_EQ(read_flash(FlashText{e.name}), k_expected[i].name) << i;
    // The lookup by code returns this entry's name, not a copy.
    EXPECT_EQ(status_name(static_cast<Status>(e.code)), e.name) << i;
  }
  for (u32 code = 0; code <= 0xffff; ++code) {
    bool known = false;
    for (const Named& n : k_expected) known = known || n.code == code;
    if (known) continue;
    ASSERT_EQ(read_flash(status_text(static_cast<Status>(code))), "unknown") << code;
  }
}

TEST(StatusNames, EachNameIsStoredOnceAndExactly) {
  usize bytes = sizeof("unknown");
  for (const Named& n : k_expected) bytes += std::strlen(n.name) + 1;
  EXPECT_EQ(sizeof(StatusNames), bytes) << "a field longer than its name wastes program memory";
}

}  // namespace
}  // namespace tendril::protocol
