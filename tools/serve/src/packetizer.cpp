#include "cfear/serve/packetizer.hpp"

#include <algorithm>
#include <cmath>

#include "cfear/navtech/encode.hpp"
#include "cfear/serve/radar_health.hpp"

namespace cfear::serve {

namespace nt = cfear::navtech;

std::vector<std::uint8_t> configuration_message(const datasets::SensorInfo& s, double speed) {
  nt::Configuration c;
  c.azimuth_samples = static_cast<std::uint16_t>(s.azimuths);
  c.bin_size = static_cast<std::uint16_t>(std::lround(s.range_resolution_m * 1e4));
  c.range_in_bins = static_cast<std::uint16_t>(s.bins);
  c.encoder_size = static_cast<std::uint16_t>(s.encoder_size);
  const Announced rates = announced_rates(s, speed);
  c.rotation_speed_mhz = rates.rotation_mhz;
  c.packet_rate = rates.packet_rate;
  c.range_gain = 1.0F;
  c.range_offset = static_cast<float>(s.range_offset_m);
  const std::vector<std::uint8_t> protobuf = configuration_data(s);
  c.protobuf = protobuf;
  std::vector<std::uint8_t> out(nt::configuration_message_size(protobuf.size()));
  out.resize(nt::encode_configuration(out, c));
  return out;
}

std::span<const std::uint8_t> Packetizer::fft(const datasets::OwnedScan& scan, std::uint32_t row,
                                              std::uint16_t sweep_counter, std::int64_t stamp_ns) {
  const std::size_t size = nt::fft_message_size(scan.bins, nt::BinDepth::Bits8);
  if (buffer_.size() < size) buffer_.resize(size);
  nt::FftData f;
  f.sweep_counter = sweep_counter;
  f.azimuth = scan.encoder_ticks[row];
  f.ntp_seconds = static_cast<std::uint32_t>(stamp_ns / 1'000'000'000);
  f.ntp_split_seconds = static_cast<std::uint32_t>(stamp_ns % 1'000'000'000);
  const std::size_t n = nt::encode_fft_data_prefix(buffer_, f, scan.bins);
  const auto first = scan.bins8.begin() + static_cast<std::ptrdiff_t>(std::size_t{row} * scan.bins);
  std::copy(first, first + scan.bins, buffer_.begin() + static_cast<std::ptrdiff_t>(n));
  return {buffer_.data(), size};
}

}  // namespace cfear::serve
