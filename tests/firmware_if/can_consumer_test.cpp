// The consumer-side decoder behaves like a careful ECU: CRC, counter continuity, invalidation
// after repeated errors, timeout after 10 cycle times, consistent set assembly.
#include <catch2/catch.hpp>

#include <cstdint>

#include "cfear/can/consumer.hpp"
#include "cfear/can/packer.hpp"

using namespace cfear::can;
using V = Consumer::Verdict;
using H = Consumer::Health;

namespace {
constexpr std::int64_t kCycle = 250'000'000;

OdometrySet set_for(std::uint32_t scan) {
  OdometrySet s;
  s.sequence = scan;
  s.stamp_ns = 1'700'000'000'000'000'000LL + static_cast<std::int64_t>(scan) * kCycle;
  s.x_m = 0.5 * scan;
  s.y_m = -0.25 * scan;
  s.yaw_rad = 0.001 * scan;
  s.vx_mps = 2.0;
  s.state = State::Ok;
  s.correspondences = 100 + scan;
  return s;
}

// Sends one whole set; returns how many frames were Accepted.
int send(Consumer& c, const FrameSet& frames, std::int64_t now) {
  int accepted = 0;
  for (const Frame& f : frames) accepted += c.on_frame(f, now) == V::Accepted ? 1 : 0;
  return accepted;
}
}  // namespace

TEST_CASE("a clean stream yields every set once, with the sender's values") {
  Consumer c;
  Packer p;
  for (std::uint32_t scan = 0; scan < 40; ++scan) {
    const std::int64_t now = scan * kCycle;
    CHECK(send(c, p.pack(set_for(scan)), now) == static_cast<int>(kMessageCount));
    const auto got = c.take_set();
    REQUIRE(got.has_value());
    CHECK(got->sequence == (scan & 0x0F));
    CHECK(got->x_m == Approx(0.5 * scan));
    CHECK(got->y_m == Approx(-0.25 * scan));
    CHECK(got->correspondences == 100 + scan);
    CHECK(got->state == State::Ok);
    CHECK(*got->stamp_ns == *set_for(scan).stamp_ns);
    CHECK_FALSE(c.take_set().has_value());  // taken once
    for (std::size_t i = 0; i < kMessageCount; ++i) CHECK(c.health(static_cast<MessageId>(i), now) == H::Valid);
  }
  CHECK(c.stats().sets_complete == 40);
  CHECK(c.stats().counter_errors == 0);
  CHECK(c.stats().sets_incomplete == 0);
}

TEST_CASE("a bad CRC drops the frame, so its set never completes") {
  Consumer c;
  Packer p;
  send(c, p.pack(set_for(0)), 0);
  REQUIRE(c.take_set().has_value());
  FrameSet frames = p.pack(set_for(1));
  frames[2].data[4] ^= 0x40;  // corrupt PoseY
  int verdict_bad = 0;
  for (const Frame& f : frames) verdict_bad += c.on_frame(f, kCycle) == V::BadCrc ? 1 : 0;
  CHECK(verdict_bad == 1);
  CHECK(c.stats().bad_crc == 1);
  CHECK_FALSE(c.take_set().has_value());
  // Next set: PositionY's counter jumped by 2 -> one counter error, but the set is complete.
  FrameSet next = p.pack(set_for(2));
  CHECK(c.on_frame(next[0], 2 * kCycle) == V::Accepted);
  CHECK(c.on_frame(next[1], 2 * kCycle) == V::Accepted);
  CHECK(c.on_frame(next[2], 2 * kCycle) == V::CounterError);
  for (std::size_t i = 3; i < kMessageCount; ++i) c.on_frame(next[i], 2 * kCycle);
  CHECK(c.stats().sets_incomplete == 1);
  REQUIRE(c.take_set().has_value());
}

TEST_CASE("wrong dlc and foreign identifiers are refused") {
  Consumer c;
  Frame f = pack_message(MessageId::Velocity, set_for(0), 0, Layout{});
  f.dlc = 6;
  CHECK(c.on_frame(f, 0) == V::BadLength);
  Frame foreign = f;
  foreign.dlc = 8;
  foreign.id = 0x123;
  CHECK(c.on_frame(foreign, 0) == V::NotOurs);
  foreign.id = f.id;
  foreign.extended = true;
  CHECK(c.on_frame(foreign, 0) == V::NotOurs);
  CHECK(c.stats().bad_length == 1);
  CHECK(c.stats().not_ours == 2);
  CHECK(c.health(MessageId::Velocity, 0) == H::NeverReceived);
}

