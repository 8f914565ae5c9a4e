// The fake radar's switches the soak (scripts/soak) relies on, on real loopback sockets: a radar
// clock step (forwards, backwards), a stamp origin that continues a radar clock across restarts,
// and scans_delivered, which counts what a client's assembler sees as rotations.
#include <catch2/catch.hpp>

#include "colossus_client.hpp"
#include "server_thread.hpp"

using namespace cfear;
using cfear::navtech::MessageType;
using test::ColossusClient;
using test::ReceivedMessage;
using test::ServerThread;
using test::until_eof;
using test::SynthRadar;

TEST_CASE("fault: the radar clock steps by clock_step_ms at packet N, once, in either direction") {
  for (const std::int64_t step_ms : {std::int64_t{180'000}, std::int64_t{-180'000}}) {
    serve::FakeRadarOptions o = test::fast_options();
    o.faults.clock_step_at = 150;
    o.faults.clock_step_ms = step_ms;
    ServerThread server(o, SynthRadar{}, 3);
    ColossusClient client(server.port());
    client.send_command(MessageType::StartFftData);
    client.receive(until_eof, 5.0);
    const auto fft = client.fft();
    REQUIRE(fft.size() == 300);
    const std::int64_t period = fft[1].stamp_ns - fft[0].stamp_ns;
    REQUIRE(period > 0);
    INFO("step " << step_ms << " ms");
    CHECK(fft[149].stamp_ns - fft[148].stamp_ns == period + step_ms * 1'000'000);  // packet 150
    CHECK(fft[148].stamp_ns - fft[147].stamp_ns == period);
    CHECK(fft[299].stamp_ns - fft[298].stamp_ns == period);  // it stays stepped, once
    const auto stats = server.stop();
    CHECK(stats.faults_injected == 1);
    CHECK(stats.last_stamp_ns == fft[299].stamp_ns);
  }
}

TEST_CASE("restamp with a stamp origin: the first packet carries the origin") {
  serve::FakeRadarOptions o = test::fast_options();
  o.restamp = true;
  o.stamp_origin_ns = 4'000'000'000'000'000'000;  // year 2096, far from the wall clock
  ServerThread server(o, SynthRadar{}, 2);
  ColossusClient client(server.port());
  client.send_command(MessageType::StartFftData);
  client.receive(until_eof, 5.0);
  const auto fft = client.fft();
  REQUIRE(fft.size() == 200);
  CHECK(fft[0].stamp_ns == o.stamp_origin_ns);
  CHECK(fft[199].stamp_ns > fft[0].stamp_ns);
}

TEST_CASE("scans_delivered: per connection, one per scan begun, one more after a sweep reset mid-scan") {
  SECTION("one client, no fault: every scan") {
    ServerThread server(test::fast_options(), SynthRadar{}, 3);
    ColossusClient client(server.port());
    client.send_command(MessageType::StartFftData);
    client.receive(until_eof, 5.0);
    CHECK(server.stop().scans_delivered == 3);
  }
  SECTION("a sweep reset in the middle of scan 2 splits it for the client's assembler") {
    serve::FakeRadarOptions o = test::fast_options();
    o.faults.reset_sweep_at = 150;  // packet 50 of the 100 of scan 2
    ServerThread server(o, SynthRadar{}, 3);
    ColossusClient client(server.port());
    client.send_command(MessageType::StartFftData);
    client.receive(until_eof, 5.0);
    CHECK(server.stop().scans_delivered == 4);
  }
  SECTION("a reconnect in the middle of a scan: its rest counts again on the new connection") {
    serve::FakeRadarOptions o = test::fast_options();
    o.faults.drop_after = 150;
    ServerThread server(o, SynthRadar{}, 3);
    ColossusClient first(server.port());
    first.send_command(MessageType::StartFftData);
    first.receive(until_eof, 5.0);
    ColossusClient again(server.port());
    again.send_command(MessageType::StartFftData);
    again.receive(until_eof, 5.0);
    CHECK(first.count(MessageType::FftData) + again.count(MessageType::FftData) == 300);
    CHECK(server.stop().scans_delivered == 2 + 2);  // scans 1-2 on the first, 2-3 on the second
  }
  SECTION("a client that closed while the radar was not scheduled is not counted for the next scan") {
    serve::FakeRadarOptions o = test::fast_options();
    o.faults.starve_at = 100;  // the last packet of scan 1
    o.faults.starve_ms = 400;
    ServerThread server(o, SynthRadar{}, 3);
    ColossusClient client(server.port());
    client.send_command(MessageType::StartFftData);
    client.receive([](const std::vector<ReceivedMessage>&) { return false; }, 0.2);  // within the starvation
    REQUIRE(client.count(MessageType::FftData) == 100);
    client.close();  // its end of stream waits, unread, until the radar runs again
    const auto stats = server.stop();
    CHECK(stats.faults_injected == 1);
    CHECK(stats.scans_delivered == 1);
  }
}
