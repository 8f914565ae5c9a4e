// Registration recovers a known SE(2) motion (P2L, P2P, P2D), and the robust losses keep
// the estimate with 30 % injected outliers.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/LU>

#include "cfear/config.hpp"
#include "cfear/keyframes.hpp"
#include "cfear/registration.hpp"
#include "cfear/registration_policies.hpp"
#include "scene.hpp"
#include "synthetic_world.hpp"

using namespace cfear;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::vector<SurfacePoint> surface_points_of(const std::vector<Point2>& pts, const SurfaceParams& params) {
  SurfacePointExtractor ex(static_cast<std::uint32_t>(pts.size()), 4096);
  std::vector<SurfacePoint> out(4096);
  const auto n = ex.run(pts, params, 60.0, out);
  out.resize(n);
  return out;
}

// The target's surface points seen from `motion`: identical surfaces in another frame.
std::vector<SurfacePoint> moved(const std::vector<SurfacePoint>& target, const SE2& motion) {
  const SE2 inv = motion.inverse();
  const Eigen::Matrix2d r = inv.R();
  std::vector<SurfacePoint> out = target;
  for (auto& s : out) {
    s.mean = inv * s.mean;
    s.normal = r * s.normal;
    s.covariance = r * s.covariance * r.transpose();
  }
  return out;
}

struct Setup {
  KeyframeWindow keyframes{1, 4096};
  Registration reg{4096, 1, 4096};
};

RegistrationOutcome register_once(Setup& s, const std::vector<SurfacePoint>& target,
                                  const std::vector<SurfacePoint>& source, const SE2& guess,
                                  const RegistrationParams& params) {
  s.keyframes.clear();
  s.keyframes.add(SE2{}, target);
  s.reg.set_target(s.keyframes, params);
  return s.reg.align(source, guess, params);
}

// Walls and poles seen from the origin (the target) and the same surface points moved by a
// known motion (the source): what the solver must recover exactly.
struct KnownMotion {
  SE2 truth{1.3, -0.4, 3.0 * kDeg};
  std::vector<SurfacePoint> target;
  std::vector<SurfacePoint> source;
};
KnownMotion known_motion() {
  KnownMotion k;
  k.target = surface_points_of(test::in_frame(test::walls_and_poles(), SE2{}), SurfaceParams{});
  k.source = moved(k.target, k.truth);
  return k;
}

}  // namespace

TEST_CASE("registration recovers a known motion with each cost", "[registration]") {
  const auto [truth, target, source] = known_motion();
  REQUIRE(target.size() > 50);
  for (const Cost cost : {Cost::P2L, Cost::P2P, Cost::P2D, Cost::Hybrid}) {
    for (const Solver solver : {Solver::LevenbergMarquardt, Solver::GaussNewton}) {
      INFO("cost " << static_cast<int>(cost) << " solver " << static_cast<int>(solver));
      RegistrationParams rp;
      rp.cost = cost;
      rp.solver = solver;
      rp.loss_scale = 0.1;  // in metres, as the published presets use it (the default's is in P2D units)
      Setup s;
      const auto out = register_once(s, target, source, SE2{}, rp);  // guess: no motion
      REQUIRE(out.converged);
      CHECK(std::abs(out.pose.x - truth.x) < 0.01);
      CHECK(std::abs(out.pose.y - truth.y) < 0.01);
      CHECK(std::abs(out.pose.yaw - truth.yaw) < 0.05 * kDeg);
      CHECK(out.correspondences > 50);
      CHECK(out.min_information_eigenvalue > 0.0);
      CHECK(out.outer_passes >= rp.min_outer_passes);
      CHECK(out.outer_passes <= rp.max_outer_passes);
    }
  }
}

