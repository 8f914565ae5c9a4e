// CaptureSource: capture bytes -> firmware_if decoder -> cfear::assembly (rules in the header).
#include "cfear/capture/capture_source.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "cfear/navtech/configuration_data.hpp"
#include "cfear/scan.hpp"
#include "cfear/navtech/stream_decoder.hpp"

namespace cfear::capture {

using datasets::SourceError;
namespace nt = cfear::navtech;

CaptureSource::CaptureSource(const std::filesystem::path& path, CaptureOptions options)
    : path_(path.string()),
      options_(options),
      format_(detect_format(path)),
      stream_(open_byte_stream(path, options.radar_port)),
      sensor_(options.fallback_sensor) {
  nt::StreamDecoder::Limits limits = nt::StreamDecoder::Limits::client();
  limits.max_bins = options.max_bins;
  limits.max_payload_bytes = std::max<std::size_t>(limits.max_payload_bytes, options.max_bins * 2 + 64);
  decoder_ = std::make_unique<nt::StreamDecoder>(limits);
  // Read ahead until the geometry is known, so sensor() is meaningful before next().
  while (!configured_ && !ended_) pump();
  if (!configured_)
    throw SourceError(path_ + ": no radar data (" + std::string(stream_->format_name()) +
                      " holds no configuration message or FFT packet with bins)");
}

CaptureSource::~CaptureSource() = default;

CaptureStats CaptureSource::stats() const {
  CaptureStats s = stats_;
  s.rejected = decoder_->stats().rejected;
  s.bytes_skipped = decoder_->stats().bytes_skipped;
  assembly::AssemblerStats a = carried_;
  if (assembler_) {
    const assembly::AssemblerStats& now = assembler_->stats();
    a.duplicates += now.duplicates;
    a.late += now.late;
    a.out_of_order += now.out_of_order;
    a.sweep_resets += now.sweep_resets;
  }
  s.rotations.duplicates = a.duplicates;
  s.rotations.late = a.late;
  s.rotations.out_of_order = a.out_of_order;
  s.rotations.sweep_resets = a.sweep_resets;
  return s;
}

// Copies the Ready scans of the assembler's last call out at once: the assembler reuses its
// result slots on the next call.
void CaptureSource::collect(std::size_t finished) {
  for (std::size_t i = 0; i < finished; ++i) {
    const assembly::AssembledScan& scan = assembler_->finished(i);
    if (scan.fate != assembly::ScanFate::Ready) {
      ++stats_.rotations.dropped_incomplete;
      continue;
    }
    datasets::OwnedScan owned;
    if (!spare_.empty()) {  // reuse the buffers of a scan already handed out
      owned = std::move(spare_.back());
      spare_.pop_back();
    }
    take(scan, owned);
    ready_.push_back(std::move(owned));
    ++stats_.rotations.scans;
    stats_.rotations.missing_azimuths += scan.expected - scan.received;
  }
}

void CaptureSource::apply_configuration(const datasets::SensorInfo& sensor) {
  if (sensor.azimuths > options_.max_azimuths)
    throw SourceError(path_ + ": a configuration message announces " + std::to_string(sensor.azimuths) +
                      " azimuths per rotation, more than the " + std::to_string(options_.max_azimuths) +
                      " this reader sizes its buffers for (CaptureOptions::max_azimuths)");
  const bool changed = configured_ && (sensor.azimuths != sensor_.azimuths || sensor.bins != sensor_.bins ||
                                       sensor.encoder_size != sensor_.encoder_size ||
                                       sensor.range_resolution_m != sensor_.range_resolution_m);
  if (changed)
    notes_.push_back("radar configuration changed mid-capture (" + std::to_string(sensor.azimuths) +
                     " azimuths, " + std::to_string(sensor.bins) + " bins); the rotation in progress was dropped");
  sensor_ = sensor;
  configured_ = true;
  if (assembler_ && (sensor.azimuths > assembler_->max_azimuths() || sensor.bins > assembler_->max_bins())) {
    collect(assembler_->disconnect());  // a bigger geometry: a bigger assembler (stats carried over)
    const assembly::AssemblerStats& a = assembler_->stats();
    carried_.duplicates += a.duplicates;
    carried_.late += a.late;
    carried_.out_of_order += a.out_of_order;
    carried_.sweep_resets += a.sweep_resets;
    assembler_.reset();
  }
  if (!assembler_) assembler_.emplace(std::max(sensor.azimuths, 1u), std::max(sensor.bins, 1u),
                                      options_.max_missing_share);
  assembly::Geometry g;
  g.azimuths = sensor.azimuths;
  g.bins = sensor.bins;
  g.encoder_size = sensor.encoder_size;
  g.range_resolution_m = sensor.range_resolution_m;
  g.range_offset_m = sensor.range_offset_m;
  g.rotation_hz = sensor.rotation_hz;
  // Like cfeard: every configuration message is a geometry marker (ends a partial scan and
  // starts sweep-counter tracking over).
  collect(assembler_->set_geometry(g));
}

// What cfeard logs for a configuration (ring_feeder.cpp): any problem with the protobuf as a
// note; the radar's identity and the bin size's source, when they change (captures that hold
// the protobuf), as radar_info.
void CaptureSource::note_configuration(const nt::Configuration& c, const nt::ConfigurationReading& reading) {
  char text[160];
  if (reading.protobuf_error != cfear::protobuf::Error::None) {
    std::snprintf(text, sizeof text, "configuration protobuf: %zu bytes not decodable (%s); using the fixed bytes",
                  c.protobuf.size(), cfear::protobuf::to_string(reading.protobuf_error));
    notes_.emplace_back(text);
  } else if (reading.bin_size.disagrees) {
    std::snprintf(text, sizeof text,
                  "configuration protobuf: rangeresolutionmetres %.7g m vs bin_size %u (0.1 mm): using the protobuf's",
                  reading.bin_size.metres, c.bin_size);
    notes_.emplace_back(text);
  }
  if (!reading.has_protobuf) return;  // the fixed bytes alone: nothing beyond the geometry to tell
  nt::describe_radar(reading.data, text);
  std::string summary = std::string("radar: ") + text + "; ";
  std::snprintf(text, sizeof text, "bin size %.7g m from the %s", reading.bin_size.metres,
                nt::to_string(reading.bin_size.source));
  summary += text;
  if (summary != last_configuration_note_) {
    radar_info_.push_back(summary);
    last_configuration_note_ = summary;
  }
}

CaptureSource::Event CaptureSource::pump() {
  if (ended_) return Event::End;
  const nt::StreamDecoder::Result r = decoder_->next();
  if (r.status == nt::StreamDecoder::Status::NeedMore) {
    if (!pending_.empty()) {
      pending_ = decoder_->feed(pending_);
      return Event::None;
    }
    Chunk chunk;
    if (!stream_->next(chunk)) {
      ended_ = true;
      if (!stream_->truncation().empty()) notes_.push_back(stream_->truncation());
      if (assembler_) collect(assembler_->disconnect());  // as cfeard at the end of the input
      return !ready_.empty() ? Event::ScanReady : Event::End;
    }
    ++stats_.chunks;
    if (chunk.discontinuity) {  // bytes are missing: a half-decoded message must not continue
      ++stats_.discontinuities;
      decoder_->reset();
    }
    chunk_stamp_ns_ = chunk.receive_ns;
    pending_ = decoder_->feed(chunk.bytes);
    return Event::None;
  }
  if (r.status == nt::StreamDecoder::Status::Rejected) return Event::None;  // counted by the decoder
  const nt::StreamDecoder::Message& m = r.message;
  switch (m.header.message_type()) {
    case nt::MessageType::Configuration: {
      ++stats_.configurations;
      const nt::ConfigurationReading reading = nt::read_configuration(m.configuration);
      note_configuration(m.configuration, reading);
      const assembly::Geometry g = assembly::Geometry::of(m.configuration, reading.bin_size);
      datasets::SensorInfo s = options_.fallback_sensor;
      s.azimuths = g.azimuths;
      s.bins = g.bins;
      s.encoder_size = g.encoder_size;
      s.range_resolution_m = g.range_resolution_m;
      s.range_offset_m = g.range_offset_m;
      s.rotation_hz = g.rotation_hz;
      if (s.model.empty() || s.model == options_.fallback_sensor.model) s.model = "Navtech (from capture)";
      if (reading.has_protobuf && reading.data.model && reading.data.model->name && !reading.data.model->name->empty())
        s.model = std::string(*reading.data.model->name);
      apply_configuration(s);
      return !ready_.empty() ? Event::ScanReady : Event::Configured;
    }
    case nt::MessageType::FftData:
    case nt::MessageType::HighPrecisionFftData: {
      ++stats_.fft_packets;
      const nt::FftData& f = m.fft;
      if (!configured_) {
        // Only a packet with bins can say how many there are (an empty one would make every
        // later packet oversized): until one comes, packets are counted and skipped.
        if (f.bin_count() == 0) return Event::None;
        datasets::SensorInfo s = options_.fallback_sensor;
        s.bins = static_cast<std::uint32_t>(f.bin_count());
        notes_.push_back("capture has no configuration message before the first FFT packet; assumed " +
                         std::to_string(s.azimuths) + " azimuths, encoder " + std::to_string(s.encoder_size) +
                         " ticks, " + std::to_string(s.bins) + " bins");
        assumed_ = true;
        apply_configuration(s);
      }
      if (f.bin_count() > sensor_.bins) {  // cfeard drops these too (fft_over_capacity)
        ++stats_.fft_oversized;
        return Event::None;
      }
      std::span<const std::uint8_t> bins = f.bins;
      if (f.depth == nt::BinDepth::Bits16) {  // the top 8 bits, as cfeard's rx thread does
        ++stats_.fft_16bit;
        row8_.resize(f.bin_count());
        for (std::size_t i = 0; i < row8_.size(); ++i) row8_[i] = static_cast<std::uint8_t>(f.bin(i) >> 8);
        bins = row8_;
      }
      assembly::AzimuthPacket p;
      p.sweep_counter = f.sweep_counter;
      p.encoder_ticks = f.azimuth;
      p.bins = bins.data();
      p.bin_count = static_cast<std::uint32_t>(bins.size());
      p.stamp_ns = f.stamp_ns() != 0 ? f.stamp_ns() : chunk_stamp_ns_;
      p.recv_ns = chunk_stamp_ns_;
      collect(assembler_->add(p));
      return !ready_.empty() ? Event::ScanReady : Event::None;
    }
    default:
      ++stats_.other_messages;
      return Event::None;
  }
}

void CaptureSource::take(const assembly::AssembledScan& scan, datasets::OwnedScan& out) const {
  const cfear::PolarScanView& v = scan.view;
  const std::uint32_t rows = v.azimuth_count, bins = v.bin_count;
  out.azimuths = rows;
  out.bins = bins;
  out.bins8.resize(static_cast<std::size_t>(rows) * bins);
  for (std::uint32_t r = 0; r < rows; ++r)
    std::memcpy(&out.bins8[static_cast<std::size_t>(r) * bins], v.bins8 + static_cast<std::size_t>(r) * v.row_stride,
                bins);
  out.encoder_ticks.assign(scan.encoder_ticks, scan.encoder_ticks + rows);
  out.azimuth_rad.assign(v.azimuth_rad, v.azimuth_rad + rows);
  out.stamp_ns.assign(v.stamp_ns, v.stamp_ns + rows);
  out.valid.assign(rows, 1);  // compacted: every row was received
  out.scan_stamp_ns = cfear::reference_time_ns(v);  // mid-sweep, as the estimator takes it
  out.range_resolution_m = v.range_resolution_m;
  out.range_offset_m = v.range_offset_m;
  out.restart = scan.reset;
}

bool CaptureSource::next(datasets::OwnedScan& out) {
  while (ready_.empty() && !ended_) pump();
  if (ready_.empty()) return false;
  std::swap(out, ready_.front());
  spare_.push_back(std::move(ready_.front()));
  ready_.pop_front();
  return true;
}

}  // namespace cfear::capture
