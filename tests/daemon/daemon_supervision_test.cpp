// Supervision over a fake NOTIFY_SOCKET (the real sd_notify datagram protocol), the stall
// hook, back-pressure when the odometry thread falls behind, and the GPIO outputs.
#include <catch2/catch.hpp>

#include <cstdlib>

#include "cfear/daemon/config.hpp"
#include "support/daemon_harness.hpp"
#include "support/fake_radar.hpp"

using namespace cfear::test;
using cfear::daemon::parse_config;
using Clock = std::chrono::steady_clock;

namespace {
// A port with nothing listening: the daemon keeps trying to reach a radar that is not there.
std::uint16_t closed_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}
}  // namespace

TEST_CASE("supervision: READY without a radar, STATUS, watchdog pings that stop while odometry stalls") {
  NotifySocket notify;
  ::setenv("NOTIFY_SOCKET", notify.path().c_str(), 1);
  ::setenv("WATCHDOG_USEC", "200000", 1);  // ping every 100 ms
  ::unsetenv("WATCHDOG_PID");
  auto config = parse_config(test_config_text(closed_port(), ""));
  config.supervision.stall_timeout_ms = 300;
  {
    RunningDaemon d(config);
    REQUIRE(wait_for([&] { return notify.count("READY=1") == 1; }, 5000));  // no radar needed
    REQUIRE(wait_for([&] { return notify.count("WATCHDOG=1") >= 3; }, 5000));
    REQUIRE(wait_for([&] { return notify.count("STATUS=") >= 2; }, 5000));
    CHECK_THAT(notify.last("STATUS="), Catch::Contains("processed=0") && Catch::Contains("dropped=0"));
    CHECK_THAT(notify.last("STATUS="), Catch::Contains("connecting") || Catch::Contains("radar-lost"));

    d->hooks().stall_odometry = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // stall timeout + one ping period
    const auto quiet_from = Clock::now();
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    CHECK(notify.count("WATCHDOG=1", quiet_from) == 0);  // systemd would kill us now

    d->hooks().stall_odometry = false;
    const auto resumed_from = Clock::now();
    CHECK(wait_for([&] { return notify.count("WATCHDOG=1", resumed_from) >= 2; }, 3000));
    CHECK(d.stop() == 0);
  }
  CHECK(notify.count("STOPPING=1") == 1);
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
}

TEST_CASE("back-pressure: a stalled odometry thread costs whole scans, oldest first, all counted") {
  const SyntheticWorld w;
  constexpr std::uint32_t kBurst = 8, kScans = 10;
  std::atomic<bool> sent_burst{false}, resumed{false};
  std::atomic<cfear::daemon::Daemon*> daemon{nullptr};
  FakeRadar radar([&](RadarSession& r) {
    if (!r.send_configuration(FakeRadar::configuration(w)) || !r.wait_start()) return;
    for (std::uint32_t k = 0; k < kBurst && !r.stopping(); ++k) r.send_scan(w.scan(k));  // as fast as TCP goes
    sent_burst = true;
    r.wait_alive([&] { return resumed.load(); }, 30000);
    for (std::uint32_t k = kBurst; k < kScans; ++k) {
      r.send_scan(w.scan(k));
      r.wait_alive([&] { return daemon.load()->counters().scans_seen() >= k + 1; }, 30000);
    }
    r.linger();
  });
  RunningDaemon d(parse_config(test_config_text(radar.port(), "")));
  d->hooks().stall_odometry = true;  // the estimator falls behind: the rx ring (3 rotations) fills
  daemon.store(&*d);
  REQUIRE(wait_for([&] { return sent_burst.load(); }, 30000));
  REQUIRE(wait_for([&] { return d.counters().ring_full_azimuths.load() > 0; }, 10000));
  // Rx never blocked: it kept reading the socket and dropping what did not fit.
  REQUIRE(wait_for([&] { return d.counters().azimuths_received.load() >= kBurst * w.azimuths; }, 10000));
  d->hooks().stall_odometry = false;
  resumed = true;
  REQUIRE(wait_for([&] { return d.counters().scans_seen() >= kScans; }, 60000));
  d.stop();
  const auto& c = d.counters();
  CHECK(c.scans_seen() == kScans);             // every rotation accounted for
  CHECK(c.rotations_lost_rx.load() >= 3);      // rotations that never fitted into the ring
  CHECK(c.dropped_overflow.load() >= 1);       // a stale rotation in the ring dropped, oldest first
  CHECK(c.overflow() >= kBurst - 3);           // at most the ring's 3 rotations survive a burst
  CHECK(c.processed.load() >= 2);              // the newest burst rotation and the lock-step ones
  CHECK(c.dropped_incomplete.load() == 0);
  CHECK(c.sweep_resets.load() == 0);  // the counter jump over dropped azimuths is not a restart
  CHECK(c.connects.load() == 1);
}

