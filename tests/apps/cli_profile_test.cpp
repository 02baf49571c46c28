// `tendril profile`: S-curve summaries, the sampled CSV, JSON input and output, and every
// kind of bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"

namespace tendril::cli_test {
namespace {

TEST(CliProfile, SingleAxisRestToRestWithCruise) {
  // V = A = J = 1 over 10: 2 s to reach V, 8 s of cruise, 2 s to stop.
  const CliRun r = run_tendril({"profile", "--axis", "pf=10,vmax=1,amax=1,jmax=1", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["schema"], "tendril.profile/1");
  EXPECT_NEAR(j["duration_s"].get<double>(), 12.0, 1e-9);
  const auto& ax = j["axes"][0];
  EXPECT_NEAR(ax["phase_durations_s"][3].get<double>(), 8.0, 1e-9);
  EXPECT_NEAR(ax["peak_velocity"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(ax["end"]["p"].get<double>(), 10.0, 1e-9);
}

TEST(CliProfile, AxesFinishTogetherUnlessAskedNotTo) {
  const std::vector<std::string> axes = {"--axis", "pf=1,vmax=1,amax=2,jmax=10", "--axis",
                                         "p0=0.5,v0=-0.2,pf=-0.25,vmax=1,amax=2,jmax=10"};
  std::vector<std::string> args = {"profile"};
  args.insert(args.end(), axes.begin(), axes.end());
  args.push_back("--json");
  const auto j = run_tendril(args).json();
  EXPECT_NEAR(j["axes"][0]["duration_s"].get<double>(), j["axes"][1]["duration_s"].get<double>(),
              1e-9);
  args.push_back("--no-sync");
  const auto k = run_tendril(args).json();
  EXPECT_FALSE(k["synchronized"].get<bool>());
  EXPECT_LT(k["axes"][1]["duration_s"].get<double>(), k["axes"][0]["duration_s"].get<double>());
}

TEST(CliProfile, TextSummaryNamesThePhases) {
  const CliRun r = run_tendril({"profile", "--axis", "pf=1,vmax=1,amax=2,jmax=10"});
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("duration                    1.700000 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("phase durations t1..t7"), std::string::npos);
}

TEST(CliProfile, CsvIsSampledAtTheRate) {
  const CliRun r =
      run_tendril({"profile", "--axis", "pf=1,vmax=1,amax=2,jmax=10", "--csv", "-", "--rate", "100"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(r.out);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t_s,p1,v1,a1");
  int rows = 0;
  double t = 0, p = 0, v = 0, a = 0;
  while (std::getline(in, line)) {
    ++rows;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &t, &p, &v, &a), 4) << line;
    ASSERT_LE(std::fabs(v), 1.0 + 1e-9);
    ASSERT_LE(std::fabs(a), 2.0 + 1e-9);
  }
  EXPECT_EQ(rows, 171);  // 0 .. 1.70 s every 10 ms
  EXPECT_NEAR(t, 1.7, 1e-9);
  EXPECT_NEAR(p, 1.0, 1e-9);
  EXPECT_NEAR(v, 0.0, 1e-9);
}

TEST(CliProfile, JsonFileInput) {
  TempFile f(
      R"({"synchronize": true, "axes": [{"pf": 2, "vmax": 1, "amax": 1, "jmax": 1},)"
      R"( {"p0": 1, "pf": 1.5, "vmax": 1, "amax": 1, "jmax": 1}]})",
      ".json");
  const CliRun r = run_tendril({"profile", "--file", f.path(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["axes"].size(), 2u);
  EXPECT_NEAR(j["duration_s"].get<double>(), 4.0, 1e-9);  // h = 2, J = 1: T = 4
  EXPECT_NEAR(j["axes"][1]["end"]["p"].get<double>(), 1.5, 1e-9);
}

TEST(CliProfile, BadInput) {
  expect_error(run_tendril({"profile", "--axis", "pf=1,v0=1.5,vmax=1,amax=2,jmax=10"}), 100,
               "invalid_argument", 1, {"axis 1", "start velocity v0 = 1.5", "vmax = 1"});
  expect_error(run_tendril({"profile", "--axis", "pf=1,vmax=-1,amax=2,jmax=10"}), 100,
               "invalid_argument", 1, {"axis 1", "limits must be positive", "vmax = -1"});
  expect_error(run_tendril({"profile", "--axis", "pf=nan,vmax=1,amax=2,jmax=10"}), 100,
               "invalid_argument", 1, {"pf", "nan"});
  expect_error(run_tendril({"profile", "--axis", "pf=1,vmax=1"}), 100, "invalid_argument", 1,
               {"'amax' is missing"});
  expect_error(run_tendril({"profile", "--axis", "pf=1,speed=1,amax=1,jmax=1,vmax=1"}), 100,
               "invalid_argument", 1, {"unknown key 'speed'"});
  expect_error(run_tendril({"profile", "--axis", "pf=1,vmax=1,amax=1,jmax=1", "--axis",
                            "pf=1,v0=1,a0=1,vmax=1,amax=2,jmax=10"}),
               100, "invalid_argument", 1, {"axis 2", "past vmax = 1"});
  expect_error(run_tendril({"profile"}), 100, "invalid_argument", 1, {"no axis given"});
  expect_error(run_tendril({"profile", "--axis", "pf=1,vmax=1,amax=1,jmax=1", "--rate", "0"}), 100,
               "invalid_argument", 1, {"--rate"});
  const CliRun both =
      run_tendril({"profile", "--axis", "pf=1,vmax=1,amax=1,jmax=1", "--csv", "-", "--json"});
  EXPECT_EQ(both.exit_code, 1);
  EXPECT_EQ(both.json()["error"]["code"], 100);
  EXPECT_NE(both.err.find("both want stdout"), std::string::npos) << both.err;
  expect_error(run_tendril({"profile", "--file", "/nonexistent.json"}), 100, "invalid_argument", 1,
               {"/nonexistent.json"});
  TempFile bad("{\"axes\": [{\"pf\": \"far\"}]}", ".json");
  expect_error(run_tendril({"profile", "--file", bad.path()}), 100, "invalid_argument", 1,
               {"'pf' must be a number"});
  const auto e = expect_json_error({"profile", "--axis", "pf=1,vmax=1,amax=0,jmax=1"}, 100,
                                   "invalid_argument", 1);
  EXPECT_EQ(e["details"]["axis"], 1);
}

}  // namespace
}  // namespace tendril::cli_test
