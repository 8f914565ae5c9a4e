// rx thread: Navtech TCP client -> decoder -> azimuth ring. Never blocks on the ring: when it
// is full the azimuth is dropped and the next slot says how many were lost before it.
#include <algorithm>
#include <cstring>
#include <string>

#include "cfear/navtech/encode.hpp"
#include "cfear/navtech/stream_decoder.hpp"
#include "cfear/navtech/tcp_client.hpp"
#include "shared.hpp"

namespace cfear::daemon {
namespace {

namespace nt = cfear::navtech;
constexpr int kPollSliceMs = 50;  // bounds stop latency and heartbeat spacing

class RxWorker final : public Worker {
 public:
  explicit RxWorker(Shared& s)
      : s_(s), cfg_(s.config.radar), decoder_(limits()) {}

  void run() override {
    std::uint32_t backoff = cfg_.reconnect_min_ms;
    while (!stopping()) {
      s_.rx_beat.beat();
      state(RadarState::Connecting);
      const std::string where = cfg_.address + ":" + std::to_string(cfg_.port);
      const std::string err = client_.connect(cfg_.address, cfg_.port, cfg_.connect_timeout_ms, [this] {
        s_.rx_beat.beat();
        return !stopping();
      });
      if (stopping()) break;
      if (!err.empty()) {
        bump(s_.counters.connect_failures);
        s_.rx_event(Event::make(EventKind::ConnectFailed, backoff, 0, err));
        wait(backoff);
        backoff = std::min(backoff * 2, cfg_.reconnect_max_ms);
        continue;
      }
      bump(s_.counters.connects);
      s_.rx_event(Event::make(EventKind::Connected, 0, 0, where));
      const bool streamed = session();
      client_.close();
      push_marker(AzimuthSlot::Kind::Disconnected, {});
      if (s_.counters.radar_state.load() != RadarState::Fault) state(RadarState::Lost);
      if (streamed) backoff = cfg_.reconnect_min_ms;  // a working session: start the back-off over
      if (stopping()) break;
      wait(backoff);
      backoff = std::min(backoff * 2, cfg_.reconnect_max_ms);
    }
    client_.close();
  }

 private:
  static nt::StreamDecoder::Limits limits() {
    nt::StreamDecoder::Limits l = nt::StreamDecoder::Limits::client();
    // Decode whatever the radar sends; capacities are checked here, with clear messages.
    l.max_bins = 65535;
    l.max_payload_bytes = 2 * 65535 + 64;
    l.read_slack = 65536;
    return l;
  }

  bool stopping() const noexcept { return s_.stop.load(std::memory_order_relaxed); }
  void state(RadarState st) noexcept { s_.counters.radar_state.store(st); }

  void wait(std::uint32_t ms) {
    const std::int64_t until = mono_ns() + static_cast<std::int64_t>(ms) * 1'000'000;
    while (!stopping() && mono_ns() < until) {
      s_.rx_beat.beat();
      flush_marker();
      sleep_ns(std::min<std::int64_t>(until - mono_ns(), kPollSliceMs * 1'000'000LL));
    }
  }

  // One connection. Returns true if FFT data flowed.
  bool session() {
    decoder_.reset();
    configured_ = false;
    bool streamed = false;
    state(RadarState::WaitingConfig);
    std::int64_t last_bytes = mono_ns();
    const std::uint64_t skipped0 = decoder_.stats().bytes_skipped, resyncs0 = decoder_.stats().resyncs;
    while (!stopping()) {
      s_.rx_beat.beat();
      flush_marker();
      const nt::TcpClient::Io io = client_.receive(decoder_, kPollSliceMs);
      const std::int64_t now = mono_ns();
      if (io == nt::TcpClient::Io::Timeout) {
        if (now - last_bytes > static_cast<std::int64_t>(cfg_.silence_timeout_ms) * 1'000'000) {
          bump(s_.counters.silences);
          s_.rx_event(Event::make(EventKind::Silence, cfg_.silence_timeout_ms));
          break;
        }
        continue;
      }
      if (io != nt::TcpClient::Io::Data) {
        bump(s_.counters.disconnects);
        s_.rx_event(Event::make(EventKind::Disconnected, 0, 0,
                                io == nt::TcpClient::Io::Closed ? "closed by the radar" : client_.error()));
        break;
      }
      last_bytes = now;
      streamed = drain(now) || streamed;
      if (!client_.is_open()) break;
    }
    // Garbage and resyncs of this session.
    bump(s_.counters.garbage_bytes, decoder_.stats().bytes_skipped - skipped0);
    bump(s_.counters.resyncs, decoder_.stats().resyncs - resyncs0);
    return streamed;
  }

