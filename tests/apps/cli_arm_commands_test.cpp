// The arm commands on the simulated arm, in this process: status, calibrate, move, joints, jog,
// run, gripper, stop, estop and clear, and the controller's refusals as errors and exit codes.
#include <gtest/gtest.h>

#include <cmath>

#include "cli_arm_support.hpp"

namespace tendril::cli_test {
namespace {

double dist(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

TEST(CliArmStatus, FieldsAtTheCalibrationPosture) {
  SimArm sim;
  const ArmRun r = sim.run({"status", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["schema"], "tendril.arm_status/1");
  EXPECT_EQ(j["arm"], "worm3dof");
  EXPECT_TRUE(j["simulated"].get<bool>());
  EXPECT_EQ(j["state"], "idle");
  EXPECT_TRUE(j["calibrated"].get<bool>());
  const auto q = vec3(j["joints_deg"]), p = vec3(j["endpoint_mm"]);
  EXPECT_NEAR(q[0], 0.0, 0.02);
  EXPECT_NEAR(q[1], 90.0, 0.02);
  EXPECT_NEAR(q[2], -90.0, 0.02);
  EXPECT_NEAR(p[0], 475.0, 0.05);
  EXPECT_NEAR(p[1], 0.0, 0.05);
  EXPECT_NEAR(p[2], 600.0, 0.05);
  EXPECT_LT(dist(vec3(j["target_endpoint_mm"]), {475, 0, 600}), 0.05);
  EXPECT_EQ(j["fault"], "none");
  EXPECT_EQ(j["queue"], 0);
  EXPECT_EQ(j["gripper"], "open");
  EXPECT_FALSE(j["feed_hold"].get<bool>());
  EXPECT_GT(j["time_s"].get<double>(), 0.0);
}

TEST(CliArmStatus, TextHasUnits) {
  SimArm sim;
  const ArmRun r = sim.run({"status"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("state                       idle (calibrated)"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("endpoint x y z                   475.00       0.00     600.00  mm"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("joints theta1..theta3"), std::string::npos);
  EXPECT_NE(r.out.find("deg"), std::string::npos);
  EXPECT_EQ(r.out.find("-0.00"), std::string::npos) << r.out;
  EXPECT_EQ(r.err, "");
}

TEST(CliArmStatus, WatchPrintsTheCountOfReports) {
  SimArm sim;
  const ArmRun r = sim.run({"status", "--watch", "50", "--count", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(r.out);
  int lines = 0;
  for (std::string l; std::getline(in, l); ++lines) {
    EXPECT_EQ(l.rfind("t ", 0), 0u) << l;
    EXPECT_NE(l.find(" idle "), std::string::npos) << l;
  }
  EXPECT_EQ(lines, 3) << r.out;
  // The reports stopped with the command.
  EXPECT_EQ(sim.run({"send", "report 0"}).exit_code, 0);
  const ArmRun j = sim.run({"status", "--watch", "--count", "2", "--json"});
  ASSERT_EQ(j.exit_code, 0) << j.err;
  std::istringstream jin(j.out);
  for (std::string l; std::getline(jin, l);)
    EXPECT_EQ(nlohmann::json::parse(l)["state"], "idle") << l;
}

TEST(CliArmStatus, WatchRateOutsideTheControllerRangeIsRefused) {
  SimArm sim;
  expect_arm_error(sim.run({"status", "--watch", "500"}), 100, "invalid_argument", 1, {"500"});
}

TEST(CliArmCalibrate, UncalibratedArmRefusesMotionUntilCalibrated) {
  SimArm sim(false);
  sim.arm().run_for(0.2);  // at rest long enough for calibrate
  nlohmann::json s = sim.status();
  EXPECT_EQ(s["state"], "uncalibrated");
  EXPECT_FALSE(s["calibrated"].get<bool>());
  expect_arm_error(sim.run({"move", "450", "0", "550"}), 405, "not_calibrated", 5,
                   {"move 450 0 550", "calibrate"});
  const ArmRun c = sim.run({"calibrate", "--json"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(c.json()["status"]["state"], "idle");
  EXPECT_TRUE(c.json()["status"]["calibrated"].get<bool>());
  EXPECT_EQ(sim.run({"move", "450", "0", "550"}).exit_code, 0);
}

TEST(CliArmMove, ReachesItsTarget) {
  SimArm sim;
  const ArmRun r = sim.run({"move", "400", "-50", "500", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["schema"], "tendril.arm_move/1");
  EXPECT_EQ(j["request"], "move 400 -50 500");
  EXPECT_TRUE(j["waited"].get<bool>());
  EXPECT_LT(j["distance_mm"].get<double>(), 1.0);
  EXPECT_GT(j["time_s"].get<double>(), 0.5);  // 150 mm at 100 mm/s, with ramps
  // The next command sees the arm where the move left it, and so does the plant.
  const nlohmann::json s = sim.status();
  EXPECT_EQ(s["state"], "idle");
  EXPECT_LT(dist(vec3(s["endpoint_mm"]), {400, -50, 500}), 1.0) << s.dump();
  EXPECT_LT(dist(vec3(s["target_endpoint_mm"]), {400, -50, 500}), 0.01) << s.dump();
  const Vec3<double> p = sim.arm().plant().state().endpoint_m;
  EXPECT_LT(dist({p[0] * 1e3, p[1] * 1e3, p[2] * 1e3}, {400, -50, 500}), 2.0);
}

TEST(CliArmMove, SpeedAndTextAnswer) {
  SimArm sim;
  const ArmRun r = sim.run({"move", "475", "0", "550", "--speed", "25"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("request                     move 475 0 550 25"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("motion complete in"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("distance to target"), std::string::npos);
}

TEST(CliArmMove, NoWaitReturnsWhileMoving) {
  SimArm sim;
  const ArmRun r = sim.run({"move", "400", "0", "500", "--no-wait", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(r.json()["waited"].get<bool>());
  EXPECT_EQ(r.json()["status"]["state"], "moving");
}

TEST(CliArmMove, UnreachableTargetIsTheControllersError) {
  SimArm sim;
  // Checked along the line, a target beyond the reach fails at the first point the arm cannot
  // take: out of reach (200), or a joint range passed on the way (201).
  const ArmRun r = sim.run({"move", "2000", "0", "0"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.out, "");
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  const bool reach = r.err.rfind("tendril: error 200 out_of_reach: move 2000 0 0: ", 0) == 0;
  const bool limit = r.err.rfind("tendril: error 201 joint_limit: move 2000 0 0: ", 0) == 0;
  EXPECT_TRUE(reach || limit) << r.err;
  const ArmRun j = sim.run({"move", "2000", "0", "0", "--json"});
  EXPECT_EQ(j.exit_code, 2);
  const int code = j.json()["error"]["code"].get<int>();
  EXPECT_TRUE(code == 200 || code == 201) << code;
  EXPECT_EQ(sim.status()["state"], "idle");  // nothing moved
  EXPECT_LT(dist(vec3(sim.status()["endpoint_mm"]), {475, 0, 600}), 0.05);
}

TEST(CliArmMove, JointLimitAndBadValues) {
  SimArm sim;
  expect_arm_error(sim.run({"joints", "0", "90", "-30"}), 201, "joint_limit", 2, {"J3"});
  expect_arm_error(sim.run({"move", "400", "0"}), 100, "invalid_argument", 1, {"3 values"});
  expect_arm_error(sim.run({"move", "400", "abc", "500"}), 100, "invalid_argument", 1, {"abc"});
  // The controller's own check of the speed.
  expect_arm_error(sim.run({"move", "400", "0", "500", "--speed", "-5"}), 100, "invalid_argument",
                   1, {"-5"});
}

TEST(CliArmJoints, ReachesTheJointTargets) {
  SimArm sim;
  const ArmRun r = sim.run({"joints", "10", "80", "-100", "--speed", "40", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_LT(r.json()["joint_error_deg"].get<double>(), 0.2);
  const auto q = vec3(sim.status()["joints_deg"]);
  EXPECT_NEAR(q[0], 10, 0.2);
  EXPECT_NEAR(q[1], 80, 0.2);
  EXPECT_NEAR(q[2], -100, 0.2);
}

TEST(CliArmJog, ForSecondsThenStopped) {
  SimArm sim;
  const ArmRun r = sim.run({"jog", "1", "+", "--duty", "60", "--for", "0.5", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["request"], "jog 1 + 60");
  EXPECT_GT(j["joints_moved_deg"][0].get<double>(), 1.0);  // theta1 turned in the + direction
  EXPECT_NEAR(j["joints_moved_deg"][1].get<double>(), 0.0, 0.1);
  EXPECT_EQ(j["status"]["state"], "idle");
  // Stopped: once the motor has run down (it coasts for a moment), the joint stays.
  sim.arm().run_for(1.0);
  const double q1 = vec3(sim.status()["joints_deg"])[0];
  sim.arm().run_for(0.5);
  EXPECT_NEAR(vec3(sim.status()["joints_deg"])[0], q1, 0.02);
}

TEST(CliArmJog, JogThenStop) {
  SimArm sim;
  const ArmRun r = sim.run({"jog", "2", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(sim.status()["state"], "jogging");
  const double before = vec3(sim.status()["joints_deg"])[1];
  sim.link().wait_for(0.3, nullptr);
  EXPECT_LT(vec3(sim.status()["joints_deg"])[1], before - 0.5);
  const ArmRun s = sim.run({"stop", "--json"});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(s.json()["status"]["state"], "idle");
  expect_arm_error(sim.run({"jog", "4", "+"}), 100, "invalid_argument", 1, {"jog"});
}

TEST(CliArmRun, CircleXyCompletes) {
  SimArm sim;
  const ArmRun r = sim.run({"run", "circle", "xy", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["request"], "run circle xy");
  EXPECT_GT(j["time_s"].get<double>(), 2.0);  // one revolution takes at least 2 s
  EXPECT_EQ(j["status"]["state"], "idle");
  EXPECT_EQ(j["status"]["fault"], "none");
}

TEST(CliArmRun, XzCircleIsRefusedBeforeMoving) {
  SimArm sim;
  const ArmRun r = sim.run({"run", "circle", "xz"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("tendril: error 201 joint_limit: run circle xz: "), std::string::npos)
      << r.err;
  expect_arm_error(sim.run({"run", "circle", "ab"}), 100, "invalid_argument", 1, {"ab"});
}

TEST(CliArmGripper, ClosesAndOpens) {
  SimArm sim;
  const ArmRun c = sim.run({"gripper", "close", "--json"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(c.json()["status"]["gripper"], "closed");
  EXPECT_EQ(sim.status()["gripper"], "closed");
  ASSERT_EQ(sim.run({"gripper", "open"}).exit_code, 0);
  EXPECT_EQ(sim.status()["gripper"], "open");
  expect_arm_error(sim.run({"gripper", "half"}), 100, "invalid_argument", 1, {"half"});
}

TEST(CliArmAlarm, EstopLatchesUntilClear) {
  SimArm sim;
  const ArmRun e = sim.run({"estop", "--json"});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_EQ(e.json()["status"]["state"], "alarm");
  EXPECT_EQ(e.json()["status"]["fault"], "emergency_stop");
  expect_arm_error(sim.run({"move", "450", "0", "550"}), 500, "alarm_latched", 5,
                   {"emergency_stop", "clear"});
  const ArmRun c = sim.run({"clear", "--json"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(c.json()["result"], "alarm emergency_stop cleared");
  EXPECT_EQ(c.json()["status"]["state"], "idle");
  const ArmRun m = sim.run({"move", "450", "0", "550"});
  EXPECT_EQ(m.exit_code, 0) << m.err;
}

TEST(CliArmInterrupt, CtrlCStopsTheArmAndExits130) {
  SimArm sim;
  int polls = 0;
  // Ctrl-C a little while into the motion.
  const ArmRun r = sim.run({"move", "400", "0", "450"}, [&] { return ++polls > 10; });
  expect_arm_error(r, 930, "interrupted", 130, {"move 400 0 450", "stop sent"});
  const nlohmann::json s = sim.status();
  EXPECT_EQ(s["state"], "idle");
  EXPECT_GT(dist(vec3(s["endpoint_mm"]), {400, 0, 450}), 5.0);  // stopped on the way
}

}  // namespace
}  // namespace tendril::cli_test
