#include "cfear/sim/ground_truth.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace cfear::sim {

std::vector<StampedPose> relative_to_first(const std::vector<StampedPose>& poses) {
  std::vector<StampedPose> out;
  out.reserve(poses.size());
  for (const auto& p : poses) out.push_back({p.stamp_ns, between(poses.front().pose, p.pose)});
  return out;
}

std::string kitti_line(const Pose& p) {
  const double c = std::cos(p.yaw);
  const double s = std::sin(p.yaw);
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.9e %.9e %.9e %.9e %.9e %.9e %.9e %.9e %.9e %.9e %.9e %.9e", c, -s, 0.0,
                p.x, s, c, 0.0, p.y, 0.0, 0.0, 1.0, 0.0);
  return buf;
}

std::string tum_line(const StampedPose& p) {
  char buf[256];
  const std::int64_t sec = p.stamp_ns / 1'000'000'000;
  const std::int64_t frac = p.stamp_ns % 1'000'000'000;
  std::snprintf(buf, sizeof buf, "%" PRId64 ".%09" PRId64 " %.9f %.9f %.9f %.9f %.9f %.9f %.9f", sec, frac,
                p.pose.x, p.pose.y, 0.0, 0.0, 0.0, std::sin(0.5 * p.pose.yaw), std::cos(0.5 * p.pose.yaw));
  return buf;
}

namespace {
std::ofstream open_for_writing(const std::filesystem::path& file) {
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  return out;
}
void finish(std::ofstream& out, const std::filesystem::path& file) {
  out.flush();
  if (!out) throw std::runtime_error("error writing " + file.string());
}
}  // namespace

void write_kitti(const std::filesystem::path& file, const std::vector<StampedPose>& poses) {
  auto out = open_for_writing(file);
  for (const auto& p : relative_to_first(poses)) out << kitti_line(p.pose) << '\n';
  finish(out, file);
}

void write_tum(const std::filesystem::path& file, const std::vector<StampedPose>& poses) {
  auto out = open_for_writing(file);
  out << "# timestamp x y z qx qy qz qw (simulated ground truth, frame of the first scan)\n";
  for (const auto& p : relative_to_first(poses)) out << tum_line(p) << '\n';
  finish(out, file);
}

void write_oxford_odometry(const std::filesystem::path& file, const std::vector<std::int64_t>& stamps_us,
                           const std::vector<StampedPose>& poses) {
  if (stamps_us.size() != poses.size()) throw std::invalid_argument("stamps and poses differ in length");
  auto out = open_for_writing(file);
  out << "source_timestamp,destination_timestamp,x,y,z,roll,pitch,yaw,source_radar_timestamp,"
         "destination_radar_timestamp\n";
  char buf[256];
  for (std::size_t k = 1; k < poses.size(); ++k) {
    const Pose rel = between(poses[k - 1].pose, poses[k].pose);
    // Oxford's frame is x forward, y right, z down: y and yaw are the negatives of the odometry frame's.
    std::snprintf(buf, sizeof buf, "%" PRId64 ",%" PRId64 ",%.9f,%.9f,0,0,0,%.9f,%" PRId64 ",%" PRId64 "\n",
                  stamps_us[k], stamps_us[k - 1], rel.x, -rel.y, -rel.yaw, stamps_us[k], stamps_us[k - 1]);
    out << buf;
  }
  finish(out, file);
}

}  // namespace cfear::sim
