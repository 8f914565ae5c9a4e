#pragma once
// Encoders for every message the fake radar (server) and the client send. Each writes a
// complete message (header + payload) into `out` and returns the bytes written, or 0 when
// `out` is too small (nothing useful is written then). No allocation, no exceptions.
#include <cstddef>
#include <cstdint>
#include <span>

#include "cfear/navtech/messages.hpp"
#include "cfear/navtech/protocol.hpp"

namespace cfear::navtech {

// The 22-byte header alone.
std::size_t encode_header(std::span<std::uint8_t> out, const Header& header) noexcept;

// A header-only message: keep_alive (server), start_fft_data / stop_fft_data /
// configuration_request (client), or any other command without payload.
// Reference servers send version 1; some clients send 0.
std::size_t encode_empty(std::span<std::uint8_t> out, MessageType type,
                         std::uint8_t version = kProtocolVersion) noexcept;

inline std::size_t encode_keep_alive(std::span<std::uint8_t> out) noexcept {
  return encode_empty(out, MessageType::KeepAlive);
}
inline std::size_t encode_start_fft_data(std::span<std::uint8_t> out,
                                         std::uint8_t version = kProtocolVersion) noexcept {
  return encode_empty(out, MessageType::StartFftData, version);
}
inline std::size_t encode_stop_fft_data(std::span<std::uint8_t> out,
                                        std::uint8_t version = kProtocolVersion) noexcept {
  return encode_empty(out, MessageType::StopFftData, version);
}
inline std::size_t encode_configuration_request(std::span<std::uint8_t> out,
                                                std::uint8_t version = kProtocolVersion) noexcept {
  return encode_empty(out, MessageType::ConfigurationRequest, version);
}

// Size of a configuration message with `protobuf_size` trailing bytes.
constexpr std::size_t configuration_message_size(std::size_t protobuf_size) noexcept {
  return kHeaderSize + kConfigurationFixedSize + protobuf_size;
}
// Type 10: the 20 fixed bytes followed by config.protobuf copied verbatim.
std::size_t encode_configuration(std::span<std::uint8_t> out, const Configuration& config) noexcept;

// Size of an FFT message with `bin_count` bins and fft_data_offset 14.
constexpr std::size_t fft_message_size(std::size_t bin_count, BinDepth depth) noexcept {
  return kHeaderSize + kFftHeaderSize + bin_count * static_cast<std::size_t>(depth);
}
// Type 30/31 (chosen by fft.depth) with fft.bins copied verbatim (raw bytes; Bits16 = LE pairs).
// fft.fft_data_offset is written as given; bytes between 14 and the offset are zero-filled.
std::size_t encode_fft_data(std::span<std::uint8_t> out, const FftData& fft) noexcept;

// Zero-copy variant for a server that renders bins in place: writes header and the 14-byte FFT
// header (offset 14) for `bin_count` bins, and returns the number of bytes written (the bins go
// at out[kHeaderSize + kFftHeaderSize ...], fft_message_size() bytes in total). `fft.bins` is
// ignored. 0 when `out` cannot hold the whole message.
std::size_t encode_fft_data_prefix(std::span<std::uint8_t> out, const FftData& fft,
                                   std::size_t bin_count) noexcept;

// Type 124 set_nav_range_offset_and_gain (client): gain*1e6 and offset*1e6 as u32 BE.
std::size_t encode_set_nav_range_offset_and_gain(std::span<std::uint8_t> out, float gain,
                                                 float offset_m) noexcept;

}  // namespace cfear::navtech
