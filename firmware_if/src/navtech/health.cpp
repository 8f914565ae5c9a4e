#include "cfear/navtech/health.hpp"

#include <cmath>

#include "pb_fields.hpp"

namespace cfear::navtech {

using protobuf::Error;
using protobuf::Field;
using protobuf::Reader;
using protobuf::WireType;
using protobuf::Writer;

const char* to_string(HealthStatus status) noexcept {
  switch (status) {
    case HealthStatus::Unhealthy: return "UNHEALTHY";
    case HealthStatus::Warning: return "WARNING";
    case HealthStatus::Healthy: return "HEALTHY";
    case HealthStatus::Unknown: return "UNKNOWN";
  }
  return "UNKNOWN";
}

HealthStatus health_status_from_raw(std::int32_t raw) noexcept {
  switch (raw) {
    case 0: return HealthStatus::Unhealthy;
    case 1: return HealthStatus::Warning;
    case 2: return HealthStatus::Healthy;
    default: return HealthStatus::Unknown;
  }
}

namespace {

Error decode_info(std::span<const std::uint8_t> bytes, HealthInfo& h, std::uint32_t& skipped) {
  return protobuf::for_each_field(bytes, skipped, [&h](const Field& f) {
    switch (f.number) {
      case 1: return pb::set(f, h.min_value);
      case 2: return pb::set(f, h.max_value);
      case 3: return pb::set(f, h.value);
      case 4: return pb::set(f, h.delta);
      case 5: return pb::set(f, h.status);
      case 6: return pb::set(f, h.warn_allowance);
      case 7: return pb::set(f, h.alarm_allowance);
      case 8: return pb::set(f, h.clear_allowance);
      default: return false;
    }
  });
}

void put_info(Writer& w, std::uint32_t n, const std::optional<HealthInfo>& info) {
  if (!info) return;
  const HealthInfo& h = *info;
  w.field_message(n, [&h](Writer& b) {
    pb::put(b, 1, h.min_value);
    pb::put(b, 2, h.max_value);
    pb::put(b, 3, h.value);
    pb::put(b, 4, h.delta);
    pb::put(b, 5, h.status);
    pb::put(b, 6, h.warn_allowance);
    pb::put(b, 7, h.alarm_allowance);
    pb::put(b, 8, h.clear_allowance);
  });
}

void encode_body(Writer& w, const Health& h) {
  put_info(w, 1, h.die_temperature);
  put_info(w, 2, h.soc_temperature);
  put_info(w, 3, h.vco_temperature);
  put_info(w, 4, h.ambient_temperature);
  put_info(w, 5, h.rotation);
  put_info(w, 6, h.packet_rate);
  put_info(w, 7, h.rf_health_check);
  pb::put(w, 8, h.transmitting);
  pb::put(w, 9, h.expected_rotation_mhz);
  pb::put(w, 10, h.expected_packet_rate);
  pb::put(w, 11, h.mac_address);
  pb::put(w, 12, h.encoder_error_count);
  pb::put(w, 13, h.system_uptime_s);
  put_info(w, 14, h.motor_current);
  pb::put(w, 15, h.software_uptime);
  pb::put(w, 16, h.total_uptime);
  pb::put(w, 17, h.network_state);
  pb::put(w, 18, h.max_clients_allowed);
  const std::uint32_t kept = h.ip_client_count < kMaxIpClientsKept
                                 ? h.ip_client_count
                                 : static_cast<std::uint32_t>(kMaxIpClientsKept);
  for (std::uint32_t i = 0; i < kept; ++i) w.field_string(19, h.ip_clients[i]);
  pb::put(w, 20, h.expected_rx_packet_rate);
  pb::put(w, 21, h.uplink_errors);
  pb::put(w, 22, h.downlink_errors);
  pb::put(w, 23, h.uplink_missed);
  pb::put(w, 24, h.downlink_missed);
}

}  // namespace

Error decode_health(std::span<const std::uint8_t> bytes, Health& h) noexcept {
  Reader r(bytes);
  Field f;
  while (!r.done()) {
    if (const Error e = r.next(f); e != Error::None) return e;
    bool ok = true;
    bool skipped = false;
    Error nested = Error::None;
    const auto info = [&](std::optional<HealthInfo>& slot) {
      nested = pb::set_nested(f, slot, skipped, [&h](auto b, HealthInfo& v) {
        return decode_info(b, v, h.skipped_fields);
      });
    };
    switch (f.number) {
      case 1: info(h.die_temperature); break;
      case 2: info(h.soc_temperature); break;
      case 3: info(h.vco_temperature); break;
      case 4: info(h.ambient_temperature); break;
      case 5: info(h.rotation); break;
      case 6: info(h.packet_rate); break;
      case 7: info(h.rf_health_check); break;
      case 8: ok = pb::set(f, h.transmitting); break;
      case 9: ok = pb::set(f, h.expected_rotation_mhz); break;
      case 10: ok = pb::set(f, h.expected_packet_rate); break;
      case 11: ok = pb::set(f, h.mac_address); break;
      case 12: ok = pb::set(f, h.encoder_error_count); break;
      case 13: ok = pb::set(f, h.system_uptime_s); break;
      case 14: info(h.motor_current); break;
      case 15: ok = pb::set(f, h.software_uptime); break;
      case 16: ok = pb::set(f, h.total_uptime); break;
      case 17: ok = pb::set(f, h.network_state); break;
      case 18: ok = pb::set(f, h.max_clients_allowed); break;
      case 19:
        ok = f.wire == WireType::LengthDelimited;
        if (ok) {
          if (h.ip_client_count < kMaxIpClientsKept) h.ip_clients[h.ip_client_count] = f.as_string();
          ++h.ip_client_count;
        }
        break;
      case 20: ok = pb::set(f, h.expected_rx_packet_rate); break;
      case 21: ok = pb::set(f, h.uplink_errors); break;
      case 22: ok = pb::set(f, h.downlink_errors); break;
      case 23: ok = pb::set(f, h.uplink_missed); break;
      case 24: ok = pb::set(f, h.downlink_missed); break;
      default: ok = false; break;
    }
    if (nested != Error::None) return nested;
    if (!ok || skipped) ++h.skipped_fields;
  }
  return Error::None;
}

std::size_t health_size(const Health& health) noexcept {
  Writer counter;
  encode_body(counter, health);
  return counter.size();
}

std::size_t encode_health(std::span<std::uint8_t> out, const Health& health) noexcept {
  return pb::write_into(out, [&health](Writer& w) { encode_body(w, health); });
}

namespace {
// Lower is worse; Unknown ranks above Healthy so that it never hides a known status.
int severity(HealthStatus s) {
  switch (s) {
    case HealthStatus::Unhealthy: return 0;
    case HealthStatus::Warning: return 1;
    case HealthStatus::Healthy: return 2;
    case HealthStatus::Unknown: return 3;
  }
  return 3;
}
}  // namespace

HealthSummary summarize(const Health& health) noexcept {
  HealthSummary s;
  const auto all = health.infos();
  for (std::size_t i = 0; i < all.size(); ++i) {
    const auto& info = *all[i].info;
    if (!info) continue;
    const HealthStatus st = info->status_or_unknown();
    if (s.worst_name == nullptr || severity(st) < severity(s.worst)) {
      s.worst = st;
      s.worst_name = all[i].name;
      s.worst_index = static_cast<int>(i);
    }
  }
  s.transmitting = health.transmitting;
  if (health.rotation && health.rotation->value) s.rotation_hz = *health.rotation->value;
  if (health.expected_rotation_mhz)
    s.expected_rotation_hz = static_cast<float>(*health.expected_rotation_mhz) * 1e-3F;
  if (health.packet_rate && health.packet_rate->value) s.packet_rate = *health.packet_rate->value;
  s.expected_packet_rate = health.expected_packet_rate;
  s.encoder_errors = health.encoder_error_count;
  const auto temps = health.infos();
  for (std::size_t i = 0; i < 4; ++i) {  // the four temperatures come first in infos()
    const auto& info = *temps[i].info;
    if (!info || !info->value || !std::isfinite(*info->value)) continue;
    if (!s.hottest_c || *info->value > *s.hottest_c) {
      s.hottest_c = *info->value;
      s.hottest_name = temps[i].name;
    }
  }
  return s;
}

}  // namespace cfear::navtech
