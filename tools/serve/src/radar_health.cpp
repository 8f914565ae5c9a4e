#include "cfear/serve/radar_health.hpp"

#include <algorithm>
#include <cmath>

#include "cfear/navtech/configuration_data.hpp"
#include "cfear/navtech/encode.hpp"
#include "cfear/navtech/health.hpp"

namespace cfear::serve {

namespace nt = cfear::navtech;

namespace {
constexpr const char* kMac = "02:cf:ea:00:00:01";  // locally administered: not a real vendor's
constexpr double kRateTolerance = 0.05;            // a rate off by more is UNHEALTHY

std::uint16_t clamp_u16(double v) {
  return static_cast<std::uint16_t>(std::clamp(std::lround(v), 0L, 65535L));
}

nt::HealthInfo info(float value, nt::HealthStatus status) {
  nt::HealthInfo h;
  h.value = value;
  h.status = static_cast<std::int32_t>(status);
  return h;
}

nt::HealthInfo rate_info(double value, double expected) {
  const bool ok = expected > 0 && std::abs(value - expected) <= kRateTolerance * expected;
  nt::HealthInfo h = info(static_cast<float>(value), ok ? nt::HealthStatus::Healthy : nt::HealthStatus::Unhealthy);
  h.min_value = static_cast<float>(expected * (1.0 - kRateTolerance));
  h.max_value = static_cast<float>(expected * (1.0 + kRateTolerance));
  return h;
}
}  // namespace

Announced announced_rates(const datasets::SensorInfo& s, double speed) {
  Announced a;
  a.rotation_mhz = clamp_u16(s.rotation_hz * speed * 1000.0);
  a.packet_rate = clamp_u16(s.azimuths * s.rotation_hz * speed);
  return a;
}

std::vector<std::uint8_t> configuration_data(const datasets::SensorInfo& s) {
  nt::ConfigurationData d;
  d.model.emplace();
  d.model->name = s.model;
  d.model->range_in_metres = static_cast<float>(s.bins * s.range_resolution_m);
  d.mac_address = kMac;
  d.software_versions.emplace();
  d.software_versions->firmware = "cfear-serve";
  d.module_serial_number = "CFEAR-SERVE";
  d.radar_unique_id = "cfear-serve";
  d.data_width = 8;  // the packetizer sends type 30
  d.range_resolution_metres = static_cast<float>(s.range_resolution_m);
  d.radar_features = nt::kFeatureNonContouredData;  // 140 is served like 21
  std::vector<std::uint8_t> out(nt::configuration_data_size(d));
  out.resize(nt::encode_configuration_data(out, d));
  return out;
}

std::vector<std::uint8_t> health_message(const datasets::SensorInfo& s, double speed, const HealthFaults& f,
                                         const HealthInputs& in) {
  const Announced a = announced_rates(s, speed);
  const double expected_hz = a.rotation_mhz * 1e-3;
  const double rotation_hz = f.rotation_hz > 0 ? f.rotation_hz : expected_hz;
  const bool unhealthy = f.unhealthy_at != 0 && in.packets >= f.unhealthy_at;
  const bool transmitting = !(f.not_transmitting_at != 0 && in.packets >= f.not_transmitting_at);

  nt::Health h;
  h.die_temperature = unhealthy ? info(95.0F, nt::HealthStatus::Unhealthy) : info(48.0F, nt::HealthStatus::Healthy);
  h.soc_temperature = info(52.0F, nt::HealthStatus::Healthy);
  h.vco_temperature = info(41.0F, nt::HealthStatus::Healthy);
  h.ambient_temperature = info(25.0F, nt::HealthStatus::Healthy);
  h.rotation = rate_info(rotation_hz, expected_hz);
  // Packets per rotation are fixed by the encoder: the packet rate follows the rotation.
  h.packet_rate = rate_info(rotation_hz * s.azimuths, a.packet_rate);
  h.rf_health_check = info(1.0F, nt::HealthStatus::Healthy);
  h.motor_current = info(0.8F, nt::HealthStatus::Healthy);
  h.transmitting = transmitting;
  h.expected_rotation_mhz = a.rotation_mhz;
  h.expected_packet_rate = a.packet_rate;
  h.mac_address = kMac;
  h.encoder_error_count = 0;
  h.system_uptime_s = static_cast<float>(in.uptime_s);
  h.software_uptime = static_cast<std::uint64_t>(in.uptime_s);
  h.total_uptime = static_cast<std::uint64_t>(in.uptime_s);
  h.max_clients_allowed = static_cast<std::int32_t>(in.max_clients);
  for (const std::string& p : in.peers) {
    if (h.ip_client_count < nt::kMaxIpClientsKept) h.ip_clients[h.ip_client_count] = p;
    ++h.ip_client_count;
  }
  h.ip_client_count = std::min<std::uint32_t>(h.ip_client_count, nt::kMaxIpClientsKept);
  h.expected_rx_packet_rate = a.packet_rate;

  const std::size_t body = nt::health_size(h);
  std::vector<std::uint8_t> out(nt::kHeaderSize + body);
  nt::Header header;
  header.type = static_cast<std::uint8_t>(nt::MessageType::Health);
  header.payload_length = static_cast<std::uint32_t>(body);
  nt::encode_header(out, header);
  nt::encode_health(std::span(out).subspan(nt::kHeaderSize), h);
  return out;
}

}  // namespace cfear::serve
