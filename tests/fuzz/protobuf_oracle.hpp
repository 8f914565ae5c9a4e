#pragma once
// Shared oracle of the protobuf decoder fuzz targets: decoding any input never crashes or
// allocates; every view lies inside the input; and what the decoder accepts has a canonical form:
// encode(decode(x)) decodes again and re-encodes to the same bytes.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <span>
#include <string_view>

#include "alloc_guard.hpp"
#include "cfear/protobuf/wire.hpp"

namespace cfear::fuzz {

inline void pb_require(bool ok, const char* what) {
  if (!ok) {
    [[maybe_unused]] const auto n = std::fprintf(stderr, "protobuf fuzz oracle failed: %s\n", what);
    std::abort();
  }
}

struct Within {
  std::span<const std::uint8_t> input;
  void operator()(std::string_view v) const {
    const auto* p = reinterpret_cast<const std::uint8_t*>(v.data());
    pb_require(v.empty() || (p >= input.data() && p + v.size() <= input.data() + input.size()),
               "string view inside the input");
  }
  void operator()(std::span<const std::uint8_t> v) const {
    pb_require(v.empty() || (v.data() >= input.data() && v.data() + v.size() <= input.data() + input.size()),
               "bytes view inside the input");
  }
  template <typename T>
  void operator()(const std::optional<T>& v) const {
    if (v) (*this)(*v);
  }
};

// Inputs are capped so that the re-encoding (negative int32s grow to 10 bytes) fits the buffer.
inline constexpr std::size_t kMaxPbInput = 8192;

// Message: the decoded struct; decode(bytes, Message&) -> Error; encode(span, const Message&)
// -> size (0 when too small); views(const Message&, Within) checks the views.
template <typename Message, typename Decode, typename Encode, typename Views>
void check_protobuf_decoder(std::span<const std::uint8_t> input, Decode decode, Encode encode, Views views) {
  if (input.size() > kMaxPbInput) return;
  static std::array<std::uint8_t, kMaxPbInput * 11> first;
  static std::array<std::uint8_t, kMaxPbInput * 11> second;
  Message m;
  protobuf::Error e;
  {
    AllocGuard guard;
    e = decode(input, m);
  }
  if (e != protobuf::Error::None) {
    pb_require(protobuf::to_string(e) != nullptr, "error has a name");
    return;
  }
  views(m, Within{input});
  const std::size_t n1 = encode(std::span<std::uint8_t>(first), m);
  Message again;
  {
    AllocGuard guard;
    pb_require(decode(std::span<const std::uint8_t>(first.data(), n1), again) == protobuf::Error::None,
               "canonical form decodes");
  }
  pb_require(again.skipped_fields == 0, "canonical form has no unknown fields");
  const std::size_t n2 = encode(std::span<std::uint8_t>(second), again);
  pb_require(n1 == n2 && std::memcmp(first.data(), second.data(), n1) == 0, "canonical form is stable");
}

}  // namespace cfear::fuzz
