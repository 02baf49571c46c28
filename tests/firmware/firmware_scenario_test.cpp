// The firmware end to end on the simulated Mega, over its serial port: the boot event, info,
// calibrate, a move to its completion with the encoders decoded exactly, status, the real-time
// bytes (status query, feed hold and resume, emergency stop with the bridges off in the
// receive interrupt), the latched alarm, clear, and the gripper's servo pulses.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hil_board.hpp"
#include "tendril/link/link_error.hpp"
#include "tendril/link/status_fields.hpp"

namespace tendril {
namespace {

using test::HilBoard;
using test::milliseconds;
using test::seconds;

TEST(FirmwareScenario, BootsAndAnswersInfo) {
  HilBoard b;
  EXPECT_EQ(b.boot(), "event boot worm3dof 0.1.0");
  EXPECT_TRUE(b.arm.outputs_off());
  const link::Response info = b.client.request_ok("info", seconds(1));
  ASSERT_FALSE(info.data.empty());
  EXPECT_EQ(info.data[0], "info arm worm3dof");
  const link::StatusFields st = b.client.query_status(seconds(1));
  EXPECT_EQ(st.text("state"), "uncalibrated");
  // Motion before calibration is refused with the protocol's code.
  const link::Response r = b.client.request("move 475 50 600", seconds(1));
  EXPECT_EQ(r.code, 405) << r.line;
}

TEST(FirmwareScenario, CalibrateMoveStatusEstopClear) {
  HilBoard b;
  b.boot();
  b.calibrate_for_motion();
  EXPECT_EQ(b.client.query_status(seconds(1)).text("state"), "idle");

  b.client.request_ok("move 475 60 600 100", seconds(10));
  bool driven = false;
  b.client.on_status([&](const link::StatusFields&) {});
  const std::string done = b.client.wait_event(
      [&](const std::string& e) {
        driven = driven || !b.arm.outputs_off();
        return e.rfind("event motion_complete", 0) == 0 || e.rfind("event alarm", 0) == 0;
      },
      seconds(10), "the move's end");
  EXPECT_EQ(done.rfind("event motion_complete", 0), 0u) << done;

  // The firmware's decoded counts are the plant's, edge for edge.
  const auto fw = b.arm.firmware_counts();
  for (usize i = 0; i < 3; ++i) {
    EXPECT_EQ(fw[i], b.arm.plant().state().axis[i].encoder_count) << "encoder " << i + 1;
  }
  EXPECT_NE(b.arm.plant().state().axis[0].encoder_count, 0) << "the base turned";

  // Where the status says the arm is, the plant agrees; and it is near the target.
  const link::StatusFields st = b.client.query_status(seconds(1));
  EXPECT_EQ(st.text("state"), "idle");
  const std::vector<double> p = st.numbers("p", 3);
  const Vec3<double>& e = b.arm.plant().state().endpoint_m;
  for (usize i = 0; i < 3; ++i) EXPECT_NEAR(p[i], e[i] * 1000, 1.5) << "axis " << i;
  EXPECT_NEAR(p[1], 60, 10);
  EXPECT_TRUE(b.arm.outputs_off()) << "idle: the worm gears hold the arm";

  // Emergency stop mid-move: the bridges go off in the receive interrupt, a byte time after
  // it was sent; the controller then latches the alarm.
  b.client.request_ok("move 475 -40 600 100", seconds(10));
  const double driving = b.time_until([&] { return !b.arm.outputs_off(); }, 0.5);
  ASSERT_GE(driving, 0) << "the second move never drove the motors";
  b.client.send_realtime(0x18);
  const double off = b.time_until([&] { return b.arm.outputs_off(); }, 0.01);
  ASSERT_GE(off, 0) << "outputs still on 10 ms after the emergency stop";
  EXPECT_LT(off, 0.0005) << "one byte at 115200 baud is 87 us; the interrupt acts at once";
  const std::string alarm = b.client.wait_event("alarm", seconds(1));
  EXPECT_EQ(alarm.rfind("event alarm 501 emergency_stop", 0), 0u) << alarm;
  EXPECT_EQ(b.client.query_status(seconds(1)).text("state"), "alarm");
  const link::Response refused = b.client.request("move 475 0 600", seconds(1));
  EXPECT_EQ(refused.code, 500) << refused.line;
  b.arm.run_for(0.2);
  EXPECT_TRUE(b.arm.outputs_off());

  b.client.request_ok("clear", seconds(1));
  EXPECT_EQ(b.client.query_status(seconds(1)).text("state"), "idle");
  EXPECT_TRUE(b.arm.outputs_off());
}

TEST(FirmwareScenario, FeedHoldAndResumeMidMotion) {
  HilBoard b;
  b.boot();
  b.calibrate_for_motion();
  b.client.request_ok("move 475 80 600 100", seconds(10));
  b.arm.run_for(0.3);
  b.client.send_realtime('!');
  b.arm.run_for(1.0);
  const link::StatusFields held = b.client.query_status(seconds(1));
  EXPECT_EQ(held.text("state"), "holding");
  EXPECT_TRUE(held.flag("hold"));
  const double y_held = held.numbers("p", 3)[1];
  EXPECT_GT(y_held, 5);
  EXPECT_LT(y_held, 75);
  b.client.send_realtime('~');
  const std::string done = b.client.wait_event("motion_complete", seconds(10));
  EXPECT_NEAR(b.client.query_status(seconds(1)).numbers("p", 3)[1], 80, 10) << done;
}

// A motion sent while another runs is checked (over a second on the Mega) with the control
// cycles going on: the running motion is not cut by the deadman, no monitor trips when it
// resumes, and both motions complete where they were sent.
TEST(FirmwareScenario, AMotionQueuedWhileAnotherRunsKeepsTheLoopCycling) {
  HilBoard b;
  b.boot();
  b.calibrate_for_motion();
  b.client.request_ok("move 475 -60 600 60", seconds(10));
  b.arm.run_for(0.6);
  EXPECT_EQ(b.client.query_status(seconds(1)).text("state"), "moving");
  b.arm.monitor().clear();
  const double t0 = b.arm.now_s();
  b.client.request_ok("move 475 60 600 60", seconds(10));
  const double check_s = b.arm.now_s() - t0;
  EXPECT_GT(check_s, 0.1) << "the check is long on the Mega: what this test is about";
  // The loop kept its 100 Hz while the command was checked: no gap between two cycle starts
  // longer than two periods (the deadman cuts the bridges after 40 ms).
  EXPECT_LT(b.arm.monitor().longest_gap(), 2u * 160000u) << "check took " << check_s << " s";
  const std::string first = b.client.wait_event("motion_complete", seconds(10));
  const std::string second = b.client.wait_event("motion_complete", seconds(10));
  const link::StatusFields st = b.client.query_status(seconds(1));
  EXPECT_EQ(st.text("state"), "idle") << first << " / " << second;
  EXPECT_NEAR(st.numbers("p", 3)[1], 60, 1.0);
}

// The host's bytes at the MCU cycles they reached the board in a session of the `tendril`
// CLI with tendril-hil (status, the Mega's settings, calibrate, a move with the CLI's
// keep-alive status queries). A status query found pending at a cycle's start was answered
// there, before the step; the answer waited for room in the transmit ring and ran the next
// cycle meanwhile, so the controller was then stepped at an earlier time than that cycle's:
// the motion's time leapt to its end and the collision monitor stopped the arm (514). Now the
// query is answered after the step, and the move completes.
TEST(FirmwareScenario, AStatusQueryAtACyclesStartDoesNotSendTheControllerBackInTime) {
  struct Input {
    u64 cycle;
    const char* bytes;
  };
  const Input host[] = {
      {1970801, "\n?"},
      {2832001, "\nset loop_hz 100\n"},
      {3200001, "\nset pid1_kp 7\n"},
      {3682001, "\nset pid2_kp 7\n"},
      {4178080, "\nset pid3_kp 7\n"},
      {4676672, "\nset pid1_ki 10\n"},
      {5189601, "\nset pid2_ki 10\n"},
      {5762001, "\nset pid3_ki 10\n"},
      {6257920, "\ncalibrate\n"},
      {6343888, "?"},
      {7411201, "\n"},
      {7538593, "move 475 40 600\n"},
      {12096000, "?"},
      {12923616, "?"},
  };
  hil::MegaArm arm;
  std::string out;
  for (const Input& in : host) {
    arm.board().run_until(in.cycle);
    out += arm.board().take_uart_output();
    arm.send(in.bytes);
  }
  arm.board().run_until(2 * 16000000ull);
  out += arm.board().take_uart_output();
  EXPECT_EQ(out.find("event alarm"), std::string::npos) << out;
  EXPECT_NE(out.find("event motion_complete"), std::string::npos) << out;
}

TEST(FirmwareScenario, GripperPulsesOnTheServoPin) {
  HilBoard b;
  b.boot();
  b.arm.run_for(0.05);
  EXPECT_EQ(b.arm.bridge_inputs().servo_us, 0) << "no pulses before the first command";
  b.client.request_ok("gripper close", seconds(1));
  b.arm.run_for(0.05);
  const link::Response close_us = b.client.request_ok("get gripper_close_us", seconds(1));
  ASSERT_FALSE(close_us.data.empty());
  const std::string want = close_us.data[0];
  EXPECT_NE(want.find(std::to_string(b.arm.bridge_inputs().servo_us)), std::string::npos)
      << "servo pulse " << b.arm.bridge_inputs().servo_us << " us, parameter: " << want;
  b.arm.run_for(1.0);
  EXPECT_TRUE(b.arm.plant().state().gripper.driven);
  EXPECT_TRUE(b.arm.plant().state().gripper.is_closed);
}

}  // namespace
}  // namespace tendril
