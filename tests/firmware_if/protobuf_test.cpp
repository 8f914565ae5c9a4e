// The protobuf wire reader/writer and the ConfigurationData / Health codecs, against golden
// payloads written by hand from the wire-format rules (golden_pb.hpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "cfear/navtech/configuration_data.hpp"
#include "cfear/navtech/health.hpp"
#include "cfear/protobuf/wire.hpp"
#include "golden.hpp"
#include "golden_pb.hpp"

using namespace cfear::navtech;
using cfear::protobuf::Error;
using cfear::protobuf::Field;
using cfear::protobuf::Reader;
using cfear::protobuf::WireType;
using cfear::protobuf::Writer;
namespace golden = cfear::test::golden;
using Bytes = std::vector<std::uint8_t>;

namespace {
template <typename Range>
Bytes bytes(const Range& r) {
  return {std::begin(r), std::end(r)};
}
// Decodes the first field of `b`; the bytes are kept until the next call so that views in `f`
// stay valid.
Error first_field(Bytes b, Field& f) {
  static Bytes kept;
  kept = std::move(b);
  Reader r(kept);
  return r.next(f);
}
Bytes encoded(const ConfigurationData& d) {
  Bytes out(configuration_data_size(d));
  REQUIRE(encode_configuration_data(out, d) == out.size());
  return out;
}
Bytes encoded(const Health& h) {
  Bytes out(health_size(h));
  REQUIRE(encode_health(out, h) == out.size());
  return out;
}
}  // namespace

// ---- wire format ------------------------------------------------------------------------------

TEST_CASE("varints decode per the wire format, and overlong or truncated ones are rejected") {
  Field f;
  REQUIRE(first_field({0x08, 0xAC, 0x02}, f) == Error::None);  // field 1 = 300
  CHECK(f.number == 1);
  CHECK(f.wire == WireType::Varint);
  CHECK(f.varint == 300);
  REQUIRE(first_field({0x08, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01}, f) == Error::None);
  CHECK(f.varint == std::numeric_limits<std::uint64_t>::max());
  CHECK(f.as_int32() == -1);
  // The tenth byte may only hold bit 63; an eleventh byte is never allowed.
  CHECK(first_field({0x08, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x02}, f) == Error::VarintOverflow);
  CHECK(first_field({0x08, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x00}, f) ==
        Error::VarintOverflow);
  CHECK(first_field({0x08, 0x80}, f) == Error::TruncatedVarint);
  CHECK(first_field({0x88}, f) == Error::TruncatedKey);
}

TEST_CASE("each wire type is read by its own rule; groups and reserved types are rejected") {
  Field f;
  REQUIRE(first_field({0x0D, 0x00, 0x00, 0x80, 0x3F}, f) == Error::None);
  CHECK(f.wire == WireType::Fixed32);
  CHECK(f.as_float() == 1.0F);
  REQUIRE(first_field({0x09, 0, 0, 0, 0, 0, 0, 0xF0, 0x3F}, f) == Error::None);
  CHECK(f.wire == WireType::Fixed64);
  CHECK(f.as_double() == 1.0);
  REQUIRE(first_field({0x12, 0x02, 'h', 'i'}, f) == Error::None);
  CHECK(f.number == 2);
  CHECK(f.as_string() == "hi");
  CHECK(first_field({0x0D, 0x00, 0x00, 0x80}, f) == Error::TruncatedFixed);
  CHECK(first_field({0x09, 0, 0, 0, 0, 0, 0, 0xF0}, f) == Error::TruncatedFixed);
  CHECK(first_field({0x12, 0x03, 'h', 'i'}, f) == Error::LengthBeyondEnd);
  CHECK(first_field({0x12}, f) == Error::TruncatedLength);
  for (int wire : {3, 4, 6, 7}) {
    CAPTURE(wire);
    CHECK(first_field({static_cast<std::uint8_t>(0x08 | wire), 0x00}, f) == Error::BadWireType);
  }
  CHECK(first_field({0x00, 0x00}, f) == Error::BadFieldNumber);
  // Field number 2^29 - 1 is the largest allowed; 2^29 is not.
  REQUIRE(first_field({0xF8, 0xFF, 0xFF, 0xFF, 0x0F, 0x01}, f) == Error::None);
  CHECK(f.number == cfear::protobuf::kMaxFieldNumber);
  CHECK(first_field({0x80, 0x80, 0x80, 0x80, 0x10, 0x01}, f) == Error::BadFieldNumber);
}

