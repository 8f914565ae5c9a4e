#pragma once
// Two doubles at once for the registration's residual loop (GCC/Clang vector extensions:
// SSE2 on x86-64, NEON on aarch64). Arithmetic on Lanes is written as on double (a scalar
// operand is broadcast); what differs is spelt out here: comparison masks, selection,
// square root and the logarithm. Every function also takes a plain double, so one template
// serves the vector loop and scalar callers alike.
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace cfear {

using Lanes = double __attribute__((vector_size(16)));
using LaneBits = std::int64_t __attribute__((vector_size(16)));
inline constexpr std::uint32_t kLanes = 2;

inline Lanes load_lanes(const double* p) noexcept {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline double lane_sum(Lanes v) noexcept { return v[0] + v[1]; }

// `mask ? a : b` per lane; a Lanes comparison gives the mask (all ones where true).
inline Lanes select(LaneBits mask, Lanes a, Lanes b) noexcept {
  return std::bit_cast<Lanes>((mask & std::bit_cast<LaneBits>(a)) | (~mask & std::bit_cast<LaneBits>(b)));
}
inline double select(bool mask, double a, double b) noexcept { return mask ? a : b; }

inline Lanes lane_sqrt(Lanes v) noexcept { return Lanes{std::sqrt(v[0]), std::sqrt(v[1])}; }
inline double lane_sqrt(double v) noexcept { return std::sqrt(v); }

namespace detail {

// ln(1 + i / 2^kLogTableBits) and its reciprocal point, tabulated at compile time (the
// atanh series, converged far below double precision on [1, 2)).
inline constexpr int kLogTableBits = 7;
struct LogTableEntry {
  double inverse;  // 1 / c
  double log;      // ln c
};
consteval double log_by_series(double c) {
  const double s = (c - 1.0) / (c + 1.0);
  double term = s;
  double sum = 0.0;
  for (int k = 1; k < 99; k += 2) {
    sum += term / k;
    term *= s * s;
  }
  return 2.0 * sum;
}
consteval std::array<LogTableEntry, 1U << kLogTableBits> make_log_table() {
  std::array<LogTableEntry, 1U << kLogTableBits> table{};
  for (std::uint32_t i = 0; i < table.size(); ++i) {
    const double c = 1.0 + static_cast<double>(i) / static_cast<double>(table.size());
    table[i] = {1.0 / c, log_by_series(c)};
  }
  return table;
}
inline constexpr auto kLogTable = make_log_table();

// ln(1 + r) for 0 <= r < 2^-kLogTableBits, to r^5: relative error < r^5 / 6 < 1e-11.
template <typename T>
T log1p_small(T r) noexcept {
  const T r2 = r * r;
  return (r - 0.5 * r2) + r2 * (r * (1.0 / 3.0) - 0.25 * r2 + r2 * r * 0.2);
}

}  // namespace detail

// ln(x) for finite x >= 1, inline (a libm call inside the residual loop would spill every
// accumulator around it, and it has no two-lane form): x = 2^e m, m in [1, 2); the top
// mantissa bits pick c <= m from a table, so ln x = e ln 2 + ln c + ln(1 + (m / c - 1)) with
// no division. ln(1) is exactly 0.
inline double log_at_least_one(double x) noexcept {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  const auto e = static_cast<double>(static_cast<std::int64_t>(bits >> 52) - 1023);
  const double m = std::bit_cast<double>((bits & 0x000FFFFFFFFFFFFFULL) | 0x3FF0000000000000ULL);
  const auto& c = detail::kLogTable[(bits >> (52 - detail::kLogTableBits)) & (detail::kLogTable.size() - 1)];
  return e * 0.6931471805599453 + (c.log + detail::log1p_small(m * c.inverse - 1.0));
}
inline Lanes log_at_least_one(Lanes x) noexcept {
  const auto bits = std::bit_cast<LaneBits>(x);
  // The exponent as a double without an int64 conversion (none on SSE2): 2^52 + e read as a
  // double (x >= 1, so the sign bit is clear).
  const Lanes e = std::bit_cast<Lanes>((bits >> 52) | 0x4330000000000000LL) - (4503599627370496.0 + 1023.0);
  const Lanes m = std::bit_cast<Lanes>((bits & 0x000FFFFFFFFFFFFFLL) | 0x3FF0000000000000LL);
  const LaneBits index = (bits >> (52 - detail::kLogTableBits)) & static_cast<std::int64_t>(detail::kLogTable.size() - 1);
  const auto& c0 = detail::kLogTable[static_cast<std::size_t>(index[0])];
  const auto& c1 = detail::kLogTable[static_cast<std::size_t>(index[1])];
  const Lanes inverse{c0.inverse, c1.inverse};
  const Lanes log_c{c0.log, c1.log};
  return e * 0.6931471805599453 + (log_c + detail::log1p_small(m * inverse - 1.0));
}

}  // namespace cfear
