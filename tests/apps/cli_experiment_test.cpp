// `tendril experiment`: a quick run end to end in a temporary directory (report.md, tables,
// the summary and its JSON), and the one-line errors for bad requests.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_runner.hpp"

namespace tendril::cli_test {
namespace {

namespace fs = std::filesystem;

class TempDir {
 public:
  explicit TempDir(const std::string& what) {
    path_ = fs::temp_directory_path() /
            ("tendril-cli-experiment-" + what + "-" + std::to_string(getpid()));
    fs::remove_all(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string str() const { return path_.string(); }
  fs::path operator/(const std::string& f) const { return path_ / f; }

 private:
  fs::path path_;
};

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CliExperiment, HoldQuickWritesTheReport) {
  TempDir d("hold");
  const CliRun r = run_tendril({"experiment", "hold", "--out", d.str(), "--quick", "--no-figures"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("hold (power off mid-move"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("report"), std::string::npos);
  const std::string report = read(d / "report.md");
  EXPECT_EQ(report.rfind("# Experiments on the virtual worm-drive arm", 0), 0u);
  EXPECT_NE(report.find("## Paper vs Tendril"), std::string::npos);
  EXPECT_NE(report.find("## 2. Holding with the power off"), std::string::npos);
  EXPECT_NE(report.find("tendril experiment hold --out"), std::string::npos);
  EXPECT_TRUE(fs::exists(d / "hold.csv"));
  EXPECT_TRUE(fs::exists(d / "hold_summary.csv"));
  EXPECT_FALSE(fs::exists(d / "hold.png"));  // --no-figures
}

TEST(CliExperiment, JsonSummary) {
  TempDir d("json");
  const CliRun r = run_tendril(
      {"experiment", "collision", "--out", d.str(), "--quick", "--no-figures", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["schema"], "tendril.experiment/1");
  EXPECT_EQ(j["experiment"], "collision");
  EXPECT_EQ(j["quick"], true);
  ASSERT_TRUE(j["collision"]["runs"].is_array());
  EXPECT_EQ(j["collision"]["runs"].size(), 3u);
  for (const auto& run : j["collision"]["runs"]) EXPECT_TRUE(run["contact"].get<bool>());
  EXPECT_EQ(j["files"][0], "report.md");
  EXPECT_TRUE(fs::exists(d / "report.md"));
}

TEST(CliExperiment, Errors) {
  TempDir d("errors");
  expect_error(run_tendril({"experiment", "circles", "--out", d.str()}), 100, "invalid_argument", 1,
               {"unknown experiment 'circles'", "repeatability"});
  // The LingXtend arm has experiments of its own; the worm arm's are not among them.
  expect_error(run_tendril({"experiment", "hold", "--out", d.str(), "--arm", "lingxtend"}), 100,
               "invalid_argument", 1, {"for the lingxtend arm", "tracking"});
  expect_error(run_tendril({"experiment", "hold"}), 100, "invalid_argument", 1, {"--out"});
  // An output "directory" that is a file.
  std::ofstream(d.str() + ".file") << "x";
  expect_error(run_tendril({"experiment", "hold", "--out", d.str() + ".file", "--quick"}), 100,
               "invalid_argument", 1);
  fs::remove(d.str() + ".file");
}

// The LingXtend experiments through the program: the tracking run's JSON, tables and report.
TEST(CliExperiment, LingxtendTrackingJsonAndFiles) {
  TempDir d("lingxtend");
  const CliRun r = run_tendril({"experiment", "tracking", "--arm", "lingxtend", "--out", d.str(),
                                "--no-figures", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["experiment"], "tracking");
  const double lin = j["tracking"]["linear10_rmse_mm"].get<double>();
  const double sc = j["tracking"]["scurve_rmse_mm"].get<double>();
  EXPECT_GT(lin, 0.001);
  EXPECT_LT(lin, 2.0);
  EXPECT_GT(sc, 0.001);
  EXPECT_LT(sc, 2.0);
  EXPECT_NEAR(j["tracking"]["ratio"].get<double>(), lin / sc, 1e-3 * lin / sc);
  // Against the paper's reported 0.38 mm: its method at most that, ours 3 times lower (the
  // target); a run that misses it says so among the warnings.
  EXPECT_NEAR(j["tracking"]["reported_ratio"].get<double>(), 0.38 / sc, 1e-3 * 0.38 / sc);
  EXPECT_LT(lin, 0.38);
  EXPECT_GT(j["tracking"]["reported_ratio"].get<double>(), 3.0);
  EXPECT_TRUE(j["warnings"].empty()) << j["warnings"].dump();
  EXPECT_TRUE(fs::exists(d / "lx_tracking_linear10.csv"));
  EXPECT_TRUE(fs::exists(d / "lx_tracking_scurve.csv"));
  const std::string report = read(d / "report.md");
  EXPECT_EQ(report.rfind("# LingXtend experiments on the virtual arm", 0), 0u);
  EXPECT_NE(report.find("0.38 mm"), std::string::npos);
  expect_error(run_tendril({"experiment", "circle", "--arm", "lingxtend", "--out", d.str()}), 100,
               "invalid_argument", 1, {"unknown experiment 'circle'", "joint-speed"});
}

}  // namespace
}  // namespace tendril::cli_test
