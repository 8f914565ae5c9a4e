// TCP transport to a Navtech radar (see tcp_client.hpp).
#include "cfear/navtech/tcp_client.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>

namespace cfear::navtech {
namespace {

std::int64_t now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void tune_socket(int fd) {
  const int one = 1;
  // Small command messages must not wait for Nagle; a dead peer is noticed by keep-alive.
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  ::setsockopt(fd, SOL_SOCKET, SO_KEEPALIVE, &one, sizeof one);
  const int idle = 2, interval = 1, count = 3;
  ::setsockopt(fd, IPPROTO_TCP, TCP_KEEPIDLE, &idle, sizeof idle);
  ::setsockopt(fd, IPPROTO_TCP, TCP_KEEPINTVL, &interval, sizeof interval);
  ::setsockopt(fd, IPPROTO_TCP, TCP_KEEPCNT, &count, sizeof count);
}

}  // namespace

TcpClient::~TcpClient() { close(); }

void TcpClient::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  wake_threshold_ = 1;  // a new socket starts at the kernel default
}

void TcpClient::shutdown_write() noexcept {
  if (fd_ >= 0) ::shutdown(fd_, SHUT_WR);
}

bool TcpClient::set_wake_threshold(std::size_t bytes) noexcept {
  bytes = std::clamp<std::size_t>(bytes, 1, 1U << 30);
  if (fd_ < 0 || bytes == wake_threshold_) return fd_ >= 0;
  const int value = static_cast<int>(bytes);
  if (::setsockopt(fd_, SOL_SOCKET, SO_RCVLOWAT, &value, sizeof value) != 0) return false;
  wake_threshold_ = bytes;
  return true;
}

std::string TcpClient::connect(const std::string& host, std::uint16_t port, std::uint32_t timeout_ms,
                               const std::function<bool()>& keep_going) {
  close();
  const std::string where = host + ":" + std::to_string(port);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  if (const int rc = ::getaddrinfo(host.c_str(), service.c_str(), &hints, &found); rc != 0)
    return "resolve " + host + ": " + ::gai_strerror(rc);
  std::string last_error = "connect " + where + ": no address";
  const std::int64_t deadline = now_ms() + timeout_ms;
  for (addrinfo* ai = found; ai != nullptr && fd_ < 0; ai = ai->ai_next) {
    const int fd = ::socket(ai->ai_family, ai->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, ai->ai_protocol);
    if (fd < 0) {
      last_error = "socket: " + std::string(std::strerror(errno));
      continue;
    }
    tune_socket(fd);
    int rc = ::connect(fd, ai->ai_addr, ai->ai_addrlen);
    if (rc < 0 && errno != EINPROGRESS) {
      last_error = "connect " + where + ": " + std::strerror(errno);
      ::close(fd);
      continue;
    }
    bool done = rc == 0;
    while (!done) {
      if (keep_going && !keep_going()) {
        ::close(fd);
        ::freeaddrinfo(found);
        return "connect " + where + ": cancelled";
      }
      const std::int64_t left = deadline - now_ms();
      if (left <= 0) {
        last_error = "connect " + where + ": timed out after " + std::to_string(timeout_ms) + " ms";
        break;
      }
      pollfd p{fd, POLLOUT, 0};
      if (::poll(&p, 1, static_cast<int>(left < 50 ? left : 50)) > 0) {
        int err = 0;
        socklen_t len = sizeof err;
        ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
        if (err != 0) {
          last_error = "connect " + where + ": " + std::strerror(err);
          break;
        }
        done = true;
      }
    }
    if (done) fd_ = fd;
    else ::close(fd);
  }
  ::freeaddrinfo(found);
  return fd_ >= 0 ? std::string() : last_error;
}

TcpClient::Io TcpClient::receive(StreamDecoder& decoder, int timeout_ms) noexcept {
  if (fd_ < 0) {
    error_ = "not connected";
    return Io::Error;
  }
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, timeout_ms);
  // Below a wake threshold a timeout may leave bytes queued: take them (the socket is
  // non-blocking, and recv() returns what is there).
  if (ready == 0 && wake_threshold_ <= 1) return Io::Timeout;
  if (ready < 0) {
    if (errno == EINTR) return Io::Timeout;
    error_ = std::string("poll: ") + std::strerror(errno);
    return Io::Error;
  }
  const std::span<std::uint8_t> area = decoder.write_area();
  const ssize_t n = ::recv(fd_, area.data(), area.size(), 0);
  if (n > 0) {
    decoder.commit(static_cast<std::size_t>(n));
    bytes_received_ += static_cast<std::uint64_t>(n);
    return Io::Data;
  }
  if (n == 0) return Io::Closed;
  if (errno == EAGAIN || errno == EINTR) return Io::Timeout;
  error_ = std::string("recv: ") + std::strerror(errno);
  return errno == ECONNRESET ? Io::Closed : Io::Error;
}

bool TcpClient::send_all(std::span<const std::uint8_t> bytes, int timeout_ms) noexcept {
  const std::int64_t deadline = now_ms() + timeout_ms;
  while (!bytes.empty()) {
    if (fd_ < 0) return false;
    const ssize_t n = ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
    if (n > 0) {
      bytes = bytes.subspan(static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR) {
      error_ = std::string("send: ") + std::strerror(errno);
      return false;
    }
    const std::int64_t left = deadline - now_ms();
    if (left <= 0) {
      error_ = "send: timed out";
      return false;
    }
    pollfd p{fd_, POLLOUT, 0};
    ::poll(&p, 1, static_cast<int>(left));
  }
  return true;
}

}  // namespace cfear::navtech
