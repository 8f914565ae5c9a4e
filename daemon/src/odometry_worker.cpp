// odometry thread: azimuth ring -> scan assembler -> cfear::Odometry -> result ring.
// Every finished rotation ends in exactly one counter: processed or dropped with a reason.
#include <cmath>
#include <cstdio>

#include "cfear/assembly/reset_rule.hpp"
#include "cfear/assembly/scan_assembler.hpp"
#include "cfear/odometry.hpp"
#include "shared.hpp"

namespace cfear::daemon {
namespace {

using assembly::AssembledScan;
using assembly::AssemblerStats;
using assembly::ScanAssembler;
using assembly::ScanFate;

constexpr std::int64_t kIdleSleepNs = 1'000'000;

class OdometryWorker final : public Worker {
 public:
  explicit OdometryWorker(Shared& s)
      : s_(s),
        assembler_(s.config.capacity.max_azimuths, s.config.capacity.max_bins,
                   s.config.assembly.max_missing_share),
        odometry_(s.config.estimator.core),
        budget_ns_(static_cast<std::int64_t>(s.config.budget.budget_ms * 1e6)),
        resets_(static_cast<std::int64_t>(s.config.assembly.reset_gap_ms) * 1'000'000),
        wait_ns_(idle_wait_ns(s.config)) {}

  void run() override {
    while (!s_.stop.load(std::memory_order_relaxed)) {
      if (s_.hooks.stall_odometry.load(std::memory_order_relaxed)) {  // test hook: a wedged thread
        sleep_ns(kIdleSleepNs);
        continue;
      }
      s_.odometry_beat.beat();
      const std::uint32_t ticket = s_.azimuths_bell.ticket();
      const AzimuthSlot* slot = s_.azimuths.front();
      if (slot == nullptr) {
        // File source: rx set input_ended after its last slot, so an empty ring seen after
        // input_ended means every scan has been handled.
        if (s_.input_ended.load(std::memory_order_acquire) && s_.azimuths.front() == nullptr &&
            !s_.odometry_done.load(std::memory_order_relaxed)) {
          s_.odometry_done.store(true, std::memory_order_release);
          s_.results_bell.ring();
        }
        s_.azimuths_bell.wait(ticket, wait_ns_);  // rx rings at the end of each rotation
        continue;
      }
      const std::size_t finished = feed(*slot);
      s_.azimuths.pop();  // the assembler copied what it needs
      publish_assembler_stats();
      for (std::size_t i = 0; i < finished; ++i) handle(assembler_.finished(i));
    }
  }

 private:
  std::size_t feed(const AzimuthSlot& slot) {
    switch (slot.kind) {
      case AzimuthSlot::Kind::Azimuth: return assembler_.add(slot.packet());
      case AzimuthSlot::Kind::Geometry: return assembler_.set_geometry(slot.geometry);
      case AzimuthSlot::Kind::Disconnected: return assembler_.disconnect();
    }
    return 0;
  }

  void publish_assembler_stats() noexcept {
    const AssemblerStats& a = assembler_.stats();
    s_.counters.duplicates.store(a.duplicates, std::memory_order_relaxed);
    s_.counters.late_azimuths.store(a.late, std::memory_order_relaxed);
    s_.counters.out_of_order.store(a.out_of_order, std::memory_order_relaxed);
    if (a.sweep_resets != sweep_resets_) {
      sweep_resets_ = a.sweep_resets;
      bump(s_.counters.sweep_resets);
      s_.odometry_event(Event::make(EventKind::SweepReset));
    }
  }

  void handle(const AssembledScan& scan) {
    if (scan.fate == ScanFate::Incomplete) {
      bump(s_.counters.dropped_incomplete);
      s_.odometry_event(Event::make(EventKind::ScanIncomplete, scan.received, scan.expected));
      return;
    }
    if (scan.fate == ScanFate::Overflow) {
      bump(s_.counters.dropped_overflow);
      s_.odometry_event(Event::make(EventKind::ScanOverflow, 0, 0, "azimuths lost to a full receive ring"));
      return;
    }
    // Back-pressure: a whole newer rotation is already waiting, so this one is stale (not when
    // replaying a capture as fast as possible: there, rx waits for us instead).
    if (!s_.lossless.load(std::memory_order_relaxed) && s_.azimuths.size() >= scan.expected) {
      bump(s_.counters.dropped_overflow);
      s_.odometry_event(Event::make(EventKind::ScanOverflow, 0, 0, "odometry behind: oldest scan dropped"));
      return;
    }
    const std::int64_t stamp = cfear::reference_time_ns(scan.view);
    switch (resets_.before(stamp, scan.reset)) {
      case assembly::ResetRule::Reason::None: break;
      case assembly::ResetRule::Reason::Restart:  // logged as SweepReset by publish_assembler_stats
        odometry_.reset();
        bump(s_.counters.estimator_resets);
        break;
      case assembly::ResetRule::Reason::Gap:
        odometry_.reset();
        bump(s_.counters.estimator_resets);
        s_.odometry_event(Event::make(EventKind::EstimatorReset, stamp - resets_.last_ns()));
        break;
    }
    const std::int64_t t0 = mono_ns();
    const cfear::Result& r = odometry_.process(scan.view);
    const std::int64_t took = mono_ns() - t0;
    s_.counters.last_processing_ns.store(took, std::memory_order_relaxed);
    if (took > s_.counters.max_processing_ns.load(std::memory_order_relaxed))
      s_.counters.max_processing_ns.store(took, std::memory_order_relaxed);
    if (r.status == cfear::Status::InvalidInput) {
      bump(s_.counters.dropped_invalid);
      s_.odometry_event(Event::make(EventKind::ScanInvalid, 0, 0, cfear::to_string(r.input_error)));
      return;
    }
    resets_.processed(stamp);
    if (took > budget_ns_) {
      bump(s_.counters.dropped_over_budget);
      s_.odometry_event(Event::make(EventKind::ScanOverBudget, took, budget_ns_));
      return;
    }
    ScanReport* out = s_.results.write_slot();
    if (out == nullptr) {  // output thread wedged (e.g. a slow pose file): keep going
      bump(s_.counters.dropped_overflow);
      s_.odometry_event(Event::make(EventKind::ScanOverflow, 0, 0, "output queue full"));
      return;
    }
    out->sequence = sequence_++;
    out->stamp_ns = r.stamp_ns;
    out->status = r.status;
    out->pose = r.pose;
    out->velocity = r.velocity;
    out->var_x = r.covariance[0];
    out->var_y = r.covariance[4];
    out->var_yaw = r.covariance[8];
    out->correspondences = r.quality.correspondences;
    out->min_eigenvalue = r.quality.min_information_eigenvalue;
    out->processing_ns = took;
    out->last_recv_ns = scan.last_recv_ns;
    s_.results.commit();
    s_.results_bell.ring();
    bump(s_.counters.processed);
  }

  Shared& s_;
  ScanAssembler assembler_;
  cfear::Odometry odometry_;
  std::int64_t budget_ns_;
  assembly::ResetRule resets_;
  std::int64_t wait_ns_;  // bounds heartbeat spacing and stop latency
  std::uint64_t sweep_resets_ = 0;
  std::uint64_t sequence_ = 0;
};

}  // namespace

std::unique_ptr<Worker> make_odometry_worker(Shared& shared) { return std::make_unique<OdometryWorker>(shared); }

}  // namespace cfear::daemon
