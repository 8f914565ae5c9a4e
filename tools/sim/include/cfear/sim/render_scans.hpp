#pragma once
// Renders every scan of a sequence on several threads. A scan's bytes depend only on the
// sequence and its index (every azimuth seeds its own random numbers), so the result does not
// depend on the number of threads or on which thread rendered which scan.
#include <cstddef>
#include <functional>

#include "cfear/datasets/radar_source.hpp"
#include "cfear/sim/sequence.hpp"

namespace cfear::sim {

struct WriteProgress {
  std::size_t done = 0;   // scans finished so far
  std::size_t total = 0;
};

// Calls `use(k, scan)` for scan k = 0 … scan_count()-1 on the thread that rendered it (in no
// particular order; `use` must be safe to call for different k at the same time), and
// `progress` on the calling thread, once per finished scan with `done` counting up. The first
// exception thrown by `use` stops the work and is rethrown here.
void render_scans(const Sequence& sequence, unsigned jobs,
                  const std::function<void(std::size_t, const datasets::OwnedScan&)>& use,
                  const std::function<void(const WriteProgress&)>& progress = {});

}  // namespace cfear::sim
