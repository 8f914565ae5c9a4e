// One capture, three replays, one set of poses: a simulated sequence recorded through
// `cfear serve` / `cfear record` is replayed (a) by `cfear serve` to cfeard over loopback TCP,
// (b) by `cfear replay --capture`, (c) by cfeard's file source; the three pose files must hold
// the same stamps and poses (1e-9). Also for an edited copy with missing azimuths (a rotation
// too incomplete to use, 16-bit packets) and one with a radar restart and a long gap, where
// every path must drop and reset at the same scans.
#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "../capture/capture_edit.hpp"
#include "../capture/child_process.hpp"
#include "../capture/tum_poses.hpp"
#include "hil_support.hpp"

using namespace cfear;
namespace fs = std::filesystem;

namespace {
constexpr double kSeconds = 8.0;  // 32 scans
constexpr std::size_t kAzimuths = 400;

std::string daemon_config(const fs::path& dir, const std::string& radar) {
  const fs::path p = dir / "cfeard.toml";
  // A generous budget: a scan is never dropped for time, whatever the machine's load.
  std::ofstream(p) << "[radar]\n" << radar << "[budget]\nbudget_ms = 10000.0\n"
                   << "[pose_file]\npath = \"" << (dir / "poses.tum").string() << "\"\n"
                   << "[log]\nsink = \"console\"\n";
  return p.string();
}

// (a) cfear serve -> cfeard over loopback TCP.
std::vector<test::TumPose> via_tcp(const fs::path& capture, const fs::path& dir, std::string& log) {
  const auto port_file = (dir / "port").string();
  test::ChildProcess serve({SERVE_CLI, "serve", "--capture", capture.string(), "--port", "0", "--port-file",
                            port_file, "--speed", "1.5"},
                           (dir / "serve.log").string());
  const std::uint16_t port = test::wait_for_port_file(port_file, 10.0);
  REQUIRE(port != 0);
  test::ChildProcess daemon({CFEARD, "--config", daemon_config(dir, "port = " + std::to_string(port) + "\n")},
                            (dir / "cfeard.log").string());
  const int served = serve.wait(kSeconds + 30);
  INFO("serve log:\n" << serve.log());
  REQUIRE(served == 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(700));  // the last scan through the pipeline
  daemon.signal(SIGTERM);
  REQUIRE(daemon.wait(5.0) == 0);
  log = daemon.log();
  return test::read_tum_poses(dir / "poses.tum");
}

// (b) cfear replay --capture.
std::vector<test::TumPose> via_replay(const fs::path& capture, const fs::path& dir, std::string& log) {
  test::ChildProcess replay({CFEAR_CLI, "replay", "--capture", capture.string(), "--out", dir.string(), "--quiet"},
                            (dir / "replay.log").string());
  REQUIRE(replay.wait(120) == 0);
  log = replay.log();
  return test::read_tum_poses(dir / "poses_tum.txt");
}

// (c) cfeard's file source, as fast as the odometry thread goes; it exits at the end.
std::vector<test::TumPose> via_file(const fs::path& capture, const fs::path& dir, std::string& log) {
  test::ChildProcess daemon(
      {CFEARD, "--config",
       daemon_config(dir, "source = \"capture\"\ncapture = \"" + capture.string() + "\"\ncapture_speed = 0\n")},
      (dir / "cfeard.log").string());
  const int rc = daemon.wait(120);
  log = daemon.log();
  INFO(log);
  REQUIRE(rc == 0);
  return test::read_tum_poses(dir / "poses.tum");
}

struct Paths {
  std::vector<test::TumPose> tcp, replay, file;
  std::string tcp_log, replay_log, file_log;
};

Paths run_all(const fs::path& capture, const std::string& name) {
  Paths p;
  p.tcp = via_tcp(capture, hil::work_dir(name + "-tcp"), p.tcp_log);
  p.replay = via_replay(capture, hil::work_dir(name + "-replay"), p.replay_log);
  p.file = via_file(capture, hil::work_dir(name + "-file"), p.file_log);
  return p;
}

void check_identical(const Paths& p) {
  INFO("cfeard (tcp) log:\n" << p.tcp_log << "\nreplay log:\n" << p.replay_log << "\ncfeard (file) log:\n"
                             << p.file_log);
  CHECK(test::pose_difference(p.replay, p.file) == "");
  CHECK(test::pose_difference(p.replay, p.tcp) == "");
}
}  // namespace

