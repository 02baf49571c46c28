// Outgoing lines, character for character as docs/protocol.md shows them: status reports,
// events, parameters, help, info, and the error message of every result code.
#include <gtest/gtest.h>

#include <string>

#include "tendril/protocol/format.hpp"

namespace tendril::protocol {
namespace {

template <typename T>
class ProtocolFormat : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(ProtocolFormat, Scalars);

template <usize C>
std::string text(const LineBuffer<C>& b) {
  return std::string(b.data(), b.size());
}

template <typename T>
StatusReport<T> home_report() {
  StatusReport<T> s{};
  s.state = State::Idle;
  s.fault = Status::Ok;
  s.calibrated = true;
  const T q[3] = {0, 90, -90}, p[3] = {475, 0, 600};
  for (int i = 0; i < 3; ++i) {
    s.joints_deg[i] = s.target_joints_deg[i] = q[i];
    s.position_mm[i] = s.target_mm[i] = p[i];
  }
  s.time_s = T(12.345);
  return s;
}

TYPED_TEST(ProtocolFormat, StatusReport) {
  using T = TypeParam;
  LineBuffer<> b;
  StatusReport<T> s = home_report<T>();
  format_status(b, s);
  EXPECT_EQ(text(b),
            "status state=idle cal=1 q=0.00,90.00,-90.00 p=475.00,0.00,600.00 "
            "tq=0.00,90.00,-90.00 tp=475.00,0.00,600.00 fault=none queue=0 hold=0 reduced=0 "
            "grip=open t=12.345");
  s.state = State::Alarm;
  s.fault = Status::SoftLimit;
  s.calibrated = false;
  s.reduced_speed = s.gripper_closed = s.feed_hold = true;
  s.queued = 3;
  s.joints_deg[2] = T(-145.256);
  s.target_mm[0] = T(-0.004);
  format_status(b, s);
  EXPECT_EQ(text(b),
            "status state=alarm cal=0 q=0.00,90.00,-145.26 p=475.00,0.00,600.00 "
            "tq=0.00,90.00,-90.00 tp=0.00,0.00,600.00 fault=soft_limit queue=3 hold=1 reduced=1 "
            "grip=closed t=12.345");
  const std::pair<State, const char*> states[] = {{State::Uncalibrated, "uncalibrated"},
                                                  {State::Idle, "idle"},
                                                  {State::Moving, "moving"},
                                                  {State::Jogging, "jogging"},
                                                  {State::Tracking, "tracking"},
                                                  {State::Holding, "holding"},
                                                  {State::Alarm, "alarm"}};
  for (const auto& [state, word] : states) {
    s.state = state;
    format_status(b, s);
    EXPECT_EQ(text(b).substr(0, text(b).find(' ', 7)), std::string("status state=") + word);
  }
}

TYPED_TEST(ProtocolFormat, TheLongestStatusReportFits) {
  using T = TypeParam;
  StatusReport<T> s{};
  s.state = State::Uncalibrated;
  s.fault = Status::EncoderImplausible;
  s.queued = 255;
  for (int i = 0; i < 3; ++i) {
    s.joints_deg[i] = s.target_joints_deg[i] = T(-99999.99);
    s.position_mm[i] = s.target_mm[i] = T(-99999.99);
  }
  s.time_s = T(2147483.5);
  LineBuffer<> b;
  format_status(b, s);
  EXPECT_FALSE(b.truncated()) << text(b);
  EXPECT_EQ(b.size(), 238u) << text(b) << ": 12 characters to spare";
}

TYPED_TEST(ProtocolFormat, EventsParamsHelpInfo) {
  using T = TypeParam;
  LineBuffer<> b;
  format_event(b, Event<T>{EventKind::MotionComplete, Status::Ok, {}}, "worm3dof", "0.1.0");
  EXPECT_EQ(text(b), "event motion_complete");
  format_event(b, Event<T>{EventKind::AlarmRaised, Status::SoftLimit, {2, T(121.5), T(120)}},
               "worm3dof", "0.1.0");
  EXPECT_EQ(text(b), "event alarm 510 soft_limit: J2 121.50 deg above its upper limit 120.00 deg");
  format_event(b, Event<T>{EventKind::Boot, Status::Ok, {}}, "worm3dof", "0.1.0");
  EXPECT_EQ(text(b), "event boot worm3dof 0.1.0");
  format_event(b, Event<T>{EventKind::Boot, Status::ParamsCorrupt, {}}, "worm 3dof", "");
  EXPECT_EQ(text(b),
            "event boot worm_3dof - 516 params_corrupt: stored parameters failed their "
            "checksum, defaults loaded")
      << "arm and version stay one word each";

  format_param(b, ParamInfo<T>{"kp_v_per_deg", "V/deg", T(200), T(0), T(500)});
  EXPECT_EQ(text(b), "param kp_v_per_deg 200 V/deg [0, 500]");
  format_param(b, ParamInfo<T>{"filter_s", "s", T(0.002), T(0), T(0.1)});
  EXPECT_EQ(text(b), "param filter_s 0.002 s [0, 0.1]");
  format_param(b, ParamInfo<T>{"encoder_counts", "", T(44), T(1), T(1e4)});
  EXPECT_EQ(text(b), "param encoder_counts 44 - [1, 10000]");
  format_param(b, ParamInfo<T>{"offset_mm", "mm", T(-1234.5678), T(-1e6), T(1.5e-7)});
  EXPECT_EQ(text(b), "param offset_mm -1234.57 mm [-1e+06, 1.5e-07]");

  format_help(b, 0);
  EXPECT_EQ(text(b), "help help: list the commands");
  format_help(b, static_cast<usize>(Verb::Move));
  EXPECT_EQ(text(b), "help move X Y Z [SPEED_mm_s]: straight line to a Cartesian target (mm)");
  format_help(b, static_cast<usize>(Verb::Run));
  EXPECT_EQ(text(b), "help run circle xy|xz|yz | square: follow a stored tracking trajectory");
  format_help(b, k_command_count);
  EXPECT_EQ(text(b), "help ?: status report now (real-time byte)");
  format_help(b, k_help_lines - 1);
  EXPECT_EQ(text(b), "help ctrl-x: emergency stop, byte 0x18 (real-time)");
  for (usize i = 0; i < k_help_lines; ++i) {
    format_help(b, i);
    EXPECT_FALSE(b.truncated());
    EXPECT_NE(text(b).find(": "), std::string::npos);
  }

  const char* info[k_info_lines] = {"info arm worm3dof", "info version 0.1.0",
                                    "info protocol 1",   "info loop_hz 100",
                                    "info max_line 96",  "info report_max_hz 100"};
  for (usize i = 0; i < k_info_lines; ++i) {
    format_info(b, i, "worm3dof", "0.1.0", T(100));
    EXPECT_EQ(text(b), info[i]);
  }
}

// The message of every code in status.hpp as a reply to `move` (or `set`), and as an alarm.
TYPED_TEST(ProtocolFormat, EveryCodeHasItsMessage) {
  using T = TypeParam;
  struct Case {
    Status s;
    Detail<T> d;
    const char* line;
  };
  const Detail<T> j3{3, T(-33.7), T(-35)};
  const Case cases[] = {
      {Status::InvalidArgument,
       {4, T(0.5), T(0)},
       "error 100 invalid_argument: move argument 4: 0.5 not accepted"},
      {Status::InvalidArgument,
       {0, T(7), T(3)},
       "error 100 invalid_argument: move: 7 not accepted (limit 3)"},
      {Status::ConstraintViolated, j3,
       "error 101 constraint_violated: J3 -33.70 deg, required -35.00 deg"},
      {Status::OutOfReach,
       {0, T(812.3), T(760)},
       "error 200 out_of_reach: target 812.30 mm from the shoulder, links reach 760.00 mm"},
      {Status::JointLimit, j3,
       "error 201 joint_limit: J3 -33.70 deg above its upper limit -35.00 deg"},
      {Status::JointLimit,
       {1, T(-150), T(-145)},
       "error 201 joint_limit: J1 -150.00 deg below its lower limit -145.00 deg"},
      {Status::Singular,
       {3, T(0.5), T(2)},
       "error 202 singular: J3 0.50 deg from its singular angle, 2.00 deg needed"},
      {Status::Singular,
       {0, T(3), T(10)},
       "error 202 singular: endpoint 3.00 mm from the base axis, 10.00 mm needed"},
      {Status::Infeasible,
       {2, T(40), T(30)},
       "error 300 infeasible: axis 2 40.00 deg/s needed, 30.00 deg/s allowed"},
      {Status::Infeasible,
       {12, T(400), T(300)},
       "error 300 infeasible: axis 2 400.00 deg/s^2 needed, 300.00 deg/s^2 allowed"},
      {Status::Infeasible,
       {23, T(6022.96), T(6000)},
       "error 300 infeasible: axis 3 6022.96 deg/s^3 needed, 6000.00 deg/s^3 allowed"},
      {Status::Infeasible,
       {0, T(80), T(50)},
       "error 300 infeasible: endpoint 80.00 mm/s needed, 50.00 mm/s allowed"},
      {Status::Infeasible, {3, T(0), T(0)}, "error 300 infeasible: axis 3 cannot meet its limits"},
      {Status::UnknownCommand, {}, "error 400 unknown_command: not a command (help lists them)"},
      {Status::BadChecksum, j3, "error 401 bad_checksum: index 3 value -33.7, limit -35"},
      {Status::LineTooLong, {}, "error 402 line_too_long: value 0, limit 0"},
      {Status::QueueFull,
       {0, T(8), T(8)},
       "error 403 queue_full: queue holds 8 motions, retry after motion_complete"},
      {Status::NotAllowed, {}, "error 404 not_allowed: move not allowed while tracking"},
      {Status::NotAllowed,
       {2, T(40), T(100)},
       "error 404 not_allowed: move refused: motor 2 turned 40.00 ms ago; it must stand still "
       "for 100.00 ms"},
      {Status::NotCalibrated,
       {},
       "error 405 not_calibrated: move needs calibrate first (arm at the calibration posture)"},
      {Status::UnknownParameter,
       {},
       "error 406 unknown_parameter: 'foo' is not a parameter (params lists them)"},
      {Status::AlarmLatched,
       {},
       "error 500 alarm_latched: move refused: alarm 510 soft_limit latched, send clear"},
      {Status::EmergencyStop, {}, "error 501 emergency_stop: outputs off, send clear"},
      {Status::SoftLimit,
       {2, T(121.5), T(120)},
       "error 510 soft_limit: J2 121.50 deg above its upper limit 120.00 deg"},
      {Status::SpeedLimit,
       {0, T(130), T(120)},
       "error 511 speed_limit: endpoint 130.00 mm/s over its limit 120.00 mm/s"},
      {Status::SpeedLimit,
       {1, T(31), T(30)},
       "error 511 speed_limit: axis 1 31.00 deg/s over its limit 30.00 deg/s"},
      {Status::FollowingError,
       {1, T(5.2), T(5)},
       "error 512 following_error: axis 1 lags 5.20 deg, limit 5.00 deg"},
      {Status::Stall,
       {2, T(85), T(80)},
       "error 513 stall: motor 2 driven at 85.00 % duty, encoder still (threshold 80.00 %)"},
      {Status::Collision,
       {3, T(4.5), T(3)},
       "error 514 collision: motor 3 effort off by 4.50 V, limit 3.00 V"},
      {Status::LinkTimeout,
       {0, T(2500), T(1000)},
       "error 515 link_timeout: host silent for 2500.00 ms, limit 1000.00 ms"},
      {Status::ParamsCorrupt, {}, "error 516 params_corrupt: the parameters could not be stored"},
      {Status::ParamsVersion,
       {0, T(3), T(4)},
       "error 517 params_version: stored parameters are version 3, expected 4, defaults loaded"},
      {Status::EncoderImplausible,
       {1, T(900), T(40)},
       "error 518 encoder_implausible: motor 1 encoder jumped 900 counts, at most 40 possible"},
      {Status::LoopOverrun,
       {0, T(12.5), T(10)},
       "error 519 loop_overrun: cycle took 12.50 ms, deadline 10.00 ms"},
      {Status::WatchdogReset,
       {},
       "error 520 watchdog_reset: the watchdog restarted the controller"},
      {Status::ServoTimeout,
       {4, T(120), T(100)},
       "error 600 servo_timeout: servo 4 silent for 120.00 ms, limit 100.00 ms"},
      {Status::ServoFault, {2, T(5), T(0)}, "error 601 servo_fault: servo 2 reports fault flags 5"},
      {Status::BusOverload,
       {0, T(9000), T(8000)},
       "error 602 bus_overload: 9000 frames/s, the bus carries 8000"},
      {Status::MalformedFrame,
       {5, T(0), T(0)},
       "error 603 malformed_frame: servo 5 sent a frame that does not parse"},
  };
  ErrorContext<T> c{};
  c.has_request = true;
  c.verb = Verb::Move;
  c.name = "foo";
  c.state = State::Tracking;
  c.latched = Status::SoftLimit;
  LineBuffer<> b;
  for (const Case& k : cases) {
    format_error(b, k.s, k.d, c);
    EXPECT_EQ(text(b), k.line);
    EXPECT_FALSE(b.truncated());
  }
  // Every code of status.hpp appears above.
  for (u16 code = 1; code < 1000; ++code) {
    const Status s = static_cast<Status>(code);
    if (std::string(status_name(s)) == "unknown") continue;
    bool seen = false;
    for (const Case& k : cases) seen = seen || k.s == s;
    EXPECT_TRUE(seen) << "no message test for code " << code;
  }
  // set: the parameter's range and unit.
  c.verb = Verb::Set;
  c.name = "kp_v_per_deg";
  c.value = T(900);
  c.has_param = true;
  c.param = ParamInfo<T>{"kp_v_per_deg", "V/deg", T(200), T(0), T(500)};
  format_error(b, Status::InvalidArgument, Detail<T>{0, T(900), T(500)}, c);
  EXPECT_EQ(text(b), "error 100 invalid_argument: kp_v_per_deg 900 outside [0, 500] V/deg");
}

TEST(ProtocolLineBuffer, NeverWritesPastItsCapacity) {
  LineBuffer<16> b;
  b.clear();
  b.put("0123456789abcdefghijklmnopqrstuvwxyz");
  b.put_fixed(1e30, 2);
  EXPECT_TRUE(b.truncated());
  EXPECT_EQ(b.size(), 16u);
  const usize n = b.finish(true);
  EXPECT_EQ(n, 16u + 5u);
  const std::string line(b.data(), n);
  EXPECT_EQ(line.substr(0, 16), "0123456789abc...");
  EXPECT_EQ(line.substr(16, 1), "*");
  EXPECT_EQ(line.substr(19), "\r\n");
  EXPECT_EQ(b.data()[n], '\0');
}

TEST(ProtocolLineBuffer, ChecksumOnOutgoingLines) {
  LineBuffer<> b;
  format_ok(b);
  const usize n = b.finish(true);
  EXPECT_EQ(std::string(b.data(), n), "ok*04\r\n") << "'o' ^ 'k' = 0x04";
  format_ok(b);
  EXPECT_EQ(std::string(b.data(), b.finish(false)), "ok\r\n");
}

}  // namespace
}  // namespace tendril::protocol
