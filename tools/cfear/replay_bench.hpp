#pragma once
// `cfear replay --bench FILE`: times the estimator per stage on a recorded sequence (any
// source replay reads) instead of writing poses. Every scan is loaded first, so reading and
// PNG decoding stay outside the timed region; the thread is pinned to one core; whole passes
// over the sequence are repeated from a reset estimator, the first --warmup passes untimed.
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "replay.hpp"

namespace cfear::cli {

struct BenchOptions {
  std::filesystem::path json;  // "-" = stdout
  std::uint32_t repeat = 5;    // timed passes
  std::uint32_t warmup = 1;    // untimed passes first (page faults, caches, branch predictors)
  int cpu = -1;                // core to pin to; -1 = the core the process is running on
  // The estimator's stage clock: "wall" (steady clock: what a deadline sees) or "cpu" (this
  // thread's CPU time: what the code costs, without preemption on a shared machine).
  std::string clock = "wall";
};

struct StageStats {
  std::string name;
  double median_ms = 0, p99_ms = 0, max_ms = 0, mean_ms = 0;
};

struct BenchReport {
  std::string source;  // the folder or file
  std::string preset;
  std::string clock;
  std::vector<std::string> sets;
  int cpu = -1;
  std::uint32_t repeat = 0, warmup = 0;
  std::size_t scans_per_pass = 0, samples = 0;
  std::size_t ok = 0, degraded = 0, initialising = 0, prediction_only = 0, invalid_input = 0;
  double mean_points = 0, mean_surface_points = 0, mean_correspondences = 0, mean_iterations = 0;
  // Estimator stages (its StageClock, steady clock), "rest" = total - the four stages, and the
  // whole process() call measured outside it in wall time and in this thread's CPU time.
  std::vector<StageStats> stages;
  double wall_s = 0, cpu_s = 0;  // the timed passes' process() calls, summed
};

// Nearest-rank statistics of `ns` (not sorted on entry).
StageStats stage_stats(std::string name, std::vector<std::int64_t> ns);

// Throws ReplayError (bad options, unknown core, empty sequence) or datasets::SourceError.
BenchReport run_replay_bench(const ReplayOptions& options, const BenchOptions& bench, std::ostream& log);

std::string bench_json(const BenchReport& report);
void print_bench_table(const BenchReport& report, std::ostream& out);

}  // namespace cfear::cli
