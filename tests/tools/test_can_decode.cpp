// `cfear can-decode`, the receiving end of the CAN contract as a command: a candump log of
// frames packed by firmware_if decodes to the poses that were packed, and a corrupted frame is
// reported as a CRC error, not decoded.
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "cfear/can/candump.hpp"
#include "cfear/can/packer.hpp"

namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cfear-can-decode-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Writes `scans` complete frame sets, one per 250 ms, into a candump -L log.
std::vector<std::string> packed_log(int scans) {
  cfear::can::Packer packer;
  std::vector<std::string> lines;
  for (int i = 0; i < scans; ++i) {
    cfear::can::OdometrySet set;
    set.sequence = static_cast<std::uint32_t>(i);
    set.stamp_ns = 1'700'000'000'000'000'000LL + i * 250'000'000LL;
    set.x_m = 1.5 * i;
    set.y_m = -0.25 * i;
    set.yaw_rad = 0.01 * i;
    set.std_x_m = set.std_y_m = 0.01;
    set.std_yaw_rad = 0.001;
    set.vx_mps = 6.0;
    set.vy_mps = 0.0;
    set.yaw_rate_radps = 0.04;
    set.correspondences = 200;
    set.min_eigenvalue = 50.0;
    set.state = cfear::can::State::Ok;
    set.processing_time_s = 0.002;
    set.latency_s = 0.003;
    for (const auto& frame : packer.pack(set)) {
      char line[256];
      const auto n = cfear::can::format_candump_line(line, sizeof line, *set.stamp_ns + 1'000'000, "can0", frame);
      lines.emplace_back(line, n);
    }
  }
  return lines;
}

int run_decode(const fs::path& log, const fs::path& out, std::string& stdout_text) {
  const fs::path captured = out.parent_path() / "stdout.txt";
  const std::string command = std::string(CFEAR_CLI_PATH) + " can-decode " + log.string() + " --out " +
                              out.string() + " > " + captured.string() + " 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream in(captured);
  std::stringstream ss;
  ss << in.rdbuf();
  stdout_text = ss.str();
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::vector<double>> read_tum(const fs::path& file) {
  std::vector<std::vector<double>> rows;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::vector<double> row;
    double v;
    while (ls >> v) row.push_back(v);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST_CASE("can-decode turns a clean candump log back into the packed poses") {
  const auto dir = temp_dir("clean");
  {
    std::ofstream log(dir / "can.log");
    for (const auto& line : packed_log(6)) log << line;
  }
  std::string text;
  REQUIRE(run_decode(dir / "can.log", dir / "poses.tum", text) == 0);
  CHECK(text.find("bad CRC 0") != std::string::npos);
  const auto rows = read_tum(dir / "poses.tum");
  REQUIRE(rows.size() == 6);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    REQUIRE(rows[i].size() == 8);
    CHECK(rows[i][1] == Approx(1.5 * static_cast<double>(i)).margin(0.001));
    CHECK(rows[i][2] == Approx(-0.25 * static_cast<double>(i)).margin(0.001));
    CHECK(2.0 * std::atan2(rows[i][6], rows[i][7]) == Approx(0.01 * static_cast<double>(i)).margin(2e-4));
  }
  fs::remove_all(dir);
}

TEST_CASE("can-decode reports a corrupted frame as a CRC error and does not decode its set") {
  const auto dir = temp_dir("corrupt");
  auto lines = packed_log(4);
  // Flip the last data nibble of the first frame of the third set.
  auto& victim = lines[2 * cfear::can::kMessageCount];
  const auto last = victim.find_last_not_of("\n");
  victim[last] = victim[last] == '0' ? '1' : '0';
  {
    std::ofstream log(dir / "can.log");
    for (const auto& line : lines) log << line;
    log << "this is not a candump line\n";
  }
  std::string text;
  REQUIRE(run_decode(dir / "can.log", dir / "poses.tum", text) == 0);
  CHECK(text.find("bad CRC 1") != std::string::npos);
  CHECK(text.find("not candump format: 1") != std::string::npos);
  CHECK(read_tum(dir / "poses.tum").size() == 3);
  fs::remove_all(dir);
}

TEST_CASE("can-decode fails on a missing log and on a log without any valid set") {
  const auto dir = temp_dir("bad");
  std::string text;
  CHECK(run_decode(dir / "absent.log", dir / "poses.tum", text) == 1);
  CHECK(text.find("cannot open") != std::string::npos);
  {
    std::ofstream log(dir / "foreign.log");
    log << "(1700000000.000000) can0 123#0011223344556677\n";
  }
  CHECK(run_decode(dir / "foreign.log", dir / "poses.tum", text) == 2);
  fs::remove_all(dir);
}
