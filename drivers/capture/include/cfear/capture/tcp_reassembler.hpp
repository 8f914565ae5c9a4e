#pragma once
// Rebuilds one direction of a TCP connection from captured segments: puts out-of-order
// segments back in order, drops retransmitted bytes, and starts at the first segment seen when
// the capture begins mid-stream. Gaps that never fill (a lost packet, a snaplen-cut payload,
// more out-of-order data than the window holds) are skipped and reported as discontinuities.
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <vector>

namespace cfear::capture {

struct TcpStreamStats {
  std::uint64_t segments = 0;          // data segments fed
  std::uint64_t bytes_delivered = 0;
  std::uint64_t retransmitted_bytes = 0;  // already delivered, dropped
  std::uint64_t out_of_order_segments = 0;
  std::uint64_t gaps = 0;              // discontinuities skipped
  std::uint64_t gap_bytes = 0;         // sequence space never seen
};

class TcpReassembler {
 public:
  // `window_bytes`: how much out-of-order data is held while waiting for a missing segment.
  explicit TcpReassembler(std::size_t window_bytes = 4u << 20) : window_(window_bytes) {}

  // A SYN from the sender: its data starts at seq + 1.
  void syn(std::uint32_t seq);
  // One segment's payload. `missing_tail` = payload bytes the capture did not keep (snaplen).
  // In-order bytes become available through take().
  void segment(std::uint32_t seq, std::span<const std::uint8_t> payload, std::size_t missing_tail = 0);
  // End of the capture or connection: whatever is still held is delivered after a gap.
  void flush();

  // Hands out the in-order bytes made ready by the last segment()/flush(), one contiguous
  // piece per call (a gap splits them); `discontinuity` is set when bytes before the piece were
  // skipped. Returns false when nothing is left. Spans stay valid until the next segment()/flush().
  bool take(std::span<const std::uint8_t>& bytes, bool& discontinuity);
  const TcpStreamStats& stats() const noexcept { return stats_; }
  bool started() const noexcept { return started_; }

 private:
  void deliver(std::span<const std::uint8_t> bytes);
  void drain_pending();
  void skip_to_first_pending();
  void gap(std::uint64_t bytes);
  void start_batch();

  struct Piece {
    std::size_t begin;
    bool discontinuity;
  };

  std::size_t window_;
  bool started_ = false;
  std::uint32_t next_seq_ = 0;
  std::map<std::uint64_t, std::vector<std::uint8_t>> pending_;  // key: offset from next_seq_ base
  std::uint64_t base_ = 0;  // 64-bit stream position of next_seq_ (unwraps the 32-bit seq)
  std::size_t pending_bytes_ = 0;
  std::vector<std::uint8_t> ready_;
  std::vector<Piece> pieces_;
  std::size_t next_piece_ = 0;
  bool gap_before_next_ = false;
  TcpStreamStats stats_;
};

}  // namespace cfear::capture
