#pragma once
// The Health protobuf a Colossus radar sends (message type 40, payload = the serialised message)
// about once a second after a client sends start_health_msgs (23). Field numbers are in
// docs/navtech-protocol.md. Same decoding rules as configuration_data.hpp: no allocation, views
// into the caller's bytes, unknown fields skipped by wire type, presence kept.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "cfear/protobuf/wire.hpp"

namespace cfear::navtech {

// HealthInfo.status. Values outside 0..3 are kept raw and treated as Unknown.
enum class HealthStatus : std::uint8_t { Unhealthy = 0, Warning = 1, Healthy = 2, Unknown = 3 };
const char* to_string(HealthStatus status) noexcept;
HealthStatus health_status_from_raw(std::int32_t raw) noexcept;

struct HealthInfo {
  std::optional<float> min_value;              // 1
  std::optional<float> max_value;              // 2
  std::optional<float> value;                  // 3
  std::optional<float> delta;                  // 4
  std::optional<std::int32_t> status;          // 5, raw HealthStatus
  std::optional<std::int32_t> warn_allowance;  // 6
  std::optional<std::int32_t> alarm_allowance; // 7
  std::optional<std::int32_t> clear_allowance; // 8

  HealthStatus status_or_unknown() const noexcept {
    return status ? health_status_from_raw(*status) : HealthStatus::Unknown;
  }
};

inline constexpr std::size_t kMaxIpClientsKept = 4;  // a radar serves at most 3

struct Health {
  std::optional<HealthInfo> die_temperature;       // 1
  std::optional<HealthInfo> soc_temperature;       // 2
  std::optional<HealthInfo> vco_temperature;       // 3
  std::optional<HealthInfo> ambient_temperature;   // 4
  std::optional<HealthInfo> rotation;              // 5 (value in Hz)
  std::optional<HealthInfo> packet_rate;           // 6 (value in packets/s)
  std::optional<HealthInfo> rf_health_check;       // 7
  std::optional<bool> transmitting;                // 8
  std::optional<std::uint32_t> expected_rotation_mhz;   // 9
  std::optional<std::uint32_t> expected_packet_rate;    // 10
  std::optional<std::string_view> mac_address;     // 11
  std::optional<std::int32_t> encoder_error_count; // 12
  std::optional<float> system_uptime_s;            // 13
  std::optional<HealthInfo> motor_current;         // 14
  std::optional<std::uint64_t> software_uptime;    // 15
  std::optional<std::uint64_t> total_uptime;       // 16
  std::optional<std::span<const std::uint8_t>> network_state;  // 17, kept opaque
  std::optional<std::int32_t> max_clients_allowed; // 18
  std::array<std::string_view, kMaxIpClientsKept> ip_clients{};  // 19 (repeated)
  std::uint32_t ip_client_count = 0;               // all occurrences; the first few are kept
  std::optional<std::uint32_t> expected_rx_packet_rate;  // 20
  std::optional<std::uint32_t> uplink_errors;      // 21
  std::optional<std::uint32_t> downlink_errors;    // 22
  std::optional<std::uint32_t> uplink_missed;      // 23
  std::optional<std::uint32_t> downlink_missed;    // 24
  std::uint32_t skipped_fields = 0;                // unknown or mistyped fields, all levels

  // The HealthInfo fields with their names, for summaries and logs.
  struct NamedInfo {
    const char* name;
    const std::optional<HealthInfo>* info;
  };
  std::array<NamedInfo, 8> infos() const noexcept {
    return {{{"die_temperature", &die_temperature}, {"soc_temperature", &soc_temperature},
             {"vco_temperature", &vco_temperature}, {"ambient_temperature", &ambient_temperature},
             {"rotation", &rotation}, {"packet_rate", &packet_rate},
             {"rf_health_check", &rf_health_check}, {"motor_current", &motor_current}}};
  }
};

protobuf::Error decode_health(std::span<const std::uint8_t> bytes, Health& out) noexcept;
std::size_t encode_health(std::span<std::uint8_t> out, const Health& health) noexcept;
std::size_t health_size(const Health& health) noexcept;

// What cfeard publishes from one Health message.
struct HealthSummary {
  HealthStatus worst = HealthStatus::Unknown;  // worst status over the HealthInfos present
  const char* worst_name = nullptr;            // which HealthInfo is worst (nullptr: none present)
  int worst_index = -1;                        // its index in Health::infos(), -1: none
  std::optional<bool> transmitting;
  std::optional<float> rotation_hz;            // rotation.value
  std::optional<float> expected_rotation_hz;   // expectedrotation / 1000
  std::optional<float> packet_rate;            // packet_rate.value
  std::optional<std::uint32_t> expected_packet_rate;
  std::optional<std::int32_t> encoder_errors;
  std::optional<float> hottest_c;              // max value of the four temperatures
  const char* hottest_name = nullptr;
};
// Severity order: Unhealthy < Warning < Healthy; Unknown only when nothing else is known.
HealthSummary summarize(const Health& health) noexcept;

}  // namespace cfear::navtech
