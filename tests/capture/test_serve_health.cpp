// cfear serve as a radar that describes itself: the ConfigurationData protobuf (consistent with
// the data served, rates scaled by --speed), Health at 1 Hz after start_health_msgs (23) until
// 24, start_non_contour_fft_data (140) served like 21, and the health fault switches.
#include <catch2/catch.hpp>

#include <cmath>

#include "cfear/navtech/configuration_data.hpp"
#include "cfear/navtech/health.hpp"
#include "colossus_client.hpp"
#include "server_thread.hpp"

using namespace cfear;
using cfear::navtech::MessageType;
using test::ColossusClient;
using test::ReceivedMessage;
using test::ServerThread;
using test::SynthRadar;

namespace {
std::function<bool(const std::vector<ReceivedMessage>&)> until(MessageType type, std::size_t n) {
  return [type, n](const std::vector<ReceivedMessage>& m) {
    std::size_t c = 0;
    for (const auto& x : m) c += x.type == static_cast<std::uint8_t>(type);
    return c >= n;
  };
}
std::vector<navtech::Health> healths(const ColossusClient& c) {
  std::vector<navtech::Health> out;
  for (const auto& m : c.messages) {
    if (m.type != static_cast<std::uint8_t>(MessageType::Health)) continue;
    navtech::Health h;
    REQUIRE(navtech::decode_health(m.payload, h) == protobuf::Error::None);
    out.push_back(h);
  }
  return out;
}
std::vector<double> health_times(const ColossusClient& c) {
  std::vector<double> t;
  for (const auto& m : c.messages)
    if (m.type == static_cast<std::uint8_t>(MessageType::Health)) t.push_back(m.t);
  return t;
}
serve::FakeRadarOptions realtime(double speed = 1.0) {
  serve::FakeRadarOptions o;
  o.realtime = true;
  o.loop = true;
  o.speed = speed;
  return o;
}
}  // namespace

TEST_CASE("serve's configuration carries a ConfigurationData consistent with the data, rates scaled by --speed") {
  SynthRadar radar;
  radar.bin_size = 595;  // the source's 0.0595 m: the protobuf carries it exactly
  ServerThread server(realtime(2.0), radar, 2);
  ColossusClient client(server.port());
  client.receive(until(MessageType::Configuration, 1), 3.0);
  REQUIRE(client.count(MessageType::Configuration) == 1);
  const ReceivedMessage& m = client.messages[0];
  CHECK(m.config.rotation_speed_mhz == 8000);  // 4 Hz source at --speed 2
  CHECK(m.config.packet_rate == 800);          // 100 azimuths x 8 Hz
  CHECK(m.config.bin_size == 595);
  navtech::Configuration c;
  REQUIRE(navtech::decode_configuration(m.payload, 65535, c) == navtech::DecodeError::None);
  REQUIRE_FALSE(c.protobuf.empty());
  navtech::ConfigurationData d;
  REQUIRE(navtech::decode_configuration_data(c.protobuf, d) == protobuf::Error::None);
  REQUIRE(d.range_resolution_metres);
  CHECK(*d.range_resolution_metres == static_cast<float>(0.0595));
  CHECK(d.data_width == 8);
  REQUIRE(d.model);
  CHECK(d.model->name == "synthetic");
  REQUIRE(d.model->range_in_metres);
  CHECK(*d.model->range_in_metres == Approx(64 * 0.0595));
  CHECK(d.radar_features == navtech::kFeatureNonContouredData);
  CHECK(d.skipped_fields == 0);
  // The fixed bytes and the protobuf agree (within rounding): a client would not warn.
  CHECK_FALSE(navtech::read_configuration(c).bin_size.disagrees);
}

