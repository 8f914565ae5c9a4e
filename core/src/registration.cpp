#include "cfear/registration.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "cfear/registration_policies.hpp"

namespace cfear {

Registration::Registration(std::uint32_t max_source_points, std::uint32_t window,
                           std::uint32_t max_surface_points)
    : grid_(window * max_surface_points, window * max_surface_points),
      whitening_(static_cast<std::size_t>(window) * max_surface_points, Eigen::Matrix2d::Identity()),
      correspondences_(static_cast<std::size_t>(max_source_points) * window),
      slot_capacity_(max_surface_points) {}

Eigen::Matrix2d Registration::whitening(const SurfacePoint& t, const RegistrationParams& params) noexcept {
  const double reg = params.p2d_regularization;
  if (params.cost == Cost::Hybrid) {
    const Eigen2 e = eigen_symmetric(t.covariance);
    if (e.lambda_max > params.line_condition * std::max(e.lambda_min, 1e-12)) {
      // A line: only the distance along the normal is measured (rank one, W^T W = n n^T / s2).
      const double s2 = reg + std::max(e.lambda_min, 0.0);
      return e.v_min * e.v_min.transpose() / std::sqrt(s2);
    }
  }
  const Eigen::Matrix2d c = reg * Eigen::Matrix2d::Identity() + t.covariance;
  const Eigen::LLT<Eigen::Matrix2d> llt(c.inverse());
  return llt.info() == Eigen::Success ? Eigen::Matrix2d(llt.matrixU()) : Eigen::Matrix2d::Identity();
}

void Registration::set_target(const KeyframeWindow& keyframes, const RegistrationParams& params) noexcept {
  const bool same = keyframes_ == &keyframes && target_version_ == keyframes.version() &&
                    grid_cell_ == params.association_radius_m && target_cost_ == params.cost &&
                    target_regularization_ == params.p2d_regularization &&
                    target_line_condition_ == params.line_condition;
  keyframes_ = &keyframes;
  if (same) return;
  target_version_ = keyframes.version();
  target_cost_ = params.cost;
  target_regularization_ = params.p2d_regularization;
  target_line_condition_ = params.line_condition;
  grid_cell_ = params.association_radius_m;
  slot_capacity_ = keyframes.slot_capacity();
  grid_.clear(grid_cell_);
  const auto all = keyframes.all_points();
  for (std::uint32_t slot = 0; slot < keyframes.slots(); ++slot) {
    const std::uint32_t base = slot * slot_capacity_;
    for (std::uint32_t i = 0; i < keyframes.slot_count(slot); ++i) {
      const SurfacePoint& t = all[base + i];
      grid_.insert(base + i, t.mean);
      if (params.cost == Cost::P2D || params.cost == Cost::Hybrid) whitening_[base + i] = whitening(t, params);
    }
  }
}

std::uint32_t Registration::associate(std::span<const SurfacePoint> source, const SE2& pose, double radius,
                                      const RegistrationParams& params) noexcept {
  correspondence_count_ = 0;
  if (keyframes_ == nullptr || keyframes_->empty()) return 0;
  const auto all = keyframes_->all_points();
  const std::uint32_t slots = std::min(keyframes_->slots(), kMaxKeyframeWindow);
  const double cos_limit = std::cos(params.normal_agreement_deg * std::numbers::pi / 180.0);
  const double r2 = radius * radius;
  const Eigen::Matrix2d rot = pose.R();
  std::array<double, kMaxKeyframeWindow> best_d2{};
  std::array<std::uint32_t, kMaxKeyframeWindow> best{};
  for (std::uint32_t s = 0; s < source.size(); ++s) {
    const Eigen::Vector2d q = rot * source[s].mean + pose.t();
    const Eigen::Vector2d n = rot * source[s].normal;
    best_d2.fill(r2);
    best.fill(SpatialGrid::kNone);
    grid_.for_each_near(q, radius, [&](std::uint32_t i) {
      const SurfacePoint& t = all[i];
      const double d2 = (t.mean - q).squaredNorm();
      const std::uint32_t slot = i / slot_capacity_;
      if (d2 < best_d2[slot] && n.dot(t.normal) > cos_limit) {
        best_d2[slot] = d2;
        best[slot] = i;
      }
    });
    for (std::uint32_t k = 0; k < slots; ++k) {
      if (best[k] == SpatialGrid::kNone || correspondence_count_ == correspondences_.size()) continue;
      const SurfacePoint& t = all[best[k]];
      const double w = correspondence_weight(params.weighting, source[s].count, t.count, source[s].planarity,
                                             t.planarity, n.dot(t.normal));
      correspondences_[correspondence_count_++] = {s, best[k], w};
    }
  }
  return correspondence_count_;
}

SE2 Registration::search_initial(std::span<const SurfacePoint> source, const SE2& guess,
                                const RegistrationParams& params) noexcept {
  constexpr double kOffsets[] = {0.0, 2.5, -2.5, 5.0, -5.0, 7.5, 10.0};
  constexpr double kYaws[] = {0.0, 5.0, -5.0, 10.0, -10.0};
  SE2 best = guess;
  double best_support = -1.0;
  for (const double dx : kOffsets) {
    for (const double dyaw : kYaws) {
      const SE2 candidate = guess * SE2{dx, 0.0, dyaw * std::numbers::pi / 180.0};
      associate(source, candidate, params.association_radius_m, params);
      double support = 0.0;
      for (std::uint32_t c = 0; c < correspondence_count_; ++c) support += correspondences_[c].weight;
      if (support > best_support * 1.05) {  // prefer the earlier (smaller) offset on near ties
        best_support = support;
        best = candidate;
      }
    }
  }
  return best;
}

template <typename CostPolicy>
double Registration::evaluate(std::span<const SurfacePoint> source, const SE2& pose,
                              const RegistrationParams& params, Eigen::Matrix3d& h,
                              Eigen::Vector3d& g) const noexcept {
  const auto all = keyframes_->all_points();
  const Eigen::Matrix2d rot = pose.R();
  Eigen::Matrix2d drot;  // dR/dyaw
  drot << rot(0, 1), -rot(0, 0), rot(0, 0), rot(0, 1);
  h.setZero();
  g.setZero();
  double cost = 0.0;
  typename CostPolicy::Residual r;
  typename CostPolicy::Jacobian j;
  for (std::uint32_t c = 0; c < correspondence_count_; ++c) {
    const Correspondence& corr = correspondences_[c];
    const Eigen::Vector2d& p = source[corr.source].mean;
    const SurfacePoint& t = all[corr.target];
    const TargetView view{t.mean, t.normal, whitening_[corr.target]};
    CostPolicy::eval(rot * p + pose.t(), drot * p, view, r, j);
    const double e = r.norm();
    const double w = corr.weight * robust_weight(params.loss, params.loss_scale, e);
    cost += corr.weight * robust_cost(params.loss, params.loss_scale, e);
    h.noalias() += w * (j.transpose() * j);
    g.noalias() += w * (j.transpose() * r);
  }
  return cost;
}

double Registration::evaluate_any(std::span<const SurfacePoint> source, const SE2& pose,
                                  const RegistrationParams& params, Eigen::Matrix3d& h,
                                  Eigen::Vector3d& g) const noexcept {
  switch (params.cost) {
    case Cost::P2P:
      return evaluate<PointToPoint>(source, pose, params, h, g);
    case Cost::P2D:
    case Cost::Hybrid:  // the same residual; the whitening of line targets is rank one
      return evaluate<PointToDistribution>(source, pose, params, h, g);
    case Cost::P2L:
      break;
  }
  return evaluate<PointToLine>(source, pose, params, h, g);
}

// The prior's lever arm: a yaw error of 0.1 rad costs as much as a 1 m translation error.
constexpr double kPriorLeverArm_m = 10.0;

namespace {

// Adds the constant-velocity prior to h and g (nothing without one): residual
// (dx, dy, L dyaw) against the prediction, weight w, cost w |r|^2 / 2. Returns that cost.
double add_prior(const SE2* prior, const SE2& pose, const RegistrationParams& params, Eigen::Matrix3d& h,
                 Eigen::Vector3d& g) noexcept {
  if (prior == nullptr || !(params.prior_weight > 0.0)) return 0.0;
  const double w = params.prior_weight;
  const double l2 = kPriorLeverArm_m * kPriorLeverArm_m;
  const Eigen::Vector3d d{pose.x - prior->x, pose.y - prior->y, wrap_angle(pose.yaw - prior->yaw)};
  h(0, 0) += w;
  h(1, 1) += w;
  h(2, 2) += w * l2;
  g += w * Eigen::Vector3d{d(0), d(1), l2 * d(2)};
  return 0.5 * w * (d(0) * d(0) + d(1) * d(1) + l2 * d(2) * d(2));
}

}  // namespace

double Registration::evaluate_total(std::span<const SurfacePoint> source, const SE2& pose,
                                    const RegistrationParams& params, const SE2* prior, Eigen::Matrix3d& h,
                                    Eigen::Vector3d& g) const noexcept {
  const double cost = evaluate_any(source, pose, params, h, g);
  return cost + add_prior(prior, pose, params, h, g);
}

std::uint32_t Registration::lock_degenerate(const Eigen::Matrix3d& data_information, double min_information,
                                           const SE2& prior, SE2& x) noexcept {
  // Work in (x, y, L yaw), where the three axes have the same unit, so that eigenvalues of
  // the information compare across translation and rotation.
  const Eigen::Vector3d s{1.0, 1.0, kPriorLeverArm_m};
  const Eigen::Matrix3d scaled = s.cwiseInverse().asDiagonal() * data_information * s.cwiseInverse().asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scaled);
  Eigen::Vector3d d{x.x - prior.x, x.y - prior.y, kPriorLeverArm_m * wrap_angle(x.yaw - prior.yaw)};
  std::uint32_t locked = 0;
  for (int i = 0; i < 3; ++i) {
    if (eig.eigenvalues()(i) >= min_information) continue;
    const Eigen::Vector3d v = eig.eigenvectors().col(i);
    d -= v.dot(d) * v;  // no step along a direction the data do not see
    ++locked;
  }
  if (locked > 0) x = SE2{prior.x + d(0), prior.y + d(1), wrap_angle(prior.yaw + d(2) / kPriorLeverArm_m)};
  return locked;
}

