// What cfeard does with what a real radar sends beyond FFT data, over loopback with the fake
// radar of tests/daemon/support: the ConfigurationData protobuf (exact bin size), and Health
// messages (asked for with 23) -> CFEAR_RadarHealth / CFEAR_RadarRates on CAN, STATUS=, and the
// GPIO fault rule. A radar that never sends Health is "unknown", not a fault.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <memory>

#include "cfear/daemon/config.hpp"
#include "cfear/navtech/configuration_data.hpp"
#include "cfear/navtech/health.hpp"
#include "support/daemon_harness.hpp"
#include "support/fake_radar.hpp"
#include "support/synthetic_scans.hpp"

using namespace cfear::test;
using cfear::daemon::parse_config;
namespace nt = cfear::navtech;
namespace cc = cfear::can;

namespace {
std::vector<std::uint8_t> protobuf_with_bin_size(float metres) {
  nt::ConfigurationData d;
  d.model.emplace();
  d.model->name = "CIR204-H";
  d.module_serial_number = "SN42";
  d.data_width = 8;
  d.range_resolution_metres = metres;
  std::vector<std::uint8_t> out(nt::configuration_data_size(d));
  out.resize(nt::encode_configuration_data(out, d));
  return out;
}

nt::HealthInfo info(float value, nt::HealthStatus status) {
  nt::HealthInfo h;
  h.value = value;
  h.status = static_cast<std::int32_t>(status);
  return h;
}
nt::Health health(bool unhealthy) {
  nt::Health h;
  h.die_temperature = info(unhealthy ? 91.5F : 47.0F, unhealthy ? nt::HealthStatus::Unhealthy : nt::HealthStatus::Healthy);
  h.ambient_temperature = info(22.0F, nt::HealthStatus::Healthy);
  h.rotation = info(unhealthy ? 3.2F : 4.0F, unhealthy ? nt::HealthStatus::Unhealthy : nt::HealthStatus::Healthy);
  h.packet_rate = info(unhealthy ? 1280.0F : 1600.0F, nt::HealthStatus::Healthy);
  h.transmitting = true;
  h.expected_rotation_mhz = 4000;
  h.expected_packet_rate = 1600;
  h.encoder_error_count = unhealthy ? 7 : 0;
  return h;
}
}  // namespace

TEST_CASE("cfeard takes the bin size from the ConfigurationData protobuf, and flags a disagreement") {
  const SyntheticWorld w;  // fixed bytes: its resolution rounded to 0.1 mm
  const bool disagree = GENERATE(false, true);
  CAPTURE(disagree);
  const float exact = static_cast<float>(w.resolution_m) + (disagree ? 0.001F : 0.00002F);
  FakeRadar radar([&](RadarSession& r) {
    nt::Configuration c = FakeRadar::configuration(w);
    const auto pb = protobuf_with_bin_size(exact);
    c.protobuf = pb;
    if (!r.send_configuration(c) || !r.wait_start()) return;
    r.linger();
  });
  RunningDaemon d(parse_config(test_config_text(radar.port(), "")));
  REQUIRE(wait_for([&] { return d.counters().bin_size_pm.load() != 0; }, 10000));
  CHECK(d.counters().bin_size_from_protobuf.load());
  CHECK(d.counters().bin_size_pm.load() == static_cast<std::uint64_t>(std::llround(static_cast<double>(exact) * 1e12)));
  CHECK(d.counters().config_protobuf_problems.load() == (disagree ? 1U : 0U));
}

TEST_CASE("cfeard without a protobuf keeps the fixed bytes' bin size") {
  const SyntheticWorld w;
  FakeRadar radar([&](RadarSession& r) {
    if (!r.send_configuration(FakeRadar::configuration(w)) || !r.wait_start()) return;
    r.linger();
  });
  RunningDaemon d(parse_config(test_config_text(radar.port(), "")));
  REQUIRE(wait_for([&] { return d.counters().bin_size_pm.load() != 0; }, 10000));
  CHECK_FALSE(d.counters().bin_size_from_protobuf.load());
  CHECK(d.counters().bin_size_pm.load() ==
        static_cast<std::uint64_t>(std::llround(static_cast<double>(std::lround(w.resolution_m * 1e4)) * 1e8)));
}

