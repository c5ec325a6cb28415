#pragma once
// Seeded random streams for the simulator. Every random draw comes from a named stream
// (std::mt19937_64 seeded from the trial seed and the stream's name, e.g.
// "detections/table-side"), so one camera's draws never depend on how many draws another
// stream made or on the order in which streams are evaluated. Uniform, normal and Poisson
// draws are computed here from the raw 64-bit engine output rather than through the
// standard distributions, whose algorithms differ between standard libraries: the same seed
// gives the same numbers on every platform.

#include <cmath>
#include <cstdint>
#include <random>
#include <string_view>

namespace mvtrack {

// SplitMix64 finaliser: decorrelates nearby seeds.
inline uint64_t MixSeed(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Seed of stream `name` for trial seed `seed` (FNV-1a of the name, mixed with the seed).
inline uint64_t StreamSeed(uint64_t seed, std::string_view name) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : name) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return MixSeed(MixSeed(seed) ^ h);
}

class Rng {
 public:
  Rng(uint64_t seed, std::string_view stream) : engine_(StreamSeed(seed, stream)) {}

  // Uniform in [0, 1).
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Uniform integer in [lo, hi].
  int UniformInt(int lo, int hi) {
    const auto span = static_cast<uint64_t>(hi - lo) + 1;
    return lo + static_cast<int>(engine_() % span);
  }
  bool Bernoulli(double p) { return Uniform() < p; }
  // Standard normal by Box-Muller (no cached second value, so each call costs one pair).
  double Normal() {
    const double u1 = 1.0 - Uniform();  // (0, 1]
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  double Normal(double sigma) { return sigma * Normal(); }
  // Poisson by inversion (fine for the small rates used here).
  int Poisson(double lambda) {
    if (lambda <= 0.0) return 0;
    const double limit = std::exp(-lambda);
    double p = Uniform();
    int k = 0;
    while (p > limit && k < 1000) {
      p *= Uniform();
      ++k;
    }
    return k;
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace mvtrack
