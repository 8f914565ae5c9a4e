// The streaming Colossus decoder: arbitrary chunking, resync, every rejection, no allocation.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "cfear/navtech/encode.hpp"
#include "cfear/navtech/stream_decoder.hpp"
#include "golden.hpp"

using namespace cfear::navtech;
namespace golden = cfear::test::golden;
using Bytes = std::vector<std::uint8_t>;

namespace {
// What a test remembers of a decoded item (views die with the next call).
struct Item {
  StreamDecoder::Status status;
  DecodeError error;
  std::uint8_t type;
  Bytes payload;
  std::uint16_t sweep = 0;
  std::size_t bins = 0;
  friend bool operator==(const Item&, const Item&) = default;
};

void drain(StreamDecoder& dec, std::vector<Item>& out) {
  while (true) {
    const auto r = dec.next();
    if (r.status == StreamDecoder::Status::NeedMore) return;
    Item it{r.status, r.error, r.message.header.type,
            Bytes(r.message.payload.begin(), r.message.payload.end())};
    if (r.status == StreamDecoder::Status::Message) {
      it.sweep = r.message.fft.sweep_counter;
      it.bins = r.message.fft.bin_count();
    }
    out.push_back(std::move(it));
  }
}

// Feeds `stream` in chunks chosen by `next_size` and returns everything decoded.
template <typename NextSize>
std::vector<Item> decode_chunked(StreamDecoder& dec, std::span<const std::uint8_t> stream,
                                 NextSize next_size) {
  std::vector<Item> items;
  while (!stream.empty()) {
    auto chunk = stream.first(std::min(stream.size(), next_size()));
    stream = stream.subspan(chunk.size());
    while (!chunk.empty()) {
      chunk = dec.feed(chunk);
      drain(dec, items);
    }
  }
  drain(dec, items);
  return items;
}

std::vector<Item> decode_all(std::span<const std::uint8_t> stream,
                             StreamDecoder::Limits limits = StreamDecoder::Limits::client()) {
  StreamDecoder dec(limits);
  return decode_chunked(dec, stream, [&] { return stream.size(); });
}

void append(Bytes& s, std::span<const std::uint8_t> m) { s.insert(s.end(), m.begin(), m.end()); }

Bytes fft_message(std::uint16_t sweep, std::size_t bins, BinDepth depth = BinDepth::Bits8) {
  Bytes bin_bytes(bins * static_cast<std::size_t>(depth));
  for (std::size_t i = 0; i < bin_bytes.size(); ++i) bin_bytes[i] = static_cast<std::uint8_t>(i * 7 + sweep);
  FftData f;
  f.sweep_counter = sweep;
  f.azimuth = static_cast<std::uint16_t>(sweep * 14U % 5600U);
  f.ntp_seconds = 1700000000U + sweep;
  f.ntp_split_seconds = 1000U * sweep;
  f.depth = depth;
  f.bins = bin_bytes;
  Bytes out(fft_message_size(bins, depth));
  REQUIRE(encode_fft_data(out, f) == out.size());
  return out;
}

Bytes header_only(std::uint8_t type, std::uint8_t version = 1) {
  Bytes out(kHeaderSize);
  encode_header(out, Header{version, type, 0});
  return out;
}

// A radar session: configuration, FFT packets (8 and 16 bit), keep-alives, an unknown type.
Bytes session_stream() {
  Bytes s;
  append(s, golden::kConfiguration);
  for (std::uint16_t i = 0; i < 6; ++i) {
    append(s, fft_message(i, 5 + i));
    if (i == 2) append(s, golden::kKeepAlive);
    if (i == 3) {
      Bytes unknown(kHeaderSize + 5, 0xEE);
      encode_header(unknown, Header{1, 77, 5});
      append(s, unknown);
    }
  }
  append(s, golden::kFft16);
  append(s, golden::kFft8);
  return s;
}
}  // namespace

TEST_CASE("a whole session decodes in one chunk, unknown types skipped by length") {
  const Bytes s = session_stream();
  StreamDecoder dec;
  const auto items = decode_chunked(dec, s, [&] { return s.size(); });
  REQUIRE(items.size() == 11);
  for (const Item& it : items) CHECK(it.status == StreamDecoder::Status::Message);
  CHECK(items[0].type == 10);
  CHECK(items[1].type == 30);
  CHECK(items[1].bins == 5);
  CHECK(items[4].type == 1);
  CHECK(items[6].type == 77);
  CHECK(items[6].payload == Bytes(5, 0xEE));
  CHECK(items[9].type == 31);
  CHECK(items[9].bins == 3);
  CHECK(items[10].sweep == 0x1234);
  CHECK(dec.stats().messages == 11);
  CHECK(dec.stats().unknown_types == 1);
  CHECK(dec.stats().bytes_skipped == 0);
  CHECK(dec.stats().bytes_in == s.size());
}

