// TOML -> DaemonConfig. Every key is read through one small checked reader that knows the
// key's dotted name and source line, so every error message can say exactly what is wrong.
#include "cfear/daemon/config.hpp"

#include "cfear/can/frame.hpp"
#include "cfear/can/messages.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <toml++/toml.h>

namespace cfear::daemon {
namespace {

std::string where(std::string_view source, const toml::source_region& region) {
  std::ostringstream out;
  out << source;
  if (region.begin.line != 0) out << ':' << region.begin.line;
  return out.str();
}

// Reads the keys of one table, remembering which were consumed; finish() rejects the rest.
class TableReader {
 public:
  TableReader(const toml::table* table, std::string prefix, std::string_view source)
      : table_(table), prefix_(std::move(prefix)), source_(source) {}

  [[noreturn]] void fail(const toml::node& node, std::string_view key, const std::string& what) const {
    throw ConfigError(where(source_, node.source()) + ": " + prefix_ + std::string(key) + ": " + what);
  }

  const toml::node* node(std::string_view key) {
    seen_.insert(std::string(key));
    return table_ == nullptr ? nullptr : table_->get(key);
  }

  template <typename T>
  void uint(std::string_view key, T& out, std::uint64_t min, std::uint64_t max) {
    const toml::node* n = node(key);
    if (n == nullptr) return;
    const auto v = n->value_exact<std::int64_t>();
    if (!n->is_integer() || !v) fail(*n, key, "expected an integer");
    if (*v < 0 || static_cast<std::uint64_t>(*v) < min || static_cast<std::uint64_t>(*v) > max)
      fail(*n, key, "out of range: " + std::to_string(*v) + " (allowed " + std::to_string(min) +
                        " to " + std::to_string(max) + ")");
    out = static_cast<T>(*v);
  }

  void sint(std::string_view key, std::int32_t& out, std::int64_t min, std::int64_t max) {
    const toml::node* n = node(key);
    if (n == nullptr) return;
    if (!n->is_integer()) fail(*n, key, "expected an integer");
    const std::int64_t v = n->as_integer()->get();
    if (v < min || v > max)
      fail(*n, key, "out of range: " + std::to_string(v) + " (allowed " + std::to_string(min) +
                        " to " + std::to_string(max) + ")");
    out = static_cast<std::int32_t>(v);
  }

  void real(std::string_view key, double& out, double min, double max) {
    const toml::node* n = node(key);
    if (n == nullptr) return;
    double v = 0.0;
    if (n->is_floating_point()) v = n->as_floating_point()->get();
    else if (n->is_integer()) v = static_cast<double>(n->as_integer()->get());
    else fail(*n, key, "expected a number");
    if (!std::isfinite(v) || v < min || v > max) {
      std::ostringstream msg;
      msg << "out of range: " << v << " (allowed " << min << " to " << max << ")";
      fail(*n, key, msg.str());
    }
    out = v;
  }

  void boolean(std::string_view key, bool& out) {
    const toml::node* n = node(key);
    if (n == nullptr) return;
    if (!n->is_boolean()) fail(*n, key, "expected true or false");
    out = n->as_boolean()->get();
  }

  void string(std::string_view key, std::string& out, std::initializer_list<std::string_view> choices = {}) {
    const toml::node* n = node(key);
    if (n == nullptr) return;
    if (!n->is_string()) fail(*n, key, "expected a string");
    std::string v = n->as_string()->get();
    if (choices.size() != 0) {
      bool ok = false;
      std::string list;
      for (auto c : choices) {
        ok = ok || c == v;
        list += (list.empty() ? "" : ", ") + std::string(c);
      }
      if (!ok) fail(*n, key, "unknown value \"" + v + "\" (expected one of: " + list + ")");
    }
    out = std::move(v);
  }

  void strings(std::string_view key, std::vector<std::string>& out) {
    const toml::node* n = node(key);
    if (n == nullptr) return;
    if (!n->is_array()) fail(*n, key, "expected an array of strings");
    out.clear();
    for (const toml::node& e : *n->as_array()) {
      if (!e.is_string()) fail(e, key, "expected an array of strings");
      out.push_back(e.as_string()->get());
    }
  }