TEST_CASE("five counter errors make a message invalid; good frames bring it back") {
  Consumer c;
  OdometrySet s = set_for(0);
  const Layout layout;
  std::int64_t now = 0;
  CHECK(c.on_frame(pack_message(MessageId::Quality, s, 0, layout), now) == V::Accepted);
  // Repeating the same counter (a frozen sender) is an error every time.
  for (int i = 1; i <= 5; ++i) {
    now += kCycle;
    CHECK(c.on_frame(pack_message(MessageId::Quality, s, 0, layout), now) == V::CounterError);
    CHECK(c.health(MessageId::Quality, now) == (i < 5 ? H::Valid : H::Invalid));
  }
  CHECK(c.stats().counter_errors == 5);
  // Each in-order frame forgives one error: valid again after the first one.
  now += kCycle;
  CHECK(c.on_frame(pack_message(MessageId::Quality, s, 1, layout), now) == V::Accepted);
  CHECK(c.health(MessageId::Quality, now) == H::Valid);
}

TEST_CASE("repeated bad CRCs make a message invalid") {
  Consumer c;
  const Frame good = pack_message(MessageId::Status, set_for(0), 0, Layout{});
  CHECK(c.on_frame(good, 0) == V::Accepted);
  Frame bad = good;
  bad.data[0] ^= 0xFF;
  for (int i = 1; i <= 5; ++i) {
    CHECK(c.on_frame(bad, 0) == V::BadCrc);
    CHECK(c.health(MessageId::Status, 0) == (i < 5 ? H::Valid : H::Invalid));
  }
}

TEST_CASE("a set assembled while a message is invalid is not delivered") {
  Consumer c;
  Packer p;
  const FrameSet frames = p.pack(set_for(2));
  // A stuck Status sender: the same frame six times -> five counter errors -> Invalid.
  for (int i = 0; i < 6; ++i) c.on_frame(frames[6], 0);
  REQUIRE(c.health(MessageId::Status, 0) == H::Invalid);
  for (std::size_t i = 0; i < kMessageCount; ++i) {
    if (i != 6) c.on_frame(frames[i], 0);
  }
  CHECK(c.stats().sets_invalid == 1);
  CHECK_FALSE(c.take_set().has_value());
}

TEST_CASE("a message times out after 10 cycle times") {
  Consumer c;
  const Frame f = pack_message(MessageId::Timing, set_for(0), 0, Layout{});
  c.on_frame(f, 1'000);
  CHECK(c.health(MessageId::Timing, 1'000 + 10 * kCycle) == H::Valid);
  CHECK(c.health(MessageId::Timing, 1'000 + 10 * kCycle + 1) == H::TimedOut);
  Consumer::Config cfg;
  cfg.cycle_time_ns = 100;
  cfg.timeout_cycles = 3;
  Consumer fast(cfg);
  fast.on_frame(f, 0);
  CHECK(fast.health(MessageId::Timing, 300) == H::Valid);
  CHECK(fast.health(MessageId::Timing, 301) == H::TimedOut);
}

TEST_CASE("frames of different sequences are not mixed into one set") {
  Consumer c;
  Packer p;
  const FrameSet a = p.pack(set_for(3));
  const FrameSet b = p.pack(set_for(4));
  for (std::size_t i = 0; i < 4; ++i) c.on_frame(a[i], 0);
  for (std::size_t i = 4; i < kMessageCount; ++i) c.on_frame(b[i], 0);
  CHECK_FALSE(c.take_set().has_value());
  CHECK(c.stats().sets_incomplete == 1);
  // The rest of b completes b (frame order inside a set does not matter).
  for (std::size_t i = 0; i < 4; ++i) c.on_frame(b[i], 0);
  const auto got_b = c.take_set();
  REQUIRE(got_b.has_value());
  CHECK(got_b->sequence == 4);
  CHECK(got_b->x_m == Approx(2.0));
  const FrameSet d = p.pack(set_for(5));
  for (const Frame& f : d) c.on_frame(f, kCycle);
  const auto got = c.take_set();
  REQUIRE(got.has_value());
  CHECK(got->sequence == 5);
  CHECK(got->x_m == Approx(2.5));
}

TEST_CASE("verdicts and health states have names") {
  CHECK(std::string(to_string(V::BadCrc)) == "bad CRC");
  CHECK(std::string(to_string(H::TimedOut)) == "timed out");
}