TEST_CASE("a widened first pass captures a prediction from twice the radius; unwidened, and from a near solution, only within it", "[registration]") {
  const auto [truth, target, source] = known_motion();
  RegistrationParams rp;
  rp.cost = Cost::P2P;
  rp.association_radius_m = 1.0;
  rp.widen_first_pass = true;  // the published presets'; cfeard's is not widened
  Setup s;
  s.keyframes.add(SE2{}, target);
  s.reg.set_target(s.keyframes, rp);
  // Near the solution (a refinement after the points moved by centimetres) both agree.
  const SE2 near = truth * SE2{0.03, -0.02, 0.1 * kDeg};
  const auto from_prediction = s.reg.align(source, near, rp, nullptr, Registration::Guess::Prediction);
  const auto from_solution = s.reg.align(source, near, rp, nullptr, Registration::Guess::NearSolution);
  REQUIRE(from_prediction.converged);
  REQUIRE(from_solution.converged);
  CHECK(std::abs(from_solution.pose.x - truth.x) < 0.01);
  CHECK(std::abs(from_solution.pose.y - truth.y) < 0.01);
  CHECK(std::abs(from_solution.pose.x - from_prediction.pose.x) < 1e-3);
  // 1.6 radii off: only the prediction's first pass, at twice the radius, reaches the partners.
  const SE2 far = truth * SE2{1.6 * rp.association_radius_m, 0.0, 0.0};
  const auto wide = s.reg.align(source, far, rp, nullptr, Registration::Guess::Prediction);
  const auto narrow = s.reg.align(source, far, rp, nullptr, Registration::Guess::NearSolution);
  INFO("radius " << rp.association_radius_m << ": wide x " << wide.pose.x << ", narrow x " << narrow.pose.x);
  REQUIRE(wide.converged);
  CHECK(std::abs(wide.pose.x - truth.x) < 0.01);
  CHECK_FALSE((narrow.converged && std::abs(narrow.pose.x - truth.x) < 0.1));
  // Not widened, a prediction is treated as a near solution is: it stays out of reach.
  RegistrationParams unwidened = rp;
  unwidened.widen_first_pass = false;
  const auto plain = s.reg.align(source, far, unwidened, nullptr, Registration::Guess::Prediction);
  INFO("not widened: x " << plain.pose.x);
  CHECK_FALSE((plain.converged && std::abs(plain.pose.x - truth.x) < 0.1));
  CHECK(plain.pose.x == Approx(narrow.pose.x).margin(1e-9));
}

TEST_CASE("the function tolerance ends the inner iterations: a loose one stops sooner, a tight one is no less accurate", "[registration]") {
  const KnownMotion k = known_motion();  // named, not unpacked: the lambda below uses it
  auto run = [&](double tolerance) {
    RegistrationParams rp;
    rp.cost = Cost::P2P;
    rp.function_tolerance = tolerance;
    Setup s;
    return register_once(s, k.target, k.source, SE2{}, rp);
  };
  const SE2& truth = k.truth;
  const auto loose = run(0.5);
  const auto tight = run(1.0e-12);
  REQUIRE(loose.converged);
  REQUIRE(tight.converged);
  CHECK(loose.iterations < tight.iterations);
  CHECK(std::hypot(tight.pose.x - truth.x, tight.pose.y - truth.y) <=
        std::hypot(loose.pose.x - truth.x, loose.pose.y - truth.y) + 1e-9);
}

TEST_CASE("registration between independently extracted scans (P2L)", "[registration]") {
  // Both scans see the same walls but their grids fall differently on them.
  const auto world = test::walls_and_poles();
  SurfaceParams sp;
  const SE2 truth{0.9, 0.35, -2.0 * kDeg};
  const auto target = surface_points_of(test::in_frame(world, SE2{}), sp);
  const auto source = surface_points_of(test::in_frame(world, truth), sp);
  RegistrationParams rp;
  rp.cost = Cost::P2L;
  rp.association_radius_m = 2.0;
  Setup s;
  const auto out = register_once(s, target, source, SE2{}, rp);
  REQUIRE(out.converged);
  CHECK(std::abs(out.pose.x - truth.x) < 0.01);
  CHECK(std::abs(out.pose.y - truth.y) < 0.01);
  CHECK(std::abs(out.pose.yaw - truth.yaw) < 0.05 * kDeg);
}

