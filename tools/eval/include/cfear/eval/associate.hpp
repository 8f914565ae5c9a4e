#pragma once
// Pairing estimated poses with ground truth. With stamps on both sides the ground truth is
// interpolated at every estimate's time (linear in position, slerp in rotation); without stamps
// the files must have one pose per frame each.
#include <cstddef>
#include <cstdint>
#include <optional>

#include "cfear/eval/pose_io.hpp"

namespace cfear::eval {

// Stamps this close are the same instant: the datasets' ground truth has µs stamps and an
// estimate's mid-sweep stamp (ns) differs from them by up to 1 µs of rounding.
inline constexpr std::int64_t kStampRoundingNs = 1'000;

// The pose at `stamp_ns`: the pose whose stamp is within kStampRoundingNs of it (the nearest),
// else interpolated between the bracketing poses; nullopt outside the trajectory's time span or
// across a gap longer than max_gap_ns. Needs stamps.
std::optional<Eigen::Isometry3d> interpolate(const Trajectory& trajectory, std::int64_t stamp_ns,
                                             std::int64_t max_gap_ns);

struct Association {
  Trajectory gt;   // one pose per kept estimate (interpolated when stamped)
  Trajectory est;  // the kept estimates
  std::size_t dropped = 0;  // estimates outside the ground truth's span or in a gap
};

// Throws EvalError when only one side has stamps, or when unstamped counts differ.
Association associate(const Trajectory& gt, const Trajectory& est, std::int64_t max_gap_ns);

}  // namespace cfear::eval
