#pragma once
/// @file
/// The project's random draws: a 64-bit Mersenne twister seeded by (seed, stream) through
/// std::seed_seq, with its own uniform and normal variates, because std's distributions are not
/// the same bytes from one standard library to the next. Same seed and stream, same numbers.

#include <cmath>
#include <cstdint>
#include <optional>
#include <random>

namespace prsls {

class RandomDraws {
public:
  /// `salt` keeps the draws of different users of one seed apart (the trigger's, the wind's).
  RandomDraws(std::uint64_t seed, std::uint64_t stream, std::uint32_t salt) {
    std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                           static_cast<std::uint32_t>(stream), static_cast<std::uint32_t>(stream >> 32), salt};
    engine_.seed(sequence);
  }
  /// Uniform in (0, 1).
  double uniform() { return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53; }
  /// Standard normal (Box–Muller, both variates used).
  double normal() {
    if (spare_) {
      const double z = *spare_;
      spare_.reset();
      return z;
    }
    const double radius = std::sqrt(-2 * std::log(uniform())), angle = 2 * M_PI * uniform();
    spare_ = radius * std::sin(angle);
    return radius * std::cos(angle);
  }

private:
  std::mt19937_64 engine_;
  std::optional<double> spare_;
};

}  // namespace prsls
