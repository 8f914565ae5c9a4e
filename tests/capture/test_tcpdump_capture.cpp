// A real packet capture: tcpdump records the loopback interface while a fake radar streams
// to a client; the pcap then replays to exactly the scans that were served. Needs tcpdump and
// the right to capture (root): otherwise the whole executable reports itself skipped (77).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <thread>

#include "cfear/capture/capture_source.hpp"
#include "cfear/capture/pcap_reader.hpp"
#include "child_process.hpp"
#include "colossus_client.hpp"
#include "server_thread.hpp"

using namespace cfear;
using test::SynthRadar;
namespace fs = std::filesystem;

namespace {
void skip(const std::string& why) {
  std::fprintf(stderr, "SKIPPED: %s\n", why.c_str());
  std::exit(77);
}
}  // namespace

TEST_CASE("a tcpdump capture of cfear serve on loopback replays to the served scans") {
  const char* tcpdump = "/usr/bin/tcpdump";
  if (::access(tcpdump, X_OK) != 0) skip("tcpdump is not installed (apt-get install tcpdump)");
  if (::geteuid() != 0) skip("capturing on lo needs root (CAP_NET_RAW)");
  const fs::path dir = fs::temp_directory_path() / ("cfear-tcpdump-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const SynthRadar radar;
  serve::FakeRadarOptions o;
  o.realtime = true;
  o.speed = 1.0;  // real time: 4 rotations in 1 s (tcpdump must keep up)
  test::ServerThread server(o, radar, 4);
  const auto pcap = dir / "lo.pcap";
  const auto log = dir / "tcpdump.log";
  test::ChildProcess dump({tcpdump, "-i", "lo", "--immediate-mode", "-U", "-n", "-B", "32768", "-s", "0", "-w", pcap.string(), "tcp", "port",
                           std::to_string(server.port())},
                          log.string());
  // tcpdump says "listening on lo" once the capture runs.
  bool listening = false;
  for (int i = 0; i < 300 && !listening; ++i) {
    listening = dump.log().find("listening on") != std::string::npos;
    if (!listening) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (dump.wait(0) >= 0) skip("tcpdump could not start: " + dump.log());
  }
  if (!listening) skip("tcpdump did not start capturing within 3 s: " + dump.log());
  {
    test::ColossusClient client(server.port());
    client.send_command(navtech::MessageType::StartFftData);
    client.receive([](const auto&) { return false; }, 5.0);  // until the server closes
    CHECK(client.eof());
    CHECK(client.count(navtech::MessageType::FftData) == 400);
  }
  // Packets still in the capture ring when tcpdump is interrupted are lost: wait until the
  // file has stopped growing (--immediate-mode and -U make it grow packet by packet).
  std::uintmax_t size = 0;
  for (int i = 0; i < 50; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    std::error_code ec;
    const auto now = fs::file_size(pcap, ec);
    if (!ec && now == size && size > 0) break;
    size = ec ? 0 : now;
  }
  dump.signal(SIGINT);
  REQUIRE(dump.wait(5.0) == 0);
  INFO(dump.log());

  // A loaded machine can make the kernel drop packets before tcpdump reads them ("N packets
  // dropped by kernel"): then the capture really has holes, which must be reported as gaps,
  // and whatever is replayed must still be right.
  const bool kernel_dropped = dump.log().find("\n0 packets dropped by kernel") == std::string::npos;
  capture::PcapReader reader(pcap, server.port());
  capture::Chunk c;
  while (reader.next(c)) {
  }
  CHECK(reader.stats().connections == 1);
  if (kernel_dropped) CHECK(reader.stats().tcp.gaps >= 1);
  else CHECK(reader.stats().tcp.gaps == 0);

  capture::CaptureSource src(pcap, capture::CaptureOptions{.radar_port = server.port()});
  CHECK(src.format() == capture::CaptureFormat::Pcap);
  CHECK(src.sensor().azimuths == radar.azimuths);
  CHECK(src.sensor().bins == radar.bins);
  datasets::OwnedScan s;
  std::uint32_t n = 0;
  std::size_t wrong = 0, missing = 0;
  while (src.next(s)) {
    // Rows are the received azimuths only (missing ones are left out, as cfeard does); which
    // rotation: from the first row's stamp.
    REQUIRE(s.azimuths > 0);
    REQUIRE(s.azimuths <= radar.azimuths);
    const auto rot = static_cast<std::uint32_t>((s.stamp_ns[0] - radar.t0_ns) / 250'000'000);
    missing += radar.azimuths - s.azimuths;
    for (std::uint32_t row = 0; row < s.azimuths; ++row) {
      const std::uint32_t a = (std::uint32_t{s.encoder_ticks[row]} * radar.azimuths + radar.encoder / 2u) / radar.encoder;
      wrong += s.stamp_ns[row] != radar.stamp(rot, a) ||
               s.bins8[row * radar.bins + 7] != SynthRadar::bin_value(rot, a, 7);
    }
    ++n;
  }
  CHECK(wrong == 0);
  if (!kernel_dropped) {
    CHECK(n == 4);
    CHECK(missing == 0);
    CHECK(src.notes().empty());
    CHECK(src.stats().rejected == 0);
  } else {
    WARN("the kernel dropped captured packets on this loaded machine; checked gap reporting only");
  }
}