SE2 Registration::solve(std::span<const SurfacePoint> source, const SE2& start, const RegistrationParams& params,
                        const SE2* prior, std::uint32_t& iterations) const noexcept {
  const bool lm = params.solver == Solver::LevenbergMarquardt;
  SE2 x = start;
  Eigen::Matrix3d h;
  Eigen::Vector3d g;
  double cost = evaluate_total(source, x, params, prior, h, g);
  double lambda = 1e-4;
  for (std::uint32_t it = 0; it < params.inner_iterations; ++it) {
    ++iterations;
    Eigen::Matrix3d a = h;
    if (lm) a.diagonal() += lambda * h.diagonal().cwiseMax(1e-9);
    const Eigen::Vector3d delta = -a.ldlt().solve(g);
    if (!delta.allFinite()) break;
    const SE2 candidate{x.x + delta(0), x.y + delta(1), wrap_angle(x.yaw + delta(2))};
    Eigen::Matrix3d hc;
    Eigen::Vector3d gc;
    const double cost_c = evaluate_total(source, candidate, params, prior, hc, gc);
    const bool small_step = delta.head<2>().norm() < 1e-6 && std::abs(delta(2)) < 1e-7;
    if (cost_c <= cost) {
      const double gain = cost - cost_c;
      x = candidate;
      h = hc;
      g = gc;
      cost = cost_c;
      lambda = std::max(lambda * 0.1, 1e-9);
      if (small_step || gain <= 1e-12 * (cost + 1e-12)) break;
    } else {
      if (!lm || small_step) break;
      lambda *= 10.0;
      if (lambda > 1e8) break;
    }
  }
  return x;
}