TEST_CASE("the writer writes the wire format, and says when the buffer is too small") {
  std::array<std::uint8_t, 16> buf{};
  Writer w(buf);
  w.field_int32(7, -1);  // negative int32: ten value bytes
  CHECK(w.ok());
  CHECK(bytes(std::span(buf).first(w.size())) ==
        Bytes{0x38, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01});
  w.field_float(1, 1.0F);  // 11 + 5 bytes: exactly fills the buffer
  CHECK(w.ok());
  CHECK(w.size() == 16);
  std::array<std::uint8_t, 15> small{};
  Writer s(small);
  s.field_int32(7, -1);
  s.field_float(1, 1.0F);
  CHECK_FALSE(s.ok());
}

// ---- ConfigurationData --------------------------------------------------------------------------

TEST_CASE("golden ConfigurationData decodes field by field and re-encodes byte-exactly") {
  ConfigurationData d;
  REQUIRE(decode_configuration_data(golden::kConfigurationDataPb, d) == Error::None);
  REQUIRE(d.model);
  CHECK(d.model->id == 3U);
  CHECK(d.model->name == "CIR204-H");
  CHECK(d.model->range_in_metres == 200.0F);
  CHECK_FALSE(d.model->unique_id);
  REQUIRE(d.software_versions);
  CHECK(d.software_versions->firmware == "1.2.3");
  CHECK_FALSE(d.software_versions->os);
  CHECK(d.module_serial_number == "SN42");
  CHECK(d.auto_tune_value == -1);
  CHECK(d.radar_unique_id == "U1");
  CHECK(d.data_width == 8);
  REQUIRE(d.range_resolution_metres);
  CHECK(*d.range_resolution_metres == 0.0595238F);
  CHECK(d.radar_features == (kFeatureAutoTune | kFeatureNonContouredData));
  CHECK_FALSE(d.mac_address);
  CHECK_FALSE(d.range_resolution_hz);
  CHECK(d.skipped_fields == 0);

  CHECK(configuration_data_size(d) == golden::kConfigurationDataPb.size());
  CHECK(encoded(d) == bytes(golden::kConfigurationDataPb));
  Bytes small(golden::kConfigurationDataPb.size() - 1);
  CHECK(encode_configuration_data(small, d) == 0);
}

TEST_CASE("ConfigurationData: any order, unknown fields skipped by wire type, last scalar wins, "
          "nested messages merge") {
  ConfigurationData d;
  REQUIRE(decode_configuration_data(golden::kConfigurationDataPbShuffled, d) == Error::None);
  CHECK(d.range_resolution_metres == 0.0595238F);
  CHECK(d.data_width == 16);
  REQUIRE(d.model);
  CHECK(d.model->name == "CIR204-H");
  CHECK(d.model->id == 3U);
  CHECK(d.radar_features == kFeatureSecondaryProcessing);
  CHECK_FALSE(d.mac_address);     // sent with the wrong wire type
  CHECK(d.skipped_fields == 5);   // fields 99, 100, 15, 16 and the mistyped 2
}

