#include "cfear/navtech/configuration_data.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pb_fields.hpp"

namespace cfear::navtech {

using protobuf::Error;
using protobuf::Field;
using protobuf::Reader;
using protobuf::WireType;
using protobuf::Writer;

namespace {

Error decode_model(std::span<const std::uint8_t> bytes, RadarModel& m, std::uint32_t& skipped) {
  return protobuf::for_each_field(bytes, skipped, [&m](const Field& f) {
    switch (f.number) {
      case 1: return pb::set(f, m.id);
      case 2: return pb::set(f, m.name);
      case 3: return pb::set(f, m.unique_id);
      case 4: return pb::set(f, m.range_in_metres);
      case 5: return pb::set(f, m.profile_id);
      default: return false;
    }
  });
}

Error decode_versions(std::span<const std::uint8_t> bytes, SoftwareVersions& v, std::uint32_t& skipped) {
  return protobuf::for_each_field(bytes, skipped, [&v](const Field& f) {
    switch (f.number) {
      case 1: return pb::set(f, v.os);
      case 2: return pb::set(f, v.firmware);
      case 3: return pb::set(f, v.ui);
      case 4: return pb::set(f, v.onboard_os);
      case 5: return pb::set(f, v.onboard_firmware);
      case 6: return pb::set(f, v.radar_fpga);
      case 7: return pb::set(f, v.analogue_board_fpga);
      case 8: return pb::set(f, v.digital_board_fpga);
      default: return false;
    }
  });
}

// radarfeatures: a flag set. Accepts one varint, repeats (OR-ed) and the packed form.
bool merge_features(const Field& f, std::optional<std::uint32_t>& flags, Error& error) {
  if (f.wire == WireType::Varint) {
    flags = flags.value_or(0) | f.as_uint32();
    return true;
  }
  if (f.wire != WireType::LengthDelimited) return false;
  auto rest = f.bytes;
  std::uint32_t acc = flags.value_or(0);
  while (!rest.empty()) {
    std::uint64_t v = 0;
    const std::size_t n = protobuf::read_varint(rest, v);
    if (n == 0) {
      error = Error::TruncatedVarint;
      return true;
    }
    if (n > protobuf::kMaxVarintSize) {
      error = Error::VarintOverflow;
      return true;
    }
    acc |= static_cast<std::uint32_t>(v);
    rest = rest.subspan(n);
  }
  flags = acc;
  return true;
}

void encode_body(Writer& w, const ConfigurationData& d) {
  if (d.model) {
    const RadarModel& m = *d.model;
    w.field_message(1, [&m](Writer& b) {
      pb::put(b, 1, m.id);
      pb::put(b, 2, m.name);
      pb::put(b, 3, m.unique_id);
      pb::put(b, 4, m.range_in_metres);
      pb::put(b, 5, m.profile_id);
    });
  }
  pb::put(w, 2, d.mac_address);
  if (d.software_versions) {
    const SoftwareVersions& v = *d.software_versions;
    w.field_message(3, [&v](Writer& b) {
      pb::put(b, 1, v.os);
      pb::put(b, 2, v.firmware);
      pb::put(b, 3, v.ui);
      pb::put(b, 4, v.onboard_os);
      pb::put(b, 5, v.onboard_firmware);
      pb::put(b, 6, v.radar_fpga);
      pb::put(b, 7, v.analogue_board_fpga);
      pb::put(b, 8, v.digital_board_fpga);
    });
  }
  pb::put(w, 4, d.nvram_contents);
  pb::put(w, 5, d.range_resolution_hz);
  pb::put(w, 6, d.module_serial_number);
  pb::put(w, 7, d.auto_tune_value);
  pb::put(w, 8, d.radar_unique_id);
  pb::put(w, 9, d.data_width);
  pb::put(w, 10, d.range_resolution_metres);
  pb::put(w, 11, d.radar_features);
  pb::put(w, 12, d.staring_mode);
  pb::put(w, 13, d.onboard_mac_address);
}

}  // namespace

Error decode_configuration_data(std::span<const std::uint8_t> bytes, ConfigurationData& d) noexcept {
  Reader r(bytes);
  Field f;
  while (!r.done()) {
    if (const Error e = r.next(f); e != Error::None) return e;
    bool ok = true;
    Error nested = Error::None;
    bool skipped = false;
    switch (f.number) {
      case 1:
        nested = pb::set_nested(f, d.model, skipped, [&d](auto b, RadarModel& m) {
          return decode_model(b, m, d.skipped_fields);
        });
        break;
      case 2: ok = pb::set(f, d.mac_address); break;
      case 3:
        nested = pb::set_nested(f, d.software_versions, skipped, [&d](auto b, SoftwareVersions& v) {
          return decode_versions(b, v, d.skipped_fields);
        });
        break;
      case 4: ok = pb::set(f, d.nvram_contents); break;
      case 5: ok = pb::set(f, d.range_resolution_hz); break;
      case 6: ok = pb::set(f, d.module_serial_number); break;
      case 7: ok = pb::set(f, d.auto_tune_value); break;
      case 8: ok = pb::set(f, d.radar_unique_id); break;
      case 9: ok = pb::set(f, d.data_width); break;
      case 10: ok = pb::set(f, d.range_resolution_metres); break;
      case 11: ok = merge_features(f, d.radar_features, nested); break;
      case 12: ok = pb::set(f, d.staring_mode); break;
      case 13: ok = pb::set(f, d.onboard_mac_address); break;
      default: ok = false; break;
    }
    if (nested != Error::None) return nested;
    if (!ok || skipped) ++d.skipped_fields;
  }
  return Error::None;
}

std::size_t configuration_data_size(const ConfigurationData& data) noexcept {
  Writer counter;
  encode_body(counter, data);
  return counter.size();
}

std::size_t encode_configuration_data(std::span<std::uint8_t> out, const ConfigurationData& data) noexcept {
  return pb::write_into(out, [&data](Writer& w) { encode_body(w, data); });
}

const char* to_string(BinSizeSource source) noexcept {
  switch (source) {
    case BinSizeSource::FixedBytes: return "fixed bytes bin_size, 0.1 mm steps";
    case BinSizeSource::Protobuf: return "protobuf rangeresolutionmetres";
  }
  return "unknown";
}

BinSize resolve_bin_size(const Configuration& fixed, const ConfigurationData* data) noexcept {
  BinSize out;
  out.metres = fixed.range_resolution_m();
  if (data == nullptr || !data->range_resolution_metres) return out;
  const float pb = *data->range_resolution_metres;
  if (!std::isfinite(pb) || !(pb > 0.0F)) return out;
  const double exact = static_cast<double>(pb);
  // bin_size is the exact value rounded to 0.1 mm: they agree within half a step. The float
  // carries ~7 significant digits; 1e-3 of a step covers its error at any sane bin size.
  constexpr double kStep = 1e-4;
  out.disagrees = std::abs(exact - out.metres) > 0.5 * kStep * (1.0 + 1e-3);
  out.source = BinSizeSource::Protobuf;
  // A float cannot hold 0.0438 exactly: when the protobuf's value is the float nearest to the
  // fixed bytes' one, both say the same and the fixed bytes' double is the better reading (so
  // a radar that sends both agrees with one that sends only the fixed bytes, to the last bit).
  if (static_cast<float>(out.metres) != pb) out.metres = exact;
  return out;
}

ConfigurationReading read_configuration(const Configuration& fixed) noexcept {
  ConfigurationReading r;
  if (!fixed.protobuf.empty()) {
    r.protobuf_error = decode_configuration_data(fixed.protobuf, r.data);
    r.has_protobuf = r.protobuf_error == Error::None;
    if (!r.has_protobuf) r.data = ConfigurationData{};
  }
  r.bin_size = resolve_bin_size(fixed, r.has_protobuf ? &r.data : nullptr);
  return r;
}

namespace {
// Appends to a fixed buffer, always NUL-terminated; drops what does not fit.
struct Line {
  std::span<char> out;
  std::size_t n = 0;
  void put(char c) {
    if (n + 1 < out.size()) out[n++] = c;
  }
  void text(std::string_view s, std::size_t max = 32) {
    for (std::size_t i = 0; i < s.size() && i < max; ++i) {
      const auto c = static_cast<unsigned char>(s[i]);
      put(c >= 0x20 && c < 0x7F ? static_cast<char>(c) : '?');
    }
  }
  void sep() {
    if (n > 0) text(", ");
  }
};
}  // namespace

std::size_t describe_radar(const ConfigurationData& d, std::span<char> out) noexcept {
  if (out.empty()) return 0;
  Line line{out};
  if (d.model && d.model->name) {
    line.text("model ");
    line.text(*d.model->name);
    if (d.model->id) {
      char id[24];
      std::snprintf(id, sizeof id, " (id %u)", *d.model->id);
      line.text(id);
    }
  } else {
    line.text("model not given");
  }
  if (d.module_serial_number) {
    line.sep();
    line.text("serial ");
    line.text(*d.module_serial_number);
  }
  const std::optional<std::string_view> unique =
      d.radar_unique_id ? d.radar_unique_id : (d.model ? d.model->unique_id : std::nullopt);
  if (unique) {
    line.sep();
    line.text("unique id ");
    line.text(*unique);
  }
  if (d.software_versions && d.software_versions->firmware) {
    line.sep();
    line.text("firmware ");
    line.text(*d.software_versions->firmware);
  }
  if (d.data_width) {
    line.sep();
    char width[24];
    std::snprintf(width, sizeof width, "%d-bit data", *d.data_width);
    line.text(width);
  }
  if (d.model && d.model->range_in_metres) {
    line.sep();
    char range[40];
    std::snprintf(range, sizeof range, "range %.1f m", static_cast<double>(*d.model->range_in_metres));
    line.text(range);
  }
  out[line.n] = '\0';
  return line.n;
}

}  // namespace cfear::navtech
