// Small deterministic random numbers and hashes, the same on every platform:
// std::*_distribution and std::hash differ between standard libraries, and "same seed,
// same bytes" must hold everywhere (initialisation, batch sampling, procedural data).
#pragma once

#include <cstdint>
#include <string_view>

namespace ptn::nn {

// SplitMix64 (Steele, Lea, Flood 2014): 64 bits of state, passes BigCrush.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1), from the top 53 bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), n > 0 (the tiny modulo bias is irrelevant here).
  std::uint32_t below(std::uint32_t n) { return static_cast<std::uint32_t>(next() % n); }
  bool chance(double p) { return uniform() < p; }
  // An independent stream for a sub-task (a part, an object), so adding draws in one
  // place does not shift every later one.
  Rng fork(std::uint64_t salt) { return Rng(next() ^ (salt * 0xd1b54a32d192ed03ULL)); }

  std::uint64_t state() const { return state_; }

 private:
  std::uint64_t state_;
};

// 64-bit FNV-1a of the bytes.
inline std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

}  // namespace ptn::nn
