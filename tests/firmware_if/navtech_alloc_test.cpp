// The stream decoder, the protobuf decoders and the CAN codec allocate only at construction: every heap allocation
// in the measured loops is counted.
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
#include "cfear/navtech/configuration_data.hpp"
#include "cfear/navtech/health.hpp"
#include "golden.hpp"
#include "golden_pb.hpp"

// Under ASan the sanitizer's own allocator hook sees every allocation (replacing operator new
// would clash with its new/delete pairing checks); otherwise the global operator new is replaced.
#if defined(__SANITIZE_ADDRESS__)
#define CFEAR_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CFEAR_ASAN 1
#endif
#endif

namespace {
std::atomic<long> g_allocations{0};
}

#ifdef CFEAR_ASAN
// Declared here: GCC does not install <sanitizer/allocator_interface.h>; libasan exports it.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void count_malloc(const volatile void*, std::size_t) { ++g_allocations; }
void ignore_free(const volatile void*) {}
const bool g_hooked = [] {
  __sanitizer_install_malloc_and_free_hooks(count_malloc, ignore_free);
  return true;
}();
}  // namespace
#else
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#endif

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

TEST_CASE("decoding the ConfigurationData and Health protobufs never allocates") {
  int decoded = 0;
  const long before = g_allocations.load();
  for (int i = 0; i < 100; ++i) {
    ConfigurationData d;
    if (decode_configuration_data(golden::kConfigurationDataPb, d) == cfear::protobuf::Error::None) ++decoded;
    ConfigurationData shuffled;
    if (decode_configuration_data(golden::kConfigurationDataPbShuffled, shuffled) == cfear::protobuf::Error::None)
      ++decoded;
    Health h;
    if (decode_health(golden::kHealthPb, h) == cfear::protobuf::Error::None && summarize(h).hottest_c) ++decoded;
  }
  CHECK(g_allocations.load() == before);
  CHECK(decoded == 300);
}

TEST_CASE("the allocation counter itself works") {
  const long before = g_allocations.load();
  auto* v = new std::vector<int>(std::size_t{10});
  CHECK(g_allocations.load() > before);
  delete v;
}
