#include "cfear/capture/tcp_reassembler.hpp"

namespace cfear::capture {

void TcpReassembler::syn(std::uint32_t seq) {
  if (started_) return;  // a retransmitted SYN
  started_ = true;
  next_seq_ = seq + 1;
}

void TcpReassembler::start_batch() {
  if (next_piece_ < pieces_.size()) return;  // the caller has not taken everything yet
  ready_.clear();
  pieces_.clear();
  next_piece_ = 0;
}

void TcpReassembler::deliver(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) return;
  if (pieces_.empty() || gap_before_next_) pieces_.push_back({ready_.size(), gap_before_next_});
  gap_before_next_ = false;
  ready_.insert(ready_.end(), bytes.begin(), bytes.end());
  next_seq_ += static_cast<std::uint32_t>(bytes.size());
  base_ += bytes.size();
  stats_.bytes_delivered += bytes.size();
}

void TcpReassembler::gap(std::uint64_t bytes) {
  ++stats_.gaps;
  stats_.gap_bytes += bytes;
  next_seq_ += static_cast<std::uint32_t>(bytes);
  base_ += bytes;
  gap_before_next_ = true;
}

void TcpReassembler::segment(std::uint32_t seq, std::span<const std::uint8_t> payload,
                             std::size_t missing_tail) {
  start_batch();
  if (payload.empty() && missing_tail == 0) return;
  ++stats_.segments;
  if (!started_) {  // capture began mid-stream: the first data seen is the start
    started_ = true;
    next_seq_ = seq;
  }
  // Signed distance in sequence space handles the 32-bit wrap.
  const auto offset = static_cast<std::int32_t>(seq - next_seq_);
  if (offset < 0) {  // (partly) retransmitted: keep only the new bytes
    const auto dup = static_cast<std::size_t>(-static_cast<std::int64_t>(offset));
    const std::size_t total = payload.size() + missing_tail;
    if (dup >= total) {
      stats_.retransmitted_bytes += total;
      return;
    }
    stats_.retransmitted_bytes += dup;
    if (dup >= payload.size()) {
      missing_tail -= dup - payload.size();
      payload = {};
    } else {
      payload = payload.subspan(dup);
    }
    seq = next_seq_;
  }
  if (seq == next_seq_) {
    deliver(payload);
    if (missing_tail > 0) gap(missing_tail);  // bytes the capture did not keep
    drain_pending();
    return;
  }
  ++stats_.out_of_order_segments;
  const std::uint64_t key = base_ + static_cast<std::uint32_t>(seq - next_seq_);
  auto& slot = pending_[key];
  if (slot.size() < payload.size()) {
    pending_bytes_ += payload.size() - slot.size();
    slot.assign(payload.begin(), payload.end());
  }
  // A held segment's cut tail is found as a hole when the stream reaches it.
  while (pending_bytes_ > window_) skip_to_first_pending();
}

void TcpReassembler::drain_pending() {
  while (!pending_.empty()) {
    auto it = pending_.begin();
    if (it->first > base_) return;  // still a hole before it
    const std::uint64_t skip = base_ - it->first;
    if (skip < it->second.size()) {
      stats_.retransmitted_bytes += skip;
      deliver(std::span<const std::uint8_t>(it->second).subspan(static_cast<std::size_t>(skip)));
    } else {
      stats_.retransmitted_bytes += it->second.size();
    }
    pending_bytes_ -= it->second.size();
    pending_.erase(it);
  }
}

void TcpReassembler::skip_to_first_pending() {
  if (pending_.empty()) return;
  const std::uint64_t first = pending_.begin()->first;
  if (first > base_) gap(first - base_);
  drain_pending();
}

void TcpReassembler::flush() {
  start_batch();
  while (!pending_.empty()) skip_to_first_pending();
}

bool TcpReassembler::take(std::span<const std::uint8_t>& bytes, bool& discontinuity) {
  if (next_piece_ >= pieces_.size()) return false;
  const Piece& p = pieces_[next_piece_];
  const std::size_t end = next_piece_ + 1 < pieces_.size() ? pieces_[next_piece_ + 1].begin : ready_.size();
  bytes = std::span<const std::uint8_t>(ready_.data() + p.begin, end - p.begin);
  discontinuity = p.discontinuity;
  ++next_piece_;
  return true;
}

}  // namespace cfear::capture
