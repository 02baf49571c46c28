// The protocol's decimal numbers: parse_number against strtod/strtof (values and what is
// rejected, on seeded random sweeps), and format_fixed / format_significant against printf and
// by reading the text back.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>

#include "support/sweep.hpp"
#include "tendril/protocol/number.hpp"

namespace tendril::protocol {
namespace {

template <typename T>
class ProtocolNumber : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(ProtocolNumber, Scalars);

template <typename T>
bool parse(const std::string& s, T& out) {
  return parse_number(s.data(), s.size(), out);
}

template <typename T>
T libc(const std::string& s, bool& ok) {
  char* end = nullptr;
  const T v = sizeof(T) == sizeof(float) ? static_cast<T>(std::strtof(s.c_str(), &end))
                                         : static_cast<T>(std::strtod(s.c_str(), &end));
  ok = end == s.c_str() + s.size() && !s.empty() && std::isfinite(v);
  return v;
}

template <typename T>
std::string fixed(T v, int decimals) {
  char buf[40];
  const usize n = format_fixed(v, static_cast<u8>(decimals), buf, sizeof(buf));
  return std::string(buf, n);
}

template <typename T>
std::string significant(T v, int digits) {
  char buf[40];
  const usize n = format_significant(v, static_cast<u8>(digits), buf, sizeof(buf));
  return std::string(buf, n);
}

TYPED_TEST(ProtocolNumber, ReadsDecimalForms) {
  using T = TypeParam;
  struct Case {
    const char* text;
    double value;
  };
  const Case cases[] = {{"0", 0},      {"-33.70", -33.70},    {"475", 475},
                        {"+2", 2},     {".5", 0.5},           {"5.", 5},
                        {"1e3", 1000}, {"1E-3", 1e-3},        {"-1.5e+2", -150},
                        {"007", 7},    {"0.000125", 1.25e-4}, {"12.345", 12.345},
                        {"1e-400", 0}, {"0e999999999", 0}};
  for (const Case& c : cases) {
    T v = T(-99);
    ASSERT_TRUE(parse<T>(c.text, v)) << c.text;
    EXPECT_EQ(v, static_cast<T>(c.value)) << c.text;
  }
  T z = 1;
  ASSERT_TRUE(parse<T>("-0", z));
  EXPECT_EQ(z, T(0));
  EXPECT_TRUE(std::signbit(z));
}

TYPED_TEST(ProtocolNumber, RejectsWhatIsNotAFiniteDecimal) {
  using T = TypeParam;
  const char* bad[] = {"",      "+",     "-",      ".",       "e5",   "1e",       "1e+",  "1e-",
                       "nan",   "NaN",   "-nan",   "inf",     "-inf", "Infinity", "0x10", "0x1p3",
                       "1.2.3", "1..2",  "1e5.5",  "--1",     "+-1",  " 1",       "1 ",   "1f",
                       "1,5",   "1e309", "-1e309", "1.8e308", "e",    "-.",       ".e1",  "1e1e1"};
  for (const char* s : bad) {
    T v = T(42);
    EXPECT_FALSE(parse<T>(s, v)) << s;
    EXPECT_EQ(v, T(42)) << s << ": the output must stay untouched";
  }
  T v = 0;
  EXPECT_EQ(parse<T>("1e39", v), sizeof(T) == 8) << "past float's range";
  EXPECT_EQ(parse<T>("-3.5e38", v), sizeof(T) == 8);
  EXPECT_TRUE(parse<T>("3.4e38", v));
  EXPECT_TRUE(parse<T>("1e-50", v)) << "below the subnormals: 0 (float) or the value";
}

// Random decimal texts: the value equals strtod's (correctly rounded, for double, when digits
// and power are exact) or is within an ulp of it.
TYPED_TEST(ProtocolNumber, MatchesStrtodOnRandomDecimals) {
  using T = TypeParam;
  std::mt19937 rng(test::sweep_seed());
  const long n = test::sweep_count(20000);
  std::uniform_int_distribution<int> digit(0, 9), ndig(0, 18), coin(0, 3);
  const int max_e = sizeof(T) == 8 ? 330 : 50;
  std::uniform_int_distribution<int> small_e(-25, 25), big_e(-max_e, max_e);
  for (long k = 0; k < n; ++k) {
    std::string s;
    if (coin(rng) == 0) s += '-';
    const int a = ndig(rng), b = ndig(rng);
    for (int i = 0; i < a; ++i) s += static_cast<char>('0' + digit(rng));
    if (b > 0 || a == 0) {
      s += '.';
      for (int i = 0; i < (a == 0 ? b + 1 : b); ++i) s += static_cast<char>('0' + digit(rng));
    }
    int e = 0;
    if (coin(rng) != 0) {
      e = coin(rng) == 0 ? big_e(rng) : small_e(rng);
      s += 'e' + std::to_string(e);
    }
    bool ok = false;
    const T want = libc<T>(s, ok);
    T got = 0;
    const bool parsed = parse<T>(s, got);
    if (!ok) {
      EXPECT_FALSE(parsed) << s << " overflows";
      continue;
    }
    ASSERT_TRUE(parsed) << s;
    int sig = 0;  // significant digits of the text
    bool seen = false;
    for (char c : s.substr(0, s.find('e'))) {
      if (c >= '1' && c <= '9') seen = true;
      if (seen && c >= '0' && c <= '9') ++sig;
    }
    const int frac = b > 0 || a == 0 ? (a == 0 ? b + 1 : b) : 0;
    if (sizeof(T) == 8 && sig <= 15 && std::abs(e - frac) <= 22) {
      EXPECT_EQ(got, want) << s << " must be correctly rounded";
    } else {
      const T tol = std::max(std::abs(want) * T(2) * std::numeric_limits<T>::epsilon(),
                             std::numeric_limits<T>::denorm_min() * T(2));
      EXPECT_NEAR(got, want, tol) << s;
    }
  }
}

// Random short strings over the number alphabet: accepted exactly when strtod reads the whole
// string to a finite value, and then equal to it.
TYPED_TEST(ProtocolNumber, AcceptsExactlyWhatStrtodReadsWhole) {
  using T = TypeParam;
  std::mt19937 rng(test::sweep_seed() + 1);
  const long n = test::sweep_count(50000);
  const std::string alphabet = "0123456789+-.eE";
  std::uniform_int_distribution<int> len(1, 9), pick(0, static_cast<int>(alphabet.size()) - 1);
  long accepted = 0;
  for (long k = 0; k < n; ++k) {
    std::string s;
    const int m = len(rng);
    for (int i = 0; i < m; ++i) s += alphabet[static_cast<std::size_t>(pick(rng))];
    bool ok = false;
    const T want = libc<T>(s, ok);
    T got = 0;
    ASSERT_EQ(parse<T>(s, got), ok) << "'" << s << "'";
    if (ok) {
      ++accepted;
      EXPECT_NEAR(got, want,
                  std::max(std::abs(want) * std::numeric_limits<T>::epsilon(),
                           std::numeric_limits<T>::denorm_min()))
          << s;
    }
  }
  EXPECT_GT(accepted, n / 50) << "the sweep must reach accepted numbers too";
}

TYPED_TEST(ProtocolNumber, FixedDecimalsAsDocumented) {
  using T = TypeParam;
  EXPECT_EQ(fixed(T(-33.7), 2), "-33.70");
  EXPECT_EQ(fixed(T(475), 2), "475.00");
  EXPECT_EQ(fixed(T(12.345), 3), "12.345");
  EXPECT_EQ(fixed(T(0), 2), "0.00");
  EXPECT_EQ(fixed(T(-0.001), 2), "0.00") << "no sign on a value that rounds to zero";
  EXPECT_EQ(fixed(T(-0.0), 1), "0.0");
  EXPECT_EQ(fixed(T(0.996), 2), "1.00");
  EXPECT_EQ(fixed(T(-99.996), 2), "-100.00");
  EXPECT_EQ(fixed(T(7), 0), "7");
  EXPECT_EQ(fixed(T(2.5), 0), "3") << "half away from zero";
  EXPECT_EQ(fixed(T(-2.5), 0), "-3");
  EXPECT_EQ(fixed(std::numeric_limits<T>::quiet_NaN(), 2), "nan");
  EXPECT_EQ(fixed(std::numeric_limits<T>::infinity(), 2), "inf");
  EXPECT_EQ(fixed(-std::numeric_limits<T>::infinity(), 2), "-inf");
  EXPECT_EQ(fixed(T(1e30), 2), "1e+30") << "too large for the digits: significant form";
  EXPECT_EQ(fixed(T(-1.5e25), 2), "-1.5e+25");
  char small[4];
  EXPECT_EQ(format_fixed(T(-33.7), 2, small, sizeof(small)), 0u) << "does not fit: nothing";
  EXPECT_EQ(format_fixed(T(1.5), 1, small, 3), 3u);
}

TYPED_TEST(ProtocolNumber, SignificantDigitsAsDocumented) {
  using T = TypeParam;
  EXPECT_EQ(significant(T(0.002), 6), "0.002");
  EXPECT_EQ(significant(T(200), 6), "200");
  EXPECT_EQ(significant(T(1.5e-7), 6), "1.5e-07");
  EXPECT_EQ(significant(T(123456789), 6), "1.23457e+08");
  EXPECT_EQ(significant(T(-0.0001), 6), "-0.0001");
  EXPECT_EQ(significant(T(0.00001), 6), "1e-05");
  EXPECT_EQ(significant(T(999999.6), 6), "1e+06");
  EXPECT_EQ(significant(T(100000), 6), "100000");
  EXPECT_EQ(significant(T(0), 6), "0");
  EXPECT_EQ(significant(T(-0.0), 6), "0");
  EXPECT_EQ(significant(T(-3.5), 6), "-3.5");
  EXPECT_EQ(significant(std::numeric_limits<T>::quiet_NaN(), 6), "nan");
  EXPECT_EQ(significant(std::numeric_limits<T>::max(), 6),
            sizeof(T) == 8 ? "1.79769e+308" : "3.40282e+38");
  EXPECT_EQ(significant(std::numeric_limits<T>::denorm_min(), 3),
            sizeof(T) == 8 ? "4.94e-324" : "1.4e-45");
}

// Against printf on random doubles: exactly the same text (the rounding of the binary value
// differs only on exact ties, which random values do not hit).
TEST(ProtocolNumberDouble, MatchesPrintf) {
  std::mt19937 rng(test::sweep_seed() + 2);
  const long n = test::sweep_count(20000);
  std::uniform_real_distribution<double> mant(-10, 10);
  // Digit counts small enough that the working precision decides no rounding (see above).
  std::uniform_int_distribution<int> expo(-12, 12), dec(0, 6), sig(1, 9);
  char want[64];
  for (long k = 0; k < n; ++k) {
    const double v = mant(rng) * std::pow(10.0, expo(rng));
    const int d = dec(rng), s = sig(rng);
    if (std::abs(v) * std::pow(10.0, d) < 1e9) {
      std::snprintf(want, sizeof(want), "%.*f", d, v);
      std::string w = want;
      if (w.find_first_not_of("-0.") == std::string::npos && w[0] == '-') w.erase(0, 1);
      EXPECT_EQ(fixed(v, d), w) << v << " with " << d << " decimals";
    }
    std::snprintf(want, sizeof(want), "%.*g", s, v);
    EXPECT_EQ(significant(v, s), want) << v << " with " << s << " digits";
  }
}

// What is written reads back within half a unit of its last digit.
TYPED_TEST(ProtocolNumber, FormattedTextReadsBack) {
  using T = TypeParam;
  std::mt19937 rng(test::sweep_seed() + 3);
  const long n = test::sweep_count(20000);
  std::uniform_real_distribution<double> mant(-10, 10);
  std::uniform_int_distribution<int> expo(-6, 5), dec(0, 4), sig(1, sizeof(T) == 8 ? 17 : 9);
  const T eps = std::numeric_limits<T>::epsilon();
  for (long k = 0; k < n; ++k) {
    const T v = static_cast<T>(mant(rng) * std::pow(10.0, expo(rng)));
    const int d = dec(rng), s = sig(rng);
    T back = 0;
    const std::string f = fixed(v, d);
    ASSERT_TRUE(parse<T>(f, back)) << f;
    EXPECT_LE(std::abs(back - v),
              T(0.5) * std::pow(T(10), T(-d)) * (1 + 4 * eps) + 4 * eps * std::abs(v))
        << v << " -> " << f;
    const std::string g = significant(v, s);
    ASSERT_TRUE(parse<T>(g, back)) << g;
    EXPECT_LE(std::abs(back - v), std::abs(v) * (T(5) * std::pow(T(10), T(-s)) + 4 * eps))
        << v << " -> " << g;
  }
}

}  // namespace
}  // namespace tendril::protocol
