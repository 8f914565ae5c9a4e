#pragma once
// Helpers of the hardware-in-loop tests: run a guest script in user-mode Linux (uml_run.sh),
// make a radar capture from the simulator on the host, and decode candump logs with the
// firmware_if consumer.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "cfear/can/candump.hpp"
#include "cfear/can/consumer.hpp"

namespace cfear::hil {

namespace fs = std::filesystem;

inline std::string read_text(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

inline fs::path work_dir(const std::string& name) {
  const fs::path d = fs::path(CFEAR_BINARY_DIR) / "hil-work" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Runs `script` (its text) inside UML. Exits the test executable with 77 (skipped) when UML
// cannot start here; returns the guest script's exit status otherwise.
inline int run_in_uml(const fs::path& work, const std::string& script, int timeout_s) {
  const fs::path file = work / "guest.sh";
  std::ofstream(file) << script;
  const std::string cmd = std::string("'") + HIL_DIR + "/uml_run.sh' '" + work.string() + "' '" + file.string() +
                          "' " + std::to_string(timeout_s) + " 2>'" + (work / "harness.err").string() + "'";
  const int status = std::system(cmd.c_str());
  const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  const std::string err = read_text(work / "harness.err");
  if (rc == 77) {
    std::fprintf(stderr, "%s", err.c_str());
    std::exit(77);
  }
  if (!err.empty()) std::fprintf(stderr, "%s", err.c_str());
  return rc;
}

inline std::vector<can::CandumpRecord> read_candump(const fs::path& p, std::size_t* bad_lines = nullptr) {
  std::vector<can::CandumpRecord> out;
  std::ifstream f(p);
  std::string line;
  std::size_t bad = 0;
  while (std::getline(f, line)) {
    if (line.empty()) continue;
    if (auto r = can::parse_candump_line(line)) out.push_back(*r);
    else ++bad;
  }
  if (bad_lines) *bad_lines = bad;
  return out;
}

struct Decoded {
  std::vector<can::OdometrySet> sets;
  can::Consumer::Stats stats;
  std::size_t frames = 0;
  std::size_t foreign_ids = 0;
};

inline Decoded decode(const std::vector<can::CandumpRecord>& records, std::uint32_t base_id = 0x300) {
  can::Consumer::Config cfg;
  cfg.layout.base_id = base_id;
  can::Consumer consumer(cfg);
  Decoded d;
  for (const auto& r : records) {
    ++d.frames;
    if (r.frame.id < base_id || r.frame.id >= base_id + can::kMessageCount) ++d.foreign_ids;
    consumer.on_frame(r.frame, r.unix_ns);
    if (auto set = consumer.take_set()) d.sets.push_back(*set);
  }
  d.stats = consumer.stats();
  return d;
}

struct TumPose {
  double t = 0, x = 0, y = 0, yaw = 0;
};
inline std::vector<TumPose> read_tum(const fs::path& p) {
  std::vector<TumPose> out;
  std::ifstream f(p);
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    double t, x, y, z, qx, qy, qz, qw;
    if (s >> t >> x >> y >> z >> qx >> qy >> qz >> qw) out.push_back({t, x, y, 2.0 * std::atan2(qz, qw)});
  }
  return out;
}

// A native capture of `seconds` of the simulator (urban world), made once per build tree by
// `serve --sim --fast` and `record`; reused by later tests.
inline fs::path sim_capture(double seconds) {
  const fs::path dir = fs::path(CFEAR_BINARY_DIR) / "hil-work";
  fs::create_directories(dir);
  const fs::path out = dir / ("sim-" + std::to_string(static_cast<int>(seconds * 10)) + ".cfcap");
  if (fs::exists(out)) return out;
  const fs::path tmp = dir / ("sim-" + std::to_string(::getpid()) + ".tmp");
  const fs::path port = dir / ("port-" + std::to_string(::getpid()));
  const std::string cmd = std::string("'") + SERVE_CLI + "' serve --sim --sim-duration " + std::to_string(seconds) +
                          " --fast --port 0 --port-file '" + port.string() + "' 2>'" + (dir / "sim-serve.log").string() +
                          "' & for i in $(seq 500); do [ -s '" + port.string() + "' ] && break; sleep 0.02; done; '" +
                          SERVE_CLI + "' record --port $(cat '" + port.string() + "') -o '" + tmp.string() + "' 2>'" +
                          (dir / "sim-record.log").string() + "'; wait";
  if (std::system(cmd.c_str()) != 0 || !fs::exists(tmp)) return {};
  fs::remove(port);
  fs::rename(tmp, out);
  return out;
}

}  // namespace cfear::hil
