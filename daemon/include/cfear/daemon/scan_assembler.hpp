#pragma once
// Builds complete rotations from azimuth packets, in a preallocated double buffer: while the
// estimator reads one finished scan, the next rotation fills the other buffer.
//
// Rules (the azimuth's index in the rotation comes from its encoder ticks):
//  - a rotation ends when its last index arrives, or when the index wraps (0/360 deg);
//  - duplicates (index already filled, or the same sweep counter again) are discarded;
//  - out-of-order packets are placed at their index;
//  - packets that belong to an already finished rotation (late) are discarded;
//  - a sweep-counter jump that is neither a small gap nor a small step back means the radar
//    restarted: the partial scan is dropped and the next scan is flagged `reset` (counters
//    are compared within one connection; a geometry marker starts a new connection);
//  - a geometry change or disconnect ends the partial scan;
//  - a finished scan missing more than max_missing_share of its azimuths is dropped
//    (incomplete, or overflow when the rx thread lost azimuths to a full ring).
// Rows of a finished scan are compacted (present azimuths only, in angle order), so the view
// never contains a row that was not received. No allocation after construction.
#include <array>
#include <cstdint>
#include <vector>

#include "cfear/daemon/azimuth_slot.hpp"
#include "cfear/scan.hpp"

namespace cfear::daemon {

enum class ScanFate : std::uint8_t { Ready, Incomplete, Overflow };

struct AssembledScan {
  ScanFate fate = ScanFate::Ready;
  cfear::PolarScanView view;      // valid until the second-next finished scan
  std::uint32_t expected = 0;     // azimuths per rotation
  std::uint32_t received = 0;
  std::int64_t last_recv_ns = 0;  // monotonic arrival of the newest azimuth in the scan
  bool reset = false;             // radar restarted before this scan: reset the estimator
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

  // Feeds one ring slot. Returns how many scans it finished (0, 1 or 2); read them with
  // finished(i). A finished scan stays readable until two more scans have finished.
  std::size_t add(const AzimuthSlot& slot);
  const AssembledScan& finished(std::size_t i) const noexcept { return out_[i]; }

  const AssemblerStats& stats() const noexcept { return stats_; }
  const Geometry& geometry() const noexcept { return geometry_; }

 private:
  struct Buffer {
    std::vector<std::uint8_t> bins;  // max_azimuths * max_bins
    std::vector<double> angle;
    std::vector<std::int64_t> stamp;
    std::vector<std::uint8_t> present;
    std::uint32_t received = 0;
    std::uint32_t max_index = 0;
    std::uint32_t overflow_losses = 0;
    std::int64_t last_recv_ns = 0;
    bool reset = false;
  };

  void start_scan(bool reset);
  void finish_scan(std::size_t& emitted, bool force_drop);  // current buffer -> out_, switches buffers
  void place(const AzimuthSlot& slot, std::uint32_t index);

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

}  // namespace cfear::daemon
