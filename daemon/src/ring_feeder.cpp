// Decoded messages -> azimuth ring (rules in ring_feeder.hpp).
#include "ring_feeder.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "cfear/assembly/sweep_counter.hpp"
#include "cfear/navtech/configuration_data.hpp"
#include "cfear/navtech/encode.hpp"
#include "cfear/navtech/health.hpp"

namespace cfear::daemon {

namespace nt = cfear::navtech;

nt::StreamDecoder::Limits rx_decoder_limits(std::size_t read_bytes) {
  nt::StreamDecoder::Limits l = nt::StreamDecoder::Limits::client();
  l.max_bins = 65535;
  l.max_payload_bytes = 2 * 65535 + 64;
  l.read_slack = read_bytes > 65536 ? read_bytes : 65536;
  return l;
}

RingFeeder::Drained RingFeeder::drain(nt::StreamDecoder& decoder, std::int64_t recv_ns, std::int64_t recv_wall_ns) {
  Drained d;
  for (;;) {
    const nt::StreamDecoder::Result r = decoder.next();
    if (r.status == nt::StreamDecoder::Status::NeedMore) break;
    if (r.status == nt::StreamDecoder::Status::Rejected) {
      bump(s_.counters.messages_rejected);
      s_.rx_event(Event::make(EventKind::MessageRejected, 0, 0, nt::to_string(r.error)));
      continue;
    }
    const nt::StreamDecoder::Message& m = r.message;
    switch (m.header.message_type()) {
      case nt::MessageType::Configuration: d.configured = on_configuration(m.configuration) || d.configured; break;
      case nt::MessageType::FftData:
      case nt::MessageType::HighPrecisionFftData:
        if (on_fft(m.fft, recv_ns, recv_wall_ns)) {
          d.pushed = true;
          ++d.azimuths;
        }
        break;
      case nt::MessageType::Health: on_health(m.payload, recv_ns); break;
      default: break;  // keep-alive and anything else: only proves the radar is alive
    }
  }
  return d;
}

AzimuthSlot* RingFeeder::write_slot() {
  AzimuthSlot* slot = s_.azimuths.write_slot();
  while (slot == nullptr && when_full_ == WhenFull::Wait && !stopping()) {
    s_.azimuths_bell.ring();  // the odometry thread may be waiting for a rotation's end
    s_.rx_beat.beat();        // waiting for room is not a stall
    sleep_ns(200'000);
    slot = s_.azimuths.write_slot();
  }
  return slot;
}

bool RingFeeder::on_configuration(const nt::Configuration& c) {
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
    s_.counters.radar_state.store(RadarState::Fault);
    s_.rx_event(Event::make(EventKind::ConfigRejected, 0, 0, problem));
    return false;  // no start-FFT: the radar stays idle; a new configuration (or reconnect) may fix it
  }
  const nt::ConfigurationReading reading = nt::read_configuration(c);
  report_protobuf(c, reading);
  const assembly::Geometry g = assembly::Geometry::of(c, reading.bin_size);
  s_.counters.bin_size_pm.store(static_cast<std::uint64_t>(std::llround(g.range_resolution_m * 1e12)));
  s_.counters.bin_size_from_protobuf.store(reading.bin_size.source == nt::BinSizeSource::Protobuf);
  end_rotation();  // the assembler ends the rotation in progress at a new geometry: so do we
  geometry_ = g;
  configured_ = true;
  last_index_ = 0;
  seen_any_ = false;
  fft_message_bytes_ = 0;
  bump(s_.counters.configs_accepted);
  push_marker(AzimuthSlot::Kind::Geometry, g);
  char text[120];
  std::snprintf(text, sizeof text, "%u azimuths, %u bins of %.7g m (%s), encoder %u, %.2f Hz", g.azimuths, g.bins,
                g.range_resolution_m, nt::to_string(reading.bin_size.source), g.encoder_size, g.rotation_hz);
  s_.rx_event(Event::make(EventKind::ConfigAccepted, 0, 0, text));
  return true;
}

void RingFeeder::on_health(std::span<const std::uint8_t> payload, std::int64_t recv_ns) {
  nt::Health health;
  const cfear::protobuf::Error e = nt::decode_health(payload, health);
  if (e != cfear::protobuf::Error::None) {
    bump(s_.counters.health_rejected);
    s_.rx_event(Event::make(EventKind::HealthRejected, 0, 0, cfear::protobuf::to_string(e)));
    return;
  }
  bump(s_.counters.health_messages);
  s_.radar_health.publish(nt::summarize(health), recv_ns);
}

void RingFeeder::report_protobuf(const nt::Configuration& c, const nt::ConfigurationReading& reading) {
  char text[120];
  if (reading.protobuf_error != cfear::protobuf::Error::None) {
    std::snprintf(text, sizeof text, "%zu bytes not decodable (%s); using the fixed bytes", c.protobuf.size(),
                  cfear::protobuf::to_string(reading.protobuf_error));
    s_.rx_event(Event::make(EventKind::ConfigProtobufProblem, 0, 0, text));
    bump(s_.counters.config_protobuf_problems);
  } else if (reading.bin_size.disagrees) {
    std::snprintf(text, sizeof text, "rangeresolutionmetres %.7g m vs bin_size %u (0.1 mm): using the protobuf's",
                  reading.bin_size.metres, c.bin_size);
    s_.rx_event(Event::make(EventKind::ConfigProtobufProblem, 0, 0, text));
    bump(s_.counters.config_protobuf_problems);
  }
  if (reading.has_protobuf && !identity_logged_) {
    nt::describe_radar(reading.data, text);
    s_.rx_event(Event::make(EventKind::RadarIdentity, 0, 0, text));
    identity_logged_ = true;
  }
}

bool RingFeeder::on_fft(const nt::FftData& fft, std::int64_t recv_ns, std::int64_t recv_wall_ns) {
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
  track_rotation(fft.azimuth, fft.sweep_counter);
  seen_any_ = true;
  fft_message_bytes_ = nt::fft_message_size(bins, fft.depth);
  if (!flush_marker()) return drop_azimuth();
  AzimuthSlot* slot = write_slot();
  if (slot == nullptr) return drop_azimuth();
  ++pushed_in_rotation_;
  slot->kind = AzimuthSlot::Kind::Azimuth;
  slot->sweep_counter = fft.sweep_counter;
  slot->encoder_ticks = fft.azimuth;
  slot->bin_count = static_cast<std::uint32_t>(bins);
  slot->dropped_before = dropped_pending_;
  slot->stamp_ns = fft.stamp_ns() != 0 ? fft.stamp_ns() : recv_wall_ns;
  slot->recv_ns = recv_ns;
  if (fft.depth == nt::BinDepth::Bits16) {
    // The estimator works on 8-bit bins: keep the top 8 bits (the arena is 8-bit).
    for (std::size_t i = 0; i < bins; ++i) slot->bins[i] = static_cast<std::uint8_t>(fft.bin(i) >> 8);
    if (s_.counters.fft_16bit.fetch_add(1, std::memory_order_relaxed) == 0)
      s_.rx_event(Event::make(EventKind::Fft16Bit));
  } else {
    std::memcpy(slot->bins, fft.bins.data(), bins);
  }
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
// assembler; it is counted here (as an overflow drop) when it ends: at its last index, when
// the index wraps, or at a radar restart (the sweep counter read as the assembler reads it;
// the radar counts the parts of a rotation split by a restart as two).
void RingFeeder::track_rotation(std::uint16_t ticks, std::uint16_t sweep) {
  const std::uint32_t n = geometry_.azimuths;
  const auto index = static_cast<std::uint32_t>(
      ((static_cast<std::uint64_t>(ticks % geometry_.encoder_size) * n + geometry_.encoder_size / 2) /
       geometry_.encoder_size) % n);
  const bool restart =
      seen_any_ && assembly::sweep_step(last_sweep_, sweep, 2 * n).kind == assembly::SweepStep::Kind::Restart;
  if (seen_in_rotation_ > 0 && (restart || index + n / 2 < last_index_)) end_rotation();
  ++seen_in_rotation_;
  last_index_ = index;
  last_sweep_ = sweep;
  if (index == n - 1) end_rotation_after_ = true;
}

std::uint32_t RingFeeder::azimuths_to_rotation_end() const noexcept {
  if (!configured_ || !seen_any_) return 0;
  const std::uint32_t n = geometry_.azimuths;
  return last_index_ + 1 >= n ? n : n - 1 - last_index_;
}

void RingFeeder::end_rotation() {
  if (seen_in_rotation_ > 0 && pushed_in_rotation_ == 0) {
    bump(s_.counters.rotations_lost_rx);
    s_.rx_event(Event::make(EventKind::RingFull, 0, 0, "a whole rotation"));
  }
  seen_in_rotation_ = pushed_in_rotation_ = 0;
  end_rotation_after_ = false;
}

bool RingFeeder::drop_azimuth() {
  if (end_rotation_after_) end_rotation();
  ++dropped_pending_;
  bump(s_.counters.ring_full_azimuths);
  s_.rx_event(Event::make(EventKind::RingFull));
  return false;
}

void RingFeeder::push_marker(AzimuthSlot::Kind kind, const assembly::Geometry& g) {
  // A disconnect (or new geometry) ends the rotation in progress in the assembler; one of which
  // no azimuth reached the ring must be counted here, or the scan accounting misses it.
  end_rotation();
  pending_marker_ = kind;
  pending_geometry_ = g;
  has_pending_marker_ = true;
  flush_marker();
}

bool RingFeeder::flush_marker() {
  if (!has_pending_marker_) return true;
  AzimuthSlot* slot = write_slot();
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

}  // namespace cfear::daemon