TEST_CASE("a changed field number changes what ConfigurationData decodes to") {
  // Renumber each top-level field of the golden vector to 14 (unused) in turn: the field must
  // disappear from the decoded message (so the decoder really keys on field numbers).
  std::size_t start = 0;
  for (std::size_t end : golden::kConfigurationDataPbBoundaries) {
    CAPTURE(start);
    Bytes b = bytes(golden::kConfigurationDataPb);
    const std::uint8_t wire = b[start] & 7;
    b[start] = static_cast<std::uint8_t>((14 << 3) | wire);
    ConfigurationData d;
    REQUIRE(decode_configuration_data(b, d) == Error::None);
    CHECK(d.skipped_fields == 1);
    CHECK(encoded(d) != bytes(golden::kConfigurationDataPb));
    CHECK(encoded(d).size() == golden::kConfigurationDataPb.size() - (end - start));
    start = end;
  }
  // The bin size in particular: field 10 renumbered to 11 (wrong type for radarfeatures).
  Bytes b = bytes(golden::kConfigurationDataPb);
  b[51] = (11 << 3) | 5;
  ConfigurationData d;
  REQUIRE(decode_configuration_data(b, d) == Error::None);
  CHECK_FALSE(d.range_resolution_metres);
}

TEST_CASE("every truncation of ConfigurationData inside a field is rejected; at a field boundary "
          "the prefix is the fields before it") {
  const Bytes full = bytes(golden::kConfigurationDataPb);
  const auto& ends = golden::kConfigurationDataPbBoundaries;
  for (std::size_t n = 0; n < full.size(); ++n) {
    CAPTURE(n);
    ConfigurationData d;
    const Error e = decode_configuration_data(std::span(full).first(n), d);
    if (n == 0 || std::find(ends.begin(), ends.end(), n) != ends.end()) {
      REQUIRE(e == Error::None);
      CHECK(encoded(d) == Bytes(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n)));
    } else {
      CHECK(e != Error::None);
    }
  }
}

TEST_CASE("the opaque bytes of the classic golden configuration are not a valid ConfigurationData") {
  ConfigurationData d;
  Configuration c;
  REQUIRE(decode_configuration(std::span(golden::kConfiguration).subspan(cfear::navtech::kHeaderSize), 4096, c) ==
          DecodeError::None);
  // 0A 01 58: model with one byte, key 11/varint and no value.
  CHECK(decode_configuration_data(c.protobuf, d) == Error::TruncatedVarint);
}

