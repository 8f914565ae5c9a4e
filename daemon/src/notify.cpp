// sd_notify through libsystemd (the real datagram protocol, abstract sockets included).
#include "cfear/daemon/notify.hpp"

#include <systemd/sd-daemon.h>

#include <cstdlib>

namespace cfear::daemon {

Notifier::Notifier() {
  enabled_ = std::getenv("NOTIFY_SOCKET") != nullptr;
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) > 0) watchdog_ns_ = static_cast<std::int64_t>(usec) * 1000;
}

void Notifier::send(const char* message) const noexcept {
  if (enabled_) sd_notify(0, message);
}

void Notifier::status(const std::string& line) const noexcept {
  if (!enabled_) return;
  const std::string message = "STATUS=" + line;
  sd_notify(0, message.c_str());
}

}  // namespace cfear::daemon
