// libFuzzer target: cfeard's TOML configuration loader (daemon/src/config.cpp over toml++).
// Oracles: any input either parses or throws ConfigError (never another exception, a crash or
// UB); a configuration that parses is inside the documented ranges (config/cfeard.toml), so
// the daemon can size its buffers from it; and parsing is deterministic.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "cfear/daemon/config.hpp"

using namespace cfear::daemon;

namespace {
void require(bool ok, const char* what) {
  if (!ok) {
    [[maybe_unused]] const auto n = std::fprintf(stderr, "config fuzz oracle failed: %s\n", what);
    std::abort();
  }
}

template <typename T>
bool in(T v, T lo, T hi) {
  return v >= lo && v <= hi;
}

void check_ranges(const DaemonConfig& c) {
  require(c.radar.port >= 1, "radar.port 1-65535");
  require(c.radar.capture_speed >= 0.0 && c.radar.capture_speed <= 1000.0, "radar.capture_speed 0-1000");
  require(c.radar.reconnect_min_ms <= c.radar.reconnect_max_ms, "reconnect_min_ms <= reconnect_max_ms");
  require(in<std::uint32_t>(c.capacity.max_azimuths, 8, 16384), "capacity.max_azimuths 8-16384");
  require(in<std::uint32_t>(c.capacity.max_bins, 16, 65535), "capacity.max_bins 16-65535");
  require(in<std::uint32_t>(c.capacity.ring_scans, 2, 64), "capacity.ring_scans 2-64");
  require(c.assembly.max_missing_share >= 0.0 && c.assembly.max_missing_share <= 0.9, "max_missing_share 0-0.9");
  require(std::isfinite(c.budget.budget_ms) && c.budget.budget_ms > 0.0, "budget.budget_ms finite, positive");
  require(c.realtime.priority <= 99, "realtime.priority 0-99");
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  DaemonConfig first;
  bool ok = false;
  try {
    first = parse_config(text, "fuzz");
    ok = true;
  } catch (const ConfigError&) {
    // The expected failure: a message naming the key and line.
  } catch (...) {
    require(false, "parse_config threw something other than ConfigError");
  }
  if (!ok) return 0;
  check_ranges(first);
  const DaemonConfig again = parse_config(text, "fuzz");
  require(again.capacity.max_azimuths == first.capacity.max_azimuths && again.radar.port == first.radar.port &&
              again.can.sinks == first.can.sinks && again.radar.address == first.radar.address,
          "parsing is deterministic");
  return 0;
}
