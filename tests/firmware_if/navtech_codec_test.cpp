// One-shot Colossus decoders and encoders against the hand-written golden vectors.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <span>
#include <vector>

#include "cfear/navtech/encode.hpp"
#include "cfear/navtech/messages.hpp"
#include "golden.hpp"

using namespace cfear::navtech;
namespace golden = cfear::test::golden;

namespace {
template <std::size_t N>
std::span<const std::uint8_t> payload_of(const std::array<std::uint8_t, N>& message) {
  return std::span<const std::uint8_t>(message).subspan(kHeaderSize);
}
template <std::size_t N>
std::vector<std::uint8_t> bytes(const std::array<std::uint8_t, N>& a) {
  return {a.begin(), a.end()};
}
}  // namespace

TEST_CASE("golden configuration decodes field by field and re-encodes byte-exactly") {
  Header h;
  REQUIRE(decode_header(golden::kConfiguration, h));
  CHECK(h.version == 1);
  CHECK(h.message_type() == MessageType::Configuration);
  CHECK(h.payload_length == 23);

  Configuration c;
  REQUIRE(decode_configuration(payload_of(golden::kConfiguration), 4096, c) == DecodeError::None);
  CHECK(c.azimuth_samples == 400);
  CHECK(c.bin_size == 438);
  CHECK(c.range_resolution_m() == Approx(0.0438));
  CHECK(c.range_in_bins == 3768);
  CHECK(c.encoder_size == 5600);
  CHECK(c.rotation_speed_mhz == 4000);
  CHECK(c.rotation_hz() == Approx(4.0));
  CHECK(c.packet_rate == 1600);
  CHECK(c.range_gain == 1.0F);
  CHECK(c.range_offset == 0.0F);
  REQUIRE(c.protobuf.size() == 3);
  CHECK(c.protobuf[0] == 0x0A);
  CHECK(c.protobuf[2] == 0x58);

  std::vector<std::uint8_t> out(configuration_message_size(c.protobuf.size()));
  REQUIRE(encode_configuration(out, c) == out.size());
  CHECK(out == bytes(golden::kConfiguration));
  // Too small a buffer writes nothing useful and says so.
  CHECK(encode_configuration(std::span<std::uint8_t>(out).first(out.size() - 1), c) == 0);
}

TEST_CASE("golden 8-bit FFT message decodes and re-encodes byte-exactly") {
  FftData f;
  REQUIRE(decode_fft_data(payload_of(golden::kFft8), BinDepth::Bits8, 16, f) == DecodeError::None);
  CHECK(f.fft_data_offset == 14);
  CHECK(f.sweep_counter == 0x1234);
  CHECK(f.azimuth == 1400);
  CHECK(f.azimuth_rad(5600) == Approx(std::numbers::pi / 2));
  CHECK(f.ntp_seconds == 1700000000U);
  CHECK(f.ntp_split_seconds == 123456789U);
  CHECK(f.stamp_ns() == 1700000000123456789LL);
  REQUIRE(f.bin_count() == 6);
  CHECK(f.bin(0) == 0x00);
  CHECK(f.bin(3) == 0xFF);
  CHECK(f.bin(5) == 0x01);
  CHECK(f.message_type() == MessageType::FftData);

  std::vector<std::uint8_t> out(fft_message_size(f.bin_count(), f.depth));
  REQUIRE(encode_fft_data(out, f) == out.size());
  CHECK(out == bytes(golden::kFft8));

  // The zero-copy prefix encoder plus bins written in place gives the same bytes.
  std::vector<std::uint8_t> inplace(out.size(), 0xAA);
  REQUIRE(encode_fft_data_prefix(inplace, f, 6) == kHeaderSize + kFftHeaderSize);
  std::copy(f.bins.begin(), f.bins.end(), inplace.begin() + kHeaderSize + kFftHeaderSize);
  CHECK(inplace == bytes(golden::kFft8));
}

TEST_CASE("golden 16-bit FFT message decodes little-endian bins and re-encodes") {
  FftData f;
  REQUIRE(decode_fft_data(payload_of(golden::kFft16), BinDepth::Bits16, 16, f) == DecodeError::None);
  CHECK(f.sweep_counter == 0xFFFF);
  CHECK(f.azimuth == 5599);
  CHECK(f.stamp_ns() == 1999999999LL);
  REQUIRE(f.bin_count() == 3);
  CHECK(f.bin(0) == 0x0102);
  CHECK(f.bin(1) == 0xABCD);
  CHECK(f.bin(2) == 0xFFFF);
  CHECK(f.message_type() == MessageType::HighPrecisionFftData);
  std::vector<std::uint8_t> out(fft_message_size(3, BinDepth::Bits16));
  REQUIRE(encode_fft_data(out, f) == out.size());
  CHECK(out == bytes(golden::kFft16));
}

TEST_CASE("header-only messages match the golden bytes") {
  std::array<std::uint8_t, kHeaderSize> out{};
  REQUIRE(encode_keep_alive(out) == kHeaderSize);
  CHECK(out == golden::kKeepAlive);
  REQUIRE(encode_start_fft_data(out) == kHeaderSize);
  CHECK(out == golden::kStartFftData);
  REQUIRE(encode_stop_fft_data(out) == kHeaderSize);
  CHECK(out == golden::kStopFftData);
  REQUIRE(encode_configuration_request(out) == kHeaderSize);
  CHECK(out == golden::kConfigurationRequest);
  // A client that sends version 0.
  REQUIRE(encode_start_fft_data(out, 0) == kHeaderSize);
  CHECK(out[16] == 0);
  CHECK(encode_keep_alive(std::span<std::uint8_t>(out).first(21)) == 0);
}

