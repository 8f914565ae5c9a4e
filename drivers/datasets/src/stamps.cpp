#include "cfear/datasets/stamps.hpp"

#include <charconv>
#include <fstream>
#include <limits>
#include <string>

#include "cfear/datasets/radar_source.hpp"
#include "text_lines.hpp"

namespace cfear::datasets {

std::optional<std::int64_t> parse_integer(std::string_view token) {
  std::int64_t value = 0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec != std::errc() || ptr != end || token.empty()) return std::nullopt;
  return value;
}

std::optional<std::int64_t> parse_stamp_ns(std::string_view token) {
  const auto dot = token.find('.');
  if (dot == std::string_view::npos) {
    const auto value = parse_integer(token);
    if (!value) return std::nullopt;
    const std::int64_t magnitude = *value < 0 ? -*value : *value;
    if (magnitude >= 100'000'000'000'000'000) return *value;
    if (magnitude >= 100'000'000'000'000) return *value * 1'000;
    if (magnitude >= 100'000'000'000) return *value * 1'000'000;
    if (magnitude > std::numeric_limits<std::int64_t>::max() / 1'000'000'000) return std::nullopt;
    return *value * 1'000'000'000;
  }
  // Seconds with a fraction: integer part and up to 9 fraction digits, exactly.
  const std::string_view whole = token.substr(0, dot);
  std::string_view fraction = token.substr(dot + 1);
  const bool negative = !whole.empty() && whole.front() == '-';
  std::int64_t seconds = 0;
  if (!whole.empty() && whole != "-") {
    const auto s = parse_integer(whole);
    if (!s) return std::nullopt;
    seconds = *s;
  }
  if (seconds > std::numeric_limits<std::int64_t>::max() / 1'000'000'000 ||
      seconds < std::numeric_limits<std::int64_t>::min() / 1'000'000'000)
    return std::nullopt;
  std::int64_t nanos = 0;
  std::int64_t scale = 100'000'000;
  for (const char c : fraction) {
    if (c < '0' || c > '9') return std::nullopt;
    nanos += (c - '0') * scale;
    scale /= 10;
  }
  if (whole.empty() && fraction.empty()) return std::nullopt;
  const std::int64_t ns = seconds * 1'000'000'000;
  return negative ? ns - nanos : ns + nanos;
}

std::vector<std::int64_t> read_times_file(const std::filesystem::path& file) {
  std::vector<std::int64_t> stamps;
  for_each_line(file, [&](std::string_view line, std::size_t number) {
    const auto tokens = split_tokens(line, " \t,");
    if (tokens.empty()) return;
    const auto stamp = parse_stamp_ns(tokens.front());
    if (!stamp)
      throw SourceError(file.string() + ":" + std::to_string(number) + ": not a timestamp: '" +
                        std::string(tokens.front()) + "'");
    stamps.push_back(*stamp);
  });
  return stamps;
}

void require_increasing(const std::vector<std::int64_t>& stamps, const std::string& what) {
  for (std::size_t i = 1; i < stamps.size(); ++i) {
    if (stamps[i] <= stamps[i - 1])
      throw SourceError(what + ": timestamps not strictly increasing at entry " +
                        std::to_string(i + 1) + " (" + std::to_string(stamps[i]) + " ns after " +
                        std::to_string(stamps[i - 1]) + " ns)");
  }
}

}  // namespace cfear::datasets
