// Navtech TCP client on loopback: connect, receive into the decoder, refusal, timeout, cancel.
#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <thread>
#include <vector>

#include "cfear/navtech/encode.hpp"
#include "cfear/navtech/tcp_client.hpp"

using namespace cfear::navtech;

namespace {
struct Listener {
  int fd = -1;
  std::uint16_t port = 0;
  explicit Listener(int backlog = 4) {
    fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    REQUIRE(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
    REQUIRE(::listen(fd, backlog) == 0);
    socklen_t len = sizeof a;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
  }
  ~Listener() { ::close(fd); }
};
}  // namespace

TEST_CASE("client connects, sends a command and receives a message into the decoder") {
  Listener l;
  std::thread server([&] {
    const int c = ::accept(l.fd, nullptr, nullptr);
    std::uint8_t buf[64];
    const std::size_t n = encode_keep_alive(buf);
    ::send(c, buf, n, 0);
    std::uint8_t in[64];
    CHECK(::recv(c, in, sizeof in, 0) == static_cast<ssize_t>(kHeaderSize));  // start_fft_data
    CHECK(in[17] == static_cast<std::uint8_t>(MessageType::StartFftData));
    ::close(c);
  });
  TcpClient client;
  REQUIRE(client.connect("127.0.0.1", l.port, 2000).empty());
  StreamDecoder dec;
  TcpClient::Io io = TcpClient::Io::Timeout;
  for (int i = 0; i < 100 && io == TcpClient::Io::Timeout; ++i) io = client.receive(dec, 20);
  REQUIRE(io == TcpClient::Io::Data);
  const auto r = dec.next();
  REQUIRE(r.status == StreamDecoder::Status::Message);
  CHECK(r.message.header.message_type() == MessageType::KeepAlive);
  std::uint8_t start[kHeaderSize];
  CHECK(client.send_all({start, encode_start_fft_data(start)}, 1000));
  server.join();
  // Peer closed: the client sees Closed, not Data.
  for (int i = 0; i < 100 && io != TcpClient::Io::Closed; ++i) io = client.receive(dec, 20);
  CHECK(io == TcpClient::Io::Closed);
}

TEST_CASE("client reports a refused connection and an unresolvable host") {
  std::uint16_t port = 0;
  {
    Listener l;
    port = l.port;
  }  // closed again: nothing listens there now
  TcpClient client;
  CHECK_THAT(client.connect("127.0.0.1", port, 1000), Catch::Contains("refused"));
  CHECK_FALSE(client.is_open());
  CHECK_THAT(client.connect("no-such-host.invalid", 6317, 1000), Catch::Contains("no-such-host.invalid"));
}

TEST_CASE("client connect times out, and can be cancelled while waiting") {
  // A listener whose accept queue is full drops further SYNs: connects to it hang.
  Listener l(0);
  std::vector<int> fillers;
  for (int i = 0; i < 4; ++i) {
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(l.port);
    ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    fillers.push_back(fd);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  TcpClient client;
  auto t0 = std::chrono::steady_clock::now();
  const std::string timed_out = client.connect("127.0.0.1", l.port, 300);
  auto took = std::chrono::steady_clock::now() - t0;
  if (timed_out.empty()) {
    WARN("this network stack completed the connect; the hanging-connect paths are not reachable here");
  } else {
    CHECK_THAT(timed_out, Catch::Contains("timed out after 300 ms"));
    CHECK(took < std::chrono::milliseconds(1500));
    int polls = 0;
    t0 = std::chrono::steady_clock::now();
    const std::string cancelled = client.connect("127.0.0.1", l.port, 10000, [&] { return ++polls < 3; });
    took = std::chrono::steady_clock::now() - t0;
    CHECK_THAT(cancelled, Catch::Contains("cancelled"));
    CHECK(took < std::chrono::milliseconds(1000));
  }
  for (int fd : fillers) ::close(fd);
}
