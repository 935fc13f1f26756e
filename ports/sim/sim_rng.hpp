// Seeded pseudo-random numbers for the simulator. std::mt19937_64's output
// sequence is fixed by the C++ standard ([rand.predef]: the 10000th value is
// 9981545732273789042), but std::uniform_real_distribution and
// std::normal_distribution are implementation-defined, so the distributions
// are written here: same seed -> same numbers on every standard library.
#pragma once
#include <cmath>
#include <cstdint>
#include <random>

namespace skyray::sim {

/// SplitMix64 finaliser (Steele, Lea, Flood 2014): decorrelates derived seeds.
inline std::uint64_t mix_seed(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Independent streams per purpose (scene, lidar frame k, gnss, ...), so that
/// frames can be generated in any order or in parallel and stay identical.
enum class Stream : std::uint64_t { kScene = 1, kTrajectory, kLidar, kGnss, kAhrs, kOdometry, kBuses };

class SimRng {
 public:
  explicit SimRng(std::uint64_t seed) : gen_(mix_seed(seed)) {}
  SimRng(std::uint64_t seed, Stream stream, std::uint64_t index = 0)
      : gen_(mix_seed(mix_seed(seed ^ (static_cast<std::uint64_t>(stream) << 56)) + index)) {}

  /// Uniform in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  /// Integer in [lo, hi] (tiny modulo bias is irrelevant here).
  int uniform_int(int lo, int hi) {
    const auto span = static_cast<std::uint64_t>(hi - lo + 1);
    return lo + static_cast<int>(gen_() % span);
  }
  bool bernoulli(double p) { return uniform01() < p; }
  /// Standard normal by Box-Muller; the second value of each pair is kept
  /// for the next call (the sequence still depends only on the call order).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform01();
    if (u1 < 1e-300) u1 = 1e-300;
    const double u2 = uniform01();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(6.283185307179586 * u2);
    has_spare_ = true;
    return r * std::cos(6.283185307179586 * u2);
  }
  double normal(double mean, double sigma) { return mean + sigma * normal(); }

 private:
  std::mt19937_64 gen_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace skyray::sim
