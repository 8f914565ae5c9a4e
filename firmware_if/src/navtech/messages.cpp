#include "cfear/navtech/messages.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "../byte_order.hpp"

namespace cfear::navtech {

using detail::load_be16;
using detail::load_be32;
using detail::load_le32;

const char* to_string(DecodeError error) noexcept {
  switch (error) {
    case DecodeError::None: return "none";
    case DecodeError::BadVersion: return "header version not accepted";
    case DecodeError::PayloadTooLarge: return "payload length over the limit";
    case DecodeError::FftTooShort: return "fft payload shorter than its 14-byte header";
    case DecodeError::FftOffsetInconsistent: return "fft_data_offset inconsistent with the length";
    case DecodeError::FftOddLength: return "16-bit fft data with an odd number of bytes";
    case DecodeError::FftBinsOverCapacity: return "fft bin count over capacity";
    case DecodeError::ConfigurationTooShort: return "configuration shorter than 20 bytes";
    case DecodeError::ConfigurationInvalid: return "configuration with zero or absurd fields";
  }
  return "unknown decode error";
}

bool starts_with_signature(std::span<const std::uint8_t> bytes) noexcept {
  return bytes.size() >= kSignatureSize &&
         std::equal(kSignature.begin(), kSignature.end(), bytes.begin());
}

bool decode_header(std::span<const std::uint8_t> bytes, Header& out) noexcept {
  if (bytes.size() < kHeaderSize || !starts_with_signature(bytes)) return false;
  out.version = bytes[16];
  out.type = bytes[17];
  out.payload_length = load_be32(&bytes[18]);
  return true;
}

const char* configuration_problem(const Configuration& c, std::size_t max_bins) noexcept {
  if (c.azimuth_samples == 0) return "azimuth_samples is 0";
  if (c.encoder_size == 0) return "encoder_size is 0";
  if (c.range_in_bins == 0) return "range_in_bins is 0";
  if (c.bin_size == 0) return "bin_size is 0";
  if (c.rotation_speed_mhz == 0) return "rotation_speed is 0";
  if (c.azimuth_samples > c.encoder_size) return "more azimuth_samples than encoder ticks";
  if (c.range_in_bins > max_bins) return "range_in_bins over the bin capacity";
  if (!std::isfinite(c.range_gain) || !(c.range_gain > 0.0F)) return "range_gain not finite and > 0";
  if (!std::isfinite(c.range_offset)) return "range_offset not finite";
  return nullptr;
}

namespace {
float load_be_float(const std::uint8_t* p) noexcept {
  const std::uint32_t bits = load_be32(p);
  float value = 0.0F;
  static_assert(sizeof(value) == sizeof(bits));
  std::memcpy(&value, &bits, sizeof(value));
  return value;
}
}  // namespace

DecodeError decode_configuration(std::span<const std::uint8_t> payload, std::size_t max_bins,
                                 Configuration& out) noexcept {
  if (payload.size() < kConfigurationFixedSize) return DecodeError::ConfigurationTooShort;
  const std::uint8_t* p = payload.data();
  out.azimuth_samples = load_be16(p + 0);
  out.bin_size = load_be16(p + 2);
  out.range_in_bins = load_be16(p + 4);
  out.encoder_size = load_be16(p + 6);
  out.rotation_speed_mhz = load_be16(p + 8);
  out.packet_rate = load_be16(p + 10);
  out.range_gain = load_be_float(p + 12);
  out.range_offset = load_be_float(p + 16);
  out.protobuf = payload.subspan(kConfigurationFixedSize);
  if (configuration_problem(out, max_bins) != nullptr) return DecodeError::ConfigurationInvalid;
  return DecodeError::None;
}

double FftData::azimuth_rad(std::uint16_t encoder_size) const noexcept {
  return static_cast<double>(azimuth) * (2.0 * std::numbers::pi) / static_cast<double>(encoder_size);
}

DecodeError decode_fft_data(std::span<const std::uint8_t> payload, BinDepth depth,
                            std::size_t max_bins, FftData& out) noexcept {
  if (payload.size() < kFftHeaderSize) return DecodeError::FftTooShort;
  const std::uint8_t* p = payload.data();
  const std::uint16_t offset = load_be16(p + 0);
  if (offset < kFftHeaderSize || offset > payload.size()) return DecodeError::FftOffsetInconsistent;
  const std::size_t bin_bytes = payload.size() - offset;
  const auto width = static_cast<std::size_t>(depth);
  if (bin_bytes % width != 0) return DecodeError::FftOddLength;
  if (bin_bytes / width > max_bins) return DecodeError::FftBinsOverCapacity;
  out.fft_data_offset = offset;
  out.sweep_counter = load_be16(p + 2);
  out.azimuth = load_be16(p + 4);
  out.ntp_seconds = load_le32(p + 6);
  out.ntp_split_seconds = load_le32(p + 10);
  out.depth = depth;
  out.bins = payload.subspan(offset);
  return DecodeError::None;
}

}  // namespace cfear::navtech
