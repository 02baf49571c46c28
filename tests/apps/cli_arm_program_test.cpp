// The arm commands through the `tendril` program without --port: the built-in simulated arm,
// the notice that says so, the exit codes and --help.
#include <gtest/gtest.h>

#include "cli_runner.hpp"

namespace tendril::cli_test {
namespace {

const std::string k_notice = "tendril: no --port: using the built-in simulated arm";

TEST(CliArmProgram, StatusOnTheBuiltInArm) {
  const CliRun r = run_tendril({"status", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_EQ(r.err_lines()[0].rfind(k_notice, 0), 0u) << r.err;
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["schema"], "tendril.arm_status/1");
  EXPECT_EQ(j["state"], "idle");
  EXPECT_NEAR(j["endpoint_mm"][2].get<double>(), 600.0, 0.05);
}

TEST(CliArmProgram, MoveThenItsErrorAndExitCode) {
  const CliRun ok = run_tendril({"move", "450", "-25", "575"});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("motion complete"), std::string::npos) << ok.out;
  const CliRun bad = run_tendril({"move", "2000", "0", "0"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.out, "");
  const std::vector<std::string> lines = bad.err_lines();
  ASSERT_EQ(lines.size(), 2u) << bad.err;  // the notice, then the error
  // Beyond the reach: along the line a joint range ends it first (201), or the reach (200).
  EXPECT_TRUE(lines[1].rfind("tendril: error 201 joint_limit: move 2000 0 0: ", 0) == 0 ||
              lines[1].rfind("tendril: error 200 out_of_reach: move 2000 0 0: ", 0) == 0)
      << lines[1];
}

TEST(CliArmProgram, AMissingPortIsALinkError) {
  const CliRun r = run_tendril({"status", "--port", "/nonexistent/ttyACM9"});
  expect_error(r, 920, "link_error", 6, {"/nonexistent/ttyACM9"});
  const nlohmann::json e =
      expect_json_error({"status", "--port", "/nonexistent/ttyACM9"}, 920, "link_error", 6);
  EXPECT_FALSE(e.is_null());
}

TEST(CliArmProgram, ATimeoutMustBePositive) {
  const CliRun r = run_tendril({"status", "--timeout", "0"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("tendril: error 100 invalid_argument: --timeout 0 s: must be > 0"),
            std::string::npos)
      << r.err;
}

TEST(CliArmProgram, HelpListsTheArmCommands) {
  const CliRun r = run_tendril({"--help"});
  ASSERT_EQ(r.exit_code, 0);
  for (const char* c : {"status", "calibrate", "move", "joints", "jog", "run", "gripper", "stop",
                        "clear", "estop", "params", "send", "record", "teleop"})
    EXPECT_NE(r.out.find(std::string("  ") + c), std::string::npos) << c;
  const CliRun m = run_tendril({"move", "--help"});
  EXPECT_NE(m.out.find("--port"), std::string::npos);
  EXPECT_NE(m.out.find("--no-wait"), std::string::npos);
}

}  // namespace
}  // namespace tendril::cli_test
