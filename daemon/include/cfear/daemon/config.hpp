#pragma once
// The daemon's whole configuration: one plain struct, loaded from one TOML file.
// config/cfeard.toml documents every key with its default and unit; the defaults below are
// the same values (a test checks that the documented file loads to exactly these).
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cfear/config.hpp"

namespace cfear::daemon {

struct RadarConfig {
  std::string source = "tcp";               // "tcp": the radar; "capture": replay the file `capture`
  std::string capture;                      // native capture, pcap/pcapng (TCP port `port`) or .colraw
  double capture_speed = 1.0;               // x real time by the capture's receive stamps; 0: as fast as odometry
  bool exit_at_end = true;                  // capture: stop (exit 0) once its last scan is published
  std::string address = "127.0.0.1";
  std::uint16_t port = 6317;
  std::uint32_t connect_timeout_ms = 2000;
  std::uint32_t silence_timeout_ms = 1000;  // no bytes for this long: reconnect
  std::uint32_t reconnect_min_ms = 100;     // first back-off delay, doubled per failure
  std::uint32_t reconnect_max_ms = 5000;    // back-off cap
  // rx wakes once this many bytes are queued (or the rotation's last packet is in); 0 = on
  // every packet
  std::uint32_t receive_batch_bytes = 1U << 20;
  bool request_health = true;               // send start_health_msgs (23) with start_fft_data
  std::uint32_t health_timeout_ms = 5000;   // no Health for this long: radar health unknown

  bool from_capture() const noexcept { return source == "capture"; }
  // capture_speed 0: nothing may be dropped for being late (rx waits for ring space).
  bool lossless() const noexcept { return from_capture() && capture_speed == 0.0; }
};

struct CapacityConfig {
  std::uint32_t max_azimuths = 400;  // per rotation
  std::uint32_t max_bins = 4096;     // per azimuth
  std::uint32_t ring_scans = 3;      // rx -> odometry ring holds this many rotations
};

struct AssemblyConfig {
  double max_missing_share = 0.05;   // a scan missing more than this share is dropped (incomplete)
  std::uint32_t reset_gap_ms = 1500; // gap between processed scans that resets the estimator
};

struct EstimatorConfig {
  std::string preset = "cfeard";
  std::string sensor = "cts350x";
  cfear::Config core;                // preset, then every [estimator.*] key applied on top
};

struct BudgetConfig {
  double budget_ms = 100.0;          // per-scan processing budget; later results are not published
};

struct CanConfig {
  std::vector<std::string> sinks;    // "socketcan:<ifname>", "candump:<path>"
  std::uint32_t base_id = 0x300;     // first CAN id; pose, velocity, quality, status follow
  bool extended_ids = false;
  std::string candump_interface = "can0";  // interface name written in candump logs
};

struct PoseFileConfig {
  std::string path;                  // empty: no pose file
  std::string format = "tum";        // "tum" or "kitti"
};

struct GpioConfig {
  bool enabled = false;
  std::string chip = "gpiochip0";
  std::int32_t heartbeat_line = -1;  // -1: unused
  std::int32_t fault_line = -1;      // -1: unused; active-low, open-drain
  bool fault_on_radar_unhealthy = false;  // also assert the fault while the radar reports UNHEALTHY / not transmitting
};

struct RealtimeConfig {
  std::uint32_t priority = 0;        // SCHED_FIFO priority for rx and odometry threads; 0: off
  std::int32_t cpu = -1;             // pin rx and odometry threads to this CPU; -1: off
  bool lock_memory = false;          // mlockall(MCL_CURRENT | MCL_FUTURE)
};

struct LogConfig {
  std::string level = "info";        // trace, debug, info, warn, error, off
  std::string sink = "auto";         // auto (journald under systemd), console, journal
  std::uint32_t repeat_interval_ms = 5000;  // a repeated warning is logged at most this often
};

struct SupervisionConfig {
  std::uint32_t stall_timeout_ms = 1000;    // a thread silent this long stops the watchdog
  std::uint32_t status_interval_ms = 1000;  // STATUS= and status log line period
};

struct DaemonConfig {
  RadarConfig radar;
  CapacityConfig capacity;
  AssemblyConfig assembly;
  EstimatorConfig estimator;
  BudgetConfig budget;
  CanConfig can;
  PoseFileConfig pose_file;
  GpioConfig gpio;
  RealtimeConfig realtime;
  LogConfig log;
  SupervisionConfig supervision;
};

// A configuration error; what() names the key and, when known, the file and line.
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Built-in defaults (the estimator from its preset, capacities copied into it).
DaemonConfig default_config();

// Parses TOML text / a file. Throws ConfigError for syntax errors, unknown keys, wrong types,
// out-of-range values and invalid estimator parameters.
DaemonConfig parse_config(std::string_view toml_text, std::string_view source_name = "<string>");
DaemonConfig load_config(const std::string& path);

// EX_CONFIG from sysexits.h: the exit code for any configuration error.
inline constexpr int kExitConfig = 78;

}  // namespace cfear::daemon
