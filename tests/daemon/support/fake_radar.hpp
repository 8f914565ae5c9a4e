#pragma once
// A minimal Colossus radar server for tests, on 127.0.0.1 with an ephemeral port. Each
// accepted connection runs the test's script (one connection at a time) on the server thread.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "cfear/navtech/encode.hpp"
#include "cfear/navtech/health.hpp"
#include "cfear/navtech/stream_decoder.hpp"
#include "synthetic_scans.hpp"

namespace cfear::test {

namespace nt = cfear::navtech;

class RadarSession {
 public:
  RadarSession(int fd, int index, const std::atomic<bool>& stop) : fd_(fd), index_(index), stop_(stop) {}
  int index() const { return index_; }
  bool stopping() const { return stop_.load(); }

  bool send_raw(const std::uint8_t* data, std::size_t n) {
    while (n > 0) {
      const ssize_t w = ::send(fd_, data, n, MSG_NOSIGNAL);
      if (w <= 0) return false;
      data += w;
      n -= static_cast<std::size_t>(w);
    }
    return true;
  }
  bool send_configuration(const nt::Configuration& c) {
    std::vector<std::uint8_t> buf(nt::configuration_message_size(c.protobuf.size()));
    const std::size_t n = nt::encode_configuration(buf, c);
    return n > 0 && send_raw(buf.data(), n);
  }
  bool send_keep_alive() {
    std::uint8_t b[nt::kHeaderSize];
    return send_raw(b, nt::encode_keep_alive(b));
  }
  // Waits for the client's start_fft_data; false on timeout or close.
  bool wait_start(int timeout_ms = 3000) {
    nt::StreamDecoder dec(nt::StreamDecoder::Limits::server());
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (std::chrono::steady_clock::now() < until && !stopping()) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      auto area = dec.write_area();
      const ssize_t n = ::recv(fd_, area.data(), area.size(), 0);
      if (n <= 0) return false;
      dec.commit(static_cast<std::size_t>(n));
      for (auto r = dec.next(); r.status != nt::StreamDecoder::Status::NeedMore; r = dec.next())
        if (r.status == nt::StreamDecoder::Status::Message &&
            r.message.header.message_type() == nt::MessageType::StartFftData)
          return true;
    }
    return false;
  }
  // Waits until the client has sent every command in `types` (in any order, across reads);
  // false on timeout or close. Commands are kept across calls (unlike wait_start()).
  bool wait_commands(std::vector<nt::MessageType> types, int timeout_ms = 3000) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    const auto all_seen = [&] {
      return std::all_of(types.begin(), types.end(), [&](nt::MessageType t) {
        return std::find(commands_seen.begin(), commands_seen.end(), t) != commands_seen.end();
      });
    };
    while (!all_seen() && std::chrono::steady_clock::now() < until && !stopping()) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      auto area = commands_.write_area();
      const ssize_t n = ::recv(fd_, area.data(), area.size(), 0);
      if (n <= 0) return false;
      commands_.commit(static_cast<std::size_t>(n));
      for (auto r = commands_.next(); r.status != nt::StreamDecoder::Status::NeedMore; r = commands_.next())
        if (r.status == nt::StreamDecoder::Status::Message) commands_seen.push_back(r.message.header.message_type());
    }
    return all_seen();
  }
  // A Health message (type 40), one write.
  bool send_health(const nt::Health& h) {
    std::vector<std::uint8_t> buf(nt::kHeaderSize + nt::health_size(h));
    nt::Header header;
    header.type = static_cast<std::uint8_t>(nt::MessageType::Health);
    header.payload_length = static_cast<std::uint32_t>(buf.size() - nt::kHeaderSize);
    nt::encode_header(buf, header);
    return nt::encode_health(std::span(buf).subspan(nt::kHeaderSize), h) > 0 && send_raw(buf.data(), buf.size());
  }
  std::vector<nt::MessageType> commands_seen;  // by wait_commands()

  // One azimuth of a synthetic scan as a type-30 message (one write).
  std::vector<std::uint8_t> azimuth_message(const SyntheticScan& s, std::uint32_t i) {
    nt::FftData f;
    f.sweep_counter = sweep++;
    f.azimuth = s.ticks[i];
    f.ntp_seconds = static_cast<std::uint32_t>(s.stamp_ns[i] / 1'000'000'000);
    f.ntp_split_seconds = static_cast<std::uint32_t>(s.stamp_ns[i] % 1'000'000'000);
    f.bins = {s.data.data() + static_cast<std::size_t>(i) * s.bins, s.bins};
    std::vector<std::uint8_t> buf(nt::fft_message_size(s.bins, nt::BinDepth::Bits8));
    buf.resize(nt::encode_fft_data(buf, f));
    return buf;
  }
  bool send_azimuth(const SyntheticScan& s, std::uint32_t i) {
    const auto m = azimuth_message(s, i);
    return !m.empty() && send_raw(m.data(), m.size());
  }
  bool send_scan(const SyntheticScan& s, std::uint32_t from = 0, std::uint32_t to = ~0U) {
    for (std::uint32_t i = from; i < std::min(to, s.azimuths); ++i)
      if (stopping() || !send_azimuth(s, i)) return false;
    return true;
  }
  void idle(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }
  // Like a real radar between bursts: a keep-alive every 100 ms while waiting for `done`.
  bool wait_alive(const std::function<bool()>& done, int timeout_ms) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    auto next = std::chrono::steady_clock::now();
    while (!done() && !stopping() && std::chrono::steady_clock::now() < until) {
      if (std::chrono::steady_clock::now() >= next) {
        if (!send_keep_alive()) return false;
        next += std::chrono::milliseconds(100);
      }
      idle(5);
    }
    return done();
  }
  // Sends nothing and waits until the client closes its side (end of stream); false on
  // timeout.
  bool wait_client_close(int timeout_ms) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    std::uint8_t buf[256];
    while (std::chrono::steady_clock::now() < until && !stopping()) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      if (::recv(fd_, buf, sizeof buf, 0) <= 0) return true;
    }
    return false;
  }
  // Keeps the connection alive until the test stops the server.
  void linger() { wait_alive([] { return false; }, 1 << 30); }

  std::uint16_t sweep = 100;

 private:
  int fd_;
  int index_;
  const std::atomic<bool>& stop_;
  nt::StreamDecoder commands_{nt::StreamDecoder::Limits::server()};
};

