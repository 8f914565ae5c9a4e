#pragma once
// Where CAN frames go. A sink never blocks: a frame it cannot take now is dropped and counted.
// Sinks are used from one thread (the daemon's output thread); they do no logging themselves,
// the caller reads stats() and last_error() and reports changes.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "cfear/can/frame.hpp"

namespace cfear::can {

enum class WriteResult : std::uint8_t {
  Ok,
  QueueFull,  // EAGAIN / ENOBUFS: frame dropped, counted
  Down,       // sink not usable right now (interface down, bus-off); reopened by service()
  Error,      // any other failure; see last_error()
};
const char* to_string(WriteResult result) noexcept;

struct SinkStats {
  std::uint64_t written = 0;
  std::uint64_t dropped_full = 0;   // QueueFull
  std::uint64_t dropped_down = 0;   // Down
  std::uint64_t errors = 0;         // Error
  std::uint64_t reopens = 0;        // successful re-opens after going down
  std::uint64_t bus_off = 0;        // bus-off error frames seen
  std::uint64_t error_frames = 0;   // all error frames seen
};

class Sink {
 public:
  virtual ~Sink() = default;
  virtual const std::string& name() const noexcept = 0;  // the spec it was made from
  // `unix_ns`: transmission time (candump stamps lines with it).
  virtual WriteResult write(const Frame& frame, std::int64_t unix_ns) noexcept = 0;
  virtual void flush() noexcept {}
  // Periodic housekeeping: read error frames, re-open after a failure. `now_ns` is monotonic.
  virtual void service(std::int64_t now_ns) noexcept { (void)now_ns; }
  virtual bool up() const noexcept { return true; }
  virtual const SinkStats& stats() const noexcept = 0;
  virtual const std::string& last_error() const noexcept = 0;
};

// A sink that cannot be created at all (bad spec, no CAN support in the kernel, unwritable file).
struct SinkError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SinkOptions {
  std::string candump_interface = "can0";  // interface name written into candump lines
};

// "socketcan:<ifname>" or "candump:<path>". Throws SinkError.
std::unique_ptr<Sink> make_sink(std::string_view spec, const SinkOptions& options = {});

}  // namespace cfear::can
