#include "cfear/can/crc8.hpp"

#include <array>

namespace cfear::can {
namespace {
constexpr std::array<std::uint8_t, 256> make_table() noexcept {
  std::array<std::uint8_t, 256> table{};
  for (unsigned i = 0; i < 256; ++i) {
    unsigned reg = i;
    for (int bit = 0; bit < 8; ++bit) reg = (reg & 0x80U) ? ((reg << 1) ^ kCrc8Poly) : (reg << 1);
    table[i] = static_cast<std::uint8_t>(reg);
  }
  return table;
}
constexpr std::array<std::uint8_t, 256> kTable = make_table();
}  // namespace

std::uint8_t crc8_j1850_update(std::uint8_t reg, std::span<const std::uint8_t> bytes) noexcept {
  for (const std::uint8_t b : bytes) reg = kTable[static_cast<std::uint8_t>(reg ^ b)];
  return reg;
}

std::uint8_t crc8_j1850(std::span<const std::uint8_t> bytes) noexcept {
  return static_cast<std::uint8_t>(crc8_j1850_update(kCrc8Init, bytes) ^ kCrc8XorOut);
}

}  // namespace cfear::can