class FakeRadar {
 public:
  using Script = std::function<void(RadarSession&)>;

  explicit FakeRadar(Script script) : script_(std::move(script)) {
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const int one = 1;
    ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(listen_fd_, 4) != 0)
      throw std::runtime_error("fake radar: cannot listen");
    socklen_t len = sizeof a;
    ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { serve(); });
  }
  ~FakeRadar() {
    stop_.store(true);
    thread_.join();
    ::close(listen_fd_);
  }
  std::uint16_t port() const { return port_; }
  int sessions() const { return sessions_.load(); }

  static nt::Configuration configuration(const SyntheticWorld& w) {
    nt::Configuration c;
    c.azimuth_samples = static_cast<std::uint16_t>(w.azimuths);
    c.bin_size = static_cast<std::uint16_t>(std::lround(w.resolution_m * 1e4));
    c.range_in_bins = static_cast<std::uint16_t>(w.bins);
    c.encoder_size = static_cast<std::uint16_t>(w.encoder);
    c.rotation_speed_mhz = 4000;
    c.packet_rate = static_cast<std::uint16_t>(w.azimuths * 4);
    return c;
  }

 private:
  void serve() {
    int index = 0;
    while (!stop_.load()) {
      pollfd p{listen_fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
      if (fd < 0) continue;
      const int one = 1;
      ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      sessions_.fetch_add(1);
      RadarSession session(fd, index++, stop_);
      script_(session);
      ::close(fd);
    }
  }

  Script script_;
  int listen_fd_ = -1;
  std::uint16_t port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<int> sessions_{0};
  std::thread thread_;
};

}  // namespace cfear::test
