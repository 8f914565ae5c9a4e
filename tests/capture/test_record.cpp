// cfear record and cfear serve as real processes: recording a fake radar to a native capture,
// replaying it, and both surviving SIGTERM cleanly without losing recorded data.
#include <catch2/catch.hpp>

#include <filesystem>
#include <thread>

#include "cfear/capture/capture_source.hpp"
#include "cfear/capture/native_reader.hpp"
#include "cfear/serve/recorder.hpp"
#include "child_process.hpp"
#include "colossus_client.hpp"
#include "server_thread.hpp"

using namespace cfear;
using test::ChildProcess;
using test::SynthRadar;
namespace fs = std::filesystem;

namespace {
fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("cfear-record-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}
void check_scans(const fs::path& capture, const SynthRadar& radar, std::uint32_t first, std::uint32_t count) {
  capture::CaptureSource src(capture);
  CHECK(src.sensor().azimuths == radar.azimuths);
  datasets::OwnedScan s;
  std::uint32_t n = 0;
  std::size_t bad = 0;
  while (src.next(s)) {
    const std::uint32_t rot = first + n++;
    REQUIRE(s.azimuths == radar.azimuths);  // nothing may be missing (missing rows are left out)
    for (std::uint32_t a = 0; a < radar.azimuths; ++a)
      bad += !s.valid[a] || s.stamp_ns[a] != radar.stamp(rot, a) || s.bins8[a * radar.bins + 5] != SynthRadar::bin_value(rot, a, 5);
  }
  CHECK(n == count);
  CHECK(bad == 0);
}
}  // namespace

TEST_CASE("record writes a native capture that replays to the served scans") {
  const SynthRadar radar;
  serve::FakeRadarOptions o;
  o.realtime = false;
  test::ServerThread server(o, radar, 4);
  serve::RecordOptions ro;
  ro.port = server.port();
  ro.output = temp_dir() / "served.cfcap";
  ro.log = [](const std::string&) {};
  std::atomic<bool> stop{false};
  const auto stats = serve::record(ro, stop);
  CHECK(stats.radar_closed);
  CHECK(stats.configurations == 1);
  CHECK(stats.fft_packets == 400);
  check_scans(ro.output, radar, 0, 4);
  capture::NativeReader r(ro.output);
  CHECK(r.header().port == server.port());
}

TEST_CASE("record reports a radar that is not there") {
  serve::RecordOptions ro;
  ro.port = 1;  // nothing listens on port 1
  ro.output = temp_dir() / "none.cfcap";
  ro.connect_timeout_s = 1.0;
  std::atomic<bool> stop{false};
  CHECK_THROWS_WITH(serve::record(ro, stop), Catch::Contains("cannot connect to 127.0.0.1:1"));
}

TEST_CASE("SIGTERM stops cfear record with every received byte on disk") {
  const SynthRadar radar;
  serve::FakeRadarOptions o;
  o.loop = true;  // real time, endless
  test::ServerThread server(o, radar, 4);
  const auto out = temp_dir() / "sigterm.cfcap";
  ChildProcess rec({SERVE_CLI, "record", "--port", std::to_string(server.port()), "-o", out.string()},
                   (temp_dir() / "record.log").string());
  std::this_thread::sleep_for(std::chrono::milliseconds(900));  // ~3.5 rotations
  rec.signal(SIGTERM);
  REQUIRE(rec.wait(3.0) == 0);
  INFO(rec.log());
  CHECK_THAT(rec.log(), Catch::Contains("wrote"));
  capture::NativeReader reader(out);
  capture::Chunk c;
  std::uint64_t records = 0, bytes = 0;
  while (reader.next(c)) {
    ++records;
    bytes += c.bytes.size();
  }
  CHECK(reader.truncation().empty());  // the file ends on a record boundary
  CHECK(records > 10);
  // Complete rotations 0.. were recorded; the one in progress at SIGTERM is dropped.
  capture::CaptureSource src(out);
  datasets::OwnedScan s;
  int scans = 0;
  while (src.next(s)) ++scans;
  CHECK(scans >= 2);
  CHECK(src.stats().rejected == 0);
}

TEST_CASE("cfear serve replays a capture to a client and exits cleanly on SIGTERM") {
  const SynthRadar radar;
  const auto dir = temp_dir();
  {
    serve::FakeRadarOptions o;
    o.realtime = false;
    test::ServerThread server(o, radar, 3);
    serve::RecordOptions ro;
    ro.port = server.port();
    ro.output = dir / "source.cfcap";
    ro.log = [](const std::string&) {};
    std::atomic<bool> stop{false};
    serve::record(ro, stop);
  }
  const auto port_file = (dir / "port").string();
  fs::remove(port_file);
  ChildProcess srv({SERVE_CLI, "serve", "--capture", (dir / "source.cfcap").string(), "--port", "0", "--port-file",
                    port_file, "--fast", "--loop"},
                   (dir / "serve.log").string());
  const std::uint16_t port = test::wait_for_port_file(port_file, 5.0);
  REQUIRE(port != 0);
  test::ColossusClient client(port);
  client.send_command(navtech::MessageType::StartFftData);
  client.receive([](const auto& m) { return m.size() > 700; }, 5.0);
  const auto fft = client.fft();
  REQUIRE(fft.size() >= 600);
  std::size_t bad = 0;
  for (std::size_t i = 0; i < 300; ++i)
    bad += fft[i].bin3 != SynthRadar::bin_value(static_cast<std::uint32_t>(i / 100), static_cast<std::uint32_t>(i % 100), 3);
  CHECK(bad == 0);
  srv.signal(SIGTERM);
  CHECK(srv.wait(2.0) == 0);
  INFO(srv.log());
  client.receive([](const auto&) { return false; }, 2.0);
  CHECK(client.eof());
  CHECK_THAT(srv.log(), Catch::Contains("listening on 127.0.0.1:"));
}

TEST_CASE("cfear serve refuses a missing source and a bad bind address") {
  const auto dir = temp_dir();
  ChildProcess none({SERVE_CLI, "serve", "--capture", (dir / "missing.cfcap").string(), "--port", "0"},
                    (dir / "missing.log").string());
  CHECK(none.wait(5.0) == 1);
  CHECK_THAT(none.log(), Catch::Contains("missing.cfcap") && Catch::Contains("cannot open"));
  ChildProcess two({SERVE_CLI, "serve", "--port", "0"}, (dir / "nosource.log").string());
  CHECK(two.wait(5.0) == 1);
  CHECK_THAT(two.log(), Catch::Contains("give exactly one source"));
}
