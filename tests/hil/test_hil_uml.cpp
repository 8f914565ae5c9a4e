// Hardware-in-loop on a real Linux kernel: Debian's user-mode Linux boots with the host's files,
// loads the CAN modules and creates vcan0; inside it run can-utils, the fake radar and cfeard
// with a socketcan sink. Skipped (77) with the reason where UML cannot start, never passed.
#include <catch2/catch.hpp>

#include <cmath>

#include "hil_support.hpp"

using namespace cfear;
namespace fs = std::filesystem;

TEST_CASE("vcan0 in user-mode Linux carries a frame from cansend to candump") {
  const auto work = hil::work_dir("smoke");
  const int rc = hil::run_in_uml(work, hil::read_text(fs::path(HIL_DIR) / "smoke_vcan.sh"), 90);
  REQUIRE(rc == 0);
  std::size_t bad = 0;
  const auto records = hil::read_candump(work / "smoke.candump", &bad);
  CHECK(bad == 0);
  REQUIRE(records.size() >= 1);
  for (const auto& r : records) {
    CHECK(r.ifname == "vcan0");
    CHECK(r.frame.id == 0x123);
    CHECK(r.frame.dlc == 4);
    CHECK(r.frame.data[0] == 0xDE);
    CHECK(r.frame.data[3] == 0xEF);
  }
  CHECK_THAT(hil::read_text(work / "smoke.link"), Catch::Contains("vcan"));
}

TEST_CASE("the UML harness reports skipped, never passed, when the kernel cannot start") {
  const auto work = hil::work_dir("no-kernel");
  const std::string cmd = std::string("CFEAR_UML_KERNEL=/nonexistent/linux.uml '") + HIL_DIR + "/uml_run.sh' '" +
                          work.string() + "' '" + HIL_DIR + "/smoke_vcan.sh' 10 2>'" + (work / "err").string() + "'";
  const int status = std::system(cmd.c_str());
  CHECK(WEXITSTATUS(status) == 77);
  CHECK_THAT(hil::read_text(work / "err"), Catch::Contains("SKIPPED") && Catch::Contains("/nonexistent/linux.uml"));
  // A guest script that fails makes the harness fail (when UML runs here).
  const auto fail = hil::work_dir("guest-fails");
  CHECK(hil::run_in_uml(fail, "exit 3\n", 60) == 3);
}

namespace {

void require_cfeard() {
  if (std::string(CFEARD).empty()) {
    std::fprintf(stderr, "SKIPPED: cfeard is not built in this tree\n");
    std::exit(77);
  }
}

// cfeard's configuration for the guest: the fake radar on the guest's own loopback, a socketcan
// sink on vcan0 and a TUM pose file.
std::string daemon_config(const fs::path& work) {
  return "[radar]\naddress = \"127.0.0.1\"\nport = 6317\n"
         "[can]\nsinks = [\"socketcan:vcan0\"]\n"
         "[pose_file]\npath = \"" + (work / "poses.tum").string() + "\"\nformat = \"tum\"\n"
         "[log]\nlevel = \"info\"\nsink = \"console\"\n";
}

// Guest script: serve the capture in real time, candump vcan0, run cfeard until the capture
// has been served, then SIGTERM it. `during` runs while the daemon streams (fault steps).
std::string guest_script(const fs::path& capture, const std::string& before, const std::string& during,
                         int scans = 20) {
  return std::string("cd \"$1\"\n") +
         before +
         "'" SERVE_CLI "' serve --capture '" + capture.string() + "' --port 6317 --scans " + std::to_string(scans) + " > serve.log 2>&1 &\n"
         "serve=$!\n"
         "candump -L vcan0 > can.log 2> candump.err &\n"
         "dump=$!\n"
         "'" CFEARD "' --config cfeard.toml > cfeard.log 2>&1 &\n"
         "daemon=$!\n" +
         during +
         "wait $serve\n"
         "sleep 0.5\n"
         "t0=$(date +%s%N)\n"
         "kill -TERM $daemon\n"
         "wait $daemon\n"
         "echo $? > cfeard.rc\n"
         "t1=$(date +%s%N)\n"
         "echo $(( (t1 - t0) / 1000000 )) > stop_ms\n"
         "kill $dump ${after:-} 2>/dev/null\n"
         "wait\n"
         "exit 0\n";
}

}  // namespace

