#pragma once
// Collects azimuth packets into whole rotations for offline use (captures). A rotation ends
// when the azimuth wraps (the slot index falls by more than half a turn). Each packet lands in
// the slot its encoder reading points at, so reordered packets are put back in place and
// duplicates are ignored; slots no packet reached stay zero, are marked invalid, and get an
// angle and a timestamp interpolated from the rotation rate. A rotation with fewer valid
// slots than `min_fill` of the azimuth count (for example the partial first turn of a capture
// that starts mid-rotation) is dropped and counted.
#include <cstdint>
#include <span>

#include "cfear/datasets/radar_source.hpp"

namespace cfear::capture {

struct RotationStats {
  std::uint64_t packets = 0;
  std::uint64_t duplicates = 0;          // a second packet for a slot already filled
  std::uint64_t scans = 0;               // rotations handed out
  std::uint64_t dropped_incomplete = 0;  // rotations under min_fill
  std::uint64_t missing_azimuths = 0;    // invalid slots in the scans handed out
};

class RotationAssembler {
 public:
  explicit RotationAssembler(double min_fill = 0.95) : min_fill_(min_fill) {}

  // Sets the geometry (sizes the buffers); an unfinished rotation is dropped.
  void configure(const datasets::SensorInfo& sensor);
  // One azimuth packet; `bins` are 8-bit (wider data is scaled down by the caller). Returns
  // true when this packet closed a rotation that is now ready for take().
  bool add(std::uint16_t encoder_ticks, std::int64_t stamp_ns, std::span<const std::uint8_t> bins);
  // End of data: closes the rotation in progress; true when it was kept.
  bool finish();
  // Moves the ready rotation into `out` (buffers are swapped, not copied).
  void take(datasets::OwnedScan& out);

  const RotationStats& stats() const noexcept { return stats_; }
  bool configured() const noexcept { return configured_; }

 private:
  bool close_rotation();
  void clear(datasets::OwnedScan& scan) const;

  double min_fill_;
  datasets::SensorInfo sensor_;
  bool configured_ = false;
  datasets::OwnedScan filling_;
  datasets::OwnedScan ready_;
  bool has_ready_ = false;
  std::uint32_t filled_ = 0;
  std::int64_t last_slot_ = -1;
  RotationStats stats_;
};

}  // namespace cfear::capture
