// libFuzzer target: the Navtech stream decoder, fed the input in chunks chosen by the input.
// Oracles: no crash / UB / allocation; chunked decoding equals whole-input decoding; every
// returned view lies inside its message; accepted messages re-encode to their own bytes.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <span>

#include "alloc_guard.hpp"
#include "cfear/navtech/encode.hpp"
#include "cfear/navtech/stream_decoder.hpp"

using namespace cfear::navtech;

namespace {
StreamDecoder::Limits limits_for(bool server) {
  StreamDecoder::Limits l = server ? StreamDecoder::Limits::server() : StreamDecoder::Limits::client();
  l.max_payload_bytes = 4096;
  l.max_bins = 1024;
  l.read_slack = 64;
  return l;
}

void require(bool ok, const char* what) {
  if (!ok) {
    [[maybe_unused]] const auto n = std::fprintf(stderr, "navtech fuzz oracle failed: %s\n", what);
    std::abort();
  }
}

// FNV-1a over what a consumer sees, so two decoders can be compared without storing results.
struct Digest {
  std::uint64_t h = 1469598103934665603ULL;
  void add(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) h = (h ^ ((v >> (8 * i)) & 0xFF)) * 1099511628211ULL;
  }
  void add(std::span<const std::uint8_t> bytes) {
    for (std::uint8_t b : bytes) h = (h ^ b) * 1099511628211ULL;
  }
};

std::array<std::uint8_t, kHeaderSize + 8192> g_scratch;

void check_and_digest(const StreamDecoder& dec, const StreamDecoder::Result& r, Digest& d) {
  d.add(static_cast<std::uint64_t>(r.status));
  d.add(static_cast<std::uint64_t>(r.error));
  d.add(r.message.header.type);
  d.add(r.message.payload);
  if (r.status != StreamDecoder::Status::Message) return;
  const Header& h = r.message.header;
  const auto& lim = dec.limits();
  require(h.version >= lim.min_version && h.version <= lim.max_version, "version accepted");
  require(r.message.payload.size() == h.payload_length, "payload length");
  require(h.payload_length <= lim.max_payload_bytes, "payload limit");
  const auto* p0 = r.message.payload.data();
  const auto* p1 = p0 + r.message.payload.size();
  if (h.type == 30 || h.type == 31) {
    const FftData& f = r.message.fft;
    require(f.fft_data_offset >= kFftHeaderSize, "fft offset");
    require(f.bin_count() <= lim.max_bins, "bin capacity");
    require(f.bins.data() >= p0 && f.bins.data() + f.bins.size() <= p1, "bins inside payload");
    for (std::size_t i = 0; i < f.bin_count(); ++i) d.add(f.bin(i));
    if (f.fft_data_offset == kFftHeaderSize && h.version == kProtocolVersion) {
      const std::size_t n = encode_fft_data(g_scratch, f);
      require(n == h.message_size(), "fft re-encode size");
      require(std::memcmp(g_scratch.data() + kHeaderSize, p0, h.payload_length) == 0, "fft re-encode bytes");
    }
  } else if (h.type == 10) {
    const Configuration& c = r.message.configuration;
    require(configuration_problem(c, lim.max_bins) == nullptr, "configuration accepted");
    require(c.protobuf.data() + c.protobuf.size() == p1, "protobuf at the end");
    if (h.version == kProtocolVersion) {
      const std::size_t n = encode_configuration(g_scratch, c);
      require(n == h.message_size(), "config re-encode size");
      // Floats round-trip bit-exactly except NaN payloads, which configuration_problem rejects.
      require(std::memcmp(g_scratch.data() + kHeaderSize, p0, h.payload_length) == 0, "config re-encode bytes");
    }
  }
}

// Feeds `data` in chunks of sizes from `pattern`; returns the digest of everything decoded.
std::uint64_t run(StreamDecoder& dec, std::span<const std::uint8_t> data,
                  std::span<const std::uint8_t> pattern) {
  Digest d;
  std::size_t k = 0;
  while (!data.empty()) {
    const std::size_t want = pattern.empty() ? data.size() : 1 + pattern[k++ % pattern.size()] * 4U;
    auto chunk = data.first(want < data.size() ? want : data.size());
    data = data.subspan(chunk.size());
    while (!chunk.empty()) {
      const auto before = chunk.size();
      chunk = dec.feed(chunk);
      for (auto r = dec.next(); r.status != StreamDecoder::Status::NeedMore; r = dec.next()) {
        check_and_digest(dec, r, d);
      }
      require(chunk.size() < before || chunk.empty(), "feed makes progress after draining");
    }
  }
  const auto& s = dec.stats();
  std::uint64_t errors = 0;
  for (auto e : s.errors) errors += e;
  require(errors == s.rejected, "error counters add up");
  require(s.bytes_skipped <= s.bytes_in, "skipped <= fed");
  return d.h;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cfear::fuzz::install_alloc_hook();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static StreamDecoder client_chunked(limits_for(false)), client_whole(limits_for(false));
  static StreamDecoder server_chunked(limits_for(true)), server_whole(limits_for(true));
  if (size < 2) return 0;
  // Byte 0: decoder role and pattern length; then the chunk-size pattern; then the stream.
  const bool server = (data[0] & 0x80) != 0;
  const std::size_t pattern_len = std::min<std::size_t>(data[0] & 0x0F, size - 1);
  const std::span<const std::uint8_t> pattern(data + 1, pattern_len);
  const std::span<const std::uint8_t> stream(data + 1 + pattern_len, size - 1 - pattern_len);
  StreamDecoder& chunked = server ? server_chunked : client_chunked;
  StreamDecoder& whole = server ? server_whole : client_whole;
  chunked.reset();
  whole.reset();
  cfear::fuzz::AllocGuard guard;
  const std::uint64_t a = run(chunked, stream, pattern);
  const std::uint64_t b = run(whole, stream, {});
  require(a == b, "chunked decoding equals whole-input decoding");
  return 0;
}