  // Handles every complete message in the decoder. Returns true if FFT data was pushed.
  bool drain(std::int64_t recv_ns) {
    bool pushed = false;
    for (;;) {
      const nt::StreamDecoder::Result r = decoder_.next();
      if (r.status == nt::StreamDecoder::Status::NeedMore) break;
      if (r.status == nt::StreamDecoder::Status::Rejected) {
        bump(s_.counters.messages_rejected);
        s_.rx_event(Event::make(EventKind::MessageRejected, 0, 0, nt::to_string(r.error)));
        continue;
      }
      const nt::StreamDecoder::Message& m = r.message;
      switch (m.header.message_type()) {
        case nt::MessageType::Configuration: on_configuration(m.configuration); break;
        case nt::MessageType::FftData: pushed = on_fft(m.fft, recv_ns) || pushed; break;
        case nt::MessageType::HighPrecisionFftData:
          bump(s_.counters.fft_16bit);
          s_.rx_event(Event::make(EventKind::Fft16Bit));
          break;
        default: break;  // keep-alive and anything else: only proves the radar is alive
      }
    }
    return pushed;
  }

  void on_configuration(const nt::Configuration& c) {
    const CapacityConfig& cap = s_.config.capacity;
    std::string problem;
    if (const char* p = nt::configuration_problem(c, 65535)) problem = p;
    else if (c.range_in_bins > cap.max_bins)
      problem = std::to_string(c.range_in_bins) + " bins per azimuth > capacity.max_bins " + std::to_string(cap.max_bins);
    else if (c.azimuth_samples > cap.max_azimuths)
      problem = std::to_string(c.azimuth_samples) + " azimuths > capacity.max_azimuths " + std::to_string(cap.max_azimuths);
    if (!problem.empty()) {
      bump(s_.counters.configs_rejected);
      configured_ = false;
      state(RadarState::Fault);
      s_.rx_event(Event::make(EventKind::ConfigRejected, 0, 0, problem));
      return;  // no start-FFT: the radar stays idle; a new configuration (or reconnect) may fix it
    }
    assembly::Geometry g;
    g.azimuths = c.azimuth_samples;
    g.bins = c.range_in_bins;
    g.encoder_size = c.encoder_size;
    g.range_resolution_m = c.range_resolution_m();
    g.range_offset_m = static_cast<double>(c.range_offset);
    g.rotation_hz = c.rotation_hz();
    geometry_ = g;
    configured_ = true;
    seen_in_rotation_ = pushed_in_rotation_ = last_index_ = 0;
    end_rotation_after_ = false;
    bump(s_.counters.configs_accepted);
    push_marker(AzimuthSlot::Kind::Geometry, g);
    char text[120];
    std::snprintf(text, sizeof text, "%u azimuths, %u bins of %.4f m, encoder %u, %.2f Hz", g.azimuths, g.bins,
                  g.range_resolution_m, g.encoder_size, g.rotation_hz);
    s_.rx_event(Event::make(EventKind::ConfigAccepted, 0, 0, text));
    std::uint8_t start[nt::kHeaderSize];
    const std::size_t n = nt::encode_start_fft_data(start);
    if (!client_.send_all({start, n}, 1000)) {
      s_.rx_event(Event::make(EventKind::Disconnected, 0, 0, client_.error()));
      client_.close();
      return;
    }
    state(RadarState::Streaming);
  }

