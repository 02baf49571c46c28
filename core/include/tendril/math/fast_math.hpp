// Faster sine/cosine pairs and arctangents in single precision, for the kinematics the Mega's
// control cycle runs.
//
// avr-libc's sin and cos cost about 1 790 MCU cycles each and atan2 2 930 (simulated
// ATmega2560; a float multiply is about 120, an add 110, a divide 420). The float overloads here
// use no floating-point operation on their common path: the argument is taken apart by its
// bits, reduced, looked up and interpolated in 32-bit fixed point, and the result is packed into
// a float once, rounded to nearest even. The products are the AVR's 8x8 hardware multiplies in
// inline assembly (avr-gcc 5.4 would call __mulsi3 for most of them), and every 32-bit shift is
// by bytes, by one bit or in 16-bit halves (a constant shift by any other count is a loop there).
//
//   fast_sincos(x)    x = m 2^e (24-bit mantissa m). x 256/pi mod 512 is m times a 56-bit window
//                     of the bits of 1/pi chosen by e (Payne and Hanek; 8 copies of the 24 bytes
//                     every finite float needs, shifted by 0 to 7 bits, so a window is 7 whole
//                     bytes): the reduction is exact for every finite x, not only near zero. It
//                     gives 9 integer bits n (the multiple of pi/256 within the turn) and 23
//                     fraction bits h (|h| <= pi/512, units of 1.5e-9 rad). sin and cos of
//                     n pi/256 come from one table of 129 sines in Q30 (a quarter turn, 516 bytes;
//                     the other quarters by symmetry), then
//                       sin(a + h) = s (1 - h^2/2) + c (h - h^3/6),
//                       cos(a + h) = c (1 - h^2/2) - s (h - h^3/6)
//                     in Q30 (the terms left out are below 6e-11). |x| < 2^-8 needs no reduction
//                     (h = x, and sin x keeps float precision relative to x); |x| < 2^-12 gives
//                     (x, 1). About 1 060 MCU cycles a call for joint angles (was 2 570 with
//                     float tables), 770 on average in the firmware's circle run (2.2 calls a
//                     control cycle: 1 700 cycles a cycle, was 5 130).
//   fast_atan2(y, x)  t = min/max of |x| and |y| in [0, 1] without a division: the quotient of
//                     the two mantissas from a reciprocal (129-entry table in Q16, linearly
//                     interpolated, 258 bytes) and one exact remainder correction, in Q31; the
//                     exponent difference d scales it. atan t about the nearest of 65 points
//                     k/64, a + h (D + h (E + h F)) with |h| <= 1/128 (a table of atan, its first
//                     derivative and half and a sixth of the next two, 780 bytes; the remainder is
//                     below 8e-10), in Q32. When d >= 8 (t < 2^-7), atan t = t (1 - t^2/3)
//                     relative to t instead, so small angles keep float precision. Then the octant,
//                     in Q31/Q30. About 990 MCU cycles a call (was 2 470), 860 in the circle run (3
//                     calls a control cycle: 2 590 cycles a cycle, was 6 890).
//
// Against double-precision libm the float results are within 3.3e-8 (sincos, absolute, for every
// finite x; float rounding of the result alone is up to 3.0e-8) and 1.21e-7 rad (atan2; 1.19e-7
// is half an ulp at pi), angles below 2^-8 within 0.52 ulp relative (tests/core/fast_math_test.cpp
// sweeps all of them). Away from zero the reduction's 1.5e-9 rad bounds the error near a zero
// of sin or cos (sin(float(pi)) is 2e-9 off). The double overloads are libm itself, so
// double-precision code keeps its results bit for bit; on the host the float overloads run the
// same integer arithmetic as the Mega (the assembly and its C counterparts compute the same
// sums, checked bit for bit on the simulated Mega), so float tests see what the firmware
// computes. The tables live in program memory on the AVR (read with lpm, as the protocol's texts
// are), in .progmem.data below 64 KiB.
#pragma once

#include "tendril/port/math.hpp"
#include "tendril/port/progmem.hpp"
#include "tendril/port/types.hpp"

