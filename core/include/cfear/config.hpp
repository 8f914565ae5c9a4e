#pragma once
// One plain configuration struct for the whole estimator. Every buffer the estimator
// uses is sized from `capacity` at construction; `process()` never allocates.
//
// Every field is also reachable by a dotted name ("filter.k", "registration.cost", …)
// through parameters(): the daemon's TOML loader and `cfear … --set key=value` both use
// that one table, so names, ranges and documentation cannot drift apart.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace cfear {

// Hybrid: P2D for blob-like target surfaces (posts, trees, car corners), P2L for line-like
// ones (walls, kerbs, fences), whose along-line position only says where the grid cell fell.
enum class Cost : std::uint8_t { P2L, P2P, P2D, Hybrid };
enum class Loss : std::uint8_t { None, Huber, Cauchy };
enum class Weighting : std::uint8_t { Uniform, Similarity };
enum class Solver : std::uint8_t { GaussNewton, LevenbergMarquardt };

struct Capacity {
  std::uint32_t max_azimuths = 400;
  std::uint32_t max_bins = 4096;             // per azimuth
  std::uint32_t max_points = 400 * 40;        // filtered points per scan
  // Per scan (and per keyframe; the registration sizes its buffers by it times the window).
  // The most any scan gave: 364 (the accuracy suite, cfeard), 487 (cfear-3, k = 40), 229 / 338
  // on the real Oxford sample. A scan with more keeps its first 4096, in the order of its cells.
  std::uint32_t max_surface_points = 4096;
};

// FMCW Doppler factor f_start / (df/dt) of the Navtech sensors the presets know, as published
// with Burnett et al.'s Doppler-corrected odometry (RA-L 2021) for the Oxford CTS350-X and with
// the later Boreas (CIR204) work; 0 for any other name. The simulator carries the same values.
constexpr double sensor_doppler_s(std::string_view sensor) noexcept {
  return sensor == "cts350x" ? 0.0478 : sensor == "cir204" ? 0.049 : 0.0;
}

struct SensorParams {
  bool clockwise = false;  // true: the sensor's angles increase clockwise (Oxford: mounted upside down)
  // FMCW Doppler: a return's beat frequency carries its Doppler shift, so its range reads
  // doppler_s * (range rate) too long, doppler_s = f_start / (df/dt) of the chirp. Moving at v,
  // a target ahead reads beta * v (0.48 m at 10 m/s) too near, one abeam not at all. Corrected
  // with the velocity the de-skew uses; 0: not corrected (the published CFEAR does not).
  double doppler_s = sensor_doppler_s("cts350x");
};

struct FilterParams {
  std::uint32_t k = 20;         // strongest returns kept per azimuth
  double z_min = 60.0;          // minimum intensity, in the scan's bin units
  double min_range_m = 2.5;     // gate applied before choosing the k strongest
  double max_range_m = 250.0;
};

struct MotionParams {
  bool compensate = true;       // de-skew points by their azimuth timestamps
  // After registration the scan's own velocity is known better than the prediction was;
  // when it differs enough to change the skew, de-skew and register again (at most this often).
  std::uint32_t refine_passes = 1;
  // A refinement pass moves the surface points by the change of velocity instead of
  // de-skewing the filtered points again and extracting them anew: a fraction of the cost,
  // and equal to it but for the few points whose neighbourhood the small change reshapes.
  // Only once a velocity is known; the first pass after "no motion" always extracts again.
  bool refine_moves_points = true;
};

struct SurfaceParams {
  double resolution_m = 3.0;        // r: search radius; grid leaf is r / downsample_factor
  double downsample_factor = 1.0;   // f
  std::uint32_t min_points = 6;
  bool intensity_weighting = true;  // weight points by max(I - z_min, 0)
  double max_condition = 1.0e4;     // lambda_max / lambda_min
  double min_determinant = 1.0e-5;
};

