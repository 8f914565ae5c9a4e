#pragma once
// SIGTERM/SIGINT → a stop flag the serve and record loops poll (they wake at least every
// 100 ms). The handler only stores to a lock-free atomic, which is async-signal-safe.
#include <atomic>

namespace cfear::serve {

// Installs the handlers (once) and returns the flag they set.
const std::atomic<bool>& install_stop_signals();

}  // namespace cfear::serve