TEST_CASE("the bin size comes from the protobuf when present, and a disagreement is flagged") {
  Configuration fixed;
  fixed.bin_size = 595;
  BinSize b = resolve_bin_size(fixed, nullptr);
  CHECK(b.source == BinSizeSource::FixedBytes);
  CHECK(b.metres == Approx(0.0595));
  CHECK_FALSE(b.disagrees);

  ConfigurationData d;
  b = resolve_bin_size(fixed, &d);  // protobuf without the field
  CHECK(b.source == BinSizeSource::FixedBytes);

  d.range_resolution_metres = 0.0595238F;
  b = resolve_bin_size(fixed, &d);
  CHECK(b.source == BinSizeSource::Protobuf);
  CHECK(b.metres == static_cast<double>(0.0595238F));
  CHECK_FALSE(b.disagrees);

  // A protobuf that says exactly what the fixed bytes say (as a float can): the double of the
  // fixed bytes, not the float's 0.04379999...
  Configuration cts;
  cts.bin_size = 438;
  ConfigurationData same;
  same.range_resolution_metres = 0.0438F;
  const BinSize s = resolve_bin_size(cts, &same);
  CHECK(s.source == BinSizeSource::Protobuf);
  CHECK(s.metres == 438 * 1e-4);
  CHECK(s.metres != static_cast<double>(0.0438F));
  CHECK_FALSE(s.disagrees);

  fixed.bin_size = 596;  // 0.0596 m is not 0.0595238 m rounded to 0.1 mm
  CHECK(resolve_bin_size(fixed, &d).disagrees);
  fixed.bin_size = 438;
  b = resolve_bin_size(fixed, &d);
  CHECK(b.disagrees);
  CHECK(b.source == BinSizeSource::Protobuf);  // the protobuf wins

  for (float bad : {0.0F, -0.04F, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    d.range_resolution_metres = bad;
    CHECK(resolve_bin_size(fixed, &d).source == BinSizeSource::FixedBytes);
  }
}

// ---- Health -------------------------------------------------------------------------------------

TEST_CASE("golden Health decodes field by field, re-encodes byte-exactly and summarises") {
  Health h;
  REQUIRE(decode_health(golden::kHealthPb, h) == Error::None);
  REQUIRE(h.die_temperature);
  CHECK(h.die_temperature->value == 45.5F);
  CHECK(h.die_temperature->status_or_unknown() == HealthStatus::Healthy);
  CHECK_FALSE(h.soc_temperature);
  REQUIRE(h.ambient_temperature);
  CHECK(h.ambient_temperature->value == 21.0F);
  REQUIRE(h.rotation);
  CHECK(h.rotation->value == 4.0F);
  CHECK(h.rotation->status_or_unknown() == HealthStatus::Warning);
  REQUIRE(h.packet_rate);
  CHECK(h.packet_rate->value == 1600.0F);
  CHECK(h.transmitting == true);
  CHECK(h.expected_rotation_mhz == 4000U);
  CHECK(h.expected_packet_rate == 1600U);
  CHECK(h.encoder_error_count == 3);
  CHECK(h.system_uptime_s == 12.5F);
  REQUIRE(h.motor_current);
  CHECK(h.motor_current->status_or_unknown() == HealthStatus::Unhealthy);
  CHECK(h.software_uptime == 300U);
  CHECK(h.total_uptime == (std::uint64_t{1} << 35));
  CHECK(h.ip_client_count == 2);
  CHECK(h.ip_clients[0] == "10.0.0.2");
  CHECK(h.ip_clients[1] == "10.0.0.3");
  CHECK(h.skipped_fields == 0);

  CHECK(encoded(h) == bytes(golden::kHealthPb));
  Bytes small(golden::kHealthPb.size() - 1);
  CHECK(encode_health(small, h) == 0);

  const HealthSummary s = summarize(h);
  CHECK(s.worst == HealthStatus::Unhealthy);
  CHECK(std::string(s.worst_name) == "motor_current");
  CHECK(s.transmitting == true);
  CHECK(s.rotation_hz == 4.0F);
  CHECK(s.expected_rotation_hz == Approx(4.0F));
  CHECK(s.packet_rate == 1600.0F);
  CHECK(s.expected_packet_rate == 1600U);
  CHECK(s.encoder_errors == 3);
  CHECK(s.hottest_c == 45.5F);
  CHECK(std::string(s.hottest_name) == "die_temperature");
}

TEST_CASE("a changed field number changes what Health decodes to") {
  std::size_t start = 0;
  for (std::size_t end : golden::kHealthPbBoundaries) {
    CAPTURE(start);
    Bytes b = bytes(golden::kHealthPb);
    // Keys of fields >= 16 take two bytes; renumber to 30 (unused), keeping the key one byte.
    const bool two_byte_key = (b[start] & 0x80) != 0;
    const std::uint8_t wire = b[start] & 7;
    Bytes changed(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(start));
    changed.push_back(static_cast<std::uint8_t>(0x80 | (30 << 3 & 0x7F) | wire));
    changed.push_back(static_cast<std::uint8_t>((30 << 3) >> 7));
    changed.insert(changed.end(), b.begin() + static_cast<std::ptrdiff_t>(start + (two_byte_key ? 2 : 1)), b.end());
    Health h;
    REQUIRE(decode_health(changed, h) == Error::None);
    CHECK(h.skipped_fields == 1);
    CHECK(encoded(h).size() == golden::kHealthPb.size() - (end - start));
    start = end;
  }
}

TEST_CASE("every truncation of Health inside a field is rejected") {
  const Bytes full = bytes(golden::kHealthPb);
  const auto& ends = golden::kHealthPbBoundaries;
  for (std::size_t n = 0; n < full.size(); ++n) {
    CAPTURE(n);
    Health h;
    const Error e = decode_health(std::span(full).first(n), h);
    if (n == 0 || std::find(ends.begin(), ends.end(), n) != ends.end()) {
      REQUIRE(e == Error::None);
      CHECK(encoded(h) == Bytes(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n)));
    } else {
      CHECK(e != Error::None);
    }
  }
}

