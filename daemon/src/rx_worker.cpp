// rx thread, radar input: Navtech TCP client -> decoder -> RingFeeder -> azimuth ring. Never
// blocks on the ring: when it is full the azimuth is dropped and the next slot says how many
// were lost before it.
//
// Receive batching: a radar sends one packet per azimuth (1600 a second for a CTS350-X), and
// waking for each one costs far more than moving its bytes. So the socket's wake-up threshold
// is set to the bytes that complete the current rotation, at most radar.receive_batch_bytes,
// and the receive waits up to the heartbeat's idle wait (100 ms by default): the thread wakes
// a few times per rotation, and exactly when the rotation's last packet is in (the scan is
// not delayed). If those bytes never come (azimuths missing, the radar stopped) the receive
// times out shortly after the rotation should have ended and takes what is queued.
#include <algorithm>
#include <cmath>
#include <string>

#include "cfear/navtech/encode.hpp"
#include "cfear/navtech/stream_decoder.hpp"
#include "cfear/navtech/tcp_client.hpp"
#include "ring_feeder.hpp"
#include "shared.hpp"

namespace cfear::daemon {
namespace {

namespace nt = cfear::navtech;
constexpr int kPollSliceMs = 50;  // bounds stop latency and heartbeat spacing
constexpr int kWakeSlackMs = 2;   // how far past its expected arrival a batch may be waited for
constexpr std::uint32_t kAssembleEarlyAzimuths = 32;
constexpr int kCloseReadMs = 250;  // how long a given-up connection is read until the radar closes

class RxWorker final : public Worker {
 public:
  explicit RxWorker(Shared& s)
      : s_(s),
        cfg_(s.config.radar),
        decoder_(rx_decoder_limits(s.config.radar.receive_batch_bytes)),
        feeder_(s, RingFeeder::WhenFull::Drop),
        batch_slice_ms_(static_cast<int>(idle_wait_ns(s.config) / 1'000'000)) {}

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
      feeder_.push_marker(AzimuthSlot::Kind::Disconnected);
      if (s_.counters.radar_state.load() != RadarState::Fault) state(RadarState::Lost);
      if (streamed) backoff = cfg_.reconnect_min_ms;  // a working session: start the back-off over
      if (stopping()) break;
      wait(backoff);
      backoff = std::min(backoff * 2, cfg_.reconnect_max_ms);
    }
    client_.close();
  }

 private:
  bool stopping() const noexcept { return s_.stop.load(std::memory_order_relaxed); }
  void state(RadarState st) noexcept { s_.counters.radar_state.store(st); }

  void wait(std::uint32_t ms) {
    const std::int64_t until = mono_ns() + static_cast<std::int64_t>(ms) * 1'000'000;
    while (!stopping() && mono_ns() < until) {
      s_.rx_beat.beat();
      feeder_.flush_marker();
      sleep_ns(std::min<std::int64_t>(until - mono_ns(), kPollSliceMs * 1'000'000LL));
    }
  }

