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

// Longer gaps between scans (dropped scans, a paused stream) invalidate the velocity.
constexpr double kMaxPredictionGap_s = 1.0;

// Would de-skewing with `b` instead of `a` move points noticeably over half a sweep?
bool skew_differs(const Velocity2& a, const Velocity2& b, double half_sweep_s) noexcept {
  const double dt = std::hypot(a.vx - b.vx, a.vy - b.vy) * half_sweep_s;
  const double dyaw = std::abs(a.yaw_rate - b.yaw_rate) * half_sweep_s;
  return dt > 0.01 || dyaw * 50.0 > 0.01;  // 1 cm, or 1 cm at 50 m range
}

}  // namespace

struct Odometry::Impl {
  explicit Impl(const Config& c, const StageClock* clk)
      : config(checked(c)),
        clock(clk),
        filter(c.capacity.max_bins),
        polar(c.capacity.max_points),
        first_polar(c.capacity.max_points),
        points(c.capacity.max_points),
        extractor(c.capacity.max_points, c.capacity.max_surface_points),
        surface(c.capacity.max_surface_points),
        keyframes(c.keyframes.window, c.capacity.max_surface_points),
        registration(c.capacity.max_surface_points, c.keyframes.window, c.capacity.max_surface_points) {}

  std::int64_t now() const noexcept { return clock != nullptr ? clock->now_ns() : 0; }
  const Result& process(const PolarScanView& scan) noexcept;
  void reject(InputError error) noexcept;
  bool keyframe_due() const noexcept;
  // De-skew `n` polar points with `v` and extract surface points; returns their count.
  std::uint32_t surface_points(std::span<const PolarPoint> in, const Velocity2& v, std::int64_t stamp) noexcept;
  // The current surface points, de-skewed with `from`, as if de-skewed with `to`.
  void redeskew_surface(std::uint32_t m, const Velocity2& from, const Velocity2& to) noexcept;
  void rebuild_first_keyframe(const Velocity2& v) noexcept;
  // The start search (no velocity known), each start judged with the points as they read at
  // the velocity it implies; leaves the winner's points in `surface` (count `m`) and its
  // velocity in `deskew`.
  RegistrationOutcome search_start(std::span<const PolarPoint> filtered, const SE2& guess, double dt,
                                   std::int64_t stamp, Velocity2& deskew, std::uint32_t& m) noexcept;

  Config config;
  const StageClock* clock;
  KStrongestFilter filter;
  std::vector<PolarPoint> polar;
  std::vector<PolarPoint> first_polar;  // the first keyframe's points, kept until its velocity is known
  std::vector<Point2> points;
  SurfacePointExtractor extractor;
  std::vector<SurfacePoint> surface;
  KeyframeWindow keyframes;
  Registration registration;
  Result result;

  SE2 pose;                    // of the last processed scan
  Velocity2 velocity;          // body frame, constant-velocity model
  bool velocity_known = false;
  // The velocity is a prior (and the lock holds it) only once a registration measured it in
  // every direction: one from a registration the data left loose is a guess (the next
  // registration starts from it, unconstrained), not something to hold.
  bool velocity_trusted = false;
  bool have_previous = false;
  std::int64_t previous_stamp = 0;
  std::uint32_t first_count = 0;
  std::int64_t first_stamp = 0;
  bool first_provisional = false;  // first keyframe de-skewed without a velocity
  std::int64_t stage_comp_ns = 0;
  std::int64_t stage_surface_ns = 0;
};

void Odometry::Impl::reject(InputError error) noexcept {
  // The scan is unusable: report the last pose unchanged; the state is not touched.
  result.status = Status::InvalidInput;
  result.input_error = error;
  result.pose = pose.pose();
  result.velocity = velocity;
}

bool Odometry::Impl::keyframe_due() const noexcept {
  if (keyframes.empty()) return true;
  const SE2 delta = keyframes.latest_pose().inverse() * pose;
  return delta.t().norm() >= config.keyframes.translation_m ||
         std::abs(delta.yaw) >= config.keyframes.rotation_deg * std::numbers::pi / 180.0;
}

std::uint32_t Odometry::Impl::surface_points(std::span<const PolarPoint> in, const Velocity2& v,
                                              std::int64_t stamp) noexcept {
  const std::int64_t t0 = now();
  compensate_motion(in, v, stamp, config.sensor, config.motion.compensate, {points.data(), in.size()});
  const std::int64_t t1 = now();
  const auto m = extractor.run({points.data(), in.size()}, config.surface, config.filter.z_min, surface);
  stage_comp_ns += t1 - t0;
  stage_surface_ns += now() - t1;
  return m;
}

