// cfeard live-path benchmark (not a test). Runs the real cfeard binary against an in-process
// fake Navtech radar that streams a sequence in real time, one FFT packet per azimuth paced as
// a radar does (400 azimuths at 4 Hz: one packet every 625 us), and measures:
//   - latency from the last azimuth of a scan arriving on the socket to its CAN frames being
//     written (cfeard's own measurement, reported over STATUS=); also an outside estimate from
//     the send time of the last azimuth to the candump line stamp;
//   - cfeard's CPU use over the streaming window, in total and per thread (utime+stime from
//     /proc/PID/task/*/stat), and peak RSS (VmHWM).
// The sequence is either a dense recorded or simulated one (--oxford DIR, e.g. the output of
// `cfear sim --world urban`), loaded into memory first so that reading it does not disturb the
// pacing, or the sparse synthetic street of the daemon tests (no --oxford).
//
// Usage: cfeard_latency_bench <path-to-cfeard> [seconds=60] [preset=cfeard]
//            [--oxford DIR] [--first-scan N] [--cpu N] [--radar-cpu N] [--json FILE]
//            [--receive-batch-bytes N]
//   --cpu pins cfeard (all threads) to one core, --radar-cpu the fake radar to another;
//   --receive-batch-bytes sets cfeard's radar.receive_batch_bytes (0: wake on every packet).
#include <dirent.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "cfear/can/candump.hpp"
#include "cfear/datasets/sources.hpp"
#include "cfear/serve/packetizer.hpp"
#include "support/daemon_harness.hpp"
#include "support/fake_radar.hpp"

using namespace cfear::test;
using Clock = std::chrono::steady_clock;

