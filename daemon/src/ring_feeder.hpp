#pragma once
// Decoded Colossus messages -> the rx -> odometry ring. Shared by the rx thread's two inputs
// (the radar over TCP, a capture file), so both put exactly the same slots in the ring.
//  - configuration: checked against the capacities, then a Geometry marker; the bin size is
//    the ConfigurationData protobuf's exact one when present (a disagreement with the fixed
//    bytes is reported, the protobuf wins); the radar's identity is logged once per session;
//  - Health (type 40): decoded and posted on Shared::radar_health (not into the ring);
//  - FFT data: one azimuth slot; 16-bit data (type 31) is reduced to its top 8 bits, counted
//    in fft_16bit; a packet without a radar stamp gets the receive time;
//  - ring full: Drop mode loses the azimuth and the next slot says how many were lost
//    (live radar: rx never blocks); Wait mode waits for room (a capture replayed as fast as
//    the odometry thread goes: nothing may be lost for being early).
// Markers are never lost: one waits (pending) until the ring has room.
#include <cstdint>

#include "cfear/navtech/configuration_data.hpp"
#include "cfear/navtech/stream_decoder.hpp"
#include "shared.hpp"

namespace cfear::daemon {

class RingFeeder {
 public:
  enum class WhenFull { Drop, Wait };
  struct Drained {
    bool pushed = false;      // FFT data reached the ring
    std::uint32_t azimuths = 0;  // FFT packets that reached the ring
    bool configured = false;  // a configuration was accepted (TCP: send start-FFT now)
  };

  RingFeeder(Shared& shared, WhenFull when_full) : s_(shared), when_full_(when_full) {}

  // A new session (connection or file): no geometry until its configuration arrives.
  void new_session() noexcept {
    configured_ = false;
    identity_logged_ = false;
    s_.radar_health.forget();
  }
  void set_when_full(WhenFull when_full) noexcept { when_full_ = when_full; }
  // Handles every complete message in the decoder. `recv_ns`: monotonic arrival of the bytes;
  // `recv_wall_ns`: the stamp for FFT packets that carry none.
  Drained drain(navtech::StreamDecoder& decoder, std::int64_t recv_ns, std::int64_t recv_wall_ns);

  // Where the stream is in the current rotation, for the rx thread's wake-up threshold: FFT
  // packets still to come up to and including the rotation's last index (a whole rotation
  // when that index was the last one seen; 0 before a configuration or the first packet),
  // and the size of the last FFT message.
  std::uint32_t azimuths_to_rotation_end() const noexcept;
  std::size_t fft_message_bytes() const noexcept { return fft_message_bytes_; }
  const assembly::Geometry& geometry() const noexcept { return geometry_; }

  void push_marker(AzimuthSlot::Kind kind, const assembly::Geometry& g = {});
  bool flush_marker();  // false while a marker is still pending (ring full)

 private:
  bool stopping() const noexcept { return s_.stop.load(std::memory_order_relaxed); }
  AzimuthSlot* write_slot();  // nullptr: ring full (Drop) or stopping (Wait)
  bool on_configuration(const navtech::Configuration& c);
  void on_health(std::span<const std::uint8_t> payload, std::int64_t recv_ns);
  void report_protobuf(const navtech::Configuration& c, const navtech::ConfigurationReading& reading);
  bool on_fft(const navtech::FftData& fft, std::int64_t recv_ns, std::int64_t recv_wall_ns);
  void track_rotation(std::uint16_t ticks, std::uint16_t sweep);
  void end_rotation();
  bool drop_azimuth();

  Shared& s_;
  WhenFull when_full_;
  bool configured_ = false;
  bool identity_logged_ = false;  // the radar's ConfigurationData was logged this session
  assembly::Geometry geometry_;
  std::uint32_t dropped_pending_ = 0;
  std::uint32_t seen_in_rotation_ = 0, pushed_in_rotation_ = 0, last_index_ = 0;
  std::uint16_t last_sweep_ = 0;  // of the last FFT packet seen (pushed or dropped)
  bool end_rotation_after_ = false;
  bool seen_any_ = false;  // an FFT packet since the configuration
  std::size_t fft_message_bytes_ = 0;
  bool has_pending_marker_ = false;
  AzimuthSlot::Kind pending_marker_ = AzimuthSlot::Kind::Disconnected;
  assembly::Geometry pending_geometry_;
};

// Decoder limits of the rx thread: decode whatever the radar sends; capacities are checked by
// the feeder, with clear messages. `read_bytes`: room for one receive (at least 64 KiB), so a
// batch of radar.receive_batch_bytes is taken in one read and nothing stays queued behind it.
navtech::StreamDecoder::Limits rx_decoder_limits(std::size_t read_bytes = 65536);

}  // namespace cfear::daemon
