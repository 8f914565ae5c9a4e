// SPSC ring: single-thread semantics, then a two-thread stress run that checks every item.
#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <thread>

#include "cfear/daemon/spsc_ring.hpp"

using cfear::daemon::SpscRing;

TEST_CASE("ring rejects zero capacity") {
  CHECK_THROWS_AS(SpscRing<int>(0), std::invalid_argument);
}

TEST_CASE("ring is FIFO, reports full and empty, and wraps") {
  SpscRing<int> ring(3);
  CHECK(ring.capacity() == 3);
  CHECK(ring.front() == nullptr);
  for (int round = 0; round < 5; ++round) {  // several laps around the storage
    CHECK(ring.try_push(10 * round + 1));
    CHECK(ring.try_push(10 * round + 2));
    CHECK(ring.try_push(10 * round + 3));
    CHECK_FALSE(ring.try_push(99));  // full: the fourth item is refused, nothing overwritten
    CHECK(ring.write_slot() == nullptr);
    CHECK(ring.size() == 3);
    for (int k = 1; k <= 3; ++k) {
      int* v = ring.front();
      REQUIRE(v != nullptr);
      CHECK(*v == 10 * round + k);
      ring.pop();
    }
    CHECK(ring.front() == nullptr);
    CHECK(ring.empty());
  }
}

TEST_CASE("ring slots are initialised once and filled in place") {
  std::array<int, 8> arena{};
  struct Slot {
    int* storage = nullptr;
    int value = 0;
  };
  SpscRing<Slot> ring(4, [&](Slot& s, std::size_t i) { s.storage = &arena[i]; });
  Slot* w = ring.write_slot();
  REQUIRE(w != nullptr);
  REQUIRE(w->storage == &arena[0]);
  *w->storage = 42;
  w->value = 7;
  ring.commit();
  Slot* r = ring.front();
  REQUIRE(r != nullptr);
  CHECK(*r->storage == 42);
  CHECK(r->value == 7);
}

namespace {
struct Item {
  std::uint64_t seq = 0;
  std::array<std::uint64_t, 3> payload{};  // several words, so a torn read would show
};
std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdULL;
  x ^= x >> 33;
  return x;
}
}  // namespace

TEST_CASE("ring stress: two threads, millions of items, every item checked") {
#if defined(__SANITIZE_THREAD__)
  constexpr std::uint64_t kItems = 1'000'000;  // TSan is ~10x slower; still a million handoffs
#else
  constexpr std::uint64_t kItems = 4'000'000;
#endif
  SpscRing<Item> ring(1024);
  std::uint64_t produced_sum = 0;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kItems;) {
      Item* slot = ring.write_slot();
      if (slot == nullptr) {
        std::this_thread::yield();
        continue;
      }
      slot->seq = i;
      const std::uint64_t h = mix(i);
      slot->payload = {h, h ^ 0xA5A5A5A5A5A5A5A5ULL, ~h};
      produced_sum += h;
      ring.commit();
      ++i;
    }
  });
  std::uint64_t consumed_sum = 0;
  std::uint64_t out_of_order = 0;
  std::uint64_t torn = 0;
  for (std::uint64_t expected = 0; expected < kItems;) {
    Item* item = ring.front();
    if (item == nullptr) {
      std::this_thread::yield();
      continue;
    }
    if (item->seq != expected) ++out_of_order;
    const std::uint64_t h = item->payload[0];
    if (h != mix(item->seq) || item->payload[1] != (h ^ 0xA5A5A5A5A5A5A5A5ULL) ||
        item->payload[2] != ~h)
      ++torn;
    consumed_sum += h;
    ring.pop();
    ++expected;
  }
  producer.join();
  CHECK(out_of_order == 0);
  CHECK(torn == 0);
  CHECK(consumed_sum == produced_sum);
  CHECK(ring.empty());
}
