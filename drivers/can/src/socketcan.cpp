// SocketCAN CAN_RAW sink (see socketcan.hpp for the policy).
#include "cfear/can/socketcan.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>

namespace cfear::can {

WriteResult classify_write_errno(int err) noexcept {
  switch (err) {
    case EAGAIN:
    case ENOBUFS:
      return WriteResult::QueueFull;
    case ENETDOWN:
    case ENODEV:
    case ENXIO:
    case ENETUNREACH:
      return WriteResult::Down;
    default:
      return WriteResult::Error;
  }
}

SocketCanSink::SocketCanSink(std::string spec, std::string ifname)
    : spec_(std::move(spec)), ifname_(std::move(ifname)) {
  if (ifname_.empty() || ifname_.size() >= IFNAMSIZ)
    throw SinkError(spec_ + ": interface name must be 1 to " + std::to_string(IFNAMSIZ - 1) + " characters");
  const int probe = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (probe < 0) {
    const int err = errno;
    if (err == EAFNOSUPPORT || err == EPROTONOSUPPORT)
      throw SinkError(spec_ + ": this kernel has no SocketCAN (socket(PF_CAN, CAN_RAW) failed: " +
                      std::strerror(err) + "); load the can and can-raw modules or use a candump:<path> sink");
    throw SinkError(spec_ + ": socket(PF_CAN, CAN_RAW) failed: " + std::strerror(err));
  }
  ::close(probe);
  // An interface that does not exist yet or is down is a state, not a start-up failure.
  open_socket();
}

SocketCanSink::~SocketCanSink() { close_socket(); }

bool SocketCanSink::open_socket() noexcept {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    error_ = std::string("socket: ") + std::strerror(errno);
    return false;
  }
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, ifname_.c_str(), ifname_.size() + 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    error_ = "interface " + ifname_ + ": " + std::strerror(errno);
    ::close(fd);
    return false;
  }
  const int ifindex = ifr.ifr_ifindex;  // SIOCGIFFLAGS below reuses the union
  // A socket binds to a downed interface without complaint; treat it as still down so the
  // sink does not flap between "up again" and "went down" on every reopen attempt.
  if (::ioctl(fd, SIOCGIFFLAGS, &ifr) < 0 || (ifr.ifr_flags & IFF_UP) == 0) {
    error_ = "interface " + ifname_ + " is down";
    ::close(fd);
    return false;
  }
  // Receive only error frames, not the bus traffic.
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0) < 0) {
    error_ = std::string("CAN_RAW_FILTER: ") + std::strerror(errno);
    ::close(fd);
    return false;
  }
  const can_err_mask_t mask = CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_RESTARTED | CAN_ERR_TX_TIMEOUT |
                              CAN_ERR_ACK | CAN_ERR_BUSERROR;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof mask) < 0) {
    error_ = std::string("CAN_RAW_ERR_FILTER: ") + std::strerror(errno);
    ::close(fd);
    return false;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) < 0) {
    error_ = "bind " + ifname_ + ": " + std::strerror(errno);
    ::close(fd);
    return false;
  }
  fd_ = fd;
  if (ever_opened_) ++stats_.reopens;
  ever_opened_ = true;
  return true;
}

void SocketCanSink::close_socket() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

WriteResult SocketCanSink::write(const Frame& frame, std::int64_t unix_ns) noexcept {
  (void)unix_ns;
  if (fd_ < 0) {
    ++stats_.dropped_down;
    return WriteResult::Down;
  }
  can_frame f{};
  f.can_id = frame.extended ? ((frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (frame.id & CAN_SFF_MASK);
  f.len = frame.dlc > 8 ? 8 : frame.dlc;
  std::memcpy(f.data, frame.data.data(), f.len);
  const ssize_t n = ::write(fd_, &f, sizeof f);
  if (n == static_cast<ssize_t>(sizeof f)) {
    ++stats_.written;
    return WriteResult::Ok;
  }
  const int err = n < 0 ? errno : EIO;
  const WriteResult r = classify_write_errno(err);
  switch (r) {
    case WriteResult::QueueFull:
      ++stats_.dropped_full;
      break;
    case WriteResult::Down:
      ++stats_.dropped_down;
      error_ = "interface " + ifname_ + " went down: " + std::strerror(err);
      close_socket();  // re-opened by service()
      break;
    default:
      ++stats_.errors;
      error_ = std::string("write: ") + std::strerror(err);
      break;
  }
  return r;
}

void SocketCanSink::read_error_frames() noexcept {
  can_frame f{};
  while (fd_ >= 0 && ::read(fd_, &f, sizeof f) == static_cast<ssize_t>(sizeof f)) {
    if ((f.can_id & CAN_ERR_FLAG) == 0) continue;
    ++stats_.error_frames;
    if ((f.can_id & CAN_ERR_BUSOFF) != 0) {
      ++stats_.bus_off;
      error_ = "bus-off on " + ifname_;
      close_socket();  // the kernel restarts the controller (restart-ms); we re-open
    }
  }
}

void SocketCanSink::service(std::int64_t now_ns) noexcept {
  if (fd_ >= 0) {
    read_error_frames();
    return;
  }
  if (now_ns < next_reopen_ns_) return;
  next_reopen_ns_ = now_ns + kReopenIntervalNs;
  open_socket();
}

}  // namespace cfear::can
