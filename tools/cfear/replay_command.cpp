// `cfear replay`: command-line options -> ReplayOptions -> run_replay.
#include <CLI/CLI.hpp>

#include <sched.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "cfear/config.hpp"
#include "commands.hpp"
#include "replay.hpp"
#include "replay_bench.hpp"

namespace cfear::cli {
namespace {

const char* type_name(ParamType type) {
  switch (type) {
    case ParamType::Bool: return "bool";
    case ParamType::UInt: return "uint";
    case ParamType::Double: return "real";
    case ParamType::Enum: return "enum";
  }
  return "?";
}

void print_parameters(const Config& config) {
  std::cout << "Estimator parameters (set with --set key=value); values shown for the chosen preset:\n";
  for (const auto& p : parameters()) {
    std::string line = "  " + std::string(p.name) + " = " + get_parameter(config, p.name).value_or("?");
    line += "  [" + std::string(type_name(p.type));
    if (!p.unit.empty()) line += ", " + std::string(p.unit);
    if (!p.choices.empty()) {
      line += ": ";
      for (std::size_t i = 0; i < p.choices.size(); ++i) line += (i ? "|" : "") + std::string(p.choices[i]);
    }
    line += "]  " + std::string(p.doc);
    std::cout << line << '\n';
  }
}

// The closing line's figures for batch jobs (one JSON object; keys as ReplaySummary's members).
void write_summary_json(const ReplaySummary& s, const std::filesystem::path& file) {
  std::ofstream out(file);
  char text[512];
  std::snprintf(text, sizeof text,
                "{\"scans\": %zu, \"dropped\": %zu, \"resets\": %zu, \"ok\": %zu, \"initialising\": %zu, "
                "\"degraded\": %zu, \"prediction_only\": %zu, \"invalid_input\": %zu, \"median_total_ms\": %.6g, "
                "\"wall_s\": %.6g}\n",
                s.scans, s.dropped, s.resets, s.ok, s.initialising, s.degraded, s.prediction_only, s.invalid_input,
                s.median_total_ms, s.wall_s);
  out << text;
  if (!out.flush()) throw ReplayError(file.string() + ": cannot write");
}

}  // namespace

void add_replay_command(CLI::App& app) {
  auto options = std::make_shared<ReplayOptions>();
  auto list_params = std::make_shared<bool>(false);
  auto bench = std::make_shared<BenchOptions>();
  auto* cmd = app.add_subcommand("replay", "Run the odometry over a recorded radar sequence and write poses");
  cmd->footer(
      "Writes into --out: poses_kitti.txt (one 3x4 pose per scan), times.txt (its stamps, s),\n"
      "poses_tum.txt (stamp x y z qx qy qz qw) and scans.csv (per-scan status, counts, quality,\n"
      "timings), and summary.json (the closing line's figures, machine-readable). Poses are the\n"
      "sensor's at each scan's mid-sweep time. Exit status 0 on success, 1 for bad input data or an\n"
      "unwritable output, 64 for a usage error.");

  auto set_source = [options](DatasetKind kind) {
    return [options, kind](const std::string& path) {
      options->source.kind = kind;
      options->source.path = path;
    };
  };
  auto* group = cmd->add_option_group("input", "Recorded sequence (give one)");
  group->add_option_function<std::string>("--oxford", set_source(DatasetKind::Oxford),
                                          "Oxford Radar RobotCar folder (radar.timestamps + radar/*.png)");
  group->add_option_function<std::string>("--boreas", set_source(DatasetKind::Boreas),
                                          "Boreas radar folder (<us>.png)");
  group->add_option_function<std::string>("--mulran", set_source(DatasetKind::MulranPolar),
                                          "MulRan sequence or polar PNG folder (<ns>.png, rows = range bins)");
  group->add_option_function<std::string>("--mulran-ray", set_source(DatasetKind::MulranRay),
                                          "MulRan ray CSV file or folder of them");
  group->add_option_function<std::string>("--polar", set_source(DatasetKind::PolarPng),
                                          "Folder of metadata-free polar PNGs (see --polar-* options)");
  group->add_option_function<std::string>("--capture", set_source(DatasetKind::Capture),
                                          "Radar capture: native (cfear record), pcap/pcapng or .colraw (auto-detected)");
  group->require_option(0, 1);

  cmd->add_option("--out", options->out_dir, "Output folder (created if missing)");
  cmd->add_option("--preset", options->preset, "Estimator preset: cfeard (ours), cfear-1, cfear-2, cfear-3 (published)")->capture_default_str();
  cmd->add_option_function<std::string>("--sensor", [options](const std::string& s) { options->sensor_preset = s; },
                                        "Sensor preset: cts350x or cir204 (default: from the dataset)");
  cmd->add_option_function<bool>("--clockwise", [options](bool cw) { options->clockwise = cw; },
                                 "Sensor angles increase clockwise (default: the dataset's; Oxford true). "
                                 "Same as --set sensor.clockwise=…");
  cmd->add_option("--set", options->sets, "Estimator parameter override key=value (repeatable; see --list-params)")
      ->take_all();
  cmd->add_flag("--list-params", *list_params, "Print every estimator parameter with its value and exit");

  auto& src = options->source;
  cmd->add_option_function<std::uint32_t>("--bins", [options](std::uint32_t b) { options->source.bins = b; },
                                          "Expected range bins per azimuth (default: the dataset's)");
  cmd->add_option_function<double>("--resolution", [options](double r) { options->source.range_resolution_m = r; },
                                   "Range resolution in m/bin (default: the dataset's)");
  cmd->add_option_function<double>("--range-offset", [options](double r) { options->source.range_offset_m = r; },
                                   "Range offset in m (default: the dataset's; Boreas -0.31)");
  cmd->add_option_function<std::string>(
         "--polar-layout",
         [options](const std::string& v) { options->source.polar.rows_are_azimuths = v == "azimuth-rows"; },
         "--polar: azimuth-rows (default) or bin-rows")
      ->check(CLI::IsMember({"azimuth-rows", "bin-rows"}));
  cmd->add_option("--polar-azimuths", src.polar.azimuths, "--polar: expected azimuths per scan (0 = from image)");
  cmd->add_option("--polar-timestamps", src.polar.timestamps,
                  "--polar: times file, one stamp per PNG in name order (default: stamps from file names)");
  cmd->add_option("--polar-rotation-hz", src.polar.rotation_hz, "--polar: rotation rate, spreads azimuth stamps")
      ->capture_default_str();
  cmd->add_flag("--polar-stamp-last", src.polar.stamp_is_last_azimuth,
                "--polar: a file's stamp is its last azimuth's (default: first)");

  cmd->add_option("--radar-port", src.radar_port, "--capture pcap: TCP port of the radar")->capture_default_str();
  cmd->add_option("--max-missing-share", src.max_missing_share,
                  "--capture: a scan missing more of its azimuths is dropped (cfeard assembly.max_missing_share)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.9));
  cmd->add_option("--reset-gap-ms", options->reset_gap_ms,
                  "--capture: a gap between scans over this resets the estimator (cfeard assembly.reset_gap_ms)")
      ->capture_default_str()
      ->check(CLI::Range(10, 600000));
  cmd->add_option("--first-scan", options->first_scan,
                  "Skip this many scans of the sequence first (start mid-drive, e.g. at speed)");
  cmd->add_option("--max-scans", options->max_scans, "Stop after this many scans (0 = all)");
  cmd->add_flag("--skip-bad", options->skip_bad_scans,
                "Count an unreadable scan as dropped and go on (default: stop with an error)");
  cmd->add_option("--bench", bench->json,
                  "Benchmark instead of writing poses: time the estimator per stage over the loaded sequence, "
                  "pinned to one core; JSON to this file (- = stdout), a table on stderr");
  cmd->add_option("--repeat", bench->repeat, "--bench: timed passes over the sequence")->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--warmup", bench->warmup, "--bench: untimed passes first")->capture_default_str();
  cmd->add_option("--bench-clock", bench->clock,
                  "--bench: stage clock, wall (steady clock) or cpu (thread CPU time, immune to preemption)")
      ->capture_default_str()
      ->check(CLI::IsMember({"wall", "cpu"}));
  cmd->add_option("--cpu", bench->cpu, "--bench: core to pin to (default: the current one)")
      ->check(CLI::Range(0, CPU_SETSIZE - 1));
  cmd->add_flag_callback("--quiet", [options] { options->progress = false; }, "No progress line on stderr");

  cmd->callback([options, list_params, bench] {
    try {
      if (*list_params) {
        const datasets::SensorInfo sensor = options->source.path.empty()
                                                ? datasets::SensorInfo{}
                                                : open_source(options->source)->sensor();
        print_parameters(make_config(*options, sensor));
        return;
      }
      if (options->source.path.empty())
        throw ReplayError("no input: give one of --oxford, --boreas, --mulran, --mulran-ray, --polar, --capture");
      if (!bench->json.empty()) {
        const BenchReport report = run_replay_bench(*options, *bench, std::cerr);
        print_bench_table(report, std::cerr);
        const std::string json = bench_json(report);
        if (bench->json == "-") {
          std::cout << json << std::flush;
        } else {
          std::ofstream out(bench->json);
          if (!(out << json)) throw ReplayError("--bench: cannot write " + bench->json.string());
        }
        return;
      }
      if (options->out_dir.empty()) throw ReplayError("--out DIR is required");
      const ReplaySummary s = run_replay(*options, std::cerr);
      std::fprintf(stderr,
                   "replay: %zu scans in %.1f s, median %.2f ms/scan; ok %zu, initialising %zu, degraded %zu, "
                   "prediction-only %zu, invalid %zu, dropped %zu -> %s\n",
                   s.scans, s.wall_s, s.median_total_ms, s.ok, s.initialising, s.degraded, s.prediction_only,
                   s.invalid_input, s.dropped, options->out_dir.c_str());
      write_summary_json(s, std::filesystem::path(options->out_dir) / kSummaryJson);
    } catch (const std::exception& e) {
      std::cerr << "cfear replay: error: " << e.what() << '\n';
      throw CLI::RuntimeError(1);
    }
  });
}

}  // namespace cfear::cli
