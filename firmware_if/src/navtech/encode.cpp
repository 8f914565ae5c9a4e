#include "cfear/navtech/encode.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "../byte_order.hpp"

namespace cfear::navtech {

using detail::store_be16;
using detail::store_be32;
using detail::store_le32;

namespace {
void write_header(std::uint8_t* p, const Header& h) noexcept {
  std::copy(kSignature.begin(), kSignature.end(), p);
  p[16] = h.version;
  p[17] = h.type;
  store_be32(p + 18, h.payload_length);
}

void store_be_float(std::uint8_t* p, float value) noexcept {
  std::uint32_t bits = 0;
  static_assert(sizeof(value) == sizeof(bits));
  std::memcpy(&bits, &value, sizeof(bits));
  store_be32(p, bits);
}

// Rounds value * 1e6 into a two's-complement 32-bit field (saturating).
std::uint32_t micro_units(float value) noexcept {
  const double scaled = std::round(static_cast<double>(value) * 1e6);
  const double clamped = std::clamp(scaled, -2147483648.0, 2147483647.0);
  return static_cast<std::uint32_t>(static_cast<std::int32_t>(std::isfinite(clamped) ? clamped : 0.0));
}
}  // namespace

std::size_t encode_header(std::span<std::uint8_t> out, const Header& header) noexcept {
  if (out.size() < kHeaderSize) return 0;
  write_header(out.data(), header);
  return kHeaderSize;
}

std::size_t encode_empty(std::span<std::uint8_t> out, MessageType type,
                         std::uint8_t version) noexcept {
  return encode_header(out, Header{version, static_cast<std::uint8_t>(type), 0});
}

std::size_t encode_configuration(std::span<std::uint8_t> out, const Configuration& c) noexcept {
  const std::size_t size = configuration_message_size(c.protobuf.size());
  if (out.size() < size || size - kHeaderSize > 0xFFFFFFFFU) return 0;
  std::uint8_t* p = out.data();
  write_header(p, Header{kProtocolVersion, static_cast<std::uint8_t>(MessageType::Configuration),
                         static_cast<std::uint32_t>(size - kHeaderSize)});
  p += kHeaderSize;
  store_be16(p + 0, c.azimuth_samples);
  store_be16(p + 2, c.bin_size);
  store_be16(p + 4, c.range_in_bins);
  store_be16(p + 6, c.encoder_size);
  store_be16(p + 8, c.rotation_speed_mhz);
  store_be16(p + 10, c.packet_rate);
  store_be_float(p + 12, c.range_gain);
  store_be_float(p + 16, c.range_offset);
  std::copy(c.protobuf.begin(), c.protobuf.end(), p + kConfigurationFixedSize);
  return size;
}

namespace {
// Header + 14-byte FFT header for a payload of `payload` bytes; bytes 14..offset zeroed.
void write_fft_prefix(std::uint8_t* p, const FftData& f, std::size_t payload) noexcept {
  write_header(p, Header{kProtocolVersion, static_cast<std::uint8_t>(f.message_type()),
                         static_cast<std::uint32_t>(payload)});
  p += kHeaderSize;
  store_be16(p + 0, f.fft_data_offset);
  store_be16(p + 2, f.sweep_counter);
  store_be16(p + 4, f.azimuth);
  store_le32(p + 6, f.ntp_seconds);
  store_le32(p + 10, f.ntp_split_seconds);
  std::fill(p + kFftHeaderSize, p + f.fft_data_offset, std::uint8_t{0});
}
}  // namespace

std::size_t encode_fft_data(std::span<std::uint8_t> out, const FftData& f) noexcept {
  if (f.fft_data_offset < kFftHeaderSize) return 0;
  const std::size_t payload = f.fft_data_offset + f.bins.size();
  const std::size_t size = kHeaderSize + payload;
  if (out.size() < size || payload > 0xFFFFFFFFU) return 0;
  write_fft_prefix(out.data(), f, payload);
  std::copy(f.bins.begin(), f.bins.end(), out.data() + kHeaderSize + f.fft_data_offset);
  return size;
}

std::size_t encode_fft_data_prefix(std::span<std::uint8_t> out, const FftData& f,
                                   std::size_t bin_count) noexcept {
  const std::size_t size = fft_message_size(bin_count, f.depth);
  if (out.size() < size || size - kHeaderSize > 0xFFFFFFFFU) return 0;
  FftData fixed = f;
  fixed.fft_data_offset = kFftHeaderSize;
  write_fft_prefix(out.data(), fixed, size - kHeaderSize);
  return kHeaderSize + kFftHeaderSize;
}

std::size_t encode_set_nav_range_offset_and_gain(std::span<std::uint8_t> out, float gain,
                                                 float offset_m) noexcept {
  constexpr std::size_t kSize = kHeaderSize + 8;
  if (out.size() < kSize) return 0;
  write_header(out.data(), Header{kProtocolVersion,
                                  static_cast<std::uint8_t>(MessageType::SetNavRangeOffsetAndGain), 8});
  store_be32(out.data() + kHeaderSize, micro_units(gain));
  store_be32(out.data() + kHeaderSize + 4, micro_units(offset_m));
  return kSize;
}

}  // namespace cfear::navtech
