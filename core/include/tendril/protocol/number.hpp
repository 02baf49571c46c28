// Decimal numbers in text: parsing and fixed/significant-digit formatting, without libc.
//
// The line protocol carries every quantity as a decimal number ("-33.7", "475", "1.5e-3").
// The Mega has no usable strtod/printf for floats (avr-libc's would pull in kilobytes and the
// core may not use libc at all), so both directions are written here on the compiler's
// arithmetic alone.
//
// Parsing accepts  [+|-] digits [. [digits]] [e|E [+|-] digits]  and  [+|-] . digits [...]
// (what strtod accepts in decimal), and rejects everything else: NaN and infinity in any
// spelling, hexadecimal, an empty mantissa or exponent, trailing characters, and a magnitude
// beyond the largest finite value of the scalar. A magnitude below the smallest subnormal
// becomes 0, as strtod does. Up to 19 significant digits are used (9 where double is 32 bits
// wide, as on the AVR); those after are truncated, far below the last bit of the result. When
// the digits and the power of ten are both exact in double (at most 15 significant digits and
// |exponent| <= 22 for a 64-bit double) the result is correctly rounded; otherwise it is
// computed in long double and is within one unit in the last place on x86 hosts (a few units
// where long double is no wider than double, as on the AVR, whose float has 7 digits anyway).
//
// Formatting: format_fixed() writes a fixed number of decimals, rounded half away from zero
// (on the binary value); format_significant() writes a given number of significant digits in
// the style of printf's %g (fixed notation for exponents -4..digits-1, trailing zeros
// dropped, else d.ddde+XX). Both write "nan", "inf" or "-inf" for non-finite values, never
// write a sign on a value that rounds to zero, and produce text that parse_number() reads back.
#pragma once

#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/protocol/flash.hpp"

