#pragma once
// Small, fast, seedable random numbers for the simulator. Every scan (and every azimuth) is
// seeded from (sequence seed, time) so a scan renders to the same bytes no matter which scans
// were rendered before it or in which order.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace cfear::sim {

constexpr std::uint64_t splitmix64(std::uint64_t x) noexcept {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

constexpr std::uint64_t mix_seed(std::uint64_t a, std::uint64_t b) noexcept {
  return splitmix64(a ^ splitmix64(b + 0x632be59bd9b4e019ULL));
}

// Natural logarithm good to ~1e-4 relative for positive normal floats; used where an 8-bit
// output makes std::log's last digits irrelevant and it runs for millions of bins per scan.
inline float fast_ln(float x) noexcept {
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(x);
  auto exponent = static_cast<std::int32_t>((bits >> 23) & 0xffU) - 127;
  float m = std::bit_cast<float>((bits & 0x007fffffU) | 0x3f800000U);  // [1, 2)
  if (m > 1.41421356F) {
    m *= 0.5F;
    ++exponent;
  }
  // ln(m) = 2 atanh(z), z = (m - 1) / (m + 1), |z| < 0.172: four series terms suffice.
  const float z = (m - 1.0F) / (m + 1.0F);
  const float z2 = z * z;
  const float ln_m = 2.0F * z * (1.0F + z2 * (1.0F / 3.0F + z2 * (0.2F + z2 * (1.0F / 7.0F))));
  return static_cast<float>(exponent) * 0.69314718F + ln_m;
}

// fast_ln of four floats at once (GCC/Clang vector extensions: SSE2 on x86-64, NEON on arm64),
// the same IEEE operations in the same order, so bit-identical to fast_ln on each lane.
typedef float Float4 __attribute__((vector_size(16)));
typedef std::int32_t Int4 __attribute__((vector_size(16)));
inline Float4 fast_ln4(Float4 x) noexcept {
  Int4 bits;
  std::memcpy(&bits, &x, sizeof bits);
  Int4 exponent = ((bits >> 23) & 0xff) - 127;
  const Int4 mantissa_bits = (bits & 0x007fffff) | 0x3f800000;
  Float4 m;
  std::memcpy(&m, &mantissa_bits, sizeof m);
  const Int4 big = m > 1.41421356F;  // -1 (all bits) where true
  m = big ? m * 0.5F : m;
  exponent -= big;
  const Float4 z = (m - 1.0F) / (m + 1.0F);
  const Float4 z2 = z * z;
  const Float4 ln_m = 2.0F * z * (1.0F + z2 * (1.0F / 3.0F + z2 * (0.2F + z2 * (1.0F / 7.0F))));
  return __builtin_convertvector(exponent, Float4) * 0.69314718F + ln_m;
}

// xoshiro256+ : enough quality for noise and speckle, a handful of cycles per draw.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) noexcept {
    for (auto& word : s_) {
      seed = splitmix64(seed);
      word = seed;
    }
  }
  std::uint64_t next() noexcept {
    const std::uint64_t result = s_[0] + s_[3];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = std::rotl(s_[3], 45);
    return result;
  }
  // Uniform in [0, 1).
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
  // Uniform float in (0, 1]: never 0, so its logarithm is finite.
  float uniform_open_f() noexcept {
    return (static_cast<float>(next() >> 40) + 1.0F) * 0x1.0p-24F;
  }
  // Exponential with mean 1 (the power of a Rayleigh-distributed amplitude).
  float exponential_f() noexcept { return -fast_ln(uniform_open_f()); }
  // out[i] = exponential_f() for i = 0 … n-1 (the same numbers), four logarithms at a time.
  void fill_exponential(float* out, std::size_t n) noexcept {
    for (std::size_t i = 0; i < n; ++i) out[i] = uniform_open_f();
    std::size_t i = 0;
    for (; i + 4 <= n; i += 4) {
      Float4 v;
      std::memcpy(&v, out + i, sizeof v);
      v = -fast_ln4(v);
      std::memcpy(out + i, &v, sizeof v);
    }
    for (; i < n; ++i) out[i] = -fast_ln(out[i]);
  }
  bool chance(double p) noexcept { return uniform() < p; }
  int integer(int lo, int hi) noexcept {  // inclusive
    return lo + static_cast<int>(uniform() * static_cast<double>(hi - lo + 1));
  }

 private:
  std::uint64_t s_[4]{};
};

}  // namespace cfear::sim
