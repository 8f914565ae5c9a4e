#pragma once
// Payloads of the Colossus messages we use, and their one-shot decoders. Decoders never
// allocate or throw: views point into the caller's bytes and stay valid as long as those do.
#include <cstddef>
#include <cstdint>
#include <span>

#include "cfear/navtech/protocol.hpp"

namespace cfear::navtech {

// Why a message was rejected. Every value has its own counter in StreamDecoder::Stats.
enum class DecodeError : std::uint8_t {
  None = 0,
  BadVersion,             // header version not accepted by this decoder
  PayloadTooLarge,        // header length over the decoder's limit (the decoder resyncs)
  FftTooShort,            // FFT payload shorter than its 14-byte header
  FftOffsetInconsistent,  // fft_data_offset < 14 or beyond the payload
  FftOddLength,           // 16-bit FFT data with an odd number of bin bytes
  FftBinsOverCapacity,    // more bins than the decoder's bin capacity
  ConfigurationTooShort,  // configuration payload shorter than its 20 fixed bytes
  ConfigurationInvalid,   // zero or absurd fields (see configuration_problem())
};
inline constexpr std::size_t kDecodeErrorCount = 9;
const char* to_string(DecodeError error) noexcept;

// ---- configuration (type 10) ----------------------------------------------------------------
inline constexpr std::size_t kConfigurationFixedSize = 20;

struct Configuration {
  std::uint16_t azimuth_samples = 0;     // azimuths per rotation, e.g. 400
  std::uint16_t bin_size = 0;            // 1e-4 m units (438 -> 0.0438 m)
  std::uint16_t range_in_bins = 0;       // e.g. 3768
  std::uint16_t encoder_size = 0;        // encoder ticks per rotation, e.g. 5600
  std::uint16_t rotation_speed_mhz = 0;  // mHz (4000 -> 4 Hz)
  std::uint16_t packet_rate = 0;         // azimuth packets per second
  float range_gain = 1.0F;
  float range_offset = 0.0F;             // m
  std::span<const std::uint8_t> protobuf;  // opaque trailing ConfigurationData bytes (may be empty)

  double range_resolution_m() const noexcept { return static_cast<double>(bin_size) * 1e-4; }
  double rotation_hz() const noexcept { return static_cast<double>(rotation_speed_mhz) * 1e-3; }
};

// nullptr when the fixed fields are usable, else a short reason ("azimuth_samples is 0").
// Checks: no zero counts, azimuth_samples <= encoder_size, range_in_bins <= max_bins,
// finite gain/offset, gain > 0.
const char* configuration_problem(const Configuration& config, std::size_t max_bins) noexcept;

// Parses a type-10 payload (without header); `out.protobuf` views into `payload`.
// Returns ConfigurationTooShort or ConfigurationInvalid (checked with configuration_problem).
DecodeError decode_configuration(std::span<const std::uint8_t> payload, std::size_t max_bins,
                                 Configuration& out) noexcept;

// ---- FFT data (types 30 and 31) -------------------------------------------------------------
inline constexpr std::uint16_t kFftHeaderSize = 14;  // also the offset every server must send

enum class BinDepth : std::uint8_t { Bits8 = 1, Bits16 = 2 };  // value = bytes per bin

struct FftData {
  std::uint16_t fft_data_offset = kFftHeaderSize;  // from payload start to the first bin
  std::uint16_t sweep_counter = 0;                 // +1 per azimuth packet, wraps at 65536
  std::uint16_t azimuth = 0;                       // encoder ticks
  std::uint32_t ntp_seconds = 0;                   // UNIX seconds (little-endian on the wire)
  std::uint32_t ntp_split_seconds = 0;             // nanoseconds (little-endian on the wire)
  BinDepth depth = BinDepth::Bits8;
  std::span<const std::uint8_t> bins;  // raw bin bytes; Bits16: 2 bytes per bin, little-endian

  std::size_t bin_count() const noexcept { return bins.size() / static_cast<std::size_t>(depth); }
  // Bin i as a 16-bit value (8-bit bins are widened). Precondition: i < bin_count().
  std::uint16_t bin(std::size_t i) const noexcept {
    if (depth == BinDepth::Bits8) return bins[i];
    return static_cast<std::uint16_t>(bins[2 * i] | (bins[2 * i + 1] << 8));
  }
  std::int64_t stamp_ns() const noexcept {
    return static_cast<std::int64_t>(ntp_seconds) * 1'000'000'000 +
           static_cast<std::int64_t>(ntp_split_seconds);
  }
  // Azimuth angle in radians, [0, 2*pi) for azimuth < encoder_size. encoder_size must be > 0.
  double azimuth_rad(std::uint16_t encoder_size) const noexcept;
  MessageType message_type() const noexcept {
    return depth == BinDepth::Bits8 ? MessageType::FftData : MessageType::HighPrecisionFftData;
  }
};

// Parses a type-30 (Bits8) or type-31 (Bits16) payload; `out.bins` views into `payload`.
DecodeError decode_fft_data(std::span<const std::uint8_t> payload, BinDepth depth,
                            std::size_t max_bins, FftData& out) noexcept;

// ---- header ---------------------------------------------------------------------------------
// True when `bytes` starts with the 16-byte signature.
bool starts_with_signature(std::span<const std::uint8_t> bytes) noexcept;
// Parses the 22-byte header (signature, version, type, length). Returns false when `bytes`
// is shorter than 22 bytes or the signature does not match. Version/length are not judged here.
bool decode_header(std::span<const std::uint8_t> bytes, Header& out) noexcept;

}  // namespace cfear::navtech
