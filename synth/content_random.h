#pragma once
// Deterministic random numbers keyed by content: every draw is a pure function of (seed, stream,
// counter), so the same interval and word index give the same numbers whatever the speaker, the
// thread or the order of work. This is what makes counterfactuals ("the same content in another
// style") exact.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string_view>

namespace zsm::synth {

// SplitMix64 finaliser: a good 64-bit mixer.
inline constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Combines a parent seed with a child key (interval index, word index, stream name...).
inline constexpr std::uint64_t derive_seed(std::uint64_t parent, std::uint64_t key) {
  return mix64(parent ^ mix64(key + 0x632be59bd9b4e019ULL));
}

// FNV-1a of a short label, to name streams ("word", "noise", ...).
inline constexpr std::uint64_t label_key(std::string_view label) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : label) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return h;
}

// A counter-based stream of uniform and normal numbers.
class ContentRandom {
 public:
  explicit ContentRandom(std::uint64_t seed) : seed_(mix64(seed)) {}
  ContentRandom(std::uint64_t seed, std::string_view stream) : ContentRandom(derive_seed(seed, label_key(stream))) {}

  std::uint64_t next_u64() { return mix64(seed_ + 0x9e3779b97f4a7c15ULL * ++counter_); }
  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Integer in [0, n).
  std::uint64_t below(std::uint64_t n) { return n == 0 ? 0 : next_u64() % n; }
  // Standard normal (Box-Muller, one value per call).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::uint64_t seed_;
  std::uint64_t counter_ = 0;
};

}  // namespace zsm::synth