TEST_CASE("robust losses keep the estimate with 30 % outliers", "[registration]") {
  const auto world = test::walls_and_poles();
  SurfaceParams sp;
  const auto target = surface_points_of(test::in_frame(world, SE2{}), sp);
  const SE2 truth{1.0, 0.5, 2.0 * kDeg};
  auto source = moved(target, truth);
  // Replace 30 % of the source points by false surfaces displaced 0.4-1.2 m along their
  // normal, all to the same side: a consistent pull that a quadratic loss follows.
  synth::Rng rng(11);
  const std::size_t outliers = source.size() * 3 / 10;
  for (std::size_t i = 0; i < outliers; ++i) {
    auto& s = source[i * source.size() / outliers];
    s.mean += rng.uniform(0.4, 1.2) * s.normal;
  }
  const auto error_with = [&](Loss loss, double scale) {
    RegistrationParams rp;
    rp.loss = loss;
    rp.loss_scale = scale;
    Setup s;
    const auto out = register_once(s, target, source, SE2{}, rp);
    REQUIRE(out.converged);
    return std::hypot(out.pose.x - truth.x, out.pose.y - truth.y) + 10.0 * std::abs(out.pose.yaw - truth.yaw);
  };
  const double none = error_with(Loss::None, 0.1);
  const double huber = error_with(Loss::Huber, 0.1);
  const double cauchy = error_with(Loss::Cauchy, 0.1);
  INFO("none " << none << " huber " << huber << " cauchy " << cauchy);
  CHECK(none > 0.1);    // the outliers do pull a non-robust estimate away
  CHECK(huber < 0.5 * none);
  CHECK(cauchy < 0.02);
}

TEST_CASE("in a corridor the prior holds the unconstrained direction at the prediction", "[registration]") {
  // Two straight walls: y and yaw are observed, x is not. The source is displaced by `truth`;
  // the prediction is right in y and yaw but 0.7 m off in x (what a constant-velocity model
  // gives), and the guess is off in y and yaw too.
  const auto world = test::corridor();
  SurfaceParams sp;
  const auto target = surface_points_of(test::in_frame(world, SE2{}), sp);
  REQUIRE(target.size() > 50);
  const SE2 truth{3.0, 0.3, 1.5 * kDeg};
  const auto source = moved(target, truth);
  const SE2 prediction{3.7, 0.3, 1.5 * kDeg};
  const SE2 guess{3.7, 0.0, 0.0};
  Setup s;
  s.keyframes.add(SE2{}, target);
  {
    // P2D is not degenerate here: the source is the target moved by exactly one cell (3 m),
    // so its along-wall term finds the sensor-fixed cell means one cell on, an alias no
    // information measure can tell from motion. (The drive down a featureless corridor in
    // test_odometry shows what the default's prior and lock make of a real corridor.)
    RegistrationParams p2d;
    p2d.cost = Cost::P2D;
    s.reg.set_target(s.keyframes, p2d);
    const auto snapped = s.reg.align(source, guess, p2d, &prediction);
    REQUIRE(snapped.converged);
    CHECK(std::abs(snapped.pose.x - prediction.x) > 0.1);
    CHECK(snapped.locked_directions == 0);
  }
  const Cost cost = GENERATE(Cost::P2L, Cost::Hybrid);
  INFO("cost " << static_cast<int>(cost));
  RegistrationParams rp;
  rp.cost = cost;
  rp.prior_weight = 1.0;  // in these costs' units (a P2L residual is in metres)
  rp.lock_information = 2.0;
  s.reg.set_target(s.keyframes, rp);
  const auto with = s.reg.align(source, guess, rp, &prediction);
  CHECK(with.locked_directions == 1);
  REQUIRE(with.converged);
  CHECK(std::abs(with.pose.y - truth.y) < 0.01);  // the walls still decide what they can
  CHECK(std::abs(with.pose.yaw - truth.yaw) < 0.05 * kDeg);
  CHECK(std::abs(with.pose.x - prediction.x) < 0.01);  // along the track: the prediction
  // The data alone know nothing along x: degeneracy is reported from the data's information,
  // while the information with the prior stays invertible and says x is the uncertain axis
  // (the covariance is its inverse scaled by the residuals, which are zero here).
  CHECK(with.min_information_eigenvalue < 1e-3 * with.information(1, 1));
  CHECK(with.min_lock_information < 1e-3 * rp.lock_information);  // the lock's units: the same verdict
  const Eigen::Matrix3d spread = with.information.inverse();
  CHECK(spread(0, 0) > 30.0 * spread(1, 1));
  // From a guess that is off in x as well, the prior still brings x to the prediction;
  // without it x stays wherever the solver started (the guess), 1.7 m from the prediction.
  const SE2 guess_off_x{2.0, 0.0, 0.0};
  const auto pulled = s.reg.align(source, guess_off_x, rp, &prediction);
  REQUIRE(pulled.converged);
  CHECK(std::abs(pulled.pose.x - prediction.x) < 0.01);
  RegistrationParams off = rp;
  off.prior_weight = 0.0;
  off.lock_information = 0.0;
  const auto free = s.reg.align(source, guess_off_x, off, &prediction);
  REQUIRE(free.converged);
  CHECK(std::abs(free.pose.x - prediction.x) > 1.0);
  CHECK(std::abs(free.pose.y - truth.y) < 0.01);
}