void Odometry::Impl::redeskew_surface(std::uint32_t m, const Velocity2& from, const Velocity2& to) noexcept {
  const std::int64_t t0 = now();
  redeskew({surface.data(), m}, from, to, config.sensor.doppler_s);
  stage_comp_ns += now() - t0;
}

void Odometry::Impl::rebuild_first_keyframe(const Velocity2& v) noexcept {
  const SE2 kf_pose = keyframes.latest_pose();
  const std::uint32_t m = surface_points({first_polar.data(), first_count}, v, first_stamp);
  keyframes.clear();
  keyframes.add(kf_pose, {surface.data(), m});
}

RegistrationOutcome Odometry::Impl::search_start(std::span<const PolarPoint> filtered, const SE2& guess, double dt,
                                                 std::int64_t stamp, Velocity2& deskew, std::uint32_t& m) noexcept {
  const RegistrationParams& rp = config.registration;
  // The published presets correct no Doppler shift and search with the points as they are.
  if (!(dt > 0.0) || config.sensor.doppler_s == 0.0) {
    return registration.align_from_start({surface.data(), m}, guess, rp);
  }
  // A start offset implies a velocity, and so a Doppler correction and a de-skew of this scan
  // and of a first keyframe still without its own. Judged with both left uncorrected, two
  // scans' alike Doppler bends make "no motion" the best start along walls (docs/accuracy.md,
  // "A seventh round"). Each start extracts both anew: merely moving the surface points to its
  // velocity (as the refinement does) does not rank the starts right there. Once per start.
  const auto velocity_of = [dt](double dx) { return Velocity2{dx / dt, 0.0, 0.0}; };
  const auto source_for = [&](double dx) -> std::span<const SurfacePoint> {
    if (first_provisional && keyframes.size() == 1) {
      rebuild_first_keyframe(velocity_of(dx));
      registration.set_target(keyframes, rp);
    }
    m = surface_points(filtered, velocity_of(dx), stamp);
    return {surface.data(), m};
  };
  const RegistrationOutcome out = registration.align_from_start(guess, rp, source_for);
  source_for(out.start_offset_m);  // what follows continues from the winner's points
  deskew = velocity_of(out.start_offset_m);
  return out;
}

