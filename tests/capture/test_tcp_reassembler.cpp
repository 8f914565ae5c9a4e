// TCP stream reassembly without files: order, retransmission, gaps, mid-stream start, wrap.
#include <catch2/catch.hpp>

#include <vector>

#include "cfear/capture/tcp_reassembler.hpp"

using cfear::capture::TcpReassembler;

namespace {
std::vector<std::uint8_t> stream(std::size_t n) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(i * 13 + i / 256);
  return v;
}
struct Collect {
  std::vector<std::uint8_t> bytes;
  std::vector<std::size_t> discontinuities;  // byte offsets where a piece starts after a gap
  void from(TcpReassembler& r) {
    std::span<const std::uint8_t> s;
    bool disc = false;
    while (r.take(s, disc)) {
      if (disc) discontinuities.push_back(bytes.size());
      bytes.insert(bytes.end(), s.begin(), s.end());
    }
  }
};
void feed(TcpReassembler& r, Collect& c, std::uint32_t isn, const std::vector<std::uint8_t>& data,
          std::size_t from, std::size_t to) {
  r.segment(isn + static_cast<std::uint32_t>(from),
            std::span<const std::uint8_t>(data.data() + from, to - from));
  c.from(r);
}
}  // namespace

TEST_CASE("in-order segments after a SYN come out unchanged") {
  const auto data = stream(5000);
  TcpReassembler r;
  Collect c;
  r.syn(999);
  for (std::size_t i = 0; i < data.size(); i += 700) feed(r, c, 1000, data, i, std::min(i + 700, data.size()));
  CHECK(c.bytes == data);
  CHECK(c.discontinuities.empty());
  CHECK(r.stats().gaps == 0);
}

TEST_CASE("out-of-order and retransmitted segments are put back in order once") {
  const auto data = stream(4000);
  const std::uint32_t isn = 0xFFFFF000;  // the sequence space wraps inside the stream
  TcpReassembler r;
  Collect c;
  r.syn(isn - 1);
  feed(r, c, isn, data, 0, 1000);
  feed(r, c, isn, data, 2000, 3000);  // early
  feed(r, c, isn, data, 3000, 4000);  // early
  CHECK(c.bytes.size() == 1000);
  feed(r, c, isn, data, 0, 1000);     // full retransmission
  feed(r, c, isn, data, 500, 1500);   // partly new
  feed(r, c, isn, data, 1000, 2500);  // fills the hole, overlaps the held segment
  CHECK(c.bytes == data);
  CHECK(c.discontinuities.empty());
  CHECK(r.stats().out_of_order_segments == 2);
  CHECK(r.stats().retransmitted_bytes == 1000 + 500 + 500 + 500);  // last: overlap with the held one
  CHECK(r.stats().gaps == 0);
}

TEST_CASE("a capture that starts mid-stream begins at the first data segment") {
  const auto data = stream(3000);
  TcpReassembler r;
  Collect c;
  feed(r, c, 5, data, 1200, 2000);  // no SYN seen
  feed(r, c, 5, data, 2000, 3000);
  feed(r, c, 5, data, 100, 1200);   // older data: before the start, dropped as retransmission
  CHECK(c.bytes == std::vector<std::uint8_t>(data.begin() + 1200, data.end()));
}

TEST_CASE("a hole that never fills is skipped at flush and marked as a discontinuity") {
  const auto data = stream(3000);
  TcpReassembler r;
  Collect c;
  r.syn(0);
  feed(r, c, 1, data, 0, 1000);
  feed(r, c, 1, data, 1500, 3000);  // 1000..1500 lost
  r.flush();
  c.from(r);
  std::vector<std::uint8_t> expect(data.begin(), data.begin() + 1000);
  expect.insert(expect.end(), data.begin() + 1500, data.end());
  CHECK(c.bytes == expect);
  REQUIRE(c.discontinuities.size() == 1);
  CHECK(c.discontinuities[0] == 1000);
  CHECK(r.stats().gap_bytes == 500);
}

TEST_CASE("out-of-order data beyond the window forces the gap early") {
  const auto data = stream(10000);
  TcpReassembler r(2000);  // tiny window
  Collect c;
  r.syn(0);
  feed(r, c, 1, data, 0, 100);
  for (std::size_t i = 1000; i < 10000; i += 500) feed(r, c, 1, data, i, i + 500);  // 100..1000 lost
  CHECK(c.bytes.size() > 100);  // did not wait for the end of the capture
  r.flush();
  c.from(r);
  CHECK(c.bytes.size() == 100 + 9000);
  CHECK(c.discontinuities == std::vector<std::size_t>{100});
}

TEST_CASE("a snaplen-cut payload is a gap after its captured part") {
  const auto data = stream(2000);
  TcpReassembler r;
  Collect c;
  r.syn(0);
  r.segment(1, std::span<const std::uint8_t>(data.data(), 600), 400);  // 1000-byte segment, 600 kept
  c.from(r);
  feed(r, c, 1, data, 1000, 2000);
  std::vector<std::uint8_t> expect(data.begin(), data.begin() + 600);
  expect.insert(expect.end(), data.begin() + 1000, data.end());
  CHECK(c.bytes == expect);
  CHECK(c.discontinuities == std::vector<std::size_t>{600});
}
