#pragma once
// The estimator reads no clock; replay hands it this one so Result::timings are filled.
#include <chrono>

#include "cfear/clock.hpp"

namespace cfear::cli {

class SteadyStageClock final : public StageClock {
 public:
  std::int64_t now_ns() const noexcept override {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
};

}  // namespace cfear::cli