TEST_CASE("health summary: nothing known is UNKNOWN; an UNKNOWN field never hides a known one") {
  Health h;
  HealthSummary s = summarize(h);
  CHECK(s.worst == HealthStatus::Unknown);
  CHECK(s.worst_name == nullptr);
  CHECK_FALSE(s.hottest_c);

  h.rf_health_check.emplace();
  h.rf_health_check->status = 3;
  h.rotation.emplace();
  h.rotation->status = 2;
  CHECK(summarize(h).worst == HealthStatus::Healthy);
  h.rf_health_check->status = 77;  // out of the enum: treated as unknown
  CHECK(summarize(h).worst == HealthStatus::Healthy);
  h.rf_health_check->status = 1;
  s = summarize(h);
  CHECK(s.worst == HealthStatus::Warning);
  CHECK(std::string(s.worst_name) == "rf_health_check");
  // A NaN temperature is not the hottest.
  h.vco_temperature.emplace();
  h.vco_temperature->value = std::numeric_limits<float>::quiet_NaN();
  h.soc_temperature.emplace();
  h.soc_temperature->value = 30.0F;
  CHECK(summarize(h).hottest_c == 30.0F);
}

TEST_CASE("read_configuration: a valid protobuf gives the exact bin size; a broken one is reported and ignored") {
  Configuration c;
  c.bin_size = 595;
  const Bytes pb = bytes(golden::kConfigurationDataPb);
  c.protobuf = pb;
  ConfigurationReading r = read_configuration(c);
  CHECK(r.has_protobuf);
  CHECK(r.bin_size.source == BinSizeSource::Protobuf);
  CHECK(r.bin_size.metres == static_cast<double>(0.0595238F));
  const Bytes cut(pb.begin(), pb.begin() + 10);
  c.protobuf = cut;
  r = read_configuration(c);
  CHECK_FALSE(r.has_protobuf);
  CHECK(r.protobuf_error == Error::LengthBeyondEnd);
  CHECK(r.bin_size.source == BinSizeSource::FixedBytes);
  CHECK_FALSE(r.data.model);  // nothing half-decoded leaks out
  c.protobuf = {};
  r = read_configuration(c);
  CHECK_FALSE(r.has_protobuf);
  CHECK(r.protobuf_error == Error::None);
}

TEST_CASE("describe_radar names what the radar sent, bounded and printable") {
  ConfigurationData d;
  REQUIRE(decode_configuration_data(golden::kConfigurationDataPb, d) == Error::None);
  std::array<char, 120> line{};
  describe_radar(d, line);
  CHECK(std::string(line.data()) ==
        "model CIR204-H (id 3), serial SN42, unique id U1, firmware 1.2.3, 8-bit data, range 200.0 m");
  ConfigurationData empty;
  describe_radar(empty, line);
  CHECK(std::string(line.data()) == "model not given");
  const std::string hostile = std::string("A\nB\x01") + std::string(200, 'x');
  d.module_serial_number = hostile;
  std::array<char, 40> small{};
  const std::size_t n = describe_radar(d, small);
  CHECK(n == small.size() - 1);
  const std::string got(small.data());
  CHECK(got.size() == n);
  CHECK(got.find('\n') == std::string::npos);
  CHECK(got.find("A?B?") != std::string::npos);
}
