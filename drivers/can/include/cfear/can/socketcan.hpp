#pragma once
// SocketCAN CAN_RAW sink. Non-blocking: a full TX queue (EAGAIN / ENOBUFS, the default queue
// is 10 frames) drops the frame and counts it. Subscribes to error frames (bus-off,
// controller problems, restarts); on bus-off or a downed interface the socket is closed and
// re-opened by service() once a second.
//
// Creating the sink fails (SinkError) only when it can never work: no CAN support in the
// kernel (EAFNOSUPPORT). A missing or down interface is a temporary state.
#include <cerrno>
#include <cstdint>
#include <string>

#include "cfear/can/sink.hpp"

namespace cfear::can {

// What a failed write() errno means for the sink.
WriteResult classify_write_errno(int err) noexcept;

class SocketCanSink final : public Sink {
 public:
  SocketCanSink(std::string spec, std::string ifname);  // throws SinkError
  ~SocketCanSink() override;
  const std::string& name() const noexcept override { return spec_; }
  WriteResult write(const Frame& frame, std::int64_t unix_ns) noexcept override;
  void service(std::int64_t now_ns) noexcept override;
  bool up() const noexcept override { return fd_ >= 0; }
  const SinkStats& stats() const noexcept override { return stats_; }
  const std::string& last_error() const noexcept override { return error_; }

  static constexpr std::int64_t kReopenIntervalNs = 1'000'000'000;

 private:
  bool open_socket() noexcept;  // false with error_ set
  void close_socket() noexcept;
  void read_error_frames() noexcept;

  std::string spec_;
  std::string ifname_;
  int fd_ = -1;
  std::int64_t next_reopen_ns_ = 0;
  bool ever_opened_ = false;
  SinkStats stats_;
  std::string error_;
};

}  // namespace cfear::can
