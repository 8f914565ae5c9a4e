#pragma once
// Test helper: a synthetic Colossus byte stream (configuration, FFT packets, keep-alives)
// built with the firmware_if encoders, with bins that encode where they came from so a test
// can check every byte of an assembled scan.
#include <cstdint>
#include <vector>

#include "cfear/navtech/encode.hpp"

namespace cfear::test {

struct SynthRadar {
  std::uint16_t azimuths = 100;
  std::uint16_t bins = 64;
  std::uint16_t encoder = 5600;
  std::uint16_t bin_size = 438;  // 1e-4 m
  std::int64_t t0_ns = 1'700'000'000'000'000'000;
  double rotation_hz = 4.0;
  std::vector<std::uint8_t> protobuf;  // ConfigurationData bytes after the fixed configuration

  static std::uint8_t bin_value(std::uint32_t rotation, std::uint32_t azimuth, std::uint32_t bin) {
    return static_cast<std::uint8_t>(rotation * 37 + azimuth * 5 + bin);
  }
  std::uint16_t ticks(std::uint32_t azimuth) const {
    return static_cast<std::uint16_t>(std::uint32_t{azimuth} * encoder / azimuths);
  }
  std::int64_t stamp(std::uint32_t rotation, std::uint32_t azimuth) const {
    const double period = 1e9 / rotation_hz;
    return t0_ns + static_cast<std::int64_t>(period * (rotation + static_cast<double>(azimuth) / azimuths));
  }

  std::vector<std::uint8_t> configuration() const {
    navtech::Configuration c;
    c.azimuth_samples = azimuths;
    c.bin_size = bin_size;
    c.range_in_bins = bins;
    c.encoder_size = encoder;
    c.rotation_speed_mhz = static_cast<std::uint16_t>(rotation_hz * 1000);
    c.packet_rate = static_cast<std::uint16_t>(azimuths * rotation_hz);
    c.protobuf = protobuf;
    std::vector<std::uint8_t> out(navtech::configuration_message_size(protobuf.size()));
    out.resize(navtech::encode_configuration(out, c));
    return out;
  }
  std::vector<std::uint8_t> fft(std::uint32_t rotation, std::uint32_t azimuth, std::uint16_t sweep) const {
    std::vector<std::uint8_t> bins_v(bins);
    for (std::uint32_t b = 0; b < bins; ++b) bins_v[b] = bin_value(rotation, azimuth, b);
    navtech::FftData f;
    f.sweep_counter = sweep;
    f.azimuth = ticks(azimuth);
    const std::int64_t t = stamp(rotation, azimuth);
    f.ntp_seconds = static_cast<std::uint32_t>(t / 1'000'000'000);
    f.ntp_split_seconds = static_cast<std::uint32_t>(t % 1'000'000'000);
    f.bins = bins_v;
    std::vector<std::uint8_t> out(navtech::fft_message_size(bins, navtech::BinDepth::Bits8));
    out.resize(navtech::encode_fft_data(out, f));
    return out;
  }
  // The same azimuth as 16-bit data (type 31): bin_value in the top byte, noise in the low one,
  // so a reader that keeps the top 8 bits sees exactly fft()'s bins.
  std::vector<std::uint8_t> fft16(std::uint32_t rotation, std::uint32_t azimuth, std::uint16_t sweep) const {
    std::vector<std::uint8_t> wide(2u * bins);
    for (std::uint32_t b = 0; b < bins; ++b) {
      wide[2 * b] = 0xAB;  // little-endian: low byte first
      wide[2 * b + 1] = bin_value(rotation, azimuth, b);
    }
    navtech::FftData f;
    f.sweep_counter = sweep;
    f.azimuth = ticks(azimuth);
    const std::int64_t t = stamp(rotation, azimuth);
    f.ntp_seconds = static_cast<std::uint32_t>(t / 1'000'000'000);
    f.ntp_split_seconds = static_cast<std::uint32_t>(t % 1'000'000'000);
    f.depth = navtech::BinDepth::Bits16;
    f.bins = wide;
    std::vector<std::uint8_t> out(navtech::fft_message_size(bins, navtech::BinDepth::Bits16));
    out.resize(navtech::encode_fft_data(out, f));
    return out;
  }
  std::vector<std::uint8_t> keep_alive() const {
    std::vector<std::uint8_t> out(navtech::kHeaderSize);
    out.resize(navtech::encode_keep_alive(out));
    return out;
  }
  // Every message of `rotations` turns: configuration first, a keep-alive per rotation.
  std::vector<std::vector<std::uint8_t>> messages(std::uint32_t rotations) const {
    std::vector<std::vector<std::uint8_t>> m{configuration()};
    std::uint16_t sweep = 0;
    for (std::uint32_t r = 0; r < rotations; ++r) {
      m.push_back(keep_alive());
      for (std::uint32_t a = 0; a < azimuths; ++a) m.push_back(fft(r, a, sweep++));
    }
    return m;
  }
  static std::vector<std::uint8_t> concat(const std::vector<std::vector<std::uint8_t>>& msgs) {
    std::vector<std::uint8_t> out;
    for (const auto& m : msgs) out.insert(out.end(), m.begin(), m.end());
    return out;
  }
};

}  // namespace cfear::test
