// cfeard's file source ([radar] source = "capture") as a real process: it replays a capture
// by itself and exits at its end with the poses `cfear replay --capture` gives for the same
// file (missing azimuths, a radar restart and 16-bit packets included); pacing; exit_at_end
// off; and bad files refused at start-up with exit 78 and a message naming the problem.
#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "../capture/child_process.hpp"
#include "../capture/colossus_stream.hpp"
#include "../capture/pcap_builder.hpp"
#include "../capture/tum_poses.hpp"
#include "cfear/capture/native_writer.hpp"

using namespace cfear::test;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

fs::path work(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("cfeard-capture-" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A radar that the estimator can chew on: 400 azimuths of 600 bins.
SynthRadar radar() {
  SynthRadar r;
  r.azimuths = 400;
  r.bins = 600;
  return r;
}

// `rotations` turns; rotation 2 misses 8 azimuths (kept: 2 % < 5 %), rotation 4 misses 40
// (dropped: 10 %), rotation 3 is 16-bit data, and the radar restarts (sweep counter jump)
// halfway through rotation 6. Receive stamps follow the radar's.
fs::path edited_capture(const fs::path& dir, std::uint32_t rotations) {
  const SynthRadar r = radar();
  const fs::path p = dir / "edited.cfcap";
  cfear::capture::NativeWriter w(p, {});
  w.append(r.t0_ns, r.configuration());
  std::uint16_t sweep = 0;
  for (std::uint32_t rot = 0; rot < rotations; ++rot)
    for (std::uint32_t a = 0; a < r.azimuths; ++a) {
      if (rot == 6 && a == 200) sweep = static_cast<std::uint16_t>(sweep + 30000);
      const std::uint16_t s = sweep++;
      if ((rot == 2 && a % 50 == 7) || (rot == 4 && a >= 100 && a < 140)) continue;
      w.append(r.stamp(rot, a), rot == 3 ? r.fft16(rot, a, s) : r.fft(rot, a, s));
    }
  return p;
}

std::string config(const fs::path& dir, const fs::path& capture, const std::string& radar_extra) {
  const fs::path p = dir / "cfeard.toml";
  std::ofstream(p) << "[radar]\nsource = \"capture\"\ncapture = \"" << capture.string() << "\"\n"
                   << radar_extra << "[budget]\nbudget_ms = 10000.0\n"
                   << "[pose_file]\npath = \"" << (dir / "poses.tum").string() << "\"\n"
                   << "[log]\nsink = \"console\"\n";
  return p.string();
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

TEST_CASE("cfeard replays a capture file by itself, exits at its end, and gives cfear replay's poses") {
  const fs::path dir = work("same");
  const fs::path capture = edited_capture(dir, 10);
  ChildProcess daemon({CFEARD_PATH, "--config", config(dir, capture, "capture_speed = 0\n")},
                      (dir / "cfeard.log").string());
  const int rc = daemon.wait(120);
  INFO(daemon.log());
  REQUIRE(rc == 0);  // by itself: exit_at_end
  const std::string log = daemon.log();
  CHECK_THAT(log, Catch::Contains("capture: end of the file"));
  CHECK_THAT(log, Catch::Contains("sweep counter reset"));
  CHECK_THAT(log, Catch::Contains("16-bit FFT data: reduced to its top 8 bits"));
  CHECK_THAT(log, Catch::Contains("scan dropped (incomplete)"));
  // 10 rotations: #4 too incomplete, #6 cut in two by the restart -> 8 processed, 3 dropped.
  CHECK_THAT(log, Catch::Contains("cfeard stopped: radar-lost scans=11 processed=8 dropped=3 (incomplete 3, overflow 0"));

  ChildProcess replay({CFEAR_CLI, "replay", "--capture", capture.string(), "--out", (dir / "replay").string(),
                       "--quiet"},
                      (dir / "replay.log").string());
  REQUIRE(replay.wait(120) == 0);
  INFO(replay.log());
  CHECK_THAT(replay.log(), Catch::Contains("1 radar restarts, 1 estimator resets, 400 16-bit packets reduced"));
  CHECK_THAT(replay.log(), Catch::Contains("8 azimuths missing"));
  const auto from_daemon = read_tum_poses(dir / "poses.tum");
  const auto from_replay = read_tum_poses(dir / "replay" / "poses_tum.txt");
  REQUIRE(from_daemon.size() == 8);
  CHECK(pose_difference(from_daemon, from_replay) == "");
}

TEST_CASE("capture_speed paces the file source by its receive stamps") {
  const fs::path dir = work("paced");
  const fs::path capture = edited_capture(dir, 10);  // 2.5 s of radar time
  const auto t0 = Clock::now();
  ChildProcess daemon({CFEARD_PATH, "--config", config(dir, capture, "capture_speed = 2.0\n")},
                      (dir / "cfeard.log").string());
  const int rc = daemon.wait(120);
  INFO(daemon.log());
  REQUIRE(rc == 0);
  CHECK(seconds_since(t0) > 1.1);  // 2.5 s at 2x; unpaced it takes a fraction of that
  CHECK_THAT(daemon.log(), Catch::Contains("at 2x real time"));
}

TEST_CASE("with exit_at_end = false cfeard stays up after the capture until stopped") {
  const fs::path dir = work("stay");
  const fs::path capture = edited_capture(dir, 3);
  ChildProcess daemon({CFEARD_PATH, "--config", config(dir, capture, "capture_speed = 0\nexit_at_end = false\n")},
                      (dir / "cfeard.log").string());
  const auto t0 = Clock::now();
  while (daemon.log().find("capture: end of the file") == std::string::npos && seconds_since(t0) < 60)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  INFO(daemon.log());
  CHECK(daemon.wait(1.5) == -1);  // still running
  daemon.signal(SIGTERM);
  REQUIRE(daemon.wait(10) == 0);
  CHECK_THAT(daemon.log(), Catch::Contains("processed=3"));
}

TEST_CASE("bad capture files stop cfeard at start-up with exit 78 and say why") {
  const fs::path dir = work("bad");
  auto refused = [&](const fs::path& capture, const std::string& expected) {
    ChildProcess daemon({CFEARD_PATH, "--config", config(dir, capture, "")}, (dir / "cfeard.log").string());
    const int rc = daemon.wait(30);
    INFO(capture << ":\n" << daemon.log());
    CHECK(rc == 78);
    CHECK_THAT(daemon.log(), Catch::Contains("radar.capture") && Catch::Contains(expected));
  };
  refused(dir / "missing.cfcap", "cannot open");
  std::ofstream(dir / "empty.pcap").close();
  refused(dir / "empty.pcap", "empty file");
  {  // a pcap of another protocol: HTTP on port 80, nothing on the radar port
    PcapBuilder b(dir / "http.pcap", DLT_EN10MB);
    TcpFlow f;
    f.src_port = 40000;
    f.dst_port = 80;
    const std::string get = "GET / HTTP/1.1\r\nHost: example\r\n\r\n";
    b.tcp(f, 1, kAck | kPsh, reinterpret_cast<const std::uint8_t*>(get.data()), get.size(), 1);
  }
  refused(dir / "http.pcap", "not a capture of a Navtech radar on that port");
  {  // a native capture of bytes that are not Colossus
    cfear::capture::NativeWriter w(dir / "noise.cfcap", {});
    std::vector<std::uint8_t> junk(5000);
    for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<std::uint8_t>(i * 7 + 3);
    w.append(1, junk);
  }
  refused(dir / "noise.cfcap", "no radar data");
  {  // begun mid-stream: FFT packets but no configuration message
    const SynthRadar r;
    cfear::capture::NativeWriter w(dir / "mid.cfcap", {});
    for (std::uint32_t a = 0; a < r.azimuths; ++a) w.append(r.stamp(0, a), r.fft(0, a, static_cast<std::uint16_t>(a)));
  }
  refused(dir / "mid.cfcap", "no configuration message before the first FFT packet");
}

TEST_CASE("a capture cut off or corrupt part-way: the scans before it count, then a clear message") {
  const fs::path dir = work("broken");
  const fs::path capture = edited_capture(dir, 3);
  const fs::path cut = dir / "cut.cfcap", corrupt = dir / "corrupt.cfcap";
  fs::copy_file(capture, cut);
  // Inside a record ~30 packets before the end: the last rotation misses 7 % and is dropped.
  fs::resize_file(cut, fs::file_size(cut) - 30 * 650 - 100);
  fs::copy_file(capture, corrupt);
  {  // a record header announcing 4 GB: corruption, not a cut
    std::ofstream f(corrupt, std::ios::binary | std::ios::app);
    const char header[12] = {1, 0, 0, 0, 0, 0, 0, 0, '\xF0', '\xFF', '\xFF', '\xFF'};
    f.write(header, sizeof header);
  }
  {
    ChildProcess daemon({CFEARD_PATH, "--config", config(dir, cut, "capture_speed = 0\n")},
                        (dir / "cut.log").string());
    const int rc = daemon.wait(60);
    INFO(daemon.log());
    CHECK(rc == 0);  // a truncated file is a normal end (cfear record may have been killed)
    CHECK_THAT(daemon.log(), Catch::Contains("capture: end of the file") && Catch::Contains("file cut off"));
    CHECK_THAT(daemon.log(), Catch::Contains("processed=2"));
  }
  {
    ChildProcess daemon({CFEARD_PATH, "--config", config(dir, corrupt, "capture_speed = 0\n")},
                        (dir / "corrupt.log").string());
    const int rc = daemon.wait(60);
    INFO(daemon.log());
    CHECK(rc == 1);  // the input failed: not a clean end
    CHECK_THAT(daemon.log(), Catch::Contains("capture: ") && Catch::Contains("corrupt record") &&
                                 Catch::Contains("input stopped here"));
    CHECK_THAT(daemon.log(), Catch::Contains("processed=3"));
  }
}

TEST_CASE("replay --reset-gap-ms resets where cfeard's assembly.reset_gap_ms does") {
  const fs::path dir = work("gap");
  const fs::path capture = edited_capture(dir, 5);  // scans 250 ms apart, #4 dropped: 4 processed
  ChildProcess daemon({CFEARD_PATH, "--config",
                       config(dir, capture, "capture_speed = 0\n[assembly]\nreset_gap_ms = 100\n")},
                      (dir / "cfeard.log").string());
  REQUIRE(daemon.wait(120) == 0);
  INFO(daemon.log());
  CHECK_THAT(daemon.log(), Catch::Contains("estimator reset: 250 ms gap"));
  ChildProcess replay({CFEAR_CLI, "replay", "--capture", capture.string(), "--out", (dir / "replay").string(),
                       "--quiet", "--reset-gap-ms", "100"},
                      (dir / "replay.log").string());
  REQUIRE(replay.wait(120) == 0);
  INFO(replay.log());
  CHECK_THAT(replay.log(), Catch::Contains("0 radar restarts, 3 estimator resets"));
  const auto from_daemon = read_tum_poses(dir / "poses.tum");
  REQUIRE(from_daemon.size() == 4);
  CHECK(pose_difference(from_daemon, read_tum_poses(dir / "replay" / "poses_tum.txt")) == "");
}
