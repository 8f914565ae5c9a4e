// candump -L log lines: format, parse, and the file sink.
#include "cfear/can/candump.hpp"

#include <cerrno>
#include <cstring>

namespace cfear::can {
namespace {
constexpr char kHex[] = "0123456789ABCDEF";

int hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}
}  // namespace

std::size_t format_candump_line(char* out, std::size_t size, std::int64_t unix_ns,
                                std::string_view ifname, const Frame& frame) noexcept {
  const std::int64_t sec = unix_ns / 1'000'000'000;
  const std::int64_t usec = (unix_ns % 1'000'000'000) / 1000;
  const int head = std::snprintf(out, size, "(%lld.%06lld) %.*s ", static_cast<long long>(sec),
                                 static_cast<long long>(usec), static_cast<int>(ifname.size()),
                                 ifname.data());
  if (head < 0 || static_cast<std::size_t>(head) + 8 + 1 + 16 + 2 > size) return 0;
  std::size_t n = static_cast<std::size_t>(head);
  const int digits = frame.extended ? 8 : 3;
  for (int d = digits - 1; d >= 0; --d) out[n++] = kHex[(frame.id >> (4 * d)) & 0xFU];
  out[n++] = '#';
  const std::size_t len = frame.dlc > 8 ? 8 : frame.dlc;
  for (std::size_t i = 0; i < len; ++i) {
    out[n++] = kHex[frame.data[i] >> 4];
    out[n++] = kHex[frame.data[i] & 0xFU];
  }
  out[n++] = '\n';
  out[n] = '\0';
  return n;
}

std::optional<CandumpRecord> parse_candump_line(std::string_view line) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  if (line.size() < 4 || line.front() != '(') return std::nullopt;
  const auto close = line.find(')');
  const auto dot = line.find('.');
  if (close == std::string_view::npos || dot == std::string_view::npos || dot > close) return std::nullopt;
  CandumpRecord rec;
  std::int64_t sec = 0, usec = 0;
  for (std::size_t i = 1; i < dot; ++i) {
    if (line[i] < '0' || line[i] > '9') return std::nullopt;
    sec = sec * 10 + (line[i] - '0');
  }
  if (close - dot - 1 != 6) return std::nullopt;
  for (std::size_t i = dot + 1; i < close; ++i) {
    if (line[i] < '0' || line[i] > '9') return std::nullopt;
    usec = usec * 10 + (line[i] - '0');
  }
  rec.unix_ns = sec * 1'000'000'000 + usec * 1000;
  std::string_view rest = line.substr(close + 1);
  if (rest.empty() || rest.front() != ' ') return std::nullopt;
  rest.remove_prefix(1);
  const auto space = rest.find(' ');
  if (space == std::string_view::npos || space == 0) return std::nullopt;
  rec.ifname = std::string(rest.substr(0, space));
  rest = rest.substr(space + 1);
  const auto hash = rest.find('#');
  if (hash != 3 && hash != 8) return std::nullopt;
  rec.frame.extended = hash == 8;
  for (std::size_t i = 0; i < hash; ++i) {
    const int v = hex_value(rest[i]);
    if (v < 0) return std::nullopt;
    rec.frame.id = (rec.frame.id << 4) | static_cast<std::uint32_t>(v);
  }
  const std::string_view data = rest.substr(hash + 1);
  if (data.size() % 2 != 0 || data.size() > 16) return std::nullopt;
  rec.frame.dlc = static_cast<std::uint8_t>(data.size() / 2);
  for (std::size_t i = 0; i < rec.frame.dlc; ++i) {
    const int hi = hex_value(data[2 * i]);
    const int lo = hex_value(data[2 * i + 1]);
    if (hi < 0 || lo < 0) return std::nullopt;
    rec.frame.data[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  return rec;
}

CandumpSink::CandumpSink(std::string spec, const std::string& path, std::string ifname)
    : spec_(std::move(spec)), ifname_(std::move(ifname)) {
  file_ = std::fopen(path.c_str(), "a");
  if (file_ == nullptr)
    throw SinkError(spec_ + ": cannot open " + path + " for appending: " + std::strerror(errno));
}

CandumpSink::~CandumpSink() {
  if (file_ != nullptr) std::fclose(file_);
}

WriteResult CandumpSink::write(const Frame& frame, std::int64_t unix_ns) noexcept {
  char line[kMaxCandumpLine + 32];
  const std::size_t n = format_candump_line(line, sizeof line, unix_ns, ifname_, frame);
  if (n == 0 || std::fwrite(line, 1, n, file_) != n) {
    ++stats_.errors;
    error_ = "write failed";
    return WriteResult::Error;
  }
  ++stats_.written;
  return WriteResult::Ok;
}

void CandumpSink::flush() noexcept {
  if (std::fflush(file_) != 0) {
    ++stats_.errors;
    error_ = std::string("flush failed: ") + std::strerror(errno);
  }
}

}  // namespace cfear::can
