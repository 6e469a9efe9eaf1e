#pragma once
// Seeded random numbers. Every random draw in agri_fly goes through a Random seeded from
// configuration, so one seed reproduces a flight, a scene or a noise sequence bit for bit.
#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace agri_fly {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  /// Derives an independent stream for a named consumer ("imu", "gps", plant index...), so
  /// adding draws to one consumer does not shift the others.
  static std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream) {
    // splitmix64 finaliser: a well-mixed 64-bit hash of (seed, stream).
    std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  /// Uniform in [lo, hi).
  double uniform(double lo = 0.0, double hi = 1.0) {
    return lo + (hi - lo) * std::uniform_real_distribution<double>(0.0, 1.0)(engine_);
  }
  /// Uniform in [-half_range, +half_range]: Weber-Penn's var(x).
  double symmetric(double half_range) { return half_range == 0.0 ? 0.0 : uniform(-half_range, half_range); }
  /// Integer uniform in [lo, hi].
  int uniformInt(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(engine_); }
  double gaussian(double stddev = 1.0) { return stddev == 0.0 ? 0.0 : stddev * normal_(engine_); }
  Eigen::Vector3d gaussian3(double stddev) {
    return Eigen::Vector3d(gaussian(stddev), gaussian(stddev), gaussian(stddev));
  }
  bool bernoulli(double p) { return uniform() < p; }

  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace agri_fly
