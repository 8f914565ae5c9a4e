#pragma once
// Registration of one scan's surface points against the keyframe window (jointly):
// nearest-neighbour association per keyframe within a radius and with agreeing normals,
// then Gauss-Newton / Levenberg-Marquardt on (x, y, yaw) with IRLS robust weights, inside an
// outer re-association loop. All buffers are sized at construction.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "cfear/config.hpp"
#include "cfear/keyframes.hpp"
#include "cfear/lanes.hpp"
#include "cfear/se2.hpp"
#include "cfear/spatial_grid.hpp"
#include "cfear/surface_points.hpp"

namespace cfear {

inline constexpr std::uint32_t kMaxKeyframeWindow = 64;  // a slot fits a byte

struct RegistrationOutcome {
  bool converged = false;        // false: too few correspondences, or a numerical failure
  SE2 pose;                      // of the scan in the odometry frame
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();  // J^T W J at the solution
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double min_information_eigenvalue = 0.0;
  // The same in the lock's units, (x, y, lever arm x yaw): what registration.lock_information
  // is compared with.
  double min_lock_information = 0.0;
  double cost = 0.0;
  std::uint32_t correspondences = 0;
  std::uint32_t iterations = 0;
  std::uint32_t outer_passes = 0;
  std::uint32_t locked_directions = 0;  // held at the prior: the data did not constrain them
  double start_offset_m = 0.0;          // align_from_start: the offset whose start won
};

class Registration {
 public:
  Registration(std::uint32_t max_source_points, std::uint32_t window, std::uint32_t max_surface_points);

  // Rebuilds the neighbour grid when the keyframes changed (cheap no-op otherwise). Call it
  // after every change of the window: until then association finds nothing.
  void set_target(const KeyframeWindow& keyframes, const RegistrationParams& params) noexcept;

  // `prior`: the constant-velocity prediction, weighted by params.prior_weight in the cost
  // (nullptr: no prior, e.g. while the velocity is unknown). The reported
  // min_information_eigenvalue is the data's alone, so degeneracy stays visible; the
  // covariance includes the prior.
  //
  // `kind` says what `guess` is: a prediction (with `widen_first_pass`, the published presets',
  // the first pass associates within twice the radius, so that a prediction off by more than
  // the radius still finds its partners), or the solution for the same scan before its points
  // were moved by a few centimetres (a refinement of the de-skew: already within the radius, so
  // every pass uses the radius itself).
  enum class Guess { Prediction, NearSolution };
  RegistrationOutcome align(std::span<const SurfacePoint> source, const SE2& guess,
                            const RegistrationParams& params, const SE2* prior = nullptr,
                            Guess kind = Guess::Prediction) noexcept;

  // With no velocity known (start, reset, after a gap) the motion since the keyframe may be
  // several metres, and `align` from "no motion" converges to the nearest minimum: at speed a
  // wrong one, or standing still (sensor-attached returns look alike from scan to scan). This
  // aligns from each of kStartOffsets_m ahead of `guess` and keeps the solution that most of
  // the scan agrees with: the largest robust support (sum of weight x robust weight).
  static constexpr double kStartOffsets_m[] = {0.0, 2.5, 5.0, 7.5, 10.0, -2.5};
  RegistrationOutcome align_from_start(std::span<const SurfacePoint> source, const SE2& guess,
                                       const RegistrationParams& params) noexcept {
    return align_from_start(guess, params, [source](double) { return source; });
  }
  // The same with the source points prepared for each start: `source_for(offset_m)` returns
  // them as they read if the scan moved by that offset (the motion a start implies changes
  // their de-skew and Doppler correction). It may change the keyframe window too, and then
  // calls set_target() itself. The points last returned are those of kStartOffsets_m's last.
  template <typename SourceFor>  // std::span<const SurfacePoint>(double offset_m)
  RegistrationOutcome align_from_start(const SE2& guess, const RegistrationParams& params,
                                       SourceFor&& source_for) noexcept;

  // Association at `pose` with `radius`; exposed for tests. Returns the number found.
  std::uint32_t associate(std::span<const SurfacePoint> source, const SE2& pose, double radius,
                          const RegistrationParams& params) noexcept;
  // The similarity weight of the k-th correspondence found (robust weights come on top).
  double similarity_weight(std::uint32_t k) const noexcept {
    return terms_[k / kLanes].weight[k % kLanes];
  }

