// cfear serve's FakeRadar on real loopback sockets: protocol order, content, pacing, clients,
// loop, stop, and every fault switch.
#include <catch2/catch.hpp>

#include <thread>

#include "colossus_client.hpp"
#include "server_thread.hpp"

using namespace cfear;
using cfear::navtech::MessageType;
using test::ColossusClient;
using test::ReceivedMessage;
using test::ServerThread;
using test::until_eof;
using test::SynthRadar;

namespace {
std::function<bool(const std::vector<ReceivedMessage>&)> until_fft(std::size_t n) {
  return [n](const std::vector<ReceivedMessage>& m) {
    std::size_t c = 0;
    for (const auto& x : m) c += x.type == static_cast<std::uint8_t>(MessageType::FftData);
    return c >= n;
  };
}
}  // namespace

TEST_CASE("serve sends the configuration first and streams only after start_fft_data") {
  const SynthRadar radar;
  ServerThread server(test::fast_options(), radar, 3);
  ColossusClient client(server.port());
  client.receive([](const auto& m) { return !m.empty(); }, 2.0);
  REQUIRE_FALSE(client.messages.empty());
  const ReceivedMessage& config = client.messages[0];
  REQUIRE(config.type == static_cast<std::uint8_t>(MessageType::Configuration));
  CHECK(config.config.azimuth_samples == 100);
  CHECK(config.config.range_in_bins == 64);
  CHECK(config.config.encoder_size == 5600);
  CHECK(config.config.bin_size == 438);
  CHECK(config.config.rotation_speed_mhz == 4000);
  CHECK(config.config.packet_rate == 400);
  client.receive(until_fft(1), 0.3);  // nothing streams before start
  CHECK(client.count(MessageType::FftData) == 0);

  client.send_command(MessageType::StartFftData, 0);  // some clients send version 0
  client.receive(until_eof, 5.0);
  CHECK(client.eof());  // the server closes at the end of a source without --loop
  const auto fft = client.fft();
  REQUIRE(fft.size() == 300);
  std::size_t bad = 0;
  for (std::size_t i = 0; i < fft.size(); ++i) {
    const auto rot = static_cast<std::uint32_t>(i / 100), az = static_cast<std::uint32_t>(i % 100);
    bad += fft[i].sweep != i || fft[i].azimuth != radar.ticks(az) || fft[i].stamp_ns != radar.stamp(rot, az) ||
           fft[i].bin3 != SynthRadar::bin_value(rot, az, 3);
  }
  CHECK(bad == 0);
  CHECK(client.decoder_stats().rejected == 0);
  CHECK(client.decoder_stats().bytes_skipped == 0);
  const auto stats = server.stop();
  CHECK(stats.scans == 3);
  CHECK(stats.packets == 300);
}

TEST_CASE("serve paces in real time and sends keep-alives about once a second") {
  const SynthRadar radar;  // 100 azimuths at 4 Hz: 2.5 ms per packet
  serve::FakeRadarOptions o;
  o.realtime = true;
  o.loop = true;  // keeps serving, so the idle client stays connected long enough
  ServerThread server(o, radar, 2);
  ColossusClient idle(server.port());  // never starts: only configuration and keep-alives
  ColossusClient client(server.port());
  client.send_command(MessageType::StartFftData);
  client.receive(until_fft(200), 5.0);
  const auto fft = client.fft();
  REQUIRE(fft.size() >= 200);
  // Spread over the rotation, not sent in a burst: first to last packet of rotation 0 spans
  // most of its 250 ms; both rotations take about half a second.
  const double rotation0 = fft[99].t - fft[0].t;
  const double both = fft[199].t - fft[0].t;
  CHECK(rotation0 > 0.2);
  CHECK(rotation0 < 0.5);
  CHECK(both > 0.45);
  CHECK(both < 1.5);
  // Packets arrive within a few ms of their slot.
  std::size_t late = 0;
  for (std::size_t i = 0; i < 200; ++i) late += fft[i].t - fft[0].t > 0.0025 * static_cast<double>(i) + 0.1;
  CHECK(late == 0);
  idle.receive([](const auto& m) {
    std::size_t k = 0;
    for (const auto& x : m) k += x.type == static_cast<std::uint8_t>(MessageType::KeepAlive);
    return k >= 1;
  }, 3.0);
  REQUIRE(idle.count(MessageType::KeepAlive) >= 1);
  CHECK(idle.count(MessageType::FftData) == 0);
  for (const auto& m : idle.messages)
    if (m.type == static_cast<std::uint8_t>(MessageType::KeepAlive)) {
      CHECK(m.t > 0.8);
      CHECK(m.t < 1.5);
      break;
    }
}

TEST_CASE("serve streams to several clients and refuses more than max_clients") {
  const SynthRadar radar;
  serve::FakeRadarOptions o;  // real time, so the second client joins while the stream runs
  o.max_clients = 2;
  ServerThread server(o, radar, 3);
  ColossusClient a(server.port()), b(server.port());
  a.receive([](const auto& m) { return !m.empty(); }, 2.0);
  b.receive([](const auto& m) { return !m.empty(); }, 2.0);
  ColossusClient refused(server.port());
  refused.receive(until_eof, 2.0);
  CHECK(refused.eof());
  CHECK(refused.messages.empty());
  b.send_command(MessageType::StartFftData);
  a.send_command(MessageType::StartFftData);
  std::thread ta([&] { a.receive(until_eof, 5.0); });
  b.receive(until_eof, 5.0);
  ta.join();
  const auto fa = a.fft(), fb = b.fft();
  // b started first and gets everything; a joined a moment later and gets the same suffix.
  REQUIRE(fb.size() == 300);
  REQUIRE(fa.size() > 0);
  REQUIRE(fa.size() <= fb.size());
  const std::size_t off = fb.size() - fa.size();
  std::size_t differ = 0;
  for (std::size_t i = 0; i < fa.size(); ++i) differ += fa[i].sweep != fb[off + i].sweep || fa[i].bin3 != fb[off + i].bin3;
  CHECK(differ == 0);
  const auto stats = server.stop();
  CHECK(stats.clients_refused == 1);
}

