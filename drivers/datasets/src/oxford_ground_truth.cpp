#include <array>
#include <string>

#include "cfear/datasets/ground_truth.hpp"
#include "cfear/datasets/radar_source.hpp"
#include "cfear/datasets/stamps.hpp"
#include "text_lines.hpp"

namespace cfear::datasets {
namespace {

enum Column { Source, Destination, X, Y, Z, Roll, Pitch, Yaw, Count };
constexpr std::array<std::string_view, Count> kNames = {"source_timestamp", "destination_timestamp", "x", "y",
                                                        "z", "roll", "pitch", "yaw"};

// Column index of every name in kNames, -1 where the header lacks it.
std::array<int, Count> column_indices(std::string_view header) {
  std::array<int, Count> index{};
  index.fill(-1);
  const auto fields = split_tokens(header, ",");
  for (std::size_t c = 0; c < fields.size(); ++c)
    for (std::size_t n = 0; n < kNames.size(); ++n)
      if (fields[c] == kNames[n]) index[n] = static_cast<int>(c);
  return index;
}

}  // namespace

bool is_oxford_odometry_header(std::string_view line) {
  for (const int i : column_indices(line))
    if (i < 0) return false;
  return true;
}

Trajectory read_oxford_odometry(const std::filesystem::path& file) {
  std::array<int, Count> index{};
  Trajectory trajectory;
  Eigen::Isometry3d absolute = Eigen::Isometry3d::Identity();
  for_each_line(file, [&](std::string_view line, std::size_t number) {
    const std::string where = file.string() + ":" + std::to_string(number);
    if (number == 1) {
      index = column_indices(line);
      for (std::size_t n = 0; n < Count; ++n)
        if (index[n] < 0)
          throw SourceError(where + ": header lacks column '" + std::string(kNames[n]) +
                            "' (expected Oxford radar_odometry.csv)");
      return;
    }
    const auto fields = split_tokens(line, ",");
    if (fields.empty()) return;
    auto field = [&](Column c) {
      const auto i = static_cast<std::size_t>(index[static_cast<std::size_t>(c)]);
      if (i >= fields.size()) throw SourceError(where + ": too few fields");
      return fields[i];
    };
    auto stamp_ns = [&](Column c) {
      const auto us = parse_integer(field(c));
      if (!us) throw SourceError(where + ": not an integer µs timestamp: '" + std::string(field(c)) + "'");
      return *us * 1000;
    };
    const std::int64_t destination = stamp_ns(Destination);
    if (trajectory.poses.empty()) {
      trajectory.stamp_ns.push_back(destination);
      trajectory.poses.push_back(absolute);
    } else if (destination != trajectory.stamp_ns.back()) {
      throw SourceError(where + ": destination_timestamp " + std::string(field(Destination)) +
                        " is not the previous row's source_timestamp: the rows do not chain");
    }
    // Oxford's frame is x forward, y right, z down; the odometry frame's y and yaw are the negatives.
    absolute = absolute * planar_pose(parse_double(field(X), where), -parse_double(field(Y), where),
                                      -parse_double(field(Yaw), where));
    trajectory.stamp_ns.push_back(stamp_ns(Source));
    trajectory.poses.push_back(absolute);
  });
  if (trajectory.poses.empty()) throw SourceError(file.string() + ": no poses");
  require_increasing(trajectory.stamp_ns, file.string());
  return trajectory;
}

}  // namespace cfear::datasets