struct RegistrationParams {
  Cost cost = Cost::P2D;
  Loss loss = Loss::Cauchy;
  double loss_scale = 0.316;               // Huber delta / Cauchy c
  double association_radius_m = 3.0;
  // The first outer pass from a prediction associates within twice the radius (the published
  // presets, as their figures were established). Off by default: the constant-velocity
  // prediction is well within the radius, and without the wider pass the tuning half is as
  // accurate at less CPU (docs/accuracy.md, "A ninth round"). With no velocity the start
  // search still aligns from starts 2.5 m apart.
  bool widen_first_pass = false;
  double normal_agreement_deg = 30.0;      // max angle between associated normals
  Weighting weighting = Weighting::Similarity;
  Solver solver = Solver::LevenbergMarquardt;
  std::uint32_t inner_iterations = 20;
  // Inner iterations stop once a step lowers the cost by less than this fraction of it. The
  // outer passes associate and solve again anyway, so 1e-4 loses nothing measurable against
  // Ceres' default 1e-6 and saves nearly half of the iterations (docs/accuracy.md, "A seventh
  // round"); the published presets iterate to 1e-12.
  double function_tolerance = 1.0e-4;
  std::uint32_t min_outer_passes = 3;
  std::uint32_t max_outer_passes = 8;
  double min_relative_improvement = 1.0e-5;
  double p2d_regularization = 0.01;        // P2D: target covariance (reg*I + R S R^T)
  double line_condition = 10.0;            // Hybrid: lambda_max / lambda_min above which a target is a line
  std::uint32_t min_correspondences = 10;  // fewer: registration failed, prediction only
  double degenerate_eigenvalue = 10.0;     // smaller min eigenvalue of J^T W J: Status::Degraded
  // Weight of the constant-velocity prediction in the registration cost: a pose 1 m (or, at
  // the 10 m lever arm, 0.1 rad) from the prediction costs as much as this many unit-weight
  // correspondences 1 m off their lines. Well-constrained directions are fixed by hundreds of
  // correspondences and barely feel it; a direction the scene does not constrain (a corridor's
  // along-track axis) stays at the prediction instead of drifting. 0: off.
  double prior_weight = 10.0;
  // A direction of (x, y, 10 m * yaw) along which the data's information is below this (in
  // unit-weight correspondences fully aligned with it) is not a measurement at all: its
  // motion is held at the prediction, so sensor-attached artefacts cannot pull the velocity
  // toward zero along a featureless corridor. Applies once a velocity is known (as the prior
  // does), whatever prior_weight is. 0: off.
  double lock_information = 20.0;
};

struct KeyframeParams {
  std::uint32_t window = 10;               // s: keyframes registered against jointly
  double translation_m = 1.5;
  double rotation_deg = 5.0;
};

struct Config {
  Capacity capacity;
  SensorParams sensor;
  FilterParams filter;
  MotionParams motion;
  SurfaceParams surface;
  RegistrationParams registration;
  KeyframeParams keyframes;
};

// Named configurations: "cfeard" (ours, the default: CFEAR-3's front end with k = 20, a
// point-to-distribution cost, Cauchy loss, 3 m association radius, motion prior and lock) and
// the published "cfear-1", "cfear-2", "cfear-3" (Huber loss, no prior, as in the papers);
// sensors: "cts350x" (Oxford, 0.0438 m, 3768 bins), "cir204" (MulRan/Boreas, z_min 70).
// nullopt for an unknown name. A default-constructed Config equals preset("cfeard") apart
// from the sensor-specific capacities and range gate.
std::optional<Config> preset(std::string_view name, std::string_view sensor = "cts350x");
std::span<const std::string_view> preset_names() noexcept;

// nullopt when valid; otherwise a message naming the offending parameter by its dotted name.
std::optional<std::string> validate(const Config& config);

// The parameter table.
enum class ParamType : std::uint8_t { Bool, UInt, Double, Enum };

struct ParamInfo {
  std::string_view name;     // dotted, e.g. "filter.z_min"
  ParamType type;
  std::string_view unit;     // "m", "deg", "" …
  std::string_view doc;      // one line
  std::span<const std::string_view> choices;  // for Enum
};

std::span<const ParamInfo> parameters() noexcept;

// Sets one parameter from text ("12", "0.1", "true", "p2l"). On failure returns a message
// naming the key and saying what was expected; range checks are left to validate().
std::optional<std::string> set_parameter(Config& config, std::string_view name, std::string_view value);
// The current value as text, in the same spelling set_parameter accepts.
std::optional<std::string> get_parameter(const Config& config, std::string_view name);

}  // namespace cfear
