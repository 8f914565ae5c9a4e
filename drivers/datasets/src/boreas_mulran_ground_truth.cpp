#include <array>
#include <cmath>
#include <string>

#include "cfear/datasets/ground_truth.hpp"
#include "cfear/datasets/radar_source.hpp"
#include "cfear/datasets/stamps.hpp"
#include "text_lines.hpp"

namespace cfear::datasets {
namespace {

// Boreas' header as the dataset ships it, and the abbreviated form of its documentation; both
// list the same 13 columns in the same order.
constexpr std::array<std::string_view, 2> kBoreasHeaders = {
    "GPSTime,easting,northing,altitude,vel_east,vel_north,vel_up,roll,pitch,heading,angvel_z,angvel_y,angvel_x",
    "t,x,y,z,vx,vy,vz,r,p,y,wz,wy,wx"};

std::string without_blanks(std::string_view line) {
  std::string out;
  for (const char c : line)
    if (c != ' ' && c != '\t') out += c;
  return out;
}

// Reads "stamp, numbers…" rows and builds one pose each. A non-numeric first line is a header,
// which `header_ok` must accept.
template <typename HeaderOk, typename MakePose>
Trajectory read_stamped_rows(const std::filesystem::path& file, std::size_t numbers, const char* layout,
                             HeaderOk&& header_ok, MakePose&& make_pose) {
  Trajectory trajectory;
  std::vector<double> values(numbers);
  for_each_line(file, [&](std::string_view line, std::size_t number) {
    const auto fields = split_tokens(line, ", \t");
    if (fields.empty()) return;
    const std::string where = file.string() + ":" + std::to_string(number);
    const auto stamp = parse_stamp_ns(fields[0]);
    if (number == 1 && !stamp) {
      if (!header_ok(line)) throw SourceError(where + ": not the header of " + layout + ": '" + std::string(line) + "'");
      return;
    }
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

bool is_boreas_poses_header(std::string_view line) {
  const std::string compact = without_blanks(line);
  for (const auto header : kBoreasHeaders)
    if (compact == header) return true;
  return false;
}

Trajectory read_boreas_poses(const std::filesystem::path& file) {
  // values: easting, northing, altitude, vel ×3, roll, pitch, heading, angvel ×3.
  return read_stamped_rows(file, 12, "Boreas radar_poses.csv (GPSTime,easting,northing,…,heading,…)",
                           is_boreas_poses_header,
                           [](const std::vector<double>& v) { return planar_pose(v[0], v[1], v[8]); });
}

Trajectory read_mulran_poses(const std::filesystem::path& file) {
  return read_stamped_rows(
      file, 12, "MulRan global_pose.csv (ns + 3x4 row-major pose)", [](std::string_view) { return false; },
      [](const std::vector<double>& v) { return planar_pose(v[3], v[7], std::atan2(v[4], v[0])); });
}

}  // namespace cfear::datasets
