// rx thread, file input (radar.source = "capture"): capture file -> decoder -> RingFeeder ->
// azimuth ring, through the same feeder as the TCP input, so cfeard sees the slots a live
// radar would have produced. No start-FFT is sent (there is nobody to send it to).
// Pacing: capture_speed x real time by the capture's receive stamps; 0 (or a format without
// receive stamps) as fast as the odometry thread takes it, waiting for ring space instead of
// dropping. At the end a Disconnected marker ends the partial scan and input_ended tells the
// odometry and output threads to finish (exit_at_end).
#include <algorithm>
#include <string>

#include "cfear/datasets/radar_source.hpp"
#include "cfear/navtech/stream_decoder.hpp"
#include "ring_feeder.hpp"
#include "shared.hpp"

namespace cfear::daemon {
namespace {

namespace nt = cfear::navtech;
constexpr std::int64_t kSliceNs = 20'000'000;  // bounds stop latency and heartbeat spacing

class CaptureRxWorker final : public Worker {
 public:
  CaptureRxWorker(Shared& s, std::unique_ptr<capture::ByteStream> stream)
      : s_(s),
        speed_(s.config.radar.capture_speed),
        stream_(std::move(stream)),
        decoder_(rx_decoder_limits()),
        feeder_(s, s.config.radar.lossless() ? RingFeeder::WhenFull::Wait : RingFeeder::WhenFull::Drop) {}

  void run() override {
    s_.rx_beat.beat();
    s_.counters.radar_state.store(RadarState::WaitingConfig);
    s_.rx_event(Event::make(EventKind::Connected, 0, 0, "capture " + s_.config.radar.capture));
    play();
    feeder_.push_marker(AzimuthSlot::Kind::Disconnected);  // ends the partial scan, as a disconnect does
    while (!feeder_.flush_marker() && !stopping()) idle(1'000'000);
    if (s_.counters.radar_state.load() != RadarState::Fault) s_.counters.radar_state.store(RadarState::Lost);
    s_.input_ended.store(true, std::memory_order_release);
    s_.azimuths_bell.ring();
    while (!stopping()) idle(kSliceNs);
  }

 private:
  bool stopping() const noexcept { return s_.stop.load(std::memory_order_relaxed); }
  void idle(std::int64_t ns) {
    s_.rx_beat.beat();
    sleep_ns(ns);
  }

  void play() {
    decoder_.reset();
    feeder_.new_session();
    capture::Chunk chunk;
    std::int64_t bytes = 0;
    try {
      while (!stopping() && stream_->next(chunk)) {
        s_.rx_beat.beat();
        if (chunk.discontinuity) decoder_.reset();  // bytes are missing: a half message must not continue
        pace(chunk.receive_ns);
        // The decoder takes what fits in its buffer; drain between feeds.
        for (std::span<const std::uint8_t> rest = chunk.bytes; !rest.empty() && !stopping();) {
          rest = decoder_.feed(rest);
          const RingFeeder::Drained d = feeder_.drain(decoder_, mono_ns(), chunk.receive_ns);
          if (d.configured) s_.counters.radar_state.store(RadarState::Streaming);
        }
        bytes += static_cast<std::int64_t>(chunk.bytes.size());
      }
    } catch (const datasets::SourceError& e) {
      s_.input_failed.store(true);
      s_.rx_event(Event::make(EventKind::CaptureFailed, 0, 0, e.what()));
    }
    bump(s_.counters.garbage_bytes, decoder_.stats().bytes_skipped);
    bump(s_.counters.resyncs, decoder_.stats().resyncs);
    s_.rx_event(Event::make(EventKind::CaptureEnded, bytes, 0, stream_->truncation()));
  }

  // Waits until the chunk is due: its receive time relative to the first chunk's, / speed.
  void pace(std::int64_t receive_ns) {
    if (speed_ <= 0.0) return;
    if (receive_ns == 0) {  // a format without receive stamps (.colraw): cannot pace, must not drop
      feeder_.set_when_full(RingFeeder::WhenFull::Wait);
      s_.lossless.store(true, std::memory_order_relaxed);
      return;
    }
    if (first_receive_ns_ == 0) {
      first_receive_ns_ = receive_ns;
      start_mono_ns_ = mono_ns();
      return;
    }
    const auto offset = static_cast<double>(receive_ns - first_receive_ns_) / speed_;
    const std::int64_t due = start_mono_ns_ + static_cast<std::int64_t>(offset);
    for (std::int64_t now = mono_ns(); now < due && !stopping(); now = mono_ns()) {
      s_.rx_beat.beat();
      feeder_.flush_marker();
      sleep_ns(std::min(due - now, kSliceNs));
    }
  }

  Shared& s_;
  double speed_;
  std::unique_ptr<capture::ByteStream> stream_;
  nt::StreamDecoder decoder_;
  RingFeeder feeder_;
  std::int64_t first_receive_ns_ = 0, start_mono_ns_ = 0;
};

}  // namespace

std::unique_ptr<Worker> make_capture_rx_worker(Shared& shared, std::unique_ptr<capture::ByteStream> stream) {
  return std::make_unique<CaptureRxWorker>(shared, std::move(stream));
}

}  // namespace cfear::daemon