TEST_CASE("the prior barely moves a well-constrained registration", "[registration]") {
  const auto [truth, target, source] = known_motion();
  const SE2 prediction{1.6, -0.2, 2.0 * kDeg};  // a poor prediction: 0.36 m and 1 deg off
  RegistrationParams rp;
  Setup s;
  s.keyframes.add(SE2{}, target);
  s.reg.set_target(s.keyframes, rp);
  const auto out = s.reg.align(source, SE2{}, rp, &prediction);
  REQUIRE(out.converged);
  CHECK(out.min_lock_information > rp.lock_information);  // a velocity from it is trusted
  CHECK(std::abs(out.pose.x - truth.x) < 0.01);
  CHECK(std::abs(out.pose.y - truth.y) < 0.01);
  CHECK(std::abs(out.pose.yaw - truth.yaw) < 0.05 * kDeg);
}

TEST_CASE("registration fails cleanly without support", "[registration]") {
  Setup s;
  RegistrationParams rp;
  std::vector<SurfacePoint> few(3);
  for (std::size_t i = 0; i < few.size(); ++i) few[i].mean = Eigen::Vector2d(10.0 * static_cast<double>(i), 5.0);
  const auto out = register_once(s, few, few, SE2{}, rp);
  CHECK_FALSE(out.converged);  // 3 < min_correspondences
  Registration lonely(16, 1, 16);
  CHECK_FALSE(lonely.align(few, SE2{}, rp).converged);  // no target at all
}

