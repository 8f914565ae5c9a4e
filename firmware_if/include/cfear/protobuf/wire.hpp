#pragma once
// Protobuf wire format (proto2/proto3 encoding), just enough to read and write the few Navtech
// messages by hand: varint, 64-bit, length-delimited and 32-bit fields. Groups (wire types 3
// and 4) are not used by any Navtech message and are rejected.
//
// Reader: walks a message's fields in order; values and views point into the caller's bytes.
// No allocation, no exceptions. Writer: serialises into a caller-sized span; a Writer without a
// span only counts bytes (used to size nested messages before their length prefix).
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace cfear::protobuf {

enum class WireType : std::uint8_t { Varint = 0, Fixed64 = 1, LengthDelimited = 2, Fixed32 = 5 };

// Why a message was rejected. Each is a distinct, specific reason.
enum class Error : std::uint8_t {
  None = 0,
  TruncatedKey,      // the input ends inside a field key
  TruncatedVarint,   // the input ends inside a varint value
  VarintOverflow,    // a varint longer than 10 bytes or over 64 bits
  TruncatedFixed,    // the input ends inside a 32- or 64-bit value
  TruncatedLength,   // the input ends inside a length prefix
  LengthBeyondEnd,   // a length-delimited field runs past the end of its message
  BadWireType,       // wire type 3, 4, 6 or 7
  BadFieldNumber,    // field number 0 or above 2^29 - 1
};
const char* to_string(Error error) noexcept;

inline constexpr std::uint32_t kMaxFieldNumber = (1U << 29) - 1;
inline constexpr std::size_t kMaxVarintSize = 10;

// One decoded field. Exactly one of varint / fixed32 / fixed64 / bytes is meaningful,
// chosen by `wire`.
struct Field {
  std::uint32_t number = 0;
  WireType wire = WireType::Varint;
  std::uint64_t varint = 0;
  std::uint32_t fixed32 = 0;
  std::uint64_t fixed64 = 0;
  std::span<const std::uint8_t> bytes;  // LengthDelimited: the payload, inside the input

  // Typed views of the value (the caller has checked `wire`).
  float as_float() const noexcept;
  double as_double() const noexcept;
  // int32 travels sign-extended to 64 bits; the low 32 bits are the value.
  std::int32_t as_int32() const noexcept { return static_cast<std::int32_t>(static_cast<std::uint32_t>(varint)); }
  std::uint32_t as_uint32() const noexcept { return static_cast<std::uint32_t>(varint); }
  bool as_bool() const noexcept { return varint != 0; }
  std::string_view as_string() const noexcept {
    return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
  }
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> message) noexcept : rest_(message) {}
  bool done() const noexcept { return rest_.empty(); }
  // Decodes the next field into `out` (precondition: !done()). On an error the reader stops
  // (done() becomes true) and `out` is unspecified.
  Error next(Field& out) noexcept;

 private:
  std::span<const std::uint8_t> rest_;
};

// Walks the fields of one message: `on_field(const Field&)` returns whether it took the field
// (false: unknown or of the wrong wire type, counted in `skipped`). Stops at the first
// wire-format error and returns it.
template <typename OnField>
Error for_each_field(std::span<const std::uint8_t> message, std::uint32_t& skipped, OnField&& on_field) noexcept {
  Reader r(message);
  Field f;
  while (!r.done()) {
    if (const Error e = r.next(f); e != Error::None) return e;
    if (!on_field(f)) ++skipped;
  }
  return Error::None;
}

// Reads one varint from the front of `bytes`; returns bytes consumed, 0 when truncated and
// kMaxVarintSize + 1 when it overflows 64 bits.
std::size_t read_varint(std::span<const std::uint8_t> bytes, std::uint64_t& value) noexcept;
constexpr std::size_t varint_size(std::uint64_t v) noexcept {
  std::size_t n = 1;
  while (v >= 0x80) {
    v >>= 7;
    ++n;
  }
  return n;
}

class Writer {
 public:
  Writer() noexcept = default;  // counting only
  explicit Writer(std::span<std::uint8_t> out) noexcept : out_(out), counting_(false) {}

  void varint(std::uint64_t v) noexcept;
  void key(std::uint32_t field, WireType wire) noexcept {
    varint((static_cast<std::uint64_t>(field) << 3) | static_cast<std::uint64_t>(wire));
  }
  void field_varint(std::uint32_t field, std::uint64_t v) noexcept {
    key(field, WireType::Varint);
    varint(v);
  }
  // Negative int32 values take 10 bytes (sign-extended), as protobuf encodes them.
  void field_int32(std::uint32_t field, std::int32_t v) noexcept {
    field_varint(field, static_cast<std::uint64_t>(static_cast<std::int64_t>(v)));
  }
  void field_bool(std::uint32_t field, bool v) noexcept { field_varint(field, v ? 1 : 0); }
  void field_fixed32(std::uint32_t field, std::uint32_t v) noexcept;
  void field_fixed64(std::uint32_t field, std::uint64_t v) noexcept;
  void field_float(std::uint32_t field, float v) noexcept;
  void field_bytes(std::uint32_t field, std::span<const std::uint8_t> bytes) noexcept;
  void field_string(std::uint32_t field, std::string_view s) noexcept {
    field_bytes(field, {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()});
  }
  // A nested message: `body(Writer&)` writes its fields. It runs twice, once counting (for the
  // length prefix) and once writing.
  template <typename Body>
  void field_message(std::uint32_t field, Body&& body) noexcept {
    Writer counter;
    body(counter);
    key(field, WireType::LengthDelimited);
    varint(counter.size());
    body(*this);
  }

  std::size_t size() const noexcept { return pos_; }
  // True when every byte fitted (always true for a counting writer).
  bool ok() const noexcept { return counting_ || pos_ <= out_.size(); }

 private:
  void put(std::uint8_t b) noexcept {
    if (!counting_ && pos_ < out_.size()) out_[pos_] = b;
    ++pos_;
  }
  std::span<std::uint8_t> out_;
  std::size_t pos_ = 0;
  bool counting_ = true;
};

}  // namespace cfear::protobuf
