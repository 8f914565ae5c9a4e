// Presets, validation and the dotted-name parameter table of cfear::Config.
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

#include "cfear/config.hpp"

namespace cfear {
namespace {

// ---- the parameter table -------------------------------------------------------------

template <auto Group, auto Member>
auto& field(Config& c) noexcept {
  return (c.*Group).*Member;
}

constexpr std::array<std::string_view, 4> kCostChoices{"p2l", "p2p", "p2d", "hybrid"};
constexpr std::array<std::string_view, 3> kLossChoices{"none", "huber", "cauchy"};
constexpr std::array<std::string_view, 2> kWeightingChoices{"uniform", "similarity"};
constexpr std::array<std::string_view, 2> kSolverChoices{"gauss-newton", "levenberg-marquardt"};

struct Access {
  bool& (*b)(Config&) noexcept = nullptr;
  std::uint32_t& (*u)(Config&) noexcept = nullptr;
  double& (*d)(Config&) noexcept = nullptr;
  std::uint8_t (*get_enum)(const Config&) noexcept = nullptr;
  void (*set_enum)(Config&, std::uint8_t) noexcept = nullptr;
};

template <auto Group, auto Member>
std::uint8_t get_enum(const Config& c) noexcept {
  return static_cast<std::uint8_t>((c.*Group).*Member);
}
template <auto Group, auto Member>
void set_enum(Config& c, std::uint8_t v) noexcept {
  using E = std::remove_reference_t<decltype((c.*Group).*Member)>;
  (c.*Group).*Member = static_cast<E>(v);
}

template <auto G, auto M>
constexpr Access access() noexcept {
  using T = std::remove_cvref_t<decltype(std::declval<Config&>().*G.*M)>;
  Access a;
  if constexpr (std::is_same_v<T, bool>) {
    a.b = &field<G, M>;
  } else if constexpr (std::is_same_v<T, std::uint32_t>) {
    a.u = &field<G, M>;
  } else if constexpr (std::is_same_v<T, double>) {
    a.d = &field<G, M>;
  } else {
    a.get_enum = &get_enum<G, M>;
    a.set_enum = &set_enum<G, M>;
  }
  return a;
}

template <auto G, auto M>
constexpr ParamType type_of() noexcept {
  using T = std::remove_cvref_t<decltype(std::declval<Config&>().*G.*M)>;
  if constexpr (std::is_same_v<T, bool>) return ParamType::Bool;
  if constexpr (std::is_same_v<T, std::uint32_t>) return ParamType::UInt;
  if constexpr (std::is_same_v<T, double>) return ParamType::Double;
  return ParamType::Enum;
}

struct Entry {
  ParamInfo info;
  Access access;
};

template <auto G, auto M>
constexpr Entry entry(std::string_view name, std::string_view unit, std::string_view doc,
                      std::span<const std::string_view> choices = {}) noexcept {
  return {{name, type_of<G, M>(), unit, doc, choices}, access<G, M>()};
}

using C = Config;
constexpr std::array kEntries{
    entry<&C::capacity, &Capacity::max_azimuths>("capacity.max_azimuths", "", "largest azimuth count per scan"),
    entry<&C::capacity, &Capacity::max_bins>("capacity.max_bins", "", "largest bin count per azimuth"),
    entry<&C::capacity, &Capacity::max_points>("capacity.max_points", "", "filtered points kept per scan"),
    entry<&C::capacity, &Capacity::max_surface_points>("capacity.max_surface_points", "",
                                                       "surface points per scan and per keyframe"),
    entry<&C::sensor, &SensorParams::clockwise>("sensor.clockwise", "",
                                                "azimuth angles grow clockwise (Oxford: mounted upside down)"),
    entry<&C::sensor, &SensorParams::doppler_s>("sensor.doppler_s", "s",
        "Doppler range shift per unit range rate, f_start / (df/dt); 0: not corrected"),
    entry<&C::filter, &FilterParams::k>("filter.k", "", "strongest returns kept per azimuth"),
    entry<&C::filter, &FilterParams::z_min>("filter.z_min", "", "minimum intensity, in bin units"),
    entry<&C::filter, &FilterParams::min_range_m>("filter.min_range_m", "m", "nearest bin centre kept"),
    entry<&C::filter, &FilterParams::max_range_m>("filter.max_range_m", "m", "farthest bin centre kept"),
    entry<&C::motion, &MotionParams::compensate>("motion.compensate", "",
                                                 "de-skew points with the per-azimuth timestamps"),
    entry<&C::motion, &MotionParams::refine_moves_points>("motion.refine_moves_points", "",
        "a refinement pass moves the surface points instead of extracting them again"),
    entry<&C::motion, &MotionParams::refine_passes>("motion.refine_passes", "",
                                                    "extra de-skew + registration passes when the velocity changed"),
    entry<&C::surface, &SurfaceParams::resolution_m>("surface.resolution_m", "m",
                                                     "r: neighbourhood radius (grid leaf r/f)"),
    entry<&C::surface, &SurfaceParams::downsample_factor>("surface.downsample_factor", "",
                                                          "f: grid leaf is r/f"),
    entry<&C::surface, &SurfaceParams::min_points>("surface.min_points", "", "points needed per surface point"),
    entry<&C::surface, &SurfaceParams::intensity_weighting>("surface.intensity_weighting", "",
                                                            "weight points by max(I - z_min, 0)"),
    entry<&C::surface, &SurfaceParams::max_condition>("surface.max_condition", "",
                                                      "largest lambda_max / lambda_min kept"),
    entry<&C::surface, &SurfaceParams::min_determinant>("surface.min_determinant", "m^4",
                                                        "covariance determinant must exceed this"),
    entry<&C::registration, &RegistrationParams::cost>("registration.cost", "",
                                                       "point-to-line, -point, -distribution, or hybrid (P2D, P2L for lines)",
                                                       kCostChoices),
    entry<&C::registration, &RegistrationParams::loss>("registration.loss", "", "robust loss", kLossChoices),
    entry<&C::registration, &RegistrationParams::loss_scale>("registration.loss_scale", "",
                                                             "Huber delta / Cauchy c"),
    entry<&C::registration, &RegistrationParams::association_radius_m>(
        "registration.association_radius_m", "m", "nearest-neighbour radius"),
    entry<&C::registration, &RegistrationParams::widen_first_pass>(
        "registration.widen_first_pass", "", "the first pass from a prediction associates within twice the radius"),
    entry<&C::registration, &RegistrationParams::normal_agreement_deg>(
        "registration.normal_agreement_deg", "deg", "largest angle between associated normals"),
    entry<&C::registration, &RegistrationParams::weighting>("registration.weighting", "",
                                                            "correspondence weights", kWeightingChoices),
    entry<&C::registration, &RegistrationParams::solver>("registration.solver", "", "least-squares solver",
                                                         kSolverChoices),
    entry<&C::registration, &RegistrationParams::inner_iterations>("registration.inner_iterations", "",
                                                                   "solver iterations per outer pass"),
    entry<&C::registration, &RegistrationParams::function_tolerance>(
        "registration.function_tolerance", "", "a step lowering the cost by less than this fraction ends a pass"),
    entry<&C::registration, &RegistrationParams::min_outer_passes>("registration.min_outer_passes", "",
                                                                   "re-association passes at least"),
    entry<&C::registration, &RegistrationParams::max_outer_passes>("registration.max_outer_passes", "",
                                                                   "re-association passes at most"),
    entry<&C::registration, &RegistrationParams::min_relative_improvement>(
        "registration.min_relative_improvement", "", "stop when a pass improves the cost less"),
    entry<&C::registration, &RegistrationParams::p2d_regularization>("registration.p2d_regularization", "m^2",
                                                                     "P2D: added to the target covariance"),
    entry<&C::registration, &RegistrationParams::line_condition>(
        "registration.line_condition", "", "hybrid: more elongated targets are lines (P2L)"),
    entry<&C::registration, &RegistrationParams::min_correspondences>(
        "registration.min_correspondences", "", "fewer: registration failed"),
    entry<&C::registration, &RegistrationParams::degenerate_eigenvalue>(
        "registration.degenerate_eigenvalue", "", "smaller information eigenvalue: status degraded"),
    entry<&C::registration, &RegistrationParams::prior_weight>(
        "registration.prior_weight", "", "weight of the constant-velocity prediction (0 = off)"),
    entry<&C::registration, &RegistrationParams::lock_information>(
        "registration.lock_information", "", "less data information: motion held at the prediction (0 = off)"),
    entry<&C::keyframes, &KeyframeParams::window>("keyframes.window", "", "s: keyframes registered against"),
    entry<&C::keyframes, &KeyframeParams::translation_m>("keyframes.translation_m", "m",
                                                         "new keyframe after this translation"),
    entry<&C::keyframes, &KeyframeParams::rotation_deg>("keyframes.rotation_deg", "deg",
                                                        "new keyframe after this rotation"),
};

constexpr std::array<ParamInfo, kEntries.size()> make_infos() noexcept {
  std::array<ParamInfo, kEntries.size()> out{};
  for (std::size_t i = 0; i < kEntries.size(); ++i) out[i] = kEntries[i].info;
  return out;
}
constexpr auto kInfos = make_infos();

const Entry* find_entry(std::string_view name) noexcept {
  for (const Entry& e : kEntries) {
    if (e.info.name == name) return &e;
  }
  return nullptr;
}

std::string format_double(double v) {
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return {buf.data(), res.ptr};
}

// ---- validation helpers ------------------------------------------------------------

std::string range_message(std::string_view name, std::string_view expected, const std::string& got) {
  std::string m(name);
  m += " must be ";
  m += expected;
  m += " (got ";
  m += got;
  m += ")";
  return m;
}

}  // namespace

std::span<const ParamInfo> parameters() noexcept { return kInfos; }

std::optional<std::string> set_parameter(Config& config, std::string_view name, std::string_view value) {
  const Entry* e = find_entry(name);
  if (e == nullptr) return "unknown parameter '" + std::string(name) + "'";
  const std::string text(value);
  const char* first = value.data();
  const char* last = value.data() + value.size();
  switch (e->info.type) {
    case ParamType::Bool:
      if (value == "true" || value == "1" || value == "on" || value == "yes") {
        e->access.b(config) = true;
      } else if (value == "false" || value == "0" || value == "off" || value == "no") {
        e->access.b(config) = false;
      } else {
        return std::string(name) + ": expected true or false, got '" + text + "'";
      }
      return std::nullopt;
    case ParamType::UInt: {
      std::uint32_t v = 0;
      const auto res = std::from_chars(first, last, v);
      if (value.empty() || res.ec != std::errc() || res.ptr != last) {
        return std::string(name) + ": expected a non-negative integer, got '" + text + "'";
      }
      e->access.u(config) = v;
      return std::nullopt;
    }
    case ParamType::Double: {
      double v = 0.0;
      const auto res = std::from_chars(first, last, v);
      if (value.empty() || res.ec != std::errc() || res.ptr != last) {
        return std::string(name) + ": expected a number, got '" + text + "'";
      }
      e->access.d(config) = v;
      return std::nullopt;
    }
    case ParamType::Enum:
      for (std::size_t i = 0; i < e->info.choices.size(); ++i) {
        if (e->info.choices[i] == value) {
          e->access.set_enum(config, static_cast<std::uint8_t>(i));
          return std::nullopt;
        }
      }
      {
        std::string m = std::string(name) + ": expected one of";
        for (const auto c : e->info.choices) m += " " + std::string(c);
        return m + ", got '" + text + "'";
      }
  }
  return std::string(name) + ": unsupported type";
}

std::optional<std::string> get_parameter(const Config& config, std::string_view name) {
  const Entry* e = find_entry(name);
  if (e == nullptr) return std::nullopt;
  Config& c = const_cast<Config&>(config);  // the accessors only read here
  switch (e->info.type) {
    case ParamType::Bool:
      return std::string(e->access.b(c) ? "true" : "false");
    case ParamType::UInt:
      return std::to_string(e->access.u(c));
    case ParamType::Double:
      return format_double(e->access.d(c));
    case ParamType::Enum: {
      const std::uint8_t v = e->access.get_enum(config);
      if (v < e->info.choices.size()) return std::string(e->info.choices[v]);
      return std::to_string(v);
    }
  }
  return std::nullopt;
}

// ---- presets ------------------------------------------------------------------------

namespace {
constexpr std::array<std::string_view, 4> kPresetNames{"cfeard", "cfear-1", "cfear-2", "cfear-3"};
}

std::span<const std::string_view> preset_names() noexcept { return kPresetNames; }

std::optional<Config> preset(std::string_view name, std::string_view sensor) {
  Config c;
  // Values common to all published configurations (T-RO 2023, Oxford).
  c.filter.z_min = 60.0;
  c.filter.min_range_m = 2.5;
  c.surface.downsample_factor = 1.0;
  c.registration.loss = Loss::Huber;
  c.registration.loss_scale = 0.1;
  c.registration.prior_weight = 0.0;  // the papers' cost has no motion prior
  c.registration.lock_information = 0.0;
  c.registration.association_radius_m = 2.0;
  c.registration.widen_first_pass = true;
  c.registration.weighting = Weighting::Similarity;
  c.keyframes.translation_m = 1.5;
  c.keyframes.rotation_deg = 5.0;
  // The published configurations iterate to convergence and extract the surface points again
  // on a refinement pass, as they did when their accuracy figures (docs/accuracy.md) were
  // established; the two shortcuts of the speed work are the default's, chosen with it.
  c.registration.function_tolerance = 1.0e-12;
  c.motion.refine_moves_points = false;
  c.sensor.doppler_s = 0.0;  // the papers correct no Doppler shift
  if (name == "cfeard") {
    c.registration.function_tolerance = 1.0e-4;
    c.motion.refine_moves_points = true;
    // Ours, chosen on the accuracy suite's tuning half (docs/accuracy.md): CFEAR-3's front
    // end (r = 3 m, intensity-weighted surfaces) with k = 20 (half the cost of k = 40) and 10
    // keyframes (each scan's heading measured against more of the recent past; paid for by
    // the two-lane residual loop, a refinement pass that starts from its solution, a pass
    // that stops once a step gains less than 1e-4 of the cost, a first pass at the nominal
    // radius, and candidates read contiguously in the grid's order); a point-to-distribution
    // cost, (0.01 I + Sigma)^-1 per target: a wall piece is measured across and barely along
    // itself, a post in both directions, with no threshold deciding which is which; a
    // redescending (Cauchy) loss at 0.32 (in the P2D residual's units), which discounts moving
    // vehicles; a 3 m association radius, so the first pass still finds partners at the onset
    // of a 40 deg/s turn without being widened; and the constant-velocity prior at 10 with the
    // lock at 20, which hold what little along-track information a featureless corridor's
    // walls give at the prediction instead of letting the sensor-attached wall pattern pull it
    // toward standing still. (The same estimator as P2D with Sigma inflated tenfold at
    // regularisation 0.1, Cauchy 0.1, prior 1 and lock 2: the cost scaled by 10.)
    c.sensor.doppler_s = sensor_doppler_s(sensor);  // 0 for a sensor it does not know
    c.registration.cost = Cost::P2D;
    c.registration.p2d_regularization = 0.01;
    c.registration.loss = Loss::Cauchy;
    c.registration.loss_scale = 0.316;
    c.registration.association_radius_m = 3.0;
    c.registration.prior_weight = 10.0;
    c.registration.lock_information = 20.0;
    c.registration.degenerate_eigenvalue = 10.0;
    c.registration.widen_first_pass = false;
    c.keyframes.window = 10;
    c.surface.resolution_m = 3.0;
    c.filter.k = 20;
    c.surface.intensity_weighting = true;
  } else if (name == "cfear-1") {
    c.registration.cost = Cost::P2L;
    c.keyframes.window = 1;
    c.surface.resolution_m = 3.5;
    c.filter.k = 12;
    c.surface.intensity_weighting = false;
  } else if (name == "cfear-2") {
    c.registration.cost = Cost::P2L;
    c.keyframes.window = 3;
    c.surface.resolution_m = 3.5;
    c.filter.k = 12;
    c.surface.intensity_weighting = false;
  } else if (name == "cfear-3") {
    c.registration.cost = Cost::P2P;
    c.keyframes.window = 4;
    c.surface.resolution_m = 3.0;
    c.filter.k = 40;
    c.surface.intensity_weighting = true;
  } else {
    return std::nullopt;
  }
  if (sensor == "cts350x") {
    c.capacity.max_bins = 4096;  // 3768 bins of 0.0438 m
    c.filter.max_range_m = 3768 * 0.0438;
  } else if (sensor == "cir204") {
    c.capacity.max_bins = 4096;  // 3360 bins of 0.0596 m (0.04381 m on later Boreas runs)
    c.filter.z_min = 70.0;
    c.filter.max_range_m = 3360 * 0.0596;
  } else {
    return std::nullopt;
  }
  c.capacity.max_azimuths = 400;
  c.capacity.max_points = c.capacity.max_azimuths * c.filter.k;
  return c;
}

// ---- validation ---------------------------------------------------------------------

std::optional<std::string> validate(const Config& config) {
  for (const Entry& e : kEntries) {
    Config& c = const_cast<Config&>(config);  // read-only use of the accessors
    if (e.info.type == ParamType::Double) {
      const double v = e.access.d(c);
      if (!std::isfinite(v)) return range_message(e.info.name, "finite", format_double(v));
    } else if (e.info.type == ParamType::Enum) {
      const std::uint8_t v = e.access.get_enum(config);
      if (v >= e.info.choices.size()) return range_message(e.info.name, "a known choice", std::to_string(v));
    }
  }
  const auto uint_in = [](std::string_view name, std::uint32_t v, std::uint32_t lo,
                          std::uint32_t hi) -> std::optional<std::string> {
    if (v < lo || v > hi) {
      return range_message(name, "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", std::to_string(v));
    }
    return std::nullopt;
  };
  const auto double_in = [](std::string_view name, double v, double lo, double hi,
                            bool open_low) -> std::optional<std::string> {
    if (open_low ? !(v > lo) : !(v >= lo)) {
      return range_message(name, (open_low ? "> " : ">= ") + format_double(lo), format_double(v));
    }
    if (!(v <= hi)) return range_message(name, "<= " + format_double(hi), format_double(v));
    return std::nullopt;
  };
  const Capacity& cap = config.capacity;
  const FilterParams& f = config.filter;
  const SurfaceParams& s = config.surface;
  const RegistrationParams& r = config.registration;
  const KeyframeParams& k = config.keyframes;
  const std::optional<std::string> checks[] = {
      uint_in("capacity.max_azimuths", cap.max_azimuths, 1, 1U << 16),
      uint_in("capacity.max_bins", cap.max_bins, 1, 1U << 16),
      uint_in("capacity.max_points", cap.max_points, 1, 1U << 22),
      uint_in("capacity.max_surface_points", cap.max_surface_points, 1, 1U << 18),
      // Negative for a down-chirp; a second of shift per m/s would be no radar's.
      double_in("sensor.doppler_s", config.sensor.doppler_s, -1.0, 1.0, false),
      uint_in("filter.k", f.k, 1, 4096),
      double_in("filter.z_min", f.z_min, 0.0, 65535.0, false),
      double_in("filter.min_range_m", f.min_range_m, 0.0, 1.0e4, false),
      double_in("filter.max_range_m", f.max_range_m, f.min_range_m, 1.0e4, true),
      double_in("surface.resolution_m", s.resolution_m, 0.05, 100.0, false),
      double_in("surface.downsample_factor", s.downsample_factor, 0.1, 100.0, false),
      uint_in("surface.min_points", s.min_points, 3, 1U << 16),
      double_in("surface.max_condition", s.max_condition, 1.0, 1.0e12, false),
      double_in("surface.min_determinant", s.min_determinant, 0.0, 1.0e6, false),
      double_in("registration.loss_scale", r.loss_scale, 0.0, 1.0e3, true),
      double_in("registration.association_radius_m", r.association_radius_m, 0.0, 50.0, true),
      double_in("registration.normal_agreement_deg", r.normal_agreement_deg, 0.0, 180.0, false),
      uint_in("registration.inner_iterations", r.inner_iterations, 1, 1000),
      double_in("registration.function_tolerance", r.function_tolerance, 0.0, 1.0, false),
      uint_in("registration.min_outer_passes", r.min_outer_passes, 1, 100),
      uint_in("registration.max_outer_passes", r.max_outer_passes, r.min_outer_passes, 100),
      double_in("registration.min_relative_improvement", r.min_relative_improvement, 0.0, 1.0, false),
      double_in("registration.p2d_regularization", r.p2d_regularization, 0.0, 1.0e3,
                r.cost == Cost::P2D || r.cost == Cost::Hybrid),
      double_in("registration.line_condition", r.line_condition, 1.0, 1.0e12, false),
      uint_in("registration.min_correspondences", r.min_correspondences, 3, 1U << 24),
      double_in("registration.degenerate_eigenvalue", r.degenerate_eigenvalue, 0.0, 1.0e12, false),
      double_in("registration.prior_weight", r.prior_weight, 0.0, 1.0e6, false),
      double_in("registration.lock_information", r.lock_information, 0.0, 1.0e6, false),
      uint_in("keyframes.window", k.window, 1, 64),
      uint_in("motion.refine_passes", config.motion.refine_passes, 0, 10),
      double_in("keyframes.translation_m", k.translation_m, 0.0, 1.0e4, false),
      double_in("keyframes.rotation_deg", k.rotation_deg, 0.0, 360.0, false),
  };
  for (const auto& c : checks) {
    if (c) return c;
  }
  if (static_cast<std::uint64_t>(cap.max_surface_points) * k.window > (1ULL << 22)) {
    return range_message("capacity.max_surface_points", "<= 4194304 / keyframes.window",
                         std::to_string(cap.max_surface_points));
  }
  return std::nullopt;
}

}  // namespace cfear
