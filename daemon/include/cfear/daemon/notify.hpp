#pragma once
// systemd notification over the sd_notify datagram protocol (libsystemd): READY=1,
// STATUS=…, WATCHDOG=1, STOPPING=1. Without NOTIFY_SOCKET every call is a no-op, so the
// daemon runs the same outside systemd; tests point NOTIFY_SOCKET at their own socket.
#include <cstdint>
#include <string>

namespace cfear::daemon {

class Notifier {
 public:
  Notifier();  // reads NOTIFY_SOCKET / WATCHDOG_USEC once
  bool enabled() const noexcept { return enabled_; }
  // Watchdog period systemd expects (0: no watchdog); ping at half of it.
  std::int64_t watchdog_ns() const noexcept { return watchdog_ns_; }

  void ready() const noexcept { send("READY=1"); }
  void stopping() const noexcept { send("STOPPING=1"); }
  void watchdog() const noexcept { send("WATCHDOG=1"); }
  void status(const std::string& line) const noexcept;

 private:
  void send(const char* message) const noexcept;
  bool enabled_ = false;
  std::int64_t watchdog_ns_ = 0;
};

}  // namespace cfear::daemon
