#include "cfear/registration.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "cfear/lanes.hpp"
#include "cfear/registration_policies.hpp"

namespace cfear {

void Registration::set_term(std::uint32_t k, const Eigen::Vector2d& p, const Eigen::Vector2d& mu, double o00,
                            double o01, double o11, double weight) noexcept {
  TermPair& pair = terms_[k / kLanes];
  const std::uint32_t lane = k % kLanes;
  pair.px[lane] = p.x();
  pair.py[lane] = p.y();
  pair.tx[lane] = mu.x();
  pair.ty[lane] = mu.y();
  pair.o00[lane] = o00;
  pair.o01[lane] = o01;
  pair.o11[lane] = o11;
  pair.weight[lane] = weight;
}

Registration::Registration(std::uint32_t max_source_points, std::uint32_t window,
                           std::uint32_t max_surface_points)
    : grid_(window * max_surface_points, window * max_surface_points),
      candidates_(static_cast<std::size_t>(window) * max_surface_points),
      omega_(static_cast<std::size_t>(window) * max_surface_points),
      max_correspondences_(static_cast<std::size_t>(max_source_points) * window),
      terms_(static_cast<std::size_t>(max_source_points) * window / kLanes + 1),
      source_of_(max_correspondences_, 0) {}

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
  grid_.clear(grid_cell_);
  const auto all = keyframes.all_points();
  const std::uint32_t capacity = keyframes.slot_capacity();
  for (std::uint32_t slot = 0; slot < keyframes.slots(); ++slot) {
    const std::uint32_t base = slot * capacity;
    for (std::uint32_t i = 0; i < keyframes.slot_count(slot); ++i) grid_.insert(base + i, all[base + i].mean);
  }
  grid_.build();
  // Per target, in the grid's grouped order: what the association tests (candidates_) and, for
  // the nearest it keeps, Omega (omega_, read only then, so kept out of the scanned table).
  const auto grouped = grid_.grouped();
  for (std::size_t k = 0; k < grouped.size(); ++k) {
    const std::uint32_t i = grouped[k];
    const SurfacePoint& t = all[i];
    candidates_[k] = {t.mean.x(), t.mean.y(), t.normal.x(), t.normal.y(), i, i / capacity};
    const Eigen::Matrix2d omega =
        target_information(params.cost, t, params.p2d_regularization, params.line_condition);
    omega_[k] = {omega(0, 0), omega(0, 1), omega(1, 1)};
  }
}

std::uint32_t Registration::associate(std::span<const SurfacePoint> source, const SE2& pose, double radius,
                                      const RegistrationParams& params) noexcept {
  correspondence_count_ = 0;
  // The grid, the candidates and Omega describe the window as it was at set_target(), and the
  // terms read the window's points, so a window changed since then has no partners until
  // set_target().
  if (keyframes_ == nullptr || keyframes_->empty() || keyframes_->version() != target_version_) return 0;
  const std::uint32_t slots = std::min(keyframes_->slots(), kMaxKeyframeWindow);
  const double cos_limit = std::cos(params.normal_agreement_deg * std::numbers::pi / 180.0);
  const double r2 = radius * radius;
  const Eigen::Matrix2d rot = pose.R();
  const std::size_t capacity = max_correspondences_;
  const auto all = keyframes_->all_points();
  std::array<double, kMaxKeyframeWindow> best_d2{};
  std::array<std::uint32_t, kMaxKeyframeWindow> best{};
  for (std::uint32_t s = 0; s < source.size(); ++s) {
    const Eigen::Vector2d q = rot * source[s].mean + pose.t();
    const Eigen::Vector2d n = rot * source[s].normal;
    std::fill_n(best_d2.begin(), slots, r2);
    std::fill_n(best.begin(), slots, SpatialGrid::kNone);
    grid_.for_each_near_run(q, radius, [&](std::uint32_t first, std::uint32_t last) {
      for (std::uint32_t k = first; k < last; ++k) {
        const Candidate& t = candidates_[k];
        const double dx = t.x - q.x();
        const double dy = t.y - q.y();
        const double d2 = dx * dx + dy * dy;
        if (d2 < best_d2[t.slot] && n.x() * t.nx + n.y() * t.ny > cos_limit) {
          best_d2[t.slot] = d2;
          best[t.slot] = k;
        }
      }
    });
    for (std::uint32_t k = 0; k < slots; ++k) {
      if (best[k] == SpatialGrid::kNone || correspondence_count_ == capacity) continue;
      const SurfacePoint& t = all[candidates_[best[k]].index];
      const double w = correspondence_weight(params.weighting, source[s].count, t.count, source[s].planarity,
                                             t.planarity, n.dot(t.normal));
      const Omega& o = omega_[best[k]];
      set_term(correspondence_count_, source[s].mean, t.mean, o.o00, o.o01, o.o11, w);
      source_of_[correspondence_count_] = s;
      ++correspondence_count_;
    }
  }
  if (correspondence_count_ % kLanes != 0) {
    set_term(correspondence_count_, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), 0.0, 0.0, 0.0, 0.0);
  }
  return correspondence_count_;
}

