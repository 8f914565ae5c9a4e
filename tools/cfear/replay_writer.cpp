#include "replay_writer.hpp"

#include <cinttypes>
#include <cstdio>
#include <numbers>

#include "cfear/datasets/trajectory.hpp"
#include "cfear/eval/pose_io.hpp"
#include "cfear/result.hpp"
#include "replay.hpp"

namespace cfear::cli {
namespace {

std::ofstream open_out(const std::filesystem::path& file) {
  std::ofstream out(file);
  if (!out) throw ReplayError(file.string() + ": cannot open for writing");
  return out;
}

double ms(std::int64_t ns) { return static_cast<double>(ns) * 1e-6; }

}  // namespace

ReplayWriter::ReplayWriter(const std::filesystem::path& out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw ReplayError(out_dir.string() + ": cannot create output folder (" + ec.message() + ")");
  kitti_ = open_out(out_dir / kKittiPoses);
  times_ = open_out(out_dir / kKittiTimes);
  tum_ = open_out(out_dir / kTumPoses);
  csv_ = open_out(out_dir / kScanCsv);
  tum_ << "# t x y z qx qy qz qw  (sensor pose at the scan's mid-sweep time, odometry frame)\n";
  csv_ << "index,scan_stamp_ns,stamp_ns,status,input_error,drop_reason,x,y,yaw,vx,vy,yaw_rate,"
          "points,surface_points,correspondences,min_information_eigenvalue,final_cost,iterations,"
          "outer_passes,new_keyframe,read_ms,filter_ms,compensation_ms,surface_ms,registration_ms,total_ms,"
          "std_x_m,std_y_m,std_yaw_deg\n";
}

void ReplayWriter::write_pose(const Result& result, std::int64_t stamp_ns) {
  const auto pose = datasets::planar_pose(result.pose.x, result.pose.y, result.pose.yaw);
  kitti_ << eval::kitti_line(pose) << '\n';
  times_ << eval::seconds_text(stamp_ns) << '\n';
  const Eigen::Quaterniond q(pose.linear());
  char buffer[160];
  std::snprintf(buffer, sizeof(buffer), " %.12g %.12g 0 0 0 %.12g %.12g", result.pose.x, result.pose.y,
                q.z(), q.w());
  tum_ << eval::seconds_text(stamp_ns) << buffer << '\n';
}

void ReplayWriter::write_row(std::size_t index, std::int64_t scan_stamp_ns, const Result* r, double read_ms,
                             const char* drop_reason) {
  char buffer[640];
  if (r == nullptr) {
    std::snprintf(buffer, sizeof(buffer), "%zu,%" PRId64 ",,dropped,,%s,,,,,,,,,,,,,,,%.3f,,,,,,,,\n", index,
                  scan_stamp_ns, drop_reason, read_ms);
  } else {
    const auto& t = r->timings;
    std::snprintf(buffer, sizeof(buffer),
                  "%zu,%" PRId64 ",%" PRId64 ",%s,%s,,%.6f,%.6f,%.8f,%.5f,%.5f,%.6f,%u,%u,%u,%.6g,%.6g,%u,%u,%d,"
                  "%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.6g,%.6g,%.6g\n",
                  index, scan_stamp_ns, r->stamp_ns, to_string(r->status), to_string(r->input_error), r->pose.x,
                  r->pose.y, r->pose.yaw, r->velocity.vx, r->velocity.vy, r->velocity.yaw_rate, r->point_count,
                  r->surface_point_count, r->quality.correspondences, r->quality.min_information_eigenvalue,
                  r->quality.final_cost, r->quality.iterations, r->quality.outer_passes, r->new_keyframe ? 1 : 0,
                  read_ms, ms(t.filter_ns), ms(t.compensation_ns), ms(t.surface_ns), ms(t.registration_ns),
                  ms(t.total_ns), sigma_of(r->covariance[0]), sigma_of(r->covariance[4]),  // "nan": not registered
                  sigma_of(r->covariance[8]) * 180.0 / std::numbers::pi);
  }
  csv_ << buffer;
}

void ReplayWriter::flush() {
  kitti_.flush();
  times_.flush();
  tum_.flush();
  csv_.flush();
  if (!kitti_ || !times_ || !tum_ || !csv_) throw ReplayError("writing the replay output failed (disk full?)");
}

}  // namespace cfear::cli
