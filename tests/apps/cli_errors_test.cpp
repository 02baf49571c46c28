// Usage errors, model-file errors and help: one error line, a stable code, the exit code.
#include <gtest/gtest.h>

#include <string>

#include "cli_runner.hpp"

namespace tendril::cli_test {
namespace {

TEST(CliUsage, HelpPrintsAndSucceeds) {
  for (const auto& args :
       std::vector<std::vector<std::string>>{{"--help"},
                                             {"-h"},
                                             {"fk", "--help"},
                                             {"ik", "-h"},
                                             {"jacobian", "--help"},
                                             {"info", "--help"},
                                             {"fk", "0", "90", "-90", "--help"}}) {
    const CliRun r = run_tendril(args);
    EXPECT_EQ(r.exit_code, 0) << args[0];
    EXPECT_EQ(r.err, "");
    EXPECT_NE(r.out.find("Usage: tendril"), std::string::npos) << r.out;
  }
  EXPECT_NE(run_tendril({"ik", "--help"}).out.find("--elbow"), std::string::npos);
  EXPECT_NE(run_tendril({"--help"}).out.find("jacobian"), std::string::npos);
}

TEST(CliUsage, Version) {
  const CliRun r = run_tendril({"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.rfind("tendril ", 0), 0u) << r.out;
}

TEST(CliUsage, CommandErrors) {
  expect_error(run_tendril({}), 100, "invalid_argument", 1, {"no command", "fk"});
  expect_error(run_tendril({"frobnicate"}), 100, "invalid_argument", 1,
               {"unknown command 'frobnicate'", "info, fk, ik, jacobian"});
  expect_error(run_tendril({"--bogus"}), 100, "invalid_argument", 1, {"'--bogus'"});
  expect_error(run_tendril({"fk", "0", "90", "-90", "--bogus"}), 100, "invalid_argument", 1,
               {"unknown option '--bogus'", "tendril fk"});
  expect_error(run_tendril({"fk", "-x", "0", "90", "-90"}), 100, "invalid_argument", 1, {"'-x'"});
  expect_error(run_tendril({"info", "extra"}), 100, "invalid_argument", 1, {"'extra'"});
  expect_error(run_tendril({"fk", "0", "90", "-90", "--arm"}), 100, "invalid_argument", 1,
               {"--arm"});
  // --json before the command is refused, but its error still comes as JSON too.
  const CliRun early = run_tendril({"--json", "fk", "0", "90", "-90"});
  EXPECT_EQ(early.exit_code, 1);
  ASSERT_EQ(early.err_lines().size(), 1u);
  EXPECT_NE(early.err.find("'--json' before the command"), std::string::npos) << early.err;
  EXPECT_EQ(early.json()["error"]["code"], 100);
  expect_json_error({"frobnicate"}, 100, "invalid_argument", 1);
  expect_json_error({"fk", "0", "90", "-90", "--bogus"}, 100, "invalid_argument", 1);
}

TEST(CliUsage, UnknownArm) {
  for (const char* cmd : {"info", "fk", "ik", "jacobian"}) {
    std::vector<std::string> args = {cmd};
    if (std::string(cmd) == "fk" || std::string(cmd) == "jacobian") args = {cmd, "0", "90", "-90"};
    if (std::string(cmd) == "ik") args = {cmd, "475", "0", "600"};
    args.insert(args.end(), {"--arm", "lingxtend9"});
    expect_error(run_tendril(args), 100, "invalid_argument", 1,
                 {"unknown arm 'lingxtend9'", "worm3dof"});
  }
  expect_json_error({"info", "--arm", "nope"}, 100, "invalid_argument", 1);
  EXPECT_EQ(run_tendril({"info", "--arm", "worm3dof"}).exit_code, 0);
}

TEST(CliModel, BrokenFilesNameTheKey) {
  const std::string good = builtin_model_yaml();
  const TempFile missing(replaced(good, "  l4_mm: 175", "  l4_xx: 175"));
  expect_error(run_tendril({"fk", "0", "90", "-90", "--model", missing.path()}), 900, "model_error",
               3, {missing.path(), "links.l4_mm", "missing"});
  const TempFile not_a_number(replaced(good, "l2_mm: 300", "l2_mm: long"));
  expect_error(run_tendril({"info", "--model", not_a_number.path()}), 900, "model_error", 3,
               {"links.l2_mm", "expected a number"});
  const TempFile negative(replaced(good, "l3_mm: 300", "l3_mm: -300"));
  expect_error(run_tendril({"ik", "475", "0", "600", "--model", negative.path()}), 900,
               "model_error", 3, {"links.l3_mm", "greater than 0"});
  const TempFile ranges(replaced(good, "max_deg: 145", "max_deg: 20"));
  expect_error(run_tendril({"jacobian", "0", "90", "-90", "--model", ranges.path()}), 900,
               "model_error", 3, {"joints[1]"});
  const TempFile not_yaml("links: [unclosed\n");
  expect_error(run_tendril({"info", "--model", not_yaml.path()}), 900, "model_error", 3,
               {not_yaml.path()});
  const TempFile empty("");
  expect_error(run_tendril({"info", "--model", empty.path()}), 900, "model_error", 3);
  expect_error(run_tendril({"info", "--model", "/nonexistent/worm.yaml"}), 900, "model_error", 3,
               {"/nonexistent/worm.yaml", "cannot open"});
  expect_error(run_tendril({"info", "--model", "/"}), 900, "model_error", 3, {"directory"});
  const nlohmann::json e =
      expect_json_error({"fk", "0", "90", "-90", "--model", missing.path()}, 900, "model_error", 3);
  EXPECT_NE(e["message"].get<std::string>().find("links.l4_mm"), std::string::npos);
}

TEST(CliModel, UnmodifiedCopyGivesTheBuiltInAnswers) {
  const TempFile copy(builtin_model_yaml());
  for (const char* cmd : {"info", "fk", "ik", "jacobian"}) {
    std::vector<std::string> args = {cmd};
    if (std::string(cmd) == "fk" || std::string(cmd) == "jacobian") args = {cmd, "10", "80", "-70"};
    if (std::string(cmd) == "ik") args = {cmd, "400", "50", "550"};
    args.push_back("--json");
    nlohmann::json builtin = run_tendril(args).json();
    args.insert(args.end(), {"--model", copy.path()});
    nlohmann::json from_file = run_tendril(args).json();
    ASSERT_TRUE(builtin.is_object() && from_file.is_object()) << cmd;
    builtin.erase("model");
    from_file.erase("model");
    EXPECT_EQ(builtin, from_file) << cmd;
  }
}

}  // namespace
}  // namespace tendril::cli_test