TEST_CASE("cfeard publishes valid odometry frames on vcan0 inside user-mode Linux") {
  require_cfeard();
  const fs::path capture = hil::sim_capture(20.0);  // shared with the e2e test; 20 scans served
  REQUIRE_FALSE(capture.empty());
  const auto work = hil::work_dir("cfeard-vcan");
  std::ofstream(work / "cfeard.toml") << daemon_config(work);
  const int rc = hil::run_in_uml(work, guest_script(capture, "", ""), 150);
  INFO("cfeard log:\n" << hil::read_text(work / "cfeard.log"));
  INFO("serve log:\n" << hil::read_text(work / "serve.log"));
  REQUIRE(rc == 0);
  CHECK(hil::read_text(work / "cfeard.rc") == "0\n");
  CHECK(std::stoi(hil::read_text(work / "stop_ms")) < 1500);  // clean exit within ~1 s

  std::size_t bad_lines = 0;
  const auto records = hil::read_candump(work / "can.log", &bad_lines);
  CHECK(bad_lines == 0);
  const auto d = hil::decode(records);
  CHECK(d.foreign_ids == 0);
  CHECK(d.stats.bad_crc == 0);
  CHECK(d.stats.bad_length == 0);
  CHECK(d.stats.counter_errors <= can::kMessageCount);  // only the first frame of each message
  CHECK(d.frames % can::kMessageCount == 0);
  const auto poses = hil::read_tum(work / "poses.tum");
  REQUIRE(poses.size() >= 15);  // 20 scans served; the first is the reference
  // Every processed scan's set came over the bus and decodes to the pose file's values.
  REQUIRE(d.sets.size() >= poses.size());
  std::size_t matched = 0, mismatched = 0;
  for (const auto& p : poses) {
    for (const auto& s : d.sets) {
      if (!s.stamp_ns || std::fabs(static_cast<double>(*s.stamp_ns) * 1e-9 - p.t) > 2e-4) continue;
      ++matched;
      const bool ok = std::fabs(s.x_m - p.x) < 2e-3 && std::fabs(s.y_m - p.y) < 2e-3 &&
                      std::fabs(std::remainder(s.yaw_rad - p.yaw, 2 * M_PI)) < 5e-4;
      mismatched += !ok;
      break;
    }
  }
  CHECK(matched == poses.size());
  CHECK(mismatched == 0);
  // The sequence travels: the car drove forward (the simulator's urban route).
  CHECK(std::hypot(poses.back().x, poses.back().y) > 1.0);
}

