#include "cfear/protobuf/wire.hpp"

#include <cstring>

namespace cfear::protobuf {

const char* to_string(Error error) noexcept {
  switch (error) {
    case Error::None: return "none";
    case Error::TruncatedKey: return "protobuf ends inside a field key";
    case Error::TruncatedVarint: return "protobuf ends inside a varint";
    case Error::VarintOverflow: return "protobuf varint over 64 bits";
    case Error::TruncatedFixed: return "protobuf ends inside a 32/64-bit value";
    case Error::TruncatedLength: return "protobuf ends inside a length prefix";
    case Error::LengthBeyondEnd: return "protobuf length-delimited field runs past the end";
    case Error::BadWireType: return "protobuf wire type not 0, 1, 2 or 5";
    case Error::BadFieldNumber: return "protobuf field number 0 or over 2^29-1";
  }
  return "unknown protobuf error";
}

float Field::as_float() const noexcept {
  float f = 0.0F;
  static_assert(sizeof(f) == sizeof(fixed32));
  std::memcpy(&f, &fixed32, sizeof(f));
  return f;
}

double Field::as_double() const noexcept {
  double d = 0.0;
  static_assert(sizeof(d) == sizeof(fixed64));
  std::memcpy(&d, &fixed64, sizeof(d));
  return d;
}

std::size_t read_varint(std::span<const std::uint8_t> bytes, std::uint64_t& value) noexcept {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < kMaxVarintSize; ++i) {
    if (i == bytes.size()) return 0;
    const std::uint8_t b = bytes[i];
    // The tenth byte may only carry bit 63.
    if (i == kMaxVarintSize - 1 && b > 1) return kMaxVarintSize + 1;
    v |= static_cast<std::uint64_t>(b & 0x7F) << (7 * i);
    if ((b & 0x80) == 0) {
      value = v;
      return i + 1;
    }
  }
  return kMaxVarintSize + 1;
}

namespace {
std::uint64_t load_le(const std::uint8_t* p, std::size_t n) noexcept {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}
}  // namespace

Error Reader::next(Field& out) noexcept {
  const auto fail = [this](Error e) {
    rest_ = {};
    return e;
  };
  std::uint64_t key = 0;
  std::size_t n = read_varint(rest_, key);
  if (n == 0) return fail(Error::TruncatedKey);
  if (n > kMaxVarintSize) return fail(Error::VarintOverflow);
  rest_ = rest_.subspan(n);
  const std::uint64_t number = key >> 3;
  if (number == 0 || number > kMaxFieldNumber) return fail(Error::BadFieldNumber);
  out.number = static_cast<std::uint32_t>(number);
  switch (key & 7) {
    case 0:
      out.wire = WireType::Varint;
      n = read_varint(rest_, out.varint);
      if (n == 0) return fail(Error::TruncatedVarint);
      if (n > kMaxVarintSize) return fail(Error::VarintOverflow);
      rest_ = rest_.subspan(n);
      return Error::None;
    case 1:
      out.wire = WireType::Fixed64;
      if (rest_.size() < 8) return fail(Error::TruncatedFixed);
      out.fixed64 = load_le(rest_.data(), 8);
      rest_ = rest_.subspan(8);
      return Error::None;
    case 2: {
      out.wire = WireType::LengthDelimited;
      std::uint64_t length = 0;
      n = read_varint(rest_, length);
      if (n == 0) return fail(Error::TruncatedLength);
      if (n > kMaxVarintSize) return fail(Error::VarintOverflow);
      rest_ = rest_.subspan(n);
      if (length > rest_.size()) return fail(Error::LengthBeyondEnd);
      out.bytes = rest_.first(static_cast<std::size_t>(length));
      rest_ = rest_.subspan(static_cast<std::size_t>(length));
      return Error::None;
    }
    case 5:
      out.wire = WireType::Fixed32;
      if (rest_.size() < 4) return fail(Error::TruncatedFixed);
      out.fixed32 = static_cast<std::uint32_t>(load_le(rest_.data(), 4));
      rest_ = rest_.subspan(4);
      return Error::None;
    default:
      return fail(Error::BadWireType);
  }
}

void Writer::varint(std::uint64_t v) noexcept {
  while (v >= 0x80) {
    put(static_cast<std::uint8_t>(v | 0x80));
    v >>= 7;
  }
  put(static_cast<std::uint8_t>(v));
}

void Writer::field_fixed32(std::uint32_t field, std::uint32_t v) noexcept {
  key(field, WireType::Fixed32);
  for (int i = 0; i < 4; ++i) put(static_cast<std::uint8_t>(v >> (8 * i)));
}

void Writer::field_fixed64(std::uint32_t field, std::uint64_t v) noexcept {
  key(field, WireType::Fixed64);
  for (int i = 0; i < 8; ++i) put(static_cast<std::uint8_t>(v >> (8 * i)));
}

void Writer::field_float(std::uint32_t field, float v) noexcept {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &v, sizeof(bits));
  field_fixed32(field, bits);
}

void Writer::field_bytes(std::uint32_t field, std::span<const std::uint8_t> bytes) noexcept {
  key(field, WireType::LengthDelimited);
  varint(bytes.size());
  for (std::uint8_t b : bytes) put(b);
}

}  // namespace cfear::protobuf
