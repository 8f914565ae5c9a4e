#pragma once
// Test helper: a minimal Colossus client on a real TCP socket that records every message it
// receives (type, sweep counter, azimuth, stamp, arrival time) through the firmware_if decoder.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <vector>

#include "cfear/navtech/encode.hpp"
#include "cfear/navtech/stream_decoder.hpp"

namespace cfear::test {

struct ReceivedMessage {
  std::uint8_t type = 0;
  std::uint16_t sweep = 0;
  std::uint16_t azimuth = 0;
  std::int64_t stamp_ns = 0;
  std::uint8_t bin3 = 0;  // one bin, to recognise the row
  navtech::Configuration config;    // type 10 (its protobuf view cleared: see payload)
  std::vector<std::uint8_t> payload;  // types 10 and 40: the whole payload
  double t = 0;  // seconds since the client connected
};

// A receive condition that never ends the read early: read until the server closes.
inline bool until_eof(const std::vector<ReceivedMessage>&) { return false; }

class ColossusClient {
 public:
  explicit ColossusClient(std::uint16_t port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("connect failed");
    t0_ = std::chrono::steady_clock::now();
  }
  ~ColossusClient() { close(); }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  void send_command(navtech::MessageType type, std::uint8_t version = 1) {
    std::array<std::uint8_t, navtech::kHeaderSize> m{};
    navtech::encode_empty(m, type, version);
    if (::send(fd_, m.data(), m.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(m.size()))
      throw std::runtime_error("send failed");
  }
  // Receives until `done(messages)` is true, the server closes (eof()), or `timeout_s` passes.
  void receive(const std::function<bool(const std::vector<ReceivedMessage>&)>& done, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (!eof_ && !done(messages) && std::chrono::steady_clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      auto area = decoder_.write_area();
      const ssize_t n = ::recv(fd_, area.data(), area.size(), 0);
      if (n <= 0) {
        eof_ = true;
        break;
      }
      decoder_.commit(static_cast<std::size_t>(n));
      drain();
    }
  }
  std::size_t count(navtech::MessageType type) const {
    std::size_t n = 0;
    for (const auto& m : messages) n += m.type == static_cast<std::uint8_t>(type);
    return n;
  }
  std::vector<ReceivedMessage> fft() const {
    std::vector<ReceivedMessage> out;
    for (const auto& m : messages)
      if (m.type == static_cast<std::uint8_t>(navtech::MessageType::FftData)) out.push_back(m);
    return out;
  }
  bool eof() const { return eof_; }
  const navtech::StreamDecoder::Stats& decoder_stats() const { return decoder_.stats(); }
  std::vector<ReceivedMessage> messages;

 private:
  void drain() {
    for (;;) {
      const auto r = decoder_.next();
      if (r.status == navtech::StreamDecoder::Status::NeedMore) return;
      if (r.status != navtech::StreamDecoder::Status::Message) continue;
      ReceivedMessage m;
      m.type = r.message.header.type;
      m.t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
      if (r.message.header.message_type() == navtech::MessageType::FftData) {
        m.sweep = r.message.fft.sweep_counter;
        m.azimuth = r.message.fft.azimuth;
        m.stamp_ns = r.message.fft.stamp_ns();
        m.bin3 = r.message.fft.bins.size() > 3 ? r.message.fft.bins[3] : 0;
      }
      if (r.message.header.message_type() == navtech::MessageType::Configuration ||
          r.message.header.message_type() == navtech::MessageType::Health)
        m.payload.assign(r.message.payload.begin(), r.message.payload.end());
      if (r.message.header.message_type() == navtech::MessageType::Configuration) {
        m.config = r.message.configuration;
        m.config.protobuf = {};
      }
      messages.push_back(m);
    }
  }
  int fd_ = -1;
  bool eof_ = false;
  std::chrono::steady_clock::time_point t0_;
  navtech::StreamDecoder decoder_{navtech::StreamDecoder::Limits::client()};
};

}  // namespace cfear::test
