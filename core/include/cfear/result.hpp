#pragma once
#include <cmath>
#include <cstdint>
#include <limits>

#include "cfear/types.hpp"

namespace cfear {

enum class Status : std::uint8_t {
  Ok,              // registered against the keyframes
  Initialising,    // first scan (or first after reset): became the first keyframe
  Degraded,        // registered, but poorly constrained (see Quality)
  PredictionOnly,  // registration failed (too few surface points or correspondences): pose predicted
  InvalidInput,    // the scan could not be used at all: see Result::input_error; pose predicted
};

enum class InputError : std::uint8_t {
  None,
  EmptyScan,
  NullData,              // a required pointer in the view is null
  OverCapacity,          // more azimuths or bins than Config::capacity allows
  BadResolution,         // range resolution not finite or <= 0, offset not finite
  NonMonotonicTime,      // azimuth timestamps go backwards, or scan older than the previous one
  BadAngle,              // an azimuth angle is not finite
  BadStride,             // row_stride smaller than bin_count
};

const char* to_string(Status status) noexcept;
const char* to_string(InputError error) noexcept;

struct Quality {
  double min_information_eigenvalue = 0.0;  // smallest eigenvalue of J^T W J (degeneracy)
  std::uint32_t correspondences = 0;
  double final_cost = 0.0;
  std::uint32_t iterations = 0;             // solver iterations in total
  std::uint32_t outer_passes = 0;
};

struct StageTimings {  // zero unless a StageClock was given
  std::int64_t filter_ns = 0;
  std::int64_t compensation_ns = 0;
  std::int64_t surface_ns = 0;
  std::int64_t registration_ns = 0;
  std::int64_t total_ns = 0;
};

// The covariance of a scan no registration measured (the first scan, a prediction, an unusable
// scan): not a number, so that nothing downstream reads it as certainty.
inline constexpr Matrix3 kUnmeasuredCovariance = [] {
  Matrix3 m{};
  m.fill(std::numeric_limits<double>::quiet_NaN());
  return m;
}();

// One entry's standard deviation: NaN (not available) for an unmeasured one, never zero.
inline double sigma_of(double variance) noexcept {
  return variance >= 0.0 ? std::sqrt(variance) : std::numeric_limits<double>::quiet_NaN();
}

struct Result {
  std::int64_t stamp_ns = 0;  // reference (mid-sweep) time the pose is valid at
  Status status = Status::Initialising;
  InputError input_error = InputError::None;
  Pose2 pose;                 // sensor pose in the odometry frame
  Velocity2 velocity;         // body-frame velocity estimate
  // Of the scan-to-keyframe registration (x, y, yaw in the odometry frame), row-major; set
  // for Ok, and for Degraded when the motion prior held the loose direction;
  // kUnmeasuredCovariance otherwise.
  Matrix3 covariance = kUnmeasuredCovariance;
  Quality quality;
  std::uint32_t point_count = 0;
  std::uint32_t surface_point_count = 0;
  bool new_keyframe = false;
  StageTimings timings;
};

}  // namespace cfear
