// Daemon configuration: defaults, the documented file, and every kind of error naming key+line.
#include <catch2/catch.hpp>

#include <fstream>
#include <set>
#include <sstream>

#include "cfear/daemon/config.hpp"

using cfear::daemon::ConfigError;
using cfear::daemon::parse_config;

namespace {
std::string error_of(const std::string& text) {
  try {
    parse_config(text, "test.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("empty file gives the built-in defaults") {
  const auto c = parse_config("", "empty");
  const auto d = cfear::daemon::default_config();
  CHECK(c.radar.port == 6317);
  CHECK(c.radar.silence_timeout_ms == 1000);
  CHECK(c.radar.receive_batch_bytes == 1048576);
  CHECK(c.estimator.preset == "cfeard");
  CHECK(c.gpio.enabled == false);
  CHECK(c.realtime.priority == 0);
  CHECK(c.realtime.lock_memory == false);
  CHECK(c.estimator.core.capacity.max_bins == c.capacity.max_bins);
  for (const auto& p : cfear::parameters())
    CHECK(cfear::get_parameter(c.estimator.core, p.name) == cfear::get_parameter(d.estimator.core, p.name));
}

TEST_CASE("values are read into the struct") {
  const auto c = parse_config(R"(
[radar]
address = "10.0.0.5"
port = 7000
[capacity]
max_bins = 3800
[estimator]
preset = "cfear-3"
[estimator.filter]
k = 20
z_min = 55
[estimator.registration]
cost = "p2d"
[can]
sinks = ["candump:/tmp/a.log", "socketcan:can1"]
base_id = 0x400
[budget]
budget_ms = 42.5
)");
  CHECK(c.radar.address == "10.0.0.5");
  CHECK(c.radar.port == 7000);
  CHECK_FALSE(c.radar.from_capture());
  CHECK(c.capacity.max_bins == 3800);
  const auto f = parse_config("[radar]\nsource = \"capture\"\ncapture = \"/x.pcap\"\ncapture_speed = 0\n"
                              "exit_at_end = false\n");
  CHECK(f.radar.from_capture());
  CHECK(f.radar.capture == "/x.pcap");
  CHECK(f.radar.lossless());
  CHECK_FALSE(f.radar.exit_at_end);
  CHECK(c.estimator.core.capacity.max_bins == 3800);
  CHECK(c.estimator.core.filter.k == 20);
  CHECK(c.estimator.core.filter.z_min == 55.0);
  CHECK(c.estimator.core.registration.cost == cfear::Cost::P2D);  // set in the file
  CHECK(c.estimator.core.keyframes.window == 4);  // from the cfear-3 preset
  CHECK(c.estimator.core.capacity.max_points == 400 * 20);
  REQUIRE(c.can.sinks.size() == 2);
  CHECK(c.can.sinks[1] == "socketcan:can1");
  CHECK(c.can.base_id == 0x400);
  CHECK(c.budget.budget_ms == 42.5);
}

TEST_CASE("errors name the key and the line") {
  SECTION("unknown key") {
    const auto e = error_of("[radar]\nport = 1\nprot = 2\n");
    CHECK_THAT(e, Catch::Contains("test.toml:3") && Catch::Contains("unknown key 'radar.prot'"));
  }
  SECTION("unknown table") {
    CHECK_THAT(error_of("\n[raddar]\nport = 1\n"), Catch::Contains("test.toml:") && Catch::Contains("'raddar'"));
  }
  SECTION("wrong type") {
    const auto e = error_of("[radar]\n\nport = \"6317\"\n");
    CHECK_THAT(e, Catch::Contains("test.toml:3") && Catch::Contains("radar.port") &&
                      Catch::Contains("expected an integer"));
  }
  SECTION("an estimator switch given a number") {
    CHECK_THAT(error_of("[estimator.registration]\nwiden_first_pass = 1\n"),
               Catch::Contains("test.toml:2") && Catch::Contains("estimator.registration.widen_first_pass") &&
                   Catch::Contains("expected true or false"));
  }
  SECTION("out of range") {
    const auto e = error_of("[radar]\nport = 70000\n");
    CHECK_THAT(e, Catch::Contains("test.toml:2") && Catch::Contains("radar.port") && Catch::Contains("out of range"));
  }
  SECTION("receive batch beyond 16 MiB") {
    CHECK_THAT(error_of("[radar]\nreceive_batch_bytes = 20000000\n"),
               Catch::Contains("radar.receive_batch_bytes") && Catch::Contains("out of range"));
  }
  SECTION("negative into unsigned") {
    CHECK_THAT(error_of("[capacity]\nmax_bins = -5\n"), Catch::Contains("capacity.max_bins"));
  }
  SECTION("unknown estimator key") {
    const auto e = error_of("[estimator.filter]\nk = 12\nkk = 3\n");
    CHECK_THAT(e, Catch::Contains("test.toml:3") && Catch::Contains("estimator.filter.kk"));
  }
  SECTION("estimator type") {
    const auto e = error_of("[estimator.filter]\n\nk = 1.5\n");
    CHECK_THAT(e, Catch::Contains("test.toml:3") && Catch::Contains("estimator.filter.k"));
  }
  SECTION("estimator enum") {
    CHECK_THAT(error_of("[estimator.registration]\ncost = \"p2x\"\n"),
               Catch::Contains("test.toml:2") && Catch::Contains("registration.cost"));
  }
  SECTION("estimator range from the core's validate()") {
    const auto e = error_of("[estimator.filter]\nk = 12\nmax_range_m = -3.0\n");
    CHECK_THAT(e, Catch::Contains("test.toml:3") && Catch::Contains("filter.max_range_m"));
  }
  SECTION("unknown preset") {
    CHECK_THAT(error_of("[estimator]\npreset = \"cfear-9\"\n"),
               Catch::Contains("test.toml:2") && Catch::Contains("cfear-1"));
  }
  SECTION("bad sink spec") {
    CHECK_THAT(error_of("[can]\nsinks = [\"file:/x\"]\n"),
               Catch::Contains("test.toml:2") && Catch::Contains("can.sinks"));
  }
  SECTION("capacity belongs in [capacity]") {
    CHECK_THAT(error_of("[estimator.capacity]\nmax_bins = 10\n"), Catch::Contains("[capacity]"));
  }
  SECTION("syntax error") {
    CHECK_THAT(error_of("[radar\nport = 1\n"), Catch::Contains("test.toml:1"));
  }
  SECTION("file source") {
    CHECK_THAT(error_of("[radar]\nsource = \"file\"\n"),
               Catch::Contains("test.toml:2") && Catch::Contains("radar.source") && Catch::Contains("capture"));
    CHECK_THAT(error_of("[radar]\nsource = \"capture\"\n"),
               Catch::Contains("radar.capture: required when radar.source = \"capture\""));
    CHECK_THAT(error_of("[radar]\ncapture_speed = -1\n"),
               Catch::Contains("radar.capture_speed") && Catch::Contains("out of range"));
    CHECK_THAT(error_of("[radar]\nexit_at_end = 1\n"), Catch::Contains("radar.exit_at_end"));
  }
  SECTION("bad choice") {
    CHECK_THAT(error_of("[log]\nlevel = \"loud\"\n"), Catch::Contains("log.level") && Catch::Contains("warn"));
  }
}

TEST_CASE("config/cfeard.toml documents every key and loads to the built-in defaults") {
  const std::string path = std::string(CFEAR_SOURCE_DIR) + "/config/cfeard.toml";
  const std::string text = read_file(path);
  REQUIRE_FALSE(text.empty());
  const auto c = cfear::daemon::load_config(path);
  const auto d = cfear::daemon::default_config();
  CHECK(c.radar.address == d.radar.address);
  CHECK(c.radar.port == d.radar.port);
  CHECK(c.radar.source == d.radar.source);
  CHECK(c.radar.capture == d.radar.capture);
  CHECK(c.radar.capture_speed == d.radar.capture_speed);
  CHECK(c.radar.exit_at_end == d.radar.exit_at_end);
  CHECK(c.radar.receive_batch_bytes == d.radar.receive_batch_bytes);
  CHECK(c.capacity.max_bins == d.capacity.max_bins);
  CHECK(c.budget.budget_ms == d.budget.budget_ms);
  CHECK(c.assembly.max_missing_share == d.assembly.max_missing_share);
  CHECK(c.supervision.stall_timeout_ms == d.supervision.stall_timeout_ms);
  CHECK(c.can.sinks == d.can.sinks);
  for (const auto& p : cfear::parameters())
    CHECK(cfear::get_parameter(c.estimator.core, p.name) == cfear::get_parameter(d.estimator.core, p.name));
  // Every estimator parameter appears in the file (as "key = value" under its table).
  for (const auto& p : cfear::parameters()) {
    if (p.name == "capacity.max_azimuths" || p.name == "capacity.max_bins") continue;
    const std::string name(p.name);
    const std::string group = name.substr(0, name.find('.'));
    const std::string key = name.substr(name.find('.') + 1);
    INFO(name);
    CHECK(text.find("[estimator." + group + "]") != std::string::npos);
    CHECK((text.find("\n" + key + " = ") != std::string::npos ||
           text.find("\n# " + key + " = ") != std::string::npos));
  }
}
