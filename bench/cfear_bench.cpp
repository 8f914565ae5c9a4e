// cfear-bench: times the CFEAR pipeline per stage on synthetic Oxford-size scans.
//
//   cfear-bench [--preset cfeard] [--sensor cts350x] [--scans 200] [--warmup 10]
//               [--seed 1] [--cpu N] [--clock wall|cpu] [--set key=value ...] [--json FILE]
//
// Scans (400 azimuths x 3768 bins of 0.0438 m, 4 Hz) are rendered from a street of walls,
// poles and trees while the sensor drives at 10-14 m/s with turns; noise floor ~6 with
// speckle and clutter, returns several bins wide. Rendering happens outside the timed
// region; the estimator times itself through a StageClock (std::chrono::steady_clock).
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "cfear/odometry.hpp"
#include "synthetic_world.hpp"

namespace {

// Wall time (what a deadline sees) or this thread's CPU time (what the code costs, without
// the preemption a machine shared with compilers adds).
class BenchClock final : public cfear::StageClock {
 public:
  explicit BenchClock(bool cpu) : cpu_(cpu) {}
  std::int64_t now_ns() const noexcept override {
    if (cpu_) {
      timespec ts{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
      return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
    }
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }

 private:
  bool cpu_;
};

struct Stats {
  double median_ms = 0.0;
  double p99_ms = 0.0;
  double mean_ms = 0.0;
  double max_ms = 0.0;
};

Stats stats_of(std::vector<std::int64_t> ns) {
  Stats s;
  if (ns.empty()) return s;
  std::sort(ns.begin(), ns.end());
  const auto at = [&](double q) {
    const auto i = static_cast<std::size_t>(q * static_cast<double>(ns.size() - 1) + 0.5);
    return static_cast<double>(ns[std::min(i, ns.size() - 1)]) * 1e-6;
  };
  s.median_ms = at(0.5);
  s.p99_ms = at(0.99);
  s.max_ms = static_cast<double>(ns.back()) * 1e-6;
  double sum = 0.0;
  for (const auto v : ns) sum += static_cast<double>(v);
  s.mean_ms = sum / static_cast<double>(ns.size()) * 1e-6;
  return s;
}

int usage(const char* why) {
  std::fprintf(stderr,
               "cfear-bench: %s\nusage: cfear-bench [--preset NAME] [--sensor cts350x|cir204] [--scans N] "
               "[--warmup N] [--seed N] [--cpu N] [--clock wall|cpu] [--set key=value ...] [--json FILE]\n",
               why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string preset_name = "cfeard";
  std::string sensor = "cts350x";
  std::string json_path;
  std::string clock_name = "wall";
  int scans = 200;
  int warmup = 10;
  int cpu = -1;
  std::uint64_t seed = 1;
  std::vector<std::string> sets;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (a == "--help" || a == "-h") return usage("help"), 0;
    if (a != "--preset" && a != "--sensor" && a != "--json" && a != "--scans" && a != "--warmup" &&
        a != "--cpu" && a != "--seed" && a != "--set" && a != "--clock") {
      return usage(("unknown option " + a).c_str());
    }
    if ((v = value()) == nullptr) return usage(("missing value for " + a).c_str());
    if (a == "--preset") preset_name = v;
    if (a == "--sensor") sensor = v;
    if (a == "--json") json_path = v;
    if (a == "--scans") scans = std::atoi(v);
    if (a == "--warmup") warmup = std::atoi(v);
    if (a == "--cpu") cpu = std::atoi(v);
    if (a == "--seed") seed = std::strtoull(v, nullptr, 10);
    if (a == "--set") sets.emplace_back(v);
    if (a == "--clock") clock_name = v;
  }
  if (clock_name != "wall" && clock_name != "cpu") return usage("--clock must be wall or cpu");
  if (scans < 1 || warmup < 0) return usage("--scans must be >= 1 and --warmup >= 0");
  auto config = cfear::preset(preset_name, sensor);
  if (!config) return usage(("unknown preset/sensor " + preset_name + "/" + sensor).c_str());
  for (const auto& kv : sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) return usage(("--set expects key=value, got " + kv).c_str());
    if (auto e = cfear::set_parameter(*config, kv.substr(0, eq), kv.substr(eq + 1))) return usage(e->c_str());
  }
  if (auto e = cfear::validate(*config)) return usage(e->c_str());
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(cpu), &set);
    if (sched_setaffinity(0, sizeof(set), &set) != 0) std::fprintf(stderr, "cfear-bench: could not pin to cpu %d\n", cpu);
  }

  constexpr double kDeg = std::numbers::pi / 180.0;
  std::vector<cfear::synth::Trajectory::Piece> pieces;
  for (int k = 0; k < 40; ++k) {
    pieces.push_back({6.0, 14.0, 0.0});
    pieces.push_back({2.0, 10.0, (k % 3 == 2 ? -45.0 : 45.0) * kDeg / 2.0});
  }
  const cfear::synth::Trajectory traj(pieces);
  // A busy street: facades plus many trees, parked cars and bollards (clutter 6), wide
  // returns (sigma 3 bins) and random speckle blobs, so that k = 12 is nearly always filled.
  const cfear::synth::World world = cfear::synth::world_along(traj, seed, 6.0);
  cfear::synth::ScanSpec spec;  // 400 x 3768, 0.0438 m, 4 Hz
  spec.peak_sigma_bins = 3.0;
  spec.clutter_rate = 0.002;
  if (sensor == "cir204") {
    spec.bins = 3360;
    spec.resolution_m = 0.0596;
  }
  cfear::synth::Rng rng(seed);
  cfear::synth::ScanBuffer buf;
  const BenchClock clock(clock_name == "cpu");
  cfear::Odometry odo(*config, &clock);

  std::vector<std::int64_t> filter, comp, surface, reg, total;
  std::uint64_t points = 0, surface_points = 0, correspondences = 0, strong_bins = 0;
  int tracked = 0;
  for (int i = 0; i < warmup + scans; ++i) {
    const double t0 = 0.25 * i;
    cfear::synth::render(world, traj, t0, 1'500'000'000'000'000'000LL + 250'000'000LL * i, spec, rng, buf);
    const cfear::Result& r = odo.process(buf.view());
    if (i < warmup) continue;
    for (const auto b : buf.bins) strong_bins += b >= config->filter.z_min;
    filter.push_back(r.timings.filter_ns);
    comp.push_back(r.timings.compensation_ns);
    surface.push_back(r.timings.surface_ns);
    reg.push_back(r.timings.registration_ns);
    total.push_back(r.timings.total_ns);
    points += r.point_count;
    surface_points += r.surface_point_count;
    correspondences += r.quality.correspondences;
    tracked += r.status == cfear::Status::Ok || r.status == cfear::Status::Degraded;
  }
  const struct {
    const char* name;
    Stats s;
  } rows[] = {{"filter", stats_of(filter)},   {"compensation", stats_of(comp)},
              {"surface_points", stats_of(surface)}, {"registration", stats_of(reg)},
              {"total", stats_of(total)}};
  const double n = static_cast<double>(scans);
  std::printf("cfear-bench: preset %s (%s), %d scans of %u x %u bins after %d warm-up, one thread, %s clock\n",
              preset_name.c_str(), sensor.c_str(), scans, spec.azimuths, spec.bins, warmup, clock_name.c_str());
  std::printf("  mean per scan: %.1f bins >= z_min per azimuth, %.0f points, %.0f surface points, %.0f "
              "correspondences; tracked %d/%d\n",
              static_cast<double>(strong_bins) / n / spec.azimuths, static_cast<double>(points) / n,
              static_cast<double>(surface_points) / n, static_cast<double>(correspondences) / n, tracked, scans);
  std::printf("  %-15s %10s %10s %10s %10s\n", "stage", "median ms", "p99 ms", "mean ms", "max ms");
  for (const auto& row : rows) {
    std::printf("  %-15s %10.3f %10.3f %10.3f %10.3f\n", row.name, row.s.median_ms, row.s.p99_ms, row.s.mean_ms,
                row.s.max_ms);
  }
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    if (!out) {
      std::fprintf(stderr, "cfear-bench: cannot write %s\n", json_path.c_str());
      return 1;
    }
    out << "{\n  \"preset\": \"" << preset_name << "\",\n  \"sensor\": \"" << sensor << "\",\n  \"clock\": \"" << clock_name << "\",\n  \"scans\": " << scans
        << ",\n  \"azimuths\": " << spec.azimuths << ",\n  \"bins\": " << spec.bins << ",\n  \"tracked\": " << tracked
        << ",\n  \"mean_points\": " << static_cast<double>(points) / n
        << ",\n  \"mean_surface_points\": " << static_cast<double>(surface_points) / n << ",\n  \"stages\": {";
    bool first = true;
    for (const auto& row : rows) {
      out << (first ? "\n" : ",\n") << "    \"" << row.name << "\": {\"median_ms\": " << row.s.median_ms
          << ", \"p99_ms\": " << row.s.p99_ms << ", \"mean_ms\": " << row.s.mean_ms << ", \"max_ms\": " << row.s.max_ms
          << "}";
      first = false;
    }
    out << "\n  }\n}\n";
  }
  return 0;
}
