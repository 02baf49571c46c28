// A libFuzzer custom mutator that knows the protocol's numbers: a quarter of the mutations
// replace one number of the input (a run of digits, signs, points and exponents) by another of
// any magnitude (d.ddde±K with K in -330..330, the scalars' edges, zeros, long integers);
// the rest are libFuzzer's own. Byte-level mutations rarely turn `30` into `3e17`, and a
// controller's planning differs by magnitude (a sweep of 10^17 deg, a target 10^300 mm out).
// Included once by each target's source.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size,
                                        std::size_t max_size);

namespace tendril::fuzz {

inline bool number_char(std::uint8_t c) {
  return (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E';
}

// A number of a random kind and magnitude, as text.
inline std::string random_number(std::minstd_rand& rng) {
  static const char* const k_edges[] = {
      "3.4028235e38", "3.40282347e38", "1.7976931348623157e308", "1.17549435e-38", "1e-45",
      "4.9e-324",     "16777217",      "9007199254740993",       "0",              "-0",
      "1e999",        "2147483648",    "4294967296",             "65536",          "1e-9"};
  char b[48];
  switch (rng() % 4) {
    case 0:
      return k_edges[rng() % (sizeof(k_edges) / sizeof(k_edges[0]))];
    case 1: {  // a long integer
      std::string s = rng() % 2 ? "-" : "";
      s += static_cast<char>('1' + rng() % 9);
      for (unsigned n = rng() % 24; n > 0; --n) s += static_cast<char>('0' + rng() % 10);
      return s;
    }
    default: {  // d.ddde±K
      const int k = static_cast<int>(rng() % 661) - 330;
      std::snprintf(b, sizeof(b), "%s%u.%03ue%d", rng() % 2 ? "-" : "",
                    static_cast<unsigned>(1 + rng() % 9),
                    static_cast<unsigned>(rng() % 1000), k);
      return b;
    }
  }
}

// Replaces one number of data[0, size) with random_number() and sets size to the new size;
// false when it holds none or the result would not fit max_size.
inline bool mutate_number(std::uint8_t* data, std::size_t& size, std::size_t max_size,
                          std::minstd_rand& rng) {
  std::size_t starts[64];
  std::size_t ends[64];
  std::size_t n = 0;
  for (std::size_t i = 0; i < size && n < 64;) {
    if (!number_char(data[i]) || data[i] == 'e' || data[i] == 'E') {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < size && number_char(data[j])) ++j;
    starts[n] = i;
    ends[n++] = j;
    i = j;
  }
  if (n == 0) return false;
  const std::size_t k = rng() % n;
  const std::string r = random_number(rng);
  const std::size_t old_len = ends[k] - starts[k];
  if (size - old_len + r.size() > max_size) return false;
  std::memmove(data + starts[k] + r.size(), data + ends[k], size - ends[k]);
  std::memcpy(data + starts[k], r.data(), r.size());
  size = size - old_len + r.size();
  return true;
}

}  // namespace tendril::fuzz

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size,
                                               std::size_t max_size, unsigned seed) {
  std::minstd_rand rng(seed);
  if (rng() % 4 == 0 && tendril::fuzz::mutate_number(data, size, max_size, rng)) return size;
  return LLVMFuzzerMutate(data, size, max_size);
}
