#pragma once
// CRC-8 SAE J1850 (poly 0x1D, init 0xFF, xorout 0xFF, no reflection): check("123456789") = 0x4B.
// The E2E protection of every cfeard CAN frame (AUTOSAR E2E profile 1 style).
#include <cstdint>
#include <span>

namespace cfear::can {

inline constexpr std::uint8_t kCrc8Poly = 0x1D;
inline constexpr std::uint8_t kCrc8Init = 0xFF;
inline constexpr std::uint8_t kCrc8XorOut = 0xFF;

// Feeds `bytes` into a running (not yet xor-ed) CRC register; start with kCrc8Init.
std::uint8_t crc8_j1850_update(std::uint8_t reg, std::span<const std::uint8_t> bytes) noexcept;
// Complete CRC of `bytes` (init and final xor applied).
std::uint8_t crc8_j1850(std::span<const std::uint8_t> bytes) noexcept;

}  // namespace cfear::can
