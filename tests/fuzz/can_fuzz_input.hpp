#pragma once
// Byte format of the CAN consumer fuzz input, shared by the target and the seed generator.
// A sequence of 12-byte records:
//   [0] flags: bits 0-3 dlc (clamped to 8), bit 4 extended, bit 5 "fix the CRC", bit 6 big time step
//   [1] identifier offset from the base id (0-255; only 0-7 are ours)
//   [2] time step (x 1 ms, or x 100 ms with bit 6)
//   [3] reserved
//   [4..11] data bytes
#include <array>
#include <cstddef>
#include <cstdint>

namespace cfear::fuzz {

inline constexpr std::size_t kCanRecordSize = 12;
inline constexpr std::uint32_t kCanFuzzBaseId = 0x300;

struct CanRecord {
  std::uint8_t flags = 0;
  std::uint8_t id_offset = 0;
  std::uint8_t time_step = 0;
  std::array<std::uint8_t, 8> data{};

  std::array<std::uint8_t, kCanRecordSize> bytes() const {
    std::array<std::uint8_t, kCanRecordSize> b{flags, id_offset, time_step, 0};
    for (std::size_t i = 0; i < 8; ++i) b[4 + i] = data[i];
    return b;
  }
};

inline CanRecord parse_record(const std::uint8_t* p) {
  CanRecord r;
  r.flags = p[0];
  r.id_offset = p[1];
  r.time_step = p[2];
  for (std::size_t i = 0; i < 8; ++i) r.data[i] = p[4 + i];
  return r;
}

}  // namespace cfear::fuzz
