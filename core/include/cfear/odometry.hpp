#pragma once
// The CFEAR estimator: k-strongest filter -> motion compensation -> oriented surface
// points -> registration against a sliding window of keyframes.
#include <memory>

#include "cfear/clock.hpp"
#include "cfear/config.hpp"
#include "cfear/result.hpp"
#include "cfear/scan.hpp"

namespace cfear {

class Odometry {
 public:
  // Throws std::invalid_argument (message from validate()) on a bad config. Allocates every
  // buffer here. `clock` (optional, not owned, must outlive this) enables StageTimings.
  explicit Odometry(const Config& config, const StageClock* clock = nullptr);
  ~Odometry();
  Odometry(const Odometry&) = delete;
  Odometry& operator=(const Odometry&) = delete;

  // Processes one scan. Never allocates, never throws; bad input gives a Result with a
  // status and a prediction-only pose. The reference stays valid until the next call.
  const Result& process(const PolarScanView& scan) noexcept;

  // Forget keyframes and motion (radar restart, long gap). The pose keeps going from where
  // it was so the published trajectory stays continuous.
  void reset() noexcept;

  const Config& config() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cfear
