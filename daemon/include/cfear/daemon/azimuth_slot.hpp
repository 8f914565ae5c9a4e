#pragma once
// One slot of the rx -> odometry ring: one azimuth packet (header fields + bins), or a marker
// telling the assembler that the connection or the radar geometry changed. Bins live in an
// arena allocated once with the ring; a slot only points into it.
#include <cstdint>

#include "cfear/assembly/scan_assembler.hpp"

namespace cfear::daemon {

struct AzimuthSlot {
  enum class Kind : std::uint8_t {
    Azimuth,       // an FFT packet
    Geometry,      // a (re)connection delivered this configuration; a partial scan ends
    Disconnected,  // the connection ended; a partial scan ends
  };
  Kind kind = Kind::Azimuth;
  std::uint16_t sweep_counter = 0;
  std::uint16_t encoder_ticks = 0;
  std::uint32_t bin_count = 0;
  std::uint32_t dropped_before = 0;  // azimuths rx dropped (ring full) since the previous slot
  std::int64_t stamp_ns = 0;         // radar time (UNIX ns)
  std::int64_t recv_ns = 0;          // monotonic time the packet's last byte was received
  cfear::assembly::Geometry geometry;                 // Kind::Geometry
  std::uint8_t* bins = nullptr;      // -> arena, capacity.max_bins bytes

  cfear::assembly::AzimuthPacket packet() const noexcept {
    return {sweep_counter, encoder_ticks, bins, bin_count, stamp_ns, recv_ns, dropped_before};
  }
};

}  // namespace cfear::daemon