TEST_CASE("splitting the stream at every position gives the same messages") {
  const Bytes s = session_stream();
  const auto expected = decode_all(s);
  for (std::size_t cut = 0; cut <= s.size(); ++cut) {
    StreamDecoder dec;
    std::size_t call = 0;
    const auto items = decode_chunked(dec, s, [&] { return call++ == 0 ? cut : s.size(); });
    INFO("cut at " << cut);
    REQUIRE(items == expected);
  }
}

TEST_CASE("feeding one byte at a time and random chunks gives the same messages") {
  const Bytes s = session_stream();
  const auto expected = decode_all(s);
  StreamDecoder one;
  CHECK(decode_chunked(one, s, [] { return std::size_t{1}; }) == expected);

  std::mt19937 rng(42);
  std::uniform_int_distribution<std::size_t> size(1, 300);
  for (int round = 0; round < 50; ++round) {
    StreamDecoder dec;
    CHECK(decode_chunked(dec, s, [&] { return size(rng); }) == expected);
  }
}

TEST_CASE("receiving straight into write_area() with a tiny slack works and never allocates") {
  const Bytes s = session_stream();
  const auto expected = decode_all(s);
  StreamDecoder::Limits limits;
  limits.max_payload_bytes = 64;
  limits.read_slack = 1;  // forces compaction on nearly every write
  StreamDecoder dec(limits);
  std::vector<Item> items;
  items.reserve(64);
  std::size_t pos = 0;
  while (pos < s.size()) {
    auto area = dec.write_area();
    REQUIRE_FALSE(area.empty());
    const std::size_t n = std::min({area.size(), s.size() - pos, std::size_t{37}});
    std::copy_n(s.begin() + static_cast<std::ptrdiff_t>(pos), n, area.begin());
    dec.commit(n);
    pos += n;
    drain(dec, items);
  }
  CHECK(items == expected);
}

TEST_CASE("garbage before and between messages is skipped, counted, and resynced") {
  Bytes s = {0x01, 0x02, 0x00, 0x01, 0x03, 0x99};  // includes a false signature start
  append(s, golden::kKeepAlive);
  append(s, Bytes{0xFF, 0x00, 0x00});
  append(s, golden::kFft8);
  StreamDecoder dec;
  std::vector<Item> items;
  dec.feed(s);
  drain(dec, items);
  REQUIRE(items.size() == 2);
  CHECK(items[0].type == 1);
  CHECK(items[1].type == 30);
  CHECK(dec.stats().bytes_skipped == 9);
  CHECK(dec.stats().resyncs == 2);
}

TEST_CASE("a partial signature at the end of a chunk is kept, not skipped") {
  StreamDecoder dec;
  std::vector<Item> items;
  dec.feed(std::span<const std::uint8_t>(golden::kKeepAlive).first(10));
  drain(dec, items);
  CHECK(items.empty());
  CHECK(dec.stats().bytes_skipped == 0);
  CHECK(dec.buffered() == 10);
  dec.feed(std::span<const std::uint8_t>(golden::kKeepAlive).subspan(10));
  drain(dec, items);
  REQUIRE(items.size() == 1);
  CHECK(items[0].type == 1);
}