TEST_CASE("a capture replayed through serve+cfeard, cfear replay and cfeard's file source gives identical poses") {
  const fs::path capture = hil::sim_capture(kSeconds);
  REQUIRE_FALSE(capture.empty());
  const Paths p = run_all(capture, "paths-clean");
  REQUIRE(p.replay.size() >= 30);
  check_identical(p);
}

TEST_CASE("missing azimuths, an incomplete rotation and 16-bit packets: identical poses on every path") {
  const fs::path clean = hil::sim_capture(kSeconds);
  REQUIRE_FALSE(clean.empty());
  const fs::path capture = hil::work_dir("paths-missing-capture") / "missing.cfcap";
  // Every 45th packet lost (about 2 % of a rotation: kept, rows compacted), 60 in a row lost
  // in rotation 10 (15 %: dropped), rotations 5-7 sent as 16-bit data.
  std::size_t wide = 0;
  test::rewrite_capture(clean, capture, [&wide](std::size_t i, const navtech::FftData&) {
    test::FftEdit e;
    const std::size_t rotation = i / kAzimuths, azimuth = i % kAzimuths;
    e.drop = i % 45 == 17 || (rotation == 10 && azimuth >= 100 && azimuth < 160);
    e.wide = rotation >= 5 && rotation <= 7;
    wide += e.wide && !e.drop;
    return e;
  });
  const Paths p = run_all(capture, "paths-missing");
  REQUIRE(p.replay.size() >= 29);
  check_identical(p);
  CHECK_THAT(p.replay_log, Catch::Contains("1 incomplete dropped") && Catch::Contains(" azimuths missing") &&
                              Catch::Contains(std::to_string(wide) + " 16-bit packets reduced"));
  CHECK_THAT(p.file_log, Catch::Contains("scan dropped (incomplete)") && Catch::Contains("16-bit FFT data: reduced"));
}

TEST_CASE("a radar restart and a long gap reset the estimator at the same scan on every path") {
  const fs::path clean = hil::sim_capture(kSeconds);
  REQUIRE_FALSE(clean.empty());
  const fs::path capture = hil::work_dir("paths-restart-capture") / "restart.cfcap";
  // The radar restarts halfway through rotation 8 (its sweep counter jumps); rotations 18-25
  // never happen (2 s without data, more than assembly.reset_gap_ms; the counter goes on
  // where it stopped: a stalled radar, not a restart).
  test::rewrite_capture(clean, capture, [](std::size_t i, const navtech::FftData&) {
    test::FftEdit e;
    const std::size_t rotation = i / kAzimuths;
    if (i == 8 * kAzimuths + 200) e.sweep_offset = 30000;
    if (i == 26 * kAzimuths) e.sweep_offset = static_cast<std::uint16_t>(65536 - 8 * kAzimuths);
    e.drop = rotation >= 18 && rotation <= 25;
    return e;
  });
  const Paths p = run_all(capture, "paths-restart");
  REQUIRE(p.replay.size() >= 20);
  check_identical(p);
  CHECK_THAT(p.replay_log, Catch::Contains("1 radar restarts, 2 estimator resets"));
  for (const std::string* log : {&p.tcp_log, &p.file_log}) {
    CHECK_THAT(*log, Catch::Contains("sweep counter reset"));
    CHECK_THAT(*log, Catch::Contains("estimator reset: 2"));  // the gap: "estimator reset: 2250 ms gap"
  }
}
