// The estimator's pipeline: input check -> k-strongest filter -> motion compensation ->
// surface points -> registration against the keyframe window -> keyframe update.
#include "cfear/odometry.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "cfear/filter.hpp"
#include "cfear/input_check.hpp"
#include "cfear/keyframes.hpp"
#include "cfear/motion.hpp"
#include "cfear/registration.hpp"
#include "cfear/se2.hpp"
#include "cfear/surface_points.hpp"

namespace cfear {
namespace {

const Config& checked(const Config& config) {
  if (auto error = validate(config)) throw std::invalid_argument("cfear::Odometry: " + *error);
  return config;
}

}  // namespace

struct Odometry::Impl {
  explicit Impl(const Config& c, const StageClock* clk)
      : config(checked(c)),
        clock(clk),
        filter(c.capacity.max_bins),
        polar(c.capacity.max_points),
        points(c.capacity.max_points),
        extractor(c.capacity.max_points, c.capacity.max_surface_points),
        surface(c.capacity.max_surface_points),
        keyframes(c.keyframes.window, c.capacity.max_surface_points),
        registration(c.capacity.max_surface_points, c.keyframes.window, c.capacity.max_surface_points) {}

  std::int64_t now() const noexcept { return clock != nullptr ? clock->now_ns() : 0; }
  const Result& process(const PolarScanView& scan) noexcept;
  void predict_only(Status status, InputError error, double dt) noexcept;
  bool keyframe_due() const noexcept;

  Config config;
  const StageClock* clock;
  KStrongestFilter filter;
  std::vector<PolarPoint> polar;
  std::vector<Point2> points;
  SurfacePointExtractor extractor;
  std::vector<SurfacePoint> surface;
  KeyframeWindow keyframes;
  Registration registration;
  Result result;

  SE2 pose;              // of the last processed scan
  Velocity2 velocity;    // body frame, constant-velocity model
  bool have_previous = false;
  std::int64_t previous_stamp = 0;
};

void Odometry::Impl::predict_only(Status status, InputError error, double dt) noexcept {
  result.status = status;
  result.input_error = error;
  if (dt > 0.0) pose = pose * se2_exp(velocity, dt);
  result.pose = pose.pose();
  result.velocity = velocity;
}

bool Odometry::Impl::keyframe_due() const noexcept {
  if (keyframes.empty()) return true;
  const SE2 delta = keyframes.latest_pose().inverse() * pose;
  return delta.t().norm() >= config.keyframes.translation_m ||
         std::abs(delta.yaw) >= config.keyframes.rotation_deg * std::numbers::pi / 180.0;
}

const Result& Odometry::Impl::process(const PolarScanView& scan) noexcept {
  const std::int64_t t_start = now();
  result = Result{};
  const InputError error = check_scan(scan, config.capacity);
  if (error != InputError::None) {
    // No usable time either: report the last pose unchanged.
    result.stamp_ns = previous_stamp;
    predict_only(Status::InvalidInput, error, 0.0);
    result.timings.total_ns = now() - t_start;
    return result;
  }
  const std::int64_t stamp = reference_time_ns(scan);
  result.stamp_ns = stamp;
  if (have_previous && stamp <= previous_stamp) {
    predict_only(Status::InvalidInput, InputError::NonMonotonicTime, 0.0);
    result.timings.total_ns = now() - t_start;
    return result;
  }
  const double dt = have_previous ? static_cast<double>(stamp - previous_stamp) * 1e-9 : 0.0;

  // 1. k strongest returns per azimuth.
  const std::uint32_t n = filter.run(scan, config.filter, polar);
  const std::int64_t t_filter = now();
  result.point_count = n;

  // 2. De-skew to the reference time with the current velocity estimate.
  compensate_motion({polar.data(), n}, velocity, stamp, config.sensor.clockwise, config.motion.compensate,
                    {points.data(), n});
  const std::int64_t t_comp = now();

  // 3. Oriented surface points.
  const std::uint32_t m = extractor.run({points.data(), n}, config.surface, config.filter.z_min, surface);
  const std::int64_t t_surface = now();
  result.surface_point_count = m;
  const std::span<const SurfacePoint> source(surface.data(), m);

  const SE2 previous_pose = pose;
  const SE2 guess = pose * se2_exp(velocity, dt);
  std::int64_t t_reg = t_surface;
  if (keyframes.empty()) {
    // First scan (or first after reset): it becomes the first keyframe if it can.
    pose = guess;
    if (m >= config.registration.min_correspondences) {
      keyframes.add(pose, source);
      result.new_keyframe = true;
      result.status = Status::Initialising;
    } else {
      result.status = Status::PredictionOnly;
    }
  } else if (m < config.registration.min_correspondences) {
    pose = guess;
    result.status = Status::PredictionOnly;
  } else {
    // 4. Registration against the keyframe window.
    registration.set_target(keyframes, config.registration);
    const RegistrationOutcome out = registration.align(source, guess, config.registration);
    t_reg = now();
    result.quality.correspondences = out.correspondences;
    result.quality.iterations = out.iterations;
    result.quality.outer_passes = out.outer_passes;
    if (!out.converged) {
      pose = guess;
      result.status = Status::PredictionOnly;
    } else {
      pose = out.pose;
      if (dt > 0.0) velocity = se2_log(previous_pose.inverse() * pose, dt);
      result.quality.min_information_eigenvalue = out.min_information_eigenvalue;
      result.quality.final_cost = out.cost;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) result.covariance[static_cast<std::size_t>(3 * r + c)] = out.covariance(r, c);
      }
      result.status = out.min_information_eigenvalue < config.registration.degenerate_eigenvalue
                          ? Status::Degraded
                          : Status::Ok;
      // 5. Keyframe update.
      if (keyframe_due()) {
        keyframes.add(pose, source);
        result.new_keyframe = true;
      }
    }
  }
  have_previous = true;
  previous_stamp = stamp;
  result.pose = pose.pose();
  result.velocity = velocity;
  if (clock != nullptr) {
    result.timings.filter_ns = t_filter - t_start;
    result.timings.compensation_ns = t_comp - t_filter;
    result.timings.surface_ns = t_surface - t_comp;
    result.timings.registration_ns = t_reg - t_surface;
    result.timings.total_ns = now() - t_start;
  }
  return result;
}

Odometry::Odometry(const Config& config, const StageClock* clock)
    : impl_(std::make_unique<Impl>(config, clock)) {}
Odometry::~Odometry() = default;

const Result& Odometry::process(const PolarScanView& scan) noexcept { return impl_->process(scan); }

void Odometry::reset() noexcept {
  impl_->keyframes.clear();
  impl_->velocity = {};
  impl_->have_previous = false;
}

const Config& Odometry::config() const noexcept { return impl_->config; }

}  // namespace cfear
