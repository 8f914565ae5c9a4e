#pragma once
// Producer side of the CAN contract: one OdometrySet -> kMessageCount 8-byte frames.
#include <array>
#include <cstdint>
#include <optional>

#include "cfear/can/frame.hpp"
#include "cfear/can/messages.hpp"

namespace cfear::can {

using FrameSet = std::array<Frame, kMessageCount>;  // indexed by MessageId

// Packs one message of `set` with the given alive counter (low 4 bits used), CRC included.
Frame pack_message(MessageId id, const OdometrySet& set, std::uint8_t alive_counter,
                   const Layout& layout) noexcept;

// Writes the fields carried by message `id` from `data` into `into` (others untouched);
// "not available" raws become NaN / nullopt, and `into.sequence` gets the 4-bit sequence.
// No E2E check here: see e2e_ok() and Consumer.
void unpack_message(MessageId id, const std::array<std::uint8_t, 8>& data,
                    OdometrySet& into) noexcept;

// Which message of the set `frame` is (by id and width), or nullopt.
std::optional<MessageId> message_of(const Frame& frame, const Layout& layout) noexcept;

// E2E fields of a payload.
std::uint8_t e2e_crc(MessageId id, const std::array<std::uint8_t, 8>& data) noexcept;
inline bool e2e_ok(MessageId id, const std::array<std::uint8_t, 8>& data) noexcept {
  return e2e_crc(id, data) == data[0];
}
inline std::uint8_t alive_counter(const std::array<std::uint8_t, 8>& data) noexcept {
  return data[1] & 0x0FU;
}
inline std::uint8_t sequence4(const std::array<std::uint8_t, 8>& data) noexcept {
  return static_cast<std::uint8_t>(data[1] >> 4);
}

// Packs whole sets, keeping one alive counter per message (+1 mod 16 per pack()).
class Packer {
 public:
  explicit Packer(Layout layout = {}) noexcept : layout_(layout) {}

  FrameSet pack(const OdometrySet& set) noexcept;
  const Layout& layout() const noexcept { return layout_; }

 private:
  Layout layout_;
  std::array<std::uint8_t, kMessageCount> counters_{};
};

}  // namespace cfear::can
