// Formatting and rate-limiting of the real-time threads' log events.
#include "cfear/daemon/events.hpp"

#include <spdlog/spdlog.h>

#include "cfear/daemon/counters.hpp"

namespace cfear::daemon {

const char* to_string(RadarState state) noexcept {
  switch (state) {
    case RadarState::Connecting: return "connecting";
    case RadarState::WaitingConfig: return "waiting-config";
    case RadarState::Streaming: return "streaming";
    case RadarState::Lost: return "radar-lost";
    case RadarState::Fault: return "fault";
  }
  return "?";
}

bool RateLimiter::allow(std::size_t key, std::int64_t now_ns, std::uint64_t& suppressed) noexcept {
  key %= kKeys;
  if (seen_[key] && now_ns - last_[key] < interval_ns_) {
    ++held_[key];
    return false;
  }
  suppressed = held_[key];
  held_[key] = 0;
  seen_[key] = true;
  last_[key] = now_ns;
  return true;
}

namespace {

// Events that are always logged (state changes a user must see) vs. repeatable warnings.
bool always(EventKind k) {
  return k == EventKind::Connected || k == EventKind::ConfigAccepted || k == EventKind::ConfigRejected ||
         k == EventKind::SweepReset || k == EventKind::CaptureEnded || k == EventKind::CaptureFailed ||
         k == EventKind::RadarIdentity;
}

void log_one(spdlog::logger& log, const Event& e, std::uint64_t suppressed) {
  const char* text = e.text.data();
  std::string more;
  if (suppressed > 0) more = fmt::format(" ({} similar suppressed)", suppressed);
  switch (e.kind) {
    case EventKind::Connected: log.info("radar: connected to {}", text); break;
    case EventKind::ConnectFailed: log.warn("radar: {}; retrying in {} ms{}", text, e.a, more); break;
    case EventKind::Disconnected: log.warn("radar: connection ended: {}{}", text, more); break;
    case EventKind::Silence: log.warn("radar: no data for {} ms, reconnecting{}", e.a, more); break;
    case EventKind::ConfigAccepted: log.info("radar: configuration {}", text); break;
    case EventKind::ConfigRejected: log.error("radar: configuration refused: {} (state fault)", text); break;
    case EventKind::MessageRejected: log.warn("radar: message rejected: {}{}", text, more); break;
    case EventKind::RingFull:
      log.warn("rx: ring full, {} dropped (odometry behind){}", text[0] != '\0' ? text : "azimuth", more);
      break;
    case EventKind::Fft16Bit:
      log.info("radar: 16-bit FFT data: reduced to its top 8 bits (counted in fft_16bit){}", more);
      break;
    case EventKind::FftOverCapacity:
      log.warn("radar: FFT packet with {} bins over the configured {} bins, dropped{}", e.a, e.b, more);
      break;
    case EventKind::ScanIncomplete:
      log.warn("scan dropped (incomplete): {} of {} azimuths{}", e.a, e.b, more);
      break;
    case EventKind::ScanOverflow: log.warn("scan dropped (overflow): {}{}", text, more); break;
    case EventKind::ScanOverBudget:
      log.warn("scan dropped (over budget): {:.1f} ms > {:.1f} ms{}", static_cast<double>(e.a) * 1e-6,
               static_cast<double>(e.b) * 1e-6, more);
      break;
    case EventKind::ScanInvalid: log.warn("scan dropped (invalid): {}{}", text, more); break;
    case EventKind::SweepReset: log.warn("radar: sweep counter reset (radar restarted): estimator reset"); break;
    case EventKind::EstimatorReset:
      log.warn("estimator reset: {:.0f} ms gap between scans{}", static_cast<double>(e.a) * 1e-6, more);
      break;
    case EventKind::CaptureEnded:
      log.info("capture: end of the file after {} bytes{}{}", e.a, text[0] != '\0' ? ": " : "", text);
      break;
    case EventKind::CaptureFailed: log.error("capture: {}; input stopped here", text); break;
    case EventKind::RadarIdentity: log.info("radar: {}", text); break;
    case EventKind::ConfigProtobufProblem: log.warn("radar: configuration protobuf: {}{}", text, more); break;
    case EventKind::HealthRejected: log.warn("radar: Health message not decodable: {}{}", text, more); break;
    case EventKind::Count: break;
  }
}

}  // namespace

void drain_events(EventQueue& queue, RateLimiter& limiter, spdlog::logger& log, std::int64_t now_ns) {
  while (const Event* e = queue.front()) {
    std::uint64_t suppressed = 0;
    if (always(e->kind) || limiter.allow(static_cast<std::size_t>(e->kind), now_ns, suppressed))
      log_one(log, *e, suppressed);
    queue.pop();
  }
}

}  // namespace cfear::daemon
