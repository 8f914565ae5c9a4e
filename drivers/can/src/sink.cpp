// Sink names and the spec -> sink factory.
#include "cfear/can/sink.hpp"

#include "cfear/can/candump.hpp"
#include "cfear/can/socketcan.hpp"

namespace cfear::can {

const char* to_string(WriteResult result) noexcept {
  switch (result) {
    case WriteResult::Ok: return "ok";
    case WriteResult::QueueFull: return "queue full";
    case WriteResult::Down: return "down";
    case WriteResult::Error: return "error";
  }
  return "?";
}

std::unique_ptr<Sink> make_sink(std::string_view spec, const SinkOptions& options) {
  const std::string s(spec);
  if (s.rfind("socketcan:", 0) == 0 && s.size() > 10)
    return std::make_unique<SocketCanSink>(s, s.substr(10));
  if (s.rfind("candump:", 0) == 0 && s.size() > 8)
    return std::make_unique<CandumpSink>(s, s.substr(8), options.candump_interface);
  throw SinkError("CAN sink \"" + s + "\": expected socketcan:<ifname> or candump:<path>");
}

}  // namespace cfear::can