  bool on_fft(const nt::FftData& fft, std::int64_t recv_ns) {
    bump(s_.counters.azimuths_received);
    if (!configured_) {
      bump(s_.counters.fft_before_config);
      return false;
    }
    const std::size_t bins = fft.bin_count();
    if (bins > geometry_.bins) {
      bump(s_.counters.fft_over_capacity);
      s_.rx_event(Event::make(EventKind::FftOverCapacity, static_cast<std::int64_t>(bins), geometry_.bins));
      return false;
    }
    track_rotation(fft.azimuth);
    if (!flush_marker()) return drop_azimuth();
    AzimuthSlot* slot = s_.azimuths.write_slot();
    if (slot == nullptr) return drop_azimuth();
    ++pushed_in_rotation_;
    slot->kind = AzimuthSlot::Kind::Azimuth;
    slot->sweep_counter = fft.sweep_counter;
    slot->encoder_ticks = fft.azimuth;
    slot->bin_count = static_cast<std::uint32_t>(bins);
    slot->dropped_before = dropped_pending_;
    slot->stamp_ns = fft.stamp_ns();
    slot->recv_ns = recv_ns;
    std::memcpy(slot->bins, fft.bins.data(), bins);
    s_.azimuths.commit();
    dropped_pending_ = 0;
    // Wake the odometry thread when a rotation may be complete (its last index, or the first
    // azimuth of the next one), or when the ring is getting full.
    if (end_rotation_after_ || seen_in_rotation_ == 1 || s_.azimuths.size() > s_.azimuths.capacity() / 2)
      s_.azimuths_bell.ring();
    if (end_rotation_after_) end_rotation();
    return true;
  }

  // A rotation of which not one azimuth reached the ring never becomes a scan in the
  // assembler; it is counted here (as an overflow drop) when it ends: at its last index or
  // when the index wraps.
  void track_rotation(std::uint16_t ticks) {
    const std::uint32_t n = geometry_.azimuths;
    const auto index = static_cast<std::uint32_t>(
        ((static_cast<std::uint64_t>(ticks % geometry_.encoder_size) * n + geometry_.encoder_size / 2) /
         geometry_.encoder_size) % n);
    if (seen_in_rotation_ > 0 && index + n / 2 < last_index_) end_rotation();
    ++seen_in_rotation_;
    last_index_ = index;
    if (index == n - 1) end_rotation_after_ = true;
  }
  void end_rotation() {
    if (seen_in_rotation_ > 0 && pushed_in_rotation_ == 0) {
      bump(s_.counters.rotations_lost_rx);
      s_.rx_event(Event::make(EventKind::RingFull, 0, 0, "a whole rotation"));
    }
    seen_in_rotation_ = pushed_in_rotation_ = 0;
    end_rotation_after_ = false;
  }

  bool drop_azimuth() {
    if (end_rotation_after_) end_rotation();
    ++dropped_pending_;
    bump(s_.counters.ring_full_azimuths);
    s_.rx_event(Event::make(EventKind::RingFull));
    return false;
  }

  // Markers must not be lost: one waits here until the ring has room.
  void push_marker(AzimuthSlot::Kind kind, const assembly::Geometry& g) {
    pending_marker_ = kind;
    pending_geometry_ = g;
    has_pending_marker_ = true;
    flush_marker();
  }
  bool flush_marker() {
    if (!has_pending_marker_) return true;
    AzimuthSlot* slot = s_.azimuths.write_slot();
    if (slot == nullptr) return false;
    slot->kind = pending_marker_;
    slot->geometry = pending_geometry_;
    slot->dropped_before = dropped_pending_;
    slot->bin_count = 0;
    s_.azimuths.commit();
    s_.azimuths_bell.ring();
    dropped_pending_ = 0;
    has_pending_marker_ = false;
    return true;
  }

  Shared& s_;
  const RadarConfig& cfg_;
  nt::StreamDecoder decoder_;
  nt::TcpClient client_;
  bool configured_ = false;
  assembly::Geometry geometry_;
  std::uint32_t dropped_pending_ = 0;
  std::uint32_t seen_in_rotation_ = 0, pushed_in_rotation_ = 0, last_index_ = 0;
  bool end_rotation_after_ = false;
  bool has_pending_marker_ = false;
  AzimuthSlot::Kind pending_marker_ = AzimuthSlot::Kind::Disconnected;
  assembly::Geometry pending_geometry_;
};

}  // namespace

std::unique_ptr<Worker> make_rx_worker(Shared& shared) { return std::make_unique<RxWorker>(shared); }

}  // namespace cfear::daemon
