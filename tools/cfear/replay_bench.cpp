// `cfear replay --bench` (see replay_bench.hpp).
#include "replay_bench.hpp"

#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ostream>
#include <sstream>

#include "cfear/assembly/reset_rule.hpp"
#include "cfear/odometry.hpp"
#include "stage_clock.hpp"

namespace cfear::cli {
namespace {

std::int64_t clock_ns(clockid_t id) noexcept {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// The core to run on: the one asked for, or the one we are on now (so two benches started
// on a shared machine do not both land on core 0).
int pin_to(int cpu) {
  if (cpu < 0) cpu = sched_getcpu();
  if (cpu < 0) throw ReplayError(std::string("--cpu: sched_getcpu failed: ") + std::strerror(errno));
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<unsigned>(cpu), &set);
  if (sched_setaffinity(0, sizeof set, &set) != 0)
    throw ReplayError("--cpu " + std::to_string(cpu) + ": cannot pin to that core: " + std::strerror(errno));
  return cpu;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += esc;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", std::isfinite(v) ? v : 0.0);
  return text;
}

class ThreadCpuClock final : public StageClock {
 public:
  std::int64_t now_ns() const noexcept override { return clock_ns(CLOCK_THREAD_CPUTIME_ID); }
};

}  // namespace

StageStats stage_stats(std::string name, std::vector<std::int64_t> ns) {
  StageStats s;
  s.name = std::move(name);
  if (ns.empty()) return s;
  std::sort(ns.begin(), ns.end());
  // Nearest rank: the smallest value with at least p of the samples at or below it.
  const auto rank = [&](double p) {
    const auto r = static_cast<std::size_t>(std::ceil(p * static_cast<double>(ns.size())));
    return static_cast<double>(ns[std::clamp<std::size_t>(r, 1, ns.size()) - 1]) * 1e-6;
  };
  s.median_ms = rank(0.5);
  s.p99_ms = rank(0.99);
  s.max_ms = static_cast<double>(ns.back()) * 1e-6;
  double sum = 0;
  for (const auto v : ns) sum += static_cast<double>(v);
  s.mean_ms = sum / static_cast<double>(ns.size()) * 1e-6;
  return s;
}

BenchReport run_replay_bench(const ReplayOptions& options, const BenchOptions& bench, std::ostream& log) {
  if (bench.repeat < 1) throw ReplayError("--repeat must be at least 1");
  if (bench.clock != "wall" && bench.clock != "cpu")
    throw ReplayError("--bench-clock must be wall or cpu, got '" + bench.clock + "'");
  auto source = open_source(options.source);
  const Config config = make_config(options, source->sensor());

  // Load first: the timed loop touches nothing but the estimator.
  std::vector<datasets::OwnedScan> scans;
  datasets::OwnedScan scan;
  for (std::size_t skipped = 0; skipped < options.first_scan; ++skipped) {
    if (!source->next(scan)) throw ReplayError("--first-scan " + std::to_string(options.first_scan) +
                                               ": the sequence has only " + std::to_string(skipped) + " scans");
  }
  while ((options.max_scans == 0 || scans.size() < options.max_scans) && source->next(scan)) scans.push_back(scan);
  if (scans.empty()) throw ReplayError("--bench: the sequence has no scans");
  if (options.progress) log << "replay --bench: " << scans.size() << " scans loaded\n";

  BenchReport report;
  report.source = options.source.path.string();
  report.preset = options.preset;
  report.clock = bench.clock;
  report.sets = options.sets;
  report.cpu = pin_to(bench.cpu);
  report.repeat = bench.repeat;
  report.warmup = bench.warmup;
  report.scans_per_pass = scans.size();

  const SteadyStageClock wall_clock;
  const ThreadCpuClock cpu_clock;
  Odometry odometry(config, bench.clock == "cpu" ? static_cast<const StageClock*>(&cpu_clock) : &wall_clock);
  const bool capture = options.source.kind == DatasetKind::Capture;
  const std::size_t samples = static_cast<std::size_t>(bench.repeat) * scans.size();
  std::vector<std::int64_t> filter, compensation, surface, registration, rest, total, call_wall, call_cpu;
  for (auto* v : {&filter, &compensation, &surface, &registration, &rest, &total, &call_wall, &call_cpu})
    v->reserve(samples);
  double points = 0, surface_points = 0, correspondences = 0, iterations = 0;
  for (std::uint32_t pass = 0; pass < bench.warmup + bench.repeat; ++pass) {
    const bool timed = pass >= bench.warmup;
    odometry.reset();  // every pass is the same work
    assembly::ResetRule resets(static_cast<std::int64_t>(options.reset_gap_ms) * 1'000'000);
    for (const datasets::OwnedScan& s : scans) {
      const PolarScanView view = s.view();
      // As replay does for a capture: a radar restart or a gap starts the estimator over.
      if (capture && resets.before(reference_time_ns(view), s.restart) != assembly::ResetRule::Reason::None)
        odometry.reset();
      const std::int64_t cpu0 = clock_ns(CLOCK_THREAD_CPUTIME_ID), wall0 = clock_ns(CLOCK_MONOTONIC);
      const Result& r = odometry.process(view);
      const std::int64_t wall1 = clock_ns(CLOCK_MONOTONIC), cpu1 = clock_ns(CLOCK_THREAD_CPUTIME_ID);
      if (r.status != Status::InvalidInput) resets.processed(reference_time_ns(view));
      if (!timed) continue;
      const StageTimings& t = r.timings;
      filter.push_back(t.filter_ns);
      compensation.push_back(t.compensation_ns);
      surface.push_back(t.surface_ns);
      registration.push_back(t.registration_ns);
      rest.push_back(std::max<std::int64_t>(
          0, t.total_ns - t.filter_ns - t.compensation_ns - t.surface_ns - t.registration_ns));
      total.push_back(t.total_ns);
      call_wall.push_back(wall1 - wall0);
      call_cpu.push_back(cpu1 - cpu0);
      report.wall_s += static_cast<double>(wall1 - wall0) * 1e-9;
      report.cpu_s += static_cast<double>(cpu1 - cpu0) * 1e-9;
      points += r.point_count;
      surface_points += r.surface_point_count;
      correspondences += r.quality.correspondences;
      iterations += r.quality.iterations;
      switch (r.status) {
        case Status::Ok: ++report.ok; break;
        case Status::Degraded: ++report.degraded; break;
        case Status::Initialising: ++report.initialising; break;
        case Status::PredictionOnly: ++report.prediction_only; break;
        case Status::InvalidInput: ++report.invalid_input; break;
      }
    }
  }
  report.samples = total.size();
  const double n = static_cast<double>(report.samples);
  report.mean_points = points / n;
  report.mean_surface_points = surface_points / n;
  report.mean_correspondences = correspondences / n;
  report.mean_iterations = iterations / n;
  report.stages = {stage_stats("filter", std::move(filter)),
                   stage_stats("compensation", std::move(compensation)),
                   stage_stats("surface_points", std::move(surface)),
                   stage_stats("registration", std::move(registration)),
                   stage_stats("rest", std::move(rest)),
                   stage_stats("total", std::move(total)),
                   stage_stats("call_wall", std::move(call_wall)),
                   stage_stats("call_cpu", std::move(call_cpu))};
  return report;
}

std::string bench_json(const BenchReport& r) {
  std::ostringstream o;
  o << "{\n  \"source\": " << json_string(r.source) << ",\n  \"preset\": " << json_string(r.preset)
    << ",\n  \"stage_clock\": " << json_string(r.clock)
    << ",\n  \"sets\": [";
  for (std::size_t i = 0; i < r.sets.size(); ++i) o << (i ? ", " : "") << json_string(r.sets[i]);
  o << "],\n  \"cpu\": " << r.cpu << ",\n  \"repeat\": " << r.repeat << ",\n  \"warmup\": " << r.warmup
    << ",\n  \"scans_per_pass\": " << r.scans_per_pass << ",\n  \"samples\": " << r.samples
    << ",\n  \"status\": {\"ok\": " << r.ok << ", \"degraded\": " << r.degraded
    << ", \"initialising\": " << r.initialising << ", \"prediction_only\": " << r.prediction_only
    << ", \"invalid_input\": " << r.invalid_input << "},\n  \"mean_points\": " << num(r.mean_points)
    << ",\n  \"mean_surface_points\": " << num(r.mean_surface_points)
    << ",\n  \"mean_correspondences\": " << num(r.mean_correspondences)
    << ",\n  \"mean_iterations\": " << num(r.mean_iterations) << ",\n  \"wall_s\": " << num(r.wall_s)
    << ",\n  \"cpu_s\": " << num(r.cpu_s) << ",\n  \"stages\": {";
  for (std::size_t i = 0; i < r.stages.size(); ++i) {
    const StageStats& s = r.stages[i];
    o << (i ? ",\n" : "\n") << "    " << json_string(s.name) << ": {\"median_ms\": " << num(s.median_ms)
      << ", \"p99_ms\": " << num(s.p99_ms) << ", \"max_ms\": " << num(s.max_ms) << ", \"mean_ms\": " << num(s.mean_ms)
      << "}";
  }
  o << "\n  }\n}\n";
  return o.str();
}

void print_bench_table(const BenchReport& r, std::ostream& out) {
  char line[512];
  std::snprintf(line, sizeof line,
                "replay --bench: %s, preset %s, %zu scans x %u passes (+%u warm-up) on cpu %d, %s stage clock\n",
                r.source.c_str(), r.preset.c_str(), r.scans_per_pass, r.repeat, r.warmup, r.cpu, r.clock.c_str());
  out << line;
  std::snprintf(line, sizeof line,
                "  per scan: %.0f points, %.0f surface points, %.0f correspondences, %.1f iterations; ok %zu/%zu\n",
                r.mean_points, r.mean_surface_points, r.mean_correspondences, r.mean_iterations, r.ok, r.samples);
  out << line;
  std::snprintf(line, sizeof line, "  %-15s %10s %10s %10s %10s\n", "stage", "median ms", "p99 ms", "max ms", "mean ms");
  out << line;
  for (const StageStats& s : r.stages) {
    std::snprintf(line, sizeof line, "  %-15s %10.3f %10.3f %10.3f %10.3f\n", s.name.c_str(), s.median_ms, s.p99_ms,
                  s.max_ms, s.mean_ms);
    out << line;
  }
  std::snprintf(line, sizeof line, "  timed process() calls: %.3f s wall, %.3f s thread CPU\n", r.wall_s, r.cpu_s);
  out << line;
}

}  // namespace cfear::cli