  // One connection. Returns true if FFT data flowed.
  bool session() {
    decoder_.reset();
    feeder_.new_session();
    bool streamed = false;
    state(RadarState::WaitingConfig);
    std::int64_t last_bytes = mono_ns();
    const std::uint64_t skipped0 = decoder_.stats().bytes_skipped, resyncs0 = decoder_.stats().resyncs;
    while (!stopping()) {
      s_.rx_beat.beat();
      feeder_.flush_marker();
      const nt::TcpClient::Io io = client_.receive(decoder_, arm_wake());
      const std::int64_t now = mono_ns();
      if (io == nt::TcpClient::Io::Timeout) {
        if (now - last_bytes > static_cast<std::int64_t>(cfg_.silence_timeout_ms) * 1'000'000) {
          bump(s_.counters.silences);
          s_.rx_event(Event::make(EventKind::Silence, cfg_.silence_timeout_ms));
          read_until_radar_closes();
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
      const RingFeeder::Drained d = feeder_.drain(decoder_, now, wall_ns());
      streamed = d.pushed || streamed;
      // A large batch: let the odometry thread assemble it now, so that at the rotation's end
      // only the last batch is left to copy before the estimator starts.
      if (d.azimuths >= kAssembleEarlyAzimuths) s_.azimuths_bell.ring();
      if (d.configured) start_streaming();
      if (!client_.is_open()) break;
    }
    // Garbage and resyncs of this session.
    bump(s_.counters.garbage_bytes, decoder_.stats().bytes_skipped - skipped0);
    bump(s_.counters.resyncs, decoder_.stats().resyncs - resyncs0);
    return streamed;
  }

  // We give up on a connection that is still open. A radar that resumes just then (or whose
  // packets were in flight) has begun a scan we would discard unread with the socket, and a
  // scan the radar sent must be counted. So half-close, and take what it sent before it saw
  // that until it closes its side (at most kCloseReadMs: a radar may not close at all).
  void read_until_radar_closes() {
    client_.shutdown_write();
    client_.set_wake_threshold(1);
    const std::int64_t until = mono_ns() + std::int64_t{kCloseReadMs} * 1'000'000;
    while (!stopping() && mono_ns() < until) {
      s_.rx_beat.beat();
      const nt::TcpClient::Io io = client_.receive(decoder_, kPollSliceMs);
      if (io == nt::TcpClient::Io::Timeout) continue;
      if (io != nt::TcpClient::Io::Data) return;
      feeder_.drain(decoder_, mono_ns(), wall_ns());
    }
  }

  // Sets the wake-up threshold for the next receive (see the top of the file) and returns its
  // timeout in ms.
  int arm_wake() noexcept {
    const std::uint32_t left = feeder_.azimuths_to_rotation_end();
    const std::size_t message = feeder_.fft_message_bytes();
    if (cfg_.receive_batch_bytes == 0 || left == 0 || message == 0) {
      client_.set_wake_threshold(1);
      return kPollSliceMs;
    }
    // Bytes of the rotation already received sit in the decoder as a partial message.
    const std::size_t rest = std::size_t{left} * message, have = decoder_.buffered();
    const std::size_t want = std::min<std::size_t>(rest > have ? rest - have : 1, cfg_.receive_batch_bytes);
    client_.set_wake_threshold(want);
    const assembly::Geometry& g = feeder_.geometry();
    const double packets_per_s = g.azimuths * (g.rotation_hz > 0.1 ? g.rotation_hz : 4.0);
    const double ms = std::ceil(static_cast<double>(want) / static_cast<double>(message)) * 1000.0 / packets_per_s;
    return std::min(batch_slice_ms_, static_cast<int>(std::ceil(ms)) + kWakeSlackMs);
  }

  // A configuration was accepted: ask the radar for FFT data (and its Health messages).
  void start_streaming() {
    std::uint8_t start[nt::kHeaderSize];
    const std::size_t n = nt::encode_start_fft_data(start);
    if (!client_.send_all({start, n}, 1000)) {
      s_.rx_event(Event::make(EventKind::Disconnected, 0, 0, client_.error()));
      client_.close();
      return;
    }
    if (cfg_.request_health) {
      std::uint8_t health[nt::kHeaderSize];
      const std::size_t h = nt::encode_empty(health, nt::MessageType::StartHealthMsgs);
      if (!client_.send_all({health, h}, 1000)) {
        s_.rx_event(Event::make(EventKind::Disconnected, 0, 0, client_.error()));
        client_.close();
        return;
      }
    }
    state(RadarState::Streaming);
  }

  Shared& s_;
  const RadarConfig& cfg_;
  nt::StreamDecoder decoder_;
  nt::TcpClient client_;
  RingFeeder feeder_;
  // While batching, the longest receive wait: as long as the heartbeat allows (the bytes of a
  // rotation's middle are not urgent), the rotation's end is still taken at once.
  int batch_slice_ms_;
};

}  // namespace

std::unique_ptr<Worker> make_rx_worker(Shared& shared) { return std::make_unique<RxWorker>(shared); }

}  // namespace cfear::daemon