TEST_CASE("radar Health reaches CAN, STATUS and the GPIO fault rule; no Health is unknown, not a fault") {
  const SyntheticWorld w;
  const std::string log = temp_path("health.log");
  std::atomic<int> phase{0};  // 0: no health yet, 1: healthy, 2: unhealthy
  std::atomic<bool> asked{false};
  std::atomic<cfear::daemon::Daemon*> daemon{nullptr};
  // The script reads the daemon's counters: the radar (its thread) must end before the daemon.
  auto radar = std::make_unique<FakeRadar>([&](RadarSession& r) {
    if (!r.send_configuration(FakeRadar::configuration(w))) return;
    if (!r.wait_commands({nt::MessageType::StartFftData, nt::MessageType::StartHealthMsgs})) return;
    asked = true;
    wait_for([&] { return daemon.load() != nullptr; }, 5000);
    for (std::uint32_t k = 0; !r.stopping(); ++k) {
      if (phase.load() > 0 && !r.send_health(health(phase.load() == 2))) return;
      if (!r.send_scan(w.scan(k % 40))) return;
      const std::uint64_t want = daemon.load()->counters().scans_seen() + 1;
      if (!r.wait_alive([&] { return daemon.load()->counters().scans_seen() >= want; }, 30000)) return;
    }
  });
  auto config = parse_config(test_config_text(radar->port(), log, "[gpio]\nfault_on_radar_unhealthy = true\n"));
  cfear::gpio::FakeOutputs gpio;
  cfear::daemon::DaemonOptions options;
  options.gpio = &gpio;
  {
    RunningDaemon d(config, std::move(options));
    daemon.store(&*d);
    REQUIRE(wait_for([&] { return asked.load(); }, 10000));  // 23 was sent after the configuration
    // No Health yet: unknown, and odometry alone decides the fault line.
    REQUIRE(wait_for([&] { return d.counters().processed.load() >= 4 && !gpio.fault(); }, 60000));
    CHECK_THAT(d->status_line(), Catch::Contains("radar-health=unknown"));
    phase = 1;
    REQUIRE(wait_for([&] { return d->status_line().find("radar-health=HEALTHY") != std::string::npos; }, 10000));
    CHECK_FALSE(gpio.fault());
    phase = 2;
    REQUIRE(wait_for([&] { return d->status_line().find("radar-health=UNHEALTHY") != std::string::npos; }, 10000));
    CHECK_THAT(d->status_line(), Catch::Contains("rotation 3.20 Hz, expected 4.00"));
    CHECK_THAT(d->status_line(), Catch::Contains("worst DIE_TEMPERATURE"));
    CHECK(wait_for([&] { return gpio.fault(); }, 2000));  // the rule: an UNHEALTHY radar asserts the fault
    CHECK(d.counters().health_rejected.load() == 0);
    radar.reset();
    CHECK(d.stop() == 0);
  }
  const DecodedLog decoded = decode_candump(log);
  CHECK(decoded.stats.bad_crc == 0);
  REQUIRE_FALSE(decoded.sets.empty());
  CHECK(decoded.sets.front().radar_health == cc::RadarHealth::Unknown);
  CHECK(std::isnan(decoded.sets.front().radar_rotation_hz));
  bool saw_healthy = false;
  for (const auto& s : decoded.sets) saw_healthy = saw_healthy || s.radar_health == cc::RadarHealth::Healthy;
  CHECK(saw_healthy);
  const cc::OdometrySet& last = decoded.sets.back();
  CHECK(last.radar_health == cc::RadarHealth::Unhealthy);
  REQUIRE(last.radar_worst_field);
  CHECK(*last.radar_worst_field == cc::HealthField::DieTemperature);
  CHECK(last.radar_transmitting == true);
  CHECK(last.radar_rotation_hz == Approx(3.2).margin(0.005));
  CHECK(last.radar_expected_rotation_hz == Approx(4.0).margin(0.005));
  CHECK(last.radar_packet_rate == Approx(1280).margin(1));
  CHECK(last.radar_expected_packet_rate == Approx(1600).margin(1));
  CHECK(last.radar_encoder_errors == 7U);
  CHECK(last.radar_hottest_c == Approx(91.5).margin(0.05));
  std::remove(log.c_str());
}

TEST_CASE("with fault_on_radar_unhealthy off, an unhealthy radar does not assert the fault line") {
  const SyntheticWorld w;
  std::atomic<cfear::daemon::Daemon*> daemon{nullptr};
  auto radar = std::make_unique<FakeRadar>([&](RadarSession& r) {
    if (!r.send_configuration(FakeRadar::configuration(w))) return;
    if (!r.wait_commands({nt::MessageType::StartFftData, nt::MessageType::StartHealthMsgs})) return;
    wait_for([&] { return daemon.load() != nullptr; }, 5000);
    for (std::uint32_t k = 0; !r.stopping(); ++k) {
      if (!r.send_health(health(true)) || !r.send_scan(w.scan(k % 40))) return;
      const std::uint64_t want = daemon.load()->counters().scans_seen() + 1;
      if (!r.wait_alive([&] { return daemon.load()->counters().scans_seen() >= want; }, 30000)) return;
    }
  });
  cfear::gpio::FakeOutputs gpio;
  cfear::daemon::DaemonOptions options;
  options.gpio = &gpio;
  RunningDaemon d(parse_config(test_config_text(radar->port(), "")), std::move(options));
  daemon.store(&*d);
  REQUIRE(wait_for([&] { return d.counters().processed.load() >= 4 && d.counters().health_messages.load() >= 4; },
                   60000));
  CHECK_THAT(d->status_line(), Catch::Contains("radar-health=UNHEALTHY"));
  CHECK(wait_for([&] { return !gpio.fault(); }, 3000));
  radar.reset();  // before the daemon its script reads
}