namespace tendril {
namespace math {

template <typename T>
struct SinCos {
  T s;
  T c;
};

namespace detail {

// sin(k pi/256) 2^30, k = 0 ... 128.
struct SinTable {
  i32 v[129];
};
inline const SinTable& sin_table() {
  static const SinTable t
#if defined(__AVR__)
      __attribute__((section(".progmem.data.tendril_sin_table")))
#endif
      = {{
          0,          13176464,   26350943,   39521455,   52686014,   65842639,   78989349,
          92124163,   105245103,  118350194,  131437462,  144504935,  157550647,  170572633,
          183568930,  196537583,  209476638,  222384147,  235258165,  248096755,  260897982,
          273659918,  286380643,  299058239,  311690799,  324276419,  336813204,  349299266,
          361732726,  374111709,  386434353,  398698801,  410903207,  423045732,  435124548,
          447137835,  459083786,  470960600,  482766489,  494499676,  506158392,  517740883,
          529245404,  540670223,  552013618,  563273883,  574449320,  585538248,  596538995,
          607449906,  618269338,  628995660,  639627258,  650162530,  660599890,  670937767,
          681174602,  691308855,  701339000,  711263525,  721080937,  730789757,  740388522,
          749875788,  759250125,  768510122,  777654384,  786681534,  795590213,  804379079,
          813046808,  821592095,  830013654,  838310216,  846480531,  854523370,  862437520,
          870221790,  877875009,  885396022,  892783698,  900036924,  907154608,  914135678,
          920979082,  927683790,  934248793,  940673101,  946955747,  953095785,  959092290,
          964944360,  970651112,  976211688,  981625251,  986890984,  992008094,  996975812,
          1001793390, 1006460100, 1010975242, 1015338134, 1019548121, 1023604567, 1027506862,
          1031254418, 1034846671, 1038283080, 1041563127, 1044686319, 1047652185, 1050460278,
          1053110176, 1055601479, 1057933813, 1060106826, 1062120190, 1063973603, 1065666786,
          1067199483, 1068571464, 1069782521, 1070832474, 1071721163, 1072448455, 1073014240,
          1073418433, 1073660973, 1073741824,
      }};
  return t;
}

// The bits of 1/pi, most significant first, after 35 zero bits (bit j of the string has the
// weight 2^-(j - 35)), in 8 copies, copy r starting r bits later: floor(2^(e + 32)/pi) mod 2^56
// is the 7 bytes of copy (e + 12) mod 8 from byte (e + 12)/8 on, no shifting needed.
struct InvPiBits {
  u8 b[8][24];
};
inline const InvPiBits& inv_pi_bits() {
  static const InvPiBits t
#if defined(__AVR__)
      __attribute__((section(".progmem.data.tendril_inv_pi_bits")))
#endif
      = {{
          {0x00, 0x00, 0x00, 0x00, 0x05, 0x17, 0xcc, 0x1b, 0x72, 0x72, 0x20, 0xa9,
           0x4f, 0xe1, 0x3a, 0xbe, 0x8f, 0xa9, 0xa6, 0xee, 0x06, 0xdb, 0x14, 0xac},
          {0x00, 0x00, 0x00, 0x00, 0x0a, 0x2f, 0x98, 0x36, 0xe4, 0xe4, 0x41, 0x52,
           0x9f, 0xc2, 0x75, 0x7d, 0x1f, 0x53, 0x4d, 0xdc, 0x0d, 0xb6, 0x29, 0x59},
          {0x00, 0x00, 0x00, 0x00, 0x14, 0x5f, 0x30, 0x6d, 0xc9, 0xc8, 0x82, 0xa5,
           0x3f, 0x84, 0xea, 0xfa, 0x3e, 0xa6, 0x9b, 0xb8, 0x1b, 0x6c, 0x52, 0xb3},
          {0x00, 0x00, 0x00, 0x00, 0x28, 0xbe, 0x60, 0xdb, 0x93, 0x91, 0x05, 0x4a,
           0x7f, 0x09, 0xd5, 0xf4, 0x7d, 0x4d, 0x37, 0x70, 0x36, 0xd8, 0xa5, 0x66},
          {0x00, 0x00, 0x00, 0x00, 0x51, 0x7c, 0xc1, 0xb7, 0x27, 0x22, 0x0a, 0x94,
           0xfe, 0x13, 0xab, 0xe8, 0xfa, 0x9a, 0x6e, 0xe0, 0x6d, 0xb1, 0x4a, 0xcc},
          {0x00, 0x00, 0x00, 0x00, 0xa2, 0xf9, 0x83, 0x6e, 0x4e, 0x44, 0x15, 0x29,
           0xfc, 0x27, 0x57, 0xd1, 0xf5, 0x34, 0xdd, 0xc0, 0xdb, 0x62, 0x95, 0x99},
          {0x00, 0x00, 0x00, 0x01, 0x45, 0xf3, 0x06, 0xdc, 0x9c, 0x88, 0x2a, 0x53,
           0xf8, 0x4e, 0xaf, 0xa3, 0xea, 0x69, 0xbb, 0x81, 0xb6, 0xc5, 0x2b, 0x32},
          {0x00, 0x00, 0x00, 0x02, 0x8b, 0xe6, 0x0d, 0xb9, 0x39, 0x10, 0x54, 0xa7,
           0xf0, 0x9d, 0x5f, 0x47, 0xd4, 0xd3, 0x77, 0x03, 0x6d, 0x8a, 0x56, 0x64},
      }};
  return t;
}

// At t_k = k/64: atan t_k 2^32, 1/(1 + t_k^2) 2^31, t_k/(1 + t_k^2)^2 2^16 (minus half the
// second derivative) and (3 t_k^2 - 1)/(3 (1 + t_k^2)^3) 2^16 (a sixth of the third).
struct AtanPoint {
  u32 a;
  u32 d;
  u16 e;
  i16 f;
};
struct AtanTable {
  AtanPoint p[65];
};
inline const AtanTable& atan_table() {
  static const AtanTable t
#if defined(__AVR__)
      __attribute__((section(".progmem.data.tendril_atan_table")))
#endif
      = {{
          {0u, 2147483648u, 0, -21845},
          {67103403u, 2146959488u, 1024, -21813},
          {134174063u, 2145388542u, 2044, -21718},
          {201179330u, 2142775401u, 3059, -21559},
          {268086748u, 2139127680u, 4064, -21338},
          {334864142u, 2134455963u, 5058, -21057},
          {401479718u, 2128773723u, 6037, -20718},
          {467902142u, 2122097231u, 7000, -20323},
          {534100635u, 2114445438u, 7942, -19875},
          {600045046u, 2105839843u, 8862, -19377},
          {665705938u, 2096304343u, 9758, -18832},
          {731054652u, 2085865075u, 10627, -18244},
          {796063384u, 2074550241u, 11468, -17617},
          {860705235u, 2062389923u, 12278, -16955},
          {924954277u, 2049415895u, 13057, -16261},
          {988785598u, 2035661426u, 13802, -15541},
          {1052175346u, 2021161080u, 14513, -14798},
          {1115100767u, 2005950518u, 15189, -14036},
          {1177540236u, 1990066295u, 15829, -13259},
          {1239473281u, 1973545663u, 16432, -12472},
          {1300880604u, 1956426384u, 16998, -11679},
          {1361744091u, 1938746533u, 17527, -10882},
          {1422046821u, 1920544328u, 18018, -10087},
          {1481773068u, 1901857951u, 18472, -9295},
          {1540908296u, 1882725390u, 18890, -8510},
          {1599439150u, 1863184288u, 19270, -7736},
          {1657353445u, 1843271798u, 19615, -6975},
          {1714640149u, 1823024461u, 19925, -6229},
          {1771289359u, 1802478078u, 20199, -5500},
          {1827292279u, 1781667616u, 20441, -4791},
          {1882641189u, 1760627106u, 20649, -4103},
          {1937329421u, 1739389563u, 20826, -3438},
          {1991351318u, 1717986918u, 20972, -2796},
          {2044702204u, 1696449956u, 21088, -2180},
          {2097378349u, 1674808268u, 21176, -1589},
          {2149376926u, 1653090213u, 21237, -1024},
          {2200695975u, 1631322890u, 21273, -486},
          {2251334363u, 1609532118u, 21283, 25},
          {2301291744u, 1587742423u, 21271, 509},
          {2350568518u, 1565977038u, 21236, 966},
          {2399165791u, 1544257904u, 21181, 1396},
          {2447085334u, 1522605682u, 21106, 1800},
          {2494329546u, 1501039765u, 21012, 2178},
          {2540901408u, 1479578305u, 20902, 2531},
          {2586804454u, 1458238233u, 20775, 2859},
          {2632042727u, 1437035292u, 20634, 3163},
          {2676620741u, 1415984067u, 20479, 3443},
          {2720543452u, 1395098021u, 20312, 3701},
          {2763816217u, 1374389535u, 20133, 3937},
          {2806444766u, 1353869943u, 19943, 4152},
          {2848435164u, 1333549579u, 19744, 4347},
          {2889793788u, 1313437811u, 19536, 4523},
          {2930527289u, 1293543092u, 19320, 4681},
          {2970642571u, 1273872994u, 19097, 4821},
          {3010146761u, 1254434259u, 18868, 4945},
          {3049047184u, 1235232836u, 18634, 5054},
          {3087351340u, 1216273925u, 18395, 5147},
          {3125066878u, 1197562018u, 18151, 5227},
          {3162201579u, 1179100941u, 17905, 5293},
          {3198763333u, 1160893892u, 17655, 5348},
          {3234760121u, 1142943480u, 17404, 5390},
          {3270199995u, 1125251762u, 17150, 5422},
          {3305091067u, 1107820280u, 16895, 5444},
          {3339441485u, 1090650096u, 16640, 5457},
          {3373259426u, 1073741824u, 16384, 5461},
      }};
  return t;
}

// 2^16/(1 + j/128), j = 0 ... 128 (the first clamped to 65535).
struct RecipTable {
  u16 v[129];
};
inline const RecipTable& recip_table() {
  static const RecipTable t
#if defined(__AVR__)
      __attribute__((section(".progmem.data.tendril_recip_table")))
#endif
      = {{
          65535, 65028, 64528, 64035, 63550, 63072, 62602, 62138, 61681, 61231, 60787, 60350, 59919,
          59494, 59075, 58662, 58254, 57852, 57456, 57065, 56680, 56299, 55924, 55554, 55188, 54828,
          54471, 54120, 53773, 53431, 53092, 52759, 52429, 52103, 51782, 51464, 51150, 50840, 50534,
          50231, 49932, 49637, 49345, 49056, 48771, 48489, 48210, 47935, 47663, 47393, 47127, 46864,
          46603, 46346, 46091, 45839, 45590, 45344, 45100, 44859, 44620, 44384, 44151, 43919, 43691,
          43464, 43240, 43019, 42799, 42582, 42367, 42154, 41943, 41734, 41528, 41323, 41121, 40920,
          40721, 40525, 40330, 40137, 39946, 39756, 39569, 39383, 39199, 39017, 38836, 38657, 38480,
          38304, 38130, 37958, 37787, 37617, 37449, 37283, 37118, 36954, 36792, 36631, 36472, 36314,
          36158, 36003, 35849, 35696, 35545, 35395, 35246, 35099, 34953, 34808, 34664, 34521, 34380,
          34239, 34100, 33962, 33825, 33689, 33554, 33421, 33288, 33157, 33026, 32897, 32768,
      }};
  return t;
}

// Table reads (port/progmem.hpp), under the names this file uses.
using ::tendril::pgm_i16;
using ::tendril::pgm_u16;
using ::tendril::pgm_u24_be;
using ::tendril::pgm_u32;
using ::tendril::pgm_u32_be;

// Widening 16x16 products. On the AVR, inline: four hardware 8x8 multiplies each (avr-gcc's
// own choice is a libgcc call with fixed registers, or, for a half taken from a 32-bit value, the
// full 32x32 __mulsi3). mulsu/muls take their operands from r16...r23 ("a").
__attribute__((always_inline)) inline u32 mul_uu(u16 a, u16 b) {
#if defined(__AVR__)
  u32 r;
  u8 z;
  __asm__(
      "mul %A2, %A3\n\tmovw %A0, r0\n\t"
      "mul %B2, %B3\n\tmovw %C0, r0\n\t"
      "clr %1\n\t"
      "mul %B2, %A3\n\tadd %B0, r0\n\tadc %C0, r1\n\tadc %D0, %1\n\t"
      "mul %A2, %B3\n\tadd %B0, r0\n\tadc %C0, r1\n\tadc %D0, %1\n\t"
      "clr __zero_reg__"
      : "=&r"(r), "=&r"(z)
      : "r"(a), "r"(b));
  return r;
#else
  return static_cast<u32>(a) * b;
#endif
}
__attribute__((always_inline)) inline i32 mul_su(i16 a, u16 b) {
#if defined(__AVR__)
  i32 r;
  u8 z;
  __asm__(
      "mul %A2, %A3\n\tmovw %A0, r0\n\t"
      "mulsu %B2, %B3\n\tmovw %C0, r0\n\t"
      "clr %1\n\t"
      "mulsu %B2, %A3\n\tsbc %D0, %1\n\tadd %B0, r0\n\tadc %C0, r1\n\tadc %D0, %1\n\t"
      "mul %A2, %B3\n\tadd %B0, r0\n\tadc %C0, r1\n\tadc %D0, %1\n\t"
      "clr __zero_reg__"
      : "=&r"(r), "=&r"(z)
      : "a"(a), "a"(b));
  return r;
#else
  return static_cast<i32>(a) * static_cast<i32>(b);
#endif
}
__attribute__((always_inline)) inline i32 mul_ss(i16 a, i16 b) {
#if defined(__AVR__)
  i32 r;
  u8 z;
  __asm__(
      "mul %A2, %A3\n\tmovw %A0, r0\n\t"
      "muls %B2, %B3\n\tmovw %C0, r0\n\t"
      "clr %1\n\t"
      "mulsu %B2, %A3\n\tsbc %D0, %1\n\tadd %B0, r0\n\tadc %C0, r1\n\tadc %D0, %1\n\t"
      "mulsu %B3, %A2\n\tsbc %D0, %1\n\tadd %B0, r0\n\tadc %C0, r1\n\tadc %D0, %1\n\t"
      "clr __zero_reg__"
      : "=&r"(r), "=&r"(z)
      : "a"(a), "a"(b));
  return r;
#else
  return static_cast<i32>(a) * b;
#endif
}
// Keeps the compiler from folding shifts (below) back into one looping shift.
template <typename T>
__attribute__((always_inline)) inline T opaque(T v) {
#if defined(__AVR__)
  __asm__("" : "+r"(v));
#endif
  return v;
}
// The high 32 bits of the sum of the byte products a_i b_j 2^(8 (i + j)) with i + j >= 3: a b /
// 2^32 less at most 4 (the ten products that matter, the same on every target).
__attribute__((always_inline)) inline u32 mulhi_uu(u32 a, u32 b) {
#if defined(__AVR__)
  u32 r;
  u8 x, z;
  __asm__(
      "clr %2\n\tclr %1\n\tclr %A0\n\tclr %B0\n\t"
      "mul %D3, %D4\n\tmovw %C0, r0\n\t"
      "mul %C3, %D4\n\tadd %B0, r0\n\tadc %C0, r1\n\tadc %D0, %2\n\t"
      "mul %D3, %C4\n\tadd %B0, r0\n\tadc %C0, r1\n\tadc %D0, %2\n\t"
      "mul %B3, %D4\n\tadd %A0, r0\n\tadc %B0, r1\n\tadc %C0, %2\n\tadc %D0, %2\n\t"
      "mul %C3, %C4\n\tadd %A0, r0\n\tadc %B0, r1\n\tadc %C0, %2\n\tadc %D0, %2\n\t"
      "mul %D3, %B4\n\tadd %A0, r0\n\tadc %B0, r1\n\tadc %C0, %2\n\tadc %D0, %2\n\t"
      "mul %A3, %D4\n\tadd %1, r0\n\tadc %A0, r1\n\tadc %B0, %2\n\tadc %C0, %2\n\tadc %D0, %2\n\t"
      "mul %B3, %C4\n\tadd %1, r0\n\tadc %A0, r1\n\tadc %B0, %2\n\tadc %C0, %2\n\tadc %D0, %2\n\t"
      "mul %C3, %B4\n\tadd %1, r0\n\tadc %A0, r1\n\tadc %B0, %2\n\tadc %C0, %2\n\tadc %D0, %2\n\t"
      "mul %D3, %A4\n\tadd %1, r0\n\tadc %A0, r1\n\tadc %B0, %2\n\tadc %C0, %2\n\tadc %D0, %2\n\t"
      "clr __zero_reg__"
      : "=&r"(r), "=&r"(x), "=&r"(z)
      : "r"(a), "r"(b));
  return r;
#else
  u64 acc = 0;
  for (u8 i = 0; i < 4; ++i) {
    for (u8 j = 0; j < 4; ++j) {
      if (i + j >= 3) {
        acc += static_cast<u64>(((a >> (8 * i)) & 0xFF) * ((b >> (8 * j)) & 0xFF)) << (8 * (i + j));
      }
    }
  }
  return static_cast<u32>(acc >> 32);
#endif
}
// a b / 2^32 with a signed: the magnitude's mulhi_uu, signed.
__attribute__((always_inline)) inline i32 mulhi_su(i32 a, u32 b) {
  return a < 0 ? -static_cast<i32>(mulhi_uu(0u - static_cast<u32>(a), b))
               : static_cast<i32>(mulhi_uu(static_cast<u32>(a), b));
}
// a b / 2^16 with b of 16 bits: at most 1 below the exact value.
__attribute__((always_inline)) inline i32 mul16_su(i32 a, u16 b) {
  return mul_su(static_cast<i16>(a >> 16), b) +
         static_cast<i32>(mul_uu(static_cast<u16>(a), b) >> 16);
}
__attribute__((always_inline)) inline i32 mul16_ss(i32 a, i16 b) {
  return mul_ss(static_cast<i16>(a >> 16), b) + (mul_su(b, static_cast<u16>(a)) >> 16);
}
inline u32 shr32(u32 v, u16 n) {
  if (n >= 32) return 0;
  for (; n >= 8; n -= 8) v >>= 8;
  return v >> n;
}
// On the AVR a 32-bit shift by a constant is a loop of single-bit steps unless the count is 1 or
// a multiple of 8, so the code below shifts by bytes, by one bit, or in 16-bit halves (which
// avr-gcc shifts inline); opaque() keeps the compiler from folding such steps back into one
// looping shift.
__attribute__((always_inline)) inline u16 hi16(u32 v) {
  return static_cast<u16>(v >> 16);
}
// The biased exponent of a float's bits.
__attribute__((always_inline)) inline u8 exponent(u32 bits) {
  return static_cast<u8>(hi16(bits) >> 7);
}

// A float's bits and back. On the AVR an empty asm ties the two to the same registers (avr-gcc
// 5.4 sends a memcpy or a union through the stack).
__attribute__((always_inline)) inline float from_bits(u32 b) {
  float f;
#if defined(__AVR__)
  __asm__("" : "=r"(f) : "0"(b));
#else
  __builtin_memcpy(&f, &b, sizeof f);
#endif
  return f;
}
__attribute__((always_inline)) inline u32 to_bits(float f) {
  u32 b;
#if defined(__AVR__)
  __asm__("" : "=r"(b) : "0"(f));
#else
  __builtin_memcpy(&b, &f, sizeof b);
#endif
  return b;
}

// v 2^-q as a float, rounded to nearest even, the sign bit set when neg; 0 when v = 0 or the
// value is below the normal range (q >= 30 here, so never above it).
__attribute__((always_inline)) inline float scaled_float(u32 v, i16 q, bool neg) {
  if (v == 0) return neg ? -0.0f : 0.0f;
  i16 e = static_cast<i16>(127 + 31 - q);  // the biased exponent of v 2^-q for v in [2^31, 2^32)
#if defined(__AVR__)
  // Normalize (bytes, then bits), round the low byte off, pack (avr-gcc's C for this is 3x longer).
  __asm__(
      "1: tst %D0\n\tbrne 2f\n\t"
      "mov %D0, %C0\n\tmov %C0, %B0\n\tmov %B0, %A0\n\tclr %A0\n\t"
      "subi %A1, 8\n\tsbci %B1, 0\n\trjmp 1b\n"
      "2: sbrc %D0, 7\n\trjmp 3f\n\t"
      "lsl %A0\n\trol %B0\n\trol %C0\n\trol %D0\n\t"
      "subi %A1, 1\n\tsbci %B1, 0\n\trjmp 2b\n"
      "3: lsl %A0\n\tbrcc 5f\n\t"  // below half: down
      "brne 4f\n\t"                // above half: up
      "sbrs %B0, 0\n\trjmp 5f\n"   // a tie, even: down
      "4: sec\n\tadc %B0, __zero_reg__\n\tadc %C0, __zero_reg__\n\tadc %D0, __zero_reg__\n\t"
      "brne 5f\n\tsec\n\tror %D0\n\tsubi %A1, 0xFF\n\tsbci %B1, 0xFF\n"  // 2^24: 2^23, e + 1
      "5: cp __zero_reg__, %A1\n\tcpc __zero_reg__, %B1\n\tbrlt 6f\n\t"
      "clr %A0\n\tclr %B0\n\tclr %C0\n\tclr %D0\n\trjmp 7f\n"
      "6: mov %A0, %B0\n\tmov %B0, %C0\n\tlsl %D0\n\tlsr %A1\n\tror %D0\n\t"
      "mov %C0, %D0\n\tmov %D0, %A1\n"
      "7:"
      : "+r"(v), "+d"(e));
#else
  while ((v >> 24) == 0) {
    v <<= 8;
    e = static_cast<i16>(e - 8);
  }
  while ((v >> 31) == 0) {
    v <<= 1;
    --e;
  }
  u32 mant = v >> 8;  // 24 bits, the leading one included
  const u8 rest = static_cast<u8>(v);
  if (rest > 0x80 || (rest == 0x80 && (mant & 1) != 0)) {
    if (++mant == 0x1000000u) {
      mant = 0x800000u;
      ++e;
    }
  }
  v = e <= 0 ? 0u : (static_cast<u32>(e) << 23) | (mant & 0x7FFFFFu);
#endif
  if (neg) v |= 0x80000000u;
  return from_bits(v);
}
__attribute__((always_inline)) inline float q30_float(i32 v) {
  return v < 0 ? scaled_float(0u - static_cast<u32>(v), 30, true)
               : scaled_float(static_cast<u32>(v), 30, false);
}

// The mantissa (2^23 <= m < 2^24) and exponent of a positive non-NaN float's bits a = m 2^(e -
// 150); subnormals normalized, infinity as 2^128.
inline u32 unpack(u32 a, i16& e) {
  u32 m = a & 0x7FFFFFu;
  e = exponent(a);
  if (e != 0) return m | 0x800000u;
  e = 1;
  while (m < 0x800000u) {
    m <<= 1;
    --e;
  }
  return m;
}

// sin h = h - h^3/6 in Q38 for h in Q38 (|h| <= pi/512; h^5/120 < 1e-13), and h^2 in Q30 (which
// is h^2/2 in Q31).
__attribute__((always_inline)) inline i32 sin_small(i32 hs, u16& h2) {
  const u32 habs = hs < 0 ? 0u - static_cast<u32>(hs) : static_cast<u32>(hs);
  const u16 ha = hi16(opaque((habs + 0x4000u) << 1));  // |h| 2^23
  h2 = hi16(mul_uu(ha, ha) + 0x8000u);
  const u16 h2_6 = hi16(mul_uu(h2, 10923));              // h^2/6 2^30
  const u32 h3_6 = hi16(opaque(mul_uu(ha, h2_6) << 1));  // |h|^3/6 2^38
  return hs < 0 ? hs + static_cast<i32>(h3_6) : hs - static_cast<i32>(h3_6);
}

// Bytes 3 to 6 (bits 24 to 55) of the sum of the byte products m_i c_j 2^(8 (i + j)) with
// i + j >= 2, for m of 24 bits and c = ch 2^32 + cl of 56: (m c / 2^24) mod 2^32, less than 3 low.
__attribute__((always_inline)) inline u32 reduce_mul(u32 m, u32 ch, u32 cl) {
#if defined(__AVR__)
  u32 r;
  u8 x, z;
  // m: %A3 %B3 %C3; c: %A5 %B5 %C5 %D5 (cl), %A4 %B4 %C4 (ch); result bytes 3...6 = %A0...%D0,
  // byte 2 in %1.
  __asm__(
      "clr %2\n\tclr %1\n\tclr %A0\n\tclr %B0\n\tclr %C0\n\tclr %D0\n\t"
      // weight 2: m0 c2, m1 c1, m2 c0
      "mul %A3, %C5\n\tadd %1, r0\n\tadc %A0, r1\n\tadc %B0, %2\n\tadc %C0, %2\n\tadc %D0, %2\n\t"
      "mul %B3, %B5\n\tadd %1, r0\n\tadc %A0, r1\n\tadc %B0, %2\n\tadc %C0, %2\n\tadc %D0, %2\n\t"
      "mul %C3, %A5\n\tadd %1, r0\n\tadc %A0, r1\n\tadc %B0, %2\n\tadc %C0, %2\n\tadc %D0, %2\n\t"
      // weight 3: m0 c3, m1 c2, m2 c1
      "mul %A3, %D5\n\tadd %A0, r0\n\tadc %B0, r1\n\tadc %C0, %2\n\tadc %D0, %2\n\t"
      "mul %B3, %C5\n\tadd %A0, r0\n\tadc %B0, r1\n\tadc %C0, %2\n\tadc %D0, %2\n\t"
      "mul %C3, %B5\n\tadd %A0, r0\n\tadc %B0, r1\n\tadc %C0, %2\n\tadc %D0, %2\n\t"
      // weight 4: m0 c4, m1 c3, m2 c2
      "mul %A3, %A4\n\tadd %B0, r0\n\tadc %C0, r1\n\tadc %D0, %2\n\t"
      "mul %B3, %D5\n\tadd %B0, r0\n\tadc %C0, r1\n\tadc %D0, %2\n\t"
      "mul %C3, %C5\n\tadd %B0, r0\n\tadc %C0, r1\n\tadc %D0, %2\n\t"
      // weight 5: m0 c5, m1 c4, m2 c3
      "mul %A3, %B4\n\tadd %C0, r0\n\tadc %D0, r1\n\t"
      "mul %B3, %A4\n\tadd %C0, r0\n\tadc %D0, r1\n\t"
      "mul %C3, %D5\n\tadd %C0, r0\n\tadc %D0, r1\n\t"
      // weight 6: m0 c6, m1 c5, m2 c4 (low bytes only)
      "mul %A3, %C4\n\tadd %D0, r0\n\t"
      "mul %B3, %B4\n\tadd %D0, r0\n\t"
      "mul %C3, %A4\n\tadd %D0, r0\n\t"
      "clr __zero_reg__"
      : "=&r"(r), "=&r"(x), "=&r"(z)
      : "r"(m), "r"(ch), "r"(cl));
  return r;
#else
  const u64 c = (static_cast<u64>(ch) << 32) | cl;
  u64 acc = 0;
  for (u8 i = 0; i < 3; ++i) {
    for (u8 j = 0; j < 7; ++j) {
      if (i + j >= 2) {
        acc += static_cast<u64>(((m >> (8 * i)) & 0xFF) * ((c >> (8 * j)) & 0xFF)) << (8 * (i + j));
      }
    }
  }
  return static_cast<u32>(acc >> 24);
#endif
}

constexpr u32 k_pi_q30 = 3373259426u;  // pi 2^30 (also pi/2 2^31)
constexpr u32 k_pi_2_q30 = 1686629713u;

}  // namespace detail

// sin x and cos x together (x in rad, any finite x; NaN for a non-finite x).
inline SinCos<float> fast_sincos(float x) {
  using detail::hi16;
  using detail::opaque;
  const u32 bits = detail::to_bits(x);
  const u8 ex = detail::exponent(bits);
  if (ex == 0xFF) {
    const float nan = detail::from_bits(0x7FC00000u);  // (built in registers, not kept in RAM)
    return SinCos<float>{nan, nan};
  }
  if (ex < 127 - 12) return SinCos<float>{x, 1.0f};  // sin x = x, cos x = 1 within rounding
  const u32 m = (bits & 0x7FFFFFu) | 0x800000u;      // |x| = m 2^(ex - 150)
  if (ex < 127 - 8) {
    // |x| < 2^-8 < pi/512: h = x itself (exact, Q38), and sin x relative to x.
    u16 h2;
    const i32 sh = detail::sin_small(static_cast<i32>(m << (ex - 112)), h2);
    return SinCos<float>{detail::scaled_float(static_cast<u32>(sh), 38, (bits >> 31) != 0),
                         detail::q30_float(0x40000000 - static_cast<i32>((h2 + 1u) >> 1))};
  }
  // The window C = floor(2^(ex - 95)/pi) mod 2^56 of 1/pi's bits, as ch 2^32 + cl.
  const u8 j0 = static_cast<u8>(ex - (127 - 12));
  const u8* w = detail::inv_pi_bits().b[j0 & 7] + (j0 >> 3);
  const u32 ch = detail::pgm_u24_be(w), cl = detail::pgm_u32_be(w + 3);
  // t = m C / 2^24 mod 2^32 = |x| 256/pi 2^23 mod 2^32, 0 to 4 units low (1.5e-9 rad each):
  // + 2, and + 2^22 to round n to nearest.
  const u32 t = detail::reduce_mul(m, ch, cl) + 0x400002u;
  const u16 t16 = hi16(t);
  const u8 i = static_cast<u8>(t16 >> 7) & 127;  // n mod 128: the step within the quarter turn
  const u8 q = static_cast<u8>(t16 >> 14);       // the quarter turn
  // h 2^38 = f pi 2^7 for the fraction f = (t mod 2^23) - 2^22 (h = f pi 2^-31 rad).
  const u32 f9 = (opaque(t << 8) << 1) ^ 0x80000000u;  // f 2^9 as two's complement
  const i32 hs = detail::mulhi_su(static_cast<i32>(f9), detail::k_pi_q30);
  u16 h2;
  const i32 sh = detail::sin_small(hs, h2);
  const i32* tab = detail::sin_table().v;
  const i32 s0 = static_cast<i32>(detail::pgm_u32(tab + i));
  const i32 c0 = static_cast<i32>(detail::pgm_u32(tab + (128 - i)));
  // s0 (1 - h^2/2) + c0 (h - h^3/6) and c0 (1 - h^2/2) - s0 (h - h^3/6) in Q30.
  // (s0 in Q15 suffices for s0 h^2/2 < 2e-5.)
  const u16 s15 = hi16((static_cast<u32>(s0) << 1) + 0x8000u);
  const u16 c15 = hi16((static_cast<u32>(c0) << 1) + 0x8000u);
  const i32 sv = s0 - static_cast<i32>(hi16(detail::mul_uu(s15, h2) + 0x8000u)) +
                 ((detail::mulhi_su(sh, static_cast<u32>(c0) << 1) * 2 + 0x80) >> 8);
  const i32 cv = c0 - static_cast<i32>(hi16(detail::mul_uu(c15, h2) + 0x8000u)) -
                 ((detail::mulhi_su(sh, static_cast<u32>(s0) << 1) * 2 + 0x80) >> 8);
  i32 rs, rc;
  switch (q) {
    case 0:
      rs = sv;
      rc = cv;
      break;
    case 1:
      rs = cv;
      rc = -sv;
      break;
    case 2:
      rs = -sv;
      rc = -cv;
      break;
    default:
      rs = -cv;
      rc = sv;
      break;
  }
  if (bits >> 31) rs = -rs;  // sin(-x) = -sin x
  return SinCos<float>{detail::q30_float(rs), detail::q30_float(rc)};
}

inline SinCos<double> fast_sincos(double x) {
  return SinCos<double>{sin(x), cos(x)};
}

// The angle of (x, y) in [-pi, pi] (rad), as atan2; signed zeros are not told apart (y = -0
// counts as +0: (-0, -1) gives pi), (0, 0) gives 0; NaN in, NaN out; infinities as libm
// (atan2(inf, inf) = pi/4); angles below 2^-126 rad flush to zero.
inline float fast_atan2(float y, float x) {
  using detail::hi16;
  using detail::opaque;
  const u32 by = detail::to_bits(y), bx = detail::to_bits(x);
  const u32 ay = by & 0x7FFFFFFFu, ax = bx & 0x7FFFFFFFu;
  if (ay > 0x7F800000u || ax > 0x7F800000u) return x + y;  // NaN
  const bool swap = ay > ax;  // the bits of non-negative floats order as their values
  const u32 hi = swap ? ay : ax, lo = swap ? ax : ay;
  if (hi == 0) return 0.0f;
  const bool neg_x = (bx >> 31) != 0 && ax != 0;
  const bool neg_y = (by >> 31) != 0 && ay != 0;
  u32 a32 = 0;  // atan(lo/hi) 2^32
  u32 v = 0;    // the result v 2^-q, q set early only for a small angle
  i16 q = 0;
  if (lo != 0) {
    i16 eh, el;
    const u32 mh = detail::unpack(hi, eh), ml = detail::unpack(lo, el);
    const i16 d = static_cast<i16>(eh - el);  // >= 0; lo/hi = (ml/mh) 2^-d
    // r0 = 2^39/mh within 2^-15 (relative), q0 = ml/mh 2^16 rounded, then the remainder
    // ml 2^16 - q0 mh (exact, small) times r0 corrects it: r = ml/mh 2^31, in (2^30, 2^32).
    const u8 j = static_cast<u8>(mh >> 16) & 127;
    const u16 t0 = detail::pgm_u16(detail::recip_table().v + j);
    const u16 t1 = detail::pgm_u16(detail::recip_table().v + j + 1);
    const u16 r0 = static_cast<u16>(
        t0 - hi16(detail::mul_uu(static_cast<u16>(t0 - t1), static_cast<u16>(mh))));
    const u32 q0x = detail::mul_uu(static_cast<u16>(ml >> 8), r0) +
                    (detail::mul_uu(static_cast<u16>(ml & 0xFF), r0) >> 8) + 0x4000u;
    const u32 q0 = (static_cast<u32>(hi16(q0x)) << 1) | (static_cast<u16>(q0x) >> 15);
    const u16 q0l = static_cast<u16>(q0), mhl = static_cast<u16>(mh);
    const u16 qm = static_cast<u16>(static_cast<u16>(q0l * static_cast<u16>(mh >> 16)) +
                                    static_cast<u16>(hi16(q0) * mhl));
    const u32 q0mh = detail::mul_uu(q0l, mhl) + (static_cast<u32>(qm) << 16);  // q0 mh mod 2^32
    const i32 rem = static_cast<i32>((ml << 16) - q0mh);
    const u32 q0_15 = (opaque(q0 >> 1) << 16) | ((q0 & 1) != 0 ? 0x8000u : 0u);  // q0 2^15 mod 2^32
    const u32 r = q0_15 + static_cast<u32>(detail::mul16_su(rem, r0) >> 8);
    if (d >= 8) {
      // t < 2^-7: atan t = t (1 - t^2/3) (t^4/5 < 8e-10 relative), relative to t = r 2^-(31 + d).
      u32 am = r;
      if (d < 16) {
        const u16 r16 = hi16(r);  // r 2^-16
        const u32 r2_3 =
            detail::mul_uu(hi16(detail::mul_uu(r16, r16)), 21845);  // (r/2^31)^2/3 2^30
        const u16 c31 = static_cast<u16>(detail::shr32(r2_3, static_cast<u16>(2 * d - 1)));
        am -= static_cast<u32>(hi16(detail::mul_uu(r16, c31))) << 1;  // t^2/3 2^31: c31
      }
      if (!swap && !neg_x) {
        v = am;
        q = static_cast<i16>(31 + d);
      } else {
        a32 = detail::shr32(am, static_cast<u16>(d - 1));
      }
    } else {
      // t 2^31, rounded, at most 2^31 (+ rounding when |x| = |y|).
      const u32 t = d == 0 ? r : ((r >> (d - 1)) + 1) >> 1;
      const u32 u = t + 0x1000000u;
      const u8 k = static_cast<u8>(u >> 24) >> 1;  // the nearest k/64
      // h = t - k/64 in Q38 (|h| <= 1/128), from the low 25 bits of u (h + 2^24 in Q31).
      const i32 h38 = static_cast<i32>((opaque(u >> 1) << 8) ^ 0x80000000u);
      const i16 h22 = static_cast<i16>(h38 >> 16);
      const detail::AtanPoint* p = detail::atan_table().p + k;
      const i16 e2 = static_cast<i16>(
          -static_cast<i16>(detail::pgm_u16(&p->e)) +
          (static_cast<i16>(
               hi16(static_cast<u32>(detail::mul_ss(h22, detail::pgm_i16(&p->f)) + 0x200000))) >>
           6));  // E + h F, Q16
      const u32 e1 = detail::pgm_u32(&p->d) + static_cast<u32>((detail::mul16_ss(h38, e2) * 2) >>
                                                               8);  // D + h (E + h F), Q31
      a32 = detail::pgm_u32(&p->a) + static_cast<u32>((detail::mulhi_su(h38, e1) + 16) >> 5);
    }
  }
  if (q != 0) {
    // a small angle, relative to it
  } else if (!neg_x) {
    if (!swap) {
      v = a32;
      q = 32;
    } else {
      v = detail::k_pi_q30 - ((a32 + 1) >> 1);  // pi/2 - a, Q31
      q = 31;
    }
  } else {
    const u32 a30 = (a32 + 2) >> 2;
    v = swap ? detail::k_pi_2_q30 + a30 : detail::k_pi_q30 - a30;  // pi/2 + a, pi - a
    q = 30;
  }
  return detail::scaled_float(v, q, neg_y);
}

inline double fast_atan2(double y, double x) {
  return atan2(y, x);
}

}  // namespace math
}  // namespace tendril
