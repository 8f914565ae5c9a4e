// Oxford Radar RobotCar folders: radar.timestamps ("<µs> <valid>" per scan) lists the scans;
// radar/<µs>.png holds each one.
#include <string>

#include "cfear/datasets/navtech_png.hpp"
#include "cfear/datasets/sources.hpp"
#include "cfear/datasets/stamps.hpp"
#include "text_lines.hpp"

namespace cfear::datasets {
namespace {

std::filesystem::path find_first(std::initializer_list<std::filesystem::path> candidates, bool folder) {
  std::error_code ec;
  for (const auto& c : candidates)
    if (folder ? std::filesystem::is_directory(c, ec) : std::filesystem::is_regular_file(c, ec)) return c;
  return {};
}

// The simulator's sequence.txt, when present: applies what it says about the sensor.
void apply_sequence_info(const std::filesystem::path& dir, SensorInfo& sensor) {
  const auto file = find_first({dir / "sequence.txt", dir.parent_path() / "sequence.txt"}, false);
  if (file.empty()) return;
  for_each_line(file, [&](std::string_view line, std::size_t number) {
    const auto tokens = split_tokens(line, " \t");
    if (tokens.size() != 2) return;
    const std::string where = file.string() + ":" + std::to_string(number);
    if (tokens[0] == "clockwise") sensor.clockwise = tokens[1] == "1" || tokens[1] == "true";
    if (tokens[0] == "range_resolution_m") sensor.range_resolution_m = parse_double(tokens[1], where);
    if (tokens[0] == "sensor") sensor.model = tokens[1] == "cir204" ? "CIR204 (simulated)" : "CTS350-X (simulated)";
    if (tokens[0] == "bins") {
      const auto bins = parse_integer(tokens[1]);
      if (!bins || *bins <= 0 || *bins > 65535) throw SourceError(where + ": bad bin count");
      sensor.bins = static_cast<std::uint32_t>(*bins);
    }
  });
}

}  // namespace

std::unique_ptr<RadarSource> open_oxford(const std::filesystem::path& dir, const OxfordOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw SourceError(dir.string() + ": no such folder");
  const auto timestamps = find_first(
      {dir / "radar.timestamps", dir.parent_path() / "radar.timestamps"}, false);
  if (timestamps.empty())
    throw SourceError(dir.string() + ": no radar.timestamps in this folder or its parent");
  const auto png_dir = find_first({dir / "radar", dir}, true);

  std::vector<NavtechPngSource::Frame> frames;
  std::int64_t previous = 0;
  for_each_line(timestamps, [&](std::string_view line, std::size_t number) {
    const auto tokens = split_tokens(line, " \t");
    if (tokens.empty()) return;
    const std::string where = timestamps.string() + ":" + std::to_string(number);
    const auto stamp_us = parse_integer(tokens[0]);
    if (!stamp_us || tokens.size() > 2 || (tokens.size() == 2 && !parse_integer(tokens[1])))
      throw SourceError(where + ": expected '<timestamp_us> <valid>', got '" + std::string(line) + "'");
    if (!frames.empty() && *stamp_us <= previous)
      throw SourceError(where + ": timestamp " + std::to_string(*stamp_us) +
                        " is not after the previous one (" + std::to_string(previous) + ")");
    previous = *stamp_us;
    if (options.skip_invalid && tokens.size() == 2 && *parse_integer(tokens[1]) == 0) return;
    auto file = png_dir / (std::string(tokens[0]) + ".png");
    if (!std::filesystem::is_regular_file(file, ec))
      throw SourceError(file.string() + ": missing (listed in " + where + ")");
    frames.push_back({*stamp_us * 1000, std::move(file)});
  });
  if (frames.empty()) throw SourceError(timestamps.string() + ": lists no valid scans");

  SensorInfo sensor;
  sensor.model = "CTS350-X";
  sensor.bins = 0;
  sensor.range_resolution_m = 0.0438;
  sensor.range_offset_m = 0.0;
  sensor.clockwise = true;
  apply_sequence_info(dir, sensor);
  if (options.bins != 0) sensor.bins = options.bins;
  sensor.range_resolution_m = options.range_resolution_m.value_or(sensor.range_resolution_m);
  sensor.range_offset_m = options.range_offset_m.value_or(sensor.range_offset_m);
  sensor.clockwise = options.clockwise.value_or(sensor.clockwise);
  return std::make_unique<NavtechPngSource>(std::move(frames), sensor);
}

}  // namespace cfear::datasets
