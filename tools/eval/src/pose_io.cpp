#include "cfear/eval/pose_io.hpp"

#include <charconv>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <span>
#include <vector>

#include "cfear/datasets/ground_truth.hpp"
#include "cfear/datasets/radar_source.hpp"
#include "cfear/datasets/stamps.hpp"

namespace cfear::eval {
namespace {

std::vector<std::string_view> fields_of(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (start < line.size()) {
    const std::size_t end = line.find_first_of(" \t,", start);
    const std::size_t stop = end == std::string_view::npos ? line.size() : end;
    if (stop > start) out.push_back(line.substr(start, stop - start));
    start = stop + 1;
  }
  return out;
}

std::optional<double> finite_number(std::string_view token) {
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || ptr != token.data() + token.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

double number(std::string_view token, const std::string& where) {
  const auto value = finite_number(token);
  if (!value) throw EvalError(where + ": not a finite number: '" + std::string(token) + "'");
  return *value;
}

// Twelve numbers that are a row-major 3×4 [R|t] with R a rotation (to 1e-3).
bool is_pose_matrix(std::span<const double> v) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = v[static_cast<std::size_t>(4 * i + j)];
  return (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-3 && r.determinant() > 0.0;
}

constexpr const char* kFormatFlags = "--gt-format (or --est-format): kitti, tum, oxford, boreas or mulran";

// Calls fn(fields, "file:line") for every non-empty line that is not a '#' comment.
template <typename Fn>
void for_each_record(const std::filesystem::path& file, Fn&& fn) {
  std::ifstream in(file);
  if (!in) throw EvalError(file.string() + ": cannot open for reading");
  std::string line;
  std::size_t number_of_line = 0;
  while (std::getline(in, line)) {
    ++number_of_line;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto fields = fields_of(line);
    if (fields.empty() || fields.front().front() == '#') continue;
    fn(fields, file.string() + ":" + std::to_string(number_of_line));
  }
}

std::ofstream open_out(const std::filesystem::path& file) {
  std::ofstream out(file);
  if (!out) throw EvalError(file.string() + ": cannot open for writing");
  return out;
}

}  // namespace

std::optional<PoseFormat> parse_pose_format(std::string_view name) {
  if (name == "auto") return PoseFormat::Auto;
  if (name == "kitti") return PoseFormat::Kitti;
  if (name == "tum") return PoseFormat::Tum;
  if (name == "oxford") return PoseFormat::Oxford;
  if (name == "boreas") return PoseFormat::Boreas;
  if (name == "mulran") return PoseFormat::Mulran;
  return std::nullopt;
}

const char* to_string(PoseFormat format) noexcept {
  switch (format) {
    case PoseFormat::Auto: return "auto";
    case PoseFormat::Kitti: return "kitti";
    case PoseFormat::Tum: return "tum";
    case PoseFormat::Oxford: return "oxford";
    case PoseFormat::Boreas: return "boreas";
    case PoseFormat::Mulran: return "mulran";
  }
  return "?";
}

PoseFormat detect_pose_format(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw EvalError(file.string() + ": cannot open for reading");
  std::string line;
  for (std::size_t line_number = 1; std::getline(in, line); ++line_number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto fields = fields_of(line);
    if (fields.empty() || fields.front().front() == '#') continue;
    if (datasets::is_oxford_odometry_header(line)) return PoseFormat::Oxford;
    if (datasets::is_boreas_poses_header(line)) return PoseFormat::Boreas;
    const auto refuse = [&](const std::string& why) {
      return EvalError(file.string() + ":" + std::to_string(line_number) + ": " + why + "; give its format with " + kFormatFlags);
    };
    std::vector<double> numbers;
    for (const auto field : fields) {
      const auto value = finite_number(field);
      if (!value) throw refuse("the first line is no header cfear eval knows ('" + line.substr(0, 60) + "')");
      numbers.push_back(*value);
    }
    const std::span<const double> all(numbers);
    if (numbers.size() == 12 && is_pose_matrix(all)) return PoseFormat::Kitti;
    if (numbers.size() == 8 && std::abs(Eigen::Map<const Eigen::Vector4d>(&numbers[4]).norm() - 1.0) < 1e-3)
      return PoseFormat::Tum;
    if (numbers.size() == 13 && is_pose_matrix(all.subspan(1))) return PoseFormat::Mulran;
    throw refuse(std::to_string(numbers.size()) +
                 " numbers on the first line fit no format (KITTI: 12 forming [R|t]; TUM: 8 with a unit "
                 "quaternion; MulRan global_pose.csv: a stamp and 12 forming [R|t]; Oxford and Boreas files "
                 "have their header)");
  }
  throw EvalError(file.string() + ": empty pose file");
}

Trajectory read_kitti(const std::filesystem::path& file) {
  Trajectory trajectory;
  for_each_record(file, [&](const std::vector<std::string_view>& f, const std::string& where) {
    if (f.size() != 12)
      throw EvalError(where + ": KITTI pose needs 12 numbers, got " + std::to_string(f.size()));
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    for (int i = 0; i < 12; ++i) m(i / 4, i % 4) = number(f[static_cast<std::size_t>(i)], where);
    Eigen::Isometry3d pose;
    pose.matrix() = m;
    trajectory.poses.push_back(pose);
  });
  if (trajectory.poses.empty()) throw EvalError(file.string() + ": no poses");
  return trajectory;
}

Trajectory read_tum(const std::filesystem::path& file) {
  Trajectory trajectory;
  for_each_record(file, [&](const std::vector<std::string_view>& f, const std::string& where) {
    if (f.size() != 8)
      throw EvalError(where + ": TUM pose needs 't x y z qx qy qz qw', got " + std::to_string(f.size()) +
                      " fields");
    const auto stamp = datasets::parse_stamp_ns(f[0]);
    if (!stamp) throw EvalError(where + ": not a timestamp: '" + std::string(f[0]) + "'");
    if (!trajectory.stamp_ns.empty() && *stamp <= trajectory.stamp_ns.back())
      throw EvalError(where + ": timestamp not after the previous line's");
    Eigen::Quaterniond q(number(f[7], where), number(f[4], where), number(f[5], where), number(f[6], where));
    if (!(q.norm() > 1e-9)) throw EvalError(where + ": zero quaternion");
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = q.normalized().toRotationMatrix();
    pose.translation() = Eigen::Vector3d(number(f[1], where), number(f[2], where), number(f[3], where));
    trajectory.stamp_ns.push_back(*stamp);
    trajectory.poses.push_back(pose);
  });
  if (trajectory.poses.empty()) throw EvalError(file.string() + ": no poses");
  return trajectory;
}

Trajectory read_trajectory(const std::filesystem::path& file, PoseFormat format) {
  if (format == PoseFormat::Auto) format = detect_pose_format(file);
  try {
    switch (format) {
      case PoseFormat::Kitti: return read_kitti(file);
      case PoseFormat::Tum: return read_tum(file);
      case PoseFormat::Oxford: return datasets::read_oxford_odometry(file);
      case PoseFormat::Boreas: return datasets::read_boreas_poses(file);
      case PoseFormat::Mulran: return datasets::read_mulran_poses(file);
      case PoseFormat::Auto: break;
    }
  } catch (const datasets::SourceError& e) {
    throw EvalError(e.what());
  }
  throw EvalError(file.string() + ": unknown pose format");
}

std::string kitti_line(const Eigen::Isometry3d& pose) {
  std::string line;
  char buffer[32];
  for (int i = 0; i < 12; ++i) {
    std::snprintf(buffer, sizeof(buffer), "%.12g", pose.matrix()(i / 4, i % 4));
    if (i > 0) line += ' ';
    line += buffer;
  }
  return line;
}

std::string seconds_text(std::int64_t stamp_ns) {
  const bool negative = stamp_ns < 0;
  const auto magnitude = static_cast<std::uint64_t>(negative ? -(stamp_ns + 1) : stamp_ns) + (negative ? 1U : 0U);
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), "%s%" PRIu64 ".%09" PRIu64, negative ? "-" : "",
                magnitude / 1'000'000'000U, magnitude % 1'000'000'000U);
  return buffer;
}

void write_kitti(const std::filesystem::path& file, const Trajectory& trajectory) {
  auto out = open_out(file);
  for (const auto& pose : trajectory.poses) out << kitti_line(pose) << '\n';
  if (!out) throw EvalError(file.string() + ": write failed");
}

void write_tum(const std::filesystem::path& file, const Trajectory& trajectory) {
  if (trajectory.stamp_ns.size() != trajectory.poses.size())
    throw EvalError(file.string() + ": TUM output needs one stamp per pose");
  auto out = open_out(file);
  char buffer[160];
  for (std::size_t i = 0; i < trajectory.poses.size(); ++i) {
    const auto& pose = trajectory.poses[i];
    const Eigen::Quaterniond q(pose.linear());
    const Eigen::Vector3d t = pose.translation();
    std::snprintf(buffer, sizeof(buffer), " %.12g %.12g %.12g %.12g %.12g %.12g %.12g", t.x(), t.y(), t.z(),
                  q.x(), q.y(), q.z(), q.w());
    out << seconds_text(trajectory.stamp_ns[i]) << buffer << '\n';
  }
  if (!out) throw EvalError(file.string() + ": write failed");
}

}  // namespace cfear::eval
