// Random numbers for the Monte Carlo sampler: fast, and reproducible per chunk of work.
//
// Each chunk of samples draws from its own generator, seeded from (seed, stream, chunk) alone,
// so a run gives the same samples whatever the number of threads and whichever thread takes
// which chunk. xoshiro256+ (Blackman and Vigna) for the uniforms: a few cycles per number, and
// its weak low bits are dropped by taking the top 53 for a double. SplitMix64 expands the seed.
#pragma once

#include <cstdint>

namespace tendril::host::analysis {

// One step of SplitMix64: a bijective mix of the 64-bit state.
constexpr std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

class Xoshiro256Plus {
 public:
  // The generator of chunk `chunk` of stream `stream` of a run seeded with `seed`.
  Xoshiro256Plus(std::uint64_t seed, std::uint64_t stream, std::uint64_t chunk) {
    std::uint64_t sm = seed;
    std::uint64_t mixed = splitmix64(sm) ^ (stream * 0xd1b54a32d192ed03ull);
    mixed = splitmix64(mixed) ^ chunk;
    for (std::uint64_t& w : s_) w = splitmix64(mixed);
  }

  std::uint64_t next() {
    const std::uint64_t result = s_[0] + s_[3];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = (s_[3] << 45) | (s_[3] >> 19);
    return result;
  }

  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t s_[4];
};

}  // namespace tendril::host::analysis