TEST_CASE("serve loops with increasing stamps and stops cleanly on request") {
  const SynthRadar radar;
  serve::FakeRadarOptions o = test::fast_options();
  o.loop = true;
  ServerThread server(o, radar, 2);
  ColossusClient client(server.port());
  client.send_command(MessageType::StartFftData);
  client.receive(until_fft(550), 5.0);
  const auto fft = client.fft();
  REQUIRE(fft.size() >= 550);
  std::size_t backwards = 0;
  for (std::size_t i = 1; i < fft.size(); ++i) backwards += fft[i].stamp_ns <= fft[i - 1].stamp_ns;
  CHECK(backwards == 0);
  CHECK(fft[200].stamp_ns - fft[199].stamp_ns == fft[100].stamp_ns - fft[99].stamp_ns);  // seamless
  const auto t = std::chrono::steady_clock::now();
  const auto stats = server.stop();
  CHECK(std::chrono::steady_clock::now() - t < std::chrono::milliseconds(500));
  CHECK(stats.loops >= 2);
  client.receive(until_eof, 2.0);
  CHECK(client.eof());
}

TEST_CASE("fault: drop the connection after N packets") {
  serve::FakeRadarOptions o = test::fast_options();
  o.faults.drop_after = 50;
  ServerThread server(o, SynthRadar{}, 3);
  ColossusClient client(server.port());
  client.send_command(MessageType::StartFftData);
  client.receive(until_eof, 5.0);
  CHECK(client.eof());
  CHECK(client.count(MessageType::FftData) == 50);
  // A reconnecting client gets the configuration again and the rest of the stream.
  ColossusClient again(server.port());
  again.send_command(MessageType::StartFftData);
  again.receive(until_eof, 5.0);
  REQUIRE(again.messages.size() > 1);
  CHECK(again.messages[0].type == static_cast<std::uint8_t>(MessageType::Configuration));
  const auto fft = again.fft();
  REQUIRE(fft.size() == 250);
  CHECK(fft[0].sweep == 50);
}

TEST_CASE("fault: garbage between packets is skipped by a resynchronising decoder") {
  serve::FakeRadarOptions o = test::fast_options();
  o.faults.garbage_every = 10;
  ServerThread server(o, SynthRadar{}, 3);
  ColossusClient client(server.port());
  client.send_command(MessageType::StartFftData);
  client.receive(until_eof, 5.0);
  CHECK(client.count(MessageType::FftData) == 300);
  CHECK(client.decoder_stats().bytes_skipped >= 30 * 20);
  CHECK(client.decoder_stats().resyncs >= 30);
  CHECK(server.stop().faults_injected == 30);
}

TEST_CASE("fault: a truncated message costs the client at most a few packets") {
  serve::FakeRadarOptions o = test::fast_options();
  o.faults.truncate_at = 20;
  ServerThread server(o, SynthRadar{}, 3);
  ColossusClient client(server.port());
  client.send_command(MessageType::StartFftData);
  client.receive(until_eof, 5.0);
  const auto n = client.count(MessageType::FftData);
  CHECK(n < 300);  // packet 20 is gone, and what its header swallowed
  CHECK(n >= 295);
  CHECK(client.decoder_stats().resyncs + client.decoder_stats().rejected >= 1);
}

TEST_CASE("fault: stall sends nothing for the given time") {
  serve::FakeRadarOptions o = test::fast_options();
  o.faults.stall_at = 30;
  o.faults.stall_ms = 400;
  ServerThread server(o, SynthRadar{}, 2);
  ColossusClient client(server.port());
  client.send_command(MessageType::StartFftData);
  client.receive(until_eof, 5.0);
  const auto fft = client.fft();
  REQUIRE(fft.size() == 200);
  CHECK(fft[30].t - fft[29].t > 0.35);
  CHECK(fft[29].t - fft[0].t < 0.2);
}

TEST_CASE("fault: sweep counter reset, duplicated and reordered packets") {
  serve::FakeRadarOptions o = test::fast_options();
  o.faults.reset_sweep_at = 40;
  o.faults.duplicate_every = 25;
  o.faults.reorder_every = 60;
  ServerThread server(o, SynthRadar{}, 2);
  ColossusClient client(server.port());
  client.send_command(MessageType::StartFftData);
  client.receive(until_eof, 5.0);
  const auto fft = client.fft();
  CHECK(fft.size() == 200 + 8);  // packets 25, 50, …, 200 twice
  std::vector<std::uint16_t> sweeps;
  for (const auto& m : fft) sweeps.push_back(m.sweep);
  // Packet 25 (sweep 24) appears twice in a row; later packets shift by one place.
  CHECK(sweeps[24] == 24);
  CHECK(sweeps[25] == 24);
  // Sweep counters 0..38 for packets 1..39, then 0 again from packet 40 (index 40 after the dup).
  CHECK(sweeps[39] == 38);
  CHECK(sweeps[40] == 0);
  // Packet 60 (sweep 20 after the reset) is sent after packet 61.
  const auto at = std::find(sweeps.begin() + 40, sweeps.end(), std::uint16_t{20}) - sweeps.begin();
  CHECK(sweeps[static_cast<std::size_t>(at) - 1] == 21);
  CHECK(sweeps[static_cast<std::size_t>(at) - 2] == 19);
}
