// cfeard live-path benchmark (not a test). Runs the real cfeard binary against an in-process
// fake Navtech radar streaming a synthetic CTS350-X-like sequence in real time (400 azimuths
// x 3768 bins at 4 Hz) and measures:
//   - latency from the last azimuth of a scan arriving on the socket to its CAN frames being
//     written (cfeard's own measurement, reported over STATUS=; also an outside estimate from
//     the send time of the last azimuth to the candump line stamp);
//   - cfeard's CPU use (utime+stime from /proc over the streaming window) and peak RSS (VmHWM).
// Usage: cfeard_latency_bench <path-to-cfeard> [seconds=60] [preset=cfeard]
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "cfear/can/candump.hpp"
#include "support/daemon_harness.hpp"
#include "support/fake_radar.hpp"

using namespace cfear::test;
using Clock = std::chrono::steady_clock;

namespace {

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

double cpu_seconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string s;
  std::getline(in, s);  // /proc/<pid>/stat is one line
  std::istringstream rest(s.substr(s.rfind(')') + 2));
  std::string field;
  std::vector<std::string> f;
  while (rest >> field) f.push_back(field);
  // Fields after the command: state(0) ... utime is field 14 overall -> index 11 here.
  const double ticks = static_cast<double>(sysconf(_SC_CLK_TCK));
  return (std::stod(f.at(11)) + std::stod(f.at(12))) / ticks;
}

long status_kib(pid_t pid, const std::string& key) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + ":", 0) == 0) return std::stol(line.substr(key.size() + 1));
  return -1;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s <cfeard> [seconds=60] [preset=cfeard]\n", argv[0]);
    return 2;
  }
  const std::string cfeard = argv[1];
  const int seconds = argc > 2 ? std::atoi(argv[2]) : 60;
  const std::string preset = argc > 3 ? argv[3] : "cfeard";
  const std::uint32_t scans = static_cast<std::uint32_t>(seconds * 4);

  SyntheticWorld w;
  w.bins = 3768;
  w.resolution_m = 0.0438;
  w.t0_ns = wall_ns() + 2'000'000'000LL;  // stamps are real time, so CAN latency_s is meaningful
  std::vector<std::int64_t> last_sent_wall(scans, 0);
  std::atomic<bool> streaming_done{false};
  std::atomic<std::uint32_t> warm{0};

  FakeRadar radar([&](RadarSession& r) {
    if (!r.send_configuration(FakeRadar::configuration(w)) || !r.wait_start(10000)) return;
    const auto start = Clock::now() + std::chrono::milliseconds(500);
    for (std::uint32_t k = 0; k < scans && !r.stopping(); ++k) {
      const SyntheticScan s = w.scan(k);  // rendered ahead of its slot
      for (std::uint32_t i = 0; i < s.azimuths; ++i) {
        std::this_thread::sleep_until(start + std::chrono::nanoseconds(w.period_ns * k + i * (w.period_ns / 400)));
        const auto m = r.azimuth_message(s, i);
        if (!r.send_raw(m.data(), m.size())) return;
      }
      last_sent_wall[k] = wall_ns();
      warm = k + 1;
    }
    streaming_done = true;
    r.linger();
  });

  const std::string log = temp_path("bench.log");
  const std::string config_path = temp_path("bench.toml");
  std::ofstream(config_path) << "[radar]\naddress = \"127.0.0.1\"\nport = " << radar.port()
                             << "\n[estimator]\npreset = \"" << preset << "\"\n"
                             << "[can]\nsinks = [\"candump:" << log << "\"]\n"
                             << "[supervision]\nstatus_interval_ms = 500\n[log]\nlevel = \"warn\"\n";
  NotifySocket notify;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setenv("NOTIFY_SOCKET", notify.path().c_str(), 1);
    ::execl(cfeard.c_str(), cfeard.c_str(), "--config", config_path.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  if (!wait_for([&] { return notify.count("READY=1") > 0; }, 10000)) {
    std::fprintf(stderr, "cfeard did not become ready\n");
    ::kill(pid, SIGKILL);
    return 1;
  }
  // CPU window: from the 8th scan (estimator warm, keyframes exist) to the end of streaming.
  wait_for([&] { return warm.load() >= 8; }, 60000);
  const double cpu0 = cpu_seconds(pid);
  const auto t0 = Clock::now();
  wait_for([&] { return streaming_done.load(); }, (seconds + 30) * 1000);
  const double cpu1 = cpu_seconds(pid);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  std::this_thread::sleep_for(std::chrono::milliseconds(800));  // last STATUS
  const long hwm = status_kib(pid, "VmHWM");
  const std::string status = notify.last("STATUS=");
  ::kill(pid, SIGTERM);
  int st = 0;
  ::waitpid(pid, &st, 0);

  // Outside estimate: send time of a scan's last azimuth -> candump stamp of its set.
  // Sets are matched to scans through the CAN stamp (mid-sweep time of the scan).
  std::map<std::int64_t, std::int64_t> can_wall_by_stamp;
  {
    cfear::can::Consumer consumer;
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);) {
      const auto rec = cfear::can::parse_candump_line(line);
      if (!rec) continue;
      consumer.on_frame(rec->frame, rec->unix_ns);
      if (auto set = consumer.take_set(); set && set->stamp_ns) can_wall_by_stamp[*set->stamp_ns] = rec->unix_ns;
    }
  }
  std::vector<double> outside_ms;
  for (std::uint32_t k = 8; k < scans; ++k) {
    const SyntheticScan s = w.scan(k);
    const std::int64_t mid = s.stamp_ns.front() + (s.stamp_ns.back() - s.stamp_ns.front()) / 2;
    auto it = can_wall_by_stamp.lower_bound(mid - 100'000);
    if (it == can_wall_by_stamp.end() || std::llabs(it->first - mid) > 100'000 || last_sent_wall[k] == 0) continue;
    outside_ms.push_back(static_cast<double>(it->second - last_sent_wall[k]) * 1e-6);
  }
  std::printf("cfeard benchmark: %d s at 4 Hz, 400 azimuths x %u bins, preset %s\n", seconds, w.bins, preset.c_str());
  std::printf("  daemon STATUS:  %s\n", status.c_str());
  std::printf("  outside latency (last azimuth sent -> candump stamp), %zu scans: median %.2f ms, p99 %.2f ms, max %.2f ms\n",
              outside_ms.size(), percentile(outside_ms, 0.5), percentile(outside_ms, 0.99),
              outside_ms.empty() ? 0.0 : *std::max_element(outside_ms.begin(), outside_ms.end()));
  std::printf("  CPU: %.2f %% of one core over %.1f s\n", 100.0 * (cpu1 - cpu0) / wall, wall);
  std::printf("  peak RSS (VmHWM): %.1f MiB\n", static_cast<double>(hwm) / 1024.0);
  std::printf("  exit: %d\n", WIFEXITED(st) ? WEXITSTATUS(st) : -1);
  std::remove(log.c_str());
  std::remove(config_path.c_str());
  return 0;
}
