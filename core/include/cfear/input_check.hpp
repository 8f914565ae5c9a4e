#pragma once
// Checks a PolarScanView against the capacities before any stage touches its data.
#include "cfear/config.hpp"
#include "cfear/result.hpp"
#include "cfear/scan.hpp"

namespace cfear {

// InputError::None when the view can be processed. Timestamps must not decrease within
// the scan (ordering against the previous scan is the estimator's business).
InputError check_scan(const PolarScanView& scan, const Capacity& capacity) noexcept;

}  // namespace cfear
