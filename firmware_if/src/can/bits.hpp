#pragma once
// Raw access to little-endian (Intel) signals in an 8-byte payload, and physical <-> raw.
#include <array>
#include <cmath>
#include <cstdint>

#include "cfear/can/messages.hpp"

namespace cfear::can::detail {

inline std::uint64_t load_word(const std::array<std::uint8_t, 8>& data) noexcept {
  std::uint64_t word = 0;
  for (int i = 7; i >= 0; --i) word = (word << 8) | data[static_cast<std::size_t>(i)];
  return word;
}
inline void store_word(std::array<std::uint8_t, 8>& data, std::uint64_t word) noexcept {
  for (auto& b : data) {
    b = static_cast<std::uint8_t>(word);
    word >>= 8;
  }
}
inline std::uint64_t mask_of(const SignalSpec& s) noexcept {
  return s.length >= 64 ? ~0ULL : (1ULL << s.length) - 1;
}
inline std::uint64_t get_raw(std::uint64_t word, const SignalSpec& s) noexcept {
  return (word >> s.start_bit) & mask_of(s);
}
inline void put_raw(std::uint64_t& word, const SignalSpec& s, std::uint64_t raw) noexcept {
  const std::uint64_t m = mask_of(s) << s.start_bit;
  word = (word & ~m) | ((raw << s.start_bit) & m);
}

// Physical value -> raw bits: NaN -> "not available" (or 0 without one), rounded, saturated to
// the representable range minus the "not available" raw.
inline std::uint64_t to_raw(const SignalSpec& s, double phys) noexcept {
  if (std::isnan(phys)) {  // infinities saturate below
    return s.has_na ? not_available_raw(s) : 0;
  }
  const std::int64_t min_raw = s.is_signed ? -(std::int64_t{1} << (s.length - 1)) : 0;
  std::int64_t max_raw = s.is_signed ? (std::int64_t{1} << (s.length - 1)) - 1
                                     : static_cast<std::int64_t>(mask_of(s));
  if (s.has_na) --max_raw;
  const double r = std::round((phys - s.offset) / s.scale);
  std::int64_t raw = 0;
  if (r <= static_cast<double>(min_raw)) {
    raw = min_raw;
  } else if (r >= static_cast<double>(max_raw)) {
    raw = max_raw;
  } else {
    raw = static_cast<std::int64_t>(r);
  }
  return static_cast<std::uint64_t>(raw) & mask_of(s);
}

// Raw bits -> signed integer value of the signal.
inline std::int64_t raw_value(const SignalSpec& s, std::uint64_t raw) noexcept {
  if (s.is_signed && s.length < 64 && (raw >> (s.length - 1)) != 0) {
    return static_cast<std::int64_t>(raw | ~mask_of(s));
  }
  return static_cast<std::int64_t>(raw);
}

// Raw bits -> physical value (NaN for the "not available" raw).
inline double to_physical(const SignalSpec& s, std::uint64_t raw) noexcept {
  if (s.has_na && raw == not_available_raw(s)) return std::nan("");
  return static_cast<double>(raw_value(s, raw)) * s.scale + s.offset;
}

}  // namespace cfear::can::detail
