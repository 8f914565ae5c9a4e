// The daemon's file source in-process (label concurrency, run under TSan): the end-of-input
// handshake rx -> odometry -> output makes run() return by itself once every scan is
// published, and at capture_speed 0 nothing is dropped although rx outruns the estimator
// (rx waits for ring space; the stale-scan drop is off). Against the same file through
// CaptureSource + cfear::Odometry + ResetRule (what `cfear replay --capture` does).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "../capture/colossus_stream.hpp"
#include "../capture/tum_poses.hpp"
#include "cfear/assembly/reset_rule.hpp"
#include "cfear/capture/capture_source.hpp"
#include "cfear/capture/native_writer.hpp"
#include "cfear/daemon/config.hpp"
#include "cfear/daemon/daemon.hpp"
#include "cfear/odometry.hpp"

using namespace cfear;
namespace fs = std::filesystem;

namespace {

fs::path capture_file(std::uint32_t rotations) {
  const fs::path dir = fs::temp_directory_path() / ("cfear-file-source-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  test::SynthRadar r;
  r.azimuths = 400;
  r.bins = 300;
  const fs::path p = dir / "synth.cfcap";
  capture::NativeWriter w(p, {});
  w.append(r.t0_ns, r.configuration());
  std::uint16_t sweep = 0;
  for (std::uint32_t rot = 0; rot < rotations; ++rot)
    for (std::uint32_t a = 0; a < r.azimuths; ++a) w.append(r.stamp(rot, a), r.fft(rot, a, sweep++));
  return p;
}

std::vector<test::TumPose> reference(const fs::path& capture, const daemon::DaemonConfig& config) {
  capture::CaptureSource source(capture);
  Odometry odometry(config.estimator.core);
  assembly::ResetRule resets(static_cast<std::int64_t>(config.assembly.reset_gap_ms) * 1'000'000);
  std::vector<test::TumPose> out;
  datasets::OwnedScan scan;
  while (source.next(scan)) {
    const std::int64_t stamp = reference_time_ns(scan.view());
    if (resets.before(stamp, scan.restart) != assembly::ResetRule::Reason::None) odometry.reset();
    const Result& r = odometry.process(scan.view());
    if (r.status == Status::InvalidInput) continue;
    resets.processed(stamp);
    out.push_back({r.stamp_ns, r.pose.x, r.pose.y, r.pose.yaw});
  }
  return out;
}

}  // namespace

TEST_CASE("file source at full speed: run() returns after the last scan, none dropped, the replay's poses") {
  constexpr std::uint32_t kRotations = 12;
  const fs::path capture = capture_file(kRotations);
  const fs::path poses = capture.parent_path() / "poses.tum";
  const daemon::DaemonConfig config = daemon::parse_config(
      "[radar]\nsource = \"capture\"\ncapture = \"" + capture.string() + "\"\ncapture_speed = 0\n"
      "[budget]\nbudget_ms = 10000.0\n[supervision]\nstall_timeout_ms = 5000\n"
      "[pose_file]\npath = \"" + poses.string() + "\"\n[log]\nlevel = \"warn\"\nsink = \"console\"\n");
  daemon::Daemon d(config);
  REQUIRE(d.run() == 0);  // returns by itself: exit_at_end
  const daemon::Counters& c = d.counters();
  CHECK(c.processed.load() == kRotations);
  CHECK(c.dropped() == 0);
  CHECK(c.ring_full_azimuths.load() == 0);
  CHECK(c.sets_published.load() == kRotations);
  CHECK(test::pose_difference(test::read_tum_poses(poses), reference(capture, config)) == "");
}

TEST_CASE("a file source that is not a capture is a start-up error") {
  const fs::path bad = fs::temp_directory_path() / ("cfear-file-source-bad-" + std::to_string(::getpid()));
  std::ofstream(bad) << "not a capture";
  const daemon::DaemonConfig config =
      daemon::parse_config("[radar]\nsource = \"capture\"\ncapture = \"" + bad.string() + "\"\n");
  CHECK_THROWS_WITH(daemon::Daemon(config), Catch::Contains("radar.capture") && Catch::Contains("not a capture"));
}
