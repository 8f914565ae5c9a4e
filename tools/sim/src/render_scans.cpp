#include "cfear/sim/render_scans.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace cfear::sim {

void render_scans(const Sequence& sequence, unsigned jobs,
                  const std::function<void(std::size_t, const datasets::OwnedScan&)>& use,
                  const std::function<void(const WriteProgress&)>& progress) {
  const std::size_t total = sequence.scan_count();
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::condition_variable changed;
  std::size_t done = 0;
  std::exception_ptr error;
  const auto work = [&] {
    try {
      ScanRenderer renderer(sequence.world(), sequence.sensor(), sequence.noise_seed());
      datasets::OwnedScan scan;
      for (std::size_t k = next++; k < total && !stop; k = next++) {
        renderer.render(sequence.trajectory(), sequence.scan_start_ns(k), scan);
        use(k, scan);
        const std::lock_guard lock(mutex);
        ++done;
        changed.notify_one();
      }
    } catch (...) {
      const std::lock_guard lock(mutex);
      if (!error) error = std::current_exception();
      stop = true;
      changed.notify_one();
    }
  };
  std::vector<std::jthread> workers;
  for (unsigned i = 0; i < std::max(1U, jobs); ++i) workers.emplace_back(work);
  for (std::size_t reported = 0; reported < total;) {
    std::unique_lock lock(mutex);
    changed.wait(lock, [&] { return done > reported || error; });
    if (error) break;
    const std::size_t now = done;
    lock.unlock();
    while (reported < now) {
      ++reported;
      if (progress) progress({reported, total});
    }
  }
  workers.clear();  // joins
  if (error) std::rethrow_exception(error);
}

}  // namespace cfear::sim
