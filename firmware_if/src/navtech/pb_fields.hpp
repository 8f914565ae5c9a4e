#pragma once
// Typed field setters shared by the hand-written protobuf decoders: each stores a field's value
// when its wire type is the declared one and reports false (skip and count) otherwise.
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "cfear/protobuf/wire.hpp"

namespace cfear::navtech::pb {

using protobuf::Field;
using protobuf::WireType;

inline bool set(const Field& f, std::optional<float>& v) {
  if (f.wire != WireType::Fixed32) return false;
  v = f.as_float();
  return true;
}
inline bool set(const Field& f, std::optional<std::int32_t>& v) {
  if (f.wire != WireType::Varint) return false;
  v = f.as_int32();
  return true;
}
inline bool set(const Field& f, std::optional<std::uint32_t>& v) {
  if (f.wire != WireType::Varint) return false;
  v = f.as_uint32();
  return true;
}
inline bool set(const Field& f, std::optional<std::uint64_t>& v) {
  if (f.wire != WireType::Varint) return false;
  v = f.varint;
  return true;
}
inline bool set(const Field& f, std::optional<bool>& v) {
  if (f.wire != WireType::Varint) return false;
  v = f.as_bool();
  return true;
}
inline bool set(const Field& f, std::optional<std::string_view>& v) {
  if (f.wire != WireType::LengthDelimited) return false;
  v = f.as_string();
  return true;
}
inline bool set(const Field& f, std::optional<std::span<const std::uint8_t>>& v) {
  if (f.wire != WireType::LengthDelimited) return false;
  v = f.bytes;
  return true;
}

// Decodes a nested message into `v` (merging when already present) with `decode_body`.
template <typename T, typename Decode>
protobuf::Error set_nested(const Field& f, std::optional<T>& v, bool& skipped, Decode&& decode_body) {
  if (f.wire != WireType::LengthDelimited) {
    skipped = true;
    return protobuf::Error::None;
  }
  if (!v) v.emplace();
  return decode_body(f.bytes, *v);
}

// Writers for optional fields: absent fields are not written.
inline void put(protobuf::Writer& w, std::uint32_t n, const std::optional<float>& v) {
  if (v) w.field_float(n, *v);
}
inline void put(protobuf::Writer& w, std::uint32_t n, const std::optional<std::int32_t>& v) {
  if (v) w.field_int32(n, *v);
}
inline void put(protobuf::Writer& w, std::uint32_t n, const std::optional<std::uint32_t>& v) {
  if (v) w.field_varint(n, *v);
}
inline void put(protobuf::Writer& w, std::uint32_t n, const std::optional<std::uint64_t>& v) {
  if (v) w.field_varint(n, *v);
}
inline void put(protobuf::Writer& w, std::uint32_t n, const std::optional<bool>& v) {
  if (v) w.field_bool(n, *v);
}
inline void put(protobuf::Writer& w, std::uint32_t n, const std::optional<std::string_view>& v) {
  if (v) w.field_string(n, *v);
}
inline void put(protobuf::Writer& w, std::uint32_t n, const std::optional<std::span<const std::uint8_t>>& v) {
  if (v) w.field_bytes(n, *v);
}

// Runs an encoder into `out`: returns its size, or 0 when it does not fit.
template <typename Encode>
std::size_t write_into(std::span<std::uint8_t> out, Encode&& encode) {
  protobuf::Writer counter;
  encode(counter);
  if (counter.size() > out.size()) return 0;
  protobuf::Writer w(out);
  encode(w);
  return w.size();
}

}  // namespace cfear::navtech::pb
