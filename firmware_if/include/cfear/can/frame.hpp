#pragma once
// A classic CAN frame and where the cfeard message set sits in the identifier space.
#include <array>
#include <cstdint>

namespace cfear::can {

struct Frame {
  std::uint32_t id = 0;   // 11-bit or 29-bit identifier (without flag bits)
  bool extended = false;  // 29-bit identifier
  std::uint8_t dlc = 8;
  std::array<std::uint8_t, 8> data{};

  friend bool operator==(const Frame&, const Frame&) = default;
};

inline constexpr std::uint32_t kMaxStandardId = 0x7FF;
inline constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFF;

// Messages are at consecutive identifiers base_id + MessageId (see messages.hpp).
struct Layout {
  std::uint32_t base_id = 0x300;
  bool extended = false;  // use 29-bit identifiers

  // True when every message id of the set fits the chosen identifier width.
  bool valid() const noexcept;
};

}  // namespace cfear::can