TEST_CASE("each rejection has its own code and counter, and decoding continues") {
  using S = StreamDecoder::Status;
  StreamDecoder::Limits limits;
  limits.max_payload_bytes = 100;
  limits.max_bins = 8;

  Bytes bad_version = header_only(1, 2);
  Bytes too_large(kHeaderSize);
  encode_header(too_large, Header{1, 30, 101});
  Bytes fft_short(kHeaderSize + 10, 0);
  encode_header(fft_short, Header{1, 30, 10});
  Bytes bad_offset = fft_message(7, 4);
  bad_offset[kHeaderSize + 1] = 50;
  Bytes odd16(fft_message(1, 2, BinDepth::Bits16));
  odd16.pop_back();
  odd16[21] = static_cast<std::uint8_t>(odd16[21] - 1);
  Bytes over_capacity = fft_message(9, 9);
  Bytes config_short(kHeaderSize + 19, 0);
  encode_header(config_short, Header{1, 10, 19});
  auto config_zero = golden::kConfiguration;
  config_zero[kHeaderSize + 6] = 0;  // encoder_size 0
  config_zero[kHeaderSize + 7] = 0;

  const std::pair<Bytes, DecodeError> cases[] = {
      {bad_version, DecodeError::BadVersion},
      {too_large, DecodeError::PayloadTooLarge},
      {fft_short, DecodeError::FftTooShort},
      {bad_offset, DecodeError::FftOffsetInconsistent},
      {odd16, DecodeError::FftOddLength},
      {over_capacity, DecodeError::FftBinsOverCapacity},
      {config_short, DecodeError::ConfigurationTooShort},
      {Bytes(config_zero.begin(), config_zero.end()), DecodeError::ConfigurationInvalid},
  };
  for (const auto& [message, error] : cases) {
    INFO(to_string(error));
    Bytes s = message;
    append(s, golden::kKeepAlive);
    StreamDecoder dec(limits);
    const auto items = decode_all(s, limits);
    REQUIRE(items.size() == 2);
    CHECK(items[0].status == S::Rejected);
    CHECK(items[0].error == error);
    CHECK(items[1].status == S::Message);
    CHECK(items[1].type == 1);

    decode_chunked(dec, s, [] { return std::size_t{3}; });
    CHECK(dec.stats().count(error) == 1);
    CHECK(dec.stats().rejected == 1);
    CHECK(dec.stats().messages == 1);
    if (error == DecodeError::PayloadTooLarge) {
      CHECK(dec.stats().bytes_skipped == kHeaderSize);  // the untrusted header
      CHECK(dec.stats().resyncs == 1);
    } else {
      CHECK(dec.stats().bytes_skipped == 0);
    }
  }
}

TEST_CASE("accepted versions are configurable: a server takes version 0 commands") {
  Bytes s = header_only(21, 0);
  append(s, header_only(20, 1));
  const auto client = decode_all(s, StreamDecoder::Limits::client());
  REQUIRE(client.size() == 2);
  CHECK(client[0].error == DecodeError::BadVersion);
  CHECK(client[1].status == StreamDecoder::Status::Message);
  const auto server = decode_all(s, StreamDecoder::Limits::server());
  REQUIRE(server.size() == 2);
  CHECK(server[0].status == StreamDecoder::Status::Message);
  CHECK(server[0].type == 21);
  CHECK(server[1].type == 20);
}

TEST_CASE("a full buffer refuses more bytes until messages are taken") {
  StreamDecoder::Limits limits;
  limits.max_payload_bytes = 0;
  limits.read_slack = 1;
  StreamDecoder dec(limits);  // capacity 23 bytes
  Bytes s;
  append(s, golden::kKeepAlive);
  append(s, golden::kKeepAlive);
  auto rest = dec.feed(s);
  CHECK(rest.size() == 2 * kHeaderSize - 23);
  CHECK(dec.write_area().empty());
  CHECK(dec.next().status == StreamDecoder::Status::Message);
  rest = dec.feed(rest);
  CHECK(rest.empty());
  CHECK(dec.next().status == StreamDecoder::Status::Message);
  CHECK(dec.next().status == StreamDecoder::Status::NeedMore);
  dec.reset();
  CHECK(dec.buffered() == 0);

  StreamDecoder::Limits no_slack;
  no_slack.max_payload_bytes = 0;
  no_slack.read_slack = 0;  // raised to 1 so write_area() is never empty after NeedMore
  StreamDecoder tight(no_slack);
  CHECK(tight.limits().read_slack == 1);
  CHECK(tight.write_area().size() == kHeaderSize + 1);
}

TEST_CASE("decoded views point at the message bytes") {
  StreamDecoder dec;
  dec.feed(golden::kConfiguration);
  const auto r = dec.next();
  REQUIRE(r.status == StreamDecoder::Status::Message);
  CHECK(r.message.configuration.azimuth_samples == 400);
  CHECK(r.message.configuration.range_in_bins == 3768);
  REQUIRE(r.message.configuration.protobuf.size() == 3);
  CHECK(r.message.configuration.protobuf[1] == 0x01);
  CHECK(r.message.payload.size() == 23);
}
