// cfear can-decode: reads a candump -L log of cfeard's CAN output and decodes it exactly as a
// careful ECU would (firmware_if's Consumer: CRC, alive counter, timeouts, set assembly), then
// writes every complete set as a TUM pose line and prints what the consumer saw. It is the
// receiving end of the contract in docs/can-contract.md, as a can-utils style filter.
#include <cmath>
#include <numbers>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "cfear/can/candump.hpp"
#include "cfear/can/consumer.hpp"
#include "commands.hpp"

namespace cfear::cli {
namespace {

struct CanDecodeArgs {
  std::string log = "-";
  std::string out;
  std::string json;
  std::uint32_t base_id = 0x300;
  bool extended = false;
};

void write_tum(std::ostream& out, const can::OdometrySet& set) {
  // Only sets with a stamp and a pose are trajectory samples; others are status-only.
  if (!set.stamp_ns || std::isnan(set.x_m) || std::isnan(set.y_m) || std::isnan(set.yaw_rad)) return;
  char line[160];
  std::snprintf(line, sizeof line, "%.6f %.4f %.4f 0 0 0 %.9f %.9f\n",
                static_cast<double>(*set.stamp_ns) * 1e-9, set.x_m, set.y_m, std::sin(set.yaw_rad / 2.0),
                std::cos(set.yaw_rad / 2.0));
  out << line;
}

int run(const CanDecodeArgs& a) {
  std::ifstream file;
  if (a.log != "-") {
    file.open(a.log);
    if (!file) throw std::runtime_error("cannot open candump log '" + a.log + "'");
  }
  std::istream& in = a.log == "-" ? std::cin : file;
  std::ofstream out;
  if (!a.out.empty()) {
    out.open(a.out);
    if (!out) throw std::runtime_error("cannot write '" + a.out + "'");
  }

  can::Consumer::Config config;
  config.layout = can::Layout{a.base_id, a.extended};
  if (!config.layout.valid()) throw std::runtime_error("--base-id does not leave room for the message set");
  can::Consumer consumer(config);

  std::string line;
  std::uint64_t lines = 0, unparsed = 0, poses = 0;
  can::OdometrySet last{};       // newest set of any kind: its state and counters
  can::OdometrySet last_pose{};  // newest set that carried a pose
  bool have_last = false;
  while (std::getline(in, line)) {
    ++lines;
    const auto record = can::parse_candump_line(line);
    if (!record) {
      ++unparsed;
      continue;
    }
    consumer.on_frame(record->frame, record->unix_ns);
    while (const auto set = consumer.take_set()) {
      if (out.is_open()) write_tum(out, *set);
      last = *set;
      if (!std::isnan(set->x_m)) last_pose = *set;
      have_last = true;
      ++poses;
    }
  }

  const auto& s = consumer.stats();
  std::printf("lines %llu (not candump format: %llu)\n", static_cast<unsigned long long>(lines),
              static_cast<unsigned long long>(unparsed));
  std::printf("frames %llu: accepted %llu, counter errors %llu, bad CRC %llu, bad length %llu, not ours %llu\n",
              static_cast<unsigned long long>(s.frames), static_cast<unsigned long long>(s.accepted),
              static_cast<unsigned long long>(s.counter_errors), static_cast<unsigned long long>(s.bad_crc),
              static_cast<unsigned long long>(s.bad_length), static_cast<unsigned long long>(s.not_ours));
  std::printf("sets complete %llu, incomplete %llu, invalid %llu\n",
              static_cast<unsigned long long>(s.sets_complete), static_cast<unsigned long long>(s.sets_incomplete),
              static_cast<unsigned long long>(s.sets_invalid));
  if (have_last) {
    std::printf("last set: state %s, dropped scans %u, over budget %u; last pose x %.3f m, y %.3f m, yaw %.2f deg\n",
                can::to_string(last.state), static_cast<unsigned>(last.dropped_scans),
                static_cast<unsigned>(last.over_budget_scans), last_pose.x_m, last_pose.y_m,
                last_pose.yaw_rad * 180.0 / std::numbers::pi);
  }
  if (!a.json.empty()) {
    std::ofstream j(a.json);
    const auto u = [](std::uint64_t v) { return std::to_string(v); };
    j << "{\"lines\": " << u(lines) << ", \"unparsed\": " << u(unparsed) << ", \"frames\": " << u(s.frames)
      << ", \"accepted\": " << u(s.accepted) << ", \"counter_errors\": " << u(s.counter_errors)
      << ", \"bad_crc\": " << u(s.bad_crc) << ", \"bad_length\": " << u(s.bad_length)
      << ", \"not_ours\": " << u(s.not_ours) << ", \"sets_complete\": " << u(s.sets_complete)
      << ", \"sets_incomplete\": " << u(s.sets_incomplete) << ", \"sets_invalid\": " << u(s.sets_invalid)
      << ", \"sets\": " << u(poses) << "}\n";
    if (!j.flush()) throw std::runtime_error("cannot write '" + a.json + "'");
  }
  // A log with frames but no clean set means the contract was broken somewhere: fail loudly.
  return s.frames > 0 && poses == 0 ? 2 : 0;
}

}  // namespace

void add_can_decode_command(CLI::App& app) {
  auto args = std::make_shared<CanDecodeArgs>();
  auto* cmd = app.add_subcommand("can-decode", "Decode a candump -L log of cfeard's CAN output (CRC, counters, sets)");
  cmd->add_option("log", args->log, "candump -L log file, or - for standard input")->capture_default_str();
  cmd->add_option("--out", args->out, "Write each complete set's pose here (TUM format)");
  cmd->add_option("--base-id", args->base_id, "Base CAN identifier of the message set")->capture_default_str();
  cmd->add_flag("--extended", args->extended, "29-bit identifiers");
  cmd->add_option("--json", args->json, "Also write the printed counts as one JSON object to this file");
  cmd->callback([args] {
    int rc = 0;
    try {
      rc = run(*args);
    } catch (const std::exception& e) {
      std::cerr << "cfear can-decode: error: " << e.what() << '\n';
      throw CLI::RuntimeError(1);
    }
    if (rc != 0) {
      std::cerr << "cfear can-decode: error: frames were read but no complete, valid set\n";
      throw CLI::RuntimeError(rc);
    }
  });
}

}  // namespace cfear::cli