TEST_CASE("serve answers start_health_msgs with Health at about 1 Hz and stops at stop_health_msgs") {
  const SynthRadar radar;
  ServerThread server(realtime(), radar, 2);
  ColossusClient client(server.port());
  client.receive(until(MessageType::Health, 1), 1.5);
  CHECK(client.count(MessageType::Health) == 0);  // not before 23
  client.send_command(MessageType::StartHealthMsgs);
  client.receive(until(MessageType::Health, 3), 5.0);
  const auto t = health_times(client);
  REQUIRE(t.size() >= 3);
  for (std::size_t i = 1; i < t.size(); ++i) CHECK(t[i] - t[i - 1] == Approx(1.0).margin(0.25));
  const auto h = healths(client);
  const navtech::HealthSummary s = navtech::summarize(h.back());
  CHECK(s.worst == navtech::HealthStatus::Healthy);
  CHECK(s.transmitting == true);
  CHECK(s.expected_rotation_hz == Approx(4.0F));
  CHECK(s.rotation_hz == Approx(4.0F));
  CHECK(s.expected_packet_rate == 400U);
  CHECK(s.packet_rate == Approx(400.0F));
  CHECK(s.encoder_errors == 0);
  REQUIRE(s.hottest_c);
  CHECK(*s.hottest_c < 60.0F);
  CHECK(h.back().ip_client_count == 1);
  client.send_command(MessageType::StopHealthMsgs);
  client.receive(until(MessageType::Health, t.size() + 1), 0.3);  // one may be in flight
  const std::size_t after_stop = client.count(MessageType::Health);
  client.receive(until(MessageType::Health, after_stop + 1), 2.0);
  CHECK(client.count(MessageType::Health) == after_stop);
}

TEST_CASE("serve streams after start_non_contour_fft_data (140) as after start_fft_data") {
  const SynthRadar radar;
  serve::FakeRadarOptions o;
  o.realtime = false;
  ServerThread server(o, radar, 2);
  ColossusClient client(server.port());
  client.send_command(MessageType::StartNonContourFftData);
  client.receive([](const auto&) { return false; }, 5.0);
  CHECK(client.count(MessageType::FftData) == 200);
}

TEST_CASE("serve's health fault switches: unhealthy, not transmitting, rotation rate") {
  const SynthRadar radar;  // 400 packets/s
  serve::FakeRadarOptions o = realtime();
  SECTION("--health-unhealthy-at") {
    o.health_faults.unhealthy_at = 200;  // after ~0.5 s of streaming
  }
  SECTION("--not-transmitting-at") {
    o.health_faults.not_transmitting_at = 200;
  }
  SECTION("--rotation-hz") {
    o.health_faults.rotation_hz = 3.2;
  }
  ServerThread server(o, radar, 2);
  ColossusClient client(server.port());
  client.send_command(MessageType::StartFftData);
  client.send_command(MessageType::StartHealthMsgs);
  client.receive(until(MessageType::Health, 3), 5.0);
  const auto h = healths(client);
  REQUIRE(h.size() >= 3);
  const navtech::HealthSummary first = navtech::summarize(h.front());
  const navtech::HealthSummary last = navtech::summarize(h.back());
  if (o.health_faults.unhealthy_at) {
    CHECK(first.worst == navtech::HealthStatus::Healthy);  // sent at once, before packet 200
    CHECK(last.worst == navtech::HealthStatus::Unhealthy);
    CHECK(std::string(last.worst_name) == "die_temperature");
    CHECK(last.hottest_c == 95.0F);
    CHECK(last.transmitting == true);
  } else if (o.health_faults.not_transmitting_at) {
    CHECK(first.transmitting == true);
    CHECK(last.transmitting == false);
    CHECK(last.worst == navtech::HealthStatus::Healthy);
  } else {
    CHECK(last.rotation_hz == Approx(3.2F));
    CHECK(last.expected_rotation_hz == Approx(4.0F));
    CHECK(last.packet_rate == Approx(320.0F));
    CHECK(last.worst == navtech::HealthStatus::Unhealthy);
    CHECK(std::string(last.worst_name) == "rotation");
  }
}
