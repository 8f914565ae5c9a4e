#pragma once
// One interface over every recorded radar input: dataset folders (Oxford, Boreas, MulRan,
// generic polar PNG), simulator output and packet captures. Used by `cfear replay`, the fake
// radar (`cfear serve`) and the daemon's file input, so all of them see the same scans.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "cfear/scan.hpp"

namespace cfear::datasets {

// What the source knows about the sensor; mirrors the Navtech configuration message.
struct SensorInfo {
  std::string model;                 // "CTS350-X", "CIR204", "simulated", …
  std::uint32_t azimuths = 400;      // per rotation
  std::uint32_t bins = 3768;         // per azimuth
  std::uint32_t encoder_size = 5600; // ticks per rotation
  double range_resolution_m = 0.0438;
  double range_offset_m = 0.0;
  double rotation_hz = 4.0;
  bool clockwise = false;            // the estimator's sensor.clockwise for this data
};

// One scan that owns its memory. Buffers are reused from scan to scan (readers resize them
// only when the geometry changes), so a replay loop does not allocate per scan.
struct OwnedScan {
  std::uint32_t azimuths = 0;
  std::uint32_t bins = 0;
  std::vector<std::uint8_t> bins8;          // azimuths * bins, row-major
  std::vector<std::uint16_t> encoder_ticks; // per azimuth
  std::vector<double> azimuth_rad;          // per azimuth, from the ticks
  std::vector<std::int64_t> stamp_ns;       // per azimuth
  std::vector<std::uint8_t> valid;          // per azimuth, 1 = valid
  std::int64_t scan_stamp_ns = 0;           // the dataset's own stamp for the scan (file name …)
  double range_resolution_m = 0.0438;
  double range_offset_m = 0.0;
  bool restart = false;  // the radar restarted before this scan (captures): the estimator starts over

  PolarScanView view() const noexcept {
    PolarScanView v;
    v.azimuth_count = azimuths;
    v.bin_count = bins;
    v.row_stride = bins;
    v.depth = BinDepth::U8;
    v.bins8 = bins8.data();
    v.azimuth_rad = azimuth_rad.data();
    v.stamp_ns = stamp_ns.data();
    v.range_resolution_m = range_resolution_m;
    v.range_offset_m = range_offset_m;
    return v;
  }
};

class RadarSource {
 public:
  virtual ~RadarSource() = default;
  virtual const SensorInfo& sensor() const noexcept = 0;
  // Reads the next scan into `out`. Returns false at the end of the data. Throws
  // SourceError (below) for malformed input, with a message naming the file.
  virtual bool next(OwnedScan& out) = 0;
  // Number of scans, when known up front (for progress lines); 0 when unknown.
  virtual std::size_t size_hint() const noexcept { return 0; }
};

struct SourceError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace cfear::datasets
