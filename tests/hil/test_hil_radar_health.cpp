// Radar health end to end on a real kernel: inside user-mode Linux, `cfear serve` plays a radar
// with each health fault switch, cfeard asks it for Health (23) and publishes CFEAR_RadarHealth /
// CFEAR_RadarRates on vcan0 (real SocketCAN) and in its sd_notify STATUS= line (a real
// NOTIFY_SOCKET). One UML boot runs every scenario in turn; skipped (77) where UML cannot start.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "hil_support.hpp"

using namespace cfear;
namespace fs = std::filesystem;

namespace {

struct Scenario {
  std::string name;
  std::string serve_flags;   // the fault switch
  std::string radar_config;  // extra [radar] keys
};

const std::vector<Scenario>& scenarios() {
  static const std::vector<Scenario> s = {
      {"healthy", "", ""},
      {"unhealthy", "--health-unhealthy-at 2000", ""},
      {"not-transmitting", "--not-transmitting-at 2000", ""},
      {"rotation", "--rotation-hz 3.2", ""},
      {"no-health", "", "request_health = false\n"},  // never asked: never sent
  };
  return s;
}

std::string daemon_config(int port, const std::string& radar_extra) {
  return "[radar]\naddress = \"127.0.0.1\"\nport = " + std::to_string(port) + "\n" + radar_extra +
         "[can]\nsinks = [\"socketcan:vcan0\"]\n"
         "[supervision]\nstatus_interval_ms = 200\n"
         "[log]\nlevel = \"info\"\nsink = \"console\"\n";
}

// One scenario after the other: serve (real time, 40 scans) with its flags, candump, a notify
// socket, cfeard; then stop everything.
std::string guest_script(const fs::path& capture) {
  std::string s = "cd \"$1\"\nset -u\n";
  int port = 6400;
  for (const Scenario& sc : scenarios()) {
    const std::string d = sc.name;
    s += "mkdir -p " + d + " && cd " + d + "\n"
         "/usr/bin/python3 '" HIL_DIR "/notify_listen.py' \"$PWD/notify.sock\" notify.log &\n"
         "notify=$!\n"
         "'" SERVE_CLI "' serve --capture '" + capture.string() + "' --port " + std::to_string(port) +
         " --scans 40 " + sc.serve_flags + " > serve.log 2>&1 &\n"
         "serve=$!\n"
         "candump -L vcan0 > can.log 2> candump.err &\n"
         "dump=$!\n"
         "for i in $(seq 100); do [ -S notify.sock ] && break; sleep 0.05; done\n"
         "NOTIFY_SOCKET=\"$PWD/notify.sock\" '" CFEARD "' --config cfeard.toml > cfeard.log 2>&1 &\n"
         "daemon=$!\n"
         "wait $serve\n"
         "sleep 0.5\n"
         "kill -TERM $daemon\n"
         "wait $daemon\n"
         "echo $? > cfeard.rc\n"
         "kill $dump $notify 2>/dev/null\n"
         "wait\n"
         "cd ..\n";
    ++port;
  }
  return s + "exit 0\n";
}

// The last STATUS= line cfeard sent before it stopped streaming.
std::string last_status(const fs::path& notify_log) {
  std::string last;
  std::istringstream in(hil::read_text(notify_log));
  for (std::string line; std::getline(in, line);)
    if (line.rfind("STATUS=streaming", 0) == 0) last = line;
  return last;
}

// Lines of `log` containing `text`.
std::size_t count_lines(const std::string& log, const std::string& text) {
  std::size_t n = 0;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) n += line.find(text) != std::string::npos;
  return n;
}

}  // namespace