TEST_CASE("inside UML a full CAN queue is counted without blocking, and a downed link recovers") {
  require_cfeard();
  const fs::path capture = hil::sim_capture(20.0);
  REQUIRE_FALSE(capture.empty());
  const auto work = hil::work_dir("cfeard-faults");
  std::ofstream(work / "cfeard.toml") << daemon_config(work);
  // vcan has no queue of its own (qdisc noqueue): give it a one-frame TX queue behind a slow
  // token bucket, so a set of 8 frames overflows it and write() fails with ENOBUFS.
  const std::string before =
      "ip link set vcan0 txqueuelen 1\n"
      "tc qdisc add dev vcan0 root tbf rate 20kbit burst 32 limit 16 || exit 10\n";
  // Binaries load slowly over hostfs: start the faults once frames are on the bus.
  const std::string during =
      "for i in $(seq 200); do [ -s can.log ] && break; sleep 0.1; done\n"
      "sleep 1.5\n"
      "tc qdisc del dev vcan0 root\n"   // queue back to normal
      "ip link set vcan0 down\n"
      "sleep 1\n"
      "ip link set vcan0 up\n"
      "candump -L vcan0 > can-after.log 2>&1 &\n"
      "after=$!\n";
  const int rc = hil::run_in_uml(work, guest_script(capture, before, during, 40), 150);
  const std::string log = hil::read_text(work / "cfeard.log");
  INFO("cfeard log:\n" << log);
  REQUIRE(rc == 0);
  CHECK(hil::read_text(work / "cfeard.rc") == "0\n");
  CHECK(std::stoi(hil::read_text(work / "stop_ms")) < 1500);
  CHECK_THAT(log, Catch::Contains("queue full"));
  CHECK_THAT(log, Catch::Contains("down"));
  CHECK_THAT(log, Catch::Contains("up again"));
  // Nothing blocked: scans kept being processed through both faults.
  const auto poses = hil::read_tum(work / "poses.tum");
  CHECK(poses.size() >= 15);
  // Frames flow again after the link came back, with good CRCs.
  const auto after = hil::decode(hil::read_candump(work / "can-after.log"));
  CHECK(after.frames >= can::kMessageCount);
  CHECK(after.stats.bad_crc == 0);
  CHECK(after.sets.size() >= 1);
}

// The system clock stepped by NTP while cfeard runs: inside user-mode Linux, whose clock is its
// own (this machine's clock is never touched). cfeard times its threads, budget and supervision
// with CLOCK_MONOTONIC and reads CLOCK_REALTIME only to stamp CAN frames and latency, so a step of
// minutes either way must not stall, drop or reset anything.
TEST_CASE("inside UML a system clock stepped by minutes forwards and backwards stalls nothing") {
  require_cfeard();
  const fs::path capture = hil::sim_capture(20.0);
  REQUIRE_FALSE(capture.empty());
  const auto work = hil::work_dir("cfeard-clock-steps");
  std::ofstream(work / "cfeard.toml") << daemon_config(work);
  const std::string during =
      "for i in $(seq 200); do [ -s can.log ] && break; sleep 0.1; done\n"
      "sleep 1\n"
      "date -s @$(( $(date +%s) + 180 )) > /dev/null || exit 11\n"
      "sleep 1.5\n"
      "date -s @$(( $(date +%s) - 360 )) > /dev/null || exit 12\n"
      "sleep 1.5\n"
      "date -s @$(( $(date +%s) + 180 )) > /dev/null || exit 13\n";
  const int rc = hil::run_in_uml(work, guest_script(capture, "", during, 40), 150);
  const std::string log = hil::read_text(work / "cfeard.log");
  INFO("cfeard log:\n" << log);
  REQUIRE(rc == 0);
  CHECK(hil::read_text(work / "cfeard.rc") == "0\n");
  CHECK_THAT(log, !Catch::Contains("stalled"));
  CHECK_THAT(log, !Catch::Contains("estimator reset"));  // radar stamps did not move
  const auto poses = hil::read_tum(work / "poses.tum");
  CHECK(poses.size() >= 35);  // 40 scans served, the first is the reference
  const auto records = hil::read_candump(work / "can.log");
  REQUIRE(records.size() > 2);
  // The steps happened: candump stamps frames with the guest's (stepped) clock.
  std::int64_t largest_forward = 0, largest_backward = 0;
  for (std::size_t i = 1; i < records.size(); ++i) {
    const std::int64_t d = records[i].unix_ns - records[i - 1].unix_ns;
    largest_forward = std::max(largest_forward, d);
    largest_backward = std::min(largest_backward, d);
  }
  CHECK(largest_forward > 170'000'000'000);
  CHECK(largest_backward < -350'000'000'000);
  // The frames stayed valid throughout: CRCs, and alive counters without a gap.
  const hil::Decoded d = hil::decode(records);
  CHECK(d.stats.bad_crc == 0);
  CHECK(d.stats.counter_errors <= can::kMessageCount);
}
