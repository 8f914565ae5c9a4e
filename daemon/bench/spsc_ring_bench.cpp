// SPSC ring throughput: two threads, 64-byte items, 50 M hand-offs. Not a test.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <thread>

#include "cfear/daemon/spsc_ring.hpp"

int main() {
  struct Item {
    std::uint64_t v[8];
  };
  constexpr std::uint64_t kItems = 50'000'000;
  cfear::daemon::SpscRing<Item> ring(4096);
  const auto t0 = std::chrono::steady_clock::now();
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kItems;) {
      if (Item* s = ring.write_slot()) {
        s->v[0] = i++;
        ring.commit();
      }
    }
  });
  std::uint64_t sum = 0;
  for (std::uint64_t n = 0; n < kItems;) {
    if (const Item* s = ring.front()) {
      sum += s->v[0];
      ring.pop();
      ++n;
    }
  }
  producer.join();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("spsc ring: %.1f M items/s (%.1f ns/item), checksum %s\n", static_cast<double>(kItems) / secs * 1e-6,
              secs / static_cast<double>(kItems) * 1e9, sum == kItems * (kItems - 1) / 2 ? "ok" : "BAD");
  return sum == kItems * (kItems - 1) / 2 ? 0 : 1;
}
