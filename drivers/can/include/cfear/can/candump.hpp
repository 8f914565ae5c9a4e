#pragma once
// can-utils log format, as written by `candump -L` and replayed by `canplayer`:
//   (1700000000.123456) can0 123#DEADBEEF
// Standard ids are 3 hex digits, extended ids 8; data is 0-8 bytes in upper-case hex.
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>

#include "cfear/can/frame.hpp"
#include "cfear/can/sink.hpp"

namespace cfear::can {

// Longest line (without newline): "(" 20 "." 6 ") " ifname " " 8 "#" 16.
inline constexpr std::size_t kMaxCandumpLine = 96;

// Formats one line including '\n' into `out` (size >= kMaxCandumpLine + IFNAMSIZ); returns its length.
std::size_t format_candump_line(char* out, std::size_t size, std::int64_t unix_ns,
                                std::string_view ifname, const Frame& frame) noexcept;

struct CandumpRecord {
  std::int64_t unix_ns = 0;
  std::string ifname;
  Frame frame;
};
// Parses one line (trailing newline optional); nullopt if it is not in the log format.
std::optional<CandumpRecord> parse_candump_line(std::string_view line);

// Appends frames to a file in the log format. The file is flushed by flush() (once per set).
class CandumpSink final : public Sink {
 public:
  CandumpSink(std::string spec, const std::string& path, std::string ifname);  // throws SinkError
  ~CandumpSink() override;
  const std::string& name() const noexcept override { return spec_; }
  WriteResult write(const Frame& frame, std::int64_t unix_ns) noexcept override;
  void flush() noexcept override;
  const SinkStats& stats() const noexcept override { return stats_; }
  const std::string& last_error() const noexcept override { return error_; }

 private:
  std::string spec_;
  std::string ifname_;
  std::FILE* file_ = nullptr;
  SinkStats stats_;
  std::string error_;
};

}  // namespace cfear::can
