#pragma once
// The ConfigurationData protobuf a Colossus radar appends to the 20 fixed bytes of its
// configuration message (type 10), with RadarModel and SoftwareVersions. Field numbers are in
// docs/navtech-protocol.md. Proto2: every field is optional; presence is kept.
//
// Decoding never allocates: strings and opaque nested messages are views into the caller's
// bytes. Unknown fields, and known fields with an unexpected wire type, are skipped by wire
// type (as protobuf does) and counted. A repeated singular scalar keeps its last value; a
// repeated nested message merges, as protobuf specifies.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "cfear/navtech/messages.hpp"
#include "cfear/protobuf/wire.hpp"

namespace cfear::navtech {

struct RadarModel {
  std::optional<std::uint32_t> id;                // 1
  std::optional<std::string_view> name;           // 2, e.g. "CTS350-X"
  std::optional<std::string_view> unique_id;      // 3
  std::optional<float> range_in_metres;           // 4
  std::optional<std::string_view> profile_id;     // 5
};

struct SoftwareVersions {
  std::optional<std::string_view> os;                   // 1
  std::optional<std::string_view> firmware;             // 2
  std::optional<std::string_view> ui;                   // 3
  std::optional<std::string_view> onboard_os;           // 4
  std::optional<std::string_view> onboard_firmware;     // 5
  std::optional<std::string_view> radar_fpga;           // 6
  std::optional<std::string_view> analogue_board_fpga;  // 7
  std::optional<std::string_view> digital_board_fpga;   // 8
};

// radarfeatures flags (field 11).
inline constexpr std::uint32_t kFeatureAutoTune = 1;
inline constexpr std::uint32_t kFeatureSecondaryProcessing = 2;
inline constexpr std::uint32_t kFeatureNonContouredData = 4;

struct ConfigurationData {
  std::optional<RadarModel> model;                          // 1
  std::optional<std::string_view> mac_address;              // 2
  std::optional<SoftwareVersions> software_versions;        // 3
  std::optional<std::span<const std::uint8_t>> nvram_contents;  // 4, kept opaque
  std::optional<float> range_resolution_hz;                 // 5
  std::optional<std::string_view> module_serial_number;     // 6
  std::optional<std::int32_t> auto_tune_value;              // 7
  std::optional<std::string_view> radar_unique_id;          // 8
  std::optional<std::int32_t> data_width;                   // 9, bits per bin: 8 or 16
  std::optional<float> range_resolution_metres;             // 10, the exact bin size
  std::optional<std::uint32_t> radar_features;              // 11, kFeature* flags (OR of repeats)
  std::optional<std::int32_t> staring_mode;                 // 12
  std::optional<std::string_view> onboard_mac_address;      // 13
  std::uint32_t skipped_fields = 0;  // unknown or mistyped fields, all levels
};

// Decodes `bytes` into `out` (which should start default-constructed; decoding again merges).
protobuf::Error decode_configuration_data(std::span<const std::uint8_t> bytes,
                                          ConfigurationData& out) noexcept;

// Serialises every present field in field-number order. Returns the bytes written, or 0 when
// `out` is too small. configuration_data_size() gives the size needed.
std::size_t encode_configuration_data(std::span<std::uint8_t> out, const ConfigurationData& data) noexcept;
std::size_t configuration_data_size(const ConfigurationData& data) noexcept;

// ---- the bin size a client should use ---------------------------------------------------------
// The fixed bytes carry bin_size in 0.1 mm; the protobuf's rangeresolutionmetres is exact.
enum class BinSizeSource : std::uint8_t { FixedBytes, Protobuf };
const char* to_string(BinSizeSource source) noexcept;

struct BinSize {
  double metres = 0.0;
  BinSizeSource source = BinSizeSource::FixedBytes;
  // True when the protobuf's value does not round to the fixed bytes' bin_size (beyond the
  // 0.05 mm rounding plus float error): the protobuf wins, and a client should warn.
  bool disagrees = false;
};

// The protobuf's rangeresolutionmetres when present, finite and > 0; else the fixed bytes.
// When the protobuf's float is the float nearest to bin_size * 1e-4 (they say the same), the
// value is bin_size * 1e-4 in double precision; the source is still Protobuf.
BinSize resolve_bin_size(const Configuration& fixed, const ConfigurationData* data) noexcept;

// ---- one configuration message, read in full --------------------------------------------------
struct ConfigurationReading {
  ConfigurationData data;           // valid when has_protobuf
  bool has_protobuf = false;        // protobuf bytes present and decoded
  protobuf::Error protobuf_error = protobuf::Error::None;  // bytes present but undecodable
  BinSize bin_size;                 // what a client should use (resolve_bin_size)
};
// Decodes the trailing protobuf of `fixed` (if any) and resolves the bin size. An undecodable
// protobuf is reported in protobuf_error and ignored (fixed bytes only).
ConfigurationReading read_configuration(const Configuration& fixed) noexcept;

// One line for a log: "model CIR204-H (id 3), serial SN42, unique id U1, firmware 1.2.3,
// 8-bit data, range 200.0 m". Fields the radar did not send are left out; strings are cut to
// 32 characters and non-printable bytes shown as '?'. Returns the length written (< out.size()).
std::size_t describe_radar(const ConfigurationData& data, std::span<char> out) noexcept;

}  // namespace cfear::navtech
