#pragma once
// TCP transport to a Navtech radar: connect with a timeout (cancellable), TCP_NODELAY and
// keep-alive, receive straight into the Colossus StreamDecoder's buffer, send whole messages.
// No threads here; every call returns within its timeout.
#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "cfear/navtech/stream_decoder.hpp"

namespace cfear::navtech {

class TcpClient {
 public:
  TcpClient() = default;
  ~TcpClient();
  TcpClient(const TcpClient&) = delete;
  TcpClient& operator=(const TcpClient&) = delete;

  // Connects to host:port within timeout_ms. `keep_going` (optional) is called every 50 ms
  // while waiting; returning false cancels. Returns an empty string on success, else a
  // message ("connect 127.0.0.1:6317: Connection refused").
  std::string connect(const std::string& host, std::uint16_t port, std::uint32_t timeout_ms,
                      const std::function<bool()>& keep_going = {});
  void close() noexcept;
  // Half-close: tells the radar we are done (it reads end of stream) while what it sent
  // before it noticed can still be received, up to its own close.
  void shutdown_write() noexcept;
  bool is_open() const noexcept { return fd_ >= 0; }

  enum class Io : std::uint8_t { Data, Timeout, Closed, Error };
  // Waits up to timeout_ms for bytes and receives as many as fit into the decoder's write
  // area. Closed: the peer closed the connection; Error: see error().
  Io receive(StreamDecoder& decoder, int timeout_ms) noexcept;
  // Wake-up threshold (SO_RCVLOWAT): receive() is woken only once `bytes` are queued, so a
  // stream of small packets costs one wake-up per batch instead of one per packet. When
  // receive() times out below the threshold it still takes whatever is queued (no byte
  // waits longer than the timeout). 1 (the default, reset on connect) = wake on every byte.
  // Calls that do not change the value make no system call. False if the socket refused it.
  bool set_wake_threshold(std::size_t bytes) noexcept;
  std::size_t wake_threshold() const noexcept { return wake_threshold_; }

  // Sends all bytes (one message per call) within timeout_ms.
  bool send_all(std::span<const std::uint8_t> bytes, int timeout_ms) noexcept;

  const std::string& error() const noexcept { return error_; }
  std::uint64_t bytes_received() const noexcept { return bytes_received_; }

 private:
  int fd_ = -1;
  std::string error_;
  std::uint64_t bytes_received_ = 0;
  std::size_t wake_threshold_ = 1;
};

}  // namespace cfear::navtech