double Registration::evaluate(const SE2& pose, const RegistrationParams& params, Eigen::Matrix3d& h,
                              Eigen::Vector3d& g, Sandwich* sandwich) const noexcept {
  // One loop per loss, so the loss is chosen once per evaluation, not once per residual; the
  // sandwich's sums only in the evaluation at the solution.
  const auto run = [&]<typename Kernel>(const Kernel& kernel) {
    return sandwich != nullptr ? accumulate<Kernel, true>(pose, kernel, h, g, sandwich)
                               : accumulate<Kernel, false>(pose, kernel, h, g, nullptr);
  };
  switch (params.loss) {
    case Loss::Huber:
      return run(HuberLoss(params.loss_scale));
    case Loss::Cauchy:
      return run(CauchyLoss(params.loss_scale));
    case Loss::None:
      break;
  }
  return run(QuadraticLoss(params.loss_scale));
}

template <typename Visit>
void Registration::for_each_pair(const SE2& pose, Visit&& visit) const noexcept {
  const Lanes c = Lanes{} + std::cos(pose.yaw);
  const Lanes s = Lanes{} + std::sin(pose.yaw);
  const Lanes x = Lanes{} + pose.x;
  const Lanes y = Lanes{} + pose.y;
  for (std::uint32_t k = 0; k < correspondence_count_; k += kLanes) {
    const TermPair& t = terms_[k / kLanes];
    visit(point_to_target(c, s, x, y, load_lanes(t.px), load_lanes(t.py), load_lanes(t.tx), load_lanes(t.ty),
                          load_lanes(t.o00), load_lanes(t.o01), load_lanes(t.o11)),
          load_lanes(t.weight));
  }
}