namespace {

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// utime + stime (s) and the name of one /proc stat file ("/proc/P/stat" or ".../task/T/stat").
struct ThreadCpu {
  std::string name;
  double seconds = 0;
};
bool read_stat(const std::string& path, ThreadCpu& out) {
  std::ifstream in(path);
  std::string s;
  if (!std::getline(in, s)) return false;  // a thread that just ended
  const auto open = s.find('('), close = s.rfind(')');
  if (open == std::string::npos || close == std::string::npos) return false;
  out.name = s.substr(open + 1, close - open - 1);
  std::istringstream rest(s.substr(close + 2));
  std::vector<std::string> f;
  for (std::string field; rest >> field;) f.push_back(field);
  if (f.size() < 13) return false;
  // Fields after the command: state(0) ... utime is field 14 overall -> index 11 here.
  const double ticks = static_cast<double>(sysconf(_SC_CLK_TCK));
  out.seconds = (std::stod(f[11]) + std::stod(f[12])) / ticks;
  return true;
}

// Per thread name (the main thread is named after the executable: "cfeard"): CPU seconds and
// times run on a CPU (wake-ups, roughly). From schedstat (ns, exact) where the kernel has it,
// else from stat (clock ticks).
struct ThreadUse {
  double seconds = 0;
  double runs = 0;
};
std::map<std::string, ThreadUse> thread_cpu(pid_t pid) {
  std::map<std::string, ThreadUse> out;
  const std::string dir = "/proc/" + std::to_string(pid) + "/task";
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return out;
  while (const dirent* e = ::readdir(d)) {
    if (e->d_name[0] == '.') continue;
    const std::string task = dir + "/" + e->d_name;
    ThreadCpu t;
    if (!read_stat(task + "/stat", t)) continue;
    std::ifstream sched(task + "/schedstat");
    double run_ns = 0, wait_ns = 0, runs = 0;
    if (sched >> run_ns >> wait_ns >> runs) t.seconds = run_ns * 1e-9;
    out[t.name].seconds += t.seconds;
    out[t.name].runs += runs;
  }
  ::closedir(d);
  return out;
}

double process_cpu(pid_t pid) {
  ThreadCpu t;
  return read_stat("/proc/" + std::to_string(pid) + "/stat", t) ? t.seconds : 0.0;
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
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

// "p50=2.2ms" in cfeard's STATUS line -> 2.2; -1 if absent.
double status_ms(const std::string& status, const std::string& key) {
  const auto at = status.find(key + "=");
  return at == std::string::npos ? -1.0 : std::atof(status.c_str() + at + key.size() + 1);
}

bool pin(pid_t pid, int cpu) {
  if (cpu < 0) return true;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<unsigned>(cpu), &set);
  return sched_setaffinity(pid, sizeof set, &set) == 0;
}

// The sparse synthetic street of the daemon tests as OwnedScans (so both kinds stream alike).
cfear::datasets::OwnedScan owned(const SyntheticScan& s, double resolution_m) {
  cfear::datasets::OwnedScan o;
  o.azimuths = s.azimuths;
  o.bins = s.bins;
  o.bins8 = s.data;
  o.encoder_ticks = s.ticks;
  o.stamp_ns = s.stamp_ns;
  o.valid.assign(s.azimuths, 1);
  o.azimuth_rad.assign(s.azimuths, 0.0);
  o.range_resolution_m = resolution_m;
  return o;
}

int usage(const char* argv0, const std::string& why) {
  std::fprintf(stderr,
               "%s: %s\nusage: %s <cfeard> [seconds=60] [preset=cfeard] [--oxford DIR] [--first-scan N] "
               "[--cpu N] [--radar-cpu N] [--json FILE] [--receive-batch-bytes N]\n",
               argv0, why.c_str(), argv0);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage(argv[0], "no cfeard given");
  const std::string cfeard = argv[1];
  int seconds = 60;
  std::string preset = "cfeard", oxford, json_path, batch_bytes;
  int cpu = -1, radar_cpu = -1, positional = 0;
  std::size_t first_scan = 0;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--", 0) == 0) {
      if (i + 1 >= argc) return usage(argv[0], "missing value for " + a);
      const std::string v = argv[++i];
      if (a == "--oxford") oxford = v;
      else if (a == "--json") json_path = v;
      else if (a == "--cpu") cpu = std::atoi(v.c_str());
      else if (a == "--radar-cpu") radar_cpu = std::atoi(v.c_str());
      else if (a == "--receive-batch-bytes") batch_bytes = v;
      else if (a == "--first-scan") first_scan = static_cast<std::size_t>(std::atol(v.c_str()));
      else return usage(argv[0], "unknown option " + a);
    } else if (positional++ == 0) {
      seconds = std::atoi(a.c_str());
    } else {
      preset = a;
    }
  }
  if (seconds < 3) return usage(argv[0], "seconds must be at least 3");

  // The sequence, in memory. Stamps are rewritten to real time at send (below), so the CAN
  // latency_s field and the outside match are meaningful.
  std::vector<cfear::datasets::OwnedScan> scans;
  cfear::datasets::SensorInfo sensor;
  const auto wanted = static_cast<std::size_t>(seconds) * 4;
  if (!oxford.empty()) {
    try {
      auto source = cfear::datasets::open_oxford(oxford);
      sensor = source->sensor();
      cfear::datasets::OwnedScan s;
      for (std::size_t k = 0; k < first_scan && source->next(s); ++k) {
      }
      while (scans.size() < wanted && source->next(s)) scans.push_back(s);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "cfeard_latency_bench: --oxford %s: %s\n", oxford.c_str(), e.what());
      return 1;
    }
    if (scans.size() < 12) return usage(argv[0], "--oxford: fewer than 12 scans after --first-scan");
  } else {
    SyntheticWorld w;
    w.bins = 3768;
    w.resolution_m = 0.0438;
    sensor.model = "synthetic";
    sensor.azimuths = w.azimuths;
    sensor.bins = w.bins;
    sensor.encoder_size = w.encoder;
    sensor.range_resolution_m = w.resolution_m;
    for (std::uint32_t k = 0; k < wanted; ++k) scans.push_back(owned(w.scan(k), w.resolution_m));
  }
  const std::size_t n_scans = scans.size();
  const std::int64_t period_ns = static_cast<std::int64_t>(1e9 / sensor.rotation_hz);
  const std::int64_t t0_wall = wall_ns() + 2'000'000'000LL;
  // Packet (k, i) is sent at start + k * period + i * period / azimuths and stamped alike.
  const auto stamp_of = [&](std::size_t k, std::uint32_t i) {
    return t0_wall + static_cast<std::int64_t>(k) * period_ns +
           static_cast<std::int64_t>(i) * period_ns / static_cast<std::int64_t>(scans[k].azimuths);
  };
  std::vector<std::int64_t> last_sent_wall(n_scans, 0);
  std::atomic<bool> streaming_done{false};
  std::atomic<std::size_t> warm{0};
  std::atomic<bool> pinned_radar{true};
  std::uint64_t packets = 0, bytes = 0;

  FakeRadar radar([&](RadarSession& r) {
    pinned_radar = pin(0, radar_cpu);
    const auto config = cfear::serve::configuration_message(sensor);
    if (!r.send_raw(config.data(), config.size()) || !r.wait_start(10000)) return;
    cfear::serve::Packetizer packetizer;
    const auto start = Clock::now() + std::chrono::milliseconds(500);
    std::uint16_t sweep = 100;
    for (std::size_t k = 0; k < n_scans && !r.stopping(); ++k) {
      const auto& s = scans[k];
      for (std::uint32_t i = 0; i < s.azimuths; ++i) {
        if (!s.valid.empty() && s.valid[i] == 0) continue;
        std::this_thread::sleep_until(start + std::chrono::nanoseconds(stamp_of(k, i) - t0_wall));
        const auto m = packetizer.fft(s, i, sweep++, stamp_of(k, i));
        if (!r.send_raw(m.data(), m.size())) return;
        ++packets;
        bytes += m.size();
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
                             << (batch_bytes.empty() ? "" : "\nreceive_batch_bytes = " + batch_bytes)
                             << "\n[estimator]\npreset = \"" << preset << "\"\n"
                             << "[can]\nsinks = [\"candump:" << log << "\"]\n"
                             << "[supervision]\nstatus_interval_ms = 500\n[log]\nlevel = \"warn\"\n";
  NotifySocket notify;
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!pin(0, cpu)) std::fprintf(stderr, "cfeard_latency_bench: cannot pin cfeard to cpu %d\n", cpu);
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
  const double cpu0 = process_cpu(pid);
  const auto threads0 = thread_cpu(pid);
  const auto t0 = Clock::now();
  wait_for([&] { return streaming_done.load(); }, (seconds + 30) * 1000);
  const double cpu1 = process_cpu(pid);
  const auto threads1 = thread_cpu(pid);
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
  for (std::size_t k = 8; k < n_scans; ++k) {
    const std::int64_t mid = stamp_of(k, 0) + (stamp_of(k, scans[k].azimuths - 1) - stamp_of(k, 0)) / 2;
    auto it = can_wall_by_stamp.lower_bound(mid - 1'000'000);
    if (it == can_wall_by_stamp.end() || std::llabs(it->first - mid) > 1'000'000 || last_sent_wall[k] == 0) continue;
    outside_ms.push_back(static_cast<double>(it->second - last_sent_wall[k]) * 1e-6);
  }
  const double streamed_s = static_cast<double>(n_scans) / sensor.rotation_hz;
  const double cpu_pct = 100.0 * (cpu1 - cpu0) / wall;
  std::map<std::string, double> thread_pct, thread_runs;
  double threads_pct = 0;
  for (const auto& [name, u1] : threads1) {
    const auto it = threads0.find(name);
    const ThreadUse u0 = it == threads0.end() ? ThreadUse{} : it->second;
    thread_pct[name] = 100.0 * (u1.seconds - u0.seconds) / wall;
    thread_runs[name] = (u1.runs - u0.runs) / wall;
    threads_pct += thread_pct[name];
  }
  const double p50 = status_ms(status, "p50"), p99 = status_ms(status, "p99");
  const double out_p50 = percentile(outside_ms, 0.5), out_p99 = percentile(outside_ms, 0.99);
  const double out_max = outside_ms.empty() ? 0.0 : *std::max_element(outside_ms.begin(), outside_ms.end());
  const double rss_mib = static_cast<double>(hwm) / 1024.0;
  const int exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;

  std::printf("cfeard benchmark: %.0f s at %.0f Hz, %s (%zu scans, %u azimuths x %u bins, %.1f packets/s, %.2f MB/s), "
              "preset %s, cfeard on cpu %d, radar on cpu %d%s\n",
              streamed_s, sensor.rotation_hz, oxford.empty() ? "synthetic sparse street" : oxford.c_str(), n_scans,
              sensor.azimuths, sensor.bins, static_cast<double>(packets) / streamed_s,
              static_cast<double>(bytes) / streamed_s * 1e-6, preset.c_str(), cpu, radar_cpu,
              pinned_radar ? "" : " (radar pinning failed)");
  std::printf("  daemon STATUS:  %s\n", status.c_str());
  std::printf("  socket->CAN latency (cfeard): p50 %.1f ms, p99 %.1f ms\n", p50, p99);
  std::printf("  outside latency (last azimuth sent -> candump stamp), %zu scans: median %.2f ms, p99 %.2f ms, max %.2f ms\n",
              outside_ms.size(), out_p50, out_p99, out_max);
  std::printf("  CPU: %.2f %% of one core over %.1f s (/proc stat; threads' schedstat sum %.2f %%); per thread:",
              cpu_pct, wall, threads_pct);
  for (const auto& [name, pct] : thread_pct)
    std::printf(" %s %.2f %% (%.0f runs/s)", name.c_str(), pct, thread_runs[name]);
  std::printf("\n  peak RSS (VmHWM): %.1f MiB\n", rss_mib);
  std::printf("  exit: %d\n", exit_code);
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << "{\n  \"source\": \"" << (oxford.empty() ? std::string("synthetic") : oxford) << "\",\n  \"preset\": \""
        << preset << "\",\n  \"receive_batch_bytes\": \"" << (batch_bytes.empty() ? "default" : batch_bytes)
        << "\",\n  \"scans\": " << n_scans << ",\n  \"seconds\": " << streamed_s
        << ",\n  \"packets\": " << packets << ",\n  \"cpu\": " << cpu << ",\n  \"latency_p50_ms\": " << p50
        << ",\n  \"latency_p99_ms\": " << p99 << ",\n  \"outside_p50_ms\": " << out_p50
        << ",\n  \"outside_p99_ms\": " << out_p99 << ",\n  \"outside_max_ms\": " << out_max
        << ",\n  \"cpu_pct\": " << cpu_pct << ",\n  \"threads_cpu_pct\": " << threads_pct
        << ",\n  \"threads_pct\": {";
    bool first = true;
    for (const auto& [name, pct] : thread_pct) {
      out << (first ? "" : ", ") << "\"" << name << "\": " << pct;
      first = false;
    }
    out << "},\n  \"threads_runs_per_s\": {";
    first = true;
    for (const auto& [name, runs] : thread_runs) {
      out << (first ? "" : ", ") << "\"" << name << "\": " << runs;
      first = false;
    }
    out << "},\n  \"peak_rss_mib\": " << rss_mib << ",\n  \"exit\": " << exit_code << "\n}\n";
    if (!out) std::fprintf(stderr, "cfeard_latency_bench: cannot write %s\n", json_path.c_str());
  }
  std::remove(log.c_str());
  std::remove(config_path.c_str());
  return exit_code == 0 ? 0 : 1;
}
