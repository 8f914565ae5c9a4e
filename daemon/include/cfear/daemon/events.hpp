#pragma once
// Log events from the real-time threads (rx, odometry). Those threads never call spdlog: they
// push small fixed records into an SPSC ring, and the supervisor thread formats and logs them,
// rate-limiting repeats (first one at once, then at most one per interval with a count).
#include <array>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "cfear/daemon/spsc_ring.hpp"

namespace spdlog { class logger; }

namespace cfear::daemon {

enum class EventKind : std::uint8_t {
  Connected, ConnectFailed, Disconnected, Silence, ConfigAccepted, ConfigRejected,
  MessageRejected, RingFull, Fft16Bit, FftOverCapacity,
  ScanIncomplete, ScanOverflow, ScanOverBudget, ScanInvalid, SweepReset, EstimatorReset,
  CaptureEnded, CaptureFailed,  // file source: end of the capture (a = bytes), unreadable data
  RadarIdentity,                // ConfigurationData: model, serial, firmware, data width (once per connection)
  ConfigProtobufProblem,        // ConfigurationData undecodable, or its bin size disagrees with the fixed bytes
  HealthRejected,               // a Health message (type 40) that does not decode (text: why)
  Count
};

struct Event {
  EventKind kind = EventKind::Connected;
  std::int64_t a = 0;
  std::int64_t b = 0;
  std::array<char, 120> text{};  // NUL-terminated detail

  static Event make(EventKind kind, std::int64_t a = 0, std::int64_t b = 0, std::string_view text = {}) noexcept {
    Event e;
    e.kind = kind;
    e.a = a;
    e.b = b;
    const std::size_t n = text.size() < e.text.size() - 1 ? text.size() : e.text.size() - 1;
    if (n > 0) std::memcpy(e.text.data(), text.data(), n);  // an empty view may hold nullptr
    e.text[n] = '\0';
    return e;
  }
};

using EventQueue = SpscRing<Event>;

// Allows the first occurrence of a kind at once, then one per interval; counts the rest.
class RateLimiter {
 public:
  explicit RateLimiter(std::int64_t interval_ns) noexcept : interval_ns_(interval_ns) {}
  // True when this occurrence should be logged; `suppressed` = how many were held back since.
  bool allow(std::size_t key, std::int64_t now_ns, std::uint64_t& suppressed) noexcept;

 private:
  static constexpr std::size_t kKeys = 64;
  std::int64_t interval_ns_;
  std::array<std::int64_t, kKeys> last_{};
  std::array<bool, kKeys> seen_{};
  std::array<std::uint64_t, kKeys> held_{};
};

// Formats and logs every queued event (supervisor thread).
void drain_events(EventQueue& queue, RateLimiter& limiter, spdlog::logger& log, std::int64_t now_ns);

}  // namespace cfear::daemon