TEST_CASE("association honours radius and normal agreement, per keyframe", "[registration]") {
  KeyframeWindow kf(2, 8);
  SurfacePoint a;
  a.mean = {10.0, 0.0};
  a.normal = {-1.0, 0.0};
  a.count = 10;
  a.planarity = 3.0;
  kf.add(SE2{}, std::vector<SurfacePoint>{a});
  kf.add(SE2{0.5, 0.0, 0.0}, std::vector<SurfacePoint>{a});  // same surface, second keyframe
  RegistrationParams rp;
  Registration reg(8, 2, 8);
  reg.set_target(kf, rp);
  SurfacePoint src = a;
  src.mean = {10.5, 1.0};
  CHECK(reg.associate(std::vector<SurfacePoint>{src}, SE2{}, 2.0, rp) == 2);  // one per keyframe
  CHECK(reg.associate(std::vector<SurfacePoint>{src}, SE2{}, 0.9, rp) == 0);  // a: 1.1 m, b: 1.0 m away
  src.normal = Eigen::Vector2d(-std::cos(40.0 * kDeg), std::sin(40.0 * kDeg));
  CHECK(reg.associate(std::vector<SurfacePoint>{src}, SE2{}, 2.0, rp) == 0);  // 40 deg > 30 deg
  src.normal = Eigen::Vector2d(-std::cos(20.0 * kDeg), std::sin(20.0 * kDeg));
  REQUIRE(reg.associate(std::vector<SurfacePoint>{src}, SE2{}, 2.0, rp) == 2);
  CHECK(reg.similarity_weight(0) == Approx(std::cos(20.0 * kDeg)));
  // A window changed since set_target() is not read half-updated: no partners until it is
  // set again.
  kf.add(SE2{}, std::vector<SurfacePoint>{a});
  CHECK(reg.associate(std::vector<SurfacePoint>{src}, SE2{}, 2.0, rp) == 0);
  reg.set_target(kf, rp);
  CHECK(reg.associate(std::vector<SurfacePoint>{src}, SE2{}, 2.0, rp) > 0);
}

TEST_CASE("similarity weights and robust loss policies", "[registration]") {
  CHECK(similarity(4.0, 4.0) == 1.0);
  CHECK(similarity(2.0, 6.0) == Approx(0.5));
  CHECK(correspondence_weight(Weighting::Uniform, 1, 100, 1, 9, 0.9) == 1.0);
  CHECK(correspondence_weight(Weighting::Similarity, 2, 6, 3, 3, 0.9) == Approx(0.45));
  CHECK(robust_weight(Loss::Huber, 0.1, 0.05) == 1.0);
  CHECK(robust_weight(Loss::Huber, 0.1, 1.0) == Approx(0.1));
  CHECK(robust_cost(Loss::Huber, 0.1, 1.0) == Approx(0.095));
  CHECK(robust_weight(Loss::Cauchy, 0.1, 0.1) == Approx(0.5));
  CHECK(robust_cost(Loss::None, 0.1, 2.0) == Approx(2.0));
  // The Cauchy cost's inline logarithm agrees with libm's over the whole range of residuals.
  const CauchyLoss cauchy(0.1);
  double worst = 0.0;
  for (double u = 1e-12; u < 1e9; u *= 1.37) {
    const double exact = 0.005 * std::log1p(u);
    worst = std::max(worst, std::abs(cauchy.cost(u * 0.01) - exact) / exact);
  }
  CHECK(worst < 1e-9);
  CHECK(log_at_least_one(1.0) == 0.0);
  CHECK(log_at_least_one(std::exp(1.0)) == Approx(1.0).epsilon(1e-12));
  // The table logarithm, scalar and two-lane, against libm's from 1 to 1e300, across every
  // table cell and both sides of each cell's edges.
  double worst_log = 0.0;
  double worst_lanes = 0.0;
  for (double x = 1.0 + 1e-15; x < 1e300; x *= 1.0 + 1.0 / 311.0) {
    const double exact = std::log(x);
    worst_log = std::max(worst_log, std::abs(log_at_least_one(x) - exact) / exact);
    const Lanes two = log_at_least_one(Lanes{x, 2.0 * x});
    worst_lanes = std::max(worst_lanes, std::abs(two[0] - log_at_least_one(x)));
    worst_lanes = std::max(worst_lanes, std::abs(two[1] - log_at_least_one(2.0 * x)));
  }
  CHECK(worst_log < 1e-11);
  CHECK(worst_lanes < 1e-15);  // the same steps (an FMA may differ in the last bit)
}