template <typename Kernel, bool kSandwich>
double Registration::accumulate(const SE2& pose, const Kernel& kernel, Eigen::Matrix3d& h, Eigen::Vector3d& g,
                                Sandwich* sandwich) const noexcept {
  // Accumulated per lane: the upper triangle of H, then g.
  Lanes h00{}, h01{}, h02{}, h11{}, h12{}, h22{};
  Lanes g0{}, g1{}, g2{};
  Lanes cost{};
  // The sandwich's: the curvature term's upper triangle per lane; the gradient per source
  // point, whose correspondences are contiguous, closed into the scatter when the point changes.
  Lanes c00{}, c01{}, c02{}, c11{}, c12{}, c22{};
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  std::uint32_t current = 0;  // a first point other than 0 closes an empty gradient: no term
  std::uint32_t k = 0;
  for_each_pair(pose, [&](const TermPieces<Lanes>& q, const Lanes& weight) {
    const Lanes w = weight * kernel.weight(q.e2);
    cost += weight * kernel.cost(q.e2);
    h00 += w * q.h00;
    h01 += w * q.h01;
    h02 += w * q.h02;
    h11 += w * q.h11;
    h12 += w * q.h12;
    h22 += w * q.h22;
    g0 += w * q.g0;
    g1 += w * q.g1;
    g2 += w * q.g2;
    if constexpr (kSandwich) {
      const Lanes cv = weight * kernel.curvature(q.e2);
      c00 += cv * q.g0 * q.g0;
      c01 += cv * q.g0 * q.g1;
      c02 += cv * q.g0 * q.g2;
      c11 += cv * q.g1 * q.g1;
      c12 += cv * q.g1 * q.g2;
      c22 += cv * q.g2 * q.g2;
      for (std::uint32_t lane = 0; lane < kLanes && k < correspondence_count_; ++lane, ++k) {
        if (source_of_[k] != current) {
          scatter.noalias() += point * point.transpose();
          point.setZero();
          current = source_of_[k];
        }
        point += w[lane] * Eigen::Vector3d{q.g0[lane], q.g1[lane], q.g2[lane]};
      }
    }
  });
  h << lane_sum(h00), lane_sum(h01), lane_sum(h02), lane_sum(h01), lane_sum(h11), lane_sum(h12), lane_sum(h02),
      lane_sum(h12), lane_sum(h22);
  g << lane_sum(g0), lane_sum(g1), lane_sum(g2);
  if constexpr (kSandwich) {
    scatter.noalias() += point * point.transpose();
    sandwich->scatter = scatter;
    sandwich->curvature << lane_sum(c00), lane_sum(c01), lane_sum(c02), lane_sum(c01), lane_sum(c11),
        lane_sum(c12), lane_sum(c02), lane_sum(c12), lane_sum(c22);
  }
  return lane_sum(cost);
}

double Registration::support(const SE2& pose, const RegistrationParams& params) const noexcept {
  switch (params.loss) {
    case Loss::Huber:
      return support_with<HuberLoss>(pose, HuberLoss(params.loss_scale));
    case Loss::Cauchy:
      return support_with<CauchyLoss>(pose, CauchyLoss(params.loss_scale));
    case Loss::None:
      break;
  }
  return support_with<QuadraticLoss>(pose, QuadraticLoss(params.loss_scale));
}

template <typename Kernel>
double Registration::support_with(const SE2& pose, const Kernel& kernel) const noexcept {
  Lanes sum{};
  for_each_pair(pose, [&](const TermPieces<Lanes>& q, const Lanes& weight) { sum += weight * kernel.weight(q.e2); });
  return lane_sum(sum);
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

double Registration::evaluate_total(const SE2& pose, const RegistrationParams& params, const SE2* prior,
                                    Eigen::Matrix3d& h, Eigen::Vector3d& g) const noexcept {
  const double cost = evaluate(pose, params, h, g);
  return cost + add_prior(prior, pose, params, h, g);
}

Eigen::Matrix3d Registration::lever_scaled(const Eigen::Matrix3d& information) noexcept {
  const Eigen::Vector3d s{1.0, 1.0, 1.0 / kPriorLeverArm_m};
  return s.asDiagonal() * information * s.asDiagonal();
}

std::uint32_t Registration::lock_degenerate(const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>& scaled,
                                           double min_information, const SE2& prior, SE2& x) noexcept {
  // In (x, y, L yaw), the eigenvectors' frame.
  Eigen::Vector3d d{x.x - prior.x, x.y - prior.y, kPriorLeverArm_m * wrap_angle(x.yaw - prior.yaw)};
  std::uint32_t locked = 0;
  for (int i = 0; i < 3; ++i) {
    if (scaled.eigenvalues()(i) >= min_information) continue;
    const Eigen::Vector3d v = scaled.eigenvectors().col(i);
    d -= v.dot(d) * v;  // no step along a direction the data do not see
    ++locked;
  }
  if (locked > 0) x = SE2{prior.x + d(0), prior.y + d(1), wrap_angle(prior.yaw + d(2) / kPriorLeverArm_m)};
  return locked;
}

double Registration::solve(SE2& x, const RegistrationParams& params, const SE2* prior,
                           std::uint32_t& iterations) const noexcept {
  const bool lm = params.solver == Solver::LevenbergMarquardt;
  Eigen::Matrix3d h;
  Eigen::Vector3d g;
  double cost = evaluate_total(x, params, prior, h, g);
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
    const double cost_c = evaluate_total(candidate, params, prior, hc, gc);
    const bool small_step = delta.head<2>().norm() < 1e-6 && std::abs(delta(2)) < 1e-7;
    if (cost_c <= cost) {
      const double gain = cost - cost_c;
      x = candidate;
      h = hc;
      g = gc;
      cost = cost_c;
      lambda = std::max(lambda * 0.1, 1e-9);
      if (small_step || gain <= params.function_tolerance * cost) break;
    } else {
      if (!lm || small_step) break;
      lambda *= 10.0;
      if (lambda > 1e8) break;
    }
  }
  return cost;
}

