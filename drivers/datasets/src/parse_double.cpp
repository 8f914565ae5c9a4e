#include <charconv>
#include <cmath>

#include "text_lines.hpp"

namespace cfear::datasets {

double parse_double(std::string_view token, const std::string& where) {
  double value = 0.0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (token.empty() || ec != std::errc() || ptr != end || !std::isfinite(value))
    throw SourceError(where + ": not a finite number: '" + std::string(token) + "'");
  return value;
}

}  // namespace cfear::datasets
