#pragma once
// Fails a fuzz run on ANY heap allocation inside a guarded scope: a sanitizer malloc hook (it
// sees malloc, new and everything else that reaches the allocator) aborts with a message.
#include <sanitizer/allocator_interface.h>
#include <unistd.h>

#include <cstddef>
#include <cstdlib>

namespace cfear::fuzz {

inline bool g_guarded = false;

inline void on_malloc(const volatile void*, std::size_t) {
  if (!g_guarded) return;
  constexpr char kMsg[] = "cfear fuzz: heap allocation on the decode path\n";
  [[maybe_unused]] const auto n = ::write(2, kMsg, sizeof(kMsg) - 1);
  std::abort();
}
inline void on_free(const volatile void*) {}

// Install once (from LLVMFuzzerInitialize); guard a scope with AllocGuard.
inline void install_alloc_hook() { __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free); }

struct AllocGuard {
  AllocGuard() { g_guarded = true; }
  ~AllocGuard() { g_guarded = false; }
  AllocGuard(const AllocGuard&) = delete;
  AllocGuard& operator=(const AllocGuard&) = delete;
};

}  // namespace cfear::fuzz
