#pragma once
// Navtech "Colossus" TCP protocol: framing constants, message type ids and the 22-byte header.
// Every multi-byte field is big-endian except the FFT timestamps (see messages.hpp).
#include <array>
#include <cstddef>
#include <cstdint>

namespace cfear::navtech {

inline constexpr std::uint16_t kDefaultPort = 6317;
inline constexpr std::size_t kSignatureSize = 16;
inline constexpr std::size_t kHeaderSize = 22;  // signature, version, type, u32 BE payload length
inline constexpr std::array<std::uint8_t, kSignatureSize> kSignature = {
    0x00, 0x01, 0x03, 0x03, 0x07, 0x07, 0x0F, 0x0F, 0x1F, 0x1F, 0x3F, 0x3F, 0x7F, 0x7F, 0xFE, 0xFE};
inline constexpr std::uint8_t kProtocolVersion = 1;  // what a radar sends; clients may send 0
// Reference clients refuse payloads of a megabyte or more.
inline constexpr std::uint32_t kReferencePayloadLimit = 1'000'000;

// Message type ids (u8 on the wire). Ids not listed here are legal and skipped by length.
enum class MessageType : std::uint8_t {
  Invalid = 0,
  KeepAlive = 1,
  Configuration = 10,
  ConfigurationRequest = 20,
  StartFftData = 21,
  StopFftData = 22,
  StartHealthMsgs = 23,
  StopHealthMsgs = 24,
  RecalibrateRfHealth = 25,
  StartTracks = 26,
  StopTracks = 27,
  TransmitOn = 28,
  TransmitOff = 29,
  FftData = 30,               // 8-bit bins
  HighPrecisionFftData = 31,  // 16-bit bins (little-endian)
  Health = 40,
  ContourUpdate = 50,
  SectorBlankingUpdate = 51,
  SystemRestart = 76,
  LoggingLevels = 90,
  LoggingLevelsRequest = 100,
  SetAutoTune = 110,
  StartNavData = 120,
  StopNavData = 121,
  SetNavThreshold = 122,
  NavigationData = 123,
  SetNavRangeOffsetAndGain = 124,
  StartNonContourFftData = 140,
  StartRadar = 209,
  StopRadar = 210,
  ChangeProfile = 211,
};

// Name of a known id ("fft_data"), or "unknown".
const char* to_string(MessageType type) noexcept;
// True for the ids listed in MessageType.
bool is_known(std::uint8_t type) noexcept;

// The decoded 22-byte header. `type` is kept raw: unknown ids are legal.
struct Header {
  std::uint8_t version = kProtocolVersion;
  std::uint8_t type = 0;
  std::uint32_t payload_length = 0;  // excludes the header

  MessageType message_type() const noexcept { return static_cast<MessageType>(type); }
  std::size_t message_size() const noexcept { return kHeaderSize + payload_length; }
};

}  // namespace cfear::navtech
