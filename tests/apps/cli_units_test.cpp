// The program's pieces on their own: number reading, negative-number guarding, formatting.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "error.hpp"
#include "numbers.hpp"
#include "output.hpp"

namespace tendril::cli {
namespace {

int code_of(const std::string& token) {
  try {
    parse_number(token, "value");
  } catch (const CliError& e) {
    return e.code();
  }
  return 0;
}

TEST(CliNumbers, ParsesWholeFiniteNumbers) {
  EXPECT_DOUBLE_EQ(parse_number("90", "t"), 90.0);
  EXPECT_DOUBLE_EQ(parse_number("-90", "t"), -90.0);
  EXPECT_DOUBLE_EQ(parse_number("-.5", "t"), -0.5);
  EXPECT_DOUBLE_EQ(parse_number(" -.5", "t"), -0.5);  // a guarded token
  EXPECT_DOUBLE_EQ(parse_number("+2.5e2", "t"), 250.0);
  EXPECT_DOUBLE_EQ(parse_number("1e-400", "t"), 0.0);  // underflow reads as zero
  for (const char* bad : {"", " ", "abc", "12abc", "1,5", "nan", "-nan", "inf", "-inf", "infinity",
                          "1e999", "-1e999", "--5", "5-"})
    EXPECT_EQ(code_of(bad), 100) << "'" << bad << "'";
}

TEST(CliNumbers, ErrorNamesWhatAndToken) {
  try {
    parse_number("abc", "theta2");
    FAIL();
  } catch (const CliError& e) {
    EXPECT_EQ(std::string(e.message()), "theta2: 'abc' is not a number");
    EXPECT_EQ(e.exit_code(), 1);
  }
}

TEST(CliNumbers, GuardsOnlyNegativeNumbers) {
  const char* argv[] = {"tendril", "fk", "-90", "-.5",    "-inf", "-nan", "-1e999",
                        "--json",  "-h", "-x",  "-.yaml", "-",    "90"};
  const std::vector<std::string> g = guard_negative_numbers(13, argv);
  const std::vector<std::string> want = {"tendril", "fk",      " -90",   " -.5", " -inf",
                                         " -nan",   " -1e999", "--json", "-h",   "-x",
                                         "-.yaml",  "-",       "90"};
  EXPECT_EQ(g, want);
  EXPECT_EQ(unguard(" -5"), "-5");
  EXPECT_EQ(unguard(" x"), " x");
  EXPECT_EQ(unguard("-5"), "-5");
}

TEST(CliOutput, NoNegativeZero) {
  EXPECT_EQ(fixed(-0.0, 3), "0.000");
  EXPECT_EQ(fixed(-1e-9, 3), "0.000");
  EXPECT_EQ(fixed(-0.0006, 3), "-0.001");
  EXPECT_EQ(num(-0.0), "0");
  EXPECT_EQ(num(145.0), "145");
  EXPECT_EQ(num(-0.5), "-0.5");
  EXPECT_EQ(json_number(-0.0), 0.0);
  EXPECT_FALSE(std::signbit(json_number(-0.0)));
  EXPECT_EQ(json_number(175.00000000000003), 175.0);
}

TEST(CliOutput, ErrorLineIsOneLine) {
  const CliError e = CliError::from_status(Status::JointLimit, "first\nsecond\r\n");
  EXPECT_EQ(error_line(e), "tendril: error 201 joint_limit: first second");
  EXPECT_EQ(e.exit_code(), 2);
  EXPECT_EQ(CliError::from_status(Status::ConstraintViolated, "x").exit_code(), 1);
  EXPECT_EQ(CliError::model("x").code(), 900);
  EXPECT_EQ(CliError::model("x").exit_code(), 3);
  const Json j = error_json(e);
  EXPECT_EQ(j["schema"], "tendril.error/1");
  EXPECT_EQ(j["error"]["code"], 201);
  EXPECT_EQ(j["error"]["name"], "joint_limit");
  EXPECT_FALSE(j["error"].contains("details"));
}

TEST(CliOutput, JsonIsValidEvenForStrayBytes) {
  Json j = Json::object();
  j["model"] = std::string("bad\xff name");
  j["v"] = Json::array({1.0, 2.0});
  const Json back = Json::parse(dump(j));
  EXPECT_EQ(back["v"], Json::array({1.0, 2.0}));
}

}  // namespace
}  // namespace tendril::cli
