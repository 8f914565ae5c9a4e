#pragma once
// Pose files: KITTI (12 numbers per line, 3×4 row-major [R|t], no stamps) and TUM
// ("t x y z qx qy qz qw", t in seconds), plus the dataset ground-truth formats of
// cfear/datasets/ground_truth.hpp, detected from the file's first line.
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "cfear/datasets/trajectory.hpp"

namespace cfear::eval {

using datasets::Trajectory;

struct EvalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class PoseFormat { Auto, Kitti, Tum, Oxford, Boreas, Mulran };

std::optional<PoseFormat> parse_pose_format(std::string_view name);  // "kitti", "tum", …, "auto"
const char* to_string(PoseFormat format) noexcept;

// Looks at the first non-comment line: the Oxford or Boreas header; else numbers only, 12 forming
// a 3×4 [R|t] (KITTI), 8 ending in a unit quaternion (TUM) or a stamp and 12 forming [R|t]
// (MulRan, which has no header). Anything else — an unknown header, a 13-column file that is not
// MulRan's — is refused with an EvalError naming the file and --gt-format.
PoseFormat detect_pose_format(const std::filesystem::path& file);

// Reads any supported format (Auto: detect). Errors name the file and line.
Trajectory read_trajectory(const std::filesystem::path& file, PoseFormat format = PoseFormat::Auto);

Trajectory read_kitti(const std::filesystem::path& file);
Trajectory read_tum(const std::filesystem::path& file);

// Writers throw EvalError when the file cannot be written. write_tum needs stamps.
void write_kitti(const std::filesystem::path& file, const Trajectory& trajectory);
void write_tum(const std::filesystem::path& file, const Trajectory& trajectory);

// Formats one pose as a KITTI line / a UNIX ns stamp as seconds with 9 decimals.
std::string kitti_line(const Eigen::Isometry3d& pose);
std::string seconds_text(std::int64_t stamp_ns);

}  // namespace cfear::eval
