// CAN sinks: candump log format round trip, the candump file sink, sink specs, SocketCAN
// error classification and its clear failure on a kernel without CAN.
#include <catch2/catch.hpp>

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fstream>

#include "cfear/can/candump.hpp"
#include "cfear/can/socketcan.hpp"

using namespace cfear::can;

TEST_CASE("candump lines are in can-utils log format") {
  Frame f;
  f.id = 0x123;
  f.dlc = 4;
  f.data = {0xDE, 0xAD, 0xBE, 0xEF};
  char line[128];
  const std::size_t n = format_candump_line(line, sizeof line, 1'700'000'000'123'456'789LL, "can0", f);
  CHECK(std::string(line, n) == "(1700000000.123456) can0 123#DEADBEEF\n");
  f.extended = true;
  f.id = 0x18FEF100;
  f.dlc = 0;
  format_candump_line(line, sizeof line, 5'000'000, "vcan1", f);
  CHECK(std::string(line) == "(0.005000) vcan1 18FEF100#\n");
}

TEST_CASE("candump lines parse back, and malformed lines are refused") {
  const auto r = parse_candump_line("(1700000000.123456) can0 123#DEADBEEF\n");
  REQUIRE(r);
  CHECK(r->unix_ns == 1'700'000'000'123'456'000LL);
  CHECK(r->ifname == "can0");
  CHECK(r->frame.id == 0x123);
  CHECK_FALSE(r->frame.extended);
  CHECK(r->frame.dlc == 4);
  CHECK(r->frame.data[3] == 0xEF);
  const auto e = parse_candump_line("(1.000001) vcan0 1ABCDEF0#0102030405060708");
  REQUIRE(e);
  CHECK(e->frame.extended);
  CHECK(e->frame.id == 0x1ABCDEF0);
  CHECK(e->frame.dlc == 8);
  for (const char* bad : {"", "1700000000.123456 can0 123#00", "(1.5) can0 123#00", "(1.000001) can0 12#00",
                          "(1.000001) can0 123#0", "(1.000001) can0 123#GG", "(1.000001) can0 123#001122334455667788",
                          "(1.000001)can0 123#00"})
    CHECK_FALSE(parse_candump_line(bad));
}

TEST_CASE("the candump sink appends one line per frame, flushed per set") {
  const std::string path = "/tmp/cfear-can-sink-test-" + std::to_string(::getpid()) + ".log";
  std::remove(path.c_str());
  {
    auto sink = make_sink("candump:" + path, SinkOptions{"can7"});
    Frame f;
    f.id = 0x301;
    f.dlc = 8;
    for (int i = 0; i < 3; ++i) {
      f.data[0] = static_cast<std::uint8_t>(i);
      CHECK(sink->write(f, 1'000'000'000LL * (i + 1)) == WriteResult::Ok);
    }
    sink->flush();
    CHECK(sink->stats().written == 3);
    std::ifstream in(path);
    std::string line;
    int lines = 0;
    while (std::getline(in, line)) {
      const auto r = parse_candump_line(line);
      REQUIRE(r);
      CHECK(r->ifname == "can7");
      CHECK(r->frame.data[0] == lines);
      ++lines;
    }
    CHECK(lines == 3);
  }
  std::remove(path.c_str());
  CHECK_THROWS_WITH(make_sink("candump:/nonexistent-dir/x.log"), Catch::Contains("/nonexistent-dir/x.log"));
  CHECK_THROWS_WITH(make_sink("serial:/dev/ttyS0"), Catch::Contains("socketcan:<ifname> or candump:<path>"));
}

TEST_CASE("SocketCAN write errors: a full queue is a counted drop, a downed link a reopen") {
  CHECK(classify_write_errno(ENOBUFS) == WriteResult::QueueFull);
  CHECK(classify_write_errno(EAGAIN) == WriteResult::QueueFull);
  CHECK(classify_write_errno(ENETDOWN) == WriteResult::Down);
  CHECK(classify_write_errno(ENODEV) == WriteResult::Down);
  CHECK(classify_write_errno(EINVAL) == WriteResult::Error);
}

TEST_CASE("SocketCAN sink: a clear error without kernel CAN support, a down state without the interface") {
  const int probe = ::socket(PF_CAN, SOCK_RAW, 1);
  if (probe < 0) {
    // The development kernel: EAFNOSUPPORT must say what is missing and what to do instead.
    CHECK_THROWS_WITH(make_sink("socketcan:can0"), Catch::Contains("socketcan:can0") &&
                                                       Catch::Contains("no SocketCAN") &&
                                                       Catch::Contains("candump:<path>"));
    return;
  }
  ::close(probe);
  // A kernel with CAN (e.g. user-mode Linux in the HIL tests): a missing interface is a state.
  auto sink = make_sink("socketcan:cfearnone0");
  CHECK_FALSE(sink->up());
  CHECK_THAT(sink->last_error(), Catch::Contains("cfearnone0"));
  Frame f;
  CHECK(sink->write(f, 0) == WriteResult::Down);
  CHECK(sink->stats().dropped_down == 1);
}

TEST_CASE("SocketCAN sink on a vcan0 interface: frames arrive on the bus (runs where vcan0 exists)") {
  const int probe = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (probe < 0 || ::if_nametoindex("vcan0") == 0) {
    if (probe >= 0) ::close(probe);
    WARN("no SocketCAN or no vcan0 here (the HIL tests run this under user-mode Linux)");
    return;
  }
  // A second raw socket on the bus plays the receiving ECU.
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(::if_nametoindex("vcan0"));
  REQUIRE(::bind(probe, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0);
  timeval tv{1, 0};
  ::setsockopt(probe, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  auto sink = make_sink("socketcan:vcan0");
  REQUIRE(sink->up());
  Frame f;
  f.id = 0x305;
  f.dlc = 8;
  f.data = {1, 2, 3, 4, 5, 6, 7, 8};
  REQUIRE(sink->write(f, 0) == WriteResult::Ok);
  can_frame got{};
  REQUIRE(::read(probe, &got, sizeof got) == static_cast<ssize_t>(sizeof got));
  CHECK(got.can_id == 0x305);
  CHECK(got.len == 8);
  CHECK(got.data[7] == 8);
  ::close(probe);
}
