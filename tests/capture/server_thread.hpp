#pragma once
// Test helper: a FakeRadar on an ephemeral loopback port, run in a thread.
#include <atomic>
#include <memory>
#include <thread>

#include "cfear/serve/fake_radar.hpp"
#include "vector_source.hpp"

namespace cfear::test {

// A fake radar that sends as fast as the socket takes it: these tests need no real time.
inline serve::FakeRadarOptions fast_options() {
  serve::FakeRadarOptions o;
  o.realtime = false;
  return o;
}

class ServerThread {
 public:
  ServerThread(serve::FakeRadarOptions options, SynthRadar radar, std::uint32_t scans) {
    options.port = 0;
    options.log = [](const std::string&) {};
    radar_ = std::make_unique<serve::FakeRadar>(
        options, [radar, scans] { return std::make_unique<VectorSource>(radar, scans); });
    thread_ = std::thread([this] { stats_ = radar_->run(stop_); done_ = true; });
  }
  ~ServerThread() { stop(); }
  std::uint16_t port() const { return radar_->port(); }
  // Stops the server and returns its stats.
  serve::FakeRadarStats stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    return stats_;
  }
  bool done() const { return done_; }

 private:
  std::unique_ptr<serve::FakeRadar> radar_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> done_{false};
  serve::FakeRadarStats stats_;
  std::thread thread_;
};

}  // namespace cfear::test
