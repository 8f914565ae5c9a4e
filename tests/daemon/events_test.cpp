// Rate limiting of repeated warnings from the real-time threads.
#include <catch2/catch.hpp>

#include "cfear/daemon/events.hpp"

using cfear::daemon::Event;
using cfear::daemon::EventKind;
using cfear::daemon::RateLimiter;

TEST_CASE("the first warning passes, repeats within the interval are held and counted") {
  RateLimiter limiter(1'000'000'000);  // 1 s
  std::uint64_t suppressed = 99;
  CHECK(limiter.allow(3, 0, suppressed));
  CHECK(suppressed == 0);
  for (int i = 1; i <= 5; ++i) CHECK_FALSE(limiter.allow(3, i * 100'000'000LL, suppressed));
  CHECK(limiter.allow(7, 200'000'000, suppressed));  // another kind is independent
  CHECK(limiter.allow(3, 1'000'000'001, suppressed));
  CHECK(suppressed == 5);  // reported with the next one that passes
  CHECK_FALSE(limiter.allow(3, 1'500'000'000, suppressed));
}

TEST_CASE("events carry a bounded, terminated text") {
  const std::string long_text(500, 'x');
  const Event e = Event::make(EventKind::Disconnected, 1, 2, long_text);
  CHECK(std::string(e.text.data()).size() == e.text.size() - 1);
  CHECK(e.a == 1);
  CHECK(e.b == 2);
}
