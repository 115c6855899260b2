// Reproducible randomness (docs/fdi.md, "Random streams"): every stream is xoshiro256** seeded from
// the scenario seed and a stream number through splitmix64, and normals come from Box-Muller written out here,
// so a seed gives the same numbers whatever the standard library, --jobs or shard.
#pragma once
#include <cmath>
#include <cstdint>

#include "ftcsim/core/types.hpp"

namespace ftcsim {

// Stream numbers: one per random source, fixed forever (changing one changes every seeded result).
inline constexpr std::uint64_t kStreamEncoder0 = 0;  // wheel w's encoder is stream kStreamEncoder0 + w
inline constexpr std::uint64_t kStreamPose = 4;      // the pose sensor: x, y, psi in that order
inline constexpr std::uint64_t kStreamFault0 = 5;    // fault event f is stream kStreamFault0 + f: onset, health
inline constexpr std::uint64_t kStreamCurrent0 = 1ull << 32;  // wheel w's motor-current sensor (dynamic plant)

// splitmix64 (Steele, Lea, Flood 2014; Vigna's reference code): advances x and returns the next output.
inline std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// xoshiro256** 1.0 (Blackman, Vigna 2018).
class Rng {
 public:
  Rng() : Rng(0, 0) {}
  // The state is four successive splitmix64 outputs from x0 = seed ^ (stream * 0xD1B54A32D192ED03): distinct
  // streams of one seed start from unrelated states.
  Rng(std::uint64_t seed, std::uint64_t stream) {
    std::uint64_t x = seed ^ (stream * 0xD1B54A32D192ED03ull);
    for (auto& w : s_) w = splitmix64(x);
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  // The generator's four words and whether a second normal is held (the batch steps the same streams in lanes).
  const std::uint64_t* words() const { return s_; }
  bool holds_spare() const { return has_spare_; }
  // Uniform on [0, 1): the top 53 bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Standard normal by Box-Muller: u1 on (0, 1], u2 on [0, 1); z0 = sqrt(-2 ln u1) cos(2 pi u2) is returned and
  // z1 = sqrt(-2 ln u1) sin(2 pi u2) is kept for the next call.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = static_cast<double>((next() >> 11) + 1) * 0x1.0p-53;
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * kPi * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
  double spare_{0.0};
  bool has_spare_{false};
};

}  // namespace ftcsim
