// The live path end to end over loopback: a fake Colossus radar -> cfeard's threads -> candump
// log -> CAN consumer decoder, compared with the estimator run offline on the same scans.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cfear/daemon/config.hpp"
#include "cfear/odometry.hpp"
#include "support/daemon_harness.hpp"
#include "support/fake_radar.hpp"
#include "support/synthetic_scans.hpp"

using namespace cfear::test;
using cfear::daemon::parse_config;

namespace {

// Offline reference: the same rotations, as the assembler presents them, through the estimator.
std::vector<cfear::Result> offline(const cfear::Config& config, const SyntheticWorld& w,
                                   const std::vector<std::uint32_t>& scans, const std::vector<bool>& reset_before = {}) {
  cfear::Odometry odo(config);
  std::vector<cfear::Result> out;
  for (std::size_t n = 0; n < scans.size(); ++n) {
    if (n < reset_before.size() && reset_before[n]) odo.reset();
    const SyntheticScan s = w.scan(scans[n]);
    std::vector<double> angle(s.azimuths);
    for (std::uint32_t i = 0; i < s.azimuths; ++i) angle[i] = cfear::encoder_to_radians(s.ticks[i], w.encoder);
    cfear::PolarScanView v;
    v.azimuth_count = s.azimuths;
    v.bin_count = s.bins;
    v.row_stride = s.bins;
    v.bins8 = s.data.data();
    v.azimuth_rad = angle.data();
    v.stamp_ns = s.stamp_ns.data();
    v.range_resolution_m = static_cast<double>(std::lround(w.resolution_m * 1e4)) * 1e-4;
    v.range_offset_m = 0.0;
    out.push_back(odo.process(v));
  }
  return out;
}

std::vector<cfear::can::OdometrySet> pose_sets(const DecodedLog& log) {
  std::vector<cfear::can::OdometrySet> out;
  for (const auto& s : log.sets)
    if (!std::isnan(s.x_m)) out.push_back(s);
  return out;
}

void check_same_poses(const std::vector<cfear::can::OdometrySet>& can, const std::vector<cfear::Result>& ref) {
  REQUIRE(can.size() == ref.size());
  for (std::size_t i = 0; i < ref.size(); ++i) {
    INFO("scan " << i);
    CHECK(std::abs(can[i].x_m - ref[i].pose.x) <= 0.001);    // wire resolution 1 mm
    CHECK(std::abs(can[i].y_m - ref[i].pose.y) <= 0.001);
    CHECK(std::abs(can[i].yaw_rad - ref[i].pose.yaw) <= 0.0002);  // 0.01 deg
    CHECK(std::abs(can[i].vx_mps - ref[i].velocity.vx) <= 0.002);
    REQUIRE(can[i].stamp_ns.has_value());
    CHECK(std::llabs(*can[i].stamp_ns - ref[i].stamp_ns) <= 100'000);  // 0.1 ms
  }
}

// Streams scans [from, to) and waits, after each, until the daemon has accounted for it.
bool stream(RadarSession& r, const SyntheticWorld& w, std::uint32_t from, std::uint32_t to,
            const std::function<std::uint64_t()>& seen, std::uint64_t seen_before) {
  for (std::uint32_t k = from; k < to; ++k) {
    if (!r.send_scan(w.scan(k))) return false;
    const std::uint64_t want = seen_before + (k - from) + 1;
    if (!r.wait_alive([&] { return seen() >= want; }, 30000)) return false;
  }
  return true;
}

// Starts a radar session the usual way (configuration, then the daemon's start command) and
// waits for the test to publish the daemon; nullptr if any of it did not happen.
cfear::daemon::Daemon* start_session(RadarSession& r, const SyntheticWorld& w,
                                     const std::atomic<cfear::daemon::Daemon*>& daemon) {
  if (!r.send_configuration(FakeRadar::configuration(w)) || !r.wait_start()) return nullptr;
  wait_for([&] { return daemon.load() != nullptr; }, 5000);
  return daemon.load();
}

}  // namespace

TEST_CASE("end to end: the candump output decodes to the offline estimator's poses") {
  const SyntheticWorld w;
  constexpr std::uint32_t kScans = 8;
  const std::string log = temp_path("e2e.log");
  const std::string poses = temp_path("e2e.tum");
  std::atomic<cfear::daemon::Daemon*> daemon{nullptr};
  FakeRadar radar([&](RadarSession& r) {
    // No Catch assertions on this thread (Catch is not thread-safe): failures show as missing scans.
    if (start_session(r, w, daemon) == nullptr) return;
    stream(r, w, 0, kScans, [&] { return daemon.load()->counters().scans_seen(); }, 0);
    r.linger();
  });
  const auto config = parse_config(test_config_text(radar.port(), log, "[pose_file]\npath = \"" + poses + "\"\n"));
  {
    RunningDaemon d(config);
    daemon.store(&*d);
    REQUIRE(wait_for([&] { return d.counters().sets_published.load() >= kScans; }, 60000));
    CHECK(d.stop() == 0);
    CHECK(d.counters().processed.load() == kScans);
    CHECK(d.counters().dropped() == 0);
    CHECK(d.counters().connects.load() == 1);
    CHECK(d.counters().configs_accepted.load() == 1);
  }
  const DecodedLog decoded = decode_candump(log);
  CHECK(decoded.bad_lines == 0);
  CHECK(decoded.stats.bad_crc == 0);
  const auto can = pose_sets(decoded);
  const auto ref = offline(config.estimator.core, w, {0, 1, 2, 3, 4, 5, 6, 7});
  check_same_poses(can, ref);
  // The estimate is not trivial: the synthetic vehicle drove 4 m/s for 7 scan periods.
  CHECK(std::hypot(can.back().x_m, can.back().y_m) > 4.0);
  CHECK(can.front().state == cfear::can::State::Initialising);
  // The first scan was not registered: its sigmas are "not available" on the wire, not zero.
  CHECK(std::isnan(can.front().std_x_m));
  CHECK(std::isnan(can.front().std_y_m));
  CHECK(std::isnan(can.front().std_yaw_rad));
  // A registered one's are the estimator's own, to the wire's resolution.
  REQUIRE(ref.back().status == cfear::Status::Ok);
  CHECK(can.back().std_x_m == Approx(std::sqrt(ref.back().covariance[0])).margin(0.0006));
  CHECK(can.back().std_y_m == Approx(std::sqrt(ref.back().covariance[4])).margin(0.0006));
  CHECK(can.back().std_yaw_rad == Approx(std::sqrt(ref.back().covariance[8])).margin(2e-5));
  // Pose file: one TUM line per published scan.
  std::ifstream tum(poses);
  std::size_t lines = 0;
  for (std::string l; std::getline(tum, l);) lines += l.empty() ? 0U : 1U;
  CHECK(lines == kScans);
  std::remove(log.c_str());
  std::remove(poses.c_str());
}

TEST_CASE("server closing mid-scan and coming back: partial scan dropped, stream resumes") {
  const SyntheticWorld w;
  const std::string log = temp_path("reconnect.log");
  std::atomic<cfear::daemon::Daemon*> daemon{nullptr};
  auto seen = [&] { return daemon.load()->counters().scans_seen(); };
  FakeRadar radar([&](RadarSession& r) {
    wait_for([&] { return daemon.load() != nullptr; }, 5000);
    if (r.index() == 0) {
      if (!r.send_configuration(FakeRadar::configuration(w)) || !r.wait_start()) return;
      stream(r, w, 0, 2, seen, 0);
      r.send_scan(w.scan(2), 0, 150);  // then the radar goes away mid-rotation
      return;
    }
    // The radar comes back with another range setting (still within the capacity).
    r.sweep = 2000;
    SyntheticWorld w2 = w;
    w2.bins = 450;
    if (!r.send_configuration(FakeRadar::configuration(w2)) || !r.wait_start()) return;
    stream(r, w2, 3, 6, seen, seen());
    r.linger();
  });
  RunningDaemon d(parse_config(test_config_text(radar.port(), log)));
  daemon.store(&*d);
  REQUIRE(wait_for([&] { return d.counters().processed.load() >= 5; }, 60000));
  d.stop();
  const auto& c = d.counters();
  CHECK(c.connects.load() == 2);
  CHECK(c.disconnects.load() >= 1);
  CHECK(c.dropped_incomplete.load() == 1);  // rotation 2, cut at 150 of 400 azimuths
  CHECK(c.processed.load() == 5);
  CHECK(c.scans_seen() == 6);
  CHECK(c.configs_accepted.load() == 2);  // the changed geometry was accepted
  std::remove(log.c_str());
}

TEST_CASE("guards that drop scans: over budget and invalid input are counted, not published") {
  const SyntheticWorld w;
  const std::string log = temp_path("guards.log");
  std::atomic<cfear::daemon::Daemon*> daemon{nullptr};
  FakeRadar radar([&](RadarSession& r) {
    if (start_session(r, w, daemon) == nullptr) return;
    auto seen = [&] { return daemon.load()->counters().scans_seen(); };
    stream(r, w, 0, 3, seen, 0);
    SyntheticScan bad = w.scan(3);
    std::reverse(bad.stamp_ns.begin(), bad.stamp_ns.end());  // time running backwards in a scan
    r.send_scan(bad);
    r.wait_alive([&] { return seen() >= 4; }, 30000);
    r.linger();
  });
  RunningDaemon d(parse_config(test_config_text(radar.port(), log)));
  daemon.store(&*d);
  REQUIRE(wait_for([&] { return d.counters().scans_seen() >= 4; }, 60000));
  d.stop();
  const auto& c = d.counters();
  CHECK(c.dropped_invalid.load() == 1);
  CHECK(c.processed.load() == 3);

  // Same stream, budget 0.1 ms: every valid scan is over budget.
  std::atomic<cfear::daemon::Daemon*> daemon2{nullptr};
  FakeRadar radar2([&](RadarSession& r) {
    if (!r.send_configuration(FakeRadar::configuration(w)) || !r.wait_start()) return;
    wait_for([&] { return daemon2.load() != nullptr; }, 5000);
    stream(r, w, 0, 3, [&] { return daemon2.load()->counters().scans_seen(); }, 0);
    r.linger();
  });
  auto tight = parse_config(test_config_text(radar2.port(), log));
  tight.budget.budget_ms = 0.1;
  std::remove(log.c_str());
  RunningDaemon d2(tight);
  daemon2.store(&*d2);
  REQUIRE(wait_for([&] { return d2.counters().scans_seen() >= 3; }, 60000));
  const auto status_sets = d2.counters().status_sets.load();
  REQUIRE(wait_for([&] { return d2.counters().status_sets.load() > status_sets; }, 5000));  // one more status set
  d2.stop();
  CHECK(d2.counters().dropped_over_budget.load() == 3);
  CHECK(d2.counters().processed.load() == 0);
  const DecodedLog decoded = decode_candump(log);
  CHECK(pose_sets(decoded).empty());  // nothing stale was published
  REQUIRE_FALSE(decoded.sets.empty());
  CHECK(decoded.sets.back().over_budget_scans == 3);  // but the status set says why
  std::remove(log.c_str());
}

TEST_CASE("garbage bytes between messages and a truncated message are skipped") {
  const SyntheticWorld w;
  std::atomic<cfear::daemon::Daemon*> daemon{nullptr};
  FakeRadar radar([&](RadarSession& r) {
    if (start_session(r, w, daemon) == nullptr) return;
    for (std::uint32_t k = 0; k < 3; ++k) {
      const SyntheticScan s = w.scan(k);
      for (std::uint32_t i = 0; i < s.azimuths; ++i) {
        const auto m = r.azimuth_message(s, i);
        if (k == 1 && i == 100) {  // a truncated message: header and half the payload
          r.send_raw(m.data(), m.size() / 2);
          continue;
        }
        r.send_raw(m.data(), m.size());
        if (i % 50 == 7) {
          const std::uint8_t junk[] = {0xDE, 0xAD, 0xBE, 0xEF, 0x00, 0x01, 0x03, 0x55, 0x13};
          r.send_raw(junk, sizeof junk);
        }
      }
      r.wait_alive([&] { return daemon.load()->counters().scans_seen() >= k + 1; }, 30000);
    }
    r.linger();
  });
  RunningDaemon d(parse_config(test_config_text(radar.port(), "")));
  daemon.store(&*d);
  REQUIRE(wait_for([&] { return d.counters().scans_seen() >= 3; }, 60000));
  d.stop();
  const auto& c = d.counters();
  CHECK(c.garbage_bytes.load() > 0);
  CHECK(c.resyncs.load() >= 8);
  CHECK(c.connects.load() == 1);   // garbage does not cost the connection
  CHECK(c.processed.load() == 3);  // two azimuths lost to the truncation: within the missing share
  CHECK(c.scans_seen() == 3);
}

TEST_CASE("radar silence: the daemon reconnects and reports the radar lost meanwhile") {
  const SyntheticWorld w;
  const std::string log = temp_path("silence.log");
  std::atomic<cfear::daemon::Daemon*> daemon{nullptr};
  std::atomic<bool> saw_lost{false};
  FakeRadar radar([&](RadarSession& r) {
    auto* dm = start_session(r, w, daemon);
    if (dm == nullptr) return;
    if (r.index() == 0) {
      stream(r, w, 0, 2, [&] { return dm->counters().scans_seen(); }, 0);
      // Silent but connected: the daemon must give up on this connection by itself.
      saw_lost = wait_for([&] { return dm->counters().silences.load() >= 1 || r.stopping(); }, 5000);
      return;
    }
    stream(r, w, 2, 4, [&] { return dm->counters().scans_seen(); }, dm->counters().scans_seen());
    r.linger();
  });
  RunningDaemon d(parse_config(test_config_text(radar.port(), log)));
  daemon.store(&*d);
  REQUIRE(wait_for([&] { return d.counters().processed.load() >= 4; }, 60000));
  d.stop();
  CHECK(saw_lost.load());
  CHECK(d.counters().silences.load() == 1);
  CHECK(d.counters().connects.load() == 2);
  CHECK(d.counters().processed.load() == 4);
  // During the silence the CAN log carries status-only sets saying the radar is lost.
  const DecodedLog decoded = decode_candump(log);
  std::size_t lost = 0;
  for (const auto& s : decoded.sets) lost += s.state == cfear::can::State::RadarLost ? 1U : 0U;
  CHECK(lost >= 1);
  std::remove(log.c_str());
}

TEST_CASE("radar silence: what the radar sends as the daemon gives up is still read and counted") {
  // The radar resumes just as the daemon's silence timeout fires: the daemon has decided to
  // reconnect, but the scan the radar begins is one it sent and must be counted.
  const SyntheticWorld w;
  const std::string log = temp_path("silence_resume.log");
  std::atomic<cfear::daemon::Daemon*> daemon{nullptr};
  std::atomic<bool> saw_close{false};
  FakeRadar radar([&](RadarSession& r) {
    auto* dm = start_session(r, w, daemon);
    if (dm == nullptr) return;
    if (r.index() == 0) {
      stream(r, w, 0, 2, [&] { return dm->counters().scans_seen(); }, 0);
      saw_close = r.wait_client_close(10000);  // silent until the daemon gives up
      r.send_scan(w.scan(2), 0, 60);           // then the start of the next scan, and close
      return;
    }
    r.linger();
  });
  RunningDaemon d(parse_config(test_config_text(radar.port(), log)));
  daemon.store(&*d);
  REQUIRE(wait_for([&] { return d.counters().connects.load() >= 2; }, 30000));
  d.stop();
  CHECK(saw_close.load());
  CHECK(d.counters().silences.load() == 1);
  CHECK(d.counters().processed.load() == 2);
  CHECK(d.counters().scans_seen() == 3);  // the begun scan: dropped as incomplete, with its reason
  std::remove(log.c_str());
}

TEST_CASE("a sweep-counter reset (radar restart) drops the partial scan and resets the estimator") {
  const SyntheticWorld w;
  const std::string log = temp_path("sweep.log");
  std::atomic<cfear::daemon::Daemon*> daemon{nullptr};
  FakeRadar radar([&](RadarSession& r) {
    auto* dm = start_session(r, w, daemon);
    if (dm == nullptr) return;
    auto seen = [&] { return dm->counters().scans_seen(); };
    stream(r, w, 0, 3, seen, 0);
    r.send_scan(w.scan(3), 0, 200);
    r.sweep = 0;  // the radar restarted: its sweep counter starts again
    r.send_scan(w.scan(3), 200);
    r.wait_alive([&] { return seen() >= 5; }, 30000);  // 3 processed, both halves of scan 3 dropped
    stream(r, w, 4, 7, seen, 5);
    r.linger();
  });
  const auto config = parse_config(test_config_text(radar.port(), log));
  RunningDaemon d(config);
  daemon.store(&*d);
  REQUIRE(wait_for([&] { return d.counters().processed.load() >= 6; }, 60000));
  REQUIRE(wait_for([&] { return d.counters().sets_published.load() >= 6; }, 5000));
  d.stop();
  const auto& c = d.counters();
  CHECK(c.sweep_resets.load() == 1);
  CHECK(c.estimator_resets.load() == 1);
  CHECK(c.dropped_incomplete.load() == 2);  // scan 3 before and after the restart
  CHECK(c.processed.load() == 6);
  // Poses match the offline estimator reset at the same place.
  const auto can = pose_sets(decode_candump(log));
  const auto ref = offline(config.estimator.core, w, {0, 1, 2, 4, 5, 6}, {false, false, false, true});
  check_same_poses(can, ref);
  CHECK(can[3].state == cfear::can::State::Initialising);
  std::remove(log.c_str());
}

TEST_CASE("a configuration with more bins than the capacity is a fault until a good one arrives") {
  SyntheticWorld w;
  const std::string log = temp_path("capacity.log");
  std::atomic<cfear::daemon::Daemon*> daemon{nullptr};
  std::atomic<bool> start_after_bad{false};
  FakeRadar radar([&](RadarSession& r) {
    wait_for([&] { return daemon.load() != nullptr; }, 5000);
    auto* dm = daemon.load();
    if (r.index() == 0) {
      auto big = FakeRadar::configuration(w);
      big.range_in_bins = 3000;  // > capacity.max_bins = 512
      r.send_configuration(big);
      start_after_bad = r.wait_start(400);  // must not come
      // Stay connected (keep-alives) while the daemon reports the fault; then "reconfigure".
      for (int i = 0; i < 10; ++i) {
        r.send_keep_alive();
        r.idle(50);
      }
      return;
    }
    if (!r.send_configuration(FakeRadar::configuration(w)) || !r.wait_start()) return;
    stream(r, w, 0, 2, [&] { return dm->counters().scans_seen(); }, 0);
    r.linger();
  });
  RunningDaemon d(parse_config(test_config_text(radar.port(), log)));
  daemon.store(&*d);
  REQUIRE(wait_for([&] { return d.counters().radar_state.load() == cfear::daemon::RadarState::Fault; }, 10000));
  REQUIRE(wait_for([&] { return d.counters().processed.load() >= 2; }, 60000));
  d.stop();
  CHECK_FALSE(start_after_bad.load());
  CHECK(d.counters().configs_rejected.load() == 1);
  CHECK(d.counters().configs_accepted.load() == 1);
  const DecodedLog decoded = decode_candump(log);
  std::size_t fault_sets = 0;
  for (const auto& s : decoded.sets) fault_sets += s.state == cfear::can::State::Fault ? 1U : 0U;
  CHECK(fault_sets >= 1);  // the fault was visible on CAN
  CHECK(pose_sets(decoded).size() == 2);
  std::remove(log.c_str());
}

namespace {
// A sink whose TX queue is always full, like SocketCAN returning ENOBUFS.
class FullQueueSink final : public cfear::can::Sink {
 public:
  const std::string& name() const noexcept override { return name_; }
  cfear::can::WriteResult write(const cfear::can::Frame&, std::int64_t) noexcept override {
    ++stats_.dropped_full;
    return cfear::can::WriteResult::QueueFull;
  }
  const cfear::can::SinkStats& stats() const noexcept override { return stats_; }
  const std::string& last_error() const noexcept override { return name_; }

