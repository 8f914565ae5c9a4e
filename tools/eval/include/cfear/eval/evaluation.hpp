#pragma once
// One evaluation run over one or more (ground truth, estimate) pairs: association, the KITTI
// metric, RPE and ATE per sequence, and the two KITTI summaries (pooled and per-sequence mean).
#include <cstdint>
#include <string>
#include <vector>

#include "cfear/eval/associate.hpp"
#include "cfear/eval/kitti_metric.hpp"
#include "cfear/eval/trajectory_errors.hpp"

namespace cfear::eval {

struct EvalOptions {
  std::size_t step = 10;                       // KITTI start-frame step
  std::int64_t max_gap_ns = 1'000'000'000;     // no interpolation across longer GT gaps
};

struct SequenceResult {
  std::string name;
  Association pairs;                 // associated poses (what every error below uses)
  double length_m = 0.0;             // ground-truth path length over the associated frames
  double est_length_m = 0.0;         // the estimate's path length over the same frames
  double distance_error_pct = 0.0;   // 100·(est_length_m − length_m)/length_m (NaN when length_m is 0)
  std::vector<SegmentError> segments;
  KittiSummary kitti;
  RelativeError rpe;
  AbsoluteError ate;

  bool has_segments() const noexcept { return !segments.empty(); }
  // "no segment: …" explaining why the KITTI metric is undefined here (empty when it is defined).
  std::string no_segment_message() const;
};

struct EvalReport {
  std::vector<SequenceResult> sequences;
  KittiSummary pooled;             // mean over all segments of all sequences (the devkit's number)
  KittiSummary sequence_mean;      // mean of the per-sequence means (sequences with segments)
  std::size_t sequences_with_segments = 0;
  std::size_t step = 10;
};

SequenceResult evaluate_sequence(std::string name, const Trajectory& gt, const Trajectory& est,
                                 const EvalOptions& options);

EvalReport make_report(std::vector<SequenceResult> sequences, const EvalOptions& options);

// A table for people and a JSON document for scripts.
std::string format_report(const EvalReport& report);
std::string report_json(const EvalReport& report);

}  // namespace cfear::eval
