// Size and seed of the randomised sweeps in the tests.
//
// Every sweep is seeded and reproducible. Its count has a default that keeps the suite fast
// and can be raised for a long soak: `TENDRIL_SWEEP_COUNT=10000000 ctest ...`, or
// `<test binary> --sweep-count=10000000` (the test main turns the flag into the variable).
#pragma once

#include <cstdlib>
#include <string>

namespace tendril::test {

inline long sweep_count(long default_count) {
  if (const char* s = std::getenv("TENDRIL_SWEEP_COUNT")) {
    const long n = std::strtol(s, nullptr, 10);
    if (n > 0) return n;
  }
  return default_count;
}

inline unsigned sweep_seed(unsigned default_seed = 20240611u) {
  if (const char* s = std::getenv("TENDRIL_SWEEP_SEED")) return static_cast<unsigned>(std::strtoul(s, nullptr, 10));
  return default_seed;
}

}  // namespace tendril::test
