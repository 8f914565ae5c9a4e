#include <array>
#include <string>

#include "cfear/datasets/ground_truth.hpp"
#include "cfear/datasets/radar_source.hpp"
#include "cfear/datasets/stamps.hpp"
#include "text_lines.hpp"

namespace cfear::datasets {

Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Trajectory read_oxford_odometry(const std::filesystem::path& file) {
  // Column indices by name, from the header.
  enum Column { Source, Destination, X, Y, Z, Roll, Pitch, Yaw, SourceRadar, DestinationRadar, Count };
  static constexpr std::array<std::string_view, Count> names = {
      "source_timestamp", "destination_timestamp", "x", "y", "z", "roll", "pitch", "yaw",
      "source_radar_timestamp", "destination_radar_timestamp"};
  std::array<int, Count> index{};
  index.fill(-1);

  Trajectory trajectory;
  Eigen::Isometry3d absolute = Eigen::Isometry3d::Identity();
  for_each_line(file, [&](std::string_view line, std::size_t number) {
    const std::string where = file.string() + ":" + std::to_string(number);
    const auto fields = split_tokens(line, ",");
    if (fields.empty()) return;
    if (number == 1) {
      for (std::size_t c = 0; c < fields.size(); ++c)
        for (std::size_t n = 0; n < names.size(); ++n)
          if (fields[c] == names[n]) index[n] = static_cast<int>(c);
      for (std::size_t n = 0; n < SourceRadar; ++n)
        if (index[n] < 0)
          throw SourceError(where + ": header lacks column '" + std::string(names[n]) +
                            "' (expected Oxford radar_odometry.csv)");
      return;
    }
    auto field = [&](Column c) {
      const auto i = static_cast<std::size_t>(index[static_cast<std::size_t>(c)]);
      if (i >= fields.size()) throw SourceError(where + ": too few fields");
      return fields[i];
    };
    auto stamp = [&](Column radar, Column plain) {
      const auto token = index[static_cast<std::size_t>(radar)] >= 0 ? field(radar) : field(plain);
      const auto us = parse_integer(token);
      if (!us) throw SourceError(where + ": not an integer µs timestamp: '" + std::string(token) + "'");
      return *us * 1000;
    };
    Eigen::Isometry3d relative = Eigen::Isometry3d::Identity();
    relative.linear() = rotation_from_rpy(parse_double(field(Roll), where), parse_double(field(Pitch), where),
                                          parse_double(field(Yaw), where));
    relative.translation() = Eigen::Vector3d(parse_double(field(X), where), parse_double(field(Y), where),
                                             parse_double(field(Z), where));
    if (trajectory.poses.empty()) {
      trajectory.stamp_ns.push_back(stamp(DestinationRadar, Destination));
      trajectory.poses.push_back(absolute);
    }
    absolute = absolute * relative;
    trajectory.stamp_ns.push_back(stamp(SourceRadar, Source));
    trajectory.poses.push_back(absolute);
  });
  if (trajectory.poses.empty()) throw SourceError(file.string() + ": no poses");
  require_increasing(trajectory.stamp_ns, file.string());
  return trajectory;
}

}  // namespace cfear::datasets
