#include "cfear/eval/associate.hpp"

#include <algorithm>

namespace cfear::eval {

std::optional<Eigen::Isometry3d> interpolate(const Trajectory& trajectory, std::int64_t stamp_ns,
                                             std::int64_t max_gap_ns) {
  const auto& stamps = trajectory.stamp_ns;
  if (stamps.empty() || stamps.size() != trajectory.poses.size()) return std::nullopt;
  const auto upper = std::lower_bound(stamps.begin(), stamps.end(), stamp_ns);
  const auto j = static_cast<std::size_t>(upper - stamps.begin());  // first stamp >= stamp_ns
  const bool after = j < stamps.size() && stamps[j] - stamp_ns <= kStampRoundingNs;
  const bool before = j > 0 && stamp_ns - stamps[j - 1] <= kStampRoundingNs;
  if (after || before) {
    const bool take_after = after && (!before || stamps[j] - stamp_ns <= stamp_ns - stamps[j - 1]);
    return trajectory.poses[take_after ? j : j - 1];
  }
  if (j == 0 || j == stamps.size()) return std::nullopt;  // outside the time span
  const std::size_t i = j - 1;                            // stamps[i] < stamp_ns < stamps[j]
  if (stamps[j] - stamps[i] > max_gap_ns) return std::nullopt;
  const double f = static_cast<double>(stamp_ns - stamps[i]) / static_cast<double>(stamps[j] - stamps[i]);
  const Eigen::Isometry3d& a = trajectory.poses[i];
  const Eigen::Isometry3d& b = trajectory.poses[j];
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond(a.linear()).slerp(f, Eigen::Quaterniond(b.linear())).toRotationMatrix();
  pose.translation() = (1.0 - f) * a.translation() + f * b.translation();
  return pose;
}

Association associate(const Trajectory& gt, const Trajectory& est, std::int64_t max_gap_ns) {
  Association out;
  if (!gt.has_stamps() && !est.has_stamps()) {
    if (gt.size() != est.size())
      throw EvalError("ground truth has " + std::to_string(gt.size()) + " poses and the estimate " +
                      std::to_string(est.size()) +
                      ", and neither has timestamps: give --gt-times/--est-times or equal counts");
    out.gt = gt;
    out.est = est;
    return out;
  }
  if (!gt.has_stamps() || !est.has_stamps())
    throw EvalError(std::string("the ") + (gt.has_stamps() ? "estimate" : "ground truth") +
                    " has no timestamps but the other has: give a times file for it "
                    "(--gt-times/--est-times) to associate by time");
  for (std::size_t k = 0; k < est.size(); ++k) {
    const auto g = interpolate(gt, est.stamp_ns[k], max_gap_ns);
    if (!g) {
      ++out.dropped;
      continue;
    }
    out.gt.stamp_ns.push_back(est.stamp_ns[k]);
    out.gt.poses.push_back(*g);
    out.est.stamp_ns.push_back(est.stamp_ns[k]);
    out.est.poses.push_back(est.poses[k]);
  }
  if (out.est.size() < 2)
    throw EvalError("fewer than 2 estimates fall inside the ground truth's time span (" +
                    std::to_string(out.dropped) + " dropped): do the stamps use the same clock?");
  return out;
}

}  // namespace cfear::eval
