// End to end on loopback, no UML: a simulated sequence (recorded once from `serve --sim`) is
// served in real time by `cfear serve`, cfeard publishes on a candump sink, and the frames,
// decoded with the firmware_if consumer, give (1) the poses an offline replay of the same
// capture gives and (2) a KITTI drift against the simulator's ground truth within target.
#include <catch2/catch.hpp>

#include <cmath>
#include <thread>

#include "../capture/child_process.hpp"
#include "cfear/capture/capture_source.hpp"
#include "cfear/daemon/config.hpp"
#include "cfear/eval/evaluation.hpp"
#include "cfear/odometry.hpp"
#include "cfear/sim/sequence.hpp"
#include "hil_support.hpp"

using namespace cfear;
namespace fs = std::filesystem;

namespace {
constexpr double kSeconds = 20.0;  // 80 scans, well over 100 m of driving

// The sequence `serve --sim --sim-duration 20` renders (serve's defaults: urban, seed 1, 300 m).
sim::SequenceSpec served_spec() {
  sim::SequenceSpec spec;
  spec.world = sim::WorldKind::Urban;
  spec.seed = 1;
  spec.length_m = 300.0;
  spec.duration_s = kSeconds;
  spec.sensor = "cts350x";
  return spec;
}

struct Pose {
  std::int64_t stamp_ns;
  double x, y, yaw;
};

std::vector<Pose> offline_replay(const fs::path& capture) {
  capture::CaptureSource src(capture);
  Odometry odometry(daemon::default_config().estimator.core);
  std::vector<Pose> out;
  datasets::OwnedScan scan;
  while (src.next(scan)) {
    const Result& r = odometry.process(scan.view());
    if (r.status == Status::InvalidInput) continue;
    out.push_back({r.stamp_ns, r.pose.x, r.pose.y, r.pose.yaw});
  }
  return out;
}
}  // namespace

TEST_CASE("sim capture -> cfear serve -> cfeard -> CAN decodes to the offline poses and tracks ground truth") {
  const fs::path capture = hil::sim_capture(kSeconds);
  REQUIRE_FALSE(capture.empty());
  const auto work = hil::work_dir("e2e-loopback");
  const auto port_file = (work / "port").string();
  test::ChildProcess serve({SERVE_CLI, "serve", "--capture", capture.string(), "--port", "0", "--port-file",
                            port_file, "--speed", "2"},
                           (work / "serve.log").string());
  const std::uint16_t port = test::wait_for_port_file(port_file, 10.0);
  REQUIRE(port != 0);
  std::ofstream(work / "cfeard.toml") << "[radar]\nport = " << port << "\n"
                                      << "[can]\nsinks = [\"candump:" << (work / "can.log").string() << "\"]\n"
                                      << "[pose_file]\npath = \"" << (work / "poses.tum").string()
                                      << "\"\nformat = \"tum\"\n";
  test::ChildProcess daemon({CFEARD, "--config", (work / "cfeard.toml").string()}, (work / "cfeard.log").string());
  const int served = serve.wait(kSeconds / 2 + 30);
  INFO("serve log:\n" << serve.log());
  INFO("cfeard log:\n" << daemon.log());
  REQUIRE(served == 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  daemon.signal(SIGTERM);
  REQUIRE(daemon.wait(3.0) == 0);

  std::size_t bad_lines = 0;
  const auto d = hil::decode(hil::read_candump(work / "can.log", &bad_lines));
  CHECK(bad_lines == 0);
  CHECK(d.stats.bad_crc == 0);
  CHECK(d.foreign_ids == 0);
  CHECK(d.stats.counter_errors <= can::kMessageCount);

  // (1) The live chain equals the offline replay of the same capture, scan for scan.
  const auto offline = offline_replay(capture);
  REQUIRE(offline.size() >= 70);
  std::size_t matched = 0, differ = 0;
  std::size_t no_stamp = 0;
  for (const auto& s : d.sets) {
    if (!s.stamp_ns) {  // "not available": a set published before the first estimate
      ++no_stamp;
      continue;
    }
    for (const auto& o : offline) {
      if (std::llabs(o.stamp_ns - *s.stamp_ns) > 100'000) continue;  // wire: 0.1 ms
      ++matched;
      differ += std::fabs(o.x - s.x_m) > 1.5e-3 || std::fabs(o.y - s.y_m) > 1.5e-3 ||
                std::fabs(std::remainder(o.yaw - s.yaw_rad, 2 * M_PI)) > 3e-4;
      break;
    }
  }
  // Sets without a stamp are status-only (published while no scan is being processed).
  CHECK(matched + no_stamp == d.sets.size());
  CHECK(matched >= offline.size() - 1);
  CHECK(differ == 0);

  // (2) Against the simulator's ground truth: the KITTI drift of the CAN trajectory.
  const sim::Sequence sequence(served_spec());
  datasets::Trajectory gt, est;
  for (const auto& p : sequence.ground_truth()) {
    gt.stamp_ns.push_back(p.stamp_ns);
    gt.poses.push_back(datasets::planar_pose(p.pose.x, p.pose.y, p.pose.yaw));
  }
  for (const auto& s : d.sets) {
    if (!s.stamp_ns) continue;
    est.stamp_ns.push_back(*s.stamp_ns);
    est.poses.push_back(datasets::planar_pose(s.x_m, s.y_m, s.yaw_rad));
  }
  const auto result = eval::evaluate_sequence("e2e", gt, est, eval::EvalOptions{});
  INFO(result.no_segment_message());
  REQUIRE(result.has_segments());
  std::printf("e2e loopback: %zu sets over %.1f m, KITTI %.3f %% / %.4f deg/100 m (%zu segments)\n", d.sets.size(),
              result.length_m, result.kitti.translation_pct, result.kitti.rotation_deg_per_100m, result.kitti.segments);
  CHECK(result.kitti.translation_pct < 2.0);
}
