#pragma once
// Builds complete rotations from azimuth packets, in a preallocated double buffer: while the
// estimator reads one finished scan, the next rotation fills the other buffer.
//
// Rules (the azimuth's index in the rotation comes from its encoder ticks):
//  - a rotation ends when its last index arrives, or when the index wraps (0/360 deg): the
//    angle goes back by more than half a turn, or the sweep counter places the packet nearer
//    its position in the next rotation than in this one (a boundary lost to a full ring);
//  - duplicates (index already filled, or the same sweep counter again) are discarded;
//  - out-of-order packets are placed at their index;
//  - packets that belong to an already finished rotation (late) are discarded;
//  - a sweep-counter jump that is neither a small gap nor a small step back means the radar
//    restarted: the partial scan is dropped and the next scan is flagged `reset` (counters
//    are compared within one connection; set_geometry() starts a new connection);
//  - more than a rotation's worth of azimuths lost to a full ring (`dropped_before`) ends the
//    rotation in progress, and the next packet is the counter's new reference;
//  - a geometry change or disconnect ends the partial scan;
//  - a finished scan missing more than max_missing_share of its azimuths is dropped
//    (incomplete, or overflow when the producer lost azimuths, `dropped_before`).
// Rows of a finished scan are compacted (present azimuths only, in angle order), so the view
// never contains a row that was not received. No allocation after construction.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cfear/navtech/configuration_data.hpp"
#include "cfear/navtech/messages.hpp"
#include "cfear/scan.hpp"

namespace cfear::assembly {

// Radar geometry of one connection, from its configuration message.
struct Geometry {
  std::uint32_t azimuths = 0;      // per rotation
  std::uint32_t bins = 0;          // per azimuth
  std::uint32_t encoder_size = 0;  // ticks per rotation
  double range_resolution_m = 0.0;
  double range_offset_m = 0.0;
  double rotation_hz = 0.0;

  // The geometry a Colossus configuration message announces (the one reading of its units).
  // The bin size is the ConfigurationData protobuf's exact rangeresolutionmetres when the
  // message carries it, else the fixed bytes' bin_size (rounded to 0.1 mm).
  static Geometry of(const navtech::Configuration& c) noexcept {
    return of(c, navtech::read_configuration(c).bin_size);
  }
  static Geometry of(const navtech::Configuration& c, const navtech::BinSize& bin_size) noexcept {
    Geometry g;
    g.azimuths = c.azimuth_samples;
    g.bins = c.range_in_bins;
    g.encoder_size = c.encoder_size;
    g.range_resolution_m = bin_size.metres;
    g.range_offset_m = static_cast<double>(c.range_offset);
    g.rotation_hz = c.rotation_hz();
    return g;
  }
};

// One FFT packet's fields, as the assembler needs them. `bins` is read during add() only.
struct AzimuthPacket {
  std::uint16_t sweep_counter = 0;
  std::uint16_t encoder_ticks = 0;
  const std::uint8_t* bins = nullptr;  // 8-bit bins (16-bit data reduced to its top 8 bits)
  std::uint32_t bin_count = 0;
  std::int64_t stamp_ns = 0;           // radar time (UNIX ns)
  std::int64_t recv_ns = 0;            // when the packet's last byte arrived (monotonic / capture)
  std::uint32_t dropped_before = 0;    // azimuths the producer lost since the previous packet
};

enum class ScanFate : std::uint8_t { Ready, Incomplete, Overflow };

struct AssembledScan {
  ScanFate fate = ScanFate::Ready;
  cfear::PolarScanView view;                     // valid until the second-next finished scan
  const std::uint16_t* encoder_ticks = nullptr;  // per row of view, like view.azimuth_rad
  std::uint32_t expected = 0;                    // azimuths per rotation
  std::uint32_t received = 0;
  std::int64_t last_recv_ns = 0;                 // arrival of the newest azimuth in the scan
  bool reset = false;                            // radar restarted before this scan: reset the estimator
};

struct AssemblerStats {
  std::uint64_t azimuths = 0;
  std::uint64_t duplicates = 0;
  std::uint64_t out_of_order = 0;
  std::uint64_t late = 0;
  std::uint64_t sweep_resets = 0;
  std::uint64_t before_geometry = 0;  // azimuths before any configuration (discarded)
  std::uint64_t over_capacity = 0;    // azimuths whose index/bins exceed capacity (discarded)
};

class ScanAssembler {
 public:
  ScanAssembler(std::uint32_t max_azimuths, std::uint32_t max_bins, double max_missing_share);

  // Each call returns how many scans it finished (0, 1 or 2); read them with finished(i).
  // A finished scan stays readable until two more scans have finished.
  std::size_t add(const AzimuthPacket& packet);
  // A (re)connection delivered this configuration: the partial scan ends. A geometry beyond
  // the capacity is refused (the following azimuths count as before_geometry).
  std::size_t set_geometry(const Geometry& geometry);
  // The connection or the data ended: the partial scan ends.
  std::size_t disconnect();

  const AssembledScan& finished(std::size_t i) const noexcept { return out_[i]; }
  const AssemblerStats& stats() const noexcept { return stats_; }
  const Geometry& geometry() const noexcept { return geometry_; }
  std::uint32_t max_azimuths() const noexcept { return max_azimuths_; }
  std::uint32_t max_bins() const noexcept { return max_bins_; }

 private:
  struct Buffer {
    std::vector<std::uint8_t> bins;  // max_azimuths * max_bins
    std::vector<double> angle;
    std::vector<std::int64_t> stamp;
    std::vector<std::uint16_t> ticks;
    std::vector<std::uint8_t> present;
    std::uint32_t received = 0;
    std::uint32_t max_index = 0;
    std::uint32_t overflow_losses = 0;
    std::int64_t last_recv_ns = 0;
    bool reset = false;
  };

  void start_scan(bool reset);
  void finish_scan(std::size_t& emitted, bool force_drop);  // current buffer -> out_, switches buffers
  void compact(Buffer& b, AssembledScan& out) const;
  void place(const AzimuthPacket& packet, std::uint32_t index);
  std::size_t end_partial();

  std::uint32_t max_azimuths_;
  std::uint32_t max_bins_;
  double max_missing_share_;
  Geometry geometry_;
  std::array<Buffer, 2> buffers_;
  std::size_t current_ = 0;
  bool open_ = false;           // the current buffer holds a partial scan
  bool expect_start_ = false;   // the last scan ended on its last index: late packets may follow
  bool pending_reset_ = false;
  bool have_sweep_ = false;
  std::uint16_t last_sweep_ = 0;
  std::uint32_t pending_overflow_ = 0;
  std::array<AssembledScan, 2> out_{};
  AssemblerStats stats_;
};

}  // namespace cfear::assembly
