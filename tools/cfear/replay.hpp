#pragma once
// `cfear replay`: runs the estimator over a recorded sequence and writes one pose per scan
// (KITTI + times, TUM) and a per-scan CSV. The command-line layer only fills ReplayOptions.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cfear/config.hpp"
#include "cfear/datasets/radar_source.hpp"
#include "cfear/datasets/sources.hpp"

namespace cfear::cli {

struct ReplayError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class DatasetKind { Oxford, Boreas, MulranPolar, MulranRay, PolarPng, Capture };

struct SourceOptions {
  DatasetKind kind = DatasetKind::Oxford;
  std::filesystem::path path;
  // Overrides of the dataset's own geometry (unset: the dataset's value).
  std::optional<std::uint32_t> bins;
  std::optional<double> range_resolution_m;
  std::optional<double> range_offset_m;
  datasets::PolarPngOptions polar;  // --polar only (layout, azimuths, timestamps, rotation)
  // --capture only: pcap radar port, cfeard's assembly.max_missing_share.
  std::uint16_t radar_port = 6317;
  double max_missing_share = 0.05;
};

struct ReplayOptions {
  SourceOptions source;
  std::filesystem::path out_dir;
  std::string preset = "cfeard";
  std::optional<std::string> sensor_preset;        // "cts350x" / "cir204"; unset: by dataset
  std::optional<bool> clockwise;                   // unset: the dataset's own direction
  std::vector<std::string> sets;                   // "key=value", applied last, in order
  std::size_t first_scan = 0;                      // scans of the source skipped before the first processed
  std::size_t max_scans = 0;                       // 0 = all
  bool skip_bad_scans = false;                     // unreadable scan: count as dropped, go on
  bool progress = true;
  // --capture: reset the estimator as cfeard does (radar restart; a gap over this between
  // processed scans, cfeard's assembly.reset_gap_ms), so poses equal the daemon's.
  std::uint32_t reset_gap_ms = 1500;
};

struct ReplaySummary {
  std::size_t scans = 0;       // processed by the estimator
  std::size_t dropped = 0;     // unreadable, skipped with --skip-bad
  std::size_t resets = 0;      // estimator resets (--capture: restarts and gaps)
  std::size_t ok = 0, initialising = 0, degraded = 0, prediction_only = 0, invalid_input = 0;
  double median_total_ms = 0.0;
  double wall_s = 0.0;
};

std::unique_ptr<datasets::RadarSource> open_source(const SourceOptions& options);

// The estimator configuration replay will use for `sensor` (preset, direction, capacities,
// --set overrides), validated. Throws ReplayError with the offending parameter named.
Config make_config(const ReplayOptions& options, const datasets::SensorInfo& sensor);

// Throws ReplayError (bad options, config, output folder) or datasets::SourceError (bad input).
// A capture's notes (CaptureSource::notes()) are written to `log` at the end.
ReplaySummary run_replay(const ReplayOptions& options, std::ostream& log);

// Output file names inside out_dir.
inline constexpr const char* kKittiPoses = "poses_kitti.txt";
inline constexpr const char* kKittiTimes = "times.txt";
inline constexpr const char* kTumPoses = "poses_tum.txt";
inline constexpr const char* kScanCsv = "scans.csv";
inline constexpr const char* kSummaryJson = "summary.json";  // written by the command (replay_command.cpp)

}  // namespace cfear::cli
