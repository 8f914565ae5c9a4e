#include "cfear/serve/recorder.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "cfear/capture/native_writer.hpp"
#include "cfear/navtech/encode.hpp"
#include "cfear/navtech/stream_decoder.hpp"

namespace cfear::serve {

namespace nt = cfear::navtech;

namespace {

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Connects with a timeout (non-blocking connect + poll); returns the socket.
int connect_to(const std::string& host, std::uint16_t port, double timeout_s) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const std::string service = std::to_string(port);
  if (const int rc = ::getaddrinfo(host.c_str(), service.c_str(), &hints, &res); rc != 0)
    throw std::runtime_error("cannot resolve " + host + ": " + ::gai_strerror(rc));
  std::string last = "no address";
  int fd = -1;
  for (addrinfo* a = res; a != nullptr && fd < 0; a = a->ai_next) {
    fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    if (::connect(fd, a->ai_addr, a->ai_addrlen) != 0 && errno != EINPROGRESS) {
      last = std::strerror(errno);
      ::close(fd);
      fd = -1;
      continue;
    }
    pollfd p{fd, POLLOUT, 0};
    int err = 0;
    socklen_t len = sizeof err;
    if (::poll(&p, 1, static_cast<int>(timeout_s * 1000)) != 1 ||
        ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len) != 0 || err != 0) {
      last = err != 0 ? std::strerror(err) : "timed out";
      ::close(fd);
      fd = -1;
    }
  }
  ::freeaddrinfo(res);
  if (fd < 0) throw std::runtime_error("cannot connect to " + host + ":" + service + ": " + last);
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return fd;
}

}  // namespace

RecordStats record(const RecordOptions& o, const std::atomic<bool>& stop) {
  const auto log = [&](const std::string& s) {
    if (o.log) o.log(s);
    else std::fprintf(stderr, "cfear record: %s\n", s.c_str());
  };
  const int fd = connect_to(o.host, o.port, o.connect_timeout_s);
  RecordStats stats;
  try {
    capture::NativeWriter writer(o.output, {.start_unix_ns = wall_ns(), .port = o.port});
    log("recording " + o.host + ":" + std::to_string(o.port) + " to " + o.output.string());
    nt::StreamDecoder decoder(nt::StreamDecoder::Limits::client());
    std::vector<std::uint8_t> buffer(256 * 1024);
    std::array<std::uint8_t, nt::kHeaderSize> start{};
    nt::encode_start_fft_data(start);
    const auto t0 = std::chrono::steady_clock::now();
    while (!stop.load(std::memory_order_relaxed)) {
      if (o.duration_s > 0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= o.duration_s)
        break;
      if (o.max_packets > 0 && stats.fft_packets >= o.max_packets) break;
      pollfd p{fd, POLLIN, 0};
      const int r = ::poll(&p, 1, 100);  // short, so a stop request is seen quickly
      if (r < 0 && errno != EINTR) throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
      if (r <= 0) continue;
      const ssize_t n = ::recv(fd, buffer.data(), buffer.size(), 0);
      if (n < 0) {
        if (errno == EINTR || errno == EAGAIN) continue;
        throw std::runtime_error(std::string("receive: ") + std::strerror(errno));
      }
      if (n == 0) {
        stats.radar_closed = true;
        log("the radar closed the connection");
        break;
      }
      const auto bytes = std::span<const std::uint8_t>(buffer.data(), static_cast<std::size_t>(n));
      writer.append(wall_ns(), bytes);
      ++stats.records;
      stats.bytes += bytes.size();
      // Decode a copy only to know when to ask for data and to count packets.
      for (auto rest = bytes; !rest.empty();) {
        rest = decoder.feed(rest);
        for (;;) {
          const auto m = decoder.next();
          if (m.status == nt::StreamDecoder::Status::NeedMore) break;
          if (m.status != nt::StreamDecoder::Status::Message) continue;
          const auto type = m.message.header.message_type();
          if (type == nt::MessageType::Configuration) {
            ++stats.configurations;
            if (::send(fd, start.data(), start.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(start.size()))
              throw std::runtime_error("cannot send start_fft_data");
          } else if (type == nt::MessageType::FftData || type == nt::MessageType::HighPrecisionFftData) {
            ++stats.fft_packets;
          }
        }
      }
    }
    std::array<std::uint8_t, nt::kHeaderSize> stop_msg{};
    nt::encode_stop_fft_data(stop_msg);
    ::send(fd, stop_msg.data(), stop_msg.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    writer.sync();
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  log("wrote " + std::to_string(stats.records) + " records, " + std::to_string(stats.bytes) + " bytes, " +
      std::to_string(stats.fft_packets) + " FFT packets");
  return stats;
}

}  // namespace cfear::serve
