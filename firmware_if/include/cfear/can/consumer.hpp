#pragma once
// Consumer side of the CAN contract, as a careful ECU decodes it:
//  - a frame with wrong length or bad CRC is dropped (no value update) and counts as an error;
//  - the alive counter must be previous + 1 (mod 16); a miss counts as an error (values are
//    still taken); every good frame forgives one error;
//  - a message with `max_errors` (5) outstanding errors is Invalid until they are forgiven;
//  - a message not received for timeout_cycles (10) x cycle time is TimedOut.
//  - frames sharing one sequence value are assembled into a set; take_set() returns a set once
//    all messages arrived with that sequence while Valid.
// Time is passed in by the caller (any monotonic clock, ns). No allocation, no exceptions.
#include <array>
#include <cstdint>
#include <optional>

#include "cfear/can/frame.hpp"
#include "cfear/can/messages.hpp"

namespace cfear::can {

class Consumer {
 public:
  struct Config {
    Layout layout;
    std::int64_t cycle_time_ns = kCycleTimeMs * 1'000'000;
    std::uint32_t timeout_cycles = 10;
    std::uint8_t max_errors = 5;
  };

  enum class Verdict : std::uint8_t {
    Accepted,      // CRC and counter fine, values taken
    CounterError,  // values taken, counter not previous + 1 (first frame never is)
    BadCrc,        // dropped
    BadLength,     // dlc != 8: dropped
    NotOurs,       // identifier outside the message set: ignored
  };

  enum class Health : std::uint8_t { NeverReceived, Valid, Invalid, TimedOut };

  struct Stats {
    std::uint64_t frames = 0;
    std::uint64_t accepted = 0;
    std::uint64_t counter_errors = 0;
    std::uint64_t bad_crc = 0;
    std::uint64_t bad_length = 0;
    std::uint64_t not_ours = 0;
    std::uint64_t sets_complete = 0;
    std::uint64_t sets_incomplete = 0;  // a new sequence started before the previous set completed
    std::uint64_t sets_invalid = 0;     // all frames arrived, but some message was not Valid
  };

  Consumer() noexcept : Consumer(Config{}) {}
  explicit Consumer(Config config) noexcept : config_(config) {}

  Verdict on_frame(const Frame& frame, std::int64_t now_ns) noexcept;
  Health health(MessageId id, std::int64_t now_ns) const noexcept;
  // The newest complete set not yet taken.
  std::optional<OdometrySet> take_set() noexcept;

  const Stats& stats() const noexcept { return stats_; }
  const Config& config() const noexcept { return config_; }

 private:
  struct Track {
    bool seen = false;
    std::uint8_t last_counter = 0;
    std::uint8_t errors = 0;
    std::int64_t last_ns = 0;
  };

  void count_error(Track& track) noexcept;
  void assemble(MessageId id, const Frame& frame, std::int64_t now_ns) noexcept;

  Config config_;
  std::array<Track, kMessageCount> tracks_{};
  OdometrySet assembling_;
  std::uint8_t assembling_seq_ = 0;
  std::uint32_t assembling_mask_ = 0;
  OdometrySet complete_;
  bool complete_ready_ = false;
  Stats stats_;
};

const char* to_string(Consumer::Verdict verdict) noexcept;
const char* to_string(Consumer::Health health) noexcept;

}  // namespace cfear::can