  // Unknown keys are errors: a typo must not silently fall back to a default.
  void finish() const {
    if (table_ == nullptr) return;
    for (const auto& [k, v] : *table_)
      if (!seen_.count(std::string(k.str())))
        throw ConfigError(where(source_, v.source()) + ": unknown key '" + prefix_ +
                          std::string(k.str()) + "'");
  }

 private:
  const toml::table* table_;
  std::string prefix_;
  std::string_view source_;
  std::set<std::string> seen_;
};

const toml::table* subtable(const toml::table& root, std::string_view name, std::string_view source) {
  const toml::node* n = root.get(name);
  if (n == nullptr) return nullptr;
  if (!n->is_table()) throw ConfigError(where(source, n->source()) + ": " + std::string(name) + ": expected a table");
  return n->as_table();
}

const cfear::ParamInfo* find_param(std::string_view dotted) {
  for (const auto& p : cfear::parameters())
    if (p.name == dotted) return &p;
  return nullptr;
}

// Value of a TOML node as set_parameter() text, checked against the parameter's type.
std::string param_text(const cfear::ParamInfo& info, const toml::node& n, const std::string& key,
                       std::string_view source) {
  auto bad = [&](const char* expected) {
    throw ConfigError(where(source, n.source()) + ": estimator." + key + ": expected " + expected);
  };
  switch (info.type) {
    case cfear::ParamType::Bool:
      if (!n.is_boolean()) bad("true or false");
      return n.as_boolean()->get() ? "true" : "false";
    case cfear::ParamType::UInt:
      if (!n.is_integer()) bad("an integer");
      if (n.as_integer()->get() < 0) bad("a non-negative integer");
      return std::to_string(n.as_integer()->get());
    case cfear::ParamType::Double: {
      if (n.is_integer()) return std::to_string(n.as_integer()->get());
      if (!n.is_floating_point()) bad("a number");
      std::ostringstream out;
      out.imbue(std::locale::classic());
      out.precision(17);
      out << n.as_floating_point()->get();
      return out.str();
    }
    case cfear::ParamType::Enum:
      if (!n.is_string()) bad("a string");
      return n.as_string()->get();
  }
  throw ConfigError(where(source, n.source()) + ": estimator." + key + ": unsupported parameter type");
}

// Flattens [estimator.<group>] tables into dotted parameter names and applies them.
void apply_estimator_keys(const toml::table& table, const std::string& prefix, cfear::Config& core,
                          std::map<std::string, std::string>& lines, std::string_view source) {
  for (const auto& [k, v] : table) {
    const std::string key = prefix + std::string(k.str());
    if (prefix.empty() && (key == "preset" || key == "preset_sensor")) continue;
    if (v.is_table()) {
      apply_estimator_keys(*v.as_table(), key + ".", core, lines, source);
      continue;
    }
    if (key == "capacity.max_azimuths" || key == "capacity.max_bins")
      throw ConfigError(where(source, v.source()) + ": estimator." + key +
                        ": set it in [capacity] (the daemon sizes its buffers from it)");
    const cfear::ParamInfo* info = find_param(key);
    if (info == nullptr)
      throw ConfigError(where(source, v.source()) + ": unknown key 'estimator." + key + "'");
    const std::string text = param_text(*info, v, key, source);
    if (auto err = cfear::set_parameter(core, key, text))
      throw ConfigError(where(source, v.source()) + ": estimator." + key + ": " + *err);
    lines[key] = where(source, v.source());
  }
}

}  // namespace

DaemonConfig default_config() {
  DaemonConfig c;
  auto core = cfear::preset(c.estimator.preset, c.estimator.sensor);
  if (!core) throw ConfigError("built-in preset " + c.estimator.preset + " is unknown to the core");
  c.estimator.core = *core;
  c.estimator.core.capacity.max_azimuths = c.capacity.max_azimuths;
  c.estimator.core.capacity.max_bins = c.capacity.max_bins;
  c.estimator.core.capacity.max_points = c.capacity.max_azimuths * c.estimator.core.filter.k;
  return c;
}

DaemonConfig parse_config(std::string_view text, std::string_view source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(where(source, e.source()) + ": " + std::string(e.description()));
  }
  DaemonConfig c = default_config();
  constexpr std::uint64_t kU32 = std::numeric_limits<std::uint32_t>::max();

