// The rx thread's receive batching over real loopback TCP: it wakes only once the bytes that
// complete the rotation (or a batch) are queued, so these tests check that no byte is held
// longer than it should be. Each rotation's last packet is followed by silence (no keep-alive,
// no next rotation), so nothing but a correct wake-up threshold or its timeout can deliver it.
// (The test config's stall_timeout_ms = 5000 makes rx's longest receive wait 100 ms.)
#include <catch2/catch.hpp>

#include <array>
#include <atomic>
#include <chrono>

#include "cfear/daemon/config.hpp"
#include "support/daemon_harness.hpp"
#include "support/fake_radar.hpp"
#include "support/synthetic_scans.hpp"

using namespace cfear::test;
using cfear::daemon::parse_config;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::uint32_t kRotations = 6;
// How long after its last packet a rotation's azimuths may take to be counted: the wake-up
// plus decoding the last batch (a whole rotation when it came in a burst). The guards below
// trip at 45-100 ms in a release build; sanitizers decode tens of times slower.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr double kBoundMs = 160.0;
#else
constexpr double kBoundMs = 40.0;
#endif

// After its last packet: how long until the daemon's rx thread has counted every azimuth
// sent so far (ms; 1000 = never within a second).
double wait_counted(const cfear::daemon::Daemon* d, std::uint64_t sent) {
  const auto t0 = Clock::now();
  while (d->counters().azimuths_received.load() < sent) {
    if (Clock::now() - t0 > std::chrono::seconds(1)) return 1000.0;
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// test_config_text() with radar.receive_batch_bytes set (inside its [radar] table).
cfear::daemon::DaemonConfig config_with_batch(std::uint16_t port, std::uint32_t batch_bytes) {
  std::string text = test_config_text(port, "");
  const std::string anchor = "silence_timeout_ms = 1000\n";
  text.insert(text.find(anchor) + anchor.size(), "receive_batch_bytes = " + std::to_string(batch_bytes) + "\n");
  return parse_config(text);
}

}  // namespace

TEST_CASE("rx batching: a message split across reads is decoded and the rotation is not held back") {
  const SyntheticWorld w;
  std::atomic<cfear::daemon::Daemon*> daemon{nullptr};
  std::array<std::atomic<double>, kRotations> delay_ms;  // written by the radar thread
  for (auto& v : delay_ms) v = -1.0;
  FakeRadar radar([&](RadarSession& r) {
    // No Catch assertions on this thread (Catch is not thread-safe).
    if (!r.send_configuration(FakeRadar::configuration(w)) || !r.wait_start()) return;
    wait_for([&] { return daemon.load() != nullptr; }, 5000);
    std::uint64_t sent = 0;
    for (std::uint32_t k = 0; k < kRotations; ++k) {
      const SyntheticScan s = w.scan(k);
      for (std::uint32_t i = 0; i < s.azimuths; ++i) {
        // Three writes per message, the header itself cut, with pauses so that each part
        // arrives in its own segment and read.
        const auto m = r.azimuth_message(s, i);
        const std::size_t cut1 = 7, cut2 = m.size() / 2;
        if (!r.send_raw(m.data(), cut1)) return;
        if (i % 50 == 0 || i + 1 == s.azimuths) std::this_thread::sleep_for(std::chrono::microseconds(300));
        if (!r.send_raw(m.data() + cut1, cut2 - cut1)) return;
        if (i + 1 == s.azimuths) std::this_thread::sleep_for(std::chrono::milliseconds(2));
        if (!r.send_raw(m.data() + cut2, m.size() - cut2)) return;
        ++sent;
      }
      delay_ms[k] = wait_counted(daemon.load(), sent);
      // Sent as fast as possible: let the estimator (slow under sanitizers) keep up, so that
      // no rotation is dropped as stale.
      wait_for([&] { return daemon.load()->counters().scans_seen() >= k + 1; }, 10000);
    }
    r.linger();
  });
  // A batch larger than a rotation: the threshold is the rest of the rotation, exactly.
  RunningDaemon d(config_with_batch(radar.port(), 1U << 20));
  daemon.store(&*d);
  REQUIRE(wait_for([&] { return delay_ms.back() >= 0.0; }, 30000));
  CHECK(d.counters().azimuths_received.load() == kRotations * w.azimuths);
  CHECK(d.counters().messages_rejected.load() == 0);
  CHECK(d.counters().garbage_bytes.load() == 0);
  // Every rotation was complete and decoded whole, so each one became a scan.
  CHECK(wait_for([&] { return d.counters().processed.load() == kRotations; }, 10000));
  CHECK(d.counters().dropped() == 0);
  for (std::uint32_t k = 0; k < kRotations; ++k) {
    INFO("rotation " << k << ": last packet counted after " << delay_ms[k].load() << " ms");
    // Exact threshold: woken by the last byte. Off by a single byte, the receive would wait
    // for its timeout instead (the 100 ms receive slice here). The bound leaves room for a
    // loaded machine.
    CHECK(delay_ms[k] < kBoundMs);
  }
}

TEST_CASE("rx batching: azimuths missing at a rotation's end do not hold its last packet beyond the bound") {
  const SyntheticWorld w;
  std::atomic<cfear::daemon::Daemon*> daemon{nullptr};
  std::array<std::atomic<double>, kRotations> delay_ms;  // written by the radar thread
  for (auto& v : delay_ms) v = -1.0;
  FakeRadar radar([&](RadarSession& r) {
    if (!r.send_configuration(FakeRadar::configuration(w)) || !r.wait_start()) return;
    wait_for([&] { return daemon.load() != nullptr; }, 5000);
    std::uint64_t sent = 0;
    const auto packet = std::chrono::nanoseconds(w.period_ns / w.azimuths);
    for (std::uint32_t k = 0; k < kRotations; ++k) {
      const SyntheticScan s = w.scan(k);
      const auto start = Clock::now();
      for (std::uint32_t i = 0; i < s.azimuths; ++i) {
        // Paced as a radar, with a hiccup of 9k ms a quarter through (so the rotations end at
        // different phases of any fixed receive slice); the rotation's last 5 azimuths are
        // lost (within assembly.max_missing_share), so the bytes expected until its end never
        // come.
        const auto hiccup = std::chrono::milliseconds(i >= 100 ? 9 * k : 0);
        std::this_thread::sleep_until(start + packet * i + hiccup);
        if (i >= s.azimuths - 5) continue;
        if (!r.send_azimuth(s, i)) return;
        ++sent;
      }
      delay_ms[k] = wait_counted(daemon.load(), sent);
    }
    r.linger();
  });
  RunningDaemon d(config_with_batch(radar.port(), 1U << 20));
  daemon.store(&*d);
  REQUIRE(wait_for([&] { return delay_ms.back() >= 0.0; }, 30000));
  CHECK(d.counters().azimuths_received.load() == kRotations * (w.azimuths - 5));
  for (std::uint32_t k = 0; k < kRotations; ++k) {
    INFO("rotation " << k << ": last packet counted after " << delay_ms[k].load() << " ms");
    // The receive timeout is the rotation's expected end plus 2 ms, so the last packet waits
    // for the 5 missing ones (3 ms) plus 2 ms; the plain receive slice (100 ms here) would
    // hold it anywhere up to 100 ms.
    CHECK(delay_ms[k] < kBoundMs);
  }
}

TEST_CASE("rx batching off (receive_batch_bytes = 0): every packet wakes the receive") {
  const SyntheticWorld w;
  std::atomic<cfear::daemon::Daemon*> daemon{nullptr};
  std::atomic<double> delay{-1.0};
  FakeRadar radar([&](RadarSession& r) {
    if (!r.send_configuration(FakeRadar::configuration(w)) || !r.wait_start()) return;
    wait_for([&] { return daemon.load() != nullptr; }, 5000);
    const SyntheticScan s = w.scan(0);
    if (!r.send_scan(s, 0, 10)) return;  // a tenth of nothing: no rotation end is near
    delay = wait_counted(daemon.load(), 10);
    r.linger();
  });
  RunningDaemon d(config_with_batch(radar.port(), 0));
  daemon.store(&*d);
  REQUIRE(wait_for([&] { return delay >= 0.0; }, 30000));
  CHECK(delay < kBoundMs);
  CHECK(d.counters().azimuths_received.load() == 10);
}