TEST_CASE("the loss policies give the same on two lanes as on one", "[registration]") {
  const HuberLoss huber(0.1);
  const CauchyLoss cauchy(0.316);
  const QuadraticLoss quadratic(1.0);
  for (const double a : {0.0, 1e-9, 0.004, 0.01, 0.5, 30.0, 1e8}) {
    const Lanes e2{a, 2.0 * a + 1e-3};
    for (int lane = 0; lane < 2; ++lane) {
      const double x = e2[lane];
      INFO("e2 " << x);
      CHECK(huber.weight(e2)[lane] == Approx(huber.weight(x)).epsilon(1e-14));
      CHECK(huber.cost(e2)[lane] == Approx(huber.cost(x)).epsilon(1e-14));
      CHECK(cauchy.weight(e2)[lane] == Approx(cauchy.weight(x)).epsilon(1e-14));
      CHECK(cauchy.cost(e2)[lane] == Approx(cauchy.cost(x)).epsilon(1e-14));
      CHECK(quadratic.weight(e2)[lane] == 1.0);
      CHECK(quadratic.cost(e2)[lane] == 0.5 * x);
    }
  }
  CHECK(huber.weight(0.04) == Approx(0.5));  // e = 0.2 = 2 delta
  CHECK(huber.cost(0.04) == Approx(0.1 * (0.2 - 0.05)));
}

TEST_CASE("one residual serves every cost: e^2, gradient and Hessian match their definitions", "[registration]") {
  const Eigen::Vector2d p(7.0, -3.0);
  SurfacePoint t;
  t.mean = Eigen::Vector2d(6.0, 2.0);
  t.normal = Eigen::Vector2d(0.6, -0.8);
  t.covariance << 0.5, 0.1, 0.1, 0.3;  // lambda_max / lambda_min = 2.1: a blob
  const double reg = 0.1;
  const auto d_of = [&](const Eigen::Vector3d& x) { return Eigen::Vector2d(rotation(x(2)) * p + x.head<2>() - t.mean); };
  const Eigen::Vector3d x0(0.3, -0.2, 0.4);
  const Eigen::Vector2d d0 = d_of(x0);
  for (const Cost cost : {Cost::P2L, Cost::P2P, Cost::P2D, Cost::Hybrid}) {
    INFO("cost " << static_cast<int>(cost));
    const Eigen::Matrix2d omega = target_information(cost, t, reg, 10.0);
    CHECK((omega - omega.transpose()).norm() < 1e-12);
    const auto pieces = [&](const Eigen::Vector3d& x) {
      return point_to_target(std::cos(x(2)), std::sin(x(2)), x(0), x(1), p.x(), p.y(), t.mean.x(), t.mean.y(),
                             omega(0, 0), omega(0, 1), omega(1, 1));
    };
    const TermPieces q = pieces(x0);
    // e^2 is the cost's own distance.
    switch (cost) {
      case Cost::P2L:
        CHECK(q.e2 == Approx(std::pow(t.normal.dot(d0), 2)));
        break;
      case Cost::P2P:
        CHECK(q.e2 == Approx(d0.squaredNorm()));
        break;
      case Cost::P2D:
        CHECK(q.e2 == Approx(d0.dot((reg * Eigen::Matrix2d::Identity() + t.covariance).inverse() * d0)));
        break;
      case Cost::Hybrid:  // a blob: P2D
        CHECK(q.e2 == Approx(d0.dot((reg * Eigen::Matrix2d::Identity() + t.covariance).inverse() * d0)));
        break;
    }
    // g = d(e^2 / 2)/dx and H = J^T Omega J with J = dd/dx, by finite differences.
    Eigen::Matrix<double, 2, 3> j;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d dx = Eigen::Vector3d::Zero();
      dx(k) = 1e-6;
      const double ge = (pieces(x0 + dx).e2 - pieces(x0 - dx).e2) / (4e-6);
      const double g_analytic = k == 0 ? q.g0 : (k == 1 ? q.g1 : q.g2);
      CHECK(g_analytic == Approx(ge).epsilon(1e-6));
      j.col(k) = (d_of(x0 + dx) - d_of(x0 - dx)) / 2e-6;
    }
    const Eigen::Matrix3d h = j.transpose() * omega * j;
    CHECK(q.h00 == Approx(h(0, 0)).margin(1e-6));
    CHECK(q.h01 == Approx(h(0, 1)).margin(1e-6));
    CHECK(q.h02 == Approx(h(0, 2)).margin(1e-6));
    CHECK(q.h11 == Approx(h(1, 1)).margin(1e-6));
    CHECK(q.h12 == Approx(h(1, 2)).margin(1e-6));
    CHECK(q.h22 == Approx(h(2, 2)).margin(1e-6));
  }
  // A line-like target under the hybrid cost measures only its normal distance.
  t.covariance << 2.0, 0.0, 0.0, 0.01;
  const Eigen::Matrix2d line = target_information(Cost::Hybrid, t, reg, 10.0);
  CHECK(line(0, 0) == Approx(0.0).margin(1e-12));
  CHECK(line(1, 1) == Approx(1.0 / (reg + 0.01)));
}

