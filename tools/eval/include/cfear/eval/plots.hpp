#pragma once
// The plots of `cfear eval --plot DIR`: a top view of every sequence (estimate vs ground truth)
// and the KITTI errors against segment length.
#include <filesystem>
#include <string>
#include <vector>

#include "cfear/eval/evaluation.hpp"

namespace cfear::eval {

// Top view, equal aspect, metres. The estimate is anchored at the ground truth's first pose
// (est'_i = G_0 P_0⁻¹ P_i), so the drift shows as it accumulates.
std::string trajectory_svg(const SequenceResult& sequence);

// Translation (%) and rotation (deg/100 m) error per segment length, one line per sequence
// plus the pooled mean. Empty string when no sequence has a segment.
std::string segment_error_svg(const EvalReport& report);

// Writes trajectory_<name>.svg per sequence and segment_errors.svg; returns the files written.
// Throws EvalError when the folder cannot be created or written.
std::vector<std::filesystem::path> write_plots(const EvalReport& report, const std::filesystem::path& dir);

}  // namespace cfear::eval
