#include "cfear/eval/evaluation.hpp"

#include <cstdio>
#include <limits>

namespace cfear::eval {

std::string SequenceResult::no_segment_message() const {
  if (has_segments()) return {};
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "no segment: the ground truth of %s is %.1f m long over %zu frames; the KITTI metric "
                "needs a path longer than %.0f m (start frame + shortest segment)",
                name.c_str(), length_m, pairs.gt.size(), kKittiLengths.front());
  return buffer;
}

SequenceResult evaluate_sequence(std::string name, const Trajectory& gt, const Trajectory& est,
                                 const EvalOptions& options) {
  SequenceResult result;
  result.name = std::move(name);
  result.pairs = associate(gt, est, options.max_gap_ns);
  const auto& g = result.pairs.gt.poses;
  const auto& e = result.pairs.est.poses;
  const auto distances = path_distances(g);
  const auto est_distances = path_distances(e);
  result.length_m = distances.empty() ? 0.0 : distances.back();
  result.est_length_m = est_distances.empty() ? 0.0 : est_distances.back();
  result.distance_error_pct = result.length_m > 0.0
                                  ? 100.0 * (result.est_length_m - result.length_m) / result.length_m
                                  : std::numeric_limits<double>::quiet_NaN();
  result.segments = kitti_segments(g, e, options.step);
  result.kitti = summarize(result.segments);
  result.rpe = relative_pose_error(g, e);
  result.ate = absolute_trajectory_error(g, e);
  return result;
}

EvalReport make_report(std::vector<SequenceResult> sequences, const EvalOptions& options) {
  EvalReport report;
  report.step = options.step;
  std::vector<SegmentError> all;
  double t = 0.0;
  double r = 0.0;
  for (const auto& s : sequences) {
    all.insert(all.end(), s.segments.begin(), s.segments.end());
    if (!s.has_segments()) continue;
    ++report.sequences_with_segments;
    t += s.kitti.translation_pct;
    r += s.kitti.rotation_deg_per_100m;
  }
  report.pooled = summarize(all);
  if (report.sequences_with_segments > 0) {
    const auto n = static_cast<double>(report.sequences_with_segments);
    report.sequence_mean = {all.size(), t / n, r / n};
  }
  report.sequences = std::move(sequences);
  return report;
}

}  // namespace cfear::eval
