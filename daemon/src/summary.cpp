#include "cfear/daemon/summary.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "cfear/version.hpp"

namespace cfear::daemon {

namespace {

class JsonObject {
 public:
  JsonObject& add(const char* key, std::uint64_t value) { return raw(key, std::to_string(value)); }
  JsonObject& add(const char* key, std::int64_t value) { return raw(key, std::to_string(value)); }
  JsonObject& add(const char* key, const char* value) {
    // Only our own constants and git revisions go here: no characters that need escaping.
    return raw(key, std::string("\"") + value + "\"");
  }
  JsonObject& raw(const char* key, const std::string& value) {
    text_ += (text_.empty() ? "{" : ", ");
    text_ += std::string("\"") + key + "\": " + value;
    return *this;
  }
  std::string str() const { return (text_.empty() ? "{" : text_) + "}"; }

 private:
  std::string text_;
};

}  // namespace

std::string summary_json(const Counters& c) {
  JsonObject dropped;
  dropped.add("incomplete", c.dropped_incomplete.load())
      .add("overflow", c.dropped_overflow.load())
      .add("overflow_rx", c.rotations_lost_rx.load())
      .add("over_budget", c.dropped_over_budget.load())
      .add("invalid", c.dropped_invalid.load());
  JsonObject o;
  o.add("version", kVersion)
      .add("revision", kSourceRevision)
      .add("radar_state", to_string(c.radar_state.load()))
      .add("scans", c.scans_seen())
      .add("processed", c.processed.load())
      .add("dropped_total", c.dropped())
      .raw("dropped", dropped.str())
      .add("connects", c.connects.load())
      .add("connect_failures", c.connect_failures.load())
      .add("disconnects", c.disconnects.load())
      .add("silences", c.silences.load())
      .add("configs_accepted", c.configs_accepted.load())
      .add("configs_rejected", c.configs_rejected.load())
      .add("azimuths_received", c.azimuths_received.load())
      .add("ring_full_azimuths", c.ring_full_azimuths.load())
      .add("messages_rejected", c.messages_rejected.load())
      .add("garbage_bytes", c.garbage_bytes.load())
      .add("resyncs", c.resyncs.load())
      .add("fft_before_config", c.fft_before_config.load())
      .add("fft_over_capacity", c.fft_over_capacity.load())
      .add("fft_16bit", c.fft_16bit.load())
      .add("duplicates", c.duplicates.load())
      .add("late_azimuths", c.late_azimuths.load())
      .add("out_of_order", c.out_of_order.load())
      .add("sweep_resets", c.sweep_resets.load())
      .add("estimator_resets", c.estimator_resets.load())
      .add("events_lost", c.events_lost.load())
      .add("max_processing_ns", c.max_processing_ns.load())
      .add("sets_published", c.sets_published.load())
      .add("status_sets", c.status_sets.load())
      .add("can_frames_written", c.can_frames_written.load())
      .add("can_frames_dropped", c.can_frames_dropped.load())
      .add("can_errors", c.can_errors.load())
      .add("pose_file_errors", c.pose_file_errors.load())
      .add("supervisor_stalls", c.supervisor_stalls.load())
      .add("latency_p50_ns", c.latency_p50_ns.load())
      .add("latency_p99_ns", c.latency_p99_ns.load())
      .add("latency_max_ns", c.latency_max_ns.load());
  return o.str();
}

std::string write_summary_json(const Counters& counters, const std::string& path) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (f == nullptr) return tmp + ": " + std::strerror(errno);
  const std::string text = summary_json(counters) + "\n";
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const int close_rc = std::fclose(f);
  if (!ok || close_rc != 0) return tmp + ": " + std::strerror(errno);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) return path + ": " + std::strerror(errno);
  return {};
}

}  // namespace cfear::daemon
