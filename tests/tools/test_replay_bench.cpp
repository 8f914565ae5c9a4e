// `cfear replay --bench`: through the real executable on a small simulated Oxford folder (its
// JSON parses and its fields are consistent with the run), its statistics, and its errors.
#include <catch2/catch.hpp>

#include <sched.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "json_reader.hpp"
#include "replay_bench.hpp"
#include "synthetic_oxford.hpp"
#include "cli_run.hpp"
#include "temp_dir.hpp"

using namespace cfear;
using test::run_cli;
using test::slurp;
using Catch::Matchers::Contains;

TEST_CASE("replay --bench writes JSON that parses, with one sample per scan and pass, stages in order") {
  test::TempDir tmp;
  const test::SyntheticDrive drive;
  test::write_synthetic_oxford(tmp / "seq", drive);
  const auto json_path = tmp / "bench.json";
  std::string err;
  const int cpu = sched_getcpu();
  REQUIRE(run_cli("replay --oxford " + (tmp / "seq").string() + " --bench " + json_path.string() +
                      " --repeat 3 --warmup 1 --cpu " + std::to_string(cpu) + " --set filter.k=12 --quiet",
                  tmp, err) == 0);
  INFO(err);
  CHECK_THAT(err, Contains("registration") && Contains("median ms"));  // the table on stderr

  const test::Json j = test::JsonReader::parse(slurp(json_path));
  CHECK(j["preset"].string == "cfeard");
  CHECK(j["stage_clock"].string == "wall");
  REQUIRE(j["sets"].array.size() == 1);
  CHECK(j["sets"].array[0].string == "filter.k=12");
  CHECK(j["cpu"].number == cpu);
  CHECK(j["repeat"].number == 3);
  CHECK(j["warmup"].number == 1);
  CHECK(j["scans_per_pass"].number == static_cast<double>(drive.scans));
  CHECK(j["samples"].number == static_cast<double>(3 * drive.scans));  // warm-up pass excluded
  const test::Json& status = j["status"];
  CHECK(status["ok"].number + status["degraded"].number + status["initialising"].number +
            status["prediction_only"].number + status["invalid_input"].number ==
        j["samples"].number);
  CHECK(status["initialising"].number == 3);  // once per pass: each pass starts from a reset
  CHECK(status["ok"].number > 0);
  CHECK(j["mean_surface_points"].number > 0);
  CHECK(j["mean_correspondences"].number > 0);
  CHECK(j["wall_s"].number > 0);
  CHECK(j["cpu_s"].number > 0);
  CHECK(j["cpu_s"].number <= j["wall_s"].number * 1.05 + 1e-3);  // one thread's CPU cannot outrun its wall time

  const test::Json& stages = j["stages"];
  for (const char* name : {"filter", "compensation", "surface_points", "registration", "rest", "total", "call_wall",
                           "call_cpu"}) {
    INFO(name);
    REQUIRE(stages.has(name));
    const test::Json& s = stages[name];
    CHECK(s["median_ms"].number >= 0);
    CHECK(s["median_ms"].number <= s["p99_ms"].number);
    CHECK(s["p99_ms"].number <= s["max_ms"].number);
    CHECK(s["mean_ms"].number <= s["max_ms"].number);
  }
  CHECK(stages["registration"]["median_ms"].number > 0);
  // The stages add up to the estimator's total; the call measured outside includes it.
  CHECK(stages["total"]["max_ms"].number >= stages["registration"]["max_ms"].number);
  CHECK(stages["call_wall"]["median_ms"].number >= stages["total"]["median_ms"].number);
  // Summed per-call wall time = mean x samples.
  CHECK(stages["call_wall"]["mean_ms"].number * j["samples"].number * 1e-3 ==
        Approx(j["wall_s"].number).epsilon(1e-3));
}

TEST_CASE("replay --bench --bench-clock cpu times the stages in thread CPU time, JSON to stdout") {
  test::TempDir tmp;
  test::write_synthetic_oxford(tmp / "seq", {.scans = 4});
  std::string err;
  REQUIRE(run_cli("replay --oxford " + (tmp / "seq").string() + " --bench - --repeat 2 --bench-clock cpu --quiet",
                  tmp, err) == 0);
  const test::Json j = test::JsonReader::parse(slurp(tmp / "stdout.txt"));
  CHECK(j["stage_clock"].string == "cpu");
  CHECK(j["samples"].number == 8);
  CHECK(j["stages"]["total"]["median_ms"].number > 0);
}

TEST_CASE("replay --bench statistics are nearest-rank") {
  std::vector<std::int64_t> ns;
  for (int i = 100; i >= 1; --i) ns.push_back(i * 1'000'000LL);  // 1..100 ms, unsorted
  const cli::StageStats s = cli::stage_stats("x", ns);
  CHECK(s.median_ms == Approx(50.0));
  CHECK(s.p99_ms == Approx(99.0));
  CHECK(s.max_ms == Approx(100.0));
  CHECK(s.mean_ms == Approx(50.5));
  const cli::StageStats one = cli::stage_stats("y", {7'000'000});
  CHECK(one.median_ms == Approx(7.0));
  CHECK(one.p99_ms == Approx(7.0));
  CHECK(cli::stage_stats("z", {}).max_ms == 0.0);
}

TEST_CASE("replay --bench rejects what it cannot do, with the option named") {
  test::TempDir tmp;
  test::write_synthetic_oxford(tmp / "seq", {.scans = 2});
  cli::ReplayOptions options;
  options.source.path = tmp / "seq";
  options.progress = false;
  std::ostringstream log;
  cli::BenchOptions bench;
  bench.json = tmp / "b.json";
  SECTION("no timed pass") {
    bench.repeat = 0;
    CHECK_THROWS_WITH(cli::run_replay_bench(options, bench, log), Contains("--repeat"));
  }
  SECTION("unknown clock") {
    bench.clock = "tsc";
    CHECK_THROWS_WITH(cli::run_replay_bench(options, bench, log), Contains("--bench-clock") && Contains("tsc"));
  }
  SECTION("a core that does not exist") {
    bench.cpu = CPU_SETSIZE - 1;
    CHECK_THROWS_WITH(cli::run_replay_bench(options, bench, log), Contains("--cpu") && Contains("cannot pin"));
  }
  SECTION("nothing left after --first-scan") {
    options.first_scan = 2;
    CHECK_THROWS_WITH(cli::run_replay_bench(options, bench, log), Contains("no scans"));
  }
  std::string err;
  CHECK(run_cli("replay --oxford " + (tmp / "seq").string() + " --bench " + (tmp / "x.json").string() +
                    " --bench-clock tsc",
                tmp, err) != 0);
  CHECK_THAT(err, Contains("--bench-clock"));
}
