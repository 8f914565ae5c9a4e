#pragma once
// The core reads no clock itself. A caller that wants per-stage timings hands the
// estimator a StageClock; without one, Result::timings stays zero.
#include <cstdint>

namespace cfear {

class StageClock {
 public:
  virtual ~StageClock() = default;
  virtual std::int64_t now_ns() const noexcept = 0;
};

}  // namespace cfear
