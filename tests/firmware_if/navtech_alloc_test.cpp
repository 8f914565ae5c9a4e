// The stream decoder allocates only in its constructor: counted with a replaced operator new.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "cfear/can/consumer.hpp"
#include "cfear/can/packer.hpp"
#include "cfear/navtech/encode.hpp"
#include "cfear/navtech/stream_decoder.hpp"
#include "golden.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace cfear::navtech;
namespace golden = cfear::test::golden;

TEST_CASE("feeding, receiving in place and decoding never allocate") {
  std::vector<std::uint8_t> stream;
  for (int i = 0; i < 50; ++i) {
    stream.insert(stream.end(), golden::kConfiguration.begin(), golden::kConfiguration.end());
    stream.insert(stream.end(), golden::kFft8.begin(), golden::kFft8.end());
    stream.insert(stream.end(), {0x00, 0x01, 0x07});  // garbage -> resync
    stream.insert(stream.end(), golden::kFft16.begin(), golden::kFft16.end());
    stream.insert(stream.end(), golden::kKeepAlive.begin(), golden::kKeepAlive.end());
  }
  StreamDecoder dec(StreamDecoder::Limits::client());
  std::size_t messages = 0;
  const long before = g_allocations.load();
  std::span<const std::uint8_t> rest = stream;
  while (!rest.empty()) {
    auto chunk = rest.first(std::min<std::size_t>(rest.size(), 17));
    rest = rest.subspan(chunk.size());
    while (!chunk.empty()) {
      chunk = dec.feed(chunk);
      for (auto r = dec.next(); r.status != StreamDecoder::Status::NeedMore; r = dec.next()) {
        if (r.status == StreamDecoder::Status::Message) ++messages;
      }
    }
  }
  const long after = g_allocations.load();
  CHECK(after == before);
  CHECK(messages == 200);
  CHECK(dec.stats().resyncs == 50);
}

TEST_CASE("the CAN packer and consumer never allocate") {
  using namespace cfear::can;
  Packer packer;
  Consumer consumer;
  OdometrySet set;
  set.stamp_ns = 1;
  std::size_t sets = 0;
  const long before = g_allocations.load();
  for (std::uint32_t scan = 0; scan < 100; ++scan) {
    set.sequence = scan;
    for (const Frame& f : packer.pack(set)) consumer.on_frame(f, scan * 250'000'000LL);
    if (consumer.take_set().has_value()) ++sets;
  }
  CHECK(g_allocations.load() == before);
  CHECK(sets == 100);
}

TEST_CASE("the allocation counter itself works") {
  const long before = g_allocations.load();
  auto* v = new std::vector<int>(std::size_t{10});
  CHECK(g_allocations.load() > before);
  delete v;
}