const Result& Odometry::Impl::process(const PolarScanView& scan) noexcept {
  const std::int64_t t_start = now();
  result = Result{};
  stage_comp_ns = 0;
  stage_surface_ns = 0;
  const InputError error = check_scan(scan, config.capacity);
  result.stamp_ns = previous_stamp;
  if (error != InputError::None) {
    reject(error);
    result.timings.total_ns = now() - t_start;
    return result;
  }
  const std::int64_t stamp = reference_time_ns(scan);
  if (have_previous && stamp <= previous_stamp) {
    reject(InputError::NonMonotonicTime);
    result.timings.total_ns = now() - t_start;
    return result;
  }
  result.stamp_ns = stamp;
  const double dt = have_previous ? static_cast<double>(stamp - previous_stamp) * 1e-9 : 0.0;
  if (dt > kMaxPredictionGap_s) {
    // After a long gap the old velocity says little: predict no motion and search instead.
    velocity = {};
    velocity_known = false;
    velocity_trusted = false;
  }
  const double half_sweep = 0.5e-9 * static_cast<double>(scan.stamp_ns[scan.azimuth_count - 1] - scan.stamp_ns[0]);

  // 1. k strongest returns per azimuth.
  const std::uint32_t n = filter.run(scan, config.filter, polar);
  const std::int64_t t_filter = now();
  result.point_count = n;
  const std::span<const PolarPoint> filtered(polar.data(), n);

  // 2 + 3. De-skew with the current velocity estimate, then oriented surface points.
  Velocity2 deskew = velocity;
  std::uint32_t m = surface_points(filtered, deskew, stamp);
  result.surface_point_count = m;
  const std::int64_t t_surface = now();

  const SE2 previous_pose = pose;
  const SE2 prediction = pose * se2_exp(velocity, dt);  // constant velocity
  SE2 guess = prediction;
  const RegistrationParams& rp = config.registration;
  if (keyframes.empty()) {
    // First scan (or first after reset): it becomes the first keyframe if it can.
    pose = guess;
    if (m >= rp.min_correspondences) {
      keyframes.add(pose, {surface.data(), m});
      result.new_keyframe = true;
      result.status = Status::Initialising;
      // Its skew is unknown until the next scan gives a velocity: keep its points.
      std::copy(polar.begin(), polar.begin() + n, first_polar.begin());
      first_count = n;
      first_stamp = stamp;
      first_provisional = config.motion.compensate;
    } else {
      result.status = Status::PredictionOnly;
    }
  } else if (m < rp.min_correspondences) {
    pose = guess;
    result.status = Status::PredictionOnly;
  } else {
    // 4. Registration against the keyframe window; repeated with a better de-skew when the
    // registered motion says the velocity used for it was off.
    RegistrationOutcome out;
    // A pass after the surface points were moved starts from the last solution, within
    // centimetres; after they were extracted anew (or on the first pass) from a prediction.
    Registration::Guess guess_kind = Registration::Guess::Prediction;
    for (std::uint32_t pass = 0;; ++pass) {
      registration.set_target(keyframes, rp);
      // The prediction is a prior only once the velocity is trusted; before that it is a guess
      // (the start search's while there is no velocity at all).
      if (velocity_trusted) {
        out = registration.align({surface.data(), m}, guess, rp, &prediction, guess_kind);
      } else if (pass == 0 && !velocity_known) {
        out = search_start(filtered, guess, dt, stamp, deskew, m);
        result.surface_point_count = m;
      } else {
        out = registration.align({surface.data(), m}, guess, rp, nullptr, guess_kind);
      }
      if (!out.converged || !(dt > 0.0) || pass >= config.motion.refine_passes || !config.motion.compensate) break;
      const Velocity2 measured = se2_log(previous_pose.inverse() * out.pose, dt);
      const bool redo_keyframe = first_provisional && keyframes.size() == 1;
      if (!redo_keyframe && !skew_differs(measured, deskew, half_sweep)) break;
      if (redo_keyframe) {
        rebuild_first_keyframe(measured);
        first_provisional = false;
      }
      if (velocity_known && config.motion.refine_moves_points) {
        // A known velocity changes little from scan to scan: moving the surface points is
        // nearly as good as extracting them again, and costs nothing next to it.
        redeskew_surface(m, deskew, measured);
        guess_kind = Registration::Guess::NearSolution;
      } else {
        // From no velocity to the measured one the skew changes by metres, also within one
        // neighbourhood (and the published presets always do this): de-skew the points again
        // and extract the surface points anew.
        m = surface_points(filtered, measured, stamp);
        result.surface_point_count = m;
        guess_kind = Registration::Guess::Prediction;
      }
      deskew = measured;
      guess = out.pose;
      if (m < rp.min_correspondences) break;
    }
    result.quality.correspondences = out.correspondences;
    result.quality.iterations = out.iterations;
    result.quality.outer_passes = out.outer_passes;
    if (!out.converged) {
      pose = guess;
      result.status = Status::PredictionOnly;
    } else {
      pose = out.pose;
      // Whether the prior held what the data left loose: it acts once the velocity is trusted.
      const bool prior_held = velocity_trusted && rp.prior_weight > 0.0;
      if (dt > 0.0) {
        velocity = se2_log(previous_pose.inverse() * pose, dt);
        velocity_known = true;
        // Trusted once the data constrained every direction as well as the lock asks; then it
        // stays so, as a direction the data stop seeing is held at it.
        velocity_trusted = velocity_trusted || out.min_lock_information >= rp.lock_information;
      }
      result.quality.min_information_eigenvalue = out.min_information_eigenvalue;
      result.quality.final_cost = out.cost;
      result.status = out.min_information_eigenvalue < rp.degenerate_eigenvalue ? Status::Degraded : Status::Ok;
      // A direction neither the data nor the prior determined has no measured uncertainty: the
      // residuals fit as well at a wrong pose there (the corridor from rest), so its small
      // sandwich covariance would read as confidence in a guess. Held by the prior, the
      // covariance carries the prior's (large) variance along it.
      if (result.status == Status::Ok || prior_held) {
        for (int r = 0; r < 3; ++r) {
          for (int c = 0; c < 3; ++c) result.covariance[static_cast<std::size_t>(3 * r + c)] = out.covariance(r, c);
        }
      }
      // 5. Keyframe update.
      if (keyframe_due()) {
        keyframes.add(pose, {surface.data(), m});
        result.new_keyframe = true;
        first_provisional = false;
      }
    }
  }
  const std::int64_t t_end = now();
  have_previous = true;
  previous_stamp = stamp;
  result.pose = pose.pose();
  result.velocity = velocity;
  if (clock != nullptr) {
    result.timings.filter_ns = t_filter - t_start;
    result.timings.compensation_ns = stage_comp_ns;
    result.timings.surface_ns = stage_surface_ns;
    result.timings.registration_ns = (t_end - t_surface) - (stage_comp_ns + stage_surface_ns - (t_surface - t_filter));
    result.timings.total_ns = t_end - t_start;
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
  impl_->velocity_known = false;
  impl_->velocity_trusted = false;
  impl_->have_previous = false;
  impl_->first_provisional = false;
}

const Config& Odometry::config() const noexcept { return impl_->config; }

}  // namespace cfear