namespace tendril {
namespace protocol {

// The unsigned integer as wide as a scalar of `Bytes` bytes: digit accumulators.
template <usize Bytes>
struct UintOfSize {
  using type = u64;
};
template <>
struct UintOfSize<4> {
  using type = u32;
};

// Largest decimal exponent whose power of ten is finite in R.
template <typename R>
constexpr i16 max_exp10() {
  return sizeof(R) >= 8 ? 308 : 38;
}

// Largest finite value of R.
template <typename R>
constexpr R max_finite();
template <>
constexpr float max_finite<float>() {
  return __FLT_MAX__;
}
template <>
constexpr double max_finite<double>() {
  return __DBL_MAX__;
}

// 10^n by squaring; exact while 10^n is representable (n <= 22 in a 64-bit double, n <= 10 in
// float). Infinite past max_exp10<R>().
template <typename R>
inline R pow10_of(u16 n) {
  R result = 1;
  R p = 10;
  while (n != 0) {
    if ((n & 1u) != 0) result *= p;
    n = static_cast<u16>(n >> 1);
    if (n != 0) p *= p;
  }
  return result;
}

// x * 10^k in steps that keep every power finite (k may reach twice max_exp10<R>()).
template <typename R>
inline R scale10(R x, i32 k) {
  const i32 big = max_exp10<R>();
  while (k > big) {
    x *= pow10_of<R>(static_cast<u16>(big));
    k -= big;
  }
  while (k < -big) {
    x /= pow10_of<R>(static_cast<u16>(big));
    k += big;
  }
  return k >= 0 ? x * pow10_of<R>(static_cast<u16>(k)) : x / pow10_of<R>(static_cast<u16>(-k));
}

inline bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

// Parses the n characters at s as a decimal number into out. Returns false (out untouched) for
// anything but a complete, finite decimal number (see the top of this file).
template <typename T>
bool parse_number(const char* s, usize n, T& out) {
  using R = double;  // the widest the target has (32 bits on the AVR)
  using M = UintOfSize<sizeof(R)>::type;
  const int max_digits = sizeof(M) >= 8 ? 19 : 9;
  usize i = 0;
  bool negative = false;
  if (i < n && (s[i] == '+' || s[i] == '-')) {
    negative = s[i] == '-';
    ++i;
  }
  M m = 0;
  int digits = 0;  // significant digits held in m
  i32 exp10 = 0;   // the value is m * 10^exp10
  bool any = false;
  for (; i < n && is_digit(s[i]); ++i) {
    any = true;
    if (digits < max_digits) {
      m = m * 10 + static_cast<M>(s[i] - '0');
      if (m != 0) ++digits;
    } else {
      ++exp10;  // an integer digit past the precision: only its place counts
    }
  }
  if (i < n && s[i] == '.') {
    for (++i; i < n && is_digit(s[i]); ++i) {
      any = true;
      if (digits < max_digits) {
        m = m * 10 + static_cast<M>(s[i] - '0');
        if (m != 0) ++digits;
        --exp10;
      }
    }
  }
  if (!any) return false;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    bool exp_negative = false;
    if (i < n && (s[i] == '+' || s[i] == '-')) {
      exp_negative = s[i] == '-';
      ++i;
    }
    if (i >= n || !is_digit(s[i])) return false;
    i32 e = 0;
    for (; i < n && is_digit(s[i]); ++i) {
      if (e < 100000) e = e * 10 + (s[i] - '0');  // saturates far outside any scalar's range
    }
    exp10 += exp_negative ? -e : e;
  }
  if (i != n) return false;
  R x = 0;
  if (m != 0) {
    // m has `digits` digits, so the value lies in [10^(digits-1+exp10), 10^(digits+exp10)).
    const i32 top = digits - 1 + exp10;
    if (top > max_exp10<R>()) return false;            // overflow
    if (top >= -2 * max_exp10<R>()) {                  // else below every subnormal: 0
      const i32 exact_pow = sizeof(R) >= 8 ? 22 : 10;  // 10^k exact in R up to here
      const M exact_int = static_cast<M>(1) << (sizeof(R) >= 8 ? 53 : 24);
      if (m <= exact_int && exp10 <= exact_pow && exp10 >= -exact_pow) {
        // Both operands exact: one rounding, the correctly rounded result.
        const R p = pow10_of<R>(static_cast<u16>(exp10 < 0 ? -exp10 : exp10));
        x = exp10 < 0 ? static_cast<R>(m) / p : static_cast<R>(m) * p;
      } else {
        // In the widest type (64-bit mantissa on x86 hosts, so within an ulp of R after the
        // final rounding; the same as R on the AVR).
        const long double w = scale10(static_cast<long double>(m), exp10);
        if (!(w <= static_cast<long double>(max_finite<R>()))) return false;
        x = static_cast<R>(w);
      }
    }
  }
  if (negative) x = -x;
  if (!(x <= static_cast<R>(max_finite<T>()) && x >= -static_cast<R>(max_finite<T>()))) {
    return false;  // past the range of T (or not finite)
  }
  out = static_cast<T>(x);
  return true;
}

// Parses a NUL-terminated string (see parse_number above).
template <typename T>
bool parse_number(const char* s, T& out) {
  usize n = 0;
  while (s[n] != '\0') ++n;
  return parse_number(s, n, out);
}

// Writes the decimal digits of n into out (at least min_digits, zero-padded on the left);
// returns their count. out must hold 20 characters.
template <typename U>
inline usize write_digits(U n, usize min_digits, char* out) {
  usize len = 0;
  for (U m = n; m != 0 || len == 0; m = static_cast<U>(m / 10)) ++len;
  if (len < min_digits) len = min_digits;
  if (len > 20) len = 20;
  for (usize i = len; i > 0; --i) {
    out[i - 1] = static_cast<char>('0' + static_cast<int>(n % 10));
    n = static_cast<U>(n / 10);
  }
  return len;
}

// x >= 0 (and below the range of U) rounded to the nearest integer, halves up. Not x + 0.5
// truncated, which rounds in T first (9999999.25f + 0.5f is 10000000 in float).
template <typename U, typename T>
inline U round_half_up(T x) {
  U n = static_cast<U>(x);
  if (x - static_cast<T>(n) >= T(0.5)) ++n;
  return n;
}

// Copies n characters to out if they fit in cap; returns n, or 0 when they do not fit.
inline usize copy_if_fits(const char* s, usize n, char* out, usize cap) {
  if (n > cap) return 0;
  for (usize i = 0; i < n; ++i) out[i] = s[i];
  return n;
}

// The same with the n characters in program memory (flash.hpp).
inline usize copy_if_fits(FlashText s, usize n, char* out, usize cap) {
  if (n > cap) return 0;
  for (usize i = 0; i < n; ++i) out[i] = flash_char(s.p + i);
  return n;
}

// The words of non-finite values, in program memory ("inf" is the end of "-inf").
struct NonFiniteWords {
  char nan[4];
  char minus_inf[5];
};

inline const NonFiniteWords& non_finite_words() {
  static const NonFiniteWords w
#if defined(__AVR__)
      __attribute__((section(".progmem.data.tendril_non_finite")))
#endif
      = {"nan", "-inf"};
  return w;
}

// "nan", "inf" or "-inf" for a non-finite x into out; returns the length (0 if cap is short).
template <typename T>
inline usize format_non_finite(T x, char* out, usize cap) {
  const NonFiniteWords& w = non_finite_words();
  if (x != x) return copy_if_fits(FlashText{w.nan}, 3, out, cap);
  return x < 0 ? copy_if_fits(FlashText{w.minus_inf}, 4, out, cap)
               : copy_if_fits(FlashText{w.minus_inf + 1}, 3, out, cap);
}

// Writes v with `significant` significant digits (1..9 for float, 1..17 for double), %g style:
// "0.002", "475", "1.5e-07", "-3.5e+12". Returns the length written to out, or 0 (nothing
// usable written) if it needs more than cap characters. Never more than 24 characters.
template <typename T>
usize format_significant(T v, u8 significant, char* out, usize cap) {
  using U = typename UintOfSize<sizeof(T)>::type;
  const int max_sig = sizeof(U) >= 8 ? 17 : 9;
  if (!math::isfinite(v)) return format_non_finite(v, out, cap);
  int sig = significant < 1 ? 1 : (significant > max_sig ? max_sig : significant);
  const T a = v < 0 ? -v : v;
  if (!(a > 0)) {
    if (cap < 1) return 0;
    out[0] = '0';
    return 1;
  }
  // Decimal exponent e with 10^e <= a < 10^(e+1), estimated and then corrected on the
  // rounded digits.
  i32 e = 0;
  if (a >= 1) {
    T p = 10;
    while (e < max_exp10<T>() && a >= p) {
      p *= 10;
      ++e;
    }
  } else {
    T p = 1;
    while (e > -2 * max_exp10<T>() && a < p) {
      p /= 10;
      --e;
    }
  }
  U lo = 1;  // 10^(sig-1) and 10^sig: n must have exactly sig digits
  for (int i = 1; i < sig; ++i) lo = static_cast<U>(lo * 10);
  const U hi = static_cast<U>(lo * 10);
  U n = lo;
  for (int attempt = 0; attempt < 4; ++attempt) {
    const T s = scale10(a, sig - 1 - e);
    if (!(s < static_cast<T>(hi))) {
      ++e;  // e was low
      continue;
    }
    n = round_half_up<U>(s);
    if (n < lo) {
      --e;  // e was high
      continue;
    }
    if (n >= hi) {  // rounded up to the next power of ten
      n = lo;
      ++e;
    }
    break;
  }
  char d[20];
  usize len = write_digits(n, 1, d);
  while (len > 1 && d[len - 1] == '0') --len;  // trailing zeros carry nothing
  char t[28];
  usize k = 0;
  if (v < 0) t[k++] = '-';
  if (e >= -4 && e < sig) {
    if (e >= 0) {
      for (i32 i = 0; i <= e; ++i) t[k++] = static_cast<usize>(i) < len ? d[i] : '0';
      if (len > static_cast<usize>(e) + 1) {
        t[k++] = '.';
        for (usize i = static_cast<usize>(e) + 1; i < len; ++i) t[k++] = d[i];
      }
    } else {
      t[k++] = '0';
      t[k++] = '.';
      for (i32 i = -1; i > e; --i) t[k++] = '0';
      for (usize i = 0; i < len; ++i) t[k++] = d[i];
    }
  } else {
    t[k++] = d[0];
    if (len > 1) {
      t[k++] = '.';
      for (usize i = 1; i < len; ++i) t[k++] = d[i];
    }
    t[k++] = 'e';
    t[k++] = e < 0 ? '-' : '+';
    const u16 ae = static_cast<u16>(e < 0 ? -e : e);
    k += write_digits(ae, 2, t + k);
  }
  return copy_if_fits(t, k, out, cap);
}

// Writes v with exactly `decimals` decimals (0..9), rounded half away from zero: "-33.70",
// "475.00", "12.345". Magnitudes too large for the digit accumulator (2^31 / 10^decimals for
// float, 2^63 / 10^decimals for double) fall back to 7 significant digits, "1.234568e+12".
// Returns the length written to out, or 0 if it needs more than cap characters.
template <typename T>
usize format_fixed(T v, u8 decimals, char* out, usize cap) {
  using U = typename UintOfSize<sizeof(T)>::type;
  if (!math::isfinite(v)) return format_non_finite(v, out, cap);
  if (decimals > 9) decimals = 9;
  const T a = v < 0 ? -v : v;
  const T scaled = a * pow10_of<T>(decimals);
  const T limit = static_cast<T>(static_cast<U>(1) << (sizeof(U) * 8 - 1));
  if (!(scaled < limit)) return format_significant(v, 7, out, cap);
  const U n = round_half_up<U>(scaled);
  char t[32];
  usize k = 0;
  if (v < 0 && n != 0) t[k++] = '-';
  char d[20];
  const usize len = write_digits(n, static_cast<usize>(decimals) + 1, d);
  const usize int_digits = len - decimals;
  for (usize i = 0; i < int_digits; ++i) t[k++] = d[i];
  if (decimals > 0) {
    t[k++] = '.';
    for (usize i = int_digits; i < len; ++i) t[k++] = d[i];
  }
  return copy_if_fits(t, k, out, cap);
}

}  // namespace protocol
}  // namespace tendril
