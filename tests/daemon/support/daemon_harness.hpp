#pragma once
// Runs a cfear::daemon::Daemon in-process on its own thread, plus small helpers for the
// integration tests: config text, waiting, decoding a candump log with the CAN consumer.
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cfear/can/candump.hpp"
#include "cfear/can/consumer.hpp"
#include "cfear/daemon/daemon.hpp"

namespace cfear::test {

inline bool wait_for(const std::function<bool()>& pred, int timeout_ms) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return pred();
}

// A unique temporary path for this test process.
inline std::string temp_path(const std::string& name) {
  static int n = 0;
  return "/tmp/cfear-daemon-test-" + std::to_string(::getpid()) + "-" + std::to_string(n++) + "-" + name;
}

// TOML for a test daemon talking to 127.0.0.1:port, small capacities, quick reconnects.
inline std::string test_config_text(std::uint16_t port, const std::string& candump, const std::string& extra = "") {
  return "[radar]\naddress = \"127.0.0.1\"\nport = " + std::to_string(port) +
         "\nreconnect_min_ms = 50\nreconnect_max_ms = 200\nsilence_timeout_ms = 1000\n"
         "[capacity]\nmax_bins = 512\n"
         "[budget]\nbudget_ms = 10000.0\n"
         "[supervision]\nstatus_interval_ms = 100\nstall_timeout_ms = 5000\n"
         "[log]\nlevel = \"warn\"\nsink = \"console\"\n"
         "[can]\nsinks = [" + (candump.empty() ? std::string() : "\"candump:" + candump + "\"") + "]\n" + extra;
}

class RunningDaemon {
 public:
  explicit RunningDaemon(cfear::daemon::DaemonConfig config, cfear::daemon::DaemonOptions options = {})
      : daemon_(std::move(config), std::move(options)) {
    thread_ = std::thread([this] { rc_ = daemon_.run(); });
  }
  ~RunningDaemon() { stop(); }
  int stop() {
    if (thread_.joinable()) {
      daemon_.request_stop();
      thread_.join();
    }
    return rc_;
  }
  cfear::daemon::Daemon& operator*() { return daemon_; }
  cfear::daemon::Daemon* operator->() { return &daemon_; }
  const cfear::daemon::Counters& counters() const { return daemon_.counters(); }

 private:
  cfear::daemon::Daemon daemon_;
  std::thread thread_;
  int rc_ = -1;
};

// Every complete set in a candump log, decoded as a careful ECU would (E2E checked).
struct DecodedLog {
  std::vector<cfear::can::OdometrySet> sets;
  cfear::can::Consumer::Stats stats;
  std::size_t lines = 0, bad_lines = 0;
};
inline DecodedLog decode_candump(const std::string& path, const cfear::can::Layout& layout = {}) {
  DecodedLog out;
  cfear::can::Consumer::Config cc;
  cc.layout = layout;
  cfear::can::Consumer consumer(cc);
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    ++out.lines;
    const auto rec = cfear::can::parse_candump_line(line);
    if (!rec) {
      ++out.bad_lines;
      continue;
    }
    consumer.on_frame(rec->frame, rec->unix_ns);
    if (auto set = consumer.take_set()) out.sets.push_back(*set);
  }
  out.stats = consumer.stats();
  return out;
}

// A fake NOTIFY_SOCKET: binds a datagram socket and collects every message on a thread.
class NotifySocket {
 public:
  NotifySocket() : path_(temp_path("notify")) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::snprintf(a.sun_path, sizeof a.sun_path, "%s", path_.c_str());
    ::unlink(path_.c_str());
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("notify bind");
    timeval tv{0, 20000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    thread_ = std::thread([this] {
      char buf[4096];
      while (!stop_) {
        const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
        if (n <= 0) continue;
        std::lock_guard<std::mutex> lock(mutex_);
        messages_.emplace_back(std::chrono::steady_clock::now(), std::string(buf, static_cast<std::size_t>(n)));
      }
    });
  }
  ~NotifySocket() {
    stop_ = true;
    thread_.join();
    ::close(fd_);
    ::unlink(path_.c_str());
  }
  const std::string& path() const { return path_; }
  // Messages containing `text`, received at or after `since`.
  std::size_t count(const std::string& text,
                    std::chrono::steady_clock::time_point since = std::chrono::steady_clock::time_point{}) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t n = 0;
    for (const auto& [t, m] : messages_) n += (t >= since && m.find(text) != std::string::npos) ? 1U : 0U;
    return n;
  }
  std::string last(const std::string& prefix) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = messages_.rbegin(); it != messages_.rend(); ++it)
      if (it->second.rfind(prefix, 0) == 0) return it->second;
    return "";
  }

 private:
  std::string path_;
  int fd_ = -1;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::vector<std::pair<std::chrono::steady_clock::time_point, std::string>> messages_;
  std::thread thread_;
};

}  // namespace cfear::test