 private:
  // Two correspondences as the solver reads them, each quantity in a pair of lanes (an odd
  // count is padded with a correspondence of weight 0); contiguous, no indirection.
  struct TermPair {
    double px[kLanes], py[kLanes];          // source mean, scan frame
    double tx[kLanes], ty[kLanes];          // target mean, odometry frame
    double o00[kLanes], o01[kLanes], o11[kLanes];  // target information Omega (symmetric)
    double weight[kLanes];                  // similarity weight (robust weights are applied on top)
  };
  void set_term(std::uint32_t k, const Eigen::Vector2d& p, const Eigen::Vector2d& mu, double o00, double o01,
                double o11, double weight) noexcept;
  // A target's information Omega (symmetric); the rest of a target's term (mean, count,
  // planarity) is read from the keyframe window itself.
  struct Omega {
    double o00, o01, o11;
  };

  // Calls visit(TermPieces<Lanes>, similarity weights) for each pair of correspondences at `pose`.
  template <typename Visit>
  void for_each_pair(const SE2& pose, Visit&& visit) const noexcept;
  // The sandwich covariance's pieces at the solution: the robust loss's curvature term of the
  // cost's Hessian (what IRLS leaves out), and the scatter of the gradient, sum over source
  // points of g_s g_s^T with g_s the gradient of that point's correspondences together.
  struct Sandwich {
    Eigen::Matrix3d curvature = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  };
  // Cost (sum of weighted robust costs) at `pose`, with the normal equations H and g, and
  // the sandwich's pieces when asked for.
  double evaluate(const SE2& pose, const RegistrationParams& params, Eigen::Matrix3d& h, Eigen::Vector3d& g,
                  Sandwich* sandwich = nullptr) const noexcept;
  template <typename Kernel, bool kSandwich>
  double accumulate(const SE2& pose, const Kernel& kernel, Eigen::Matrix3d& h, Eigen::Vector3d& g,
                    Sandwich* sandwich) const noexcept;
  // Sum over the current correspondences of weight x robust weight at `pose`.
  double support(const SE2& pose, const RegistrationParams& params) const noexcept;
  template <typename Kernel>
  double support_with(const SE2& pose, const Kernel& kernel) const noexcept;
  // Data cost plus the prior's (when `prior` is given), with its H and g.
  double evaluate_total(const SE2& pose, const RegistrationParams& params, const SE2* prior, Eigen::Matrix3d& h,
                        Eigen::Vector3d& g) const noexcept;
  // The information in (x, y, lever arm x yaw), whose axes share one unit, so that its
  // eigenvalues compare across translation and rotation.
  static Eigen::Matrix3d lever_scaled(const Eigen::Matrix3d& information) noexcept;
  // Moves `x` back to `prior` along every eigenvector of the lever-scaled data information
  // `scaled` whose eigenvalue is below `min_information`; returns how many directions that was.
  static std::uint32_t lock_degenerate(const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>& scaled,
                                       double min_information, const SE2& prior, SE2& x) noexcept;
  // One least-squares solve with the current correspondences: moves `x` to the solution and
  // returns the total cost there.
  double solve(SE2& x, const RegistrationParams& params, const SE2* prior, std::uint32_t& iterations) const noexcept;

  const KeyframeWindow* keyframes_ = nullptr;
  std::uint64_t target_version_ = ~0ULL;
  Cost target_cost_ = Cost::P2L;
  double target_regularization_ = -1.0;
  double target_line_condition_ = -1.0;
  double grid_cell_ = 0.0;
  SpatialGrid grid_;
  // Per keyframe point, in the grid's grouped order (so that a query reads its cells'
  // candidates contiguously instead of gathering them from the window's slots): what the
  // association tests, and its Omega.
  struct Candidate {
    double x, y;    // mean
    double nx, ny;  // normal
    std::uint32_t index;  // in KeyframeWindow::all_points()
    std::uint32_t slot;
  };
  std::vector<Candidate> candidates_;
  std::vector<Omega> omega_;
  std::size_t max_correspondences_ = 0;
  std::vector<TermPair> terms_;   // the same correspondences, as the solver reads them
  std::uint32_t correspondence_count_ = 0;
  // Per correspondence, its source point. Association appends them in source order, so one
  // source point's correspondences are contiguous.
  std::vector<std::uint32_t> source_of_;
};

template <typename SourceFor>
RegistrationOutcome Registration::align_from_start(const SE2& guess, const RegistrationParams& params,
                                                   SourceFor&& source_for) noexcept {
  RegistrationOutcome best;
  best.pose = guess;
  double best_support = -1.0;
  std::uint32_t iterations = 0;
  for (const double dx : kStartOffsets_m) {
    const std::span<const SurfacePoint> source = source_for(dx);
    RegistrationOutcome out = align(source, guess * SE2{dx, 0.0, 0.0}, params, nullptr);
    iterations += out.iterations;
    if (!out.converged) continue;
    const double s = support(out.pose, params);  // correspondences of the solution's last pass
    if (s > best_support) {
      best_support = s;
      best = out;
      best.start_offset_m = dx;
    }
  }
  best.iterations = iterations;
  return best;
}

}  // namespace cfear
