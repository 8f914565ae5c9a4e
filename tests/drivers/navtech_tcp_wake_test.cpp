// Navtech TCP client's wake-up threshold (SO_RCVLOWAT) on loopback: below it receive() is not
// woken, but its timeout still takes what is queued; at it, it is woken at once; close resets it.
#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "cfear/navtech/tcp_client.hpp"

using namespace cfear::navtech;
using Clock = std::chrono::steady_clock;

namespace {

struct Server {
  int listen_fd = -1, fd = -1;
  std::uint16_t port = 0;
  Server() {
    listen_fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    REQUIRE(::bind(listen_fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
    REQUIRE(::listen(listen_fd, 1) == 0);
    socklen_t len = sizeof a;
    ::getsockname(listen_fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
  }
  void accept() {
    if (fd >= 0) ::close(fd);
    fd = ::accept(listen_fd, nullptr, nullptr);
  }
  void send_bytes(std::size_t n, std::uint8_t value) {
    std::vector<std::uint8_t> b(n, value);
    REQUIRE(::send(fd, b.data(), b.size(), 0) == static_cast<ssize_t>(n));
  }
  ~Server() {
    if (fd >= 0) ::close(fd);
    ::close(listen_fd);
  }
};

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

}  // namespace

TEST_CASE("wake threshold: not woken below it, the timeout takes what is queued, woken at it") {
  Server server;
  TcpClient client;
  REQUIRE(client.connect("127.0.0.1", server.port, 2000).empty());
  server.accept();
  StreamDecoder dec;  // bytes here are not Colossus messages: only buffered() is looked at
  CHECK(client.wake_threshold() == 1);
  REQUIRE(client.set_wake_threshold(1000));
  CHECK(client.wake_threshold() == 1000);

  server.send_bytes(400, 0x11);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // queued at the client
  auto t0 = Clock::now();
  CHECK(client.receive(dec, 150) == TcpClient::Io::Data);  // not woken: 400 < 1000 ...
  CHECK(ms_since(t0) >= 140.0);                             // ... until the timeout,
  CHECK(dec.buffered() == 400);                             // which still took the bytes

  // At the threshold: woken as the last byte arrives, long before the timeout.
  std::thread late([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    server.send_bytes(600, 0x22);
  });
  t0 = Clock::now();
  REQUIRE(client.set_wake_threshold(600));
  CHECK(client.receive(dec, 2000) == TcpClient::Io::Data);
  const double woken = ms_since(t0);
  late.join();
  CHECK(woken < 500.0);
  // A wake-up may come before every segment is in; what matters is that nothing was waited for.
  for (int i = 0; i < 20 && dec.buffered() < 1000; ++i) client.receive(dec, 20);
  CHECK(dec.buffered() == 1000);

  // Nothing queued: a timeout is a timeout, with or without a threshold.
  CHECK(client.receive(dec, 30) == TcpClient::Io::Timeout);
  // The peer closing wakes the reader whatever the threshold.
  ::close(server.fd);
  server.fd = -1;
  TcpClient::Io io = TcpClient::Io::Timeout;
  t0 = Clock::now();
  for (int i = 0; i < 10 && io == TcpClient::Io::Timeout; ++i) io = client.receive(dec, 200);
  CHECK(io == TcpClient::Io::Closed);
  CHECK(ms_since(t0) < 500.0);
}

TEST_CASE("wake threshold: reset to 1 when the connection closes, refused while unconnected") {
  Server server;
  TcpClient client;
  CHECK_FALSE(client.set_wake_threshold(4096));  // no socket yet
  REQUIRE(client.connect("127.0.0.1", server.port, 2000).empty());
  server.accept();
  REQUIRE(client.set_wake_threshold(4096));
  CHECK(client.set_wake_threshold(4096));  // unchanged: no system call, still true
  client.close();
  CHECK(client.wake_threshold() == 1);
  REQUIRE(client.connect("127.0.0.1", server.port, 2000).empty());
  CHECK(client.wake_threshold() == 1);
  // A new connection wakes on every byte again.
  server.accept();
  StreamDecoder dec;
  server.send_bytes(10, 0x33);
  const auto t0 = Clock::now();
  TcpClient::Io io = TcpClient::Io::Timeout;
  for (int i = 0; i < 10 && io == TcpClient::Io::Timeout; ++i) io = client.receive(dec, 500);
  CHECK(io == TcpClient::Io::Data);
  CHECK(ms_since(t0) < 400.0);
}