TEST_CASE("with no velocity known, the start search finds a motion of metres that no-motion misses", "[registration]") {
  // The first registration after a start at 37 m/s (or a gap): 9.3 m since the keyframe, further than the
  // first pass's doubled association radius reaches from "no motion".
  // A road lined with posts at irregular spacing (no walls): every post is a local minimum.
  std::vector<Eigen::Vector2d> world;
  std::uint32_t lcg = 12345;
  const auto uniform = [&] { return (lcg = lcg * 1664525U + 1013904223U) / 4294967296.0; };
  for (double x = -60.0; x < 80.0; x += 4.0 + 6.0 * uniform()) {
    const Eigen::Vector2d c(x, (uniform() < 0.5 ? -1.0 : 1.0) * (6.0 + 4.0 * uniform()));
    for (int i = 0; i < 16; ++i) {
      const double a = 2.0 * std::numbers::pi * i / 16.0;
      world.push_back(c + 0.4 * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
  }
  SurfaceParams sp;
  const auto target = surface_points_of(test::in_frame(world, SE2{}), sp);
  const SE2 truth{9.3, 0.2, 1.0 * kDeg};
  const auto source = moved(target, truth);
  RegistrationParams rp;  // the default estimator's
  Setup s;
  const auto plain = register_once(s, target, source, SE2{}, rp);
  INFO("from no motion: " << plain.pose.x << ", " << plain.pose.y);
  CHECK(std::abs(plain.pose.x - truth.x) > 0.5);  // the failure the search exists for
  const auto found = s.reg.align_from_start(source, SE2{}, rp);
  REQUIRE(found.converged);
  CHECK(std::abs(found.pose.x - truth.x) < 0.01);
  CHECK(std::abs(found.pose.y - truth.y) < 0.01);
  CHECK(std::abs(found.pose.yaw - truth.yaw) < 0.05 * kDeg);
  // Standing still is found as standing still, not as one of the offsets.
  const auto still = s.reg.align_from_start(target, SE2{}, rp);
  REQUIRE(still.converged);
  CHECK(still.pose.t().norm() < 0.01);
}

TEST_CASE("the start search judges each start with the source points its motion implies", "[registration]") {
  // The source reads right only when prepared for the motion of the 5 m start; prepared for
  // any other start it carries a bend along its bearings (as a wrong Doppler correction
  // leaves one), 0.4 m at the front and back. Every start is still tried, in order, and the
  // winner's offset is reported.
  const std::vector<SurfacePoint> target = known_motion().target;
  const SE2 truth{5.3, 0.2, 1.0 * kDeg};
  const auto source = moved(target, truth);
  std::vector<SurfacePoint> bent = source;
  for (auto& s : bent) {
    const double range = s.mean.norm();
    if (range > 0.0) s.mean += 0.4 * (s.mean.x() / range) * (s.mean / range);
  }
  RegistrationParams rp;
  Setup s;
  s.keyframes.add(SE2{}, target);
  s.reg.set_target(s.keyframes, rp);
  std::vector<double> asked;
  const auto found = s.reg.align_from_start(SE2{}, rp, [&](double dx) -> std::span<const SurfacePoint> {
    asked.push_back(dx);
    return dx == 5.0 ? std::span<const SurfacePoint>(source) : std::span<const SurfacePoint>(bent);
  });
  REQUIRE(asked.size() == std::size(Registration::kStartOffsets_m));
  CHECK(std::equal(asked.begin(), asked.end(), std::begin(Registration::kStartOffsets_m)));
  REQUIRE(found.converged);
  CHECK(found.start_offset_m == 5.0);
  CHECK(std::abs(found.pose.x - truth.x) < 0.01);
  CHECK(std::abs(found.pose.y - truth.y) < 0.01);
  // With the bent points at every start the search still converges, but not as well.
  const auto fixed = s.reg.align_from_start(bent, SE2{}, rp);
  REQUIRE(fixed.converged);
  CHECK((fixed.pose.t() - truth.t()).norm() > (found.pose.t() - truth.t()).norm());
}

// The reported covariance is what a CAN consumer fuses: it must match how far the estimate
// actually scatters. Noise on the source's surface points, many draws, with each loss (a
// robust one's residuals are mostly beyond its scale here); the same keyframe once, and as four
// copies (a source point then matches four times, with one noise: one measurement, not four).
namespace {
struct Scatter {
  Eigen::Vector3d observed;  // standard deviation of the estimate over the draws
  Eigen::Vector3d reported;  // root of the mean reported variance
};
Scatter scatter_of(const KnownMotion& k, Loss loss, std::uint32_t copies) {
  RegistrationParams params = preset("cfeard")->registration;
  params.prior_weight = 0.0;  // the data's own covariance
  params.loss = loss;
  KeyframeWindow keyframes(copies, 4096);
  Registration reg(4096, copies, 4096);
  for (std::uint32_t c = 0; c < copies; ++c) keyframes.add(SE2{}, k.target);
  reg.set_target(keyframes, params);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  constexpr int kDraws = 200;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero(), variance = Eigen::Vector3d::Zero();
  for (int d = 0; d < kDraws; ++d) {
    std::vector<SurfacePoint> source = k.source;
    for (auto& s : source) s.mean += Eigen::Vector2d(noise(rng), noise(rng));
    const RegistrationOutcome out = reg.align(source, k.truth, params);
    if (!out.converged) return {};
    const Eigen::Vector3d e(out.pose.x - k.truth.x, out.pose.y - k.truth.y, out.pose.yaw - k.truth.yaw);
    sum += e;
    sum2 += e.cwiseProduct(e);
    variance += out.covariance.diagonal();
  }
  const Eigen::Vector3d mean = sum / kDraws;
  return {(sum2 / kDraws - mean.cwiseProduct(mean)).cwiseSqrt(), (variance / kDraws).cwiseSqrt()};
}
}  // namespace

TEST_CASE("the reported covariance matches the scatter of the estimate with each loss and four keyframe copies", "[registration]") {
  const KnownMotion k = known_motion();
  for (const Loss loss : {Loss::None, Loss::Huber, Loss::Cauchy}) {
    for (const std::uint32_t copies : {1U, 4U}) {
      const Scatter s = scatter_of(k, loss, copies);
      for (int i = 0; i < 3; ++i) {
        INFO("loss " << static_cast<int>(loss) << ", keyframe copies " << copies << ", axis " << i << ": observed "
                     << s.observed(i) << ", reported " << s.reported(i));
        CHECK(s.reported(i) > 0.75 * s.observed(i));
        CHECK(s.reported(i) < 1.33 * s.observed(i));
      }
    }
  }
}
