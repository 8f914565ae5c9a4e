#include "cfear/can/consumer.hpp"

#include "cfear/can/packer.hpp"

namespace cfear::can {
namespace {
constexpr std::uint32_t kAllMessages = (1U << kMessageCount) - 1;
}

const char* to_string(Consumer::Verdict verdict) noexcept {
  switch (verdict) {
    case Consumer::Verdict::Accepted: return "accepted";
    case Consumer::Verdict::CounterError: return "alive counter not previous + 1";
    case Consumer::Verdict::BadCrc: return "bad CRC";
    case Consumer::Verdict::BadLength: return "dlc is not 8";
    case Consumer::Verdict::NotOurs: return "not a cfeard message";
  }
  return "unknown verdict";
}

const char* to_string(Consumer::Health health) noexcept {
  switch (health) {
    case Consumer::Health::NeverReceived: return "never received";
    case Consumer::Health::Valid: return "valid";
    case Consumer::Health::Invalid: return "invalid (repeated errors)";
    case Consumer::Health::TimedOut: return "timed out";
  }
  return "unknown health";
}

void Consumer::count_error(Track& track) noexcept {
  if (track.errors < config_.max_errors) ++track.errors;
}

Consumer::Verdict Consumer::on_frame(const Frame& frame, std::int64_t now_ns) noexcept {
  ++stats_.frames;
  const std::optional<MessageId> id = message_of(frame, config_.layout);
  if (!id) {
    ++stats_.not_ours;
    return Verdict::NotOurs;
  }
  Track& track = tracks_[static_cast<std::size_t>(*id)];
  if (frame.dlc != 8) {
    ++stats_.bad_length;
    count_error(track);
    return Verdict::BadLength;
  }
  if (!e2e_ok(*id, frame.data)) {
    ++stats_.bad_crc;
    count_error(track);
    return Verdict::BadCrc;
  }
  const std::uint8_t counter = alive_counter(frame.data);
  const bool in_order = track.seen && counter == ((track.last_counter + 1) & 0x0FU);
  const bool counter_error = track.seen && !in_order;
  if (counter_error) {
    ++stats_.counter_errors;
    count_error(track);
  } else if (track.errors > 0) {
    --track.errors;
  }
  track.seen = true;
  track.last_counter = counter;
  track.last_ns = now_ns;
  ++stats_.accepted;
  assemble(*id, frame, now_ns);
  return counter_error ? Verdict::CounterError : Verdict::Accepted;
}

void Consumer::assemble(MessageId id, const Frame& frame, std::int64_t now_ns) noexcept {
  const std::uint8_t seq = sequence4(frame.data);
  const std::uint32_t bit = 1U << static_cast<unsigned>(id);
  // A different sequence, or a repeat of a message already in this set, starts a new set.
  if (assembling_mask_ != 0 && (seq != assembling_seq_ || (assembling_mask_ & bit) != 0)) {
    ++stats_.sets_incomplete;
    assembling_mask_ = 0;
  }
  if (assembling_mask_ == 0) {
    assembling_ = OdometrySet{};
    assembling_seq_ = seq;
  }
  unpack_message(id, frame.data, assembling_);
  assembling_mask_ |= bit;
  if (assembling_mask_ != kAllMessages) return;
  assembling_mask_ = 0;
  for (std::size_t i = 0; i < kMessageCount; ++i) {
    if (health(static_cast<MessageId>(i), now_ns) != Health::Valid) {
      ++stats_.sets_invalid;
      return;
    }
  }
  complete_ = assembling_;
  complete_ready_ = true;
  ++stats_.sets_complete;
}

Consumer::Health Consumer::health(MessageId id, std::int64_t now_ns) const noexcept {
  const Track& track = tracks_[static_cast<std::size_t>(id)];
  if (!track.seen) return Health::NeverReceived;
  const std::int64_t timeout = config_.cycle_time_ns * static_cast<std::int64_t>(config_.timeout_cycles);
  if (now_ns - track.last_ns > timeout) return Health::TimedOut;
  if (track.errors >= config_.max_errors) return Health::Invalid;
  return Health::Valid;
}

std::optional<OdometrySet> Consumer::take_set() noexcept {
  if (!complete_ready_) return std::nullopt;
  complete_ready_ = false;
  return complete_;
}

}  // namespace cfear::can