RegistrationOutcome Registration::align(std::span<const SurfacePoint> source, const SE2& guess,
                                        const RegistrationParams& params, const SE2* prior) noexcept {
  RegistrationOutcome out;
  out.pose = guess;
  if (keyframes_ == nullptr || keyframes_->empty() || source.empty()) return out;
  SE2 x = guess;
  SE2 previous = guess;
  double previous_cost = std::numeric_limits<double>::infinity();
  Eigen::Matrix3d h;
  Eigen::Vector3d g;
  for (std::uint32_t pass = 0; pass < params.max_outer_passes; ++pass) {
    const double radius = params.association_radius_m * (pass == 0 ? 2.0 : 1.0);
    if (associate(source, x, radius, params) < params.min_correspondences) {
      if (pass == 0) return out;  // nothing to register against
      x = previous;  // the last solution lost its support: keep the one before
      break;
    }
    ++out.outer_passes;
    const SE2 solved = solve(source, x, params, prior, out.iterations);
    const double cost = evaluate_total(source, solved, params, prior, h, g);
    // Pass 0 uses the doubled radius, so its cost is not comparable with later passes.
    if (pass >= 2 && cost > previous_cost) {
      x = previous;  // re-association made it worse: revert
      break;
    }
    const double improvement = (previous_cost - cost) / std::max(previous_cost, 1e-300);
    previous = x;
    x = solved;
    const bool comparable = pass >= 2;
    previous_cost = cost;
    if (comparable && pass + 1 >= params.min_outer_passes && improvement < params.min_relative_improvement) {
      break;
    }
  }
  // Final statistics at the accepted pose with the nominal radius.
  const std::uint32_t n = associate(source, x, params.association_radius_m, params);
  out.pose = x;
  out.correspondences = n;
  if (n < params.min_correspondences) return out;
  out.cost = evaluate_any(source, x, params, h, g);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(h, Eigen::EigenvaluesOnly);
  out.min_information_eigenvalue = eig.eigenvalues()(0);  // the data's own: degeneracy
  if (prior != nullptr && params.lock_information > 0.0) {
    out.locked_directions = lock_degenerate(h, params.lock_information, *prior, x);
    if (out.locked_directions > 0) {
      out.pose = x;
      out.cost = evaluate_any(source, x, params, h, g);
    }
  }
  add_prior(prior, x, params, h, g);  // the data's information at x plus the prior's
  out.information = h;
  const int dim = params.cost == Cost::P2L ? 1 : 2;
  const double residuals = static_cast<double>(n) * dim;
  const double scale = residuals > 3.0 ? out.cost / (residuals - 3.0) : 1.0;
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(h);
  out.covariance = lu.isInvertible() ? Eigen::Matrix3d(lu.inverse() * scale)
                                     : Eigen::Matrix3d(Eigen::Matrix3d::Identity() * 1e6);
  out.converged = x.t().allFinite() && std::isfinite(x.yaw) && out.covariance.allFinite();
  return out;
}

}  // namespace cfear