 private:
  std::string name_ = "full-queue";
  cfear::can::SinkStats stats_;
};
}  // namespace

TEST_CASE("a full CAN queue drops frames and counts them, never stalls the pipeline") {
  const SyntheticWorld w;
  const std::string log = temp_path("fullq.log");
  std::atomic<cfear::daemon::Daemon*> daemon{nullptr};
  FakeRadar radar([&](RadarSession& r) {
    if (start_session(r, w, daemon) == nullptr) return;
    stream(r, w, 0, 3, [&] { return daemon.load()->counters().scans_seen(); }, 0);
    r.linger();
  });
  cfear::daemon::DaemonOptions options;
  options.extra_sinks.push_back(std::make_unique<FullQueueSink>());
  RunningDaemon d(parse_config(test_config_text(radar.port(), log)), std::move(options));
  daemon.store(&*d);
  REQUIRE(wait_for([&] { return d.counters().sets_published.load() >= 3; }, 60000));
  d.stop();
  const auto& c = d.counters();
  CHECK(c.processed.load() == 3);
  CHECK(c.can_frames_dropped.load() >= 3 * cfear::can::kMessageCount);
  CHECK(c.can_frames_written.load() >= 3 * cfear::can::kMessageCount);  // the candump sink got them all
  CHECK(pose_sets(decode_candump(log)).size() == 3);
  std::remove(log.c_str());
}
