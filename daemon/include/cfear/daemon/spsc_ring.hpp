#pragma once
// Bounded single-producer / single-consumer ring. Lock-free, wait-free on both sides.
//
// - Capacity is fixed at construction; every slot is constructed up front (an optional
//   initialiser can point slots at preallocated storage), so neither side ever allocates.
// - The producer fills a slot in place (`write_slot()` … `commit()`), the consumer reads it in
//   place (`front()` … `pop()`): no copy through the ring for large payloads.
// - Head and tail live on separate cache lines, and each side keeps a cached copy of the other
//   side's index so that it touches the shared line only when the cache says full / empty.
// One slot is kept empty to tell full from empty.
#include <atomic>
#include <cstddef>
#include <new>
#include <stdexcept>
#include <utility>
#include <vector>

namespace cfear::daemon {

inline constexpr std::size_t kCacheLine = 64;

template <typename T>
class alignas(kCacheLine) SpscRing {  // aligned: nothing else shares the last line
 public:
  explicit SpscRing(std::size_t capacity) : slots_(checked(capacity) + 1) {}

  // `init(slot, index)` runs once per slot, e.g. to attach it to a preallocated arena.
  template <typename Init>
  SpscRing(std::size_t capacity, Init&& init) : slots_(checked(capacity) + 1) {
    for (std::size_t i = 0; i < slots_.size(); ++i) init(slots_[i], i);
  }

  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  std::size_t capacity() const noexcept { return slots_.size() - 1; }

  // ---- producer side ----
  // The next free slot, or nullptr when the ring is full. Fill it, then commit().
  T* write_slot() noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t next = advance(head);
    if (next == tail_cache_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (next == tail_cache_) return nullptr;
    }
    return &slots_[head];
  }
  // Publishes the slot returned by the last write_slot().
  void commit() noexcept {
    head_.store(advance(head_.load(std::memory_order_relaxed)), std::memory_order_release);
  }
  // Copy-in convenience for small items; false when full.
  bool try_push(const T& value) noexcept(noexcept(std::declval<T&>() = value)) {
    T* slot = write_slot();
    if (slot == nullptr) return false;
    *slot = value;
    commit();
    return true;
  }

  // ---- consumer side ----
  // The oldest published slot, or nullptr when empty. Read it, then pop().
  T* front() noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) return nullptr;
    }
    return &slots_[tail];
  }
  // Releases the slot returned by the last front() back to the producer.
  void pop() noexcept {
    tail_.store(advance(tail_.load(std::memory_order_relaxed)), std::memory_order_release);
  }

  // Approximate occupancy; exact when called by either side about its own progress.
  std::size_t size() const noexcept {
    const std::size_t head = head_.load(std::memory_order_acquire);
    const std::size_t tail = tail_.load(std::memory_order_acquire);
    return head >= tail ? head - tail : head + slots_.size() - tail;
  }
  bool empty() const noexcept { return size() == 0; }

 private:
  static std::size_t checked(std::size_t capacity) {
    if (capacity == 0) throw std::invalid_argument("SpscRing: capacity must be at least 1");
    return capacity;
  }
  std::size_t advance(std::size_t index) const noexcept {
    return index + 1 == slots_.size() ? 0 : index + 1;
  }

  std::vector<T> slots_;
  // Producer-owned line: its index and its view of the consumer's.
  alignas(kCacheLine) std::atomic<std::size_t> head_{0};
  std::size_t tail_cache_ = 0;
  // Consumer-owned line.
  alignas(kCacheLine) std::atomic<std::size_t> tail_{0};
  std::size_t head_cache_ = 0;
};

}  // namespace cfear::daemon
