#include <string>

#include "cfear/datasets/ground_truth.hpp"
#include "cfear/datasets/radar_source.hpp"
#include "cfear/datasets/stamps.hpp"
#include "text_lines.hpp"

namespace cfear::datasets {
namespace {

// Reads "stamp, numbers…" rows (a non-numeric first line is a header) and builds one pose each.
template <typename MakePose>
Trajectory read_stamped_rows(const std::filesystem::path& file, std::size_t numbers,
                             const char* layout, MakePose&& make_pose) {
  Trajectory trajectory;
  std::vector<double> values(numbers);
  for_each_line(file, [&](std::string_view line, std::size_t number) {
    const auto fields = split_tokens(line, ", \t");
    if (fields.empty()) return;
    const std::string where = file.string() + ":" + std::to_string(number);
    const auto stamp = parse_stamp_ns(fields[0]);
    if (number == 1 && !stamp) return;  // header
    if (!stamp) throw SourceError(where + ": not a timestamp: '" + std::string(fields[0]) + "'");
    if (fields.size() < numbers + 1)
      throw SourceError(where + ": expected " + layout + " (" + std::to_string(numbers + 1) +
                        " fields), got " + std::to_string(fields.size()));
    for (std::size_t i = 0; i < numbers; ++i) values[i] = parse_double(fields[i + 1], where);
    trajectory.stamp_ns.push_back(*stamp);
    trajectory.poses.push_back(make_pose(values));
  });
  if (trajectory.poses.empty()) throw SourceError(file.string() + ": no poses");
  require_increasing(trajectory.stamp_ns, file.string());
  return trajectory;
}

}  // namespace

Trajectory read_boreas_poses(const std::filesystem::path& file) {
  return read_stamped_rows(file, 12, "t,x,y,z,vx,vy,vz,r,p,y,wz,wy,wx", [](const std::vector<double>& v) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = rotation_from_rpy(v[6], v[7], v[8]);
    pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    return pose;
  });
}

Trajectory read_mulran_poses(const std::filesystem::path& file) {
  return read_stamped_rows(file, 12, "ns + 3x4 row-major pose", [](const std::vector<double>& v) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) pose.linear()(r, c) = v[static_cast<std::size_t>(4 * r + c)];
      pose.translation()(r) = v[static_cast<std::size_t>(4 * r + 3)];
    }
    return pose;
  });
}

}  // namespace cfear::datasets