RegistrationOutcome Registration::align(std::span<const SurfacePoint> source, const SE2& guess,
                                        const RegistrationParams& params, const SE2* prior, Guess kind) noexcept {
  RegistrationOutcome out;
  out.pose = guess;
  if (keyframes_ == nullptr || keyframes_->empty() || source.empty()) return out;
  SE2 x = guess;
  SE2 previous = guess;
  double previous_cost = std::numeric_limits<double>::infinity();
  for (std::uint32_t pass = 0; pass < params.max_outer_passes; ++pass) {
    const bool wide = pass == 0 && kind == Guess::Prediction && params.widen_first_pass;
    const double radius = params.association_radius_m * (wide ? 2.0 : 1.0);
    if (associate(source, x, radius, params) < params.min_correspondences) {
      if (pass == 0) return out;  // nothing to register against
      x = previous;  // the last solution lost its support: keep the one before
      break;
    }
    ++out.outer_passes;
    SE2 solved = x;
    const double cost = solve(solved, params, prior, out.iterations);
    // Pass 0 may use the doubled radius (widen_first_pass), so its cost is not compared.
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
  Eigen::Matrix3d h;
  Eigen::Vector3d g;
  Sandwich parts;
  out.cost = evaluate(x, params, h, g, &parts);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(h, Eigen::EigenvaluesOnly);
  out.min_information_eigenvalue = eig.eigenvalues()(0);  // the data's own: degeneracy
  // One decomposition in the lock's units serves both the reported measure and the lock.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> scaled(lever_scaled(h));
  out.min_lock_information = scaled.eigenvalues()(0);
  if (prior != nullptr && params.lock_information > 0.0) {
    out.locked_directions = lock_degenerate(scaled, params.lock_information, *prior, x);
    if (out.locked_directions > 0) {
      out.pose = x;
      out.cost = evaluate(x, params, h, g, &parts);
    }
  }
  // The covariance is the sandwich A^-1 B A^-1: A the cost's true Hessian (the robust loss's
  // curvature included), B the scatter of the gradient summed per source point. It holds
  // whatever the weights and the loss, and a source point matched in several keyframes counts
  // once: its own noise is in all of those residuals. The prior adds its information to both.
  // Where the loss's curvature leaves A not positive definite, the IRLS Hessian stands in.
  const Eigen::Matrix3d data_information = h;
  add_prior(prior, x, params, h, g);  // the data's information at x plus the prior's
  out.information = h;
  const Eigen::Matrix3d prior_information = h - data_information;
  const Eigen::Matrix3d true_hessian = h + parts.curvature;
  const Eigen::LLT<Eigen::Matrix3d> llt(true_hessian);
  const Eigen::Matrix3d a = llt.info() == Eigen::Success ? true_hessian : h;
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(a);
  const Eigen::Matrix3d b = parts.scatter + prior_information;
  out.covariance = lu.isInvertible() ? Eigen::Matrix3d(lu.inverse() * b * lu.inverse().transpose())
                                     : Eigen::Matrix3d(Eigen::Matrix3d::Identity() * 1e6);
  out.converged = x.t().allFinite() && std::isfinite(x.yaw) && out.covariance.allFinite();
  return out;
}

}  // namespace cfear