TEST_CASE("set_nav_range_offset_and_gain carries micro-units big-endian") {
  std::array<std::uint8_t, kHeaderSize + 8> out{};
  REQUIRE(encode_set_nav_range_offset_and_gain(out, 1.5F, -0.31F) == out.size());
  CHECK(out[17] == 124);
  CHECK(out[21] == 8);
  // 1.5e6 = 0x0016E360; -310000 = 0xFFFB4510 (two's complement).
  CHECK(std::vector<std::uint8_t>(out.begin() + 22, out.end()) ==
        std::vector<std::uint8_t>{0x00, 0x16, 0xE3, 0x60, 0xFF, 0xFB, 0x45, 0x10});
}

TEST_CASE("header decoding needs 22 bytes and the exact signature") {
  Header h;
  CHECK_FALSE(decode_header(std::span<const std::uint8_t>(golden::kKeepAlive).first(21), h));
  auto bad = golden::kKeepAlive;
  bad[15] = 0xFF;
  CHECK_FALSE(decode_header(bad, h));
  CHECK_FALSE(starts_with_signature(bad));
  CHECK(starts_with_signature(golden::kKeepAlive));
}

TEST_CASE("configuration decoder rejects short and zero or absurd configurations") {
  Configuration c;
  const auto payload = payload_of(golden::kConfiguration);
  CHECK(decode_configuration(payload.first(19), 4096, c) == DecodeError::ConfigurationTooShort);
  CHECK(decode_configuration(payload.first(20), 4096, c) == DecodeError::None);
  CHECK(c.protobuf.empty());
  CHECK(decode_configuration(payload, 3767, c) == DecodeError::ConfigurationInvalid);  // bins > cap

  struct Case { std::size_t offset; std::uint8_t hi, lo; const char* reason; };
  const Case cases[] = {
      {0, 0, 0, "azimuth_samples is 0"},     {2, 0, 0, "bin_size is 0"},
      {4, 0, 0, "range_in_bins is 0"},       {6, 0, 0, "encoder_size is 0"},
      {8, 0, 0, "rotation_speed is 0"},      {0, 0x20, 0x00, "more azimuth_samples than encoder ticks"},
      {12, 0x7F, 0xC0, "range_gain not finite and > 0"},  // NaN gain
      {16, 0x7F, 0x80, "range_offset not finite"},        // +inf offset
      {12, 0xBF, 0x80, "range_gain not finite and > 0"},  // -1.0 gain
  };
  for (const Case& k : cases) {
    auto msg = golden::kConfiguration;
    msg[kHeaderSize + k.offset] = k.hi;
    msg[kHeaderSize + k.offset + 1] = k.lo;
    INFO(k.reason);
    CHECK(decode_configuration(payload_of(msg), 4096, c) == DecodeError::ConfigurationInvalid);
    REQUIRE(configuration_problem(c, 4096) != nullptr);
    CHECK(std::string(configuration_problem(c, 4096)) == k.reason);
  }
}

TEST_CASE("FFT decoder rejects short payloads, bad offsets, odd 16-bit data and over capacity") {
  FftData f;
  const auto p8 = payload_of(golden::kFft8);
  CHECK(decode_fft_data(p8.first(13), BinDepth::Bits8, 16, f) == DecodeError::FftTooShort);
  CHECK(decode_fft_data(p8.first(14), BinDepth::Bits8, 16, f) == DecodeError::None);  // 0 bins
  CHECK(f.bin_count() == 0);
  CHECK(decode_fft_data(p8, BinDepth::Bits8, 5, f) == DecodeError::FftBinsOverCapacity);
  CHECK(decode_fft_data(p8, BinDepth::Bits8, 6, f) == DecodeError::None);

  auto msg = golden::kFft8;
  msg[kHeaderSize + 1] = 13;  // offset inside the FFT header
  CHECK(decode_fft_data(payload_of(msg), BinDepth::Bits8, 16, f) == DecodeError::FftOffsetInconsistent);
  msg[kHeaderSize + 1] = 21;  // offset beyond the 20-byte payload
  CHECK(decode_fft_data(payload_of(msg), BinDepth::Bits8, 16, f) == DecodeError::FftOffsetInconsistent);
  msg[kHeaderSize + 1] = 16;  // a larger, consistent offset is honoured
  REQUIRE(decode_fft_data(payload_of(msg), BinDepth::Bits8, 16, f) == DecodeError::None);
  CHECK(f.bin_count() == 4);
  CHECK(f.bin(0) == 0x20);

  const auto p16 = payload_of(golden::kFft16);
  CHECK(decode_fft_data(p16.first(19), BinDepth::Bits16, 16, f) == DecodeError::FftOddLength);
  CHECK(decode_fft_data(p16, BinDepth::Bits16, 2, f) == DecodeError::FftBinsOverCapacity);
}

TEST_CASE("every error code and message type has a name") {
  for (std::size_t i = 0; i < kDecodeErrorCount; ++i) {
    CHECK(std::string(to_string(static_cast<DecodeError>(i))) != "unknown decode error");
  }
  CHECK(std::string(to_string(MessageType::FftData)) == "fft_data");
  CHECK(is_known(30));
  CHECK(is_known(205));
  CHECK_FALSE(is_known(77));
  CHECK(std::string(to_string(static_cast<MessageType>(77))) == "unknown");
}
