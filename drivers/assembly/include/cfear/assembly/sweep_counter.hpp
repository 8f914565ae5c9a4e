#pragma once
// The 16-bit sweep counter of Navtech FFT packets: +1 per packet sent, wrapping at 65536. One
// reading of the step between two packets for every place that splits rotations (the scan
// assembler, and the daemon's ring feeder, which counts rotations lost to a full ring), so
// both split at the same radar restarts.
#include <algorithm>
#include <cstdint>

namespace cfear::assembly {

struct SweepStep {
  enum class Kind : std::uint8_t {
    Repeat,   // the same counter again: a duplicate packet
    Forward,  // `advanced` packets on (1: the next one; more: packets lost in between)
    Back,     // a little older than the last one: a late (reordered) packet
    Restart,  // too far either way for either: the radar restarted its counter
  };
  Kind kind = Kind::Repeat;
  std::uint32_t advanced = 0;
};

// `window`: the largest step read as lost packets forward or as a late packet back. A
// restart whose new counter lands within `window` of the old one cannot be told from those.
inline SweepStep sweep_step(std::uint16_t last, std::uint16_t now, std::uint32_t window) noexcept {
  window = std::min<std::uint32_t>(window, 32767);
  const auto delta = static_cast<std::uint16_t>(now - last);
  if (delta == 0) return {SweepStep::Kind::Repeat, 0};
  if (delta <= window) return {SweepStep::Kind::Forward, delta};
  if (delta < 65536U - window) return {SweepStep::Kind::Restart, 0};
  return {SweepStep::Kind::Back, 0};
}

}  // namespace cfear::assembly