TEST_CASE("back-pressure: a rotation split by a radar restart while the ring is full counts as two lost parts") {
  // Found by scripts/soak: the radar counts the parts of a rotation before and after a sweep
  // counter restart as two scans (the assembler ends the partial scan at a restart); when
  // both parts were lost to a full ring, rx counted them as one lost rotation.
  const SyntheticWorld w;
  constexpr std::uint32_t kBurst = 8, kScans = 10, kSplit = 6;
  std::atomic<bool> sent_burst{false}, resumed{false};
  std::atomic<cfear::daemon::Daemon*> daemon{nullptr};
  FakeRadar radar([&](RadarSession& r) {
    if (!r.send_configuration(FakeRadar::configuration(w)) || !r.wait_start()) return;
    for (std::uint32_t k = 0; k < kBurst && !r.stopping(); ++k) {
      if (k != kSplit) {
        r.send_scan(w.scan(k));
        continue;
      }
      r.send_scan(w.scan(k), 0, w.azimuths / 2);
      r.sweep = static_cast<std::uint16_t>(r.sweep + 30000);  // restarted: far from the old counter
      r.send_scan(w.scan(k), w.azimuths / 2);
    }
    sent_burst = true;
    r.wait_alive([&] { return resumed.load(); }, 30000);
    for (std::uint32_t k = kBurst; k < kScans; ++k) {
      r.send_scan(w.scan(k));
      r.wait_alive([&] { return daemon.load()->counters().scans_seen() >= k + 2; }, 30000);
    }
    r.linger();
  });
  RunningDaemon d(parse_config(test_config_text(radar.port(), "")));
  d->hooks().stall_odometry = true;  // the rx ring (3 rotations) fills before scan kSplit
  daemon.store(&*d);
  REQUIRE(wait_for([&] { return sent_burst.load(); }, 30000));
  REQUIRE(wait_for([&] { return d.counters().azimuths_received.load() >= kBurst * w.azimuths; }, 10000));
  d->hooks().stall_odometry = false;
  resumed = true;
  REQUIRE(wait_for([&] { return d.counters().scans_seen() >= kScans + 1; }, 60000));
  d.stop();
  const auto& c = d.counters();
  CHECK(c.scans_seen() == kScans + 1);  // kSplit's two parts are two scans, as the radar counts
  CHECK(c.rotations_lost_rx.load() >= 5);  // 3, 4, both parts of 6, 7 never fitted into the ring
  CHECK(c.processed.load() >= 2);
  CHECK(c.connects.load() == 1);
}

TEST_CASE("GPIO: heartbeat toggles per processed scan, fault asserted until odometry is valid") {
  const SyntheticWorld w;
  std::atomic<cfear::daemon::Daemon*> daemon{nullptr};
  FakeRadar radar([&](RadarSession& r) {
    if (!r.send_configuration(FakeRadar::configuration(w)) || !r.wait_start()) return;
    wait_for([&] { return daemon.load() != nullptr; }, 5000);
    for (std::uint32_t k = 0; k < 4; ++k) {
      r.send_scan(w.scan(k));
      r.wait_alive([&] { return daemon.load()->counters().sets_published.load() >= k + 1; }, 30000);
    }
    r.linger();
  });
  cfear::gpio::FakeOutputs gpio;
  cfear::daemon::DaemonOptions options;
  options.gpio = &gpio;
  RunningDaemon d(parse_config(test_config_text(radar.port(), "")), std::move(options));
  CHECK(gpio.fault());  // nothing valid yet
  daemon.store(&*d);
  REQUIRE(wait_for([&] { return d.counters().sets_published.load() >= 4; }, 60000));
  CHECK(wait_for([&] { return !gpio.fault(); }, 1000));  // registered scans: odometry valid
  CHECK(gpio.heartbeat_toggles() == 4);
  d.stop();
  CHECK(gpio.fault());  // a stopped daemon leaves the fault line asserted
}