TEST_CASE("inside UML, cfeard publishes the radar's health on vcan0 and in STATUS= for every health fault") {
  if (std::string(CFEARD).empty()) {
    std::fprintf(stderr, "SKIPPED: cfeard is not built in this tree\n");
    std::exit(77);
  }
  const fs::path capture = hil::sim_capture(20.0);
  REQUIRE_FALSE(capture.empty());
  const auto work = hil::work_dir("radar-health");
  int port = 6400;
  for (const Scenario& sc : scenarios()) {
    fs::create_directories(work / sc.name);
    std::ofstream(work / sc.name / "cfeard.toml") << daemon_config(port++, sc.radar_config);
  }
  const int rc = hil::run_in_uml(work, guest_script(capture), 400);
  REQUIRE(rc == 0);

  for (const Scenario& sc : scenarios()) {
    const fs::path dir = work / sc.name;
    INFO("scenario " << sc.name << "\ncfeard log:\n" << hil::read_text(dir / "cfeard.log") << "\nserve log:\n"
                     << hil::read_text(dir / "serve.log"));
    CHECK(hil::read_text(dir / "cfeard.rc") == "0\n");
    const std::string log = hil::read_text(dir / "cfeard.log");
    std::size_t bad = 0;
    const auto d = hil::decode(hil::read_candump(dir / "can.log", &bad));
    CHECK(bad == 0);
    CHECK(d.stats.bad_crc == 0);
    CHECK(d.foreign_ids == 0);
    REQUIRE(d.sets.size() >= 20);
    const can::OdometrySet& last = d.sets.back();
    const std::string status = last_status(dir / "notify.log");
    INFO("last STATUS: " << status);
    // The radar's health never makes odometry itself a fault.
    CHECK(last.state != can::State::Fault);
    if (sc.name == "no-health") {
      CHECK(last.radar_health == can::RadarHealth::Unknown);
      CHECK_FALSE(last.radar_transmitting.has_value());
      CHECK(std::isnan(last.radar_rotation_hz));
      CHECK_THAT(status, Catch::Contains("radar-health=unknown"));
      continue;
    }
    // Health flowed: the expected rates are the configuration's (the sim's 4 Hz, 400 azimuths).
    CHECK(last.radar_expected_rotation_hz == Approx(4.0).margin(0.005));
    CHECK(last.radar_expected_packet_rate == Approx(1600).margin(1));
    REQUIRE(last.radar_encoder_errors.has_value());
    CHECK(*last.radar_encoder_errors == 0U);
    if (sc.name == "healthy") {
      CHECK(last.radar_health == can::RadarHealth::Healthy);
      CHECK(last.radar_transmitting == true);
      CHECK(last.radar_rotation_hz == Approx(4.0).margin(0.005));
      CHECK(last.radar_packet_rate == Approx(1600).margin(1));
      CHECK(last.radar_hottest_c == Approx(52.0).margin(0.05));  // serve's SoC temperature
      CHECK_THAT(status, Catch::Contains("radar-health=HEALTHY"));
      CHECK(count_lines(log, "radar health: HEALTHY") == 1);  // logged when it changes, not per message
      CHECK(count_lines(log, "warning radar health") == 0);
    } else if (sc.name == "unhealthy") {
      // Logged at the change, then repeated at most every repeat_interval_ms (5 s) over ~10 s.
      const std::size_t warnings = count_lines(log, "warning radar health: UNHEALTHY");
      CHECK(warnings >= 1);
      CHECK(warnings <= 3);
      CHECK(count_lines(log, "radar health: UNHEALTHY") == warnings);
      CHECK(last.radar_health == can::RadarHealth::Unhealthy);
      REQUIRE(last.radar_worst_field.has_value());
      CHECK(*last.radar_worst_field == can::HealthField::DieTemperature);
      CHECK(last.radar_hottest_c == Approx(95.0).margin(0.05));
      CHECK(last.radar_transmitting == true);
      CHECK_THAT(status, Catch::Contains("radar-health=UNHEALTHY") && Catch::Contains("DIE_TEMPERATURE"));
      // It started healthy: the fault switch flipped it while streaming.
      bool healthy_before = false;
      for (const auto& s : d.sets) healthy_before = healthy_before || s.radar_health == can::RadarHealth::Healthy;
      CHECK(healthy_before);
    } else if (sc.name == "not-transmitting") {
      CHECK(last.radar_transmitting == false);
      CHECK(last.radar_health == can::RadarHealth::Healthy);
      CHECK_THAT(status, Catch::Contains("not transmitting"));
    } else if (sc.name == "rotation") {
      CHECK(last.radar_rotation_hz == Approx(3.2).margin(0.005));
      CHECK(last.radar_packet_rate == Approx(1280).margin(1));
      CHECK(last.radar_health == can::RadarHealth::Unhealthy);
      REQUIRE(last.radar_worst_field.has_value());
      CHECK(*last.radar_worst_field == can::HealthField::Rotation);
      CHECK_THAT(status, Catch::Contains("rotation 3.20 Hz, expected 4.00"));
    }
  }
}
