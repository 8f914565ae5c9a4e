#pragma once
// A wake-up signal between two threads (Linux futex). The consumer waits with a timeout (so it
// keeps heartbeating); the producer rings only at points that matter (a rotation complete, a
// result ready), so an idle or streaming daemon wakes a few times per scan, not per packet.
// Data still travels through the SPSC rings; the doorbell carries no data.
#include <linux/futex.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>

namespace cfear::daemon {

class Doorbell {
 public:
  // The value to pass to wait(): read it before checking the ring for work.
  std::uint32_t ticket() const noexcept { return value_.load(std::memory_order_acquire); }

  void ring() noexcept {
    value_.fetch_add(1, std::memory_order_release);
    syscall(SYS_futex, address(), FUTEX_WAKE_PRIVATE, 1, nullptr, nullptr, 0);
  }

  // Sleeps until ring() is called after `ticket` was taken, or `timeout_ns` passes.
  void wait(std::uint32_t ticket, std::int64_t timeout_ns) noexcept {
    timespec ts{static_cast<time_t>(timeout_ns / 1'000'000'000), static_cast<long>(timeout_ns % 1'000'000'000)};
    syscall(SYS_futex, address(), FUTEX_WAIT_PRIVATE, ticket, &ts, nullptr, 0);
  }

 private:
  std::uint32_t* address() noexcept { return reinterpret_cast<std::uint32_t*>(&value_); }
  static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t));
  alignas(64) std::atomic<std::uint32_t> value_{0};
};

}  // namespace cfear::daemon