  {
    TableReader r(subtable(root, "radar", source), "radar.", source);
    r.string("source", c.radar.source, {"tcp", "capture"});
    r.string("capture", c.radar.capture);
    r.real("capture_speed", c.radar.capture_speed, 0.0, 1000.0);
    r.boolean("exit_at_end", c.radar.exit_at_end);
    r.string("address", c.radar.address);
    r.uint("port", c.radar.port, 1, 65535);
    r.uint("connect_timeout_ms", c.radar.connect_timeout_ms, 1, 600000);
    r.uint("silence_timeout_ms", c.radar.silence_timeout_ms, 10, 600000);
    r.uint("reconnect_min_ms", c.radar.reconnect_min_ms, 1, 600000);
    r.uint("reconnect_max_ms", c.radar.reconnect_max_ms, 1, 3600000);
    r.uint("receive_batch_bytes", c.radar.receive_batch_bytes, 0, 16U << 20);
    r.boolean("request_health", c.radar.request_health);
    r.uint("health_timeout_ms", c.radar.health_timeout_ms, 100, 600000);
    r.finish();
    if (c.radar.address.empty()) throw ConfigError(std::string(source) + ": radar.address: must not be empty");
    if (c.radar.from_capture() && c.radar.capture.empty())
      throw ConfigError(std::string(source) + ": radar.capture: required when radar.source = \"capture\"");
    if (c.radar.reconnect_max_ms < c.radar.reconnect_min_ms)
      throw ConfigError(std::string(source) + ": radar.reconnect_max_ms: must be >= radar.reconnect_min_ms");
  }
  {
    TableReader r(subtable(root, "capacity", source), "capacity.", source);
    r.uint("max_azimuths", c.capacity.max_azimuths, 8, 16384);
    r.uint("max_bins", c.capacity.max_bins, 16, 65535);
    r.uint("ring_scans", c.capacity.ring_scans, 2, 64);
    r.finish();
  }
  {
    TableReader r(subtable(root, "assembly", source), "assembly.", source);
    r.real("max_missing_share", c.assembly.max_missing_share, 0.0, 0.9);
    r.uint("reset_gap_ms", c.assembly.reset_gap_ms, 10, 600000);
    r.finish();
  }
  {
    const toml::table* est = subtable(root, "estimator", source);
    TableReader r(est, "estimator.", source);
    r.string("preset", c.estimator.preset);
    r.string("preset_sensor", c.estimator.sensor);
    auto core = cfear::preset(c.estimator.preset, c.estimator.sensor);
    if (!core) {
      const toml::node* n = est ? est->get("preset") : nullptr;
      std::string names;
      for (auto p : cfear::preset_names()) names += (names.empty() ? "" : ", ") + std::string(p);
      throw ConfigError((n ? where(source, n->source()) : std::string(source)) +
                        ": estimator.preset: unknown preset/sensor \"" + c.estimator.preset + "\"/\"" +
                        c.estimator.sensor + "\" (presets: " + names + "; preset_sensor: cts350x, cir204)");
    }
    c.estimator.core = *core;
    std::map<std::string, std::string> lines;
    if (est != nullptr) apply_estimator_keys(*est, "", c.estimator.core, lines, source);
    c.estimator.core.capacity.max_azimuths = c.capacity.max_azimuths;
    c.estimator.core.capacity.max_bins = c.capacity.max_bins;
    // Unless set explicitly, the point capacity follows the azimuth capacity and k.
    if (!lines.count("capacity.max_points"))
      c.estimator.core.capacity.max_points = c.capacity.max_azimuths * c.estimator.core.filter.k;
    if (auto err = cfear::validate(c.estimator.core)) {
      // Point at the line of the offending key when the file set it.
      std::string at(source);
      std::size_t best = 0;
      for (const auto& [key, line] : lines)
        if (err->find(key) != std::string::npos && key.size() > best) {
          best = key.size();
          at = line;
        }
      throw ConfigError(at + ": estimator: " + *err);
    }
  }
  {
    TableReader r(subtable(root, "budget", source), "budget.", source);
    r.real("budget_ms", c.budget.budget_ms, 0.1, 10000.0);
    r.finish();
  }
  {
    TableReader r(subtable(root, "can", source), "can.", source);
    r.strings("sinks", c.can.sinks);
    r.uint("base_id", c.can.base_id, 0, 0x1FFFFFFF);
    r.boolean("extended_ids", c.can.extended_ids);
    r.string("candump_interface", c.can.candump_interface);
    r.finish();
    for (const auto& s : c.can.sinks) {
      const bool known = (s.rfind("socketcan:", 0) == 0 && s.size() > 10) ||
                         (s.rfind("candump:", 0) == 0 && s.size() > 8);
      if (!known) {
        const toml::node* n = root.at_path("can.sinks").node();
        throw ConfigError(where(source, n->source()) + ": can.sinks: \"" + s +
                          "\" is not socketcan:<ifname> or candump:<path>");
      }
    }
    if (!(cfear::can::Layout{c.can.base_id, c.can.extended_ids}.valid()))
      throw ConfigError(std::string(source) + ": can.base_id: the " + std::to_string(cfear::can::kMessageCount) +
                        " message ids from it must end by " + (c.can.extended_ids ? "0x1FFFFFFF" : "0x7FF (set can.extended_ids)"));
  }
  {
    TableReader r(subtable(root, "pose_file", source), "pose_file.", source);
    r.string("path", c.pose_file.path);
    r.string("format", c.pose_file.format, {"tum", "kitti"});
    r.finish();
  }
  {
    TableReader r(subtable(root, "gpio", source), "gpio.", source);
    r.boolean("enabled", c.gpio.enabled);
    r.string("chip", c.gpio.chip);
    r.sint("heartbeat_line", c.gpio.heartbeat_line, -1, 1023);
    r.sint("fault_line", c.gpio.fault_line, -1, 1023);
    r.boolean("fault_on_radar_unhealthy", c.gpio.fault_on_radar_unhealthy);
    r.finish();
  }
  {
    TableReader r(subtable(root, "realtime", source), "realtime.", source);
    r.uint("priority", c.realtime.priority, 0, 99);
    r.sint("cpu", c.realtime.cpu, -1, 1023);
    r.boolean("lock_memory", c.realtime.lock_memory);
    r.finish();
  }
  {
    TableReader r(subtable(root, "log", source), "log.", source);
    r.string("level", c.log.level, {"trace", "debug", "info", "warn", "error", "off"});
    r.string("sink", c.log.sink, {"auto", "console", "journal"});
    r.uint("repeat_interval_ms", c.log.repeat_interval_ms, 0, kU32);
    r.finish();
  }
  {
    TableReader r(subtable(root, "supervision", source), "supervision.", source);
    r.uint("stall_timeout_ms", c.supervision.stall_timeout_ms, 50, 600000);
    r.uint("status_interval_ms", c.supervision.status_interval_ms, 50, 600000);
    r.finish();
  }
  static constexpr std::string_view kTables[] = {"radar", "capacity", "assembly", "estimator", "budget", "can",
                                                 "pose_file", "gpio", "realtime", "log", "supervision"};
  for (const auto& [k, v] : root) {
    bool known = false;
    for (auto t : kTables) known = known || t == k.str();
    if (!known) throw ConfigError(where(source, v.source()) + ": unknown key '" + std::string(k.str()) + "'");
  }
  return c;
}

DaemonConfig load_config(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open the configuration file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_config(text.str(), path);
}

}  // namespace cfear::daemon
